"""The ASP planner against the procedural planner on random well-formed domains
(tests/strategies.py): the same report, and for plans the same objective (S22); every ASP plan
replays with the independent validator."""

from __future__ import annotations

from hypothesis import given, settings

from translator.asp.solve import solve as asp_solve
from translator.procedural import solve as proc_solve
import translator.validator.validate as validate_module

import strategies


def _examples(n: int) -> int:
    return max(5, min(n, settings.default.max_examples))


@settings(max_examples=_examples(25))
@given(strategies.domains_with_rules(), strategies.plan_options())
def test_asp_agrees_with_procedural(domain, options):
    a = asp_solve(domain, options)
    p = proc_solve(domain, options)
    text = strategies.describe(domain)
    assert a.report == p.report, text
    if a.report in ("OK", "QUESTION") and a.optimal and p.optimal:
        assert a.objective == p.objective, text
    if a.report != "NO_PLAN":
        assert validate_module.validate(domain, a, options) == [], text
