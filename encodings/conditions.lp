% ============================================================================ conditions
% Three-valued evaluation of the reified condition and term trees (S4-S8) in myself's state.
% need(N,K): node N is evaluated at tick K. ctx(R,K) names the roots (contexts) to evaluate;
% every descendant of a needed node is needed, so only what some context reaches is ground.
#program base.
special(unknown). special(known).
bellit(N) :- tconst(N,X), special(X).

#program step(k).
need(R,k) :- ctx(R,k).
need(C,k) :- need(N,k), edge(N,C).
% rneed(N,k): the reads of needed node N at k matter: to the question check (only with belief
% management) and to the reads and belief reads of the executed action, shown to solve.py
% (links, precedence, the schedule). Elsewhere (the preconditions of decompositions and
% bindings without belief management: every HDDL domain) no reads are ground; nor where the
% translator found them static (sreads/sread: no belief management, constant bases).
rneed(R,k) :- qctx(R,k), bm.
rneed(R,k) :- occurs(k,G), pre(G,R), not sreads(G).
rneed(R,k) :- occurs(k,G), eguard(G,I,R,Pol).
rneed(N,k) :- occurs(k,G), eff(G,I,Op,N,Tgt,A,VN).
rneed(N,k) :- occurs(k,G), eff(G,I,Op,TB,Tgt,A,N).
rneed(C,k) :- rneed(N,k), edge(N,C).

% myself's state, and myself's set members (state.lp keeps believes/4 for every agent)
holds(V,X,k)   :- believes(M,V,X,k), myself(M).
hmember(V,X,k) :- bmember(M,V,X,k), myself(M).

% ---------------------------------------------------------------------------- terms (S4)
% tval(N,X,k): term N has value X at tick k; no tval atom means undefined (bottom).
tval(N,X,k) :- need(N,k), tconst(N,X).
% base.a: base must evaluate to an entity that has attribute a; (E,a) is read (S8)
tval(N,X,k) :- need(N,k), tattr(N,B,A), tval(B,E,k), hasattr(E,A,Kind), holds(var(E,A),X,k).
tmem(N,X,k) :- need(N,k), tattr(N,B,A), tval(B,E,k), hasattr(E,A,set), hmember(var(E,A),X,k).
reads(N,var(E,A),k) :- rneed(N,k), tattr(N,B,A), tval(B,E,k), hasattr(E,A,Kind).
% base(X).a with X myself is base.a
tval(N,X,k) :- need(N,k), tbel(N,B,G,A), tval(G,M,k), myself(M), tval(B,E,k), hasattr(E,A,Kind), holds(var(E,A),X,k).
tmem(N,X,k) :- need(N,k), tbel(N,B,G,A), tval(G,M,k), myself(M), tval(B,E,k), hasattr(E,A,set), hmember(var(E,A),X,k).
reads(N,var(E,A),k) :- rneed(N,k), tbel(N,B,G,A), tval(G,M,k), myself(M), tval(B,E,k), hasattr(E,A,Kind).
% base(X).a with X another agent: X's belief (may be unknown/known); a belief read, not a read (S4)
tval(N,X,k) :- need(N,k), tbel(N,B,G,A), tval(G,Ag,k), agent(Ag,I), not myself(Ag), tval(B,E,k),
               hasattr(E,A,Kind), believes(Ag,var(E,A),X,k).
tmem(N,X,k) :- need(N,k), tbel(N,B,G,A), tval(G,Ag,k), agent(Ag,I), not myself(Ag), tval(B,E,k),
               hasattr(E,A,set), bmember(Ag,var(E,A),X,k).
breads(N,Ag,var(E,A),k) :- rneed(N,k), tbel(N,B,G,A), tval(G,Ag,k), agent(Ag,I), not myself(Ag),
               tval(B,E,k), hasattr(E,A,Kind).
% size(ref): the number of members of a defined set (scaled like every number, S23)
tval(N,num(C*ns),k) :- need(N,k), tsize(N,S), tval(S,elems,k), C = #count{ X : tmem(S,X,k) }.
tdef(N,k) :- tval(N,X,k).

