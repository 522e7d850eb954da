"""Hand-made models and plans for the validator, output and render tests (no parser needed).

The domain is the paper's first example (section 6.1), cut down: JIDO (myself) and HERAKLES
clean the table; HERAKLES does not know where BLACK_TAPE is, so JIDO informs him first.
`ok_result()` is the optimal plan worked out by hand from docs/semantics.md:

  step  action                                         begin-end   why
  1     [information] GiveInfo(JIDO, HERAKLES, BLACK_TAPE, isIn)  0-2   BLACK_TAPE(HERAKLES).isIn unknown
  2     Pick(HERAKLES, BLACK_TAPE)                      2-3   shares HERAKLES with 1, causal link 1->2
  3     Throw(HERAKLES, BLACK_TAPE, PINK_TRASHBIN)      3-5   causal link 2->3
  4     Pick(JIDO, GREY_TAPE)                           2-3   shares JIDO with 1
  5     Throw(JIDO, GREY_TAPE, PINK_TRASHBIN)           3-5   causal link 4->5
cost 1+1+2+1+2 = 7; humanHolds 1 state x 5; effortBalancing |4-3| x 1; pickThrow 2 x 2;
intricateLinks (priority 2) 1 link (1->2, JIDO -> HERAKLES) x 3. Objective [[2, 3], [1, 17]].
"""

from __future__ import annotations

import copy
from fractions import Fraction

from translator.model import (AGENT, KNOWN, UNKNOWN, Action, And, Assign, AttrName, AttrRef,
                              Attribute, Binding, Compare, Decomposition, Domain, EffortBalancing,
                              EntityType, InitialValue, IntricateLinks, Lit, Member, Method, Obj,
                              ObjRef, Param, PatternStep, Problem, StrVal, Subtask,
                              UndesirableSequence, UndesirableState, Var)
from translator.plan import Compound, Link, PlanResult, Primitive, Question, Reason


def V(n):
    return Var(n)


def ref(base, attr, agent=None):
    b = Var(base) if base[0].isupper() and len(base) == 1 else ObjRef(base)
    return AttrRef(b, attr, agent)


def eq(l, r):
    return Compare("==", l, r)


def ne(l, r):
    return Compare("!=", l, r)


NULL = Lit(None)


def comm(name):
    return Action(name, (Param("A", AGENT), Param("B", AGENT), Param("E", "Entity"), Param("T", "Attribute")),
                  And(()), (), Lit(1), Lit(2), is_comm=True)


