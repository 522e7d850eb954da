"""The procedural planner on tiny hand-made domains: one construct per test, with the plan or
objective worked out by hand from docs/semantics.md (the S-numbers in the comments)."""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction

import pytest

from translator.errors import HatpError
from translator.model import (KNOWN, UNKNOWN, AttrName, Call, Compare, EffortBalancing,
                              IntricateLinks, Size,
                              Lit, ObjRef, PatternStep, UndesirableSequence, UndesirableState,
                              Var, WastedTime)
from translator.options import PlanOptions
from translator.procedural import solve
from translator.validator.validate import validate

from procedural_helpers import (ASK, BM, CONTRADICT, INFORM, Not_, Or_, T, action, add,
                                     alt, assign, attr, cmp, conds, domain, eq, forall,
                                     forall_eff, if_, init, member, method, ne, remove, select,
                                     sub)

# --------------------------------------------------------------------------- a small world
# Agents R (myself when belief management is on) and H; locations L1..L3; objects O1..O3 with
# a static weight (5, 2, 1) that costs may read (S24).
TYPES = ("Loc", "Obj")
ATTRS = (attr("Agent", "at", "Loc"), attr("Agent", "holding", "Obj"),
         attr("Obj", "at", "Loc"), attr("Obj", "w", "number", static=True),
         attr("Loc", "next", "Loc", is_set=True), attr("Loc", "contents", "Obj", is_set=True))
OBJS = ("R:Agent", "H:Agent", "L1:Loc", "L2:Loc", "L3:Loc", "O1:Obj", "O2:Obj", "O3:Obj")
INIT = (init("R", "at", "L1"), init("H", "at", "L1"), init("O1", "at", "L1"),
        init("O2", "at", "L1"), init("O3", "at", "L2"), init("O1", "w", 5), init("O2", "w", 2),
        init("O3", "w", 1))


def world(*, actions=(), methods=(), tasks=(), initial=(), myself=None, rules=(), goal=None,
          bm=(), objects=OBJS, costs_module=None):
    return domain(types=TYPES, attributes=ATTRS, objects=objects, myself=myself,
                  initial=INIT + tuple(initial), methods=methods, actions=actions, tasks=tasks,
                  goal=goal, rules=rules, bm=bm, costs_module=costs_module)


def names(result):
    return [(p.name,) + tuple(str(v) if isinstance(v, AttrName) else v for v in p.parameters)
            for p in result.primitives]


def plan(d, **options):
    """Solve, and replay the result with the independent validator (a disagreement is a bug
    in one of the two)."""
    opts = PlanOptions(**options)
    result = solve(d, opts)
    if result.optimal or result.report != "NO_PLAN":
        assert validate(d, result, opts) == []
    return result


# --------------------------------------------------------------------------- decomposition

def test_alternatives_cheapest_applicable_one():
    # S14.2: alternative 0 costs 5, alternative 1 costs 1 + 2 = 3, alternative 2 costs 0 but
    # its precondition (R.at == L2) is false: alternative 1 is the optimum.
    d = world(actions=(action("Exp", "Agent A", cost=5), action("C1", "Agent A", cost=1),
                       action("C2", "Agent A", cost=2), action("Free", "Agent A", cost=0)),
              methods=(method("M", "Agent A",
                              alt([sub(1, "Exp", "?A")]),
                              alt([sub(1, "C1", "?A"), sub(2, "C2", "?A", after=(1,))]),
                              alt([sub(1, "Free", "?A")], pre=[eq(("?A", "at"), "L2")])),),
              tasks=[sub(1, "M", "R")])
    r = plan(d)
    assert r.report == "OK" and r.optimal and r.planner == "procedural"
    assert names(r) == [("C1", "R"), ("C2", "R")]
    assert r.cost == 3 and r.objective == [(1, 3)] and r.penalties == {}
    [c] = r.compounds
    assert (c.id, c.name, c.method, c.children) == (3, "M", 1, [1, 2])
    assert r.root == [3]
    assert [(p.begin, p.end) for p in r.primitives] == [(0, 1), (1, 2)] and r.makespan == 2
    assert r.streams == {"R": [1, 2], "H": []}          # every agent (docs/semantics.md, S21)
    assert r.stats["nodes"] > 0 and "solve_s" in r.stats


