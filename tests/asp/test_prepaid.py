"""Costs paid in advance (translator/asp/translate/costs.py `prepaid_facts`, encodings/objective.lp): each
entry of the task list is charged its least cost when it is made, so that the objective of a
branch is its cost so far plus its list's least cost while the solver searches."""
from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from translator.asp.solve import AspSession
from translator.frontend.load import load_scenario
from translator.options import PlanOptions

from conftest import IPC
from strategies import domains, domains_with_rules

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "scenarios"
TRANSPORT = IPC / "Transport"

PREPAID = [
    ([SCEN / "clean_table_7.hatp"], None),
    ([SCEN / "clean_table_6_1.hatp"], None),
    ([SCEN / "recursion.hatp"], None),
    ([SCEN / "fetch_deliver.hatp"], SCEN / "fetch_deliver_costs.py"),
    ([SCEN / "second_decomposition.hatp"], None),
    # social rules kept: the penalties add to the same level-1 sum
    ([SCEN / "effort_balancing.hatp"], None),
    ([SCEN / "wasted_time.hatp"], None),
    ([TRANSPORT / "domain.hddl", TRANSPORT / "pfile01.hddl"], None),
]


def _optimum_as_clasp_counts_it(session: AspSession, horizon: int) -> int:
    """The level-1 cost clasp gives the best plan within `horizon` ticks."""
    session._set_mode(horizon, "complete")
    costs = []
    session.ctl.solve(on_model=lambda m: costs.append(dict(zip(m.priority, m.cost))))
    return costs[-1].get(1, 0)


def _level_one(result) -> int:
    return dict(result.objective).get(1, 0)


@pytest.mark.parametrize("paths,costs", PREPAID, ids=lambda p: p[-1].stem if isinstance(p, list) else "")
def test_the_charges_add_up_to_the_plans_cost(paths, costs):
    """Over a complete plan the charges (the roots' least costs, each decomposition's extra,
    the inserted communication actions) are its actions' costs and penalties exactly: the
    cost clasp minimizes is the objective the plan is reported with. A charge missing or
    counted twice (an action taken from the list charged again, the roots left out) makes
    them differ."""
    domain, _ = load_scenario([str(p) for p in paths], costs=str(costs) if costs else None)
    session = AspSession(domain, PlanOptions())
    assert "prepay." in session.facts.text
    result = session.solve()
    assert result.report == "OK" and result.optimal
    horizon = result.stats["horizons"][-1]
    assert _optimum_as_clasp_counts_it(session, horizon) == _level_one(result) * session.facts.unit


def test_a_question_scenario_asks_the_same_and_its_plan_costs_what_clasp_minimized():
    """With question actions the charges are made too: a question branch keeps them unpaid,
    which only changes the lowest levels of its objective, below the level that prefers
    every complete plan. 6.2 still asks the human where the black tape is, and after the
    world block's answer the plan of the same ground program (externals) costs 6, which is
    the cost clasp minimized."""
    from translator.driver import world_value
    domain, _ = load_scenario([str(SCEN / "clean_table_6_2.hatp")])
    session = AspSession(domain, PlanOptions())
    assert "qact(" in session.facts.text and "prepay." in session.facts.text
    first = session.solve()
    assert first.report == "QUESTION" and first.optimal
    q = first.question
    assert (q.agent, q.entity, q.attribute) == ("HERAKLES_HUMAN", "BLACK_TAPE", "isIn")
    session.answer(q.entity, q.attribute, world_value(domain, q.entity, q.attribute), q.agent)
    second = session.solve()
    assert second.report == "OK" and second.optimal and _level_one(second) == 6
    horizon = second.stats["horizons"][-1]
    assert _optimum_as_clasp_counts_it(session, horizon) == 6 * session.facts.unit


def test_social_rules_are_prepaid_too():
    """The charges are made where social rules are kept as well (costs.py,
    prepaid_facts): effort_balancing prepays with its rule, as without it."""
    domain, _ = load_scenario([str(SCEN / "effort_balancing.hatp")])
    assert domain.social_rules
    assert "prepay." in AspSession(domain, PlanOptions()).facts.text
    off = frozenset(r.name for r in domain.social_rules)
    assert "prepay." in AspSession(domain, PlanOptions(disabled_rules=off)).facts.text


def test_no_prepayment_for_a_first_plan():
    """--first proves nothing about cost: no least costs are emitted, and no prepayment."""
    domain, _ = load_scenario([str(SCEN / "clean_table_7.hatp")])
    assert "prepay." not in AspSession(domain, PlanOptions(first=True)).facts.text


def test_the_proof_solve_sees_the_bound_while_it_searches():
    """Transport pfile02: the best plan within 45 ticks costs 19; the proof solve asks for a
    branch still running after 45 ticks that costs at most 18. With its list paid for as it
    is made, a branch is cut as soon as its cost so far and its list's least cost reach 19,
    and the question is refuted within 500 conflicts. Charged only at the cut (tick 46), the
    list's cost comes too late to cut anything: more than 5,000 conflicts and no answer,
    and the whole optimization is not proven in 60 s."""
    domain, _ = load_scenario([str(TRANSPORT / "domain.hddl"), str(TRANSPORT / "pfile02.hddl")])
    s = AspSession(domain, PlanOptions())
    s._ground_to(45)
    s._set_mode(45, "trunc")
    conf = s.ctl.configuration.solve
    conf.models, conf.opt_mode, conf.solve_limit = "1", "opt,18", "500"
    res = s.ctl.solve()
    assert res.unsatisfiable is True


@settings(max_examples=100, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(domains())
def test_generated_domains_report_the_cost_clasp_minimized(domain):
    """The same on generated domains: where the translator prepays, the optimum clasp finds
    at the last horizon is the reported objective."""
    session = AspSession(domain, PlanOptions(max_steps=8))
    result = session.solve()
    if "prepay." not in session.facts.text or result.report != "OK" or not result.optimal:
        return
    horizon = result.stats["horizons"][-1]
    assert _optimum_as_clasp_counts_it(session, horizon) == _level_one(result) * session.facts.unit


@settings(max_examples=100, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(domains_with_rules())
def test_generated_domains_with_social_rules_report_what_clasp_minimized(domain):
    """With random social rules of all five kinds, at random priorities: the objective
    clasp finds at the last horizon, every level, is the reported objective vector (the
    charges at level 1 add up to the actions' costs, the penalties are where they were)."""
    session = AspSession(domain, PlanOptions(max_steps=8))
    # the generated costs are never negative, so every domain prepays, rules and all
    assert "prepay." in session.facts.text
    result = session.solve()
    if result.report != "OK" or not result.optimal:
        return
    horizon = result.stats["horizons"][-1]
    session._set_mode(horizon, "complete")
    costs = []
    session.ctl.solve(on_model=lambda m: costs.append(dict(zip(m.priority, m.cost))))
    unit = session.facts.unit
    assert {p: c for p, c in costs[-1].items() if c} == \
        {p: v * unit for p, v in result.objective if v}