def make_domain(initial_extra=(), problem_tasks=None, rules=None, hide_black=True) -> Domain:
    types = (EntityType("Container"), EntityType("GameArtifact"))
    attributes = (
        Attribute(AGENT, "type", True, False, "string"),
        Attribute(AGENT, "hasInRightHand", False, False, "GameArtifact"),
        Attribute("Container", "isReachableBy", False, True, AGENT),
        Attribute("GameArtifact", "isIn", False, False, "Container"),
        Attribute("GameArtifact", "isReachableBy", False, True, AGENT),
    )
    objects = (Obj("JIDO", AGENT), Obj("HERAKLES", AGENT), Obj("PINK_TRASHBIN", "Container"),
               Obj("BLUE_TRASHBIN", "Container"), Obj("BLACK_TAPE", "GameArtifact"),
               Obj("GREY_TAPE", "GameArtifact"), Obj("WHITE_TAPE", "GameArtifact"))
    initial = [
        InitialValue("JIDO", "type", None, "=", StrVal("robot")),
        InitialValue("HERAKLES", "type", None, "=", StrVal("human")),
        InitialValue("PINK_TRASHBIN", "isReachableBy", None, "<<=", "JIDO"),
        InitialValue("PINK_TRASHBIN", "isReachableBy", None, "<<=", "HERAKLES"),
        InitialValue("BLACK_TAPE", "isIn", None, "=", "BLUE_TRASHBIN"),
        InitialValue("BLACK_TAPE", "isReachableBy", None, "<<=", "HERAKLES"),
        InitialValue("GREY_TAPE", "isReachableBy", None, "<<=", "JIDO"),
        InitialValue("WHITE_TAPE", "isReachableBy", None, "<<=", "JIDO"),
    ]
    if hide_black:
        initial.append(InitialValue("BLACK_TAPE", "isIn", "HERAKLES", "=", UNKNOWN))
    initial.extend(initial_extra)
    A, O, C = V("A"), V("O"), V("C")
    pick = Action("Pick", (Param("A", AGENT), Param("O", "GameArtifact")),
                  And((Member(A, AttrRef(O, "isReachableBy")),
                       eq(AttrRef(A, "hasInRightHand"), NULL),
                       ne(AttrRef(O, "isIn"), ObjRef("PINK_TRASHBIN")))),
                  (Assign(AttrRef(A, "hasInRightHand"), O), Assign(AttrRef(O, "isIn"), NULL)),
                  Lit(1), Lit(1))
    throw = Action("Throw", (Param("A", AGENT), Param("O", "GameArtifact"), Param("C", "Container")),
                   And((eq(AttrRef(A, "hasInRightHand"), O), Member(A, AttrRef(C, "isReachableBy")))),
                   (Assign(AttrRef(A, "hasInRightHand"), NULL), Assign(AttrRef(O, "isIn"), C)),
                   Lit(2), Lit(2))
    clean_subtasks = (Subtask(1, "Pick", (A, O)), Subtask(2, "Throw", (A, O, ObjRef("PINK_TRASHBIN")), (1,)))
    clean = Method("Clean", (Param("A", AGENT), Param("O", "GameArtifact")),
                   And((eq(AttrRef(O, "isIn"), ObjRef("PINK_TRASHBIN")),)),
                   (Decomposition(And(()), (), clean_subtasks),
                    Decomposition(And((eq(AttrRef(A, "type"), Lit(StrVal("robot"))),)), (), clean_subtasks)))
    handle = Method("Handle", (Param("A", AGENT),), None,
                    (Decomposition(And(()), (Binding("O", "selectonce", "GameArtifact",
                                                     And((Member(A, AttrRef(O, "isReachableBy")),))),),
                                   (Subtask(1, "Clean", (A, O)),)),))
    anyone = Method("Anyone", (Param("A", AGENT),), None,
                    (Decomposition(And(()), (Binding("O", "select", "GameArtifact",
                                                     And((Member(A, AttrRef(O, "isReachableBy")),))),),
                                   (Subtask(1, "Clean", (A, O)),)),))
    if problem_tasks is None:
        problem_tasks = (Subtask(1, "Clean", (ObjRef("HERAKLES"), ObjRef("BLACK_TAPE"))),
                         Subtask(2, "Handle", (ObjRef("JIDO"),), (1,)))
    if rules is None:
        rules = (
            UndesirableState("humanHolds", And((ne(AttrRef(ObjRef("HERAKLES"), "hasInRightHand"), NULL),)),
                             Fraction(5)),
            EffortBalancing(("JIDO", "HERAKLES"), Fraction(1)),
            UndesirableSequence("pickThrow", (PatternStep("Pick", (V("X"), V("Y"))),
                                              PatternStep("Throw", (V("X"), V("Y"), V("Z")))), Fraction(2)),
            IntricateLinks(Fraction(3), priority=2),
        )
    return Domain(types=types, attributes=attributes, objects=objects, myself="JIDO",
                  initial=tuple(initial), methods=(clean, handle, anyone),
                  actions=(pick, throw, comm("GiveInfo"), comm("Force"), comm("Ask")),
                  belief_management=(("information", "GiveInfo"), ("contradiction", "Force"),
                                     ("question", "Ask")),
                  social_rules=tuple(rules), problem=Problem(tuple(problem_tasks)))


def prim(i, name, params, agents, cost, dur, begin, comm=None):
    return Primitive(id=i, name=name, parameters=tuple(params), agents=tuple(agents), communication=comm,
                     cost=cost, duration=(dur, dur), step=i, begin=begin, end=begin + dur)


