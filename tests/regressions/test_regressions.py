"""Disagreements the differential tests found, kept as fixed cases for both planners.

Each scenario is the minimal domain the property tests shrank a failure to; the expected
results follow docs/semantics.md (S10-S12: a question, the world's answer, a complete plan).
"""

from __future__ import annotations

import pytest

from translator.driver import run_rounds
from translator.options import PlanOptions
from translator.frontend.parser import parse_hatp

SET_UNKNOWN_TO_MYSELF = """
factdatabase { define entityType Item, Place;
  define entityAttributes Place { dynamic set Item s1p; }
  R = myself; H1 = new Agent; ITEM0 = new Item; PLACE0 = new Place;
  PLACE0(R).s1p = unknown; PLACE0(H1).s1p = known; }
HTN { method task2(Item P0) { { subtasks { 1: Do(R, PLACE0); }; } }
  action Do(Agent A, Place L) { preconditions { ITEM0 in L.s1p; }; cost { 1 }; }
  commAction Ask(Agent A, Agent B, Entity E, Attribute T) { cost { 1 }; }
  beliefManagement { question { Ask; }; } }
problem { tasks { 1: task2(ITEM0); }; world { PLACE0.s1p <<= ITEM0; }; }
"""

DECIMAL_ANSWER = """
factdatabase { define entityType Item; define entityAttributes Item { dynamic atom number n; }
  R = myself; H1 = new Agent; ITEM0 = new Item; ITEM0(R).n = unknown; ITEM0(H1).n = known; }
HTN { action Do(Agent A, Item X) { preconditions { X.n > 0; }; }
  commAction Ask(Agent A, Agent B, Entity E, Attribute T) { cost { 1 }; }
  beliefManagement { question { Ask; }; } }
problem { tasks { 1: Do(R, ITEM0); }; world { ITEM0.n = 0.25; }; }
"""


@pytest.mark.parametrize("planner", ["asp", "procedural"])
@pytest.mark.parametrize("text,question", [
    (SET_UNKNOWN_TO_MYSELF, ("H1", "PLACE0", "s1p")),   # a set myself does not know
    (DECIMAL_ANSWER, ("H1", "ITEM0", "n")),             # the world's answer has decimals
], ids=["set-unknown-to-myself", "decimal-answer"])
def test_question_then_complete_plan(planner, text, question):
    domain = parse_hatp(text, "<regression>")
    result = run_rounds(domain, planner, PlanOptions(max_steps=4), echo=lambda s: None)
    assert [r["report"] for r in result.rounds] == ["QUESTION", "OK"]
    asked = result.rounds[0]["question"]
    assert (asked["agent"], asked["entity"], asked["attribute"]) == question
    assert result.report == "OK" and [p.name for p in result.primitives] == ["Do"]


# A set copied from another agent's belief into myself's state (S16 copies unknown as it
# is): a later read asks; an ASP planner with question actions only for what myself did not
# know initially would answer NO_PLAN
SET_COPIED_FROM_A_BELIEF = """
factdatabase { define entityType Item;
  define entityAttributes Item { dynamic set Agent seenBy; }
  R = myself; H1 = new Agent; H2 = new Agent; ITEM0 = new Item;
  ITEM0.seenBy <<= H1; ITEM0(H1).seenBy = unknown; ITEM0(H2).seenBy = known; }
HTN { action Forget(Agent A, Item X) { effects { X(myself).seenBy = X(A).seenBy; }; cost { 1 }; }
  action Do(Agent A, Item X) { preconditions { H1 in X.seenBy; }; cost { 1 }; }
  commAction Inform(Agent A, Agent B, Entity E, Attribute T) { cost { 1 }; }
  commAction Ask(Agent A, Agent B, Entity E, Attribute T) { cost { 1 }; }
  beliefManagement { information { Inform; }; question { Ask; }; } }
problem { tasks { 1: Forget(H1, ITEM0); 2: Do(R, ITEM0) > 1; }; }
"""


@pytest.mark.parametrize("planner", ["asp", "procedural"])
def test_a_set_copied_from_an_unknown_belief_asks(planner):
    from translator.asp.solve import solve as asp
    from translator.procedural import solve as procedural
    domain = parse_hatp(SET_COPIED_FROM_A_BELIEF, "<regression>")
    result = (asp if planner == "asp" else procedural)(domain, PlanOptions(max_steps=4))
    assert result.report == "QUESTION"
    q = result.question
    assert (q.agent, q.entity, q.attribute) == ("H2", "ITEM0", "seenBy")


