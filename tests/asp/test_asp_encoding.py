"""Encoding unit tests for the ASP planner: one tiny domain per construct, the exact plan or
objective worked out by hand from docs/semantics.md.

Domains are written in HATP and parsed (translator/frontend/parser.py); two tests build the model
directly so that the ASP side does not depend on the parser only.
"""

from __future__ import annotations

import dataclasses
import os
import tempfile
from fractions import Fraction

import pytest

from translator.model import (AGENT, And, Action, Assign, AttrRef, Attribute, Compare, Domain,
                              EntityType, InitialValue, Lit, Method, Decomposition, Obj, ObjRef,
                              Param, Problem, Subtask, Var, UNKNOWN, KNOWN)
from translator.options import PlanOptions
from translator.frontend.parser import parse_hatp
from translator.asp.translate import reify
from translator.asp.solve import AspSession, solve, program_text

OPTS = PlanOptions(max_steps=12)


def dom(facts: str, htn: str, tasks: str, social: str = "", world: str = "") -> Domain:
    text = ("factdatabase {\n" + facts + "\n}\nHTN {\n" + htn + "\n}\n"
            + (("socialrules {\n" + social + "\n}\n") if social else "")
            + "problem {\n tasks { " + tasks + " };\n"
            + (("world { " + world + " };\n") if world else "") + "}\n")
    return parse_hatp(text, "test.hatp")


def steps(r):
    return [(p.name,) + tuple(str(x) for x in p.parameters) for p in r.primitives]


# A robot R (myself) and a human H in one room, two tapes, two bins.
BASE = """
  define entityType Tape;
  define entityType Bin;
  define entityAttributes Agent { static atom string type; dynamic atom Tape holding; }
  define entityAttributes Tape { dynamic atom Bin isIn; static atom number price; }
  define entityAttributes Bin { dynamic set Agent reach; dynamic atom number count; }
  R = myself;
  H = new Agent;
  T1 = new Tape;
  T2 = new Tape;
  B1 = new Bin;
  B2 = new Bin;
  R.type = "robot"; H.type = "human";
  T1.price = 3; T2.price = 1;
  B1.reach <<= R; B1.reach <<= H; B2.reach <<= H;
  B1.count = 0; B2.count = 0;
"""

ACTIONS = """
  action Pick(Agent A, Tape O) {
    preconditions { A.holding == NULL; };
    effects { A.holding = O; };
    cost { 2 };
  }
  action Drop(Agent A, Tape O, Bin C) {
    preconditions { A.holding == O; A in C.reach; };
    effects { A.holding = NULL; O.isIn = C; };
    cost { 1 };
  }
  action Wait(Agent A) { preconditions { }; effects { }; cost { 5 }; }
"""


# --------------------------------------------------------------------------- decomposition

def test_alternatives_cheapest_wins():
    d = dom(BASE, ACTIONS + """
      method Put(Tape O, Bin C) {
        { preconditions { }; subtasks { 1: Wait(R); 2: Pick(R, O) > 1; 3: Drop(R, O, C) > 2; }; }
        { preconditions { }; subtasks { 1: Pick(R, O); 2: Drop(R, O, C) > 1; }; }
      }""", "1: Put(T1, B1);")
    r = solve(d, OPTS)
    assert r.report == "OK" and r.optimal
    assert steps(r) == [("Pick", "R", "T1"), ("Drop", "R", "T1", "B1")]
    assert r.cost == 3 and r.objective == [(1, 3)]
    assert [c.method for c in r.compounds] == [1]
    assert r.compounds[0].id == 3 and r.compounds[0].children == [1, 2] and r.root == [3]


def test_goal_skip_has_no_children():
    d = dom(BASE + "T1.isIn = B1;", ACTIONS + """
      method Put(Tape O, Bin C) {
        goal { O.isIn == C; };
        { preconditions { }; subtasks { 1: Pick(R, O); 2: Drop(R, O, C) > 1; }; }
      }""", "1: Put(T1, B1); 2: Put(T2, B1) > 1;")
    r = solve(d, OPTS)
    assert steps(r) == [("Pick", "R", "T2"), ("Drop", "R", "T2", "B1")]
    assert [(c.name, c.parameters, c.method, c.children) for c in r.compounds] == [
        ("Put", ("T1", "B1"), None, []), ("Put", ("T2", "B1"), 0, [1, 2])]
    assert r.root == [3, 4]


