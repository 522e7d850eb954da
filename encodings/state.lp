% ============================================================================ state
% believes(Ag,V,X,k): agent Ag's value of variable V before tick k (myself included: holds/3
% in conditions.lp is myself's view). Set variables have the status X in {elems, unknown,
% known} and their members in bmember(Ag,V,X,k). Part step(k) computes the state before
% tick k+1 from the state before tick k and the event of tick k.

#program base.
% ---------------------------------------------------------------------------- initial state (S2, S12)
% The translator applies the initial statements; an answer (external, set by AspSession after
% a question) overrides myself's and the asked agent's initial value of the variable.
#external answer(V,Q,X) : answerable(V), ansval(V,X), agent(Q,_), not myself(Q).
overridden(M,V) :- answer(V,Q,X), myself(M).
overridden(Q,V) :- answer(V,Q,X).
believes(Ag,V,X,1) :- init(Ag,V,X), not overridden(Ag,V).
bmember(Ag,V,X,1)  :- initm(Ag,V,X), not overridden(Ag,V).
believes(M,V,X,1)  :- answer(V,Q,X), myself(M).
believes(Q,V,X,1)  :- answer(V,Q,X).

#program step(k).
% ---------------------------------------------------------------------------- effects (S16)
% Leaf effects of the action at tick k, in written order I; a leaf applies when its IF
% conditions and FORALL filters (guards) agree. Everything is read in the state before.
ctx(R,k)  :- occurs(k,G), eguard(G,I,R,Pol).
ctx(TB,k) :- occurs(k,G), eff(G,I,Op,TB,Tgt,A,VN).
ctx(VN,k) :- occurs(k,G), eff(G,I,Op,TB,Tgt,A,VN).
eoff(k,I) :- occurs(k,G), eguard(G,I,R,pos), not ctrue(R,k).
eoff(k,I) :- occurs(k,G), eguard(G,I,R,neg), ctrue(R,k).
eon(k,G,I) :- occurs(k,G), eff(G,I,Op,TB,Tgt,A,VN), not eoff(k,I).

% who is written: a plain target E.a writes myself and every participant other than myself;
% a belief target E(X).a writes X only (an undefined base writes nothing). Effect ids I are
% unique over the domain and increase in written order within an action.
etgt(k,G,I,M,var(E,A)) :- eon(k,G,I), eff(G,I,Op,TB,plain,A,VN), tval(TB,E,k), hasattr(E,A,Kind), myself(M).
etgt(k,G,I,P,var(E,A)) :- eon(k,G,I), eff(G,I,Op,TB,plain,A,VN), tval(TB,E,k), hasattr(E,A,Kind),
                          participant(G,P,I2), not myself(P), bm.
etgt(k,G,I,X,var(E,A)) :- eon(k,G,I), eff(G,I,Op,TB,X,A,VN), X != plain, tval(TB,E,k), hasattr(E,A,Kind), bm.
written(k,Ag,V) :- etgt(k,G,I,Ag,V).

% atom variables: the last write in written order wins; an undefined right-hand side is NULL
later(k,G,Ag,V,I) :- etgt(k,G,I,Ag,V), etgt(k,G,J,Ag,V), J > I.
lastw(k,G,Ag,var(E,A),I) :- etgt(k,G,I,Ag,var(E,A)), hasattr(E,A,atom), not later(k,G,Ag,var(E,A),I).
believes(Ag,V,X,k+1)    :- lastw(k,G,Ag,V,I), eff(G,I,set,TB,Tgt,A,VN), tval(VN,X,k).
believes(Ag,V,null,k+1) :- lastw(k,G,Ag,V,I), eff(G,I,set,TB,Tgt,A,VN), not tdef(VN,k).

