% ============================================================================ reduction
% Partial-order reduction of commuting siblings (docs/semantics.md, S25). commute(P,J,J2):
% subtasks J < J2 of full decomposition P commute (no ordering relates them, neither reads
% or writes what the other writes, no question beneath either, no objective term sees their
% order); rcommute(J,J2) the same for root tasks. Swapping two such adjacent blocks of the
% list gives a plan of the same objective, so of the linearizations equal up to such swaps
% only the least in written order is searched: the one with no adjacent commuting pair out
% of written order. Constraints only, so no loop is added (docs/architecture.md, "Positive
% loops"); without commute facts nothing here is ground (prune.py).

#program base.
% root tasks: commuting J < J2 are never adjacent with J2 first
:- rcommute(J,J2), rlin(J2,I), rlin(J,I+1).

#program step(k).
% the decomposition chosen at tick k: commuting J < J2 never adjacent with J2 first
:- choose(k,P), commute(P,J,J2), lin(k,J2,I), lin(k,J,I+1).