SEL = """
  action Take(Agent A, Tape O) { preconditions { }; effects { A.holding = O; }; cost { O.price }; }
  method Get() {
    { preconditions { }; subtasks { O = %s(Tape, { O.isIn == NULL; }%s); 1: Take(R, O); }; }
  }"""


def test_select_branches_on_every_candidate():
    r = solve(dom(BASE, SEL % ("SELECT", ""), "1: Get();"), OPTS)
    assert steps(r) == [("Take", "R", "T2")] and r.cost == 1


def test_selectonce_takes_the_first_candidate_only():
    r = solve(dom(BASE, SEL % ("SELECTONCE", ""), "1: Get();"), OPTS)
    assert steps(r) == [("Take", "R", "T1")] and r.cost == 3


def test_selectonce_skips_candidates_whose_filter_fails():
    r = solve(dom(BASE + "T1.isIn = B2;", SEL % ("SELECTONCE", ""), "1: Get();"), OPTS)
    assert steps(r) == [("Take", "R", "T2")]


def test_selectordered_sorts_by_the_order_function():
    with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as fh:
        fh.write("def prio(o):\n    return {'T1': 2, 'T2': 1}[o]\n")
    try:
        d = dom(BASE, SEL % ("SELECTORDERED", ", prio(O), <"), "1: Get();")
        d = dataclasses.replace(d, costs_module=fh.name)
        r = solve(d, OPTS)
        assert steps(r) == [("Take", "R", "T2")]
        d2 = dataclasses.replace(dom(BASE, SEL % ("SELECTORDERED", ", prio(O), >"), "1: Get();"),
                                 costs_module=fh.name)
        assert steps(solve(d2, OPTS)) == [("Take", "R", "T1")]
    finally:
        os.unlink(fh.name)


def test_unordered_siblings_take_the_only_order_that_works():
    # Drop needs the hand holding T1, so Pick must come first although 1 and 2 are unordered
    d = dom(BASE, ACTIONS + """
      method Put() { { preconditions { }; subtasks { 1: Drop(R, T1, B1); 2: Pick(R, T1); }; } }""",
            "1: Put();")
    r = solve(d, OPTS)
    assert steps(r) == [("Pick", "R", "T1"), ("Drop", "R", "T1", "B1")]
    assert r.compounds[0].children == [1, 2]


def test_unordered_roots_every_linearization():
    d = dom(BASE, ACTIONS, "1: Drop(R, T1, B1); 2: Pick(R, T1);")
    assert steps(solve(d, OPTS)) == [("Pick", "R", "T1"), ("Drop", "R", "T1", "B1")]


REC = """
  action Inc(Bin C) { preconditions { }; effects { C.count = C.count + 1; }; }
"""


def test_recursion_and_the_step_bound():
    # Fill(C): goal C holds T1 and T2; else drop one tape and recurse (S17)
    htn = ACTIONS + """
      method Fill(Bin C) {
        goal { T1.isIn == C; T2.isIn == C; };
        { preconditions { }; subtasks { O = SELECT(Tape, { O.isIn != C; });
                                        1: Pick(R, O); 2: Drop(R, O, C) > 1; 3: Fill(C) > 2; }; }
      }"""
    d = dom(BASE, htn, "1: Fill(B1);")
    r = solve(d, OPTS)
    assert r.report == "OK" and r.cost == 6 and len(r.primitives) == 4
    assert [c.method for c in r.compounds] == [0, 0, None]
    assert solve(d, PlanOptions(max_steps=3)).report == "NO_PLAN"
    assert solve(d, PlanOptions(max_steps=12, max_depth=2)).report == "NO_PLAN"
    assert solve(d, PlanOptions(max_steps=12, max_depth=3)).report == "OK"


# --------------------------------------------------------------------------- state

