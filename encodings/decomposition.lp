% ============================================================================ decomposition
% The depth-first progression of the task list (S13-S18), one tick per event: a compound
% expansion, a goal skip, a communication action, an action, or the question that ends the
% branch. The list is a stack indexed from the bottom: llen(k,N) before tick k it holds N
% entries; ltask(k,B,G) the entry at height B is ground task G (B = N is the front);
% ldep(k,B,D) its depth. Only the front changes at a tick, so every entry below it keeps
% its height and is carried on unchanged: the ground list is one atom per task a branch can
% hold at a height, not one per distance from the front, which moves at every tick.
% The tick of an event is also its tree node's name.
% solve.py grounds step(1), step(2), ... as the horizon deepens (see the end of this file).

#program base.
% ---------------------------------------------------------------------------- root (S13)
% one linearization of the problem's tasks consistent with their orderings:
% rlin(J,I): root task J is at position I, within the positions its orderings leave it
% (rrange/3, the translator's); interchangeable tasks (rsym: the same task under the same
% orderings, the translator's) keep their order (symmetry)
1 { rlin(J,I) : I = Lo..Hi } 1 :- rtask(J,G), rrange(J,Lo,Hi).
1 { rlin(J,I) : rtask(J,G), rrange(J,Lo,Hi), Lo <= I, I <= Hi } 1 :- rootlen(M), I = 1..M.
:- rlin(J,I), rlin(J2,I2), rafter(J,J2), I < I2.
:- rlin(J,I), rlin(J2,I2), rsym(J,J2), I > I2.
llen(1,M) :- rootlen(M).
llen(1,0) :- not rootlen(_).
ltask(1,M-I+1,G) :- rootlen(M), rlin(J,I), rtask(J,G).
ldep(1,M-I+1,1)  :- rootlen(M), rlin(J,I), usedepth.
nsteps(1,0).
nonempty(1) :- llen(1,N), N > 0.
final(1) :- not nonempty(1).
hasgoal(G) :- goal(G,R).
% dof(G,P): partial decomposition P is one of compound task G's
dof(G,P) :- alt(G,P,Alt,R).
dof(G,Q) :- dof(G,P), bsel(P,Q,R).
dof(G,Q) :- dof(G,P), bonce(P,Q,Rank,R).

#program step(k).
% window/3 (translator): the ticks at which G can be the front at all
% lfront(k,N,G): the front, at height N, is G. Only an entry within its window can be the
% front; any other at the top of the list cuts the branch. Most entries a branch can hold
% are below the front, with windows that start later: deriving the front for them too made
% as many lfront atoms as list entries (Rover p04: 1.8 k at tick 40, 110 in the window).
lfront(k,N,G) :- llen(k,N), ltask(k,N,G), window(G,E,L), E <= k, k <= L.
:- llen(k,N), ltask(k,N,G), window(G,E,L), k < E.
:- llen(k,N), ltask(k,N,G), window(G,E,L), k > L.
front(k,G)  :- lfront(k,N,G).
frontc(k,G) :- front(k,G), comp(G).
frontp(k,G) :- front(k,G), prim(G).

% ---------------------------------------------------------------------------- bounds (S17)
% a compound task decomposed deeper than maxdepth fails; at most maxsteps actions
:- frontc(k,G), llen(k,N), ldep(k,N,D), D > maxdepth.
% (the translator emits usedepth only when the depth bound can bite before the horizon)
act(k) :- occurs(k,G).
nsteps(k+1,N+1) :- nsteps(k,N), act(k).
nsteps(k+1,N)   :- nsteps(k,N), not act(k).
:- nsteps(k,N), act(k), N >= maxsteps.
% the actions left: when no question can be asked (noquestion), a branch ends well only by
% executing its whole list, and every entry still holds at least its fewest actions (fewacts/2,
% the translator's bound). A branch whose steps so far and those exceed maxsteps has no plan
% ahead, so it is cut in every mode: the truncated solve need not find it still running.
:- noquestion, #sum{ A,P,G : ltask(k,P,G), fewacts(G,A) ; N,steps : nsteps(k,N) } > maxsteps.

% ---------------------------------------------------------------------------- compound task (S14)
% 1. the goal: holds -> done with no children; unknown read -> question (or no plan)
qctx(R,k) :- frontc(k,G), goal(G,R).
skip(k)   :- frontc(k,G), goal(G,R), passed(R,k).
expand(k) :- frontc(k,G), not hasgoal(G).
expand(k) :- frontc(k,G), goal(G,R), failed(R,k).
askopt(k,R) :- frontc(k,G), goal(G,R), question(R,k).
branching(k) :- expand(k).
branching(k) :- askopt(k,R).
:- frontc(k,G), not skip(k), not branching(k).

% 2. each alternative in order is a branch: its preconditions, then its bindings.
%    reach(k,P): partial decomposition P is evaluated at k; pass(k,P): it holds so far.
reach(k,P) :- expand(k), front(k,G), alt(G,P,Alt,R).
qctx(R,k)  :- reach(k,P), alt(G,P,Alt,R).
pass(k,P)  :- reach(k,P), alt(G,P,Alt,R), passed(R,k).
askopt(k,R) :- reach(k,P), alt(G,P,Alt,R), question(R,k).
% SELECT: every candidate whose filter holds is a branch; a question ends only its branch
% (a candidate renaming interchangeable objects is one only in symmetry.lp's order)
reach(k,Q) :- pass(k,P), bsel(P,Q,R), not gated(Q).
qctx(R,k)  :- reach(k,Q), bsel(P,Q,R).
pass(k,Q)  :- reach(k,Q), bsel(P,Q,R), passed(R,k).
askopt(k,R) :- reach(k,Q), bsel(P,Q,R), question(R,k).
% SELECTONCE / SELECTORDERED: candidates in rank order until the first whose filter holds;
% a question (or a variable nobody knows) on the way ends the alternative's branch
reach(k,Q) :- pass(k,P), bonce(P,Q,1,R).
reach(k,Q) :- reach(k,Q0), bonce(P,Q0,N,R0), failed(R0,k), bonce(P,Q,N+1,R).
qctx(R,k)  :- reach(k,Q), bonce(P,Q,Rank,R).
pass(k,Q)  :- reach(k,Q), bonce(P,Q,Rank,R), passed(R,k).
askopt(k,R) :- reach(k,Q), bonce(P,Q,Rank,R), question(R,k).

% 3. one branch: a full decomposition, or a question
1 { choose(k,P) : pass(k,P), full(P) ; askc(k,R) : askopt(k,R) } 1 :- branching(k).
% ... and one linearization of its subtasks consistent with their orderings (S14.3):
% lin(k,J,I) subtask J at position I; interchangeable subtasks (dsym) keep their order.
% A decomposition whose orderings admit only the written order (dtotal: every HDDL method)
% takes it without a choice; the per-candidate choice and its ordering constraints (the
% bulk of the ground program where methods have many bindings) are for the others only.
chlen(k,M) :- choose(k,P), dlen(P,M).
tot(k) :- choose(k,P), dtotal(P).
lin(k,J,J) :- tot(k), chlen(k,M), J = 1..M.
1 { lin(k,J,I) : I = 1..M } 1 :- choose(k,P), not dtotal(P), dlen(P,M), dsub(P,J,H).
1 { lin(k,J,I) : dsub(P,J,_) } 1 :- choose(k,P), not dtotal(P), dlen(P,M), I = 1..M.
:- choose(k,P), dafter(P,J,J2), lin(k,J,I), lin(k,J2,I2), I < I2.
:- choose(k,P), dsym(P,J,J2), lin(k,J,I), lin(k,J2,I2), I > I2.

% ---------------------------------------------------------------------------- list progression
% the subtasks replace the front task, contiguously, the first to be done on top; an executed
% action or a skipped goal pops the front; a communication action keeps it (S15.2: step 1
% starts again); a question ends the branch (no shift, so no list after it)
% subtask at position I of the M reaches the front at tick k+I at the earliest; past its
% window's end no branch gets there (the translator's bound), so it is not put on the list:
% the branch is cut instead (overdue), which keeps the grounding to the bands of the windows
ltask(k+1,N+M-I,H) :- choose(k,P), not dtotal(P), dof(G,P), lfront(k,N,G), dlen(P,M),
                      lin(k,J,I), dsub(P,J,H), window(H,E,L), k+I <= L.
overdue(k+1)       :- choose(k,P), not dtotal(P), lin(k,J,I), dsub(P,J,H), window(H,E,L), k+I > L.
ltask(k+1,N+M-J,H) :- choose(k,P), dtotal(P), dof(G,P), lfront(k,N,G), dlen(P,M),
                      dsub(P,J,H), window(H,E,L), k+J <= L.
overdue(k+1)       :- choose(k,P), dtotal(P), dsub(P,J,H), window(H,E,L), k+J > L.
ldep(k+1,N+M-I,D+1) :- chlen(k,M), I = 1..M, llen(k,N), ldep(k,N,D), usedepth.
% the length after the tick: the front's height plus the tick's shift; only from heights some
% task can be the front at, so the ground lengths stay those a branch can have
pop(k) :- skip(k).
pop(k) :- frontp(k,G), occurs(k,G).
shift(k,M-1) :- chlen(k,M).
shift(k,-1)  :- pop(k).
shift(k,0)   :- commtick(k).
height(k,N)   :- lfront(k,N,G).
llen(k+1,N+S) :- height(k,N), llen(k,N), shift(k,S).
% below(k,B): height B is under the front at a tick that moves the list on; its entry stays.
% It is still there at tick k+1, so reaches the front no earlier: past its window, the cut.
below(k,N-1)   :- llen(k,N), shift(k,S), N > 1.
below(k,B-1)   :- below(k,B), B > 1.
ltask(k+1,B,G) :- ltask(k,B,G), below(k,B), window(G,E,L), k+1 <= L.
overdue(k+1)   :- ltask(k,B,G), below(k,B), window(G,E,L), k+1 > L.
:- overdue(k+1).
% an entry at height B reaches the front after the N-B entries above it, at tick k+N-B at the
% earliest: past its window's end, the same cut. lgt(k,M): before tick k the list is longer
% than M (a chain over the lengths, so one constraint per entry, not one per length)
lgt(k,N-1) :- llen(k,N), N > 0.
lgt(k,M-1) :- lgt(k,M), M > 0.
:- ltask(k,B,G), window(G,E,L), lgt(k,L-k+B).
ldep(k+1,B,D)  :- ldep(k,B,D), below(k,B).
ltask(k+1,N,G) :- commtick(k), lfront(k,N,G).
ldep(k+1,N,D)  :- commtick(k), llen(k,N), ldep(k,N,D).
nonempty(k+1) :- llen(k+1,N), N > 0.

% ---------------------------------------------------------------------------- primitive task (S15)
% a non-communication action: 1. question check; 2. consistency (beliefs.lp); 3. execution
nca(k,G)   :- frontp(k,G), not comm(G,_).
qctx(R,k)  :- nca(k,G), pre(G,R).
askp(k,R)  :- nca(k,G), pre(G,R), question(R,k).
:- nca(k,G), pre(G,R), blocked(R,k).
checkc(k,G) :- nca(k,G), pre(G,R), not hasunk(R,k).
execok(k,G) :- checkc(k,G), not commtick(k), pre(G,R), ctrue(R,k).
occurs(k,G) :- execok(k,G), not ifasks(k).
:- checkc(k,G), not commtick(k), pre(G,R), not ctrue(R,k).
% a communication action given as a task or inserted (beliefs.lp): its preconditions must
% hold (never a question). A non-communication action's preconditions are evaluated through
% qctx already: deriving them from occurs/2 as well made an executed action support the
% evaluation of its own preconditions, a positive loop (docs/architecture.md, "Positive
% loops"). With belief management the inserted actions' trees are nodes of their own
% (the translator's), so without that rule the program is tight there as well.
occurs(k,G) :- frontp(k,G), comm(G,T).
ctx(R,k) :- occurs(k,G), comm(G,T), pre(G,R).
:- occurs(k,G), comm(G,T), pre(G,R), not ctrue(R,k).

% ---------------------------------------------------------------------------- end (S18)
% the first tick with an empty list; the problem goal must hold there
askev(k) :- ask(k,R).
final(k+1) :- nonempty(k), not nonempty(k+1), not askev(k).
ctx(R,k) :- final(k), pgoal(R).
:- final(k), pgoal(R), not ctrue(R,k).

% ---------------------------------------------------------------------------- horizon
% solve.py deepens the horizon h: stop(h+1) demands a finished branch within h ticks (a
% complete plan or a question); trunc(h+1) demands a branch still running after h ticks,
% whose cost so far bounds every plan it leads to from below (the optimality proof).
#external stop(k+1).
#external trunc(k+1).
:- stop(k+1), nonempty(k+1).
:- trunc(k+1), not nonempty(k+1).

#program horizon(h).
% the work left (the complete solve at h, cur(h), of a branch that asks nothing): every entry
% of the list before tick K still takes at least its fewest ticks (fewest/2, the translator's
% bound), and ticks K..h are all there is. The sum cuts a branch as soon as its list outgrows
% the horizon, not when it reaches it; a question ends a branch early (anyask(h) exempts it).
anyask(h) :- ask(K,R), K <= h.
:- cur(h), not anyask(h), K = 1..h, #sum{ M,P,G : ltask(K,P,G), fewest(G,M) } > h + 1 - K.
% leftwork(h,P,M): the entry at height P of the list of a branch still running after h takes
% at least M ticks (trunc(h+1)). solve.py sums them from the truncated solve's model to guess
% the next horizon; they bound nothing, so any value is sound (docs/architecture.md,
% "Horizons"). Not a #sum here: the sum's every possible value was an atom and a rule of its
% own (16 k atoms in Satellite p02 at 52 ticks, and its searches 1-4 s slower).
leftwork(h,P,M) :- trunc(h+1), ltask(h+1,P,G), fewest(G,M).
