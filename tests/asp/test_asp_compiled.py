"""Two things the ASP translator resolves at translation instead of per tick in the ground
program (translator/asp/translate/), both for the HDDL benchmarks' sake:

- static effects: without belief management, an action whose leaf effects are unguarded and
  write constants into named variables gets its net result as facts (swrite/satom/sset/sin/
  stouch), the last write per variable and per set element winning (S16), instead of eff/3
  leaves that state.lp resolves at every tick;
- static reads: without belief management, the variables an action's preconditions read (for
  the plan's links) are facts (sread) when no read depends on the state;
- forced orders: a decomposition whose orderings admit only the written order (dtotal) takes it
  without the linearization choice (decomposition.lp).

Each is checked at the facts (the feature is there) and by solving with it switched off (the
plans and objectives must not change, and must be the procedural planner's)."""

from __future__ import annotations

import re

import pytest

from translator.asp import translate as asp_translate
from translator.asp.translate import domain_facts, graphs, written_order_forced
from translator.asp.translate.conditions import ConditionWriter
from translator.asp.translate.effects import EffectWriter
from translator.asp.solve import solve as asp_solve
from translator.options import PlanOptions
from translator.frontend.parser import parse_hatp
from translator.procedural import solve as procedural_solve

# Do writes I.v twice and touches I.s three times: only the last write per variable and per
# element counts, and Check can run only if that was resolved so. Fix is guarded (an IF), so
# it stays on the general path. Either's subtasks are unordered, and only Touch before Mark
# works: its linearization is chosen.
TEXT = """
factdatabase {
  define entityType Item; define entityType Box;
  define entityAttributes Item { dynamic atom number v; dynamic set Box s; dynamic atom bool done; }
  %s
  I1 = new Item; B1 = new Box; B2 = new Box; B3 = new Box;
  I1.v = 0; I1.s <<= B3; I1.done = false;
}
HTN {
  method Work(Agent A, Item I) {
    { preconditions { };
      subtasks { 1: Do(A, I); 2: Check(A, I) > 1; 3: Fix(A, I) > 2; }; }
  }
  method Either(Agent A, Item I) {
    { preconditions { };
      subtasks { 1: Mark(A, I); 2: Touch(A, I); }; }
  }
  action Do(Agent A, Item I) {
    preconditions { I.v == 0; };
    effects { I.v = 1; I.s <<= B1; I.s =>> B1; I.s <<= B2; I.s =>> B3; I.s <<= B3; I.v = 2; };
    cost { 1 };
  }
  action Touch(Agent A, Item I) {
    preconditions { };
    effects { I.s =>> B2; };
    cost { 2 };
  }
  action Mark(Agent A, Item I) {
    preconditions { B2 not in I.s; };
    effects { I.v = 4; };
    cost { 1 };
  }
  action Check(Agent A, Item I) {
    preconditions { I.v == 2; B2 in I.s; B3 in I.s; B1 not in I.s; };
    effects { I.done = true; };
    cost { 1 };
  }
  action Fix(Agent A, Item I) {
    preconditions { I.done == true; };
    effects { IF { I.v == 2; } { I.v = 3; }; };
    cost { 1 };
  }
}
problem { tasks { 1: Work(R, I1); 2: Either(R, I1) > 1; }; }
"""

NO_MYSELF = "R = new Agent;"
WITH_MYSELF = "R = myself;"


def facts_of(agent_line: str) -> str:
    return domain_facts(parse_hatp(TEXT % agent_line, "compiled.hatp"), PlanOptions(max_steps=8))


def task_id(facts: str, term: str) -> str:
    """The number the facts give the ground task `term` (task/2)."""
    m = re.search(rf"^task\((\d+),{re.escape(term)}\)\.$", facts, re.M)
    assert m, term
    return m.group(1)


def facts_for(facts: str, action: str) -> list[str]:
    """The facts about the ground tasks of `action` (those whose first argument is one)."""
    ids = set(re.findall(rf'^task\((\d+),t\("{action}",', facts, re.M))
    return [f for f in facts.splitlines()
            if (m := re.match(r"[a-z]\w*\((\d+),", f)) and m.group(1) in ids and not f.startswith("task(")]