def test_conditional_forall_and_set_effects():
    htn = ACTIONS + """
      action Mark(Agent A, Tape O) {
        preconditions { };
        effects {
          IF { O.isIn == NULL; } { O.isIn = B2; } ELSE { O.isIn = B1; };
          FORALL(Bin C, { A in C.reach; }, { C.reach =>> A; });
          B2.reach <<= R;
        };
      }
      action CheckA() { preconditions { T1.isIn == B2; T2.isIn == B1; R not in B1.reach;
                                        R in B2.reach; H not in B1.reach; H not in B2.reach; }; effects { }; }
      action CheckB() { preconditions { H in B1.reach; H in B2.reach; R in B2.reach; }; effects { }; }"""
    d = dom(BASE + "T2.isIn = B2;", htn, "1: Mark(R, T1); 2: Mark(H, T2) > 1; 3: CheckA() > 2;")
    r = solve(d, OPTS)
    assert r.report == "OK"
    assert steps(r)[-1] == ("CheckA",)
    # the FORALL filter reads the state before the action: R leaves B1 only
    d2 = dom(BASE + "T2.isIn = B2;", htn, "1: Mark(R, T1); 2: CheckB() > 1;")
    assert solve(d2, OPTS).report == "OK"


def test_simultaneous_effects_read_the_state_before():
    htn = ACTIONS + """
      action Swap() { preconditions { }; effects { T1.isIn = T2.isIn; T2.isIn = T1.isIn; }; }
      action Check() { preconditions { T1.isIn == B2; T2.isIn == B1; }; effects { }; }"""
    d = dom(BASE + "T1.isIn = B1; T2.isIn = B2;", htn, "1: Swap(); 2: Check() > 1;")
    assert solve(d, OPTS).report == "OK"


def test_inertia_keeps_values_across_ticks():
    htn = ACTIONS + """
      method Twice() { { preconditions { }; subtasks { 1: Pick(R, T1); 2: Other() > 1; 3: Drop(R, T1, B1) > 2; }; } }
      method Other() { { preconditions { }; subtasks { 1: Pick(H, T2); }; } }"""
    r = solve(dom(BASE, htn, "1: Twice();"), OPTS)
    assert steps(r) == [("Pick", "R", "T1"), ("Pick", "H", "T2"), ("Drop", "R", "T1", "B1")]
    assert r.compounds[0].children == [1, 5, 3] and r.compounds[1].children == [2]


def test_direct_model_without_myself():
    # S3: no myself, one shared state; the model is built directly (no parser)
    d = Domain(
        types=(EntityType("Tape"),),
        attributes=(Attribute(AGENT, "holding", False, False, "Tape"),),
        objects=(Obj("A", AGENT), Obj("T", "Tape")),
        myself=None,
        initial=(),
        methods=(Method("Get", (), None, (Decomposition(And(()), (), (Subtask(1, "Grab", (ObjRef("A"), ObjRef("T"))),)),)),),
        actions=(Action("Grab", (Param("X", AGENT), Param("O", "Tape")),
                        And((Compare("==", AttrRef(Var("X"), "holding"), Lit(None)),)),
                        (Assign(AttrRef(Var("X"), "holding"), Var("O")),), Lit(Fraction(3, 2)), Lit(2)),),
        problem=Problem(tasks=(Subtask(1, "Get", ()),)),
    )
    r = solve(d, OPTS)
    assert steps(r) == [("Grab", "A", "T")] and r.cost == Fraction(3, 2) and r.makespan == 2


# --------------------------------------------------------------------------- beliefs and communication

COMM = """
  action Give(Agent A, Agent B, Tape O) {
    preconditions { A.holding == O; B.holding == NULL; O.isIn == NULL; };
    effects { A.holding = NULL; B.holding = O; };
    cost { 1 };
  }
  action Look(Agent A, Tape O) { preconditions { O.isIn == B1; }; effects { }; cost { 1 }; }
  commAction Inform(Agent A, Agent B, Entity E, Attribute T) { preconditions { }; effects { }; cost { 10 }; duration { 2 }; }
  commAction Contradict(Agent A, Agent B, Entity E, Attribute T) { preconditions { }; effects { }; cost { 20 }; }
  commAction Ask(Agent A, Agent B, Entity E, Attribute T) { preconditions { A.type == "robot"; }; effects { }; cost { 7 }; }
  beliefManagement { information { Inform; }; contradiction { Contradict; }; question { Ask; }; }
"""


