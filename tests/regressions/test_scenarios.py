"""The hand-worked optimum of every scenario, for both planners (scenarios/*.hatp).

Each expected value below is worked out by hand from docs/semantics.md in the comment at the
top of the scenario file (and summarised in docs/scenarios.md); none is copied from a planner's
output. Every result must also pass the validator: `validate(domain, result, options) == []`.

The planners are imported inside the tests, so that a planner that is missing or broken fails
only its own tests.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import pytest

from translator.model import AttrName
from translator.options import PlanOptions

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
PLANNERS = ("asp", "procedural")

J, H = "JIDO", "HERAKLES"
JR, HH = "JIDO_ROBOT", "HERAKLES_HUMAN"
PINK = "PINK_TRASHBIN"


def planner(name: str):
    if name == "asp":
        from translator.asp.solve import solve
    else:
        from translator.procedural import solve
    return solve


def load(name: str, costs: Optional[str] = None):
    from translator.frontend.load import load_scenario
    domain, _warnings = load_scenario((str(SCENARIOS / name),),
                                      costs=str(SCENARIOS / costs) if costs else None)
    return domain


def run(name: str, planner_name: str, options: PlanOptions = PlanOptions(),
        costs: Optional[str] = None):
    domain = load(name, costs)
    return domain, planner(planner_name)(domain, options)


def objective(result) -> list[tuple[int, object]]:
    return [(int(p), v) for p, v in result.objective]


def assert_valid(domain, result, options: PlanOptions = PlanOptions()) -> None:
    from translator.validator.validate import validate
    problems = validate(domain, result, options)
    assert problems == [], "\n".join(problems)


# name -> the hand-worked optimum. steps: the unique optimal sequential plan (None when several
# plans are optimal); makespan: from the schedule S21 of that plan.
CASES = {
    "figure3.hatp": dict(
        report="OK", objective=[(1, 1)], cost=1, makespan=1,
        steps=[("PickObject", (J, "WHITE_TAPE"))]),
    "fetch_deliver.hatp": dict(
        costs="fetch_deliver_costs.py", report="OK", objective=[(1, 19)], cost=19, makespan=16,
        steps=[("SayGoingOut", (J,)),
               ("Travelto", (J, "SHELF1")),
               ("CheckScan", (J, "SHELF1")),
               ("Pick", (J, "LOTR_TAPE")),
               ("SayGoingOut", (J,)),
               ("Travelto", (J, "SOFA")),
               ("Handover", (J, "LOTR_TAPE", H))]),
    "second_decomposition.hatp": dict(
        report="OK", objective=[(1, 4)], cost=4, makespan=3,
        steps=[("Unlock", (J, "DOOR1")), ("Push", (J, "DOOR1"))]),
    "select_later_candidate.hatp": dict(
        report="OK", objective=[(1, 3)], cost=3, makespan=2,
        steps=[("FetchCup", (J, "CUP_B")), ("GiveCup", (J, "CUP_B", H))]),
    "recursion.hatp": dict(
        report="OK", objective=[(1, 6)], cost=6, makespan=9,
        steps=[("Carry", (J, item, "STORE", "DEST")) for item in ("ITEM1", "ITEM3", "ITEM4")]),
    "clean_table_6_1.hatp": dict(
        report="OK", objective=[(1, 7)], cost=7, makespan=4,
        steps=[("GiveInformationAbout", (JR, HH, "BLACK_TAPE", AttrName("isIn"))),
               ("PickObject", (HH, "BLACK_TAPE")),
               ("ThrowObject", (HH, "BLACK_TAPE", PINK)),
               ("PickObject", (JR, "GREY_TAPE")),
               ("ThrowObject", (JR, "GREY_TAPE", PINK))]),
    "clean_table_6_2.hatp": dict(
        report="QUESTION", objective=[(1, 1)], cost=1, makespan=1,
        steps=[("AskForInformation", (JR, HH, "BLACK_TAPE", AttrName("isIn")))]),
    # six root-task orders, all optimal: the actions are checked as a multiset
    "clean_table_7.hatp": dict(
        report="OK", objective=[(1, 14)], cost=14, makespan=None, steps=None,
        multiset=[("PickObject", (JR, "WHITE_TAPE")),
                  ("GiveObject", (JR, "WHITE_TAPE", HH)),
                  ("ThrowObject", (HH, "WHITE_TAPE", PINK)),
                  ("ForceInformation", (JR, HH, "GREY_TAPE", AttrName("isBehind"))),
                  ("PickObject", (HH, "GREY_TAPE")),
                  ("ThrowObject", (HH, "GREY_TAPE", PINK)),
                  ("GiveInformationAbout", (JR, HH, "BLACK_TAPE", None)),
                  ("PickObject", (HH, "BLACK_TAPE")),
                  ("ThrowObject", (HH, "BLACK_TAPE", PINK))]),
    "first_domain.hatp": dict(
        report="QUESTION", objective=[(1, 1)], cost=1, makespan=1,
        steps=[("Ask", ("ROBOT", "HUMAN", "CUP", AttrName("isOn")))]),
    "question_in_select.hatp": dict(
        report="QUESTION", objective=[(1, 1)], cost=1, makespan=1,
        steps=[("AskForInformation", (J, "BOB", "KEY", AttrName("isIn")))]),
    "question_after_hiding.hatp": dict(
        report="QUESTION", objective=[(1, 1)], cost=1, makespan=1,
        steps=[("AskForInformation", (J, "BOB", "KEY", AttrName("isIn")))]),
    "copresence.hatp": dict(
        report="OK", objective=[(1, 5)], cost=5, makespan=3,
        steps=[("GiveInformationAbout", (J, "ANNA", "TAPE", AttrName("isIn"))),
               ("LookAt", ("ANNA", "TAPE")),
               ("LookAt", ("BOB", "TAPE")),
               ("GiveInformationAbout", (J, "CARL", "TAPE", AttrName("isIn"))),
               ("LookAt", ("CARL", "TAPE"))]),
    # social rules on (their "off" side is in tests/regressions/test_social_rules.py)
    "wasted_time.hatp": dict(
        report="OK", objective=[(1, 9)], cost=9, makespan=9,
        steps=[("Pick", (H, "BLACK_TAPE")),
               ("Throw", (H, "BLACK_TAPE", "BIN")),
               ("PutDown", (J, "SPONGE")),
               ("Pick", (J, "GREY_TAPE")),
               ("Give", (J, "GREY_TAPE", H)),
               ("Throw", (H, "GREY_TAPE", "BIN")),
               ("Pick", (J, "SPONGE")),
               ("Wipe", (J, "TABLE"))]),
    "effort_balancing.hatp": dict(
        report="OK", objective=[(1, 8)], cost=7, makespan=1,
        steps=[("Store", (H, "BOOK1", "SHELF")), ("Store", (J, "BOOK2", "SHELF"))]),
    "handover.hatp": dict(
        report="OK", objective=[(1, 4)], cost=4, makespan=3,
        steps=[("Pick", (J, "MUG")), ("Handover", (J, "MUG", H))]),
}


def test_every_scenario_file_has_a_case():
    files = {p.name for p in SCENARIOS.glob("*.hatp")}
    assert files == set(CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_scenario_loads(name):
    domain = load(name, CASES[name].get("costs"))
    assert domain.problem is not None and domain.problem.tasks


@pytest.mark.parametrize("name", sorted(CASES))
def test_cli_check_accepts_the_scenario(name):
    from click.testing import CliRunner
    from cli import main
    args = ["check", str(SCENARIOS / name)]
    if CASES[name].get("costs"):
        args += ["--costs", str(SCENARIOS / CASES[name]["costs"])]
    outcome = CliRunner().invoke(main, args)
    assert outcome.exit_code == 0, outcome.output


@pytest.mark.parametrize("planner_name", PLANNERS)
@pytest.mark.parametrize("name", sorted(CASES))
def test_hand_worked_optimum(name, planner_name):
    case = CASES[name]
    domain, result = run(name, planner_name, costs=case.get("costs"))
    assert result.report == case["report"]
    assert result.planner == planner_name
    assert result.optimal is True
    assert objective(result) == case["objective"]
    assert result.cost == case["cost"]
    if case["steps"] is not None:
        assert result.steps() == case["steps"]
    if case.get("multiset") is not None:
        assert sorted(map(repr, result.steps())) == sorted(map(repr, case["multiset"]))
    if case["makespan"] is not None:
        assert result.makespan == case["makespan"]
    assert [p.step for p in result.primitives] == list(range(1, len(result.primitives) + 1))
    assert_valid(domain, result)


# ------------------------------------------------------------------ scenario-specific details

@pytest.mark.parametrize("planner_name", PLANNERS)
def test_second_decomposition_uses_alternative_1(planner_name):
    domain, result = run("second_decomposition.hatp", planner_name)
    [open_door] = [c for c in result.compounds if c.name == "OpenDoor"]
    assert open_door.method == 1
    assert open_door.parameters == (J, "DOOR1")


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_select_later_candidate_is_not_the_first_nor_the_filtered_one(planner_name):
    domain, result = run("select_later_candidate.hatp", planner_name)
    cups = {p.parameters[1] for p in result.primitives}
    assert cups == {"CUP_B"}
    assert [p.cost for p in result.primitives] == [2, 1]


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_recursion_tree(planner_name):
    domain, result = run("recursion.hatp", planner_name)
    moves = sorted((c for c in result.compounds if c.name == "MoveAll"), key=lambda c: c.id)
    # pre-order: the root, then each recursive call; the last one's goal holds
    assert [c.method for c in moves] == [0, 0, 0, None]
    assert moves[-1].children == []
    assert result.root == [moves[0].id]


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_recursion_beyond_the_step_bound_has_no_plan(planner_name):
    # 3 Carry steps are needed; with max_steps = 2 no plan exists (S17). The depth bound is
    # set apart (it defaults to max_steps, and the recursion reaches depth 4).
    domain, result = run("recursion.hatp", planner_name, PlanOptions(max_steps=2, max_depth=10))
    assert result.report == "NO_PLAN"
    assert result.primitives == []
    # and the bound 3 is enough
    domain, result = run("recursion.hatp", planner_name, PlanOptions(max_steps=3, max_depth=10))
    assert result.report == "OK" and result.cost == 6


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_fetch_deliver_costs_and_durations_come_from_the_module(planner_name):
    domain, result = run("fetch_deliver.hatp", planner_name, costs="fetch_deliver_costs.py")
    by_name = {}
    for p in result.primitives:
        by_name.setdefault(p.name, []).append(p)
    assert [p.cost for p in by_name["Travelto"]] == [6, 6]          # costFn(3) = 6
    assert [tuple(p.duration) for p in by_name["Travelto"]] == [(2, 4), (2, 4)]
    assert [p.cost for p in by_name["SayGoingOut"]] == [pytest.approx(0.5)] * 2
    assert by_name["Handover"][0].cost == 3                          # costFn(1) + 1
    assert tuple(by_name["Handover"][0].duration) == (1, 3)
    # SELECTONCE takes JIDO, the first robot, not the closer PR2
    assert all("PR2" not in p.agents for p in result.primitives)
    # the schedule is a chain on the hi durations
    assert [(p.begin, p.end) for p in result.primitives] == [
        (0, 1), (1, 5), (5, 6), (6, 8), (8, 9), (9, 13), (13, 16)]
    assert result.streams["JIDO"] == [1, 2, 3, 4, 5, 6, 7]
    assert result.streams["HERAKLES"] == [7]


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_figure3_plans_without_belief_management(planner_name):
    domain, result = run("figure3.hatp", planner_name)
    assert domain.myself is None
    assert all(p.communication is None for p in result.primitives)
    assert result.streams == {"JIDO": [1]}


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_copresence_the_bystander_hears_the_information(planner_name):
    domain, result = run("copresence.hatp", planner_name)
    assert [p.communication for p in result.primitives] == [
        "information", None, None, "information", None]
    # BOB's LookAt reads his belief, written by the information to ANNA (co-presence effect)
    assert any(l.source == 1 and l.target == 3 and "TAPE(BOB).isIn" in l.variables
               for l in result.links)
    assert [(p.begin, p.end) for p in result.primitives] == [
        (0, 1), (1, 2), (1, 2), (1, 2), (2, 3)]


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_recursion_depth_bound_counts_the_goal_skipped_call(planner_name):
    # S17: the depth check comes before the goal. The last MoveAll (its goal holds) is at
    # depth 4, so max_depth = 3 leaves no plan, max_depth = 4 is enough.
    domain, result = run("recursion.hatp", planner_name, PlanOptions(max_depth=3))
    assert result.report == "NO_PLAN"
    domain, result = run("recursion.hatp", planner_name, PlanOptions(max_depth=4))
    assert result.report == "OK" and result.cost == 6
    assert_valid(domain, result, PlanOptions(max_depth=4))


def test_validator_rejects_the_recursion_plan_beyond_the_depth_bound():
    # The hand-worked plan, replayed under max_depth = 3: its 4th MoveAll is beyond the bound
    # (S17), so the validator must object. Uses the procedural planner to build the tree.
    from translator.validator.validate import validate
    domain, result = run("recursion.hatp", "procedural", PlanOptions(max_depth=4))
    assert result.steps() == CASES["recursion.hatp"]["steps"]
    assert validate(domain, result, PlanOptions(max_depth=3)) != []


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_question_in_select_asks_the_first_agent_who_knows_then_plans(planner_name):
    from translator.driver import run_rounds
    domain = load("question_in_select.hatp")
    single = planner(planner_name)(domain, PlanOptions())
    assert (single.question.agent, single.question.entity, single.question.attribute) == (
        "BOB", "KEY", "isIn")
    result = run_rounds(domain, planner_name, PlanOptions(), interactive=False, max_rounds=5,
                        echo=lambda s: None)
    assert [r["report"] for r in result.rounds] == ["QUESTION", "OK"]
    assert result.rounds[0]["question"] == {"agent": "BOB", "entity": "KEY", "attribute": "isIn"}
    assert result.report == "OK"
    assert result.steps() == [("OpenDrawer", (J, "DRAWER2")), ("Take", (J, "KEY"))]
    assert objective(result) == [(1, 3)] and result.cost == 3 and result.makespan == 2
    assert all(p.communication is None for p in result.primitives)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_a_question_asked_again_after_its_answer_stops_the_rounds(planner_name):
    # HideKey makes KEY.isIn unknown to myself again in every round (S12 plans again from
    # the initial state), so the second round asks the same question: the driver stops there
    # instead of asking it until the round limit
    from translator.driver import run_rounds
    domain = load("question_after_hiding.hatp")
    lines: list[str] = []
    result = run_rounds(domain, planner_name, PlanOptions(), interactive=False, max_rounds=5,
                        echo=lines.append)
    assert [r["report"] for r in result.rounds] == ["QUESTION", "QUESTION"]
    asked = {"agent": "BOB", "entity": "KEY", "attribute": "isIn"}
    assert [r["question"] for r in result.rounds] == [asked, asked]
    assert result.rounds[0]["answer"] == "DRAWER2" and "answer" not in result.rounds[1]
    assert result.report == "QUESTION"
    assert any(line.startswith("stopped: round 1 answered this question") for line in lines)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_the_same_variable_asked_of_another_agent_stops_the_rounds_too(planner_name):
    # ANNA hides the key (a plain-target write: myself and the participant ANNA no longer
    # know); BOB and CARL know. Round 1 asks BOB, the first who knows, who then holds the
    # answer, not `known`; round 2 asks CARL about the same variable, which the answer of
    # round 1 could not keep known either: the rounds stop there
    from translator.driver import run_rounds
    from translator.frontend.parser import parse_hatp
    text = (SCENARIOS / "question_after_hiding.hatp").read_text().replace(
        "K(myself).isIn = unknown; K(ANNA).isIn = unknown; K(H).isIn = known;",
        "K(myself).isIn = unknown;").replace(
        "BOB = new Agent;", "BOB = new Agent;\n  CARL = new Agent;").replace(
        "KEY.isIn = DRAWER1;", "KEY.isIn = DRAWER1; KEY(BOB).isIn = known; KEY(CARL).isIn = known;"
    ).replace("1: HideKey(BOB, KEY);", "1: HideKey(ANNA, KEY);")
    domain = parse_hatp(text, "hiding_from_myself.hatp")
    result = run_rounds(domain, planner_name, PlanOptions(), interactive=False, max_rounds=5,
                        echo=lambda s: None)
    assert [r["question"]["agent"] for r in result.rounds] == ["BOB", "CARL"]
    assert [r["report"] for r in result.rounds] == ["QUESTION", "QUESTION"]
    assert "answer" not in result.rounds[1]


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_fetch_deliver_with_the_task_on_the_command_line(planner_name):
    import json
    from click.testing import CliRunner
    from cli import main
    outcome = CliRunner().invoke(main, [
        "solve", str(SCENARIOS / "fetch_deliver.hatp"),
        "--costs", str(SCENARIOS / "fetch_deliver_costs.py"),
        "--task", "Bring(LOTR_TAPE, HERAKLES)", "--planner", planner_name, "--format", "json"])
    assert outcome.exit_code == 0, outcome.output
    data = json.loads(outcome.stdout)
    assert data["report"] == "OK" and data["objective"] == [[1, 19]] and data["makespan"] == 16
    assert [t["name"] for t in data["tasks"] if t["primitive"]] == [
        name for name, _ in CASES["fetch_deliver.hatp"]["steps"]]


def test_fetch_deliver_without_the_costs_module_is_a_clear_error():
    from click.testing import CliRunner
    from cli import main
    outcome = CliRunner().invoke(main, ["solve", str(SCENARIOS / "fetch_deliver.hatp"),
                                        "--planner", "procedural"])
    assert outcome.exit_code == 2
    assert "costFn" in outcome.output or "durationFn" in outcome.output
    assert "Traceback" not in outcome.output
