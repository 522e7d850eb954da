"""Where the ASP planner's grounding time goes, for one scenario ("profile: grounding
or search, which rule groups").

    python bench/ground_profile.py SCENARIO... [--horizon H] [--top N]

Prints three tables, each measured in process with the planner's own session (solve.py):
- the ground() calls up to horizon H: the ticks of each call, its time and the atoms it added;
- the fixed cost of a call: an empty `step(k)` call past the horizon (nothing to derive), and
  the statements kept by translator/asp/prune.py;
- the atoms by predicate (per-tick names folded into the written one).
- with --top N: the N statements of `step(k)` that cost most at an empty tick, each ground
  alone in a part of its own (the index each literal builds over what is ground already;
  the sum is larger than one call of all of them, which shares the call's fixed cost).
"""

from __future__ import annotations

import argparse
import dataclasses
import collections
import os
import re
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import clingo  # noqa: E402

from translator.asp import prune  # noqa: E402
from translator.asp import solve as S  # noqa: E402
from translator.errors import HatpError  # noqa: E402
from translator.frontend.load import load_scenario  # noqa: E402
from translator.options import PlanOptions  # noqa: E402


def _timed_calls(sess: S.AspSession) -> list:
    """Wrap the session's ground() to record (parts, seconds, atoms added)."""
    calls = []
    ground = sess.ctl.ground

    def timed(parts, *args, **kwargs):
        n = len(sess.ctl.symbolic_atoms)
        t = time.perf_counter()
        ground(parts, *args, **kwargs)
        calls.append(([f"{p}({','.join(str(a) for a in args_)})" for p, args_ in parts],
                      time.perf_counter() - t, len(sess.ctl.symbolic_atoms) - n))
    sess.ctl.ground = timed
    return calls


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="+", help="a .hatp file, or an HDDL domain and problem")
    ap.add_argument("--horizon", type=int, help="ground to this tick (default: the first horizon)")
    ap.add_argument("--top", type=int, default=0, help="the N costliest statements at an empty tick")
    ap.add_argument("--costs", help="the scenario's cost functions (a Python file, as cli.py's)")
    ap.add_argument("--max-steps", type=int, help="as cli.py's (default: PlanOptions')")
    ap.add_argument("--max-depth", type=int, help="as cli.py's (default: PlanOptions')")
    a = ap.parse_args(argv)
    bounds = {k: v for k, v in (("max_steps", a.max_steps), ("max_depth", a.max_depth))
              if v is not None}
    t0 = time.perf_counter()
    try:
        domain, _ = load_scenario(a.paths, costs=a.costs)
        sess = S.AspSession(domain, dataclasses.replace(PlanOptions(), **bounds))
    except HatpError as err:
        print(err, file=sys.stderr)
        return 2
    base_s = time.perf_counter() - t0
    h = a.horizon or min(sess.facts.min_ticks, sess.facts.horizon)
    calls = _timed_calls(sess)
    sess._ground_to(h)
    names = f"per-tick names from tick {sess.split_from}" if sess.split_from else "no per-tick names"
    print(f"base: {base_s:.3f} s (translation and base part), {sess.base_atoms} atoms; {names}")
    print("\n| call | seconds | atoms added |\n| --- | ---: | ---: |")
    for parts, secs, n in calls:
        name = parts[0] if len(parts) == 1 else f"{parts[0]} .. {parts[-1]}"
        print(f"| {name} | {secs:.3f} | {n} |")
    print(f"| total | {sum(c[1] for c in calls):.3f} | {len(sess.ctl.symbolic_atoms)} |")

    kept = [s for s in sess.statements if s.part != "base"]
    table = [s for s in prune.statements(S.encodings_text()) if s.part != "base"]
    t = time.perf_counter()
    sess.ctl.ground([("step", [clingo.Number(h + 100)])])
    empty = time.perf_counter() - t
    print(f"\nan empty step({h + 100}) call: {empty * 1000:.1f} ms; statements outside base "
          f"kept by prune.py: {len(kept)} of {len(table)}")

    counts: collections.Counter = collections.Counter()
    for atom in sess.ctl.symbolic_atoms:
        sym = atom.symbol
        if sym.type == clingo.SymbolType.Function:
            counts[(re.sub(r"__t\d+$", "", sym.name), len(sym.arguments))] += 1
    total = sum(counts.values())
    print("\n| predicate | atoms | share |\n| --- | ---: | ---: |")
    for (name, arity), n in counts.most_common(20):
        print(f"| {name}/{arity} | {n} | {100 * n / total:.1f} % |")

    if a.top:
        step = [s.text for s in kept if s.part == "step"]
        costs = []
        for i, text in enumerate(step):
            sess.ctl.add(f"profile_{i}", ["k"], text)
            t = time.perf_counter()
            sess.ctl.ground([(f"profile_{i}", [clingo.Number(h + 200)])])
            costs.append((time.perf_counter() - t, text))
        costs.sort(reverse=True)
        print(f"\n| ms at an empty tick, alone | statement (of {len(step)}; sum "
              f"{sum(c for c, _ in costs) * 1000:.1f} ms) |\n| ---: | --- |")
        for secs, text in costs[:a.top]:
            print(f"| {secs * 1000:.2f} | `{text[:150]}` |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
