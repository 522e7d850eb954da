"""Differential property tests: the ASP planner and the procedural planner, which implement
docs/semantics.md independently, agree on random scenarios, and the validator (a third
implementation) accepts both plans.

For every random scenario of tests/strategies.py and small bounds (max_steps 6..10,
max_depth 6):
  * both planners give the same report (OK / QUESTION / NO_PLAN), and both claim optimality
    (no time limit: the optimum within the bound is proven; for NO_PLAN: that no plan and no
    question exists within the bound);
  * for OK and QUESTION, the same optimal objective vector (plans may differ on ties);
  * the validator accepts both results (an OK plan is replayed step by step and its objective
    recomputed; a QUESTION is checked against the initial beliefs; a NO_PLAN is checked, as a
    claim of optimality, by the validator's branch search: no branch ends in a plan or a
    question);
  * with random social rules of all five kinds (domains_with_rules), the same objective vector,
    which the validator recomputes (cost, every penalty, schedule, links).

Examples per test: the hypothesis profile's count (tests/conftest.py: "default" in CI, "long"
with HYPOTHESIS_PROFILE=long for 2000). A failure prints the shrunk scenario as HATP text
(runnable with `python cli.py compare FILE --max-steps N --max-depth 6`) and both results.
"""

from __future__ import annotations

import dataclasses
import os
import pickle
import sys
import tempfile
import time
import warnings
from fractions import Fraction
from typing import Callable, Optional

import pytest
from hypothesis import HealthCheck, given, reject, settings

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from strategies import domains, domains_with_rules, plan_options, to_hatp  # noqa: E402

import translator.asp.solve as asp_solve  # noqa: E402
import translator.procedural as procedural  # noqa: E402
import translator.validator.validate as validate_mod  # noqa: E402

# 200 examples in CI, the long profile's 2000 with HYPOTHESIS_PROFILE=long.
_SETTINGS = settings(max_examples=max(200, settings.default.max_examples), deadline=None,
                     suppress_health_check=list(HealthCheck))


def objective(result) -> list[tuple[int, Fraction]]:
    """The objective vector, exact, as [(priority, value)] highest priority first."""
    return [(int(p), Fraction(v)) for p, v in result.objective]


def show(result) -> str:
    lines = [f"  {result.planner}: {result.report}, objective "
             f"{[[p, str(v)] for p, v in objective(result)]}, cost {result.cost}, "
             f"penalties { {k: str(v) for k, v in result.penalties.items()} }"]
    for p in result.primitives:
        comm = f" [{p.communication}]" if p.communication else ""
        args = ", ".join("NULL" if v is None else str(v) for v in p.parameters)
        lines.append(f"    {p.step}: {p.name}({args}){comm} cost {p.cost}")
    if result.question is not None:
        q = result.question
        lines.append(f"    question to {q.agent} about {q.entity}.{q.attribute}")
    return "\n".join(lines)


def explain(domain, options, *results, problems=()) -> str:
    return ("\n--- scenario (HATP) ---\n" + to_hatp(domain)
            + f"--- options: max_steps={options.max_steps} max_depth={options.max_depth}\n"
            + "\n".join(show(r) for r in results)
            + ("\n--- validator:\n  " + "\n  ".join(problems) if problems else ""))


# The long profile draws random scenarios, and a rare one keeps the ASP planner for hours
# (tests/known/asp_no_plan_slow.hatp: 19 s of grounding, then a solve that had not ended
# after 1,100 s, and the whole run waited on it). There the ASP planner gets a time limit
# (HATP_LONG_ASP_LIMIT seconds, default 120); a scenario it does not finish within it is
# saved as slow_*.pickle beside the disagreements, named in a warning, and left out
# (hypothesis.reject), so that the run ends. The default profile has no limit: its 200
# derandomized examples all finish, and each must be proven.
def _asp_limit() -> Optional[float]:
    if os.environ.get("HYPOTHESIS_PROFILE") != "long":
        return None
    return float(os.environ.get("HATP_LONG_ASP_LIMIT", "120"))


