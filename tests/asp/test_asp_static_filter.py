"""SELECT candidates whose filter is false on static attributes are never branches, so the ASP
translator leaves them out (translator/asp/translate/static.py). This matters for HDDL,
whose method parameters become SELECTs over every object (Childsnack p01: 55,280 candidates,
20,860 of them ruled out by static predicates). With belief management (myself), conditions
are evaluated in myself's beliefs, and a candidate is left out only when everything its filter
reads is myself's static knowledge: a read of something myself might not know would end the
branch with a question instead (S8), however false the rest is. Conditions are then never
written as their truth: a precondition's reads still decide the communication actions for the
other participants (S10)."""

from __future__ import annotations

import re

import pytest

from translator.asp.translate import domain_facts
from translator.asp.solve import solve as asp_solve
from translator.options import PlanOptions
from translator.frontend.parser import parse_hatp
from translator.procedural import solve as procedural_solve

TEXT = """
factdatabase {
  define entityType Item; define entityType Box; define entityType Spot;
  define entityAttributes Item { static atom bool light; static set Box fitsIn; dynamic atom Spot isAt; }
  %s
  HERE = new Spot; THERE = new Spot;
  I1 = new Item; I2 = new Item; I3 = new Item; B1 = new Box; B2 = new Box;
  I1.light = true; I2.light = false; I3.light = true;
  I1.fitsIn <<= B2; I3.fitsIn <<= B1; I3.fitsIn <<= B2;
  I1.isAt = HERE; I2.isAt = HERE; I3.isAt = HERE;
}
HTN {
  method Store(Agent A) {
    { preconditions { };
      subtasks {
        I = SELECT(Item, { I.light == true; I.isAt == HERE; });
        B = SELECT(Box, { B in I.fitsIn; });
        1: Put(A, I, B);
      }; }
  }
  action Put(Agent A, Item I, Box B) {
    preconditions { I.isAt == HERE; };
    effects { I.isAt = THERE; };
    cost { 1 };
  }
}
problem { tasks { 1: Store(R); 2: Store(R) > 1; }; }
"""

NO_MYSELF = "R = new Agent;"
WITH_MYSELF = "R = myself;"


def candidates(agent_line: str) -> int:
    facts = domain_facts(parse_hatp(TEXT % agent_line, "static.hatp"), PlanOptions(max_steps=4))
    return len(re.findall(r"^bsel\(", facts, re.M))


def test_statically_false_candidates_are_left_out():
    # items: I2 is not light (out); boxes per light item: I1 fits B2, I3 fits B1 and B2
    assert candidates(NO_MYSELF) == 2 + 1 + 2
    # with myself, the item filter also reads I.isAt, which is not static: every item stays;
    # the box filter reads only the static fitsIn: I1 fits B2, I2 nothing, I3 B1 and B2
    assert candidates(WITH_MYSELF) == 3 + 1 + 0 + 2


def solve_both(text: str, name: str):
    """Both planners' plans, which must agree on the optimum."""
    domain = parse_hatp(text, name)
    opts = PlanOptions(max_steps=4)
    asp, proc = asp_solve(domain, opts), procedural_solve(domain, opts)
    assert asp.report == proc.report == "OK"
    assert asp.objective == proc.objective
    assert asp.optimal and proc.optimal
    return domain, opts, asp, proc


@pytest.mark.parametrize("agent_line", [NO_MYSELF, WITH_MYSELF], ids=["no-myself", "myself"])
def test_the_plan_is_the_one_of_the_procedural_planner(agent_line):
    _, _, asp, proc = solve_both(TEXT % agent_line, "static.hatp")
    assert [p.name for p in asp.primitives] == ["Put", "Put"]
    put = {tuple(str(x) for x in p.parameters[1:]) for p in asp.primitives}
    assert {i for i, _ in put} == {"I1", "I3"}


