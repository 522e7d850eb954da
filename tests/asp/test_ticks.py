"""Per-tick predicate names (translator/asp/ticks.py): the rewriting itself, and the two
groundings agreeing (the encodings as written, and with per-tick names) on the paper's
scenarios, the regression cases, IPC problems and random domains."""

from __future__ import annotations

import dataclasses
import glob
import os
import re
import sys

from fractions import Fraction

import clingo
import pytest
from hypothesis import HealthCheck, given, settings

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from conftest import ipc_files  # noqa: E402
from strategies import domains_with_rules, plan_options  # noqa: E402
from translator.asp import solve as asp_solve  # noqa: E402
from translator.asp.translate import reify  # noqa: E402
from translator.asp.ticks import split_program  # noqa: E402
from translator.frontend.load import load_scenario  # noqa: E402
from translator.options import PlanOptions  # noqa: E402
from translator.validator.validate import validate  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

PROGRAM = """
#program base.
init(a). init(b).
h(X,1) :- init(X).
#show h/2.
#program step(k).
#external stop(k+1).
h(X,k+1) :- h(X,k), not w(k,X).
w(k,a) :- h(a,k), k > 1.
c(k,N) :- N = #count{ X : h(X,k) }.
#program horizon(h).
last(X) :- h(X,K), K = h.
"""


def test_the_tick_argument_is_dropped_from_the_name():
    sp = split_program(PROGRAM)
    assert sp.split == {("h", 2): 1, ("w", 2): 0, ("c", 2): 0}
    step5 = sp.step_text(5)
    assert "h__t6(X) :- h__t5(X); not w__t5(X)." in step5
    assert "c__t5(N)" in step5 and "w__t5(a) :- h__t5(a); k > 1." in step5
    # h is shown: its mirror is derived where h is defined (at k+1), and only there
    assert "h(X0,k+1) :- h__t6(X0)." in step5 and "h(X0,k) :-" not in step5
    # the external keeps its name
    assert "#external stop((k+1))" in step5
    # switching at tick 3: the atoms of ticks 2 (read at k-1: none here) to 3 under the
    # written names are copied to the per-tick names
    assert (sp.low, sp.high) == (0, 1)
    assert "h__t3(X0) :- h(X0,3)." in sp.bridge(3) and "h__t2" not in sp.bridge(3)


def test_a_predicate_with_a_variable_tick_somewhere_keeps_its_name():
    sp = split_program(PROGRAM + "#program step(k).\nw(K,b) :- init(b), K = k-1.\n")
    assert ("w", 2) not in sp.split and ("h", 2) in sp.split
    assert "not w(k,X)" in sp.step_text(5)
    sp = split_program(PROGRAM + "#program base.\nc(K,0) :- K = 1..3.\n")
    assert ("c", 2) not in sp.split


@pytest.mark.parametrize("first", [1, 2, 3])
def test_both_groundings_have_the_same_answer_set(first):
    """As the driver grounds: base and horizon(h) as written, the ticks before `first` as
    written, the ticks from `first` on with per-tick names (the first with the bridge)."""
    plain = clingo.Control(["-W", "none"])
    plain.add("base", [], PROGRAM)
    plain.ground([("base", [])])
    sp = split_program(PROGRAM)
    split = clingo.Control(["-W", "none"])
    split.add("base", [], PROGRAM)
    split.ground([("base", [])])
    for t in range(1, 5):
        plain.ground([("step", [clingo.Number(t)])])
        if t < first:
            split.ground([("step", [clingo.Number(t)])])
        else:
            split.add(f"step_{t}", ["k"], (sp.bridge(t) if t == first else "") + sp.step_text(t))
            split.ground([(f"step_{t}", [clingo.Number(t)])])
    plain.ground([("horizon", [clingo.Number(4)])])
    split.ground([("horizon", [clingo.Number(4)])])

    def model(ctl):
        out = []
        ctl.solve(on_model=lambda m: out.append(sorted(map(str, m.symbols(shown=True)))))
        return out
    expected = model(plain)
    assert expected and expected == model(split)
    assert "h(b,5)" in expected[0] and "h(a,3)" not in expected[0]


SCENARIOS = sorted(glob.glob(os.path.join(ROOT, "scenarios", "*.hatp"))
                   + glob.glob(os.path.join(ROOT, "tests", "cases", "*.hatp")))
SCENARIOS = [s for s in SCENARIOS if not s.endswith("fetch_deliver.hatp")]   # needs --costs
IPC_SMALL = [("Transport", "pfile01"), ("Robot", "pfile_02_001"), ("Towers", "pfile_03"),
             ("Depots", "p01"), ("Blocksworld-GTOHP", "p01")]


def _paths(case):
    if isinstance(case, tuple):
        return [str(p) for p in ipc_files(*case)]
    return [case]


def _agree(domain, options, switches=(1, 2, 3)):
    """The program as written against per-tick names from tick 1, 2, 3 (the switch from
    one grounding to the other bridges the ticks before it)."""
    a = asp_solve.solve(domain, dataclasses.replace(options, tick_names=0))
    for first in switches:
        b = asp_solve.solve(domain, dataclasses.replace(options, tick_names=first))
        assert (a.report, a.optimal) == (b.report, b.optimal), first
        assert objective(a) == objective(b), first
        assert a.cost == b.cost
        if b.report == "OK":
            assert not validate(domain, b, options), "the per-tick grounding's plan does not validate"


def objective(r):
    return [(int(p), Fraction(v)) for p, v in r.objective]


@pytest.mark.parametrize("case", SCENARIOS + IPC_SMALL,
                         ids=lambda c: c[1] if isinstance(c, tuple) else os.path.basename(c))
def test_both_groundings_agree(case):
    domain, _ = load_scenario(_paths(case))
    # beyond_horizon_cap: the bounds of its regression test (the search runs to the cap)
    options = (PlanOptions(max_steps=1, max_depth=10) if "beyond_horizon_cap" in str(case) else
               PlanOptions(max_steps=20) if isinstance(case, str) else PlanOptions())
    _agree(domain, options)


@pytest.mark.parametrize("case", SCENARIOS + IPC_SMALL,
                         ids=lambda c: c[1] if isinstance(c, tuple) else os.path.basename(c))
def test_the_facts_define_no_tick_predicate(case):
    domain, _ = load_scenario(_paths(case))
    facts = reify(domain, PlanOptions(), ())
    sp = asp_solve.split_encodings(facts)
    defined = set(re.findall(r"^([a-z_]\w*)\(", facts.text, re.M))
    assert not defined & {n for n, _ in sp.split}


@settings(max_examples=15, deadline=None, suppress_health_check=list(HealthCheck))
@given(domains_with_rules(), plan_options())
def test_both_groundings_agree_on_random_domains(domain, options):
    _agree(domain, options, switches=(1, 2))
