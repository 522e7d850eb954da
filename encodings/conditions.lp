% ============================================================================ conditions
% Three-valued evaluation of the reified condition and term trees (S4-S8) in myself's state.
% need(N,K): node N is evaluated at tick K. ctx(R,K) names the roots (contexts) to evaluate;
% every descendant of a needed node is needed, so only what some context reaches is ground.
need(R,K) :- ctx(R,K).
need(C,K) :- need(N,K), edge(N,C).

% myself's state, and myself's set members (state.lp keeps believes/4 for every agent)
holds(V,X,K)   :- believes(M,V,X,K), myself(M).
hmember(V,X,K) :- bmember(M,V,X,K), myself(M).

special(unknown). special(known).

% ---------------------------------------------------------------------------- terms (S4)
% tval(N,X,K): term N has value X at tick K; no tval atom means undefined (bottom).
tval(N,X,K) :- need(N,K), tconst(N,X).
% base.a: base must evaluate to an entity that has attribute a; (E,a) is read (S8)
tval(N,X,K) :- need(N,K), tattr(N,B,A), tval(B,E,K), hasattr(E,A,_), holds(var(E,A),X,K).
tmem(N,X,K) :- need(N,K), tattr(N,B,A), tval(B,E,K), hasattr(E,A,set), hmember(var(E,A),X,K).
reads(N,var(E,A),K) :- need(N,K), tattr(N,B,A), tval(B,E,K), hasattr(E,A,_).
% base(X).a with X myself is base.a
tval(N,X,K) :- need(N,K), tbel(N,B,G,A), tval(G,M,K), myself(M), tval(B,E,K), hasattr(E,A,_), holds(var(E,A),X,K).
tmem(N,X,K) :- need(N,K), tbel(N,B,G,A), tval(G,M,K), myself(M), tval(B,E,K), hasattr(E,A,set), hmember(var(E,A),X,K).
reads(N,var(E,A),K) :- need(N,K), tbel(N,B,G,A), tval(G,M,K), myself(M), tval(B,E,K), hasattr(E,A,_).
% base(X).a with X another agent: X's belief (may be unknown/known); a belief read, not a read (S4)
tval(N,X,K) :- need(N,K), tbel(N,B,G,A), tval(G,Ag,K), agent(Ag,_), not myself(Ag), tval(B,E,K),
               hasattr(E,A,_), believes(Ag,var(E,A),X,K).
tmem(N,X,K) :- need(N,K), tbel(N,B,G,A), tval(G,Ag,K), agent(Ag,_), not myself(Ag), tval(B,E,K),
               hasattr(E,A,set), bmember(Ag,var(E,A),X,K).
breads(N,Ag,var(E,A),K) :- need(N,K), tbel(N,B,G,A), tval(G,Ag,K), agent(Ag,_), not myself(Ag),
               tval(B,E,K), hasattr(E,A,_).
% size(ref): the number of members of a defined set (scaled like every number, S23)
tval(N,num(C*ns),K) :- need(N,K), tsize(N,S), tval(S,elems,K), C = #count{ X : tmem(S,X,K) }.
tdef(N,K) :- tval(N,_,K).

% reads of a node: its own and every descendant's, all branches, no short-circuit (S8)
reads(N,V,K) :- need(N,K), edge(N,C), reads(C,V,K).
breads(N,Ag,V,K) :- need(N,K), edge(N,C), breads(C,Ag,V,K).

% ---------------------------------------------------------------------------- comparisons (S5)
% a side that is the literal unknown/known compares with the special value itself
bellit(N) :- tconst(N,X), special(X).
ctrue(N,K) :- need(N,K), ccmp(N,eq,L,R), bellit(L), tconst(L,X), tval(R,X,K).
ctrue(N,K) :- need(N,K), ccmp(N,eq,L,R), bellit(R), not bellit(L), tconst(R,X), tval(L,X,K).
ctrue(N,K) :- need(N,K), ccmp(N,ne,L,R), bellit(L), tconst(L,X), tval(R,Y,K), X != Y.
ctrue(N,K) :- need(N,K), ccmp(N,ne,L,R), bellit(R), not bellit(L), tconst(R,X), tval(L,Y,K), X != Y.
% otherwise unknown/known on either side makes the comparison false; == is structural
ctrue(N,K) :- need(N,K), ccmp(N,eq,L,R), not bellit(L), not bellit(R), tval(L,X,K), tval(R,X,K), not special(X).
ctrue(N,K) :- need(N,K), ccmp(N,ne,L,R), not bellit(L), not bellit(R), tval(L,X,K), tval(R,Y,K), X != Y,
              not special(X), not special(Y).
% orderings only between numbers
ctrue(N,K) :- need(N,K), ccmp(N,lt,L,R), tval(L,num(X),K), tval(R,num(Y),K), X <  Y.
ctrue(N,K) :- need(N,K), ccmp(N,le,L,R), tval(L,num(X),K), tval(R,num(Y),K), X <= Y.
ctrue(N,K) :- need(N,K), ccmp(N,gt,L,R), tval(L,num(X),K), tval(R,num(Y),K), X >  Y.
ctrue(N,K) :- need(N,K), ccmp(N,ge,L,R), tval(L,num(X),K), tval(R,num(Y),K), X >= Y.

% ---------------------------------------------------------------------------- membership (S6)
ctrue(N,K) :- need(N,K), cmem(N,X,S,pos), tval(X,V,K), tval(S,elems,K), tmem(S,V,K).
ctrue(N,K) :- need(N,K), cmem(N,X,S,neg), tval(X,V,K), tval(S,elems,K), not tmem(S,V,K).

% ---------------------------------------------------------------------------- connectives (S7)
% FORALL is a conjunction of implications filter(o) -> body(o), EXIST a disjunction of
% conjunctions, both expanded over the objects by the translator
ctrue(N,K) :- need(N,K), cand(N), ctrue(C,K) : edge(N,C).
ctrue(N,K) :- need(N,K), cor(N), edge(N,C), ctrue(C,K).
ctrue(N,K) :- need(N,K), cnot(N,C), not ctrue(C,K).
ctrue(N,K) :- need(N,K), cimp(N,F,B), not ctrue(F,K).
ctrue(N,K) :- need(N,K), cimp(N,F,B), ctrue(B,K).

% ---------------------------------------------------------------------------- question check (S10)
% qctx(R,K): myself evaluates R at K where a question may arise (goal, preconditions of a
% decomposition or of a non-communication action, binding filter).
ctx(R,K) :- qctx(R,K).
unk(R,V,K) :- qctx(R,K), bm, reads(R,V,K), holds(V,unknown,K).
hasunk(R,K) :- unk(R,_,K).
someoneknows(V,K) :- unk(_,V,K), believes(Ag,V,known,K), not myself(Ag).
% a variable nobody knows: the branch has no plan
blocked(R,K) :- unk(R,V,K), not someoneknows(V,K).
question(R,K) :- hasunk(R,K), not blocked(R,K).
% the first unknown variable in canonical order (S9)
qvar(R,V,K) :- question(R,K), O = #min{ O2 : unk(R,V2,K), varord(V2,O2) }, varord(V,O).
% decided without question
passed(R,K) :- qctx(R,K), ctrue(R,K), not hasunk(R,K).
failed(R,K) :- qctx(R,K), not ctrue(R,K), not hasunk(R,K).
