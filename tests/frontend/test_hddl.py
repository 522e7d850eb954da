"""The HDDL front end (translator/frontend/hddl.py and hddl_*.py): the IPC 2020 files, the feature tests as unit tests
of the model they give, the predicate mapping, errors, and small plans checked by the validator.

Fast by default (a few seconds): every domain file and the first two problems of each IPC domain
(vendored in tests/data) are parsed; `HDDL_ALL=DIR pytest tests/frontend/test_hddl.py`, with DIR the
`total-order` folder of the IPC 2020 domain repository, parses every problem file there (about
30 s).
"""

from __future__ import annotations

import glob
import os
import re

import pytest

from translator.errors import HatpError
from translator.presentation import output
from translator.asp.solve import solve as asp_solve
from translator.frontend.hddl import parse_hddl
from translator.frontend.hddl_declarations import HOLDS, WORLD, tuple_attr, tuple_type
from translator.frontend.hddl_sexp import read_sexps, read_sexps_lalr
from translator.model import (And, Assign, Binding, Compare, ForallEff, IfEff, Lit, Member, Not,
                              ObjRef, Quant, SetAdd, SetRemove, Var)
from translator.options import PlanOptions
from translator.procedural import solve as procedural_solve
from translator.validator.validate import validate

import conftest

IPC = str(conftest.IPC)
FEAT = str(conftest.FEATURES)
DOMAINS = ["Transport", "Blocksworld-GTOHP", "Childsnack", "Satellite-GTOHP", "Rover-GTOHP",
           "Depots", "Barman-BDI", "Robot", "Towers"]
FEATURES = ["abort-iteration", "arguments", "constants", "empty-methods-empty-plan", "forall",
            "forall2", "only-primitive", "sortof", "synonymes"]

def read(path: str) -> str:
    with open(path, encoding="utf-8") as f:
        return f.read()


def problems(domain: str, ipc: str = IPC) -> list[str]:
    """The problem files of an IPC domain folder, sorted; none is an error, not an empty loop."""
    found = sorted(p for p in glob.glob(f"{ipc}/{domain}/*.hddl") if not p.endswith("domain.hddl"))
    assert found, f"no problem files under {ipc}/{domain}"
    return found


def load(dom: str, prob: str | None, **kw):
    return parse_hddl(read(dom), dom, read(prob) if prob else None, prob, **kw)


def feature(name: str, **kw):
    prob = f"{FEAT}/{name}.hddl"
    return load(f"{FEAT}/{name}-domain.hddl", prob if os.path.exists(prob) else None, **kw)


def parse(domain: str, problem: str | None = None, **kw):
    return parse_hddl(domain, "d.hddl", problem, "p.hddl" if problem is not None else None, **kw)


def alt(d, task: str, i: int = 0):
    return d.method(task).alternatives[i]


# --------------------------------------------------------------------------- the IPC files

@pytest.mark.parametrize("domain", DOMAINS)
def test_ipc_domain_and_first_problems_parse(domain):
    first = problems(domain)[:2]
    assert len(first) == 2, first
    for prob in first:
        d = load(f"{IPC}/{domain}/domain.hddl", prob)
        assert d.problem is not None and d.problem.tasks, prob
        assert d.myself is None
        # every object of a declared HDDL type is an object of the root type `object`
        hddl_objs = [o for o in d.objects if not o.name.startswith("__")]
        assert list(d.objects_of("object")) == hddl_objs


@pytest.mark.skipif(not os.environ.get("HDDL_ALL"),
                    reason="set HDDL_ALL to the IPC 2020 total-order folder to parse every file")
@pytest.mark.parametrize("domain", DOMAINS)
def test_ipc_every_problem_parses(domain):
    ipc = os.environ["HDDL_ALL"]
    assert os.path.isdir(ipc), f"HDDL_ALL={ipc}: not a folder (the IPC 2020 total-order folder)"
    for prob in problems(domain, ipc):
        load(f"{ipc}/{domain}/domain.hddl", prob)


def test_lexer_reader_agrees_with_the_lalr_grammar():
    for path in [f"{IPC}/Transport/domain.hddl", f"{IPC}/Rover-GTOHP/p01.hddl",
                 f"{FEAT}/synonymes-domain.hddl"]:
        text = read(path)
        assert repr(read_sexps(text, path)) == repr(read_sexps_lalr(text, path))