% reads of a node: its own and every descendant's, all branches, no short-circuit (S8)
reads(N,V,k) :- rneed(N,k), edge(N,C), reads(C,V,k).
breads(N,Ag,V,k) :- rneed(N,k), edge(N,C), breads(C,Ag,V,k).

% ---------------------------------------------------------------------------- comparisons (S5)
% a side that is the literal unknown/known compares with the special value itself
ctrue(N,k) :- need(N,k), ccmp(N,eq,L,R), bellit(L), tconst(L,X), tval(R,X,k).
ctrue(N,k) :- need(N,k), ccmp(N,eq,L,R), bellit(R), not bellit(L), tconst(R,X), tval(L,X,k).
ctrue(N,k) :- need(N,k), ccmp(N,ne,L,R), bellit(L), tconst(L,X), tval(R,Y,k), X != Y.
ctrue(N,k) :- need(N,k), ccmp(N,ne,L,R), bellit(R), not bellit(L), tconst(R,X), tval(L,Y,k), X != Y.
% otherwise unknown/known on either side makes the comparison false; == is structural
ctrue(N,k) :- need(N,k), ccmp(N,eq,L,R), not bellit(L), not bellit(R), tval(L,X,k), tval(R,X,k), not special(X).
ctrue(N,k) :- need(N,k), ccmp(N,ne,L,R), not bellit(L), not bellit(R), tval(L,X,k), tval(R,Y,k), X != Y,
              not special(X), not special(Y).
% orderings only between numbers
ctrue(N,k) :- need(N,k), ccmp(N,lt,L,R), tval(L,num(X),k), tval(R,num(Y),k), X <  Y.
ctrue(N,k) :- need(N,k), ccmp(N,le,L,R), tval(L,num(X),k), tval(R,num(Y),k), X <= Y.
ctrue(N,k) :- need(N,k), ccmp(N,gt,L,R), tval(L,num(X),k), tval(R,num(Y),k), X >  Y.
ctrue(N,k) :- need(N,k), ccmp(N,ge,L,R), tval(L,num(X),k), tval(R,num(Y),k), X >= Y.

% ---------------------------------------------------------------------------- membership (S6)
ctrue(N,k) :- need(N,k), cmem(N,X,S,pos), tval(X,V,k), tval(S,elems,k), tmem(S,V,k).
ctrue(N,k) :- need(N,k), cmem(N,X,S,neg), tval(X,V,k), tval(S,elems,k), not tmem(S,V,k).

% ---------------------------------------------------------------------------- connectives (S7)
% FORALL is a conjunction of implications filter(o) -> body(o), EXIST a disjunction of
% conjunctions, both expanded over the objects by the translator
ctrue(N,k) :- need(N,k), cand(N), ctrue(C,k) : edge(N,C).
ctrue(N,k) :- need(N,k), cor(N), edge(N,C), ctrue(C,k).
ctrue(N,k) :- need(N,k), cnot(N,C), not ctrue(C,k).
ctrue(N,k) :- need(N,k), cimp(N,F,B), not ctrue(F,k).
ctrue(N,k) :- need(N,k), cimp(N,F,B), ctrue(B,k).

% ---------------------------------------------------------------------------- question check (S10)
% qctx(R,k): myself evaluates R at k where a question may arise (goal, preconditions of a
% decomposition or of a non-communication action, binding filter).
ctx(R,k) :- qctx(R,k).
unk(R,V,k) :- qctx(R,k), bm, reads(R,V,k), holds(V,unknown,k).
hasunk(R,k) :- unk(R,V,k).
someoneknows(V,k) :- unk(R,V,k), believes(Ag,V,known,k), not myself(Ag).
% a variable nobody knows: the branch has no plan
blocked(R,k) :- unk(R,V,k), not someoneknows(V,k).
question(R,k) :- hasunk(R,k), not blocked(R,k).
% the first unknown variable in canonical order (S9)
qvar(R,V,k) :- question(R,k), O = #min{ O2 : unk(R,V2,k), varord(V2,O2) }, varord(V,O).
% decided without question
passed(R,k) :- qctx(R,k), ctrue(R,k), not hasunk(R,k).
failed(R,k) :- qctx(R,k), not ctrue(R,k), not hasunk(R,k).