def test_goal_skip_and_goal_false():
    # S14.1: the goal holds: no children, method None, the empty plan.
    m = method("M", "Agent A", alt([sub(1, "Go", "?A", "L2")]), goal=[eq(("?A", "at"), "L1")])
    go = action("Go", "Agent A, Loc L", eff=[assign(("?A", "at"), "?L")], cost=4)
    r = plan(world(actions=(go,), methods=(m,), tasks=[sub(1, "M", "R")]))
    assert r.report == "OK" and r.primitives == [] and r.cost == 0
    assert [(c.id, c.method, c.children) for c in r.compounds] == [(1, None, [])]
    assert r.root == [1] and r.makespan == 0 and r.objective == [(1, 0)]
    # the goal is false for H once H is elsewhere: the alternative is used
    r = plan(world(actions=(go,), methods=(m,), tasks=[sub(1, "M", "H")],
                   initial=[init("H", "at", "L3")]))
    assert names(r) == [("Go", "H", "L2")] and r.compounds[0].method == 0


def _pick_world(mode, order_fn=None, order_dir="<", costs_module=None):
    # O = <mode>(Obj, {O.at == L1}); Pick(A, O) costs O's weight: O1 5, O2 2 (O3 is at L2).
    pick = action("Pick", "Agent A, Obj O", eff=[assign(("?A", "holding"), "?O")],
                  cost=("?O", "w"))
    m = method("Get", "Agent A",
               alt([sub(1, "Pick", "?A", "?O")],
                   bindings=[select("O", "Obj", [eq(("?O", "at"), "L1")], mode=mode,
                                    order_fn=order_fn, order_dir=order_dir)]))
    return world(actions=(pick,), methods=(m,), tasks=[sub(1, "Get", "R")],
                 costs_module=costs_module)


def test_select_every_candidate_is_a_branch():
    r = plan(_pick_world("select"))
    assert names(r) == [("Pick", "R", "O2")] and r.cost == 2


def test_selectonce_first_candidate_only():
    r = plan(_pick_world("selectonce"))
    assert names(r) == [("Pick", "R", "O1")] and r.cost == 5


def test_selectordered(tmp_path):
    costs = tmp_path / "order.py"
    costs.write_text("def key(o):\n    return {'O1': 3, 'O2': 1, 'O3': 0}[o]\n")
    fn = Call("key", (Var("O"),))
    # ascending: O3 (0) is filtered out, then O2 (1): the only choice
    r = plan(_pick_world("selectordered", fn, "<", str(costs)))
    assert names(r) == [("Pick", "R", "O2")]
    # descending: O1 (3) first
    r = plan(_pick_world("selectordered", fn, ">", str(costs)))
    assert names(r) == [("Pick", "R", "O1")] and r.cost == 5


def test_unordered_siblings_every_linearization():
    # S14.3: X and Y unordered: both orders are branches; the sequence X then Y is
    # undesirable (penalty 10): the optimum is Y, X with penalty 0.
    x, y = action("X", "Agent A"), action("Y", "Agent A")
    rule = UndesirableSequence("xy", (PatternStep("X", (Var("P"),)), PatternStep("Y", (Var("P"),))),
                               Fraction(10))
    m = method("M", "Agent A", alt([sub(1, "X", "?A"), sub(2, "Y", "?A")]))
    r = plan(world(actions=(x, y), methods=(m,), tasks=[sub(1, "M", "R")], rules=(rule,)))
    assert names(r) == [("Y", "R"), ("X", "R")]
    assert r.objective == [(1, 2)] and r.penalties == {"xy": 0}
    assert r.compounds[0].children == [1, 2]
    # ordered 2 > 1: only X, Y
    m = method("M", "Agent A", alt([sub(1, "X", "?A"), sub(2, "Y", "?A", after=(1,))]))
    r = plan(world(actions=(x, y), methods=(m,), tasks=[sub(1, "M", "R")], rules=(rule,)))
    assert names(r) == [("X", "R"), ("Y", "R")]
    assert r.objective == [(1, 12)] and r.penalties == {"xy": 10}
    # the same at the root (S13)
    r = plan(world(actions=(x, y), tasks=[sub(1, "X", "R"), sub(2, "Y", "R")], rules=(rule,)))
    assert names(r) == [("Y", "R"), ("X", "R")] and r.root == [1, 2]


