"""The HATP constructs parse into the model we expect (docs/language.md)."""

from __future__ import annotations

from fractions import Fraction

import pytest

from conftest import CLEAN_TABLE, FETCH
from translator.model import (AGENT, KNOWN, UNKNOWN, And, Assign, AttrRef, BeliefLit, BinOp,
                              Binding, Call, Compare, EffortBalancing, ForallEff, IfEff,
                              InitialValue, IntricateLinks, Lit, Member, Myself, Not, Obj,
                              ObjRef, Or, Param, PatternStep, Pos, Quant, SetAdd, SetRemove, Size,
                              StrVal, Subtask, UndesirableSequence, UndesirableState, Var,
                              WastedTime)
from translator.errors import HatpError
from translator.frontend.parser import parse_hatp, parse_task_call

FACTS = """
factdatabase {
  define entityType Object;
  define entityType Location;
  define entityAttributes Agent {
    static atom string type;
    dynamic atom Object holding;
    dynamic atom Location isAt;
    dynamic set Object sees;
  }
  define entityAttributes Object { dynamic atom Location isAt; static atom number w; dynamic set Agent by; }
  ME = myself;
  H = new Agent;
  CUP = new Object;
  L1 = new Location;
}
"""


def parse(htn: str = "", extra: str = "", facts: str = FACTS):
    return parse_hatp(facts + "HTN {" + htn + "}" + extra, "t.hatp")


def one_action(body: str, params: str = "Agent R, Object O"):
    return parse(f"action A({params}) {{ {body} }}").actions[0]


# --------------------------------------------------------------------------- lexical rules

def test_comments_and_free_whitespace_do_not_change_the_model():
    dense = parse("method M(Agent A){{subtasks{1:B(A);2:B(A)>1;};}}"
                  "action B(Agent A){}")
    airy = parse("""
        // a comment
        method M ( Agent A ) { /* block
           comment */ {
            subtasks { 1 : B ( A ) ; 2 : B(A) > 1 ; } ;
        } ; }
        action B(Agent A) { };
    """)
    assert dense == airy
    assert dense.methods[0].alternatives[0].subtasks[1] == Subtask(2, "B", (Var("A"),), (1,))


def test_literals():
    a = one_action('preconditions { R.type == "robot"; O.w == 2.5; O.w != 3; R.holding == NULL;'
                   ' true == false; O.w == -1.5; };').preconditions.items
    assert a[0].right == Lit(StrVal("robot"))
    assert a[1].right == Lit(Fraction(5, 2)) and isinstance(a[1].right.value, Fraction)
    assert a[2].right == Lit(3) and type(a[2].right.value) is int
    assert a[3].right == Lit(None)
    assert (a[4].left, a[4].right) == (Lit(True), Lit(False))
    assert a[5].right == Lit(Fraction(-3, 2))


def test_positions_are_line_and_column_of_the_first_token():
    d = parse_hatp("factdatabase {\n  X = new Agent;\n}\nHTN {\n\taction A(Agent R) {\n"
                   "\t\tpreconditions { R.isAt == X; };\n\t}\n}", "p.hatp")
    assert d.objects[0].pos == Pos("p.hatp", 2, 3)
    action = d.actions[0]
    assert action.pos == Pos("p.hatp", 5, 2)
    cmp = action.preconditions.items[0]
    assert cmp.pos == Pos("p.hatp", 6, 19)
    assert cmp.right.pos == Pos("p.hatp", 6, 29)


# --------------------------------------------------------------------------- factdatabase

def test_factdatabase_declarations():
    d = parse()
    assert [t.name for t in d.types] == ["Object", "Location"]
    attr = {(a.owner, a.name): a for a in d.attributes}
    assert attr[("Agent", "type")].static and not attr[("Agent", "type")].is_set
    assert attr[("Agent", "type")].value_type == "string"
    assert attr[("Agent", "sees")].is_set and not attr[("Agent", "sees")].static
    assert attr[("Object", "isAt")].value_type == "Location"
    assert d.objects[0] == Obj("ME", AGENT) and d.myself == "ME"
    assert d.objects[1:] == (Obj("H", AGENT), Obj("CUP", "Object"), Obj("L1", "Location"))