def both(domain, options):
    proc = procedural.solve(domain, options)
    limit = _asp_limit()
    if limit is None:
        return proc, asp_solve.solve(domain, options)
    start = time.perf_counter()
    asp = asp_solve.solve(domain, dataclasses.replace(options, time_limit=limit))
    if not asp.optimal and time.perf_counter() - start >= limit:
        path = _save(domain, options, prefix="slow")
        warnings.warn(f"the ASP planner did not finish within {limit:g} s (the procedural "
                      f"planner: {proc.report}); left out, saved as {path}")
        reject()
    return proc, asp


def disagreement(domain, options) -> Optional[str]:
    """What is wrong for this scenario (None: the planners agree and the validator accepts)."""
    proc, asp = both(domain, options)
    if asp.report != proc.report:
        return f"reports differ: procedural {proc.report}, asp {asp.report}"
    for r in (proc, asp):
        if not r.optimal:
            return f"{r.planner} does not claim optimality"
    if proc.report != "NO_PLAN" and objective(asp) != objective(proc):
        return "optimal objectives differ"
    for r in (proc, asp):
        if validate_mod.validate(domain, r, options):
            return f"the validator rejects the {r.planner} result"
    return None


_FAILURES: list[str] = []


def _failures_folder() -> str:
    """A new directory of this run's own (mkdtemp: mode 0700, a name no one else holds), so
    that no one else can plant or read the pickles kept there."""
    if not _FAILURES:
        _FAILURES.append(tempfile.mkdtemp(prefix="hatp-failures-"))
    return _FAILURES[0]


def _save(domain, options, prefix: str = "disagreement") -> str:
    """Keep a failing scenario for `python tests/properties/test_differential.py minimize FILE`."""
    folder = os.environ.get("HATP_FAILURES") or _failures_folder()
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, f"{prefix}_{abs(hash(to_hatp(domain))) % 10**10}.pickle")
    with open(path, "wb") as fh:
        pickle.dump((domain, options), fh)
    return path


def check_agreement(domain, options) -> None:
    try:
        _check_agreement(domain, options)
    except AssertionError as err:
        raise AssertionError(f"{err}\n(saved: python tests/properties/test_differential.py minimize "
                             f"{_save(domain, options)})") from None


def _check_agreement(domain, options) -> None:
    proc, asp = both(domain, options)
    assert asp.report == proc.report, "reports differ" + explain(domain, options, proc, asp)
    for r in (proc, asp):    # no time limit, not --first: the optimum is proven within the bound
        assert r.optimal, f"{r.planner} does not claim optimality" + explain(domain, options, r)
    if proc.report != "NO_PLAN":
        assert objective(asp) == objective(proc), \
            "optimal objectives differ" + explain(domain, options, proc, asp)
    else:
        assert not asp.primitives and not proc.primitives, explain(domain, options, proc, asp)
    if proc.report == "QUESTION":
        for r in (proc, asp):
            assert len(r.primitives) == 1 and r.primitives[0].communication == "question", \
                explain(domain, options, r)
    for r in (proc, asp):
        # a NO_PLAN claiming optimality: the validator's branch search checks that no branch
        # ends in a plan or a question
        problems = validate_mod.validate(domain, r, options)
        assert not problems, f"the validator rejects the {r.planner} result" + \
            explain(domain, options, r, problems=problems)


@_SETTINGS
@given(domains(), plan_options())
def test_planners_agree_on_report_and_objective(domain, options):
    check_agreement(domain, options)


@_SETTINGS
@given(domains_with_rules(), plan_options())
def test_planners_agree_with_social_rules(domain, options):
    check_agreement(domain, options)