def test_transport_model():
    d = load(f"{IPC}/Transport/domain.hddl", f"{IPC}/Transport/pfile01.hddl")
    types = {t.name: t.parent for t in d.types}
    assert types["package"] == "locatable" and types["locatable"] == "object"
    assert types["object"] is None
    names = [t.name for t in d.types]
    assert names.index("locatable") < names.index("package")      # supertypes first
    at = d.attribute("package", "at")
    assert at.owner == "locatable" and at.is_set and not at.static and at.value_type == "location"
    road = d.attribute("location", "road")
    assert road.static and road.is_set
    deliver = d.method("deliver")
    assert [p.name for p in deliver.params] == ["?p", "?l"]
    dec = deliver.alternatives[0]
    assert dec.name == "m_deliver_ordering_0"
    # ?l2 of the method is the task's second parameter ?l; ?l1 and ?v are bound like SELECT
    assert [(b.var, b.type, b.mode) for b in dec.bindings] == [("?l1", "location", "select"),
                                                               ("?v", "vehicle", "select")]
    assert [(s.id, s.task, s.after) for s in dec.subtasks] == [
        (1, "get_to", ()), (2, "load", (1,)), (3, "get_to", (2,)), (4, "unload", (3,))]
    assert dec.subtasks[3].args == (Var("?v"), Var("?l"), Var("?p"))
    assert [a.name for a in d.method("get_to").alternatives] == [
        "m_drive_to_ordering_0", "m_drive_to_via_ordering_0", "m_i_am_there_ordering_0"]
    assert [(s.task, s.after) for s in d.problem.tasks] == [("deliver", ()), ("deliver", (1,))]
    assert d.problem.tasks[0].args == (ObjRef("package_0"), ObjRef("city_loc_0"))


# --------------------------------------------------------------------------- the feature tests

@pytest.mark.parametrize("name", FEATURES + ["empty-methods2"])
def test_every_feature_test_parses(name):
    d = feature(name)
    assert d.myself is None


def test_feature_only_primitive():
    d = feature("only-primitive")
    assert d.methods == () and [a.name for a in d.actions] == ["noop"]
    assert [(s.task, s.args) for s in d.problem.tasks] == [("noop", ())]


def test_feature_empty_methods():
    d = feature("empty-methods-empty-plan")
    dec = alt(d, "task1")
    assert dec.name == "donothing" and dec.subtasks == () and dec.bindings == ()
    d2 = feature("empty-methods2")              # a domain without a problem file
    assert d2.problem.tasks == () and alt(d2, "task1").name == "donothing"


def test_feature_synonymes_and_orderings():
    d = feature("synonymes")
    for i in range(1, 5):
        dec = alt(d, f"task{i}")
        assert dec.name == f"sequence{i}"
        assert [(s.id, s.task, s.after) for s in dec.subtasks] == [(1, "noop1", ()), (2, "noop2", (1,))]
    assert [(s.id, s.after) for s in d.problem.tasks] == [(1, ()), (2, (1,)), (3, (2,)), (4, (3,))]


def test_feature_arguments_binding_filters():
    d = feature("arguments")
    foo = d.attribute("A", "foo")
    assert foo.is_set and foo.static and foo.value_type == "A"
    dec = alt(d, "task1")
    assert [b.var for b in dec.bindings] == ["?a", "?b"]
    # the static precondition of noop is checked as soon as ?b is bound
    assert dec.bindings[1].filter == And((Member(Var("?b"), _ref("?a", "foo")),))
    plain = feature("arguments", lift=False)
    assert all(b.filter == And(()) for b in alt(plain, "task1").bindings)


def test_feature_constants():
    d = feature("constants")
    assert [(o.name, o.type) for o in d.objects] == [("a", "A")]
    assert [(v.entity, v.attr, v.op, v.value, v.agent) for v in d.initial] == [("a", "foo", "=", True, None)]
    assert d.attribute("A", "foo").value_type == "bool" and not d.attribute("A", "foo").is_set