def test_initial_values_in_file_order():
    facts = FACTS.replace("L1 = new Location;", """L1 = new Location;
        R.type = "robot"; CUP.isAt = L1; CUP(H).isAt = unknown; CUP(ME).isAt = unknown;
        CUP(H).isAt = known; CUP(H) = unknown; H.sees <<= CUP; H(H).sees <<= CUP;
        H.sees <=<= CUP; CUP.w = 0.5; CUP(myself).w = 2;""")
    d = parse(facts=facts)
    assert d.initial == (
        InitialValue("R", "type", None, "=", StrVal("robot")),
        InitialValue("CUP", "isAt", None, "=", "L1"),
        InitialValue("CUP", "isAt", "H", "=", UNKNOWN),
        InitialValue("CUP", "isAt", "ME", "=", UNKNOWN),
        InitialValue("CUP", "isAt", "H", "=", KNOWN),
        InitialValue("CUP", None, "H", "=", UNKNOWN),
        InitialValue("H", "sees", None, "<<=", "CUP"),
        InitialValue("H", "sees", "H", "<<=", "CUP"),
        InitialValue("H", "sees", None, "<<=", "CUP"),   # <=<= is an alias of <<=
        InitialValue("CUP", "w", None, "=", Fraction(1, 2)),
        InitialValue("CUP", "w", "ME", "=", 2),           # myself means the myself agent
    )


def test_agent_attributes_may_be_declared_and_declarations_in_any_order():
    d = parse_hatp("HTN { } factdatabase { X = new T; define entityType T; "
                   "define entityAttributes Agent { dynamic atom T at; } }", "o.hatp")
    assert d.objects == (Obj("X", "T"),) and d.attributes[0].owner == AGENT
    assert d.myself is None and d.methods == () and d.problem is None


# --------------------------------------------------------------------------- methods

def test_method_goal_alternatives_bindings_and_orderings():
    d = parse("""
      method M(Agent R, Object O) {
        goal { R.holding == O; };
        { preconditions { R.holding == NULL; };
          subtasks {
            L = SELECTONCE(Location, { O.isAt == L; });
            S = SELECT(Object, { S.isAt == L; });
            K = SELECTORDERED(Location, { K != L; }, dist(L, K), >);
            1: A(R);
            2: A(R) > 1;
            3: A(R) > 1, 2;
            4: B() > 1 > 2;
          }; }
        { subtasks { }; }
      }
      action A(Agent R) { }
      action B() { }
    """)
    m = d.methods[0]
    assert m.params == (Param("R", "Agent"), Param("O", "Object"))
    assert m.goal == And((Compare("==", AttrRef(Var("R"), "holding"), Var("O")),))
    assert len(m.alternatives) == 2
    alt = m.alternatives[0]
    assert alt.preconditions == And((Compare("==", AttrRef(Var("R"), "holding"), Lit(None)),))
    assert alt.bindings[0] == Binding("L", "selectonce", "Location",
                                      And((Compare("==", AttrRef(Var("O"), "isAt"), Var("L")),)))
    assert alt.bindings[1].mode == "select" and alt.bindings[1].filter.items[0].right == Var("L")
    k = alt.bindings[2]
    assert (k.mode, k.order_fn, k.order_dir) == ("selectordered",
                                                 Call("dist", (Var("L"), Var("K"))), ">")
    assert [s.after for s in alt.subtasks] == [(), (1,), (1, 2), (1, 2)]
    assert alt.subtasks[3] == Subtask(4, "B", (), (1, 2))
    assert m.alternatives[1].preconditions == And(()) and m.alternatives[1].subtasks == ()


def test_binding_scope():
    # a binding is not in scope in the preconditions ...
    with pytest.raises(HatpError) as err:
        parse("method M() { { preconditions { L == L1; }; subtasks { L = SELECT(Location, {}); }; } }")
    assert "unknown name L" in err.value.message
    assert (err.value.pos.line, err.value.pos.col) == (17, 37)
    # ... but in its own filter, later filters and the subtasks (even written before it)
    d = parse("""method M() { { subtasks { 1: A(L, K); L = SELECT(Location, { L != L1; });
                 K = SELECT(Location, { K != L; }); }; } }
                 action A(Location X, Location Y) { }""")
    alt = d.methods[0].alternatives[0]
    assert [b.var for b in alt.bindings] == ["L", "K"]
    assert alt.subtasks[0].args == (Var("L"), Var("K"))
    assert alt.bindings[1].filter.items[0].right == Var("L")


def test_names_resolve_by_scope_then_objects():
    a = one_action("preconditions { FORALL(Object CUP, { }, { CUP.isAt == L1; }); "
                   "R.holding == CUP; };")
    forall, cmp = a.preconditions.items
    assert forall.body.items[0].left.base == Var("CUP")      # the FORALL variable shadows
    assert forall.body.items[0].right == ObjRef("L1")
    assert cmp.right == ObjRef("CUP")


# --------------------------------------------------------------------------- conditions

