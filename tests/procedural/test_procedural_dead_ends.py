"""The procedural planner's dead ends (Planner.search): a node whose search found no plan is
not searched again with as many actions left or fewer. The plans must be those of the search
without it (the first plan and the optimum), on fewer nodes."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from translator.frontend.load import load_scenario
from translator.options import PlanOptions
from translator.procedural import Planner

import strategies
from conftest import ipc_files

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def plan(domain, options, dead_ends: bool, bounded: bool = True):
    p = Planner(domain, options)
    if not dead_ends:
        p.dead = None
    if not bounded:
        p.additive = False          # only nodes without any plan are remembered
    return p.run()


def ipc(domain: str, problem: str):
    d, _ = load_scenario([str(p) for p in ipc_files(domain, problem)])
    return d


@pytest.mark.parametrize("first", [True, False])
def test_transport_same_plans_fewer_nodes(first):
    # Transport pfile02: trucks reach the same places by different roads, so the same state
    # and task list come back; the first plan (63 actions) and the optimum (19) stay
    d = ipc("Transport", "pfile02.hddl")
    opts = PlanOptions(first=first, max_steps=64 if first else 24)
    with_, without = plan(d, opts, True), plan(d, opts, False)
    assert with_.report == without.report == "OK"
    assert with_.optimal == without.optimal
    assert with_.steps() == without.steps()
    assert with_.objective == without.objective
    assert with_.stats["dead_ends_reused"] > 0
    assert with_.stats["nodes"] < without.stats["nodes"]


def test_bounded_dead_ends_in_the_optimal_search():
    # the objective is the actions' cost: a node searched at cost c is also skipped when
    # reached again at a cost no lower, although plans were found or cut below it
    d = ipc("Transport", "pfile02.hddl")
    opts = PlanOptions(max_steps=64)
    bounded, plain, without = plan(d, opts, True), plan(d, opts, True, False), plan(d, opts, False)
    assert bounded.objective == plain.objective == without.objective == [(1, 19)]
    assert bounded.steps() == plain.steps() == without.steps()
    assert bounded.optimal and plain.optimal and without.optimal
    assert bounded.stats["nodes"] < plain.stats["nodes"] < without.stats["nodes"]


def test_optimum_with_social_rules_unchanged():
    # belief management without questions (an information action) and the paper's social
    # rules: the objective depends on the whole plan, but a dead end has no plan at all
    d, _ = load_scenario([str(SCENARIOS / "clean_table_6_1.hatp")])
    opts = PlanOptions()
    with_, without = plan(d, opts, True), plan(d, opts, False)
    assert with_.steps() == without.steps()
    assert with_.objective == without.objective and with_.optimal and without.optimal


def test_no_plan_is_still_proven():
    # too few actions allowed: every branch is a dead end, and NO_PLAN is proven either way
    d = ipc("Transport", "pfile02.hddl")
    opts = PlanOptions(max_steps=18)         # the optimum takes 19
    with_, without = plan(d, opts, True), plan(d, opts, False)
    assert with_.report == without.report == "NO_PLAN"
    assert with_.optimal and without.optimal
    assert with_.stats["dead_ends_reused"] > 0
    assert with_.stats["nodes"] < without.stats["nodes"]




@settings(max_examples=max(5, min(60, settings.default.max_examples)))
@given(strategies.domains_with_rules(), strategies.plan_options(), st.booleans())
def test_random_domains_same_results(domain, options, first):
    # social rules of every kind, belief management, questions, recursion: the first plan
    # and the optimum (or the question, or NO_PLAN) are those of the search without them
    options = dataclasses.replace(options, first=first)
    with_, without = plan(domain, options, True), plan(domain, options, False)
    assert with_.report == without.report
    assert with_.optimal == without.optimal
    assert with_.objective == without.objective
    assert with_.steps() == without.steps()
    assert with_.stats["nodes"] <= without.stats["nodes"]


def test_questions_keep_every_branch():
    # where a branch can end with a question its future depends on more than the state
    # (the question offered), so no dead end is kept
    d, _ = load_scenario([str(SCENARIOS / "clean_table_6_2.hatp")])
    p = Planner(d, PlanOptions())
    assert p.dead is None
    r = p.run()
    assert r.stats["dead_ends_reused"] == 0