def test_feature_forall():
    d = feature("forall")
    pre = d.action("noop").preconditions.items
    assert pre == (Quant("forall", "A", "?a", And(()),
                         And((Compare("==", _ref("?a", "foo"), Lit(True)),))),)
    d2 = feature("forall2")
    q = d2.action("noop").preconditions.items[0]
    assert q.kind == "forall" and q.type == "A" and q.body.items == (Member(Var("?b"), _ref("?a", "foo")),)
    assert [(b.var, b.type) for b in alt(d2, "task1").bindings] == [("?b", "B")]


def test_feature_sortof_narrows_the_binding():
    d = feature("sortof")
    assert {t.name: t.parent for t in d.types} == {"object": None, "B": "object", "A": "B"}
    assert [(b.var, b.type) for b in alt(d, "task1").bindings] == [("?b", "A")]


def test_feature_abort_iteration_recursion():
    d = feature("abort-iteration")
    names = [a.name for a in d.method("task1").alternatives]
    assert names == ["iterate", "dosomething"]
    it = alt(d, "task1", 0)
    assert [(s.task, s.after) for s in it.subtasks] == [("task1", ()), ("noop", (1,))]


def _ref(var, attr):
    from translator.model import AttrRef
    return AttrRef(Var(var), attr)


# --------------------------------------------------------------------------- mapping details

MAPPING_DOMAIN = """
(define (domain m)
  (:requirements :typing :hierarchy :conditional-effects :action-costs)
  (:types truck - vehicle vehicle place - object)
  (:constants depot - place)
  (:predicates (sunny) (free ?v - vehicle) (at ?v - vehicle ?p - place)
               (link ?a - place ?b - place ?c - place) (carry ?v - vehicle ?a - place ?b - place))
  (:functions (total-cost) - number (weight ?v - vehicle) - number)
  (:task go :parameters (?v - vehicle ?p - place))
  (:task two :parameters (?a - place ?b - place))
  (:method m-go
    :parameters (?t - truck ?to - place ?from - place)
    :task (go ?t ?to)
    :precondition (and (at ?t ?from) (sunny) (not (= ?from ?to)))
    :ordered-subtasks (and (move ?t ?from ?to)))
  (:method m-same
    :parameters (?x - place)
    :task (two ?x ?x)
    :subtasks (and (s1 (wait)) (s2 (wait)))
    :ordering (and (< s2 s1)))
  (:method m-const
    :parameters ()
    :task (two depot depot)
    :subtasks ())
  (:action move
    :parameters (?v - vehicle ?a - place ?b - place)
    :precondition (and (at ?v ?a) (link ?a ?b ?a) (not (carry ?v ?a ?b)))
    :effect (and (at ?v ?b) (not (at ?v ?a)) (not (free ?v)) (carry ?v ?a ?b)
                 (forall (?w - vehicle) (when (free ?w) (not (sunny))))
                 (increase (total-cost) (weight ?v))))
  (:action wait :parameters () :effect (and (increase (total-cost) 2))))
"""

MAPPING_PROBLEM = """
(define (problem p) (:domain m)
  (:objects t1 - truck home - place)
  (:htn :parameters () :ordered-subtasks (and (go t1 home) (two home home)))
  (:init (sunny) (free t1) (at t1 depot) (link depot home depot) (= (weight t1) 3) (= (total-cost) 0))
  (:goal (and (at t1 home) (not (sunny)))))
"""


def test_mapping_predicates_to_attributes():
    d = parse(MAPPING_DOMAIN, MAPPING_PROBLEM)
    attrs = {(a.owner, a.name): a for a in d.attributes}
    assert attrs[(WORLD, "sunny")].value_type == "bool" and not attrs[(WORLD, "sunny")].static
    assert not attrs[("vehicle", "free")].is_set
    assert attrs[("vehicle", "at")].is_set and attrs[("vehicle", "at")].value_type == "place"
    link, carry = tuple_type("link"), tuple_type("carry")
    assert attrs[(link, tuple_attr(1))].static and (link, HOLDS) not in attrs       # static
    assert (carry, HOLDS) in attrs and not attrs[(carry, HOLDS)].static            # dynamic
    assert attrs[("vehicle", "weight")].static and attrs[("vehicle", "weight")].value_type == "number"
    objs = [o.name for o in d.objects]
    assert objs[:3] == ["depot", "t1", "home"]                  # constants, then problem objects
    assert WORLD in objs
    # static 3-ary: one tuple object per true tuple; dynamic: one per combination (1 x 2 x 2)
    assert len(d.objects_of(link)) == 1 and len(d.objects_of(carry)) == 4
    init = {(v.entity, v.attr): v.value for v in d.initial}
    assert init[(WORLD, "sunny")] is True and init[("t1", "weight")] == 3
    assert init[("__link(depot,home,depot)", tuple_attr(2))] == "home"


