% ============================================================================ nested repeats
% A compound task G expanded again, inside itself and from the same state, whose inner
% expansion ends in the state the outer one ends in, is redundant: the outer G could have
% been decomposed as the inner one was, in fewer ticks, with no more actions
% (docs/semantics.md, "Nested repeats"). Such branches are cut. They are what a left
% recursion with a free parameter (Transport's `get_to -> get_to, drive`) produces when it
% drives round a cycle, and what the solver otherwise finds out only at the horizon.
% The translator emits nestable(G,D) (G can be on its own leftmost path again after at most
% D expansions) and gmod(G,V) (the variables G's subtree can write) only where the cut keeps
% an optimal plan: no belief management, no social rule, no negative cost.
%
% The list is a stack (decomposition.lp), so an entry is tracked by how many entries are at
% or above its height: an expansion into M subtasks adds M-1, a pop takes one, and the
% entry is done when the count reaches 0. Counts, unlike heights, stay small: only entries
% at most nestwin below the front are followed, which keeps this to a few atoms per tick
% (the cut is then not made for a repeat deeper in the list: fewer cuts, never a wrong one).
% nestwin is the translator's constant (facts.py, NEST_WINDOW).

#program step(k).
% lrec(k,R,G,D): G was expanded D ticks before tick k, with no action since; R entries are
% at or above the height it had (its subtree's, still running)
lrec(k+1,M,G,1)     :- frontc(k,G), nestable(G,_), chlen(k,M), M > 0, M <= nestwin.
lrec(k+1,R+S,G,D+1) :- lrec(k,R,G,D), nestable(G,Dm), D < Dm, not act(k), shift(k,S),
                       R+S > 0, R+S <= nestwin.
% nin(k,Q,G): G is expanded again at tick k, Q entries above the outer G's height (the
% inner one is the outer one's descendant: the outer's subtree still runs)
nin(k,R-1,G) :- lrec(k,R,G,_), frontc(k,G), chlen(k,_).
% iop(k,I,Q,G): the inner G still runs before tick k, with I entries at or above its height;
% iend(k,Q,G): it is done before tick k (the outer has Q entries left)
iop(k+1,M,Q,G)   :- nin(k,Q,G), chlen(k,M), M > 0, M <= nestwin.
iend(k+1,Q,G)    :- nin(k,Q,G), chlen(k,0).
iop(k+1,I+S,Q,G) :- iop(k,I,Q,G), shift(k,S), I+S > 0, I+S <= nestwin.
iend(k+1,Q,G)    :- iop(k,I,Q,G), shift(k,S), I+S = 0.
% an inner G done together with the outer one (Q = 0) ends where it does
:- iend(k,0,G).
% oop(k,O,Q,G): the outer G still runs before tick k, O entries at or above its height;
% oend(k,Q,G): it is done before tick k
oop(k+1,Q+S,Q,G) :- iend(k,Q,G), Q > 0, shift(k,S), Q+S > 0, Q+S <= nestwin.
oend(k+1,Q,G)    :- iend(k,Q,G), Q > 0, shift(k,S), Q+S = 0.
oop(k+1,O+S,Q,G) :- oop(k,O,Q,G), shift(k,S), O+S > 0, O+S <= nestwin.
oend(k+1,Q,G)    :- oop(k,O,Q,G), shift(k,S), O+S = 0.
% the state of G's variables when the inner G is done, carried while the outer one runs
refv(k+1,Q,Q,V,X) :- iend(k+1,Q,G), Q > 0, gmod(G,V), believes(M,V,X,k+1), myself(M).
refm(k+1,Q,Q,V,X) :- iend(k+1,Q,G), Q > 0, gmod(G,V), bmember(M,V,X,k+1), myself(M).
refv(k+1,O+S,Q,V,X) :- refv(k,O,Q,V,X), O > 0, shift(k,S), O+S >= 0, O+S <= nestwin.
refm(k+1,O+S,Q,V,X) :- refm(k,O,Q,V,X), O > 0, shift(k,S), O+S >= 0, O+S <= nestwin.
% when the outer G is done: the branch is cut unless some variable of G differs
differs(k,Q) :- oend(k,Q,G), gmod(G,V), believes(M,V,X,k), myself(M), not refv(k,0,Q,V,X).
differs(k,Q) :- oend(k,Q,G), refv(k,0,Q,V,X), myself(M), not believes(M,V,X,k).
differs(k,Q) :- oend(k,Q,G), gmod(G,V), bmember(M,V,X,k), myself(M), not refm(k,0,Q,V,X).
differs(k,Q) :- oend(k,Q,G), refm(k,0,Q,V,X), myself(M), not bmember(M,V,X,k).
:- oend(k,Q,G), not differs(k,Q).
