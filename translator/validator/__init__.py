"""The validator: the third implementation of docs/semantics.md (S1..S26), independent of both
planners (it imports neither), and both planners run side by side. A disagreement between it
and a planner is a bug in one of the three.

Modules, each of one job, the later ones built on the earlier:
  values.py         BOT (S4), S5's equality, values shown as the messages write them
  state.py          State (one value per variable per agent), Model (the domain's lookups,
                    the initial state, S1, S2, S9)
  evaluate.py       terms and conditions in a state, what they read (S4-S8), the S10 test
  actions.py        an action executed (S16), the communication S15 requires before it
  reasons.py        a communication action's reason recomputed and compared
  objective.py      links, schedule, streams, cost, penalties, objective (S19-S22)
  branch_search.py  every branch of S13-S18, to check QUESTION and NO_PLAN claims
  validate.py       the tree of a result replayed and every report's checks: `validate`
  plan_json.py      a plan's JSON read back with the position of every wrong value:
                    `result_from_json`
  compare.py        both planners run and compared: `compare_planners`

The entry points are imported from their modules (validate.validate,
plan_json.result_from_json, objective.objective_explanation, compare.compare_planners), so
that importing one loads only what it needs."""
