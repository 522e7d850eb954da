"""Properties of the validator on random scenarios (tests/strategies.py):

  * whatever the procedural planner returns validates (two independent implementations of
    docs/semantics.md agree);
  * a plan broken in a way that is always wrong is always rejected: a cost, the objective or
    the makespan changed, a communication action removed or duplicated.
"""

from __future__ import annotations

import copy

from hypothesis import assume, event, given, note
from hypothesis import strategies as st

from strategies import describe, domains_with_rules, plan_options
from translator.errors import HatpError
from translator.plan import PlanResult
import translator.procedural as procedural
from translator.validator.validate import validate
from plan_fixtures import duplicate, renumber_without


def solve(domain, options) -> PlanResult:
    try:
        return procedural.solve(domain, options)
    except HatpError:                     # a generated cost function may reject its arguments
        assume(False)


@given(domains_with_rules(), plan_options())
def test_procedural_results_validate(domain, options):
    result = solve(domain, options)
    note(describe(domain))
    assert validate(domain, result, options) == []


@given(domains_with_rules(), plan_options(), st.data())
def test_broken_plans_are_rejected(domain, options, data):
    result = solve(domain, options)
    assume(result.report == "OK" and result.primitives)
    note(describe(domain))
    kinds = ["cost", "objective", "makespan"]
    comms = [p.id for p in result.primitives if p.communication]
    if comms:
        kinds += ["drop communication", "duplicate communication"]
    kind = data.draw(st.sampled_from(kinds), label="mutation")
    bad = copy.deepcopy(result)
    if kind == "cost":
        i = data.draw(st.integers(0, len(bad.primitives) - 1), label="step")
        bad.primitives[i].cost += 1
    elif kind == "objective":
        p, v = bad.objective[-1]
        bad.objective[-1] = (p, v + 1)
    elif kind == "makespan":
        bad.makespan += 1
    elif kind == "drop communication":
        bad = renumber_without(result, data.draw(st.sampled_from(comms), label="comm"))
    else:
        bad = duplicate(result, data.draw(st.sampled_from(comms), label="comm"))
    event(kind)
    msgs = validate(domain, bad, options)
    note(msgs)
    assert msgs
    if kind == "drop communication":
        assert any("missing communication" in m for m in msgs)
    if kind == "duplicate communication":
        assert any("extra communication" in m for m in msgs)
