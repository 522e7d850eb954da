"""Both planners on one scenario, side by side (`python cli.py compare`).

`compare_planners(domain, options) -> (text, agree)` runs the ASP planner
(translator.asp.solve.solve) and the procedural one (translator.procedural.solve), validates
both results with translator.validator.validate, and prints for each: the sequential plan, the objective,
the time and the validation result; then whether they agree.

`agree` is True when both planners ran, gave the same report and the same objective vector
(priority by priority), and both results are valid. The plans themselves may differ when
several plans tie on the objective (or, for QUESTION, several questions cost the same): that is
reported, and is not a disagreement.
"""

from __future__ import annotations

import time
from fractions import Fraction
from typing import Any, Optional

from ..model import Domain
from ..options import PlanOptions
from ..presentation.output import action_label, num
from ..plan import PlanResult
from .validate import validate


def _objective(r: PlanResult) -> list[tuple[int, Fraction]]:
    return [(p, Fraction(str(v)) if isinstance(v, float) else Fraction(v)) for p, v in r.objective]


def _run(name: str, domain: Domain, options: PlanOptions):
    started = time.perf_counter()
    try:
        if name == "asp":
            from ..asp.solve import solve
        else:
            from ..procedural import solve
    except ImportError as exc:
        return None, 0.0, f"planner not available: {exc}"
    try:
        result = solve(domain, options)
    except Exception as exc:             # a crash is a finding, reported as such
        return None, time.perf_counter() - started, f"{type(exc).__name__}: {exc}"
    return result, time.perf_counter() - started, None


def _section(name: str, result: Optional[PlanResult], elapsed: float, error: Optional[str],
             problems: list[str]) -> list[str]:
    out = [f"== {name} ==  ({elapsed:.3f} s)"]
    if result is None:
        out.append(f"  failed: {error}")
        return out
    out.append(f"  report: {result.report}" + ("" if result.optimal else " (optimality not proven)"))
    if result.report != "NO_PLAN":
        out.append("  objective: [" + ", ".join(f"[{p}, {num(v)}]" for p, v in result.objective) + "]"
                   + f"  cost {num(result.cost)}"
                   + ("  penalties " + ", ".join(f"{k} {num(v)}" for k, v in result.penalties.items())
                      if result.penalties else "")
                   + f"  makespan {num(result.makespan)}")
        out.append(f"  plan ({len(result.primitives)} steps):")
        for p in result.primitives:
            out.append(f"    {p.step:>3} {action_label(p)}  [{num(p.begin)}-{num(p.end)}]")
    if result.stats:
        out.append("  stats: " + ", ".join(f"{k} {v}" for k, v in result.stats.items()))
    if problems:
        out.append(f"  validation: INVALID, {len(problems)} problem(s):")
        out += [f"    - {m}" for m in problems]
    else:
        out.append("  validation: valid")
    return out


def compare_planners(domain: Domain, options: PlanOptions = PlanOptions()) -> tuple[str, bool]:
    runs: dict[str, Any] = {}
    lines: list[str] = []
    for name in ("asp", "procedural"):
        result, elapsed, error = _run(name, domain, options)
        problems = validate(domain, result, options) if result is not None else []
        runs[name] = (result, problems)
        lines += _section(name, result, elapsed, error, problems)
        lines.append("")
    a, pa = runs["asp"]
    b, pb = runs["procedural"]
    if a is None or b is None:
        lines.append("agree: NO (a planner did not return a result)")
        return "\n".join(lines), False
    reasons = []
    if a.report != b.report:
        reasons.append(f"reports differ ({a.report} vs {b.report})")
    elif _objective(a) != _objective(b):
        reasons.append("objectives differ ([" + ", ".join(f"[{p}, {num(v)}]" for p, v in a.objective)
                       + "] vs [" + ", ".join(f"[{p}, {num(v)}]" for p, v in b.objective) + "])")
    if pa:
        reasons.append("the asp result is invalid")
    if pb:
        reasons.append("the procedural result is invalid")
    if not (a.optimal and b.optimal) and reasons:
        reasons.append("note: a planner did not prove optimality (time limit?), so the objectives may differ")
    same_plan = a.steps() == b.steps()
    if not reasons:
        tie = "the same plan" if same_plan else \
            "different plans of equal objective (a tie: both are optimal)"
        lines.append(f"agree: yes, same report {a.report} and same objective; {tie}")
        return "\n".join(lines), True
    lines.append("agree: NO: " + "; ".join(reasons))
    if not same_plan:
        lines.append("the sequential plans differ")
    return "\n".join(lines), False
