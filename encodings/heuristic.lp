% ============================================================================ heuristic
% Search order (clasp's domain heuristic; solve.py sets --heuristic=Domain). It changes which
% branch the solver tries first, never which branches exist or what they cost.
#program step(k).
% like the depth-first planner: decide for a decomposition (rather than against one) and for
% the written order of its subtasks. A solver that sets choose/2 false first spends its time
% on assignments in which no branch reaches the horizon (the truncated solve) or ends.
#heuristic choose(k,P) : reach(k,P), full(P). [1,true]
#heuristic lin(k,J,J) : choose(k,P), dsub(P,J,_). [1,true]
% at an expansion, the decompositions that take the fewest ticks in the task network projected
% onto one variable, from the value it has now (hpref/3 for an atom, hprefm/3 for a set's one
% member; translator/asp/translate/projection.py): tried before any other decomposition. Transport's
% get_to thus drives the shortest way, where the choice of ?l2 was left to clasp's activity.
#heuristic choose(k,P) : reach(k,P), hpref(P,V,X), holds(V,X,k). [2,true]
#heuristic choose(k,P) : reach(k,P), hprefm(P,V,X), hmember(V,X,k). [2,true]