def test_comparison_operators_membership_and_size():
    items = one_action("preconditions { O.w == 1; O.w != 1; O.w < 1; O.w <= 1; O.w > 1; "
                       "O.w >= 1; O in R.sees; O not in R.sees; size(R.sees) > 0; };"
                       ).preconditions.items
    assert [c.op for c in items[:6]] == ["==", "!=", "<", "<=", ">", ">="]
    assert items[6] == Member(Var("O"), AttrRef(Var("R"), "sees"), False)
    assert items[7] == Member(Var("O"), AttrRef(Var("R"), "sees"), True)
    assert items[8] == Compare(">", Size(AttrRef(Var("R"), "sees")), Lit(0))


def test_chains_belief_reads_myself_and_belief_literals():
    items = one_action("preconditions { R.holding.isAt == O(H).isAt; O(myself).isAt != unknown;"
                       " O(R).isAt == known; R == myself; R.holding(H).isAt == L1; };"
                       ).preconditions.items
    assert items[0].left == AttrRef(AttrRef(Var("R"), "holding"), "isAt")
    assert items[0].right == AttrRef(Var("O"), "isAt", ObjRef("H"))
    assert items[1] == Compare("!=", AttrRef(Var("O"), "isAt", Myself()), BeliefLit(UNKNOWN))
    assert items[2].right == BeliefLit(KNOWN)
    assert items[3].right == Myself()
    assert items[4].left == AttrRef(AttrRef(Var("R"), "holding"), "isAt", ObjRef("H"))


def test_or_not_forall_exist():
    items = one_action("preconditions { OR { R.isAt == L1; } { R.holding == O; }; "
                       "NOT { R.holding == NULL; } "
                       "FORALL(Agent X, { X != R; }, { X.holding != O; }) "
                       "EXIST(Location L, { }, { R.isAt == L; }); };").preconditions.items
    assert isinstance(items[0], Or) and len(items[0].items) == 2
    assert items[0].items[1] == And((Compare("==", AttrRef(Var("R"), "holding"), Var("O")),))
    assert items[1] == Not(And((Compare("==", AttrRef(Var("R"), "holding"), Lit(None)),)))
    assert items[2] == Quant("forall", "Agent", "X", And((Compare("!=", Var("X"), Var("R")),)),
                             And((Compare("!=", AttrRef(Var("X"), "holding"), Var("O")),)))
    assert items[3].kind == "exist" and items[3].filter == And(())


# --------------------------------------------------------------------------- actions

def test_action_defaults_and_blocks_may_be_missing():
    a = one_action("")
    assert a.preconditions == And(()) and a.effects == ()
    assert a.cost == Lit(1) and a.duration == Lit(1) and not a.is_comm
    b = one_action("cost { }; duration { };")
    assert b.cost == Lit(1) and b.duration == Lit(1)


def test_effects():
    effects = one_action("""effects {
        R.holding = O; R.sees <<= O; R.sees <=<= O; R.sees =>> O;
        IF { O.isAt != NULL; } { O.isAt = NULL; } ELSE { O.isAt = L1; };
        IF { R.holding == O; } { R.holding = NULL; }
        FORALL(Agent X, { X.isAt == R.isAt; }, { O(X).isAt = O(myself).isAt; });
    };""").effects
    assert effects[0] == Assign(AttrRef(Var("R"), "holding"), Var("O"))
    assert effects[1] == SetAdd(AttrRef(Var("R"), "sees"), Var("O")) == effects[2]
    assert effects[3] == SetRemove(AttrRef(Var("R"), "sees"), Var("O"))
    assert effects[4].otherwise == (Assign(AttrRef(Var("O"), "isAt"), ObjRef("L1")),)
    assert isinstance(effects[5], IfEff) and effects[5].otherwise == ()
    fa = effects[6]
    assert isinstance(fa, ForallEff) and (fa.type, fa.var) == ("Agent", "X")
    assert fa.body == (Assign(AttrRef(Var("O"), "isAt", Var("X")),
                              AttrRef(Var("O"), "isAt", Myself())),)


def test_cost_and_duration_expressions():
    a = one_action("cost { 1 + 2 * O.w - f(R, 3) / (4 - 1) }; duration { 1, g(O) };")
    assert a.cost == BinOp("-", BinOp("+", Lit(1), BinOp("*", Lit(2), AttrRef(Var("O"), "w"))),
                           BinOp("/", Call("f", (Var("R"), Lit(3))), BinOp("-", Lit(4), Lit(1))))
    assert a.duration == (Lit(1), Call("g", (Var("O"),)))
    assert one_action("cost { -(2) * 3; };").cost == BinOp("*", Lit(-2), Lit(3))


