"""The paper's clean-the-table experiments (sections 6.1, 6.2 and 7), for both planners.

What the paper reports, and what docs/semantics.md (S10-S16) makes of our domain, worked out
by hand in the comments of scenarios/clean_table_*.hatp:
  6.1  the first action is an information from the robot to the human about BLACK_TAPE's isIn;
       then the human takes the black tape to the pink bin while the robot takes the grey
       tape there, in two parallel streams;
  6.2  the robot does not know where the black tape is, the human does: the first plan is a
       single question; once answered (world block), the plan is complete and needs no
       communication;
  7    exactly two communication actions: an information about BLACK_TAPE with attribute
       NULL, a contradiction about GREY_TAPE's position (isBehind); the human throws the three
       tapes, the robot gives him the white one.
"""

from __future__ import annotations

import dataclasses
from collections import Counter
from pathlib import Path

import pytest

from translator.model import AttrName, InitialValue
from translator.options import PlanOptions

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
PLANNERS = ("asp", "procedural")
JR, HH = "JIDO_ROBOT", "HERAKLES_HUMAN"
PINK = "PINK_TRASHBIN"


def planner(name: str):
    if name == "asp":
        from translator.asp.solve import solve
    else:
        from translator.procedural import solve
    return solve


def load(name: str):
    from translator.frontend.load import load_scenario
    domain, _warnings = load_scenario((str(SCENARIOS / name),))
    return domain


def assert_valid(domain, result, options: PlanOptions = PlanOptions()) -> None:
    from translator.validator.validate import validate
    problems = validate(domain, result, options)
    assert problems == [], "\n".join(problems)


def comms(result):
    return [p for p in result.primitives if p.communication is not None]


def index_of(result, name, params):
    hits = [i for i, p in enumerate(result.primitives) if p.name == name and p.parameters == params]
    assert len(hits) == 1, f"{name}{params} occurs {len(hits)} times in {result.steps()}"
    return hits[0]


def precedes(result, a_id: int, b_id: int) -> bool:
    """In the schedule (S21), a_id ends before b_id begins."""
    prims = {p.id: p for p in result.primitives}
    return prims[a_id].end <= prims[b_id].begin


# ------------------------------------------------------------------ 6.1 unknown for the human

@pytest.mark.parametrize("planner_name", PLANNERS)
def test_6_1_information_first_then_two_streams(planner_name):
    domain = load("clean_table_6_1.hatp")
    result = planner(planner_name)(domain, PlanOptions())
    assert result.report == "OK"
    first = result.primitives[0]
    assert first.name == "GiveInformationAbout"
    assert first.communication == "information"
    assert first.parameters == (JR, HH, "BLACK_TAPE", AttrName("isIn"))
    assert set(first.agents) == {JR, HH}
    assert len(comms(result)) == 1
    # the human takes the black tape to the pink bin, the robot the grey one
    assert result.steps()[1:] == [
        ("PickObject", (HH, "BLACK_TAPE")),
        ("ThrowObject", (HH, "BLACK_TAPE", PINK)),
        ("PickObject", (JR, "GREY_TAPE")),
        ("ThrowObject", (JR, "GREY_TAPE", PINK)),
    ]
    # two streams, the information in both
    assert result.streams[JR] == [1, 4, 5]
    assert result.streams[HH] == [1, 2, 3]
    # in parallel: the robot's pick starts when the information ends, with the human's pick
    by_step = {p.step: p for p in result.primitives}
    assert (by_step[1].begin, by_step[1].end) == (0, 1)
    assert by_step[2].begin == 1 and by_step[4].begin == 1
    assert result.makespan == 4
    # the information feeds the human's pick (a causal link on his belief of BLACK_TAPE.isIn)
    assert any(l.source == 1 and l.target == 2 for l in result.links)
    assert objective_of(result) == [(1, 7)] and result.cost == 7
    assert_valid(domain, result)


def objective_of(result):
    return [(int(p), v) for p, v in result.objective]


# ------------------------------------------------------------------ 6.2 unknown for the robot

