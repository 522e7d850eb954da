"""HATP-ASP: a human-aware HTN task planner with belief management, compiled to clingo.

The package is a pipeline; each stage is a subpackage and they share only the modules at
this level.

  frontend/      HATP and HDDL text -> the checked model (parser, HDDL reader, static checks,
                 loading, the model printed back as HATP text)
  asp/           the ASP planner: the model as facts, the fixed encodings, clingo solving
  procedural/    the procedural reference planner (the paper's depth-first search)
  validator/     replaying a plan: the independent recomputation of the semantics, and both
                 planners compared side by side
  presentation/  what a user reads: the text table, the HDDL plan, the streams picture, the
                 summary of `hatp check`
  service/       `hatp serve`: plans over HTTP from warm programs
  sweep/         `hatp sweep`: belief studies over many configurations
  cache/         the private directory the caches keep their files in

Shared by every stage: model (the typed scenario, the contract between the stages), errors
(the positioned error), options (the planning options), plan (the result type both planners
return), costs (cost and duration functions), progress (progress lines on long runs) and
driver (question, answer, re-plan, for either planner).
"""
