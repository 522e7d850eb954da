% ============================================================================ state
% believes(Ag,V,X,K): agent Ag's value of variable V before tick K (myself included: holds/3
% in conditions.lp is myself's view). Set variables have the status X in {elems, unknown,
% known} and their members in bmember(Ag,V,X,K). Ticks: tick(1..horizon); state up to horizon+1.
tick(1..horizon).

% ---------------------------------------------------------------------------- initial state (S2, S12)
% The translator applies the initial statements; an answer (external, set by AspSession after
% a question) overrides myself's and the asked agent's initial value of the variable.
#external answer(V,Q,X) : answerable(V), ansval(V,X), agent(Q,_), not myself(Q).
overridden(M,V) :- answer(V,_,_), myself(M).
overridden(Q,V) :- answer(V,Q,_).
believes(Ag,V,X,1) :- init(Ag,V,X), not overridden(Ag,V).
bmember(Ag,V,X,1)  :- initm(Ag,V,X), not overridden(Ag,V).
believes(M,V,X,1)  :- answer(V,_,X), myself(M).
believes(Q,V,X,1)  :- answer(V,Q,X).

% ---------------------------------------------------------------------------- effects (S16)
% Leaf effects of the action at tick K, in written order I; a leaf applies when its IF
% conditions and FORALL filters (guards) agree. Everything is read in the state before.
ctx(R,K)  :- occurs(K,G), eguard(G,_,R,_).
ctx(TB,K) :- occurs(K,G), eff(G,_,_,TB,_,_,_).
ctx(VN,K) :- occurs(K,G), eff(G,_,_,_,_,_,VN).
eoff(K,G,I) :- occurs(K,G), eguard(G,I,R,pos), not ctrue(R,K).
eoff(K,G,I) :- occurs(K,G), eguard(G,I,R,neg), ctrue(R,K).
eon(K,G,I)  :- occurs(K,G), eff(G,I,_,_,_,_,_), not eoff(K,G,I).

% who is written: a plain target E.a writes myself and every participant other than myself;
% a belief target E(X).a writes X only (an undefined base writes nothing)
etgt(K,G,I,M,var(E,A)) :- eon(K,G,I), eff(G,I,_,TB,plain,A,_), tval(TB,E,K), hasattr(E,A,_), myself(M).
etgt(K,G,I,P,var(E,A)) :- eon(K,G,I), eff(G,I,_,TB,plain,A,_), tval(TB,E,K), hasattr(E,A,_),
                          participant(G,P,_), not myself(P), bm.
etgt(K,G,I,X,var(E,A)) :- eon(K,G,I), eff(G,I,_,TB,X,A,_), X != plain, tval(TB,E,K), hasattr(E,A,_), bm.
written(K,Ag,V) :- etgt(K,_,_,Ag,V).

% atom variables: the last write in written order wins; an undefined right-hand side is NULL
later(K,Ag,V,I) :- etgt(K,G,I,Ag,V), etgt(K,G,J,Ag,V), J > I.
lastw(K,G,Ag,V,I) :- etgt(K,G,I,Ag,V), not later(K,Ag,V,I).
believes(Ag,var(E,A),X,K+1)    :- lastw(K,G,Ag,var(E,A),I), hasattr(E,A,atom), eff(G,I,set,_,_,_,VN), tval(VN,X,K).
believes(Ag,var(E,A),null,K+1) :- lastw(K,G,Ag,var(E,A),I), hasattr(E,A,atom), eff(G,I,set,_,_,_,VN), not tdef(VN,K).

% set variables: start from the last whole-set assignment (a copy), else from myself's old set
% (plain target) or the agent's own old set (belief target; unknown counts as empty); then the
% additions and removals after it, the last one per element wins
setw(K,G,Ag,var(E,A)) :- etgt(K,G,_,Ag,var(E,A)), hasattr(E,A,set).
plainw(K,Ag,V) :- setw(K,G,Ag,V), etgt(K,G,I,Ag,V), eff(G,I,_,_,plain,_,_).
copyat(K,G,Ag,V,I) :- setw(K,G,Ag,V), etgt(K,G,I,Ag,V), eff(G,I,set,_,_,_,_).
copylater(K,Ag,V,I) :- copyat(K,G,Ag,V,I), copyat(K,G,Ag,V,J), J > I.
lastcopy(K,G,Ag,V,I) :- copyat(K,G,Ag,V,I), not copylater(K,Ag,V,I).
hascopy(K,Ag,V) :- copyat(K,_,Ag,V,_).
copyafter(K,Ag,V,I) :- etgt(K,G,I,Ag,V), copyat(K,G,Ag,V,J), J > I.
xop(K,Ag,V,X,I,in)  :- setw(K,G,Ag,V), etgt(K,G,I,Ag,V), eff(G,I,add,_,_,_,VN), tval(VN,X,K), not copyafter(K,Ag,V,I).
xop(K,Ag,V,X,I,out) :- setw(K,G,Ag,V), etgt(K,G,I,Ag,V), eff(G,I,rem,_,_,_,VN), tval(VN,X,K), not copyafter(K,Ag,V,I).
xlater(K,Ag,V,X,I) :- xop(K,Ag,V,X,I,_), xop(K,Ag,V,X,J,_), J > I.
xtouched(K,Ag,V,X) :- xop(K,Ag,V,X,_,_).
setstart(K,Ag,V,X) :- lastcopy(K,G,Ag,V,I), eff(G,I,set,_,_,_,VN), tmem(VN,X,K).
setstart(K,Ag,V,X) :- setw(K,_,Ag,V), not hascopy(K,Ag,V), plainw(K,Ag,V), hmember(V,X,K).
setstart(K,Ag,V,X) :- setw(K,_,Ag,V), not hascopy(K,Ag,V), not plainw(K,Ag,V), bmember(Ag,V,X,K).
bmember(Ag,V,X,K+1) :- setstart(K,Ag,V,X), not xtouched(K,Ag,V,X).
bmember(Ag,V,X,K+1) :- xop(K,Ag,V,X,I,in), not xlater(K,Ag,V,X,I).
% status: unknown/known when the last operation copies such a value, elems otherwise
opafter(K,Ag,V,I) :- lastcopy(K,G,Ag,V,I), etgt(K,G,J,Ag,V), J > I.
specialcopy(K,Ag,V,St) :- lastcopy(K,G,Ag,V,I), not opafter(K,Ag,V,I), eff(G,I,set,_,_,_,VN), tval(VN,St,K), special(St).
believes(Ag,V,St,K+1) :- specialcopy(K,Ag,V,St).
believes(Ag,V,elems,K+1) :- setw(K,_,Ag,V), not specialcopy(K,Ag,V,_).

% ---------------------------------------------------------------------------- inertia
% every agent not written keeps its value (S16), at every tick (compound ticks write nothing)
believes(Ag,V,X,K+1) :- believes(Ag,V,X,K), tick(K), not written(K,Ag,V).
bmember(Ag,V,X,K+1)  :- bmember(Ag,V,X,K), tick(K), not written(K,Ag,V).
