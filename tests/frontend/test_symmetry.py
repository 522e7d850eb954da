"""Interchangeable objects (translator/frontend/symmetry.py, encodings/symmetry.lp): which objects a
renaming may permute, that both planners keep only plans naming them in declaration order,
and that this never changes the optimum (checked against --no-symmetry)."""

from __future__ import annotations

from translator.asp.translate import reify
from translator.frontend.hddl import parse_hddl
from translator.options import PlanOptions
from translator.validator.validate import validate

from conftest import ipc_files


def parse(domain: str, problem: str):
    return parse_hddl(domain, "d.hddl", problem, "p.hddl")


# Items are packed into boxes; an open box takes one item, a closed one must be opened first.
# Boxes alike in their facts are interchangeable; the items are named by the task network.
DOMAIN = """
(define (domain pack) (:requirements :typing :hierarchy :negative-preconditions)
  (:types item box)
  (:constants spare - box)
  (:predicates (open ?b - box) (closed ?b - box) (in ?i - item ?b - box) (packed ?i - item)
               (near ?a - box ?b - box ?i - item))
  (:task pack :parameters (?i - item))
  (:method m-open :parameters (?i - item ?b - box) :task (pack ?i)
    :precondition (and (open ?b))
    :ordered-subtasks (and (put ?i ?b)))
  (:method m-closed :parameters (?i - item ?b - box) :task (pack ?i)
    :precondition (and (closed ?b))
    :ordered-subtasks (and (unlid ?b) (put ?i ?b)))
  (:method m-spare :parameters (?i - item) :task (pack ?i)
    :ordered-subtasks (and (unlid spare) (unlid spare) (put ?i spare)))
  (:action unlid :parameters (?b - box) :effect (and (open ?b) (not (closed ?b))))
  (:action put :parameters (?i - item ?b - box) :precondition (and (open ?b))
    :effect (and (in ?i ?b) (packed ?i) (not (open ?b)))))
"""


def problem(boxes: str = "b1 b2 b3 b4", init: str = "", goal: str = "") -> str:
    return f"""
(define (problem q) (:domain pack)
  (:objects i1 i2 i3 - item {boxes} - box)
  (:htn :ordered-subtasks (and (pack i1) (pack i2) (pack i3)))
  (:init (closed b1) (closed b2) (open b3) (open b4) (closed spare) {init})
  {f"(:goal {goal})" if goal else ""})
"""


def test_alike_objects_form_classes_and_named_ones_do_not():
    d = parse(DOMAIN, problem())
    # b1, b2 closed; b3, b4 open; spare is a constant; the items are in the task network
    assert d.interchangeable == (("b1", "b2"), ("b3", "b4"))


def test_an_object_in_the_goal_is_left_in_place():
    d = parse(DOMAIN, problem(goal="(in i1 b4)"))
    assert d.interchangeable == (("b1", "b2"),)


def test_a_fact_that_tells_objects_apart_splits_their_class():
    # b3 is near b1 (for i1), not b2: swapping b1, b2 changes the facts, swapping b3, b4 too
    d = parse(DOMAIN, problem(init="(near b3 b1 i1)"))
    assert d.interchangeable == ()
    # ... unless the facts are symmetric under the swap: b3 near both b1 and b2
    d = parse(DOMAIN, problem(init="(near b3 b1 i1) (near b3 b2 i1)"))
    assert d.interchangeable == (("b1", "b2"),)


def test_the_optimum_is_unchanged_and_fewer_branches_are_tried():
    from translator.asp.solve import solve as asp
    from translator.procedural import solve as procedural
    d = parse(DOMAIN, problem())
    lengths, nodes = {}, {}
    for planner in (asp, procedural):
        for symmetry in (True, False):
            opts = PlanOptions(max_steps=12, symmetry=symmetry)
            r = planner(d, opts)
            assert r.report == "OK" and r.optimal
            assert validate(d, r, opts) == []
            lengths[planner.__module__, symmetry] = len(r.steps())
            nodes[planner.__module__, symmetry] = r.stats.get("nodes")
    # two open boxes, then a closed one opened: 4 actions, with or without symmetry
    assert set(lengths.values()) == {4}
    key = procedural.__module__
    assert nodes[key, True] < nodes[key, False]