# Conditions decided by static attributes alone, beyond SELECT filters (translate/static.py):
# an EXIST over static relation objects (HDDL's k-ary static predicates take this form) and a
# static conjunct are folded to one node; a SELECT candidate or an alternative whose
# decomposition holds an action that can never be executed is not a branch.
ROADS = """
factdatabase {
  define entityType Spot; define entityType Road; define entityType Cart;
  define entityAttributes Road { static atom Spot src; static atom Spot dst; }
  define entityAttributes Cart { dynamic atom Spot isAt; static atom bool fast; }
  %s
  A = new Spot; B = new Spot; C = new Spot;
  R1 = new Road; R2 = new Road;
  R1.src = A; R1.dst = B; R2.src = B; R2.dst = C;
  K = new Cart; K.isAt = A; K.fast = true;
}
HTN {
  method Go(Agent Ag, Cart K, Spot T) {
    goal { K.isAt == T; };
    { preconditions { K.fast == false; }; subtasks { 1: Crawl(Ag, K, T); }; }
    { preconditions { };
      subtasks {
        F = SELECT(Spot, { K.isAt == F; });
        M = SELECT(Spot, { });
        1: Drive(Ag, K, F, M);
        2: Go(Ag, K, T) > 1;
      }; }
  }
  action Drive(Agent Ag, Cart K, Spot F, Spot M) {
    preconditions { EXIST(Road R, { R.src == F; R.dst == M; }, { }); K.fast == true; K.isAt == F; };
    effects { K.isAt = M; };
    cost { 1 };
  }
  action Crawl(Agent Ag, Cart K, Spot T) {
    preconditions { };
    effects { K.isAt = T; };
    cost { 5 };
  }
}
problem { tasks { 1: Go(R, K, C); }; }
"""


def roads_facts(agent_line: str) -> str:
    return domain_facts(parse_hatp(ROADS % agent_line, "roads.hatp"), PlanOptions(max_steps=4))


def test_static_relations_and_conjuncts_are_folded_without_belief_management():
    facts = roads_facts(NO_MYSELF)
    # no tree reads the static attributes: the EXIST and K.fast are decided per binding
    def read(attr):
        return re.search(rf'^tattr\(\d+,\d+,"{attr}"\)\.', facts, re.M) is not None
    assert not any(read(attr) for attr in ("src", "dst", "fast"))
    assert read("isAt")
    # and the decided conjuncts are left out of the rest: each Drive's precondition is the
    # comparison K.isAt == F itself, not a conjunction with true parts
    drives = re.findall(r'^task\((\d+),t\("Drive"', facts, re.M)
    pres = dict(re.findall(r"^pre\((\d+),(\d+)\)\.", facts, re.M))
    assert drives and all(re.search(rf"^ccmp\({pres[g]},eq,", facts, re.M) for g in drives)
    # with myself they are read in the solver, as before
    facts = roads_facts(WITH_MYSELF)
    assert all(read(attr) for attr in ("src", "dst", "fast"))


def test_decompositions_with_an_action_that_never_runs_are_left_out():
    facts = roads_facts(NO_MYSELF)
    # the Crawl alternative's precondition is false (K is fast): one alternative per Go
    assert len(re.findall(r"^alt\(", facts, re.M)) == 1
    # M per F: only the road's end (A -> B, B -> C; none from C), so 3 + 2 candidates
    assert len(re.findall(r"^bsel\(", facts, re.M)) == 3 + 2
    assert len(re.findall(r"^full\(", facts, re.M)) == 2
    # with myself: the Crawl alternative reads only K.fast (static), so it is left out too;
    # Drive's precondition reads K.isAt, not static, so no Drive is dead: M stays free
    facts = roads_facts(WITH_MYSELF)
    assert len(re.findall(r"^alt\(", facts, re.M)) == 1
    assert len(re.findall(r"^bsel\(", facts, re.M)) == 3 + 3 * 3


@pytest.mark.parametrize("agent_line", [NO_MYSELF, WITH_MYSELF], ids=["no-myself", "myself"])
def test_the_folded_program_plans_like_the_procedural_planner(agent_line):
    _, _, asp, proc = solve_both(ROADS % agent_line, "roads.hatp")
    assert asp.objective == [(1, 2)]
    assert [tuple(str(x) for x in p.parameters[2:]) for p in asp.primitives] == [("A", "B"), ("B", "C")]
    assert [(ln.source, ln.target, ln.variables) for ln in asp.links] == \
        [(ln.source, ln.target, ln.variables) for ln in proc.links]


# A condition is reified as its truth only when everything it reads is static: the reads of a
# condition are every ground E.a of every branch and of every object of a FORALL/EXIST (S8),
# and a read of a written variable can order the schedule (S20). Here the EXIST over roads has
# a static filter and a dynamic body: Drive reads every road's `open`, so the Fix of another
# road, by another agent and written before it, precedes it.
OPEN_ROADS = """
factdatabase {
  define entityType Spot; define entityType Road; define entityType Cart;
  define entityAttributes Road { static atom Spot src; static atom Spot dst; dynamic atom bool open; }
  define entityAttributes Cart { dynamic atom Spot isAt; }
  R = new Agent; H = new Agent;
  A = new Spot; B = new Spot; C = new Spot;
  R1 = new Road; R2 = new Road;
  R1.src = A; R1.dst = B; R1.open = true; R2.src = B; R2.dst = C; R2.open = false;
  K = new Cart; K.isAt = A;
}
HTN {
  action Drive(Agent Ag, Cart K, Spot F, Spot M) {
    preconditions { K.isAt == F; EXIST(Road X, { X.src == F; X.dst == M; }, { X.open == true; }); };
    effects { K.isAt = M; };
    cost { 1 };
  }
  action Fix(Agent Ag, Road X) {
    preconditions { };
    effects { X.open = true; };
    cost { 1 };
  }
}
problem { tasks { 1: Fix(H, R2); 2: Drive(R, K, A, B) > 1; }; }
"""


