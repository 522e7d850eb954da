"""The random scenarios of tests/strategies.py are well-formed, round-trip through the HATP
parser, and are not trivial: the distribution of what they contain and of what the reference
planner makes of them is measured and held to minimum shares.

`python tests/properties/test_strategies.py [N]` prints the measured distribution of N examples.
"""

from __future__ import annotations

import collections
import os
import sys
import time
from dataclasses import replace

from hypothesis import HealthCheck, given, settings

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from strategies import (belief_configurations, domains, domains_with_rules, plan_options,  # noqa: E402
                        static_features, to_hatp)
from translator.frontend.checks import check_domain  # noqa: E402
from translator.frontend.parser import parse_hatp  # noqa: E402

_FAST = settings(max_examples=max(20, settings.default.max_examples), database=None,
                 deadline=None, suppress_health_check=list(HealthCheck))


@_FAST
@given(domains_with_rules())
def test_generated_domains_pass_the_static_checks(domain):
    check_domain(domain)          # raises HatpError on anything ill-formed


@_FAST
@given(domains_with_rules())
def test_generated_domains_round_trip_through_the_hatp_parser(domain):
    """The printed text parses back to the same model (a problem goal has no HATP syntax)."""
    text = to_hatp(domain)
    parsed = parse_hatp(text, "generated.hatp")
    expected = replace(domain, source=parsed.source, costs_module=parsed.costs_module,
                       problem=replace(domain.problem, goal=None))
    assert parsed == expected, text


@settings(max_examples=max(10, settings.default.max_examples // 5), database=None,
          deadline=None, suppress_health_check=list(HealthCheck))
@given(belief_configurations())
def test_clean_table_configurations_pass_the_static_checks(config):
    check_domain(parse_hatp(config.hatp(), "clean_table.hatp"))


# --------------------------------------------------------------------------- distribution

def measure(n: int, with_planner: bool = True) -> tuple[collections.Counter, int, list[float]]:
    """Counts of static features and planning outcomes over n derandomized examples."""
    counts: collections.Counter = collections.Counter()
    times: list[float] = []
    seen = [0]
    solve = None
    if with_planner:
        from translator.procedural import solve

    @settings(max_examples=n, database=None, deadline=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(domains(), plan_options())
    def collect(domain, options):
        seen[0] += 1
        for k, v in static_features(domain).items():
            counts["has " + k] += bool(v)
        if solve is None:
            return
        started = time.perf_counter()
        result = solve(domain, options)
        times.append(time.perf_counter() - started)
        counts[result.report] += 1
        if result.report != "OK":
            return
        counts["OK, >= 3 actions"] += len(result.primitives) >= 3
        counts["OK, empty plan"] += not result.primitives
        kinds = {p.communication for p in result.primitives if p.communication}
        counts["OK, with communication"] += bool(kinds)
        for k in kinds:
            counts[f"OK, with {k}"] += 1
        by_id = {c.id: c for c in result.compounds}
        counts["OK, recursion in the tree"] += any(
            by_id.get(ch) is not None and by_id[ch].name == c.name
            for c in result.compounds for ch in c.children)
        counts["OK, a SELECT binding used"] += any(
            c.method is not None and domain.method(c.name).alternatives[c.method].bindings
            for c in result.compounds)
        agents = {a for p in result.primitives for a in p.agents}
        counts["OK, several agents act"] += len(agents) >= 2

    collect()
    return counts, seen[0], times


def measure_in_a_fresh_process(n: int):
    """measure(n) in a new interpreter. In the full suite the derandomized examples drawn
    here came out different (fewer SELECTs and recursive methods: 57 and 64 of 200 against
    86 and 74 alone): hypothesis state left by earlier tests changes what this
    draws, so the distribution is measured where nothing ran before."""
    import json
    import subprocess
    here = os.path.dirname(os.path.abspath(__file__))       # tests/properties
    tests = os.path.dirname(here)
    root = os.path.dirname(tests)
    code = ("import json, sys; sys.path[:0] = [%r, %r, %r]; import conftest; "
            "from test_strategies import measure; c, n, t = measure(%d); "
            "print(json.dumps([dict(c), n, t]))" % (here, tests, root, n))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=root)
    counts, seen, times = json.loads(out.stdout.strip().splitlines()[-1])
    return collections.Counter(counts), seen, times


def test_the_distribution_is_not_trivial():
    """Minimum shares over 200 derandomized examples: about half of what 300 examples measure
    (`python tests/properties/test_strategies.py 300`; the numbers are in the report of this work)."""
    counts, n, times = measure_in_a_fresh_process(200)
    share = {k: v / n for k, v in counts.items()}
    minimum = {
        "OK": 0.30, "NO_PLAN": 0.15, "QUESTION": 0.005,
        "OK, >= 3 actions": 0.05, "OK, with communication": 0.02,
        "OK, recursion in the tree": 0.03, "OK, a SELECT binding used": 0.06,
        "OK, several agents act": 0.04,
        "has recursive method": 0.25, "has belief divergence": 0.25, "has myself unknown": 0.10,
        "has selectordered": 0.12, "has unordered siblings": 0.35, "has IF effect": 0.12,
        "has FORALL effect": 0.20, "has set effect": 0.25,
    }
    low = {k: round(share.get(k, 0.0), 3) for k, m in minimum.items() if share.get(k, 0.0) < m}
    assert not low, f"too rare in the generated scenarios: {low} (all: {dict(counts)})"
    assert max(times) < 2.0, f"a generated scenario took {max(times):.2f} s to plan"


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 300
    counts, seen, times = measure(n)
    times.sort()
    print(f"{seen} examples; procedural time median {times[len(times) // 2]:.4f} s, "
          f"p99 {times[int(len(times) * 0.99)]:.3f} s, max {times[-1]:.3f} s, total {sum(times):.1f} s")
    for k in sorted(counts):
        print(f"  {counts[k] / seen:6.1%}  {counts[k]:5d}  {k}")
