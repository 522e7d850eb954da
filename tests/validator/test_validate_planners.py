"""Both planners' results on every scenario, replayed by the validator (a third implementation
of docs/semantics.md), and the `compare` report."""

from __future__ import annotations

import glob
import json
import os

import pytest

from plan_fixtures import make_domain, ok_result
from translator.frontend import load as frontend
from translator.asp.solve import solve as asp_solve
from translator.options import PlanOptions
from translator.plan import to_json
from translator.procedural import solve as procedural_solve
from translator.validator.plan_json import result_from_json
from translator.validator.validate import validate

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENARIOS = sorted(glob.glob(os.path.join(ROOT, "scenarios", "*.hatp")))


def load(path):
    costs = path[:-5] + "_costs.py"
    domain, _ = frontend.load_scenario((path,), costs=costs if os.path.exists(costs) else None)
    return domain


def planner(name):
    return {"asp": asp_solve, "procedural": procedural_solve}[name]


_RESULTS: dict = {}


def solved(path, name):
    """Each planner runs once per scenario (the machine is shared)."""
    if (path, name) not in _RESULTS:
        domain = load(path)
        _RESULTS[(path, name)] = (domain, planner(name)(domain, PlanOptions()))
    return _RESULTS[(path, name)]


@pytest.mark.parametrize("name", ["procedural", "asp"])
@pytest.mark.parametrize("path", SCENARIOS, ids=os.path.basename)
def test_planner_results_validate(path, name):
    domain, result = solved(path, name)
    assert validate(domain, result) == []
    # what the JSON output says is just as valid once read back
    back = result_from_json(domain, json.loads(json.dumps(to_json(result))))
    assert validate(domain, back) == []


@pytest.mark.parametrize("path", SCENARIOS, ids=os.path.basename)
def test_planners_agree_on_report_and_objective(path):
    _, a = solved(path, "asp")
    _, b = solved(path, "procedural")
    assert a.report == b.report
    assert [(p, float(v)) for p, v in a.objective] == [(p, float(v)) for p, v in b.objective]


def _fake(monkeypatch, asp_result, proc_result):
    import translator.asp.solve as asp_mod
    import translator.procedural as proc_mod
    monkeypatch.setattr(asp_mod, "solve", lambda d, o=None: asp_result)
    monkeypatch.setattr(proc_mod, "solve", lambda d, o=None: proc_result)


def test_compare_agreeing_results(monkeypatch):
    from translator.validator.compare import compare_planners
    _fake(monkeypatch, ok_result(), ok_result())
    text, agree = compare_planners(make_domain(), PlanOptions())
    assert agree
    assert text.count("validation: valid") == 2
    assert "agree: yes, same report OK and same objective; the same plan" in text
    assert "1 [information] GiveInfo(JIDO, HERAKLES, BLACK_TAPE, isIn)  [0-2]" in text


def test_compare_disagreeing_and_invalid_results(monkeypatch):
    from translator.validator.compare import compare_planners
    worse = ok_result()
    worse.objective = [(2, 3), (1, 18)]
    _fake(monkeypatch, worse, ok_result())
    text, agree = compare_planners(make_domain(), PlanOptions())
    assert not agree
    assert "objectives differ ([[2, 3], [1, 18]] vs [[2, 3], [1, 17]])" in text
    assert "the asp result is invalid" in text and "validation: INVALID, 1 problem(s)" in text


def test_compare_real_planners_on_a_small_scenario():
    path = os.path.join(ROOT, "scenarios", "handover.hatp")
    from translator.validator.compare import compare_planners
    text, agree = compare_planners(load(path), PlanOptions())
    assert agree, text
    assert "== asp ==" in text and "== procedural ==" in text


@pytest.mark.parametrize("path", SCENARIOS, ids=os.path.basename)
def test_removing_or_repeating_a_communication_is_rejected(path):
    from plan_fixtures import duplicate, renumber_without
    domain, result = solved(path, "procedural")
    comms = [p.id for p in result.primitives if p.communication and result.report == "OK"]
    if not comms:
        pytest.skip("no communication action in this plan")
    for k in comms:
        msgs = validate(domain, renumber_without(result, k))
        assert any("missing communication" in m for m in msgs), msgs
        msgs = validate(domain, duplicate(result, k))
        assert any("extra communication" in m for m in msgs), msgs
