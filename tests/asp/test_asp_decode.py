"""The answer set is the plan (translator/asp/solve/decode.py, docs/architecture.md "Decoding"):
the links, times and streams of an ASP plan are the atoms of encodings/schedule.lp ground on
that plan, each rule's penalty the sum of its shown terms, and the objective clasp's cost
vector. A rule of schedule.lp dropped changes the plan's schedule (the decoder computes none of
it), and the independent validator then rejects the plan."""

from __future__ import annotations

import dataclasses
import sys
from fractions import Fraction
from pathlib import Path

import clingo
import pytest

import translator.asp.solve.horizon as horizon
import translator.asp.solve.program as program
from translator.asp.solve import solve
from translator.asp.solve.decode import decode
from translator.frontend.load import load_scenario
from translator.options import PlanOptions
from translator.frontend.parser import parse_hatp
from translator.procedural import solve as procedural_solve
from translator.validator.validate import validate

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))
import generate  # noqa: E402

OPTS = PlanOptions()


def load(rel: str):
    return load_scenario((str(ROOT / rel),))[0]


def drop(monkeypatch, rule: str, instead: str = "") -> None:
    """The encodings without `rule` (a statement of schedule.lp, as written), or with the
    rule `instead` in its place."""
    text = program.encodings_text()
    assert rule in text, rule
    mutated = text.replace(rule, instead + "% dropped: " + rule)
    monkeypatch.setattr(program, "encodings_text", lambda: mutated)


def times(r):
    return [(p.begin, p.end) for p in r.primitives]


# scenarios/clean_table_6_1.hatp has no social rule: the planner's program grounds no
# schedule, so only the plan's schedule program sees the dropped rule
SCENARIO = "scenarios/clean_table_6_1.hatp"


def test_the_times_are_the_plan_part_of_schedule_lp(monkeypatch):
    d = load(SCENARIO)
    whole = solve(d, OPTS)
    assert whole.report == "OK" and validate(d, whole, OPTS) == []
    assert any(p.begin > 0 for p in whole.primitives)
    # an end is the begin plus the duration: with the end the duration alone, no action
    # ends later than its duration and none begins later than the longest duration
    drop(monkeypatch, "ends(k,B+D) :- begins(k,B), lasts(k,D).",
         instead="ends(k,D) :- begins(k,B), lasts(k,D).\n")
    cut = solve(d, OPTS)
    assert [p.name for p in cut.primitives] == [p.name for p in whole.primitives]
    assert all(p.end == p.duration[1] for p in cut.primitives)
    assert times(cut) != times(whole)
    assert validate(d, cut, OPTS) != []


def test_a_long_plan_of_coprime_durations_is_decoded_without_the_thresholds():
    # 60 actions of 999 and 1000 time units in a row: the search's thresholds would be
    # ground once per unit of each end and per predecessor; the plan's part has one begin
    # and one end per action
    from test_asp_encoding import dom
    htn = """
      action Step(Agent A) { preconditions { }; effects { }; cost { 1 }; duration { 1000 }; }
      action Tick(Agent A) { preconditions { }; effects { }; cost { 1 }; duration { 999 }; }"""
    n = 60
    tasks = " ".join(f"{i}: {'Step' if i % 2 else 'Tick'}(R)" + (f" > {i - 1};" if i > 1 else ";")
                     for i in range(1, n + 1))
    d = dom("R = myself; H = new Agent;", htn, tasks)
    r = solve(d, PlanOptions(max_steps=n + 4))
    assert r.report == "OK" and r.makespan == 30 * 1000 + 30 * 999
    assert [p.begin for p in r.primitives][:3] == [0, 1000, 1999]
    assert validate(d, r, PlanOptions(max_steps=n + 4)) == []


def test_the_links_are_the_causal_atoms_of_schedule_lp(monkeypatch):
    d = load(SCENARIO)
    whole = solve(d, OPTS)
    assert whole.links and all(l.variables for l in whole.links)
    drop(monkeypatch, "causal(I,k,X) :- rd(k,X), lw(X,I,k).")
    cut = solve(d, OPTS)
    assert cut.links == [] and times(cut) == times(whole)
    assert validate(d, cut, OPTS) != []


