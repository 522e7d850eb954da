"""Persistent preconditions (translator/frontend/persistence.py): a literal a method's later subtask
needs and nothing before it can write is checked when the method is chosen, and it never
changes the optimum (checked against the plain translation, lift=False, with both planners)."""

from __future__ import annotations

from translator.frontend.hddl import parse_hddl
from translator.model import AttrRef, Compare, Lit, Member, Var
from translator.options import PlanOptions

from conftest import ipc_files


def read(path: str) -> str:
    with open(path, encoding="utf-8") as f:
        return f.read()


def parse(domain: str, problem: str | None = None, **kw):
    return parse_hddl(domain, "d.hddl", problem, "p.hddl" if problem is not None else None, **kw)


def filters(d, task: str, i: int = 0) -> dict:
    dec = d.method(task).alternatives[i]
    return {b.var: set(b.filter.items) for b in dec.bindings}


def member(elem: str, base: str, attr: str) -> Member:
    return Member(Var(elem), AttrRef(Var(base), attr), False)


# A job prepares a thing (writes ready), then uses it at a place. `use` needs ready (written by
# the preparation: stays with the action), at (written only by move, which the preparation
# never reaches: checked when the place is bound) and nothing else.
DOMAIN = """
(define (domain h) (:requirements :typing :hierarchy :negative-preconditions)
  (:types thing place)
  (:predicates (at ?t - thing ?p - place) (ready ?t - thing))
  (:task job :parameters (?t - thing))
  (:task prep :parameters (?t - thing))
  (:task relocate :parameters (?t - thing ?p - place))
  (:method m-job :parameters (?t - thing ?p - place) :task (job ?t)
    :ordered-subtasks (and (prep ?t) (use ?t ?p)))
  (:method m-prep :parameters (?t - thing) :task (prep ?t) :ordered-subtasks (and (make-ready ?t)))
  (:method m-relocate :parameters (?t - thing ?p - place) :task (relocate ?t ?p)
    :ordered-subtasks (and (move ?t ?p)))
  (:action make-ready :parameters (?t - thing) :effect (ready ?t))
  (:action move :parameters (?t - thing ?p - place) :effect (at ?t ?p))
  (:action use :parameters (?t - thing ?p - place) :precondition (and (ready ?t) (at ?t ?p))))
"""
PROBLEM = """
(define (problem q) (:domain h) (:objects a - thing p1 p2 p3 - place)
  (:htn :ordered-subtasks (and (job a))) (:init (at a p2)))
"""


def test_literal_nothing_before_can_write_is_checked_at_the_binding():
    d = parse(DOMAIN, PROBLEM)
    f = filters(d, "job")
    assert member("?p", "?t", "at") in f["?p"]
    ready = Compare("==", AttrRef(Var("?t"), "ready"), Lit(True))
    assert ready not in f["?p"] and ready not in d.method("job").alternatives[0].preconditions.items
    plain = filters(parse(DOMAIN, PROBLEM, lift=False), "job")
    assert member("?p", "?t", "at") not in plain["?p"]


def test_literal_an_earlier_subtask_can_write_is_not_checked_early():
    # the same job, but the preparation also relocates the thing: at is no longer persistent
    dom = DOMAIN.replace("(:method m-prep :parameters (?t - thing) :task (prep ?t) "
                         ":ordered-subtasks (and (make-ready ?t)))",
                         "(:method m-prep :parameters (?t - thing ?q - place) :task (prep ?t) "
                         ":ordered-subtasks (and (make-ready ?t) (relocate ?t ?q)))")
    assert dom != DOMAIN
    f = filters(parse(dom, PROBLEM), "job")
    assert member("?p", "?t", "at") not in f["?p"]


def test_the_pruned_branches_held_no_plan():
    from translator.asp.solve import solve as asp
    from translator.procedural import solve as procedural
    for lift in (True, False):
        d = parse(DOMAIN, PROBLEM, lift=lift)
        for planner in (asp, procedural):
            r = planner(d, PlanOptions(max_steps=8))
            assert r.report == "OK"
            assert r.steps() == [("make-ready", ("a",)), ("use", ("a", "p2"))]


def test_transport_deliver_binds_the_pickup_location_to_the_package():
    dom, prob = map(str, ipc_files("Transport", "pfile01"))
    d = parse_hddl(read(dom), dom, read(prob), prob)
    f = filters(d, "deliver")
    # pick_up (under load, after get_to) needs the package at ?l1; driving moves vehicles only
    assert member("?l1", "?p", "at") in f["?l1"]
    # ... but the vehicle's place is what get_to changes: not checked at the choice
    assert all(member("?l1", "?v", "at") not in fs for fs in f.values())


def test_transport_optimum_unchanged():
    from translator.asp.solve import solve as asp
    dom, prob = map(str, ipc_files("Transport", "pfile01"))
    costs = []
    for lift in (True, False):
        d = parse_hddl(read(dom), dom, read(prob), prob, lift=lift)
        r = asp(d, PlanOptions(max_steps=16))
        assert r.report == "OK" and r.optimal
        costs.append(len(r.steps()))
    assert costs[0] == costs[1] == 8