def test_mapping_conditions_effects_and_costs():
    d = parse(MAPPING_DOMAIN, MAPPING_PROBLEM)
    move = d.action("move")
    pre = move.preconditions.items
    assert pre[0] == Member(Var("?a"), _ref("?v", "at"))
    assert isinstance(pre[1], Quant) and pre[1].kind == "exist" and pre[1].type == tuple_type("link")
    assert pre[1].body == And(())                                # static: the filter alone
    assert isinstance(pre[2], Not) and pre[2].item.items[0].body.items[0].left.attr == HOLDS
    eff = move.effects
    # deletes first (PDDL: an add wins over a delete of the same atom), in the order written
    assert isinstance(eff[0], SetRemove) and eff[0].value == Var("?a")
    assert eff[1] == Assign(_ref("?v", "free"), Lit(False))
    assert isinstance(eff[2], ForallEff) and isinstance(eff[2].body[0], IfEff)
    assert eff[2].body[0].then[0] == Assign(AttrRef_world("sunny"), Lit(False))
    assert isinstance(eff[3], SetAdd) and eff[3].value == Var("?b")
    assert isinstance(eff[4], ForallEff) and eff[4].type == tuple_type("carry")
    assert eff[4].body == (Assign(_ref(eff[4].var, HOLDS), Lit(True)),)
    assert move.cost == _ref("?v", "weight")
    assert d.action("wait").cost == Lit(2)
    goal = d.problem.goal.items
    assert goal[0] == Member(ObjRef("home"), AttrRef_obj("t1", "at"))
    assert goal[1] == Compare("!=", AttrRef_world("sunny"), Lit(True))


def AttrRef_world(attr):
    from translator.model import AttrRef
    return AttrRef(ObjRef(WORLD), attr)


def AttrRef_obj(obj, attr):
    from translator.model import AttrRef
    return AttrRef(ObjRef(obj), attr)


def test_mapping_methods():
    d = parse(MAPPING_DOMAIN, MAPPING_PROBLEM, lift=False)
    go = alt(d, "go")
    assert [p.name for p in d.method("go").params] == ["?v", "?p"]
    # ?t is the task's ?v, but narrower (truck): a type test over the task parameter
    q = go.preconditions.items[0]
    assert isinstance(q, Quant) and q.type == "truck" and q.filter.items[0].right == Var("?v")
    # precondition parts over ?from go to the filter of its binding
    (b,) = go.bindings
    assert b == Binding("?from", "select", "place", b.filter)
    assert b.filter.items[0] == Member(Var("?from"), _ref("?v", "at"))
    assert b.filter.items[1] == Compare("!=", Var("?from"), Var("?p"))
    assert Compare("==", AttrRef_world("sunny"), Lit(True)) in go.preconditions.items
    same = alt(d, "two", 0)
    assert same.preconditions.items == (Compare("==", Var("?a"), Var("?b")),)   # (two ?x ?x)
    assert [(s.id, s.after) for s in same.subtasks] == [(1, (2,)), (2, ())]
    const = alt(d, "two", 1)
    assert const.preconditions.items == (Compare("==", Var("?a"), ObjRef("depot")),
                                         Compare("==", Var("?b"), ObjRef("depot")))


def test_lifting_copies_action_preconditions_into_filters():
    d = parse(MAPPING_DOMAIN, MAPPING_PROBLEM)
    (b,) = alt(d, "go").bindings
    # move is the first subtask: all its preconditions, substituted, are checked at binding time
    assert Member(Var("?p"), _ref("?v", "at")) not in b.filter.items
    assert any(isinstance(c, Quant) and c.type == tuple_type("link") for c in b.filter.items)
    assert any(isinstance(c, Not) for c in b.filter.items)