def test_written_order_forced():
    assert written_order_forced({0: [], 1: [0], 2: [1]})            # a chain
    assert written_order_forced({0: [], 1: [0], 2: [1, 0]})         # with a shortcut
    assert written_order_forced({0: [], 1: []}) is False            # unordered siblings
    assert written_order_forced({0: [1], 1: []}) is False           # the reverse order
    assert written_order_forced({0: [], 1: [0], 2: [0]}) is False   # 1 and 2 unordered
    assert written_order_forced({0: []})                            # one subtask
    assert written_order_forced({})                                 # none


def test_static_effects_are_facts_without_belief_management():
    f = facts_of(NO_MYSELF)
    do = facts_for(f, "Do")
    assert not [x for x in do if x.startswith("eff(")]
    var_v, var_s = 'var("I1","v")', 'var("I1","s")'
    d1, c1 = task_id(f, 't("Do","R","I1")'), task_id(f, 't("Check","R","I1")')
    assert f'satom({d1},{var_v},num(2)).' in do
    assert f'sset({d1},{var_s}).' in do
    # the last operation per element: B1 removed, B2 and B3 added
    assert {x for x in do if x.startswith("sin(")} == {
        f'sin({d1},{var_s},"B2").', f'sin({d1},{var_s},"B3").'}
    assert len([x for x in do if x.startswith("stouch(")]) == 3
    check = facts_for(f, "Check")
    assert {x for x in check if x.startswith("sread(")} == {
        f'sread({c1},{var_v}).', f'sread({c1},{var_s}).'}
    # the guarded effect stays a leaf with its guard
    fix = facts_for(f, "Fix")
    assert [x for x in fix if x.startswith("eff(")] and [x for x in fix if x.startswith("eguard(")]
    assert not [x for x in fix if x.startswith("swrite(")]


def test_with_belief_management_effects_stay_leaves():
    do = facts_for(facts_of(WITH_MYSELF), "Do")
    assert len([x for x in do if x.startswith("eff(")]) == 7
    assert not [x for x in do if x.startswith(("swrite(", "satom(", "sin(", "sread("))]


def test_forced_orders_have_no_linearization_facts():
    f = facts_of(NO_MYSELF)
    total = set(re.findall(r"^dtotal\((\d+)\)\.", f, re.M))
    fix = set(re.findall(r'^task\((\d+),t\("Fix"', f, re.M))
    touch = set(re.findall(r'^task\((\d+),t\("Touch"', f, re.M))
    ordered = {p for p, g in re.findall(r"^dsub\((\d+),3,(\d+)\)", f, re.M) if g in fix}
    unordered = {p for p, g in re.findall(r"^dsub\((\d+),2,(\d+)\)", f, re.M) if g in touch}
    assert len(ordered) == len(unordered) == 1
    assert ordered <= total                             # Work: 1 < 2 < 3
    assert not unordered & total                        # Either: unordered siblings
    for p in ordered:
        assert not re.findall(rf"^dafter\({p},", f, re.M)


def solve_both(agent_line: str, switched_off: bool, monkeypatch):
    if switched_off:
        monkeypatch.setattr(EffectWriter, "static_effects", lambda self, sym, effs, env: None)
        monkeypatch.setattr(graphs, "written_order_forced", lambda after: False)
        monkeypatch.setattr(ConditionWriter, "static_reads", lambda self, n: None)
    domain = parse_hatp(TEXT % agent_line, "compiled.hatp")
    opts = PlanOptions(max_steps=8)
    return asp_solve(domain, opts), procedural_solve(domain, opts)


@pytest.mark.parametrize("switched_off", [False, True], ids=["compiled", "general"])
@pytest.mark.parametrize("agent_line", [NO_MYSELF, WITH_MYSELF], ids=["no-myself", "myself"])
def test_the_plans_are_the_procedural_planners(agent_line, switched_off, monkeypatch):
    asp, proc = solve_both(agent_line, switched_off, monkeypatch)
    assert asp.report == proc.report == "OK"
    assert asp.objective == proc.objective
    assert asp.optimal and proc.optimal
    assert [p.name for p in asp.primitives] == ["Do", "Check", "Fix", "Touch", "Mark"]
    assert [p.name for p in proc.primitives] == ["Do", "Check", "Fix", "Touch", "Mark"]
    # the causal links come from the reads and writes: static reads (sread) and static
    # writes give the procedural planner's links
    assert links(asp) == links(proc)
    assert ("Do", "Check") in {(a, b) for a, b, _ in links(asp)}


def links(result):
    name = {p.id: p.name for p in result.primitives}
    return sorted((name[l.source], name[l.target], tuple(sorted(map(str, l.variables))))
                  for l in result.links)


