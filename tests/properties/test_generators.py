"""bench/generate.py's families each write their own domain: the generators share text (the
communication actions) but not their HTN blocks, and every generated scenario passes check
and plans on both planners."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from translator.frontend.load import load_scenario
from translator.options import PlanOptions

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))
import generate  # noqa: E402


def _load(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    domain, _ = load_scenario((str(path),))
    return domain


def test_each_family_has_its_own_actions(tmp_path):
    actions = {
        "clean-table": {a.name for a in _load(tmp_path, "ct.hatp", generate.clean_table(3)).actions},
        "fetch-deliver": {a.name for a in _load(tmp_path, "fd.hatp", generate.fetch_deliver(3, 2)).actions},
        "fetch": {a.name for a in _load(tmp_path, "f.hatp", generate.fetch(3)).actions},
    }
    assert {"PickObject", "ThrowObject"} <= actions["clean-table"]
    assert "Travelto" in actions["fetch-deliver"] and "Carry" not in actions["fetch-deliver"]
    assert "Carry" in actions["fetch"] and "Travelto" not in actions["fetch"]


def test_a_generated_fetch_deliver_plans_alike_on_both_planners(tmp_path):
    from translator.asp.solve import solve as asp_solve
    from translator.procedural import solve as procedural_solve
    from translator.validator.validate import validate
    domain = _load(tmp_path, "fd.hatp", generate.fetch_deliver(2, 1, seed=1))
    options = PlanOptions(max_steps=12)
    asp, procedural = asp_solve(domain, options), procedural_solve(domain, options)
    assert asp.report == procedural.report == "OK"
    assert asp.optimal and procedural.optimal
    assert asp.objective == procedural.objective
    assert validate(domain, asp, options) == []
