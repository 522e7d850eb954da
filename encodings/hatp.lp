% ============================================================================ manifest
% The encodings of HATP-ASP, in the order the planner reads them. translator/asp/solve/program.py
% takes its list of files from the #include lines of this file (and nothing else from it), so
% a file not named here is not part of the planner. The facts of a scenario are the part of
% `hatp translate`'s output before "% ---- encodings/"; clingo reads them with this file as
% `clingo facts.lp encodings/hatp.lp`, which grounds the parts `base` only: the planner
% grounds `step(k)` tick by tick and `horizon(h)` itself (docs/architecture.md).
#include "conditions.lp".
#include "state.lp".
#include "decomposition.lp".
#include "symmetry.lp".
#include "reduction.lp".
#include "beliefs.lp".
#include "questions.lp".
#include "schedule.lp".
#include "penalties.lp".
#include "social.lp".
#include "objective.lp".
#include "heuristic.lp".
#include "nesting.lp".
#include "show.lp".