@pytest.mark.filterwarnings("ignore:Using `reject` outside a property-based test")
def test_the_long_profile_leaves_out_a_scenario_the_asp_planner_does_not_finish(
        monkeypatch, tmp_path):
    # with a limit below this scenario's ASP time (about 6 s), both() saves it and rejects it
    from hypothesis.errors import UnsatisfiedAssumption
    from translator.frontend.load import load_scenario
    from translator.options import PlanOptions
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    domain, _ = load_scenario([os.path.join(here, "known", "asp_slow_solve.hatp")],
                              costs=os.path.join(here, "strategy_costs.py"))
    options = PlanOptions(max_steps=6, max_depth=6)
    monkeypatch.setenv("HATP_FAILURES", str(tmp_path))
    monkeypatch.setenv("HATP_LONG_ASP_LIMIT", "0.5")
    monkeypatch.setenv("HYPOTHESIS_PROFILE", "default")
    assert _asp_limit() is None
    monkeypatch.setenv("HYPOTHESIS_PROFILE", "long")
    with pytest.warns(UserWarning, match="did not finish within 0.5 s"):
        with pytest.raises(UnsatisfiedAssumption):
            both(domain, options)
    (saved,) = tmp_path.glob("slow_*.pickle")
    with open(saved, "rb") as fh:
        kept, kept_options = pickle.load(fh)
    assert kept_options == options and kept.actions == domain.actions


# --------------------------------------------------------------------------- minimizing

def _removals(node, path=()):
    """Every (path, index) of an element of a tuple field somewhere in the model."""
    if dataclasses.is_dataclass(node) and not isinstance(node, type):
        for f in dataclasses.fields(node):
            if f.name in ("pos", "source", "costs_module"):
                continue
            yield from _removals(getattr(node, f.name), path + (f.name,))
    elif isinstance(node, tuple):
        for i in range(len(node)):
            yield path, i
        for i, x in enumerate(node):
            yield from _removals(x, path + (i,))


def _without(node, path, index):
    if not path:
        return node[:index] + node[index + 1:]
    head, rest = path[0], path[1:]
    if isinstance(head, int):
        return node[:head] + (_without(node[head], rest, index),) + node[head + 1:]
    return dataclasses.replace(node, **{head: _without(getattr(node, head), rest, index)})


def minimize(domain, options, fails: Callable[[object, object], bool], echo=print):
    """Greedy one-element-removal minimization of a failing scenario (checks.py must accept
    every candidate). Returns the smallest (domain, options) found that still fails."""
    from translator.frontend.checks import check_domain
    changed = True
    while changed:
        changed = False
        for path, index in list(_removals(domain)):
            try:
                candidate = _without(domain, path, index)
                check_domain(candidate)
            except Exception:
                continue
            try:
                still = fails(candidate, options)
            except Exception:
                still = False
            if still:
                domain, changed = candidate, True
                echo(f"  removed {'.'.join(map(str, path))}[{index}]")
                break
    while options.max_steps > 1 and fails(domain, dataclasses.replace(options, max_steps=options.max_steps - 1)):
        options = dataclasses.replace(options, max_steps=options.max_steps - 1)
    return domain, options


def _intern(x):
    """Unpickled models: `unknown` and `known` back to the module's singletons."""
    from translator import model
    if isinstance(x, model._Special):
        return model.UNKNOWN if x.name == "unknown" else model.KNOWN
    if isinstance(x, tuple):
        return tuple(_intern(y) for y in x)
    if isinstance(x, frozenset):
        return frozenset(_intern(y) for y in x)
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return dataclasses.replace(x, **{f.name: _intern(getattr(x, f.name))
                                         for f in dataclasses.fields(x) if f.init})
    return x


if __name__ == "__main__":
    # python tests/properties/test_differential.py minimize FILE.pickle
    if len(sys.argv) != 3 or sys.argv[1] != "minimize":
        sys.exit("usage: python tests/properties/test_differential.py minimize FILE.pickle")
    with open(sys.argv[2], "rb") as fh:
        d, o = pickle.load(fh)
    d = _intern(d)
    first = disagreement(d, o)
    print("failure:", first)
    d, o = minimize(d, o, lambda x, y: disagreement(x, y) == first)
    proc, asp = both(d, o)
    print(explain(d, o, proc, asp, problems=[p for r in (proc, asp)
                                            for p in validate_mod.validate(d, r, o)]))
