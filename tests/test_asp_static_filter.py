"""SELECT candidates whose filter is false on static attributes are never branches, so the ASP
translator leaves them out (translator/asp/facts.py, statically_false). This matters for HDDL,
whose method parameters become SELECTs over every object (Childsnack p01: 55,280 candidates,
20,860 of them ruled out by static predicates). Only without belief management: with myself
the agents' beliefs of a static attribute can differ, and a question can answer it."""

from __future__ import annotations

import re

import pytest

from translator.asp.facts import domain_facts
from translator.asp.solve import solve as asp_solve
from translator.options import PlanOptions
from translator.parser import parse_hatp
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


def test_statically_false_candidates_are_left_out_without_belief_management():
    # items: I2 is not light (out); boxes per light item: I1 fits B2, I3 fits B1 and B2
    assert candidates(NO_MYSELF) == 2 + 1 + 2
    # with myself, every candidate stays: 3 items, then 2 boxes each
    assert candidates(WITH_MYSELF) == 3 + 3 * 2


@pytest.mark.parametrize("agent_line", [NO_MYSELF, WITH_MYSELF], ids=["no-myself", "myself"])
def test_the_plan_is_the_one_of_the_procedural_planner(agent_line):
    domain = parse_hatp(TEXT % agent_line, "static.hatp")
    opts = PlanOptions(max_steps=4)
    asp, proc = asp_solve(domain, opts), procedural_solve(domain, opts)
    assert asp.report == proc.report == "OK"
    assert asp.objective == proc.objective
    assert asp.optimal and proc.optimal
    assert [p.name for p in asp.primitives] == ["Put", "Put"]
    put = {tuple(str(x) for x in p.parameters[1:]) for p in asp.primitives}
    assert {i for i, _ in put} == {"I1", "I3"}