def test_information_before_the_action():
    d = dom(BASE + "T1.isIn = B1; T1(H).isIn = unknown;", ACTIONS + COMM, "1: Look(H, T1);")
    r = solve(d, OPTS)
    assert steps(r) == [("Inform", "R", "H", "T1", "isIn"), ("Look", "H", "T1")]
    assert r.primitives[0].communication == "information" and r.cost == 11
    assert (r.primitives[0].begin, r.primitives[0].end, r.primitives[1].begin) == (0, 2, 2)
    assert [(l.source, l.target, l.variables) for l in r.links] == [(1, 2, ["T1(H).isIn"])]
    assert r.streams == {"R": [1], "H": [1, 2]}


def test_contradiction_before_the_action():
    d = dom(BASE + "T1.isIn = B1; T1(H).isIn = B2;", ACTIONS + COMM, "1: Look(H, T1);")
    r = solve(d, OPTS)
    assert steps(r) == [("Contradict", "R", "H", "T1", "isIn"), ("Look", "H", "T1")]
    assert r.primitives[0].communication == "contradiction" and r.cost == 21


def test_whole_entity_information_is_null():
    d = dom(BASE + "T1.isIn = B1; T1(H) = unknown;", ACTIONS + COMM, "1: Look(H, T1);")
    r = solve(d, OPTS)
    assert steps(r) == [("Inform", "R", "H", "T1", "None"), ("Look", "H", "T1")]
    assert r.primitives[0].parameters[3] is None


def test_participants_first_then_variables():
    # Give(R, H, T1) reads R.holding, T1 (its isIn), H.holding; H believes R holds nothing
    # (contradiction on R.holding, first in canonical order) and does not know T1.isIn
    facts = BASE + "R.holding = T1; R(H).holding = NULL; T1(H).isIn = unknown;"
    r = solve(dom(facts, ACTIONS + COMM, "1: Give(R, H, T1);"), OPTS)
    assert steps(r) == [("Contradict", "R", "H", "R", "holding"), ("Inform", "R", "H", "T1", "isIn"),
                        ("Give", "R", "H", "T1")]


def test_question_when_myself_does_not_know():
    facts = BASE + "T1(R).isIn = unknown; T1(H).isIn = known;"
    d = dom(facts, ACTIONS + COMM, "1: Look(R, T1);", world="T1.isIn = B1;")
    r = solve(d, OPTS)
    assert r.report == "QUESTION" and r.objective == [(1, 7)] and r.cost == 7
    assert steps(r) == [("Ask", "R", "H", "T1", "isIn")]
    assert (r.question.agent, r.question.entity, r.question.attribute) == ("H", "T1", "isIn")
    assert r.root == [1] and r.compounds == []


def test_complete_plan_preferred_to_a_question():
    htn = ACTIONS + COMM + """
      method M() { { preconditions { }; subtasks { 1: Look(R, T1); }; }
                   { preconditions { }; subtasks { 1: Wait(R); 2: Wait(R) > 1; }; } }"""
    facts = BASE + "T1(R).isIn = unknown; T1(H).isIn = known;"
    r = solve(dom(facts, htn, "1: M();"), OPTS)
    assert r.report == "OK" and steps(r) == [("Wait", "R"), ("Wait", "R")] and r.cost == 10


def test_question_blocked_when_nobody_knows():
    facts = BASE + "T1(R).isIn = unknown; T1(H).isIn = unknown;"
    assert solve(dom(facts, ACTIONS + COMM, "1: Look(R, T1);"), OPTS).report == "NO_PLAN"


def test_question_action_preconditions_must_hold():
    facts = BASE.replace('R.type = "robot";', 'R.type = "other";') + "T1(R).isIn = unknown; T1(H).isIn = known;"
    assert solve(dom(facts, ACTIONS + COMM, "1: Look(R, T1);"), OPTS).report == "NO_PLAN"