def ok_result() -> PlanResult:
    J, H, BT, GT, PINK = "JIDO", "HERAKLES", "BLACK_TAPE", "GREY_TAPE", "PINK_TRASHBIN"
    prims = [
        prim(1, "GiveInfo", (J, H, BT, AttrName("isIn")), (J, H), 1, 2, 0, "information"),
        prim(2, "Pick", (H, BT), (H,), 1, 1, 2),
        prim(3, "Throw", (H, BT, PINK), (H,), 2, 2, 3),
        prim(4, "Pick", (J, GT), (J,), 1, 1, 2),
        prim(5, "Throw", (J, GT, PINK), (J,), 2, 2, 3),
    ]
    comps = [
        Compound(6, "Clean", (H, BT), 0, [1, 2, 3]),
        Compound(7, "Handle", (J,), 0, [8]),
        Compound(8, "Clean", (J, GT), 0, [4, 5]),
    ]
    r = PlanResult(
        report="OK", planner="hand", objective=[(2, 3), (1, 17)], cost=7,
        penalties={"humanHolds": 5, "effortBalancing": 1, "pickThrow": 4, "intricateLinks": 3},
        primitives=prims, compounds=comps,
        streams={J: [1, 4, 5], H: [1, 2, 3]},
        links=[Link(1, 2, "causal", ["BLACK_TAPE(HERAKLES).isIn"]),
               Link(2, 3, "causal", ["HERAKLES.hasInRightHand", "HERAKLES(HERAKLES).hasInRightHand"]),
               Link(4, 5, "causal", ["JIDO.hasInRightHand"])],
        root=[6, 7], makespan=5)
    r.primitives[0].reason = Reason("information", 2, "Pick", (H, BT), H, BT, "isIn",
                                    "BLUE_TRASHBIN", UNKNOWN)
    return r


def question_domain() -> Domain:
    return make_domain(initial_extra=(InitialValue("BLACK_TAPE", "isIn", "JIDO", "=", UNKNOWN),
                                      InitialValue("BLACK_TAPE", "isIn", "HERAKLES", "=", KNOWN)))


def question_result() -> PlanResult:
    p = prim(1, "Ask", ("JIDO", "HERAKLES", "BLACK_TAPE", AttrName("isIn")), ("JIDO", "HERAKLES"), 1, 2, 0,
             "question")
    p.reason = Reason("question", None, "Clean", ("HERAKLES", "BLACK_TAPE"), "HERAKLES",
                      "BLACK_TAPE", "isIn", UNKNOWN, KNOWN)
    return PlanResult(report="QUESTION", planner="hand", objective=[(1, 1)], cost=1, penalties={},
                      primitives=[p], streams={"JIDO": [1], "HERAKLES": [1]}, root=[1], makespan=2,
                      question=Question("HERAKLES", "BLACK_TAPE", "isIn"))


def clone(r: PlanResult) -> PlanResult:
    return copy.deepcopy(r)


# --------------------------------------------------------------------------- broken plans

def renumber_without(r: PlanResult, k: int) -> PlanResult:
    """The result with primitive k removed, ids kept canonical."""
    r = copy.deepcopy(r)
    shift = lambda i: i - 1 if i > k else i
    r.primitives = [p for p in r.primitives if p.id != k]
    for p in r.primitives:
        p.id = shift(p.id)
        p.step = p.id
    for c in r.compounds:
        c.id = shift(c.id)
        c.children = [shift(i) for i in c.children if i != k]
    r.root = [shift(i) for i in r.root if i != k]
    return r


def duplicate(r: PlanResult, k: int) -> PlanResult:
    """The result with primitive k repeated right after itself, ids kept canonical."""
    r = copy.deepcopy(r)
    shift = lambda i: i + 1 if i > k else i
    src = next(p for p in r.primitives if p.id == k)
    for p in r.primitives:
        p.id = shift(p.id)
        p.step = p.id
    extra = copy.deepcopy(src)
    extra.id = extra.step = k + 1
    r.primitives.insert(k, extra)
    for c in r.compounds:
        c.id = shift(c.id)
        kids = []
        for i in c.children:
            kids.append(shift(i))
            if i == k:
                kids.append(k + 1)
        c.children = kids
    root = []
    for i in r.root:
        root.append(shift(i))
        if i == k:
            root.append(k + 1)
    r.root = root
    return r