def test_the_streams_are_the_participants_of_schedule_lp(monkeypatch):
    d = load(SCENARIO)
    whole = solve(d, OPTS)
    assert all(whole.streams[a] for a in d.agents)
    drop(monkeypatch, "part(k,P)     :- sched, occurs(k,G), participant(G,P,I).")
    cut = solve(d, OPTS)
    assert set(cut.streams) == set(d.agents) and not any(cut.streams.values())
    assert validate(d, cut, OPTS) != []


def test_each_rule_penalty_is_its_terms_where_rules_share_a_priority():
    # five rules, all at priority 1: clasp's cost vector holds one level for all of them, so
    # each rule's share can only come from its own terms (penalty/5, hpenalty/5)
    d = parse_hatp(generate.clean_table(3, 3, seed=1), "ct3.hatp")
    assert {r.priority for r in d.social_rules} == {1} and len(d.social_rules) == 5
    asp, proc = solve(d, OPTS), procedural_solve(d, OPTS)
    assert asp.report == "OK" and asp.optimal
    assert sum(1 for v in asp.penalties.values() if v) >= 3
    assert asp.penalties == proc.penalties
    assert asp.objective == [(1, asp.cost + sum(Fraction(v) for v in asp.penalties.values()))]
    assert validate(d, asp, OPTS) == []


@pytest.fixture
def decoded(monkeypatch):
    """The arguments decode() got for the plan of the 3-tape clean-table."""
    seen = []

    def keep(*args):
        seen.append(args)
        return decode(*args)
    monkeypatch.setattr(horizon, "decode", keep)
    d = parse_hatp(generate.clean_table(3, 2, seed=1), "ct3.hatp")
    result = solve(d, OPTS)
    assert result.report == "OK" and len(seen) == 1
    return result, seen[0]


def test_the_objective_is_the_cost_vector_and_a_penalty_its_terms(decoded):
    result, (domain, facts, symbols, cost, plan_facts) = decoded
    unit = facts.unit
    assert result.objective == [(1, Fraction(cost[1], unit))]
    # one level more in the vector, and one term more for a rule: the plan reads them
    more = dict(cost)
    more[1] += 3 * unit
    again = decode(domain, facts, symbols, more, plan_facts)
    assert again.objective == [(1, result.objective[0][1] + 3)]
    term = clingo.Function("penalty", [clingo.String("humanHolds"), clingo.Number(2 * unit),
                                       clingo.Number(1), clingo.Function("extra"),
                                       clingo.Number(1)])
    again = decode(domain, facts, list(symbols) + [term], cost, plan_facts)
    assert again.penalties["humanHolds"] == result.penalties["humanHolds"] + 2
    assert {k: v for k, v in again.penalties.items() if k != "humanHolds"} == \
        {k: v for k, v in result.penalties.items() if k != "humanHolds"}
    # a term counts once, whatever tick or horizon derived it (a weak constraint's tuple)
    twice = [term, clingo.Function("penalty", term.arguments[:4] + [clingo.Number(2)])]
    again = decode(domain, facts, list(symbols) + twice, cost, plan_facts)
    assert again.penalties["humanHolds"] == result.penalties["humanHolds"] + 2


def test_a_time_limited_session_rebuilt_by_an_answer_plans_with_the_answer():
    # an answer outside the values the translator foresaw builds the program again; with a
    # time limit the build happens on the next round's planning thread, from the answered
    # domain (tests/asp/test_asp_encoding.py has the round without a limit)
    from test_asp_encoding import ACTIONS, BASE, COMM, dom
    from translator.asp.solve import AspSession
    d = dom(BASE + "T1(R).isIn = unknown; T1(H).isIn = known;", ACTIONS + COMM, "1: Look(H, T1);")
    s = AspSession(d, dataclasses.replace(PlanOptions(max_steps=12), time_limit=30))
    assert s.solve().report == "QUESTION"
    s.answer("T1", "isIn", 42, "H")          # not an object of Bin: the program is rebuilt
    assert s.solve().report == "NO_PLAN"     # Look needs T1.isIn == B1
