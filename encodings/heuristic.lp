% ============================================================================ heuristic
% Search order (clasp's domain heuristic; solve.py sets --heuristic=Domain). It changes which
% branch the solver tries first, never which branches exist or what they cost.
#program step(k).
% like the depth-first planner: decide for a decomposition (rather than against one) and for
% the written order of its subtasks. A solver that sets choose/2 false first spends its time
% on assignments in which no branch reaches the horizon (the truncated solve) or ends.
#heuristic choose(k,P) : reach(k,P), full(P). [1,true]
#heuristic lin(k,J,J) : choose(k,P), dsub(P,J,_). [1,true]
