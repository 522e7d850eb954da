"""The ASP planner: the domain as facts, the fixed encodings, clingo solving."""