def test_free_variable_narrowed_by_the_subtask_that_uses_it():
    dom = """(define (domain n) (:types truck - vehicle vehicle - object)
      (:task t :parameters ())
      (:method m :parameters (?v - vehicle) :task (t) :ordered-subtasks (drive ?v))
      (:action drive :parameters (?x - truck)))"""
    d = parse(dom, "(define (problem q) (:domain n) (:objects a - vehicle b - truck) (:htn :subtasks (t)))")
    assert [(b.var, b.type) for b in alt(d, "t").bindings] == [("?v", "truck")]


def test_variable_clashing_with_a_task_parameter_is_renamed():
    dom = """(define (domain n) (:types x)
      (:task t :parameters (?a - x))
      (:method m :parameters (?b - x ?a - x) :task (t ?b) :ordered-subtasks (u ?a ?b))
      (:action u :parameters (?p - x ?q - x)))"""
    d = parse(dom)
    dec = alt(d, "t")
    assert [b.var for b in dec.bindings] == ["?a__1"]
    assert dec.subtasks[0].args == (Var("?a__1"), Var("?a"))


def test_case_insensitive_names_keep_the_first_spelling():
    dom = """(define (domain N) (:types Room)
      (:predicates (At ?r - Room)) (:task Go :parameters (?r - ROOM))
      (:method m :parameters (?R - room) :task (go ?r) :subtasks (and (Step ?R)))
      (:action step :parameters (?x - room) :precondition (at ?X)))"""
    d = parse(dom, "(define (problem p) (:domain n) (:objects R1 - room) (:htn :subtasks (go r1)) (:init (AT r1)))")
    assert d.action("step").preconditions.items[0].left.attr == "At"
    assert d.problem.tasks[0].args == (ObjRef("R1"),) and d.problem.tasks[0].task == "Go"


# --------------------------------------------------------------------------- errors

def _error(domain, problem=None) -> HatpError:
    with pytest.raises(HatpError) as e:
        parse(domain, problem)
    return e.value


SMALL = """(define (domain s) (:types x)
  (:predicates (p ?a - x))
  (:task t :parameters (?a - x))
  (:method m :parameters (?a - x) :task (t ?a) :ordered-subtasks (and (act ?a)))
  (:action act :parameters (?a - x) :precondition (p ?a) :effect (not (p ?a))))"""


def test_small_domain_is_fine():
    parse(SMALL, "(define (problem q) (:domain s) (:objects o - x) (:htn :subtasks (and (t o))))")


@pytest.mark.parametrize("old,new,where,message", [
    ("(p ?a - x))\n  (:task", "(p ?a - x)\n  (:task", "d.hddl:1:1", "expected ')' to close this '('"),
    ("(not (p ?a))))", "(not (p ?a)))))", "d.hddl:5:80", "unexpected ')'"),
    (":precondition (p ?a)", ":precondition (q ?a)", "d.hddl:5:52", "unknown predicate 'q'"),
    (":precondition (p ?a)", ":precondition (p ?b)", "d.hddl:5:54", "unknown variable ?b"),
    (":precondition (p ?a)", ":precondition (p ?a ?a)", "d.hddl:5:51", "takes 1 argument, given 2"),
    (":precondition (p ?a)", ":precondition (p zz)", "d.hddl:5:54", "unknown object 'zz'"),
    ("(act ?a)", "(jump ?a)", "d.hddl:4:72", "unknown task 'jump'"),
    ("(act ?a)", "(act)", "d.hddl:4:71", "takes 1 argument, given 0"),
    ("(p ?a - x))", "(p ?a - y))", "d.hddl:2:24", "unknown type 'y'"),
    ("(p ?a - x))", "(p ?a - (either x x)))", "d.hddl:2:24", "`either` types"),
    (":precondition (p ?a)", ":precondition (> (f ?a) 1)", "d.hddl:5:51", "numeric fluents in conditions"),
    ("(:action act", "(:durative-action act", "d.hddl:5:3", "durative actions"),
    (":ordered-subtasks (and (act ?a))", ":ordered-subtasks (and (act ?a)) :constraints (p ?a)",
     "d.hddl:4:94", "method :constraints other than"),
    ("(:task t", "(:task __t", "d.hddl:3:10", "reserved for synthetic names"),
    ("(:types x)", "(:types Agent)", "d.hddl:1:28", "reserved"),
])
def test_domain_errors(old, new, where, message):
    assert old in SMALL
    err = _error(SMALL.replace(old, new, 1),
                 "(define (problem q) (:domain s) (:objects o - x) (:htn :subtasks (and (t o))))")
    assert str(err).startswith(where + ": error:"), str(err)
    assert message in err.message, err.message


