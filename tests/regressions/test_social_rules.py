"""The three social-rule scenarios, rule on and rule off, for both planners.

Expected plans and objectives are worked out by hand in scenarios/wasted_time.hatp,
scenarios/effort_balancing.hatp and scenarios/handover.hatp (docs/scenarios.md). In each, the
plan that the rule penalises is the cheaper one by action cost (so that it is the unique
optimum with the rule off) and the penalty outweighs the difference (so that the other plan is
the unique optimum with the rule on).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from translator.options import PlanOptions
from translator.plan import PlanResult, Primitive, to_json

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
PLANNERS = ("asp", "procedural")
J, H = "JIDO", "HERAKLES"

ON = PlanOptions()


def off(rule: str) -> PlanOptions:
    return PlanOptions(disabled_rules=frozenset({rule}))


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


def assert_valid(domain, result, options: PlanOptions) -> None:
    from translator.validator.validate import validate
    problems = validate(domain, result, options)
    assert problems == [], "\n".join(problems)


def objective(result):
    return [(int(p), v) for p, v in result.objective]


def penalties_json(result):
    return to_json(result)["penalties"]


# ------------------------------------------------------------------ the hand-worked plans

# wasted_time.hatp, Figure 1: the robot wipes first, the human waits from 2 to 6
FIGURE_1 = [("Pick", (H, "BLACK_TAPE")),
            ("Throw", (H, "BLACK_TAPE", "BIN")),
            ("Wipe", (J, "TABLE")),
            ("PutDown", (J, "SPONGE")),
            ("Pick", (J, "GREY_TAPE")),
            ("Give", (J, "GREY_TAPE", H)),
            ("Throw", (H, "GREY_TAPE", "BIN"))]
# Figure 2: the robot's actions re-ordered, the human does not wait
FIGURE_2 = [("Pick", (H, "BLACK_TAPE")),
            ("Throw", (H, "BLACK_TAPE", "BIN")),
            ("PutDown", (J, "SPONGE")),
            ("Pick", (J, "GREY_TAPE")),
            ("Give", (J, "GREY_TAPE", H)),
            ("Throw", (H, "GREY_TAPE", "BIN")),
            ("Pick", (J, "SPONGE")),
            ("Wipe", (J, "TABLE"))]

ALONE = [("Store", (J, "BOOK1", "SHELF")), ("Store", (J, "BOOK2", "SHELF"))]
SHARED = [("Store", (H, "BOOK1", "SHELF")), ("Store", (J, "BOOK2", "SHELF"))]

PLACE_PICK = [("Pick", (J, "MUG")), ("Place", (J, "MUG", "TABLE")), ("Pick", (H, "MUG"))]
HANDOVER = [("Pick", (J, "MUG")), ("Handover", (J, "MUG", H))]


# ------------------------------------------------------------------ wastedTime (Figures 1, 2)

@pytest.mark.parametrize("planner_name", PLANNERS)
def test_wasted_time_off_the_human_waits(planner_name):
    domain = load("wasted_time.hatp")
    options = off("wastedTime")
    result = planner(planner_name)(domain, options)
    assert result.report == "OK"
    assert result.steps() == FIGURE_1
    assert objective(result) == [(1, 8)] and result.cost == 8
    assert penalties_json(result) == {}
    # the schedule (S21): the human's Give (step 6) starts at 6, after the robot's Wipe,
    # PutDown and Pick; he finished his own throw at 2
    times = {p.step: (p.begin, p.end) for p in result.primitives}
    assert times == {1: (0, 1), 2: (1, 2), 3: (0, 4), 4: (4, 5), 5: (5, 6), 6: (6, 8), 7: (8, 9)}
    assert result.streams[H] == [1, 2, 6, 7]
    assert result.streams[J] == [3, 4, 5, 6]
    assert result.makespan == 9
    assert_valid(domain, result, options)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_wasted_time_on_the_robot_reorders_and_the_wait_is_gone(planner_name):
    domain = load("wasted_time.hatp")
    result = planner(planner_name)(domain, ON)
    assert result.report == "OK"
    assert result.steps() == FIGURE_2
    assert objective(result) == [(1, 9)] and result.cost == 9
    assert penalties_json(result) == {"wastedTime": 0}
    times = {p.step: (p.begin, p.end) for p in result.primitives}
    assert times == {1: (0, 1), 2: (1, 2), 3: (0, 1), 4: (1, 2), 5: (2, 4), 6: (4, 5),
                     7: (4, 5), 8: (5, 9)}
    human = [p for p in result.primitives if H in p.agents]
    busy = sum(p.duration[1] for p in human)
    assert max(p.end for p in human) - min(p.begin for p in human) == busy
    assert_valid(domain, result, ON)


# ------------------------------------------------------------------ effortBalancing

@pytest.mark.parametrize("planner_name", PLANNERS)
def test_effort_balancing_off_one_agent_does_everything(planner_name):
    domain = load("effort_balancing.hatp")
    options = off("effortBalancing")
    result = planner(planner_name)(domain, options)
    assert result.steps() == ALONE
    assert objective(result) == [(1, 6)] and result.cost == 6
    assert penalties_json(result) == {}
    assert result.streams.get(H, []) == []
    assert_valid(domain, result, options)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_effort_balancing_on_the_work_is_shared(planner_name):
    domain = load("effort_balancing.hatp")
    result = planner(planner_name)(domain, ON)
    assert result.steps() == SHARED
    # cost 3 + 4 = 7; efforts HERAKLES 3, JIDO 4: penalty 1 x |4 - 3| = 1
    assert objective(result) == [(1, 8)] and result.cost == 7
    assert penalties_json(result) == {"effortBalancing": 1}
    assert result.streams[H] == [1] and result.streams[J] == [2]
    assert result.makespan == 1
    assert_valid(domain, result, ON)


# ------------------------------------------------------------------ undesirableSequence

@pytest.mark.parametrize("planner_name", PLANNERS)
def test_handover_rule_off_place_then_pick(planner_name):
    domain = load("handover.hatp")
    options = off("placeThenPick")
    result = planner(planner_name)(domain, options)
    assert result.steps() == PLACE_PICK
    assert objective(result) == [(1, 3)] and result.cost == 3
    assert penalties_json(result) == {}
    assert_valid(domain, result, options)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_handover_rule_on_handover(planner_name):
    domain = load("handover.hatp")
    result = planner(planner_name)(domain, ON)
    assert result.steps() == HANDOVER
    assert objective(result) == [(1, 4)] and result.cost == 4
    assert penalties_json(result) == {"placeThenPick": 0}
    [handover] = [p for p in result.primitives if p.name == "Handover"]
    assert set(handover.agents) == {J, H}
    assert_valid(domain, result, ON)


# ------------------------------------------------------------------ the rejected plans' price

def _plan(steps) -> PlanResult:
    return PlanResult(report="OK", planner="hand", primitives=[
        Primitive(id=i + 1, name=n, parameters=tuple(p), agents=(), communication=None,
                  cost=0, duration=(1, 1), step=i + 1) for i, (n, p) in enumerate(steps)])


@pytest.mark.parametrize("name, steps, rule, value", [
    ("wasted_time.hatp", FIGURE_1, "wastedTime", 4),       # waits from 2 to 6
    ("wasted_time.hatp", FIGURE_2, "wastedTime", 0),
    ("effort_balancing.hatp", ALONE, "effortBalancing", 6),  # |6 - 0|
    ("effort_balancing.hatp", SHARED, "effortBalancing", 1),  # |4 - 3|
    ("handover.hatp", PLACE_PICK, "placeThenPick", 4),     # one occurrence x 4
    ("handover.hatp", HANDOVER, "placeThenPick", 0),
])
def test_penalty_of_each_hand_worked_plan_per_the_validator_replay(name, steps, rule, value):
    """Not a planner test: the validator's replay (an independent implementation of S22)
    agrees with the penalties worked out by hand, for the plan the rule rejects too."""
    from translator.validator.objective import objective_explanation
    explain = objective_explanation(load(name), _plan(steps), ON)
    assert {n: v for n, _prio, v, _text in explain} == {rule: value}


# ------------------------------------------------------------------ variants of the files

def _variant(tmp_path, name: str, rules: str):
    """The scenario with its socialrules block replaced by `rules`, loaded from a file."""
    import re
    from translator.frontend.load import load_scenario
    text = (SCENARIOS / name).read_text()
    text, n = re.subn(r"socialrules \{.*?\n\}\n", "socialrules {\n" + rules + "\n}\n", text,
                      flags=re.S)
    assert n == 1
    path = tmp_path / name
    path.write_text(text)
    domain, _warnings = load_scenario((str(path),))
    return domain


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_undesirable_state_also_prefers_the_handover(planner_name, tmp_path):
    # handover.hatp with an undesirableState instead: the mug left on the table. The
    # place-and-pick plan has it in one state (after Place; Pick(HERAKLES) clears isOn):
    # 3 + 4 = 7 against 4 for the handover, which never has it.
    domain = _variant(tmp_path, "handover.hatp",
                      "  undesirableState mugOnTable { MUG.isOn == TABLE; } penalty 4;")
    result = planner(planner_name)(domain, ON)
    assert result.steps() == HANDOVER
    assert objective(result) == [(1, 4)] and penalties_json(result) == {"mugOnTable": 0}
    assert_valid(domain, result, ON)
    options = off("mugOnTable")
    result = planner(planner_name)(domain, options)
    assert result.steps() == PLACE_PICK
    assert objective(result) == [(1, 3)] and penalties_json(result) == {}
    assert_valid(domain, result, options)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_a_weak_rule_at_priority_1_loses_to_the_cost(planner_name, tmp_path):
    # effort_balancing.hatp with weight 0.1 (exact decimals, S23):
    #   JIDO, JIDO 6 + 0.6 = 6.6; JIDO, HERAKLES 8 + 0.4; HERAKLES, JIDO 7 + 0.1; HH 9 + 0.9
    from fractions import Fraction
    domain = _variant(tmp_path, "effort_balancing.hatp",
                      "  effortBalancing { agents JIDO, HERAKLES; weight 0.1; }")
    result = planner(planner_name)(domain, ON)
    assert result.steps() == ALONE
    assert objective(result) == [(1, Fraction(33, 5))] and result.cost == 6
    assert result.penalties == {"effortBalancing": Fraction(3, 5)}
    assert penalties_json(result) == {"effortBalancing": 0.6}
    assert_valid(domain, result, ON)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_the_same_rule_at_priority_2_comes_first(planner_name, tmp_path):
    # priority 2: the differences 0.6 / 0.4 / 0.1 / 0.9 are minimised before the cost
    from fractions import Fraction
    domain = _variant(tmp_path, "effort_balancing.hatp",
                      "  effortBalancing { agents JIDO, HERAKLES; weight 0.1; priority 2; }")
    result = planner(planner_name)(domain, ON)
    assert result.steps() == SHARED
    assert objective(result) == [(2, Fraction(1, 10)), (1, 7)] and result.cost == 7
    assert to_json(result)["objective"] == [[2, 0.1], [1, 7]]
    assert_valid(domain, result, ON)


@pytest.mark.parametrize("planner_name", PLANNERS)
def test_intricate_links_weight_decides_between_place_and_handover(planner_name, tmp_path):
    # handover.hatp with intricateLinks instead. Place-and-pick has one causal link between
    # different actors (Place(JIDO) writes MUG.reachableBy, Pick(HERAKLES) reads it); the
    # handover plan has only JIDO -> JIDO links (Pick(JIDO) -> Handover(JIDO, ..)).
    #   weight 2:   3 + 2 = 5 against 4 + 0: the handover
    #   weight 0.5: 3 + 0.5 = 3.5 against 4: place and pick
    from fractions import Fraction
    domain = _variant(tmp_path, "handover.hatp", "  intricateLinks { weight 2; }")
    result = planner(planner_name)(domain, ON)
    assert result.steps() == HANDOVER
    assert objective(result) == [(1, 4)] and penalties_json(result) == {"intricateLinks": 0}
    assert_valid(domain, result, ON)
    domain = _variant(tmp_path, "handover.hatp", "  intricateLinks { weight 0.5; }")
    result = planner(planner_name)(domain, ON)
    assert result.steps() == PLACE_PICK
    assert objective(result) == [(1, Fraction(7, 2))] and result.cost == 3
    assert penalties_json(result) == {"intricateLinks": 0.5}
    cross = [l for l in result.links if l.source == 2 and l.target == 3]
    assert len(cross) == 1 and "MUG.reachableBy" in cross[0].variables
    assert_valid(domain, result, ON)
