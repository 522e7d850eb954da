"""The procedural reference planner: HATP's depth-first Tree_develop searched exhaustively
(search.py), with its own independence analysis of sibling subtasks (commute.py). It shares
the model, the options and the result type with the ASP planner and nothing else, so that a
disagreement between the two finds a bug."""