def test_a_dynamic_read_of_an_object_the_filter_rules_out_still_orders_the_schedule():
    from translator.validator.validate import validate
    domain, opts, asp, proc = solve_both(OPEN_ROADS, "open_roads.hatp")
    assert [p.name for p in asp.primitives] == ["Fix", "Drive"]
    drive = asp.primitives[1]
    assert (drive.begin, drive.end) == (1, 2)
    assert [(p.begin, p.end) for p in asp.primitives] == [(p.begin, p.end) for p in proc.primitives]
    assert [(ln.source, ln.target, ln.variables) for ln in asp.links] == \
        [(ln.source, ln.target, ln.variables) for ln in proc.links]
    assert validate(domain, asp, opts) == []


# The paper's 6.1 with the human not knowing who reaches the pink bin. Myself knows it, and no
# effect changes it for myself: the SELECTs of PutInto (who reaches the container, who does
# not) are decided in the translator, but the human's ThrowObject still reads it, so an
# information action about the bin comes before the throw, as the procedural planner has it.
def clean_table_bin_unknown() -> str:
    from pathlib import Path
    text = (Path(__file__).resolve().parents[2] / "scenarios" / "clean_table_6_1.hatp").read_text()
    line = "  BLACK_TAPE(HERAKLES_HUMAN).isIn = unknown;\n"
    assert line in text
    return text.replace(line, line + "  PINK_TRASHBIN(HERAKLES_HUMAN).isReachableBy = unknown;\n")


def test_with_belief_management_what_myself_knows_prunes_but_is_still_communicated(monkeypatch):
    from translator.asp.translate import static as static_mod
    text = clean_table_bin_unknown()
    domain = parse_hatp(text, "ct.hatp")
    pruned = domain_facts(domain, PlanOptions())
    asp, proc = asp_solve(domain, PlanOptions()), procedural_solve(domain, PlanOptions())
    monkeypatch.setattr(static_mod, "static_state", lambda *a: None)
    whole = domain_facts(domain, PlanOptions())
    asp_whole = asp_solve(domain, PlanOptions())
    assert asp.report == asp_whole.report == proc.report == "OK"
    assert asp.optimal and asp_whole.optimal and proc.optimal

    def count(facts, pred):
        return len(re.findall(rf"^{pred}\(", facts, re.M))
    # both agents reach the pink bin: per tape, alternative 0 keeps both, alternative 1 (an
    # agent who does not reach it) none; the whole program has its candidates and their Bs
    assert count(pruned, "bsel") == 2 * 2
    assert count(whole, "bsel") > count(pruned, "bsel")
    told = [(p.name, tuple(str(x) for x in p.parameters[2:])) for p in asp.primitives if p.communication]
    assert ("GiveInformationAbout", ("PINK_TRASHBIN", "None")) in told      # every attribute
    assert asp.objective == asp_whole.objective == proc.objective


def test_reads_everyone_agrees_on_add_no_communication_ticks(monkeypatch):
    # 6.1's reachability and visibility are set for every agent at once and no effect
    # changes them: reading them never makes a communication action, so the bound on the
    # ticks (horizon, windows) does not count them. Without belief management no
    # communication action exists at all. The plans stay those of the procedural planner.
    from pathlib import Path
    from translator.asp.translate import reify
    from translator.asp.translate.divergence import Divergence
    root = Path(__file__).resolve().parents[2] / "scenarios"
    bm = parse_hatp((root / "clean_table_6_1.hatp").read_text(), "6_1.hatp")
    plain = parse_hatp((root / "wasted_time.hatp").read_text(), "wasted_time.hatp")
    tight = {name: reify(d, PlanOptions()).horizon for name, d in (("bm", bm), ("plain", plain))}
    results = {name: asp_solve(d, PlanOptions()) for name, d in (("bm", bm), ("plain", plain))}
    monkeypatch.setattr(Divergence, "divergence", lambda self: None)
    loose_bm = reify(bm, PlanOptions()).horizon
    assert tight["bm"] < loose_bm
    for name, d in (("bm", bm), ("plain", plain)):
        proc = procedural_solve(d, PlanOptions())
        assert (results[name].report, results[name].optimal) == ("OK", True)
        assert results[name].objective == proc.objective