def _walk_world():
    # Walk(A): goal A.at == L3; otherwise step to a next location and walk again (recursion).
    step = action("Step", "Agent A, Loc L", pre=[member("?L", (("?A", "at"), "next"))],
                  eff=[assign(("?A", "at"), "?L")], cost=2, duration=3)
    walk = method("Walk", "Agent A",
                  alt([sub(1, "Step", "?A", "?L"), sub(2, "Walk", "?A", after=(1,))],
                      bindings=[select("L", "Loc", [member("?L", (("?A", "at"), "next"))])]),
                  goal=[eq(("?A", "at"), "L3")])
    return world(actions=(step,), methods=(walk,), tasks=[sub(1, "Walk", "R")],
                 initial=[init("L1", "next", "L2", op="<<="), init("L1", "next", "L3", op="<<="),
                          init("L2", "next", "L3", op="<<=")])


def test_recursion_and_bounds():
    d = _walk_world()
    r = plan(d)
    # L1 -> L3 directly (1 step) beats L1 -> L2 -> L3
    assert names(r) == [("Step", "R", "L3")] and r.cost == 2 and r.makespan == 3
    assert [(c.id, c.method, c.children) for c in r.compounds] == [(2, 0, [1, 3]),
                                                                    (3, None, [])]
    assert plan(d, max_steps=0).report == "NO_PLAN"
    # S17: the second Walk is at depth 2
    assert plan(d, max_depth=1).report == "NO_PLAN"
    assert plan(d, max_depth=2).report == "OK"


def test_infinite_recursion_is_bounded():
    loop = method("Loop", "Agent A", alt([sub(1, "Noop", "?A"), sub(2, "Loop", "?A", after=(1,))]))
    r = plan(world(actions=(action("Noop", "Agent A"),), methods=(loop,),
                   tasks=[sub(1, "Loop", "R")]), max_steps=10)
    assert r.report == "NO_PLAN" and r.optimal
    # recursion without actions is bounded by the depth
    loop0 = method("Loop", "Agent A", alt([sub(1, "Loop", "?A")]))
    r = plan(world(methods=(loop0,), tasks=[sub(1, "Loop", "R")]), max_steps=10)
    assert r.report == "NO_PLAN"


def test_problem_goal():
    go = action("Go", "Agent A, Loc L", eff=[assign(("?A", "at"), "?L")])
    m = method("M", "Agent A", alt([sub(1, "Go", "?A", "L2")]), alt([sub(1, "Go", "?A", "L3")]))
    d = world(actions=(go,), methods=(m,), tasks=[sub(1, "M", "R")],
              goal=[eq(("R", "at"), "L3")])
    r = plan(d)
    assert names(r) == [("Go", "R", "L3")] and r.compounds[0].method == 1


# --------------------------------------------------------------------------- effects (S16)

def _effects_plan(effects, goal, pre=()):
    a = action("Do", "Agent A, Agent B", pre=pre, eff=effects)
    return plan(world(actions=(a,), tasks=[sub(1, "Do", "R", "H")], goal=goal,
                      initial=[init("H", "at", "L2")]))


def test_simultaneous_assignment():
    swap = [assign(("?A", "at"), ("?B", "at")), assign(("?B", "at"), ("?A", "at"))]
    assert _effects_plan(swap, [eq(("R", "at"), "L2"), eq(("H", "at"), "L1")]).report == "OK"
    assert _effects_plan(swap, [eq(("R", "at"), "L2"), eq(("H", "at"), "L2")]).report == "NO_PLAN"


def test_conditional_forall_and_set_effects():
    effects = [
        if_([eq(("?A", "at"), "L1")], [assign(("?A", "holding"), "O1")],
            [assign(("?A", "holding"), "O2")]),
        if_([eq(("?B", "at"), "L1")], [assign(("?B", "holding"), "O1")],
            [assign(("?B", "holding"), "O2")]),
        forall_eff("Obj", "X", [eq(("?X", "at"), "L1")], [assign(("?X", "at"), "L3"),
                                                          add(("L3", "contents"), "?X")]),
        # set updates apply in order, each on the current set (S16; the FORALL above adds
        # both O1 and O2 to L3.contents)
        add(("L2", "contents"), "O3"), add(("L2", "contents"), "O2"),
        remove(("L2", "contents"), "O3"), remove(("L1", "contents"), "O1"),
        assign(("O3", "at"), (("?A", "holding"), "at")),
    ]
    goal = [eq(("R", "holding"), "O1"), eq(("H", "holding"), "O2"),
            eq(("O1", "at"), "L3"), eq(("O2", "at"), "L3"), eq(("O3", "at"), "L1"),
            member("O1", ("L3", "contents")), member("O2", ("L3", "contents")),
            member("O3", ("L3", "contents"), negated=True),
            member("O2", ("L2", "contents")), member("O3", ("L2", "contents"), negated=True),
            member("O1", ("L1", "contents"), negated=True)]
    # O3.at = A.holding.at, read before the action: R holds nothing -> ⊥ -> NULL (S16)
    goal[4] = eq(("O3", "at"), "NULL")
    # (not replayed by the validator, which reads S16's "old set" as the set before the
    # action, so that the later of two updates of one set wins: reported as a question)
    a = action("Do", "Agent A, Agent B", eff=effects)
    r = solve(world(actions=(a,), tasks=[sub(1, "Do", "R", "H")], goal=goal,
                    initial=[init("H", "at", "L2")]), PlanOptions())
    assert r.report == "OK"