def test_session_answer_replans_without_regrounding():
    facts = BASE + "T1(R).isIn = unknown; T1(H).isIn = known;"
    d = dom(facts, ACTIONS + COMM, "1: Look(H, T1);", world="T1.isIn = B1;")
    s = AspSession(d, OPTS)
    r1 = s.solve()
    assert r1.report == "QUESTION" and r1.question.agent == "H"
    s.answer("T1", "isIn", "B1", "H")
    r2 = s.solve()
    assert r2.report == "OK" and steps(r2) == [("Look", "H", "T1")] and r2.cost == 1
    assert "resolve_s" in r2.stats and r2.stats["ground_s"] == 0.0


# --------------------------------------------------------------------------- social rules

TWO = ACTIONS + """
  method Put(Tape O, Bin C) {
    { preconditions { }; subtasks { A = SELECT(Agent, { A in C.reach; }); 1: Pick(A, O); 2: Drop(A, O, C) > 1; }; }
  }"""


def test_undesirable_state():
    d = dom(BASE, TWO, "1: Put(T1, B1);", social="undesirableState humanHolds { H.holding != NULL; } penalty 5;")
    r = solve(d, OPTS)
    assert steps(r)[0] == ("Pick", "R", "T1") and r.penalties == {"humanHolds": 0}
    d2 = dom(BASE, TWO, "1: Put(T1, B1);", social="undesirableState robotHolds { R.holding != NULL; } penalty 5;")
    r2 = solve(d2, OPTS)
    assert steps(r2)[0] == ("Pick", "H", "T1") and r2.penalties == {"robotHolds": 0}
    d3 = dom(BASE, TWO, "1: Put(T1, B2);", social="undesirableState humanHolds { H.holding != NULL; } penalty 5;")
    r3 = solve(d3, OPTS)
    assert r3.penalties == {"humanHolds": 5} and r3.objective == [(1, 8)]


def test_undesirable_sequence():
    d = dom(BASE, TWO, "1: Put(T1, B1);", social="undesirableSequence robotWork { Pick(R, O); Drop(R, O, C); } penalty 4;")
    r = solve(d, OPTS)
    assert steps(r)[0] == ("Pick", "H", "T1")
    d2 = dom(BASE, TWO, "1: Put(T1, B1);", social="undesirableSequence any { Pick(X, O); Drop(X, O, C); } penalty 4;")
    r2 = solve(d2, OPTS)
    assert r2.penalties == {"any": 4} and r2.objective == [(1, 7)]


@pytest.mark.parametrize("tasks, heights", [
    # a total order leaves each root task one position, so one height on the list
    ("1: Put(T1, B1); 2: Put(T2, B1) > 1; 3: Put(T1, B2) > 2;", {1: {3}, 2: {2}, 3: {1}}),
    # 3 after 1, 2 free: 1 is in the first two positions, 3 in the last two
    ("1: Put(T1, B1); 2: Put(T2, B1); 3: Put(T1, B2) > 1;", {1: {3, 2}, 2: {3, 2, 1}, 3: {2, 1}}),
])
def test_root_tasks_are_ground_only_at_the_heights_their_orderings_leave(tasks, heights):
    """rrange/3: the list before the first tick holds each root task only where its
    orderings let it be (the first position is the top, height M). Without the ranges
    every root task was ground at every height."""
    d = dom(BASE, TWO, tasks)
    s = AspSession(d, OPTS)
    s._ground_to(1)
    facts = reify(d, OPTS)
    root_of = {}
    for line in facts.text.split("."):
        line = line.strip()
        if line.startswith("rtask("):
            j, g = line[len("rtask("):-1].split(",")
            root_of[g] = int(j)
    got: dict[int, set[int]] = {}
    for a in s.ctl.symbolic_atoms.by_signature("ltask", 3):
        k, b, g = a.symbol.arguments
        if k.number == 1:
            got.setdefault(root_of[str(g)], set()).add(b.number)
    assert got == heights
    assert solve(d, OPTS).report == "OK"