# Depth (S17): Walk recurses with a Step before the recursive call, so reaching depth d costs
# d - 1 actions; Spin recurses with nothing beside it. With no question action, a branch whose
# actions so far plus the fewest actions of its list exceed max_steps is cut anyway, so the
# depth of list entries (ldep/3) need not be ground when no path to a depth beyond the bound
# weighs at most max_steps (depth_bound_redundant).
DEPTH = """
factdatabase {
  define entityType Token;
  define entityAttributes Agent { dynamic set Token done; }
  R = new Agent; T1 = new Token; T2 = new Token; T3 = new Token; T4 = new Token;
}
HTN {
  method Walk(Agent A) {
    { preconditions { size(A.done) >= 3; }; subtasks { }; }
    { preconditions { };
      subtasks { T = SELECTONCE(Token, { T not in A.done; }); 1: Step(A, T); 2: Walk(A) > 1; }; }
  }
  method Spin(Agent A) {
    { preconditions { }; subtasks { 1: Spin(A); }; }
    { preconditions { }; subtasks { T = SELECTONCE(Token, { T not in A.done; }); 1: Step(A, T); }; }
  }
  action Step(Agent A, Token T) { preconditions { }; effects { A.done <<= T; }; cost { 1 }; }
}
problem { tasks { 1: %s(R); }; }
"""


@pytest.mark.parametrize("task,max_steps,max_depth,grounds_depth,report", [
    ("Walk", 3, 5, False, "OK"),       # depth 6 needs 5 Steps done or kept: more than 3
    ("Walk", 3, 2, True, "NO_PLAN"),   # depth 3 needs 2: the bound bites (Walk needs depth 4)
    ("Spin", 6, 3, True, "OK"),        # any depth with no action: the bound bites
])
def test_depth_is_ground_only_where_the_bound_can_bite(task, max_steps, max_depth, grounds_depth, report):
    domain = parse_hatp(DEPTH % task, "depth.hatp")
    opts = PlanOptions(max_steps=max_steps, max_depth=max_depth)
    facts = domain_facts(domain, opts)
    assert ("usedepth." in facts.splitlines()) == grounds_depth
    asp, proc = asp_solve(domain, opts), procedural_solve(domain, opts)
    assert asp.report == proc.report == report
    assert asp.objective == proc.objective


# The cost floor (facts.cost_floor): the least cost the root tasks' decompositions can hold,
# preconditions ignored. A plan that costs it is optimal without a proof, even in --first mode.
FLOOR = """
factdatabase {
  define entityType Spot;
  define entityAttributes Agent { dynamic atom Spot at; }
  R = new Agent; S1 = new Spot; S2 = new Spot; R.at = S1;
}
HTN {
  method Go(Agent A, Spot S) {
    { preconditions { }; subtasks { 1: Hop(A, S); }; }
    { preconditions { }; subtasks { 1: Walk(A, S); }; }
  }
  action Hop(Agent A, Spot S) { preconditions { %s }; effects { A.at = S; }; cost { 1 }; }
  action Walk(Agent A, Spot S) { preconditions { }; effects { A.at = S; }; cost { 3 }; }
}
problem { tasks { 1: Go(R, S2); }; }
"""


@pytest.mark.parametrize("hop_pre,cost,first_proven", [
    ("", 1, True),                     # Hop works: the plan costs the floor
    ("A.at == S2;", 3, False),         # Hop never works: Walk costs more than the floor
])
def test_a_plan_at_the_cost_floor_is_optimal_without_a_proof(hop_pre, cost, first_proven):
    domain = parse_hatp(FLOOR % hop_pre, "floor.hatp")
    floor = asp_translate.reify(domain, PlanOptions(max_steps=4)).cost_floor
    assert floor is not None and floor > 0
    first = asp_solve(domain, PlanOptions(max_steps=4, first=True))
    assert first.report == "OK" and first.cost == cost
    assert first.optimal is first_proven
    full = asp_solve(domain, PlanOptions(max_steps=4))
    assert full.optimal and full.cost == cost


def test_no_cost_floor_with_a_social_rule():
    text = FLOOR % "" + "socialrules { undesirableState Far { R.at == S2; } penalty 1 priority 2; }"
    domain = parse_hatp(text, "floor.hatp")
    assert asp_translate.reify(domain, PlanOptions(max_steps=4)).cost_floor is None
