"""HATP-ASP: a human-aware HTN task planner with belief management, compiled to clingo.

Modules, one job each: model (the typed scenario), errors, parser (HATP text), hddl (HDDL text),
frontend (format detection and loading), checks (static checks), printer (model back to HATP),
costs (cost functions), asp/ (compiling to facts and solving with clingo), procedural (the
depth-first reference planner), validate (replaying a plan), output (text, JSON, HDDL, pictures),
driver (question, answer, re-plan).
"""