# --------------------------------------------------------------------------- the horizon cap
# The ASP horizon is capped at 4 * max_steps + 64 ticks (translator/asp/translate/bounds.py). At the cap
# solve.py asks whether any branch still runs past it (trunc): if none does, the search was
# complete and NO_PLAN / the optimum is proven; if one does, the result is not proven.

import os

from translator.frontend.load import load_scenario
from translator.asp.solve import solve as asp_solve
from translator.procedural import solve as procedural_solve

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_no_plan_proven_at_the_horizon_cap_in_a_recursive_domain():
    """The long differential run's case: every branch dies before the cap, so ASP proves it."""
    domain, _ = load_scenario([os.path.join(HERE, "known", "asp_no_plan_unproven.hatp")],
                           os.path.join(HERE, "strategy_costs.py"), None)
    opts = PlanOptions(max_steps=6, max_depth=6)
    asp = asp_solve(domain, opts)
    proc = procedural_solve(domain, opts)
    assert (asp.report, asp.optimal) == ("NO_PLAN", True)
    assert (proc.report, proc.optimal) == ("NO_PLAN", True)


def test_a_branch_beyond_the_horizon_cap_is_not_claimed_proven():
    domain, _ = load_scenario([os.path.join(HERE, "cases", "beyond_horizon_cap.hatp")], None, None)
    opts = PlanOptions(max_steps=1, max_depth=10)
    asp = asp_solve(domain, opts)
    proc = procedural_solve(domain, opts)
    assert asp.stats["horizons"][-1] == 68
    assert (asp.report, asp.optimal) == ("NO_PLAN", False)
    assert proc.report == "OK" and [p.name for p in proc.primitives] == ["Act"]


@pytest.mark.parametrize("planner", [asp_solve, procedural_solve], ids=["asp", "procedural"])
def test_a_cycle_in_the_task_graph_does_not_inflate_the_fewest_ticks(planner):
    domain, _ = load_scenario([os.path.join(HERE, "cases", "cycle_fewest_ticks.hatp")], None, None)
    result = planner(domain, PlanOptions(max_steps=6))
    assert (result.report, result.optimal) == ("OK", True)
    assert [p.name for p in result.primitives] == ["Act", "Act2"]


@pytest.mark.parametrize("planner", [asp_solve, procedural_solve], ids=["asp", "procedural"])
def test_the_action_run_at_the_cut_counts_once_in_the_proof(planner):
    # a work-left bound that counts the action run at tick 6 twice proves the 3-action plan
    # at 5 ticks optimal; the optimum needs 6 ticks
    domain, _ = load_scenario([os.path.join(HERE, "cases", "front_runs_at_the_cut.hatp")], None, None)
    result = planner(domain, PlanOptions(max_steps=3, max_depth=6))
    assert (result.report, result.optimal, result.objective) == ("OK", True, [(1, 2)])
    assert len(result.primitives) == 2


# --------------------------------------------------------------------------- symmetry of equal tasks
# Two equal subtasks may keep their written order (a symmetry of the ASP encoding) only when
# they are under the same orderings (translator/asp/translate/graphs.py, interchangeable).

@pytest.mark.parametrize("planner", ["asp", "procedural"])
def test_equal_subtasks_under_different_orderings_are_not_kept_in_written_order(planner):
    domain, _ = load_scenario([os.path.join(HERE, "cases", "equal_subtasks_different_orderings.hatp")],
                              None, None)
    solve = asp_solve if planner == "asp" else procedural_solve
    result = solve(domain, PlanOptions(max_steps=3))
    assert result.report == "OK" and result.optimal
    assert [p.name for p in result.primitives] == ["act0", "act1", "act0"]


def test_interchangeable_needs_the_same_task_and_the_same_orderings():
    from translator.asp.translate import interchangeable
    # subtasks 0..3; 1 comes after 0; 2 and 3 are free; 1, 2 and 3 are the same task
    assert interchangeable({0: [], 1: [0], 2: [], 3: []}, ["a", "b", "b", "b"]) == [(2, 3)]
    # the same ordering on both: interchangeable; one after the other: still (order forced)
    assert interchangeable({0: [], 1: [0], 2: [0]}, ["a", "b", "b"]) == [(1, 2)]
    assert interchangeable({0: [], 1: [0]}, ["b", "b"]) == [(0, 1)]
    # the first after the second: keeping the written order would contradict it
    assert interchangeable({0: [1], 1: []}, ["b", "b"]) == []
    # one before a third task, the other not
    assert interchangeable({0: [], 1: [], 2: [0]}, ["b", "b", "c"]) == []