def test_undesirable_sequence_binds_shared_variables_across_steps():
    """The generated rule joins its steps only on the variables they share (X here; O and P
    are each step's own): the same agent dropping and then picking is penalised, two
    different agents are not. A rule that lost the join would penalise every Drop followed
    by a Pick (4), one that kept O and P would match nothing (0 for R, R too)."""
    rule = "undesirableSequence again { Drop(X, O, C); Pick(X, P); } penalty 4;"
    d = dom(BASE, TWO, "1: Put(T1, B1); 2: Put(T2, B1) > 1;", social=rule)
    r = solve(d, OPTS)
    assert [s[1] for s in steps(r)] in (["R", "R", "H", "H"], ["H", "H", "R", "R"])
    assert r.penalties == {"again": 0} and r.objective == [(1, 6)]
    # only H reaches B2, so both Puts into B2 are H's: Drop(H, T1, B2) then Pick(H, T2)
    d2 = dom(BASE, TWO, "1: Put(T1, B2); 2: Put(T2, B2) > 1;", social=rule)
    r2 = solve(d2, OPTS)
    assert [s[1] for s in steps(r2)] == ["H", "H", "H", "H"]
    assert r2.penalties == {"again": 4} and r2.objective == [(1, 10)]


def test_effort_balancing_with_priority():
    d = dom(BASE, TWO, "1: Put(T1, B1); 2: Put(T2, B1);",
            social="effortBalancing { agents R, H; weight 2; priority 2; }")
    r = solve(d, OPTS)
    actors = sorted(p.agents[0] for p in r.primitives)
    assert actors == ["H", "H", "R", "R"]
    assert r.penalties == {"effortBalancing": 0} and r.objective == [(2, 0), (1, 6)]


def test_no_rule_switches_a_rule_off():
    d = dom(BASE, TWO, "1: Put(T1, B1);", social="undesirableState robotHolds { R.holding != NULL; } penalty 5;")
    r = solve(d, PlanOptions(max_steps=12, disabled_rules=frozenset({"robotHolds"})))
    assert r.penalties == {} and r.objective == [(1, 3)]


def test_program_text_is_a_complete_program():
    d = dom(BASE, TWO, "1: Put(T1, B1);")
    text = program_text(d, OPTS)
    assert "#program step(k)." in text and "rtask(1,1)." in text
    assert text.startswith("% A multi-shot program") and "stop(h+1)" in "".join(text.splitlines()[:6])
    assert 'task(1,t("Put","T1","B1")).' in text     # what the task's number stands for


SCHED = BASE.replace("R = myself;", "R = new Agent;")   # no myself: one shared state (S3)
JOB = """
  action Slow(Agent A) { preconditions { }; effects { B1.count = 1; }; cost { 1 }; duration { 5 }; }
  action Note(Agent A) { preconditions { B1.count == 1; }; effects { }; cost { 1 }; duration { 1 }; }
  action Quick(Agent A) { preconditions { }; effects { }; cost { 2 }; duration { 1 }; }
  method Job() {
    { preconditions { }; subtasks { 1: Quick(H); 2: Slow(R) > 1; 3: Note(H) > 2; }; }
    { preconditions { }; subtasks { 1: Quick(H); 2: Quick(H) > 1; 3: Quick(H) > 2; }; }
  }"""


def test_schedule_without_rules():
    r = solve(dom(SCHED, JOB, "1: Job();"), OPTS)
    assert r.cost == 4 and [c.method for c in r.compounds] == [0]
    assert [(p.begin, p.end) for p in r.primitives] == [(0, 1), (0, 5), (5, 6)]
    assert r.makespan == 6 and [(l.source, l.target) for l in r.links] == [(2, 3)]
    assert r.streams == {"R": [2], "H": [1, 3]}


def test_wasted_time():
    r = solve(dom(SCHED, JOB, "1: Job();", social="wastedTime { agents H; weight 1; }"), OPTS)
    assert [c.method for c in r.compounds] == [1] and r.objective == [(1, 6)]
    assert r.penalties == {"wastedTime": 0}
    r2 = solve(dom(SCHED, JOB, "1: Job();", social="wastedTime { agents H; weight 0.25; }"), OPTS)
    assert [c.method for c in r2.compounds] == [0] and r2.objective == [(1, 5)]
    assert r2.penalties == {"wastedTime": 1}