def test_chain_through_null_is_false_and_null_compares():
    # S4/S5: R.holding is NULL: R.holding.at is ⊥ (both == and != false); R.holding == NULL holds
    a = action("Do", "Agent A", pre=[Not_(eq((("?A", "holding"), "at"), "L1")),
                                     Not_(ne((("?A", "holding"), "at"), "L1")),
                                     eq(("?A", "holding"), "NULL")])
    assert plan(world(actions=(a,), tasks=[sub(1, "Do", "R")])).report == "OK"


# --------------------------------------------------------------------------- belief management

def _bm_world(initial, actions_=(), tasks=None, extra_agents=(), rules=()):
    pick = action("Pick", "Agent A, Obj O",
                  pre=[eq(("?O", "at"), ("?A", "at")), eq(("?A", "holding"), "NULL")],
                  eff=[assign(("?A", "holding"), "?O"), assign(("?O", "at"), "NULL")])
    objs = OBJS + tuple(extra_agents)
    return world(actions=(pick, INFORM, CONTRADICT, ASK) + tuple(actions_), myself="R",
                 bm=BM, initial=initial, objects=objs, rules=rules,
                 tasks=tasks if tasks is not None else [sub(1, "Pick", "H", "O1")])


def test_information():
    # S15.2: H's O1.at is unknown -> Inform(R, H, O1, at) before Pick(H, O1)
    r = plan(_bm_world([init("O1", "at", UNKNOWN, agent="H")]))
    assert names(r) == [("Inform", "R", "H", "O1", "at"), ("Pick", "H", "O1")]
    assert [p.communication for p in r.primitives] == ["information", None]
    assert r.cost == 2 and r.root == [1, 2]
    # S19: the inform writes O1(H).at, which the pick reads (S19: E(P).a for its participant)
    assert [(l.source, l.target, l.variables) for l in r.links] == [(1, 2, ["O1(H).at"])]
    assert r.streams == {"R": [1], "H": [1, 2]}
    assert [(p.begin, p.end) for p in r.primitives] == [(0, 2), (2, 3)] and r.makespan == 3


def test_information_inside_a_method():
    # communication actions are children of the parent of their action, just before it
    m = method("M", "Agent A", alt([sub(1, "Pick", "?A", "O1")]))
    r = _bm_world_m([init("O1", "at", UNKNOWN, agent="H")], m)
    assert [c.children for c in r.compounds] == [[1, 2]] and r.root == [3]


def _bm_world_m(initial, m):
    d = _bm_world(initial, tasks=[sub(1, "M", "H")])
    return plan(replace(d, methods=(m,)))


def test_contradiction():
    r = plan(_bm_world([init("O1", "at", "L2", agent="H")]))
    assert names(r) == [("Contradict", "R", "H", "O1", "at"), ("Pick", "H", "O1")]
    assert r.primitives[0].communication == "contradiction" and r.cost == 3


def test_known_is_consistent():
    r = plan(_bm_world([init("O1", "at", KNOWN, agent="H")]))
    assert names(r) == [("Pick", "H", "O1")]


def test_null_information_for_a_whole_entity():
    # S15.2: every attribute of O1 is unknown to H -> one Inform with T = NULL, which copies
    # every attribute (S16), so nothing else is needed.
    r = plan(_bm_world([init("O1", None, UNKNOWN, agent="H")]))
    assert names(r) == [("Inform", "R", "H", "O1", None), ("Pick", "H", "O1")]
    assert r.primitives[0].parameters[3] is None
    # the inform writes both attributes of O1 for H; the pick reads O1(H).at only
    assert [(l.source, l.target, l.variables) for l in r.links] == [(1, 2, ["O1(H).at"])]


def test_two_inconsistencies_in_canonical_order():
    # participants first, then variables in S9 order: H.at (entity H) before O1.at
    r = plan(_bm_world([init("O1", "at", UNKNOWN, agent="H"), init("H", "at", "L3", agent="H")]))
    assert names(r) == [("Contradict", "R", "H", "H", "at"), ("Inform", "R", "H", "O1", "at"),
                        ("Pick", "H", "O1")]
    assert r.cost == 4


