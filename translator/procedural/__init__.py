"""The procedural reference planner: HATP's depth-first Tree_develop searched exhaustively, with
its own independence analysis of sibling subtasks. It shares the model, the options and the
result type with the ASP planner and nothing else, so that a disagreement between the two
finds a bug. `solve(domain, options)` plans once; `Planner(domain, options).run()` is the
same with the search's state at hand.

docs/semantics.md (S1..S26) written as a program, one module per job:
  values.py      S4, S5, S23 the undefined value, structural equality, exact numbers
  world.py       S1-S3, S9 static facts derived once from the Domain; states, the initial one
  evaluation.py  S4-S10 terms and conditions with their reads; whom a question asks
  effects.py     S16, S19 executing an action, what it reads and writes
  scorer.py      S19-S22 the plan so far, its schedule, links and objective, incrementally
  bounds.py      the lower bounds and facts known before the search starts
  linearize.py   S13, S14.3 the orders of a task list, with the partial-order reduction
  commute.py     which ground sibling subtasks commute (docs/semantics.md, S25)
  planner.py     S10-S18 the search: decomposition, binding, execution, branch and bound
  result.py      the best plan or question as a PlanResult (canonical ids, streams, links)
"""

from .planner import Planner, solve

__all__ = ["Planner", "solve"]
