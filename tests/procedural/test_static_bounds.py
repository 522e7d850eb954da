"""The procedural planner keeps the bounds that do not depend on the initial values
(bounds.py `DomainBounds.static_bounds`) for the domains it planned last: a domain that differs
only in its initial values reuses them, any other domain computes its own, and the plan is the
one a fresh computation gives."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import translator.procedural.bounds as bounds_module
from translator.procedural import solve
from translator.frontend.load import load_scenario
from translator.model import InitialValue
from translator.options import PlanOptions
from translator.plan import to_json

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def _plan(domain):
    out = to_json(solve(domain, PlanOptions()))
    out.pop("stats")
    return out


def test_other_initial_values_reuse_the_bounds_and_plan_as_fresh():
    domain, _ = load_scenario((str(SCENARIOS / "clean_table_6_1.hatp"),))
    bounds_module._STATIC_BOUNDS.clear()
    first = _plan(domain)
    assert len(bounds_module._STATIC_BOUNDS) == 1
    (sources, bounds), = bounds_module._STATIC_BOUNDS.values()
    assert sources[0] is domain.methods and sources[1] is domain.actions
    # HERAKLES_HUMAN told where the black tape is: the same methods and actions, another state
    told = dataclasses.replace(domain, initial=domain.initial + (
        InitialValue("BLACK_TAPE", "isIn", "HERAKLES_HUMAN", "=", "BLUE_TRASHBIN"),))
    second = _plan(told)
    assert second != first                                # no information needed now
    assert len(bounds_module._STATIC_BOUNDS) == 1                # the entry served the new state
    bounds_module._STATIC_BOUNDS.clear()
    assert _plan(told) == second                          # as a fresh computation plans it
    assert _plan(domain) == first


def test_another_domain_gets_its_own_bounds():
    bounds_module._STATIC_BOUNDS.clear()
    a, _ = load_scenario((str(SCENARIOS / "clean_table_6_1.hatp"),))
    b, _ = load_scenario((str(SCENARIOS / "clean_table_7.hatp"),))
    _plan(a)
    _plan(b)
    entries = list(bounds_module._STATIC_BOUNDS.values())
    assert len(entries) == 2
    assert entries[0][0][1] is a.actions and entries[1][0][1] is b.actions
    # an equal copy of a's methods is not a's: it is computed again, never served another's
    copy = dataclasses.replace(a, methods=tuple(dataclasses.replace(m) for m in a.methods))
    _plan(copy)
    assert len(bounds_module._STATIC_BOUNDS) == 3