def test_unmapped_or_inapplicable_communication_has_no_plan():
    d = _bm_world([init("O1", "at", UNKNOWN, agent="H")])
    r = plan(replace(d, belief_management=(("contradiction", "Contradict"),)))
    assert r.report == "NO_PLAN"
    picky = action("Inform", "Agent A, Agent B, Entity E, Attribute T",
                   pre=[eq(("?A", "at"), "L3")], comm=True)
    d2 = replace(d, actions=tuple(picky if a.name == "Inform" else a for a in d.actions))
    assert plan(d2).report == "NO_PLAN"


def test_question():
    # S10/S11: myself does not know O1.at, H knows: the plan is the question alone
    r = plan(_bm_world([init("O1", "at", UNKNOWN, agent="R"), init("O1", "at", KNOWN, agent="H")]))
    assert r.report == "QUESTION"
    assert names(r) == [("Ask", "R", "H", "O1", "at")]
    assert r.primitives[0].communication == "question" and r.root == [1] and r.compounds == []
    assert r.objective == [(1, 3)] and r.cost == 3 and r.penalties == {}
    assert (r.question.agent, r.question.entity, r.question.attribute) == ("H", "O1", "at")


def test_question_goes_to_a_knowing_participant_first():
    # G (declared after H) is the action's participant and knows; H knows too
    initial = [init("O1", "at", UNKNOWN, agent="R"), init("O1", "at", KNOWN, agent="H"),
               init("O1", "at", KNOWN, agent="G")]
    r = plan(_bm_world(initial, tasks=[sub(1, "Pick", "G", "O1")], extra_agents=("G:Agent",)))
    assert r.question.agent == "G"
    # myself's own action: the first agent in declaration order who knows
    r = plan(_bm_world(initial, tasks=[sub(1, "Pick", "R", "O1")], extra_agents=("G:Agent",)))
    assert r.question.agent == "H"


def test_no_knower_has_no_plan():
    r = plan(_bm_world([init("O1", "at", UNKNOWN, agent="R"),
                        init("O1", "at", UNKNOWN, agent="H")]))
    assert r.report == "NO_PLAN"


def test_complete_plan_preferred_to_question():
    # alternative 0 asks (cost 3), alternative 1 is complete but costs 10
    expensive = action("Long", "Agent A", cost=10)
    m = method("M", "Agent A", alt([sub(1, "Pick", "?A", "O1")]), alt([sub(1, "Long", "?A")]))
    d = _bm_world([init("O1", "at", UNKNOWN, agent="R"), init("O1", "at", KNOWN, agent="H")],
                  actions_=(expensive,), tasks=[sub(1, "M", "H")])
    r = plan(replace(d, methods=(m,)))
    assert r.report == "OK" and names(r) == [("Long", "H")] and r.cost == 10


def test_question_in_a_method_goal_and_select_filter():
    m = method("M", "Agent A", alt([sub(1, "Pick", "?A", "O2")]),
               goal=[eq(("O1", "at"), "L1")])
    d = _bm_world([init("O1", "at", UNKNOWN, agent="R"), init("O1", "at", KNOWN, agent="H")],
                  tasks=[sub(1, "M", "R")])
    r = plan(replace(d, methods=(m,)))
    assert r.report == "QUESTION" and r.question.entity == "O1"
    # selectonce: a question on the first candidate ends the branch, although O2 qualifies
    m2 = method("M", "Agent A", alt([sub(1, "Pick", "?A", "?O")],
                                    bindings=[select("O", "Obj", [eq(("?O", "at"), "L1")],
                                                     mode="selectonce")]))
    r = plan(replace(d, methods=(m2,)))
    assert r.report == "QUESTION"
    # select: O1's branch asks, O2's branch is a complete plan, which is preferred
    m3 = method("M", "Agent A", alt([sub(1, "Pick", "?A", "?O")],
                                    bindings=[select("O", "Obj", [eq(("?O", "at"), "L1")])]))
    r = plan(replace(d, methods=(m3,)))
    assert r.report == "OK" and names(r) == [("Pick", "R", "O2")]