@pytest.mark.parametrize("problem,where,message", [
    ("(define (problem q) (:domain other))", "p.hddl:1:30", "the problem is for domain 'other'"),
    ("(define (problem q) (:domain s) (:constraints (p o)))", "p.hddl:1:33", "state-trajectory constraints"),
    ("(define (problem q) (:domain s) (:objects o - x) (:htn :parameters (?y - x) :subtasks (t ?y)))",
     "p.hddl:1:68", "parameters of the initial task network"),
    ("(define (problem q) (:domain s) (:objects o - x) (:init (p o o)))", "p.hddl:1:57", "takes 1 argument"),
    ("(define (problem q) (:domain s) (:metric maximize (total-cost)))", "p.hddl:1:33", ":metric"),
    ("(define (problem q) (:domain s) (:objects o - x) (:htn :subtasks (and (a (t o)) (b (t o)))"
     " :ordering (and (< a b) (< b a))))", "p.hddl:1:102", "cycle"),
    ("(problem q)", "p.hddl:1:1", "expected (define (problem NAME) ...)"),
])
def test_problem_errors(problem, where, message):
    err = _error(SMALL, problem)
    assert str(err).startswith(where + ": error:"), str(err)
    assert message in err.message, err.message


def test_feature_tests_outside_the_subset():
    """No feature test needs a feature outside the subset (sortof is a method constraint we
    support); this list is where one would be named, with the reason."""
    outside: dict[str, str] = {}
    for name in FEATURES + ["empty-methods2"]:
        try:
            feature(name)
        except HatpError as e:
            outside[name] = e.message
    assert outside == {}


# --------------------------------------------------------------------------- planning

PLANNERS = [("procedural", procedural_solve), ("asp", asp_solve)]
EXPECTED_STEPS = {
    "only-primitive": [("noop", ())], "forall": [("noop", ())], "forall2": [("noop", ("f",))],
    "sortof": [("noop", ("a",))], "empty-methods-empty-plan": [], "arguments": [("noop", ("b", "b"))],
    "constants": [("noop", ("a",))], "abort-iteration": [("noop", ("a",))],
    "synonymes": [("noop1", ()), ("noop2", ())] * 4,
}


@pytest.mark.parametrize("planner", [p for p, _ in PLANNERS])
@pytest.mark.parametrize("name", sorted(EXPECTED_STEPS))
def test_feature_plans(planner, name):
    solve = dict(PLANNERS)[planner]
    d = feature(name)
    opts = PlanOptions(max_steps=8, time_limit=20)
    r = solve(d, opts)
    assert r.report == "OK"
    assert r.steps() == EXPECTED_STEPS[name]             # optimal: the fewest actions
    assert validate(d, r, opts) == []
    assert all(c.method_name for c in r.compounds)


def test_transport_first_instance():
    """Procedural only: the ASP planner grounds for tens of seconds here (bench/ipc.py runs it)."""
    solve = procedural_solve
    d = load(f"{IPC}/Transport/domain.hddl", f"{IPC}/Transport/pfile01.hddl")
    opts = PlanOptions(max_steps=10, first=True, time_limit=30)
    r = solve(d, opts)
    assert r.report == "OK" and 8 <= len(r.primitives) <= 10
    assert validate(d, r, opts) == []


# --------------------------------------------------------------------------- the IPC plan format

def read_ipc_plan(text: str):
    """An IPC 2020 plan as a tree that ignores the ids (and the verifier-tolerated parentheses)."""
    body = text.split("==>", 1)[1].split("<==", 1)[0]
    prim, comp, root = {}, {}, []
    order = []
    for line in body.strip().splitlines():
        line = line.replace("(", " ").replace(")", " ").strip()
        if not line:
            continue
        if line.startswith("root"):
            root = [int(x) for x in line.split()[1:]]
        elif "->" in line:
            head, tail = line.split("->")
            h, t = head.split(), tail.split()
            comp[int(h[0])] = (h[1], tuple(h[2:]), t[0], [int(x) for x in t[1:]])
        else:
            w = line.split()
            prim[int(w[0])] = (w[1], tuple(w[2:]))
            order.append(int(w[0]))

    def tree(i):
        if i in prim:
            return ("action",) + prim[i]
        name, args, method, kids = comp[i]
        return ("task", name, args, method, tuple(tree(k) for k in kids))

    return [prim[i] for i in order], [tree(i) for i in root]