@pytest.mark.parametrize("planner_name", PLANNERS)
def test_6_2_first_plan_is_a_single_question(planner_name):
    domain = load("clean_table_6_2.hatp")
    result = planner(planner_name)(domain, PlanOptions())
    assert result.report == "QUESTION"
    assert len(result.primitives) == 1
    [ask] = result.primitives
    assert ask.name == "AskForInformation"
    assert ask.communication == "question"
    assert ask.parameters == (JR, HH, "BLACK_TAPE", AttrName("isIn"))
    assert result.question is not None
    assert (result.question.agent, result.question.entity, result.question.attribute) == (
        HH, "BLACK_TAPE", "isIn")
    assert result.root == [ask.id]
    assert objective_of(result) == [(1, 1)] and result.cost == 1
    assert result.penalties == {}
    assert_valid(domain, result)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_6_2_after_the_answer_the_plan_is_complete_without_communication(planner_name):
    # The answer by hand (S12): myself's and the human's BLACK_TAPE.isIn = BLUE_TRASHBIN.
    domain = load("clean_table_6_2.hatp")
    answered = dataclasses.replace(domain, initial=domain.initial + (
        InitialValue("BLACK_TAPE", "isIn", JR, "=", "BLUE_TRASHBIN"),
        InitialValue("BLACK_TAPE", "isIn", HH, "=", "BLUE_TRASHBIN")))
    result = planner(planner_name)(answered, PlanOptions())
    assert result.report == "OK"
    assert comms(result) == []
    assert result.steps() == [
        ("PickObject", (HH, "BLACK_TAPE")),
        ("ThrowObject", (HH, "BLACK_TAPE", PINK)),
        ("PickObject", (JR, "GREY_TAPE")),
        ("ThrowObject", (JR, "GREY_TAPE", PINK)),
    ]
    assert objective_of(result) == [(1, 6)] and result.cost == 6
    assert result.streams[HH] == [1, 2] and result.streams[JR] == [3, 4]
    assert result.makespan == 3
    assert_valid(answered, result)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_6_2_driver_question_answer_replan(planner_name):
    from translator.driver import run_rounds
    domain = load("clean_table_6_2.hatp")
    result = run_rounds(domain, planner_name, PlanOptions(), interactive=False, max_rounds=5,
                        echo=lambda s: None)
    assert len(result.rounds) == 2
    first, last = result.rounds
    assert first["report"] == "QUESTION"
    assert first["question"] == {"agent": HH, "entity": "BLACK_TAPE", "attribute": "isIn"}
    assert first["answer"] == "BLUE_TRASHBIN"
    assert [tuple(x) for x in first["objective"]] == [(1, 1)]
    assert last["report"] == "OK"
    assert result.report == "OK"
    assert comms(result) == []
    assert [p.name for p in result.primitives] == [
        "PickObject", "ThrowObject", "PickObject", "ThrowObject"]
    assert objective_of(result) == [(1, 6)] and result.cost == 6


# ------------------------------------------------------------------ 7 a more complete scenario

