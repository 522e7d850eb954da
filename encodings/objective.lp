% ============================================================================ objective (S11, S22)
% A complete plan is always preferred to a question (the level above every rule's priority);
% a complete plan costs the sum of its actions' costs at priority 1, a question plan the
% question action's cost. Weights are in the objective unit of the translator (S23).
% Part check(h) is ground once after the last tick, so asked/0 is known there.
#program check(h).
asked :- ask(_,_).
:~ asked, top(T). [1@T, asked]
:~ occurs(K,G), cost(G,C), not asked. [C@1, K]
:~ qaction(K,G), cost(G,C). [C@1, K, question]