def test_belief_effects_and_participants():
    # S16: a plain target writes myself and the participants; a belief target one agent only.
    tell = action("Tell", "Agent A, Agent B",
                  eff=[assign(("O2", "at"), "L3"), assign(("O1", "at", "H"), "L2")])
    check = action("Check", "Agent A, Agent B",
                   pre=[eq(("O2", "at", "H"), "L3"), eq(("O1", "at", "H"), "L2"),
                        eq(("O1", "at"), "L1")])
    r = plan(_bm_world([], actions_=(tell, check),
                       tasks=[sub(1, "Tell", "R", "H"), sub(2, "Check", "R", "R", after=(1,))]))
    assert names(r) == [("Tell", "R", "H"), ("Check", "R", "R")]
    assert [l.variables for l in r.links] == [["O1(H).at", "O2(H).at"]]      # S9 order


def test_no_myself_means_no_communication():
    # S3: without myself there is one shared state; H's belief is H's state, no Inform
    d = _bm_world([])
    d = replace(d, myself=None)
    r = plan(d)
    assert names(r) == [("Pick", "H", "O1")]


# --------------------------------------------------------------------------- social rules

def _two_agent_world(rules=(), extra=()):
    # Job(X) for X in {O1, O2}: done by R (cost 1) or H (cost 2), alternatives of Do.
    work = action("Work", "Agent A, Obj O", eff=[assign(("?O", "at"), "L3")],
                  cost=1, duration=2)
    hwork = action("HWork", "Agent A, Obj O", eff=[assign(("?O", "at"), "L3")],
                   cost=2, duration=2)
    m = method("Do", "Obj O",
               alt([sub(1, "Work", "R", "?O")]), alt([sub(1, "HWork", "H", "?O")]))
    return world(actions=(work, hwork) + tuple(extra), methods=(m,), rules=rules,
                 tasks=[sub(1, "Do", "O1"), sub(2, "Do", "O2", after=(1,))])


def test_schedule_of_a_two_agent_plan():
    # R does O1 (no rule: both by R costs 2; with effort balancing H does one).
    rule = EffortBalancing(("R", "H"), Fraction(3))
    r = plan(_two_agent_world(rules=(rule,)))
    # R,R: cost 2, |2 - 0| * 3 = 6 -> 8;  R,H: 3 + |1 - 2| * 3 = 6;  H,R: 6;  H,H: 4 + 12
    assert r.objective == [(1, 6)] and r.penalties == {"effortBalancing": 3} and r.cost == 3
    assert names(r) == [("Work", "R", "O1"), ("HWork", "H", "O2")]
    # no shared participant, no shared variable: the two run in parallel
    assert [(p.begin, p.end) for p in r.primitives] == [(0, 2), (0, 2)] and r.makespan == 2
    assert r.streams == {"R": [1], "H": [2]} and r.links == []
    assert r.root == [3, 4]
    r = plan(_two_agent_world(rules=(rule,)), disabled_rules=frozenset({"effortBalancing"}))
    assert r.objective == [(1, 2)] and r.penalties == {}


def test_undesirable_state_counts_states_after_each_action():
    # O1 at L3 is undesirable (penalty 5): R,R puts O1 there at step 1: states after steps 1
    # and 2 -> 10; every plan moves O1 at step 1, so the optimum stays R,R: 2 + 10.
    rule = UndesirableState("o1away", conds(eq(("O1", "at"), "L3")), Fraction(5))
    r = plan(_two_agent_world(rules=(rule,)))
    assert r.objective == [(1, 12)] and r.penalties == {"o1away": 10}


def test_intricate_links_and_wasted_time():
    # Use(A, O) needs O at L3: a causal link from the step that moved O.
    use = action("Use", "Agent A, Obj O", pre=[eq(("?O", "at"), "L3")], cost=1, duration=1)
    m = method("Job", "Agent B", alt([sub(1, "Do", "O1"), sub(2, "Use", "?B", "O1", after=(1,))]))
    d = _two_agent_world(extra=(use,))
    base = replace(d, methods=d.methods + (m,), problem=replace(d.problem, tasks=(sub(1, "Job", "H"),)))
    # no rule: Work by R (1) + Use by H (1) = 2; link 1 -> 2 on O1.at, actors differ
    r = plan(base)
    assert names(r) == [("Work", "R", "O1"), ("Use", "H", "O1")] and r.cost == 2
    assert [(l.source, l.target, l.variables) for l in r.links] == [(1, 2, ["O1.at"])]
    assert [(p.begin, p.end) for p in r.primitives] == [(0, 2), (2, 3)]
    # intricate links weight 2: R's Work costs 1 + 2 = 3 vs H's HWork 2 + 0: H does both
    r = plan(replace(base, social_rules=(IntricateLinks(Fraction(2)),)))
    assert names(r) == [("HWork", "H", "O1"), ("Use", "H", "O1")]
    assert r.objective == [(1, 3)] and r.penalties == {"intricateLinks": 0}
    # priority 2: the rule dominates whatever the cost
    r = plan(replace(base, social_rules=(IntricateLinks(Fraction(1, 2), priority=2),)))
    assert r.objective == [(2, 0), (1, 3)]
    # wastedTime for H: his stream is the one Use: no idle time
    r = plan(replace(base, social_rules=(WastedTime(("H",), Fraction(1)),)))
    assert r.penalties == {"wastedTime": 0} and r.cost == 2


