"""The procedural planner on the scenarios of scenarios/, loaded with the front end: the plans
worked out by hand in each scenario's header comment."""

from __future__ import annotations

from pathlib import Path

import pytest

from translator.frontend import load as frontend
from translator.model import AttrName
from translator.options import PlanOptions
from translator.procedural import solve
from translator.validator.validate import validate

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def load(name, costs=None):
    costs_path = str(SCENARIOS / costs) if costs else None
    domain, _ = frontend.load_scenario((str(SCENARIOS / name),), costs=costs_path)
    return domain


def steps(result):
    return [(p.name,) + tuple(v.name if isinstance(v, AttrName) else v for v in p.parameters)
            for p in result.primitives]


def checked(domain, options=PlanOptions()):
    result = solve(domain, options)
    assert validate(domain, result, options) == []
    return result


def test_clean_table_6_1_information():
    r = checked(load("clean_table_6_1.hatp"))
    assert r.report == "OK" and r.optimal
    assert steps(r) == [
        ("GiveInformationAbout", "JIDO_ROBOT", "HERAKLES_HUMAN", "BLACK_TAPE", "isIn"),
        ("PickObject", "HERAKLES_HUMAN", "BLACK_TAPE"),
        ("ThrowObject", "HERAKLES_HUMAN", "BLACK_TAPE", "PINK_TRASHBIN"),
        ("PickObject", "JIDO_ROBOT", "GREY_TAPE"),
        ("ThrowObject", "JIDO_ROBOT", "GREY_TAPE", "PINK_TRASHBIN")]
    assert r.primitives[0].communication == "information"
    assert r.cost == 7 and r.objective == [(1, 7)]
    assert r.streams == {"JIDO_ROBOT": [1, 4, 5], "HERAKLES_HUMAN": [1, 2, 3]}
    assert [(p.begin, p.end) for p in r.primitives] == [(0, 1), (1, 3), (3, 4), (1, 3), (3, 4)]
    assert r.makespan == 4
    assert [(c.id, c.children) for c in r.compounds] == [(6, [1, 2, 3]), (7, [4, 5])]
    assert r.root == [6, 7]


def test_clean_table_6_2_question():
    r = checked(load("clean_table_6_2.hatp"))
    assert r.report == "QUESTION"
    assert steps(r) == [("AskForInformation", "JIDO_ROBOT", "HERAKLES_HUMAN", "BLACK_TAPE",
                         "isIn")]
    assert r.objective == [(1, 1)] and r.penalties == {}
    assert (r.question.agent, r.question.entity, r.question.attribute) == \
        ("HERAKLES_HUMAN", "BLACK_TAPE", "isIn")


def test_clean_table_7_contradiction_and_null_information():
    r = checked(load("clean_table_7.hatp"))
    assert r.report == "OK" and r.cost == 14 and r.objective == [(1, 14)]
    comms = [(p.communication,) + s for p, s in zip(r.primitives, steps(r)) if p.communication]
    assert sorted(comms) == [
        ("contradiction", "ForceInformation", "JIDO_ROBOT", "HERAKLES_HUMAN", "GREY_TAPE",
         "isBehind"),
        ("information", "GiveInformationAbout", "JIDO_ROBOT", "HERAKLES_HUMAN", "BLACK_TAPE",
         None)]
    assert len(r.primitives) == 9
    # each communication action comes immediately before the human's pick of its tape
    for i, p in enumerate(r.primitives):
        if p.communication:
            nxt = r.primitives[i + 1]
            assert nxt.name == "PickObject" and nxt.parameters[1] == p.parameters[2]


def test_recursion():
    d = load("recursion.hatp")
    r = checked(d)
    assert [s[:2] for s in steps(r)] == [("Carry", "JIDO"), ("Carry", "JIDO"), ("Carry", "JIDO")]
    assert [s[2] for s in steps(r)] == ["ITEM1", "ITEM3", "ITEM4"]
    assert r.objective == [(1, 6)] and r.makespan == 9
    assert [c.method for c in r.compounds] == [0, 0, 0, None]
    assert checked(d, PlanOptions(max_steps=2)).report == "NO_PLAN"


def test_second_decomposition():
    r = checked(load("second_decomposition.hatp"))
    assert steps(r) == [("Unlock", "JIDO", "DOOR1"), ("Push", "JIDO", "DOOR1")]
    assert r.objective == [(1, 4)] and r.compounds[0].method == 1 and r.makespan == 3


def test_select_later_candidate():
    r = checked(load("select_later_candidate.hatp"))
    assert steps(r) == [("FetchCup", "JIDO", "CUP_B"), ("GiveCup", "JIDO", "CUP_B", "HERAKLES")]
    assert r.objective == [(1, 3)] and r.makespan == 2


def test_wasted_time():
    d = load("wasted_time.hatp")
    r = checked(d, PlanOptions(disabled_rules=frozenset({"wastedTime"})))
    assert r.objective == [(1, 8)] and r.penalties == {} and r.makespan == 9
    assert [s[0] for s in steps(r)] == ["Pick", "Throw", "Wipe", "PutDown", "Pick", "Give",
                                        "Throw"]
    r = checked(d)
    assert r.objective == [(1, 9)] and r.penalties == {"wastedTime": 0} and r.makespan == 9
    assert [s[0] for s in steps(r)] == ["Pick", "Throw", "PutDown", "Pick", "Give", "Throw",
                                        "Pick", "Wipe"]


def test_effort_balancing():
    d = load("effort_balancing.hatp")
    r = checked(d, PlanOptions(disabled_rules=frozenset({"effortBalancing"})))
    assert steps(r) == [("Store", "JIDO", "BOOK1", "SHELF"), ("Store", "JIDO", "BOOK2", "SHELF")]
    assert r.objective == [(1, 6)] and r.penalties == {}
    r = checked(d)
    assert steps(r) == [("Store", "HERAKLES", "BOOK1", "SHELF"),
                        ("Store", "JIDO", "BOOK2", "SHELF")]
    assert r.cost == 7 and r.objective == [(1, 8)] and r.penalties == {"effortBalancing": 1}
    assert r.makespan == 1


def test_handover_undesirable_sequence():
    d = load("handover.hatp")
    r = checked(d, PlanOptions(disabled_rules=frozenset({"placeThenPick"})))
    assert [s[0] for s in steps(r)] == ["Pick", "Place", "Pick"] and r.objective == [(1, 3)]
    r = checked(d)
    assert [s[0] for s in steps(r)] == ["Pick", "Handover"]
    assert r.objective == [(1, 4)] and r.penalties == {"placeThenPick": 0}


@pytest.mark.parametrize("name", sorted(p.name for p in SCENARIOS.glob("*.hatp")))
def test_every_scenario_plans_and_validates(name):
    costs = name.replace(".hatp", "_costs.py")
    d = load(name, costs if (SCENARIOS / costs).exists() else None)
    r = checked(d)
    assert r.report in ("OK", "QUESTION", "NO_PLAN") and r.planner == "procedural"
