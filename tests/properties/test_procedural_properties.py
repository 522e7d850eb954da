"""Properties of the procedural planner on random well-formed domains (tests/strategies.py):
every result replays with the independent validator, the optimum is no worse than the first
plan or any plan found under a time limit, and switching a rule off never raises the optimum
of the remaining objective."""

from __future__ import annotations

import dataclasses

from hypothesis import given, settings

from translator.options import PlanOptions
from translator.procedural import solve
import translator.validator.validate as validate_module

import strategies


def _examples(n: int) -> int:
    return max(5, min(n, settings.default.max_examples))


@settings(max_examples=_examples(40))
@given(strategies.domains_with_rules(), strategies.plan_options())
def test_results_replay(domain, options):
    result = solve(domain, options)
    assert result.planner == "procedural" and result.optimal
    assert validate_module.validate(domain, result, options) == []


@settings(max_examples=_examples(25))
@given(strategies.domains_with_rules(), strategies.plan_options())
def test_first_plan_is_no_better_than_the_optimum(domain, options):
    best = solve(domain, options)
    first = solve(domain, dataclasses.replace(options, first=True))
    assert first.report == best.report
    if best.report == "OK":
        assert first.optimal is False
        assert validate_module.validate(domain, first, options) == []
        assert tuple(v for _, v in best.objective) <= tuple(v for _, v in first.objective)


@settings(max_examples=_examples(25))
@given(strategies.domains_with_rules(), strategies.plan_options())
def test_plans_ignore_switched_off_rules(domain, options):
    names = frozenset(r.name for r in domain.social_rules)
    plain = solve(domain, dataclasses.replace(options, disabled_rules=names))
    assert plain.penalties == {}
    if plain.report == "OK":
        assert [p for p, _ in plain.objective] == [1]
        # without rules the optimum is the cheapest plan: no plan with rules is cheaper
        full = solve(domain, options)
        assert full.report == "OK" and plain.cost <= full.cost