def test_comm_action_and_belief_management_inside_htn_or_at_top_level():
    comm = ("commAction Tell(Agent A, Agent B, Entity E, Attribute T) { "
            "effects { FORALL(Agent X, { X != A; }, { E(X).T = E(A).T; }); }; cost { 2 }; }")
    inside = parse(comm + " beliefManagement { information { Tell; }; contradiction { Tell; }; }")
    top = parse(comm, extra=" beliefManagement { information { Tell; } contradiction { Tell; } }")
    assert inside.belief_management == top.belief_management == (
        ("information", "Tell"), ("contradiction", "Tell"))
    assert inside.comm_action("information") == "Tell" and inside.comm_action("question") is None
    tell = inside.actions[0]
    assert tell.is_comm and tell.cost == Lit(2)
    eff = tell.effects[0].body[0]
    assert eff == Assign(AttrRef(Var("E"), Var("T"), Var("X")), AttrRef(Var("E"), Var("T"), Var("A")))


# --------------------------------------------------------------------------- social rules, problem

def test_social_rules():
    d = parse("action Pick(Agent R, Object O) { } action Drop(Agent R, Object O) { }", extra="""
      socialrules {
        undesirableState holds { H.holding != NULL; } penalty 5;
        undesirableState holds2 { } penalty 2.5 priority 3;
        undesirableSequence dropPick { Drop(R, O); Pick(H, O); } penalty 4 priority 2;
        effortBalancing { agents ME, H; weight 2; }
        wastedTime { agents H; weight 1; priority 2; }
        intricateLinks { weight 3; } priority 4;
        effortBalancing fair2 { agents myself, H; weight 0.5; };
      }""")
    r = d.social_rules
    assert r[0] == UndesirableState("holds", And((Compare("!=", AttrRef(ObjRef("H"), "holding"),
                                                          Lit(None)),)), Fraction(5), 1)
    assert (r[1].penalty, r[1].priority) == (Fraction(5, 2), 3)
    assert r[2] == UndesirableSequence("dropPick", (
        PatternStep("Drop", (Var("R"), Var("O"))),          # not objects: pattern variables
        PatternStep("Pick", (ObjRef("H"), Var("O")))), Fraction(4), 2)
    assert r[3] == EffortBalancing(("ME", "H"), Fraction(2), 1)
    assert r[4] == WastedTime(("H",), Fraction(1), 2)
    assert r[5] == IntricateLinks(Fraction(3), 4)
    assert r[6] == EffortBalancing(("ME", "H"), Fraction(1, 2), 1, "fair2")


def test_problem_tasks_and_world():
    d = parse("action A(Agent R, Object O) { }", extra="""
      problem { tasks { 1: A(ME, CUP); 2: A(H, CUP) > 1; }; world { CUP.isAt = L1; H.sees <<= CUP; }; }""")
    assert d.problem.tasks == (Subtask(1, "A", (ObjRef("ME"), ObjRef("CUP"))),
                               Subtask(2, "A", (ObjRef("H"), ObjRef("CUP")), (1,)))
    assert d.problem.world == (InitialValue("CUP", "isAt", None, "=", "L1"),
                               InitialValue("H", "sees", None, "<<=", "CUP"))
    assert d.problem.goal is None


def test_task_call_for_the_command_line():
    d = parse("action A(Agent R, Object O) { }")
    st = parse_task_call("A(ME, CUP)", "<--task>", d)
    assert st == Subtask(1, "A", (ObjRef("ME"), ObjRef("CUP")))
    assert st.pos == Pos("<--task>", 1, 1)


# --------------------------------------------------------------------------- the samples

def test_published_style_fragment():
    d = parse_hatp(FETCH, "fetch.hatp")
    fetch = d.method("Fetch")
    sub = fetch.alternatives[0].subtasks
    assert [(s.id, s.task, s.after) for s in sub] == [(1, "GotoLocation", ()),
                                                      (2, "CheckScan", (1,)), (3, "Pick", (2, 1))]
    pick = d.action("Pick")
    assert isinstance(pick.preconditions.items[0], Or)
    assert pick.cost == Call("costFn", (Lit(1),))
    assert pick.duration == Call("durationFn", (Lit(1), Lit(3)))


def test_paper_scenario_sample():
    d = parse_hatp(CLEAN_TABLE, "clean.hatp")
    assert d.myself == "JIDO" and d.agents == ("JIDO", "HERAKLES")
    assert InitialValue("BLACK_TAPE", "isIn", "HERAKLES", "=", UNKNOWN) in d.initial
    assert InitialValue("GREY_TAPE", None, "HERAKLES", "=", UNKNOWN) in d.initial
    assert d.problem.world == (InitialValue("BLACK_TAPE", "isIn", None, "=", "BLUE_TRASHBIN"),)
    assert [type(r).__name__ for r in d.social_rules] == [
        "UndesirableState", "UndesirableSequence", "EffortBalancing", "WastedTime",
        "IntricateLinks"]
