"""Nested repeats (encodings/nesting.lp, translator/asp/translate/nesting.py): a compound task done
again inside itself, from the same state, whose inner run ends in the state the outer one
ends in, is cut. The tests enumerate every plan of a small Transport problem within a fixed
horizon, with the cut and without it, and check that the cut removes plans, keeps the
shortest ones, and removes only plans that a kept plan shortens."""

from __future__ import annotations

import os

from translator.asp import translate as F
from translator.asp.translate import nesting
from translator.asp.solve import AspSession
from translator.frontend.load import load_scenario
from translator.frontend.hddl import parse_hddl
from translator.options import PlanOptions

from conftest import ipc_files

TRANSPORT_DOMAIN, TRANSPORT_PFILE01 = (str(p) for p in ipc_files("Transport", "pfile01"))
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# one truck at l1, a self-loop road at l1 and a road each way to l2: `get_to t l1` can
# repeat itself (via l1, or via l2 and back) before the package is picked up
LOOP = """(define (problem loop) (:domain domain_htn)
 (:objects p - package c0 c1 - capacity_number l1 l2 - location t - vehicle)
 (:htn :parameters () :ordered-subtasks (and (deliver p l2)))
 (:init (capacity_predecessor c0 c1) (road l1 l1) (road l1 l2) (road l2 l1)
        (at p l1) (at t l1) (capacity t c1)))"""

# HATP, an atom variable (JIDO.at) instead of a set. Wander(R) is done with no children, or
# by wandering first and then moving one step: a left recursion whose end state depends on
# the moves, so the cut must compare the states. A has a self-loop: a Wander inside a
# Wander that moves A -> A ends where its inner Wander ended (cut); the outermost Wander,
# which moves A -> B after its inner one, does not (kept: Arrive needs JIDO at B).
# Not in tests/cases: every branch that only decomposes costs nothing, so without a small
# max_steps the optimality proof runs to the horizon's cap.
WANDER = """factdatabase {
  define entityType Spot;
  define entityAttributes Spot {
    static set Spot next;
  }
  define entityAttributes Agent {
    dynamic atom Spot at;
  }
  JIDO = new Agent;
  A = new Spot;
  B = new Spot;
  A.next <<= A;
  A.next <<= B;
  B.next <<= A;
  JIDO.at = A;
}
HTN {
  method Wander(Agent R) {
    { preconditions { }; subtasks { }; }
    {
      preconditions { };
      subtasks {
        X = SELECT(Spot, { });
        Y = SELECT(Spot, { Y in X.next; });
        1: Wander(R);
        2: Move(R, X, Y) > 1;
      };
    }
  }
  action Move(Agent R, Spot F, Spot T) {
    preconditions { R.at == F; T in F.next; };
    effects { R.at = T; };
    cost { 1 };
    duration { 1 };
  }
  action Arrive(Agent R, Spot S) {
    preconditions { R.at == S; };
    effects { };
    cost { 0 };
    duration { 1 };
  }
}
problem {
  tasks { 1: Wander(JIDO); 2: Arrive(JIDO, B) > 1; };
}
"""


def transport(problem: str):
    with open(TRANSPORT_DOMAIN) as fh:
        return parse_hddl(fh.read(), "domain.hddl", problem, "loop.hddl")


def all_plans(domain, h: int, max_steps: int = 12) -> set[tuple[str, ...]]:
    """Every action sequence of a branch that ends within h ticks."""
    s = AspSession(domain, PlanOptions(max_steps=max_steps, tick_names=0))
    s._ground_to(h)
    s._set_mode(h, "complete")
    conf = s.ctl.configuration.solve
    conf.models, conf.opt_mode = "0", "ignore"
    out: set[tuple[str, ...]] = set()

    def on_model(m):
        occ = sorted((a.arguments[0].number, str(a.arguments[1]))
                     for a in m.symbols(atoms=True) if a.name == "occurs")
        out.add(tuple(" ".join((s.facts.tasks[g].name,) + tuple(map(str, s.facts.tasks[g].args)))
                      for _, g in occ))
    s.ctl.solve(on_model=on_model)
    return out


def is_subsequence(short: tuple, long: tuple) -> bool:
    it = iter(long)
    return all(x in it for x in short)


def test_the_cut_removes_only_plans_a_kept_plan_shortens(monkeypatch):
    kept = all_plans(transport(LOOP), 16)
    monkeypatch.setattr(nesting, "nests", lambda *a: [])
    every = all_plans(transport(LOOP), 16)
    assert kept < every, "the cut should remove the plans that repeat get_to inside itself"
    shortest = min(map(len, every))
    assert shortest == 4
    assert {p for p in kept if len(p) == shortest} == {p for p in every if len(p) == shortest}
    for plan in every - kept:
        assert any(len(k) < len(plan) and is_subsequence(k, plan) for k in kept), plan
    # a repeat ending where its outer task ends: via l1 around the self-loop, and l1 -> l2 -> l1
    assert not any(("drive t l1 l1", "drive t l1 l1", "pick_up t l1 p c0 c1") == p[:3] for p in kept)
    assert any(("drive t l1 l1", "drive t l1 l1", "pick_up t l1 p c0 c1") == p[:3] for p in every)


def test_left_recursive_tasks_are_marked():
    d, _ = load_scenario([TRANSPORT_DOMAIN, TRANSPORT_PFILE01])
    f = F.reify(d, PlanOptions())
    nestable = {line.split("(")[1].split(",")[0] for line in f.text.splitlines() if line.startswith("nestable(")}
    names = {f.tasks[g].name for g in nestable}
    assert names == {"get_to"}


def test_the_cut_compares_atom_variables(monkeypatch, tmp_path):
    path = tmp_path / "wander.hatp"
    path.write_text(WANDER)
    kept = all_plans(load_scenario([str(path)])[0], 12, max_steps=4)
    monkeypatch.setattr(nesting, "nests", lambda *a: [])
    every = all_plans(load_scenario([str(path)])[0], 12, max_steps=4)
    assert kept < every
    assert ("Move JIDO A B", "Arrive JIDO B") in kept
    assert min(map(len, kept)) == min(map(len, every)) == 2
    for plan in every - kept:
        assert any(len(k) < len(plan) and is_subsequence(k, plan) for k in kept), plan
    assert ("Move JIDO A A", "Move JIDO A B", "Arrive JIDO B") in every - kept


def test_no_cut_for_a_first_plan():
    # --first: no proof, and the cut slowed the first plan down (nesting.py, nests)
    d, _ = load_scenario([TRANSPORT_DOMAIN, TRANSPORT_PFILE01])
    assert "\nnestable(" in "\n" + F.reify(d, PlanOptions()).text
    assert "\nnestable(" not in "\n" + F.reify(d, PlanOptions(first=True)).text


def test_no_cut_with_belief_management():
    # the paper's scenario: other agents' beliefs and communication actions are part of the
    # state the cut would compare, and inserted actions come between the ticks
    d, _ = load_scenario([os.path.join(ROOT, "scenarios", "clean_table_7.hatp")])
    f = F.reify(d, PlanOptions())
    assert "\nnestable(" not in "\n" + f.text
    assert f"#const nestwin={nesting.NEST_WINDOW}." in f.text


def test_strongly_connected_components():
    g = {"a": {"b"}, "b": {"a", "c"}, "c": {"c"}, "d": {"a"}, "e": set()}
    comp = F.strongly_connected(g)
    assert comp["a"] == comp["b"]
    assert len({comp["a"], comp["c"], comp["d"], comp["e"]}) == 4