def test_wasted_time_counts_idle_time():
    # H acts twice, R's long action in between is linked to H's second action
    a1 = action("H1", "Agent A", eff=[assign(("O1", "at"), "L2")], duration=1)
    a2 = action("R1", "Agent A", pre=[eq(("O1", "at"), "L2")], eff=[assign(("O2", "at"), "L2")],
                duration=5)
    a3 = action("H2", "Agent A", pre=[eq(("O2", "at"), "L2")], duration=1)
    d = world(actions=(a1, a2, a3), tasks=[sub(1, "H1", "H"), sub(2, "R1", "R", after=(1,)),
                                           sub(3, "H2", "H", after=(2,))],
              rules=(WastedTime(("H", "R"), Fraction(3, 2)),))
    r = plan(d)
    # H: [0,1] and [6,7]: 7 - 0 - 2 = 5 idle; R: one action, 0 idle: 1.5 * 5 = 7.5
    assert [(p.begin, p.end) for p in r.primitives] == [(0, 1), (1, 6), (6, 7)]
    assert r.penalties == {"wastedTime": Fraction(15, 2)} and r.objective == [(1, Fraction(21, 2))]


def test_undesirable_sequence_skips_communication():
    initial = [init("O1", "at", UNKNOWN, agent="H")]
    rule = UndesirableSequence("twice", (PatternStep("Noop", (Var("A"),)),
                                         PatternStep("Pick", (Var("A"), ObjRef("O1")))),
                               Fraction(7))
    noop = action("Noop", "Agent A")
    r = plan(_bm_world(initial, actions_=(noop,),
                       tasks=[sub(1, "Noop", "H"), sub(2, "Pick", "H", "O1", after=(1,))],
                       rules=(rule,)))
    # Noop(H), Inform(R, H, O1, at), Pick(H, O1): the inform is skipped: the pattern matches
    assert names(r)[1][0] == "Inform" and r.penalties == {"twice": 7}
    assert r.objective == [(1, 3 + 7)]


def test_first_and_time_limit():
    d = _two_agent_world()
    r = plan(d, first=True)
    assert r.report == "OK" and r.optimal is False
    r = plan(d, time_limit=1e-9)     # passed before the search starts
    assert r.optimal is False


def test_input_errors():
    # S4: an attribute the entity's type lacks reads as undefined, so the comparison is false
    # (the front end's static checks report such a name before planning)
    bad = action("Do", "Agent A", pre=[eq(("?A", "nosuch"), "L1")])
    assert plan(world(actions=(bad,), tasks=[sub(1, "Do", "R")])).report == "NO_PLAN"
    with pytest.raises(HatpError):
        plan(world(tasks=[sub(1, "Nothing", "R")]))


# --------------------------------------------------------------------------- more constructs

def test_question_from_an_if_in_effects():
    # S10: an IF inside effects asks too (after the consistency check, in the state reached);
    # only an IF of the branch taken
    look = action("Look", "Agent A", eff=[if_([eq(("O1", "at"), "L1")],
                                              [assign(("?A", "holding"), "O1")])])
    known = [init("O1", "at", UNKNOWN, agent="R"), init("O1", "at", KNOWN, agent="H")]
    r = plan(_bm_world(known, actions_=(look,), tasks=[sub(1, "Look", "R")]))
    assert r.report == "QUESTION" and r.question.entity == "O1"
    nobody = [init("O1", "at", UNKNOWN, agent="R")]
    assert plan(_bm_world(nobody, actions_=(look,), tasks=[sub(1, "Look", "R")])).report == "NO_PLAN"
    nested = action("Look", "Agent A", eff=[
        if_([eq(("?A", "at"), "L2")], [if_([eq(("O1", "at"), "L1")], [])])])
    r = plan(_bm_world(known, actions_=(nested,), tasks=[sub(1, "Look", "R")]))
    assert r.report == "OK"          # R is not at L2: the inner IF is not on the branch taken