def test_plans_name_the_objects_of_a_class_in_order():
    from translator.asp.solve import solve as asp
    from translator.procedural import solve as procedural
    d = parse(DOMAIN, problem())
    for planner in (asp, procedural):
        r = planner(d, PlanOptions(max_steps=12))
        boxes = [args[1] for name, args in r.steps() if name == "put"]
        # b3 before b4 and b1 before b2, whichever the planner chose first
        assert boxes.index("b3") < boxes.index("b4")
        assert "b2" not in boxes or boxes.index("b1") < boxes.index("b2")


def test_the_translator_writes_no_candidate_that_cannot_be_named_in_time():
    d = parse(DOMAIN, problem(boxes="b1 b2 b3 b4 b5 b6", init="(open b5) (open b6)"))
    assert d.interchangeable == (("b1", "b2"), ("b3", "b4", "b5", "b6"))

    def candidates(symmetry: bool) -> int:
        return reify(d, PlanOptions(max_steps=12, symmetry=symmetry)).text.count("full(")

    # pack i1 can give only b1 or b3 (the first of each class), pack i3 up to the third open
    # box: the fourth, b6, is never named in time, nor b5 before the third item
    with_sym, without = candidates(True), candidates(False)
    assert with_sym < without
    text = reify(d, PlanOptions(max_steps=12)).text
    assert "bneed(" in text and "tobj(" in text


def test_childsnack_sandwiches_breads_contents_and_trays():
    dom, prob = map(str, ipc_files("Childsnack", "p01"))
    with open(dom) as f1, open(prob) as f2:
        d = parse_hddl(f1.read(), dom, f2.read(), prob)
    kinds = {}
    for c in d.interchangeable:
        t = d.object(c[0]).type
        kinds.setdefault(t, []).append(len(c))
    # every sandwich and tray alike; breads and contents two classes each (gluten or not)
    assert kinds["sandwich"] == [len(d.objects_of("sandwich"))]
    assert kinds["tray"] == [len(d.objects_of("tray"))]
    assert len(kinds["bread-portion"]) == 2 and sum(kinds["bread-portion"]) == len(d.objects_of("bread-portion"))
    assert "child" not in kinds


def test_the_encoding_evaluates_a_gated_candidate_only_once_its_predecessor_is_named():
    # unordered roots: the static bound lets either pack take b4 (the other may come first),
    # so the order is left to symmetry.lp: at tick 1 nothing is named yet, so no candidate
    # that needs b3 named first is evaluated; by the second pack's tick it can be
    from translator.asp.solve import AspSession
    unordered = problem(boxes="b3 b4", init="").replace(
        "(:htn :ordered-subtasks (and (pack i1) (pack i2) (pack i3)))",
        "(:htn :subtasks (and (t1 (pack i1)) (t2 (pack i2))))").replace(
        "(closed b1) (closed b2) ", "")
    d = parse(DOMAIN, unordered)
    assert d.interchangeable == (("b3", "b4"),)
    s = AspSession(d, PlanOptions(max_steps=8, tick_names=0))
    gated = {a.symbol.arguments[0] for a in s.ctl.symbolic_atoms.by_signature("bneed", 2)}
    assert gated, "the translator should leave a candidate to the encoding"
    s._ground_to(4)
    reached = {}
    for a in s.ctl.symbolic_atoms.by_signature("reach", 2):
        reached.setdefault(a.symbol.arguments[0].number, set()).add(a.symbol.arguments[1])
    assert not gated & reached.get(1, set())
    assert gated & set().union(*(reached.get(k, set()) for k in (2, 3, 4)))
    r = s.solve()
    assert r.report == "OK" and [a[1] for n, a in r.steps() if n == "put"] == ["b3", "b4"]