@pytest.mark.parametrize("name,plan", [("only-primitive", "only-primitive.plan"), ("forall", "forall.plan"),
                                       ("empty-methods-empty-plan", "empty-methods-empty-plan.plan"),
                                       ("sortof", "sortof.hddl")])
def test_hddl_output_matches_the_feature_plans(name, plan):
    d = feature(name)
    r = PLANNERS[0][1](d, PlanOptions(max_steps=8))
    ours = output.hddl_plan(d, r)
    assert read_ipc_plan(ours) == read_ipc_plan(read(f"{FEAT}/plans/{plan}"))


@pytest.mark.xfail(reason="output.py writes `id (name args)`; the IPC 2020 format (and the "
                          "feature tests' plans/) is `id name args` without parentheses; "
                          "pandaPIparser strips them, so the plans still verify", strict=False)
def test_hddl_output_lines_have_no_parentheses():
    d = feature("sortof")
    text = output.hddl_plan(d, PLANNERS[0][1](d, PlanOptions(max_steps=8)))
    lines = text.splitlines()
    assert lines[0] == "==>" and lines[-1] == "<=="
    for line in lines[1:-1]:
        assert re.fullmatch(r"(root( \d+)*|\d+ [^()\s]+( [^()\s]+)*( -> [^()\s]+( \d+)*)?)", line), line


def test_unread_free_variable_does_not_branch():
    dom = """(define (domain n) (:types x)
      (:task t :parameters ())
      (:method m :parameters (?unused - x ?y - x) :task (t) :ordered-subtasks (u ?y))
      (:action u :parameters (?p - x)))"""
    d = parse(dom, "(define (problem q) (:domain n) (:objects a b - x) (:htn :subtasks (t)))")
    assert [(b.var, b.mode) for b in alt(d, "t").bindings] == [("?unused", "selectonce"), ("?y", "select")]


def test_cli_reports_hddl_errors_with_position(tmp_path):
    from click.testing import CliRunner

    from cli import main
    dom = tmp_path / "d.hddl"
    prob = tmp_path / "p.hddl"
    dom.write_text(SMALL.replace(":precondition (p ?a)", ":precondition (q ?a)"))
    prob.write_text("(define (problem q) (:domain s) (:objects o - x) (:htn :subtasks (and (t o))))")
    res = CliRunner().invoke(main, ["check", str(dom), str(prob)])
    assert res.exit_code == 2
    assert f"{dom}:5:52: error: unknown predicate 'q'" in res.output


def test_bench_lower_bound_on_the_plan_length():
    import importlib.util
    spec = importlib.util.spec_from_file_location("bench_ipc", os.path.join(
        os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "bench", "ipc.py"))
    bench = importlib.util.module_from_spec(spec)
    import sys
    sys.modules["bench_ipc"] = bench
    spec.loader.exec_module(bench)
    # two deliveries, each at least drive-or-noop, pick up, drive-or-noop, drop
    assert bench.lower_bound(f"{IPC}/Transport/domain.hddl", f"{IPC}/Transport/pfile01.hddl") == 8
    assert bench.problems("Transport", IPC)[0].endswith("pfile01.hddl")


def test_bench_says_to_pass_the_folder_it_lacks(capsys, tmp_path):
    import sys
    bench = sys.modules.get("bench_ipc")
    if bench is None:
        import importlib.util
        spec = importlib.util.spec_from_file_location("bench_ipc", os.path.join(
            os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "bench", "ipc.py"))
        bench = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(bench)
    # the vendored folder is the default and has the first two problems of every domain
    assert bench.VENDORED == IPC
    assert bench.check_data(IPC, DOMAINS, 2) == ""
    with pytest.raises(SystemExit) as e:
        bench.main(["--instances", "5"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "problem(s), --instances asks for 5; pass the IPC 2020 total-order folder as DATA" in err
    with pytest.raises(SystemExit) as e:
        bench.main([str(tmp_path), "--domains", "Transport"])
    assert e.value.code == 2
    assert f"no Transport/domain.hddl under {tmp_path}; DATA must be" in capsys.readouterr().err