@pytest.mark.parametrize("planner_name", PLANNERS)
def test_7_exactly_two_communications_and_the_human_throws_everything(planner_name):
    domain = load("clean_table_7.hatp")
    result = planner(planner_name)(domain, PlanOptions())
    assert result.report == "OK"
    got = Counter((p.name, p.parameters, p.communication) for p in comms(result))
    assert got == Counter({
        ("GiveInformationAbout", (JR, HH, "BLACK_TAPE", None), "information"): 1,
        ("ForceInformation", (JR, HH, "GREY_TAPE", AttrName("isBehind")), "contradiction"): 1,
    })
    # the human throws the three tapes
    throws = [p for p in result.primitives if p.name == "ThrowObject"]
    assert sorted(p.parameters for p in throws) == sorted(
        (HH, tape, PINK) for tape in ("BLACK_TAPE", "GREY_TAPE", "WHITE_TAPE"))
    # the robot picks the white tape and gives it to him; he picks the two others
    picks = sorted(p.parameters for p in result.primitives if p.name == "PickObject")
    assert picks == sorted([(JR, "WHITE_TAPE"), (HH, "GREY_TAPE"), (HH, "BLACK_TAPE")])
    assert [p.parameters for p in result.primitives if p.name == "GiveObject"] == [
        (JR, "WHITE_TAPE", HH)]
    # each communication comes immediately before the human's pick of its tape (S15)
    info = index_of(result, "GiveInformationAbout", (JR, HH, "BLACK_TAPE", None))
    assert result.primitives[info + 1].parameters == (HH, "BLACK_TAPE")
    assert result.primitives[info + 1].name == "PickObject"
    contra = index_of(result, "ForceInformation", (JR, HH, "GREY_TAPE", AttrName("isBehind")))
    assert result.primitives[contra + 1].name == "PickObject"
    assert result.primitives[contra + 1].parameters == (HH, "GREY_TAPE")
    # the robot's pick and give of the white tape come before the human's throw of it
    give = index_of(result, "GiveObject", (JR, "WHITE_TAPE", HH))
    throw_white = index_of(result, "ThrowObject", (HH, "WHITE_TAPE", PINK))
    assert give < throw_white
    assert precedes(result, result.primitives[give].id, result.primitives[throw_white].id)
    assert len(result.primitives) == 9
    assert objective_of(result) == [(1, 14)] and result.cost == 14
    assert_valid(domain, result)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_7_json_marks_the_communication_types(planner_name):
    from translator.plan import to_json
    domain = load("clean_table_7.hatp")
    data = to_json(planner(planner_name)(domain, PlanOptions()))
    kinds = {(t["name"], tuple(t["parameters"])): t["communication"]
             for t in data["tasks"] if t["primitive"] and t["communication"]}
    assert kinds == {
        ("GiveInformationAbout", (JR, HH, "BLACK_TAPE", "NULL")): "information",
        ("ForceInformation", (JR, HH, "GREY_TAPE", "isBehind")): "contradiction",
    }


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_6_1_cli_json(planner_name):
    import json
    from click.testing import CliRunner
    from cli import main
    outcome = CliRunner().invoke(main, ["solve", str(SCENARIOS / "clean_table_6_1.hatp"),
                                        "--planner", planner_name, "--format", "json"])
    assert outcome.exit_code == 0, outcome.output
    data = json.loads(outcome.stdout)
    assert data["report"] == "OK" and data["planner"] == planner_name
    assert data["objective"] == [[1, 7]] and data["cost"] == 7
    first = next(t for t in data["tasks"] if t["primitive"] and t["step"] == 1)
    assert first["name"] == "GiveInformationAbout"
    assert first["communication"] == "information"
    assert first["parameters"] == [JR, HH, "BLACK_TAPE", "isIn"]
    assert data["streams"] == {JR: [1, 4, 5], HH: [1, 2, 3]}
    assert data["makespan"] == 4


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_6_2_cli_run_ends_with_the_complete_plan(planner_name):
    import json
    from click.testing import CliRunner
    from cli import main
    outcome = CliRunner().invoke(main, ["run", str(SCENARIOS / "clean_table_6_2.hatp"),
                                        "--planner", planner_name, "--format", "json"])
    assert outcome.exit_code == 0, outcome.output
    data = json.loads(outcome.stdout)
    assert data["report"] == "OK" and data["objective"] == [[1, 6]]
    assert [r["report"] for r in data["rounds"]] == ["QUESTION", "OK"]
    assert all(t["communication"] is None for t in data["tasks"] if t["primitive"])


# ------------------------------------------------------------------ Table 1, the other rows

def _variant(tmp_path, name: str, old: str, new: str):
    from translator.frontend.load import load_scenario
    text = (SCENARIOS / name).read_text()
    assert text.count(old) == 1
    path = tmp_path / name
    path.write_text(text.replace(old, new))
    domain, _warnings = load_scenario((str(path),))
    return domain


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_6_1_with_a_wrong_belief_gives_a_contradiction(planner_name, tmp_path):
    # The human believes the black tape is in the pink bin (myself: the blue one): Table 1
    # row v / v' -> ForceInformation (cost 2, duration 2) instead of the information.
    # Cost 2 + 2 + 1 + 2 + 1 = 8; schedule 1 [0,2], 2 [2,4], 3 [4,5], 4 [2,4], 5 [4,5].
    domain = _variant(tmp_path, "clean_table_6_1.hatp",
                      "\n  BLACK_TAPE(HERAKLES_HUMAN).isIn = unknown;\n",
                      "\n  BLACK_TAPE(HERAKLES_HUMAN).isIn = PINK_TRASHBIN;\n")
    result = planner(planner_name)(domain, PlanOptions())
    assert result.report == "OK"
    assert result.steps()[0] == ("ForceInformation", (JR, HH, "BLACK_TAPE", AttrName("isIn")))
    assert result.primitives[0].communication == "contradiction"
    assert len(comms(result)) == 1
    assert objective_of(result) == [(1, 8)] and result.cost == 8
    assert result.makespan == 5
    assert_valid(domain, result)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_6_2_when_nobody_knows_there_is_no_plan(planner_name, tmp_path):
    # S10: the variable is unknown to myself and nobody has `known`: every branch must pick
    # the black tape, so no branch has a plan (and there is no question to ask).
    domain = _variant(tmp_path, "clean_table_6_2.hatp",
                      "\n  BLACK_TAPE(HERAKLES_HUMAN).isIn = known;\n",
                      "\n  BLACK_TAPE(HERAKLES_HUMAN).isIn = unknown;\n")
    result = planner(planner_name)(domain, PlanOptions())
    assert result.report == "NO_PLAN"
    assert result.primitives == [] and result.question is None