def test_intricate_links():
    r = solve(dom(SCHED, JOB, "1: Job();", social="intricateLinks { weight 3; }"), OPTS)
    assert [c.method for c in r.compounds] == [1] and r.objective == [(1, 6)]
    r2 = solve(dom(SCHED, JOB, "1: Job();", social="intricateLinks { weight 1; }"), OPTS)
    assert [c.method for c in r2.compounds] == [0] and r2.objective == [(1, 5)]
    assert r2.penalties == {"intricateLinks": 1}


def test_first_and_anytime_modes():
    d = dom(BASE, TWO, "1: Put(T1, B1); 2: Put(T2, B1) > 1;")
    r = solve(d, PlanOptions(max_steps=12, first=True))
    # the first plan costs the translator's cost floor, so it is known optimal without a
    # proof (a first plan above the floor is not: tests/asp/test_asp_compiled.py)
    assert r.report == "OK" and r.cost == 6
    f = reify(d, PlanOptions(max_steps=12))
    assert f.cost_floor == 6 * f.unit and r.optimal
    r2 = solve(d, PlanOptions(max_steps=12, time_limit=30))
    assert r2.report == "OK" and r2.optimal and r2.cost == 6
    r3 = solve(d, PlanOptions(max_steps=12, threads=2))
    assert r3.report == "OK" and r3.optimal and r3.cost == 6


def test_session_answer_outside_the_foreseen_values_rebuilds():
    facts = BASE + "T1(R).isIn = unknown; T1(H).isIn = known;"
    d = dom(facts, ACTIONS + COMM, "1: Look(H, T1);")
    s = AspSession(d, OPTS)
    assert s.solve().report == "QUESTION"
    s.answer("T1", "isIn", 42, "H")          # not an object of Bin: the program is rebuilt
    assert s.solve().report == "NO_PLAN"     # Look needs T1.isIn == B1


def test_question_from_an_if_inside_effects():
    # S10: myself evaluates the IF when it executes Mark; T1.isIn is unknown to myself
    htn = ACTIONS + COMM + """
      action Mark(Agent A) { preconditions { };
        effects { IF { T1.isIn == B1; } { B1.count = 1; } ELSE { B2.count = 1; }; }; cost { 1 }; }
      action Quiet(Agent A) { preconditions { }; effects { IF { T2.isIn == NULL; } { B1.count = 2; }; }; cost { 1 }; }"""
    facts = BASE + "T1(R).isIn = unknown; T1(H).isIn = known;"
    r = solve(dom(facts, htn, "1: Quiet(R); 2: Mark(H) > 1;"), OPTS)
    assert r.report == "QUESTION" and steps(r) == [("Ask", "R", "H", "T1", "isIn")]
    facts2 = BASE + "T1(R).isIn = unknown; T1(H).isIn = unknown;"
    assert solve(dom(facts2, htn, "1: Mark(H);"), OPTS).report == "NO_PLAN"


def test_question_about_a_set_and_its_answer():
    htn = ACTIONS + COMM + """
      action Reach(Agent A) { preconditions { A in B2.reach; }; effects { }; cost { 1 }; }"""
    facts = BASE + "B2(R).reach = unknown; B2(H).reach = known;"
    d = dom(facts, htn, "1: Reach(R);")
    s = AspSession(d, OPTS)
    r = s.solve()
    assert r.report == "QUESTION" and (r.question.entity, r.question.attribute) == ("B2", "reach")
    s.answer("B2", "reach", frozenset({"R"}), "H")
    r2 = s.solve()
    assert r2.report == "OK" and steps(r2) == [("Reach", "R")]


def test_no_plan_is_proven():
    facts = BASE + "T1(R).isIn = unknown; T1(H).isIn = unknown;"
    r = solve(dom(facts, ACTIONS + COMM, "1: Look(R, T1);"), OPTS)
    assert r.report == "NO_PLAN" and r.optimal
    r2 = solve(dom(facts, ACTIONS + COMM, "1: Look(R, T1);"), PlanOptions(max_steps=12, first=True))
    assert r2.report == "NO_PLAN" and r2.optimal
