% ============================================================================ objective (S11, S22)
% A complete plan is always preferred to a question (level top+1); among questions the least
% costly question action (level top, above every rule's priority); then the costs of the
% actions at priority 1 plus the penalties per priority (social.lp). For a question branch the
% lower levels only break ties: the result reports the question action's cost alone (S11).
% Weights are in the objective unit of the translator (S23).
#program step(k).
:~ ask(k,_), top(T). [1@T+1, asked]
:~ qaction(k,G), cost(G,C), top(T). [C@T, question]
:~ occurs(k,G), cost(G,C), not prepaid(k). [C@1, k]

% costs paid in advance (prepay, asp/translate/costs.py: no cost negative, not --first):
% each entry of the task list is charged its least cost (leastcost/2) when it is made: the
% roots' at the start (rootcost/1), a decomposition's subtasks when it is chosen, less the
% least cost of the task they replace (dextra/2, never negative). An action taken from the
% list was paid for then; an inserted communication action is charged when it occurs. Over a
% complete plan the charges add up to its actions' costs; along a branch to its cost so far
% plus the least cost of its list, a lower bound that only grows, so the optimization cuts a
% branch as soon as it reaches the best plan's cost instead of when its actions do. A branch
% that ends with a question keeps its charges: they only break ties between questions of one
% cost (level 1 is below the levels of the question, S11).
prepaid(k) :- prepay, frontp(k,G), occurs(k,G).
:~ choose(k,P), dextra(P,C). [C@1, k, dec]

#program base.
:~ rootcost(C). [C@1, roots]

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
% With costs paid in advance the list is paid for already (above).
:~ trunc(h+1), ltask(h+1,P,G), leastcost(G,C), not ran(h+1,P), not prepay. [C@1, left, P, G]