% set variables: start from the last whole-set assignment (a copy), else from myself's old set
% (plain target) or the agent's own old set (belief target; unknown counts as empty); then the
% additions and removals after it, the last one per element wins
setw(k,G,Ag,var(E,A)) :- etgt(k,G,I,Ag,var(E,A)), hasattr(E,A,set).
plainw(k,G,Ag,V) :- setw(k,G,Ag,V), etgt(k,G,I,Ag,V), eff(G,I,Op,TB,plain,A,VN).
copyat(k,G,Ag,V,I,VN) :- setw(k,G,Ag,V), etgt(k,G,I,Ag,V), eff(G,I,set,TB,Tgt,A,VN).
copylater(k,G,Ag,V,I) :- copyat(k,G,Ag,V,I,VN), copyat(k,G,Ag,V,J,VN2), J > I.
lastcopy(k,G,Ag,V,I,VN) :- copyat(k,G,Ag,V,I,VN), not copylater(k,G,Ag,V,I).
hascopy(k,G,Ag,V) :- copyat(k,G,Ag,V,I,VN).
copyafter(k,G,Ag,V,I) :- setw(k,G,Ag,V), etgt(k,G,I,Ag,V), copyat(k,G,Ag,V,J,VN), J > I.
xop(k,G,Ag,V,X,I,in)  :- setw(k,G,Ag,V), etgt(k,G,I,Ag,V), eff(G,I,add,TB,Tgt,A,VN), tval(VN,X,k), not copyafter(k,G,Ag,V,I).
xop(k,G,Ag,V,X,I,out) :- setw(k,G,Ag,V), etgt(k,G,I,Ag,V), eff(G,I,rem,TB,Tgt,A,VN), tval(VN,X,k), not copyafter(k,G,Ag,V,I).
xlater(k,G,Ag,V,X,I) :- xop(k,G,Ag,V,X,I,Dir), xop(k,G,Ag,V,X,J,Dir2), J > I.
xtouched(k,G,Ag,V,X) :- xop(k,G,Ag,V,X,I,Dir).
setstart(k,G,Ag,V,X) :- lastcopy(k,G,Ag,V,I,VN), tmem(VN,X,k).
setstart(k,G,Ag,V,X) :- setw(k,G,Ag,V), not hascopy(k,G,Ag,V), plainw(k,G,Ag,V), hmember(V,X,k).
setstart(k,G,Ag,V,X) :- setw(k,G,Ag,V), not hascopy(k,G,Ag,V), not plainw(k,G,Ag,V), bmember(Ag,V,X,k).
bmember(Ag,V,X,k+1) :- setstart(k,G,Ag,V,X), not xtouched(k,G,Ag,V,X).
bmember(Ag,V,X,k+1) :- xop(k,G,Ag,V,X,I,in), not xlater(k,G,Ag,V,X,I).
% status: unknown/known when the last operation copies such a value, elems otherwise
opafter(k,G,Ag,V,I) :- lastcopy(k,G,Ag,V,I,VN), etgt(k,G,J,Ag,V), J > I.
specialcopy(k,G,Ag,V,St) :- lastcopy(k,G,Ag,V,I,VN), not opafter(k,G,Ag,V,I), tval(VN,St,k), special(St).
believes(Ag,V,St,k+1) :- specialcopy(k,G,Ag,V,St).
believes(Ag,V,elems,k+1) :- setw(k,G,Ag,V), not specialcopy(k,G,Ag,V,_).

% static effects: for an action whose net effect the translator resolved (no belief
% management, unguarded leaves, named targets, constant values: every HDDL action), the
% variables written (swrite), an atom's new value (satom; none: the last write was not an
% assignment), a written set's members: those added last (sin) and the old ones no
% operation touched (stouch); a written set is elems. One rule per fact kind, none per leaf.
written(k,M,V) :- occurs(k,G), swrite(G,V), myself(M).
believes(M,V,X,k+1) :- occurs(k,G), satom(G,V,X), myself(M).
believes(M,V,elems,k+1) :- occurs(k,G), sset(G,V), myself(M).
bmember(M,V,X,k+1) :- occurs(k,G), sin(G,V,X), myself(M).
bmember(M,V,X,k+1) :- occurs(k,G), sset(G,V), bmember(M,V,X,k), myself(M), not stouch(G,V,X).

% the same with belief management (bwrite/batom): an action whose leaves assign constants to
% named atom variables, outside any IF and under FORALL filters the translator decided; the
% written agents (myself and the participants for a plain target, X for E(X).a) and the
% last value each gets
written(k,Ag,V) :- occurs(k,G), bwrite(G,Ag,V).
believes(Ag,V,X,k+1) :- occurs(k,G), batom(G,Ag,V,X).
% a communication action that only copies myself's current beliefs to named agents (scopy):
% the agent gets myself's value, a set's status and members
written(k,Ag,V) :- occurs(k,G), scopy(G,Ag,V).
believes(Ag,V,X,k+1) :- occurs(k,G), scopy(G,Ag,V), holds(V,X,k).
bmember(Ag,V,X,k+1) :- occurs(k,G), scopy(G,Ag,V), hmember(V,X,k).

% ---------------------------------------------------------------------------- inertia
% every agent not written keeps its value (S16), at every tick (compound ticks write nothing)
believes(Ag,V,X,k+1) :- believes(Ag,V,X,k), not written(k,Ag,V).
bmember(Ag,V,X,k+1)  :- bmember(Ag,V,X,k), not written(k,Ag,V).