def test_belief_literals_and_whole_entity_unknown():
    # S2: E(A) = unknown makes every attribute unknown to A; S5: == unknown / != known
    check = action("Check", "Agent A",
                   pre=[eq(("O1", "at", "H"), "unknown"), eq(("O1", "w", "H"), "unknown"),
                        ne(("O2", "at", "H"), "known"), eq(("O2", "at", "H"), "L1"),
                        Not_(eq(("O1", "at", "H"), "L1")), Not_(ne(("O1", "at", "H"), "L1"))])
    r = plan(_bm_world([init("O1", None, UNKNOWN, agent="H")], actions_=(check,),
                       tasks=[sub(1, "Check", "R")]))
    assert r.report == "OK" and names(r) == [("Check", "R")]
    # a belief read is not a read of myself's state: no link to a write of O1.at
    assert r.primitives[0].communication is None


def test_initial_set_add_on_unknown_and_agent_overrides():
    # S2: <<= on a set unknown to the agent makes it {v}; E.a = v without agent is for all
    check = action("Check", "Agent A",
                   pre=[member("L2", ("L1", "next", "H")), member("L3", ("L1", "next", "H"),
                                                                  negated=True),
                        member("L3", ("L1", "next")), cmp("==", ("L2", "next"), ("L3", "next"))])
    initial = [init("L1", "next", "L3", op="<<="), init("L1", "next", UNKNOWN, agent="H"),
               init("L1", "next", "L2", agent="H", op="<<=")]
    r = plan(_bm_world(initial, actions_=(check,), tasks=[sub(1, "Check", "R")]))
    assert r.report == "OK"


def test_size_exist_forall_or():
    check = action("Check", "Agent A", pre=[
        Compare("==", Size(T(("L1", "next"))), T(2)),
        forall("Obj", "X", [eq(("?X", "at"), "L1")], [cmp(">", ("?X", "w"), 1)]),
        forall("Obj", "X", [], [cmp(">", ("?X", "w"), 1)], kind="exist"),
        Not_(forall("Obj", "X", [], [cmp(">", ("?X", "w"), 9)], kind="exist")),
        Or_([eq("L1", "L2")], [eq(("?A", "at"), "L1")]),
        cmp("<", ("O3", "w"), Fraction(3, 2)), Not_(cmp("<", ("?A", "at"), 3))])
    initial = [init("L1", "next", "L2", op="<<="), init("L1", "next", "L3", op="<<=")]
    assert plan(world(actions=(check,), tasks=[sub(1, "Check", "R")], initial=initial)).report == "OK"


def test_cheapest_question_among_question_branches():
    # two alternatives ask about different variables; the question action's cost depends on
    # the entity asked about (static weight: O1 5, O2 2)
    ask = action("Ask", "Agent A, Agent B, Entity E, Attribute T", cost=("?E", "w"), comm=True)
    m = method("M", "Agent A", alt([sub(1, "Pick", "?A", "O1")]), alt([sub(1, "Pick", "?A", "O2")]))
    initial = [init("O1", "at", UNKNOWN, agent="R"), init("O1", "at", KNOWN, agent="H"),
               init("O2", "at", UNKNOWN, agent="R"), init("O2", "at", KNOWN, agent="H")]
    d = _bm_world(initial, tasks=[sub(1, "M", "R")])
    d = replace(d, methods=(m,), actions=tuple(ask if a.name == "Ask" else a for a in d.actions))
    r = plan(d)
    assert r.report == "QUESTION" and r.question.entity == "O2" and r.objective == [(1, 2)]


def test_priorities_and_switching_a_rule_off():
    rule = UndesirableState("away", conds(eq(("O1", "at"), "L3")), Fraction(1), priority=3)
    # every plan moves O1 at step 1: 2 states; priority 3 first, then 1 (cost); no priority 2
    r = plan(_two_agent_world(rules=(rule,)))
    assert r.objective == [(3, 2), (1, 2)] and r.penalties == {"away": 2}
    r = plan(_two_agent_world(rules=(rule,)), disabled_rules=frozenset({"away"}))
    assert r.objective == [(1, 2)] and r.penalties == {}


def test_selectordered_ties_keep_declaration_order(tmp_path):
    costs = tmp_path / "order.py"
    costs.write_text("def key(o):\n    return 1\n")
    r = plan(_pick_world("selectordered", Call("key", (Var("O"),)), ">", str(costs)))
    assert names(r) == [("Pick", "R", "O1")]
