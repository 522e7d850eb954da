% ============================================================================ nested repeats
% A compound task G expanded again, inside itself and from the same state, whose inner
% expansion ends in the state the outer one ends in, is redundant: the outer G could have
% been decomposed as the inner one was, in fewer ticks, with no more actions
% (docs/semantics.md, "Nested repeats"). Such branches are cut. They are what a left
% recursion with a free parameter (Transport's `get_to -> get_to, drive`) produces when it
% drives round a cycle, and what the solver otherwise finds out only at the horizon.
% The translator emits nestable(G,D) (G can be on its own leftmost path again after at most
% D expansions) only where the cut keeps an optimal plan: no belief management, no social
% rule, no negative cost; and not for --first, where a repeat is a plan too and the cut
% only slowed the search. Only the variables written between the two ends are compared.
%
% The list is a stack (decomposition.lp), so an entry is tracked by how many entries are at
% or above its height: an expansion into M subtasks adds M-1, a pop takes one, and the
% entry is done when the count reaches 0. Counts, unlike heights, stay small: only entries
% at most nestwin below the front are followed, which keeps this to a few atoms per tick
% (the cut is then not made for a repeat deeper in the list: fewer cuts, never a wrong one).
% nestwin is the translator's constant (asp/translate/nesting.py, NEST_WINDOW).

#program step(k).
% lrec(k,R,G,D): G was expanded D ticks before tick k, with no action since; R entries are
% at or above the height it had (its subtree's, still running)
lrec(k+1,M,G,1)     :- frontc(k,G), nestable(G,Dm), chlen(k,M), M > 0, M <= nestwin.
lrec(k+1,R+S,G,D+1) :- lrec(k,R,G,D), nestable(G,Dm), D < Dm, not act(k), shift(k,S),
                       R+S > 0, R+S <= nestwin.
% nin(k,Q,G): G is expanded again at tick k, Q entries above the outer G's height (the
% inner one is the outer one's descendant: the outer's subtree still runs)
nin(k,R-1,G) :- lrec(k,R,G,D), frontc(k,G), chlen(k,M).
% iop(k,I,Q,G): the inner G still runs before tick k, with I entries at or above its height;
% iend(k,Q,G): it is done before tick k (the outer has Q entries left)
iop(k+1,M,Q,G)   :- nin(k,Q,G), chlen(k,M), M > 0, M <= nestwin.
iend(k+1,Q,G)    :- nin(k,Q,G), chlen(k,0).
iop(k+1,I+S,Q,G) :- iop(k,I,Q,G), shift(k,S), I+S > 0, I+S <= nestwin.
iend(k+1,Q,G)    :- iop(k,I,Q,G), shift(k,S), I+S = 0.
% an inner G done together with the outer one (Q = 0) ends where it does
:- iend(k,0,G).
% orun(k,O,G): the outer G still runs before tick k, O entries at or above its height, and
% is followed since its first inner G was done (a later inner one is not followed: fewer
% cuts, and one record per outer entry); oend(k,G): the outer G is done before tick k
ocar(k+1,O+S,G) :- orun(k,O,G), shift(k,S), O+S > 0, O+S <= nestwin.
orun(k,O,G) :- ocar(k,O,G).
orun(k,Q,G) :- iend(k,Q,G), Q > 0, not ocar(k,Q,G).
oend(k+1,G) :- orun(k,O,G), shift(k,S), O+S = 0.
% what changed since: dirty(k,O,V) variable V was written while the outer ran; its value
% when the inner G was done is the one before its first write (oldv for an atom, oldm for a
% set's members: without belief management a set's status is always elems; myself's). All
% three are carried only while the outer is followed, so a record never outlives it.
first(k,O,V)  :- orun(k,O,G), written(k,M,V), myself(M), not dirty(k,O,V).
dirty(k+1,O+S,V) :- orun(k,O,G), written(k,M,V), myself(M), shift(k,S), O+S >= 0.
dirty(k+1,O+S,V) :- dirty(k,O,V), orun(k,O,G), shift(k,S), O+S >= 0.
oldv(k+1,O+S,var(E,A),X) :- first(k,O,var(E,A)), hasattr(E,A,atom), believes(M,var(E,A),X,k), myself(M),
                            shift(k,S), O+S >= 0.
oldm(k+1,O+S,V,X) :- first(k,O,V), bmember(M,V,X,k), myself(M), shift(k,S), O+S >= 0.
oldv(k+1,O+S,V,X) :- oldv(k,O,V,X), orun(k,O,G), shift(k,S), O+S >= 0.
oldm(k+1,O+S,V,X) :- oldm(k,O,V,X), orun(k,O,G), shift(k,S), O+S >= 0.
% when the outer G is done: the branch is cut unless a variable written since differs
differs(k) :- oend(k,G), dirty(k,0,var(E,A)), hasattr(E,A,atom), believes(M,var(E,A),X,k), myself(M),
              not oldv(k,0,var(E,A),X).
differs(k) :- oend(k,G), oldv(k,0,V,X), myself(M), not believes(M,V,X,k).
differs(k) :- oend(k,G), dirty(k,0,V), bmember(M,V,X,k), myself(M), not oldm(k,0,V,X).
differs(k) :- oend(k,G), oldm(k,0,V,X), myself(M), not bmember(M,V,X,k).
:- oend(k,G), not differs(k).
