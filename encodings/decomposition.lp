% ============================================================================ decomposition
% The depth-first progression of the task list (S13-S18), one tick per event: a compound
% expansion, a goal skip, a communication action, an action, or the question that ends the
% branch. ltask(K,P,G): before tick K the task list holds ground task G at position P
% (1 = front); ldep(K,P,D) its depth. The tick of an event is also the id of its tree node.

% ---------------------------------------------------------------------------- root (S13)
% one linearization of the problem's tasks consistent with their orderings
{ rootlin(L) : rootlen(L,_) } = 1.
ltask(1,I,G) :- rootlin(L), rootl(L,I,G).
ldep(1,I,1)  :- rootlin(L), rootl(L,I,_).

front(K,G)  :- tick(K), ltask(K,1,G).
frontc(K,G) :- front(K,G), comp(G).
frontp(K,G) :- front(K,G), prim(G).
nonempty(K) :- ltask(K,_,_).

% ---------------------------------------------------------------------------- bounds (S17)
% a compound task decomposed deeper than maxdepth fails; at most maxsteps actions; the list
% and the ticks never exceed the translator's bounds (horizon, maxlist)
:- frontc(K,_), ldep(K,1,D), D > maxdepth.
:- #count{ K : occurs(K,_) } > maxsteps.
:- ltask(_,P,_), P > maxlist.
:- nonempty(horizon+1).

% ---------------------------------------------------------------------------- compound task (S14)
% 1. the goal: holds -> done with no children; unknown read -> question (or no plan)
hasgoal(G) :- goal(G,_).
qctx(R,K) :- frontc(K,G), goal(G,R).
skip(K)   :- frontc(K,G), goal(G,R), passed(R,K).
expand(K) :- frontc(K,G), not hasgoal(G).
expand(K) :- frontc(K,G), goal(G,R), failed(R,K).
askopt(K,R) :- frontc(K,G), goal(G,R), question(R,K).
branching(K) :- expand(K).
branching(K) :- askopt(K,_).
:- frontc(K,_), not skip(K), not branching(K).

% 2. each alternative in order is a branch: its preconditions, then its bindings.
%    reach(K,P): partial decomposition P is evaluated at K; pass(K,P): it holds so far.
reach(K,P) :- expand(K), front(K,G), alt(G,P,_,_).
qctx(R,K)  :- reach(K,P), alt(_,P,_,R).
pass(K,P)  :- reach(K,P), alt(_,P,_,R), passed(R,K).
askopt(K,R) :- reach(K,P), alt(_,P,_,R), question(R,K).
% SELECT: every candidate whose filter holds is a branch; a question ends only its branch
reach(K,Q) :- pass(K,P), bsel(P,Q,_).
qctx(R,K)  :- reach(K,Q), bsel(_,Q,R).
pass(K,Q)  :- reach(K,Q), bsel(_,Q,R), passed(R,K).
askopt(K,R) :- reach(K,Q), bsel(_,Q,R), question(R,K).
% SELECTONCE / SELECTORDERED: candidates in rank order until the first whose filter holds;
% a question (or a variable nobody knows) on the way ends the alternative's branch
reach(K,Q) :- pass(K,P), bonce(P,Q,1,_).
reach(K,Q) :- reach(K,Q0), bonce(P,Q0,N,R0), failed(R0,K), bonce(P,Q,N+1,_).
qctx(R,K)  :- reach(K,Q), bonce(_,Q,_,R).
pass(K,Q)  :- reach(K,Q), bonce(_,Q,_,R), passed(R,K).
askopt(K,R) :- reach(K,Q), bonce(_,Q,_,R), question(R,K).

% 3. one branch: a full decomposition with one linearization of its subtasks, or a question
1 { choose(K,L) : pass(K,P), full(P), dl(P,L) ; askc(K,R) : askopt(K,R) } 1 :- branching(K).

% ---------------------------------------------------------------------------- list progression
% the subtasks replace the front task, contiguously (S14.3); an executed action or a skipped
% goal pops the front; a communication action keeps it (S15.2: step 1 starts again)
chlen(K,M) :- choose(K,L), dllen(L,M).
ltask(K+1,I,G)   :- choose(K,L), dlsub(L,I,G).
ldep(K+1,I,D+1)  :- chlen(K,M), I = 1..M, ldep(K,1,D).
shift(K,M-1) :- chlen(K,M).
shift(K,-1)  :- skip(K).
shift(K,-1)  :- frontp(K,G), occurs(K,G).
shift(K,0)   :- commtick(K).
ltask(K+1,P+S,G) :- ltask(K,P,G), P > 1, shift(K,S).
ldep(K+1,P+S,D)  :- ldep(K,P,D), P > 1, shift(K,S).
ltask(K+1,1,G)   :- commtick(K), ltask(K,1,G).
ldep(K+1,1,D)    :- commtick(K), ldep(K,1,D).

% ---------------------------------------------------------------------------- primitive task (S15)
% a non-communication action: 1. question check; 2. consistency (beliefs.lp); 3. execution
nca(K,G)   :- frontp(K,G), not comm(G,_).
qctx(R,K)  :- nca(K,G), pre(G,R).
askp(K,R)  :- nca(K,G), pre(G,R), question(R,K).
:- nca(K,G), pre(G,R), blocked(R,K).
checkc(K,G) :- nca(K,G), pre(G,R), not hasunk(R,K).
occurs(K,G) :- checkc(K,G), not commtick(K), pre(G,R), ctrue(R,K).
:- checkc(K,G), not commtick(K), pre(G,R), not ctrue(R,K).
% a communication action given as a task: its preconditions must hold (never a question)
occurs(K,G) :- frontp(K,G), comm(G,_).
ctx(R,K) :- occurs(K,G), pre(G,R).
:- occurs(K,G), comm(G,_), pre(G,R), not ctrue(R,K).

% ---------------------------------------------------------------------------- end (S18)
final(1) :- not nonempty(1).
final(K+1) :- tick(K), nonempty(K), not nonempty(K+1).
ctx(R,K) :- final(K), pgoal(R).
:- final(K), pgoal(R), not ctrue(R,K), not asked.
