% ============================================================================ objective (S11, S22)
% A complete plan is always preferred to a question (level top+1); among questions the least
% costly question action (level top, above every rule's priority); then the costs of the
% actions at priority 1 plus the penalties per priority (social.lp). For a question branch the
% lower levels only break ties: the result reports the question action's cost alone (S11).
% Weights are in the objective unit of the translator (S23).
#program step(k).
:~ ask(k,_), top(T). [1@T+1, asked]
:~ qaction(k,G), cost(G,C), top(T). [C@T, question]
:~ occurs(k,G), cost(G,C). [C@1, k]

#program horizon(h).
% the work left of a branch the proof solve cuts after h ticks (trunc(h+1), solve.py): each
% entry of its list will still cost at least its least cost (leastcost/2, the translator's
% bound: preconditions ignored, communication actions only add), so its cost so far plus
% these bounds every plan it leads to from below. Without them the cut branch looked cheaper
% than the plan found and the horizon grew (ct5u: 19 -> 21 ticks).
% The action the front runs at tick h+1 (ground, and not cut) already counts by its cost:
% its entry counts no more (counted twice, a cut branch looked dearer than it is, and a
% cheaper plan past h was missed: tests/cases/front_runs_at_the_cut.hatp).
ran(h+1,P) :- trunc(h+1), lfront(h+1,P,G), occurs(h+1,G).
:~ trunc(h+1), ltask(h+1,P,G), leastcost(G,C), not ran(h+1,P). [C@1, left, P, G]
