"""Every configuration of k binary belief divergences of one clean-table scenario (issue 4).

    python bench/belief_sweep.py [--tapes 3] [--seed 7] [--planner asp|procedural|both]
                                 [--limit N]

The scenario is bench/generate.py's clean-table with 2 agents (JIDO_ROBOT = myself and
HERAKLES_HUMAN) and `--tapes` tapes; its k = 3 x tapes divergences are the (human, variable)
pairs HERAKLES_HUMAN x {isIn, isBehind, isReachableBy} of every tape (k = 9 for 3 tapes: 512
configurations). Each pair, when on, has a fixed kind, cycling over the pairs in order:
unknown (the human does not know), different (the human believes another value), known
(myself does not know, the human does; the world block holds myself's original value, so that
the question has an answer). Off: the human believes what myself believes.

The scenario is parsed once; each configuration is the parsed model with extra initial
statements (dataclasses.replace), planned in this one process. The ASP planner grounds one
program for all of them (--asp shared, the default: the initial values they disagree on are
externals, AspSession.select switches them); --asp fresh grounds each configuration anew.
Printed: the outcome of the first planning round (OK, QUESTION, NO_PLAN), the share of configurations whose result has a
communication action of each type, and the total and median planning time per configuration.
With --planner both, also the number of configurations on which the two planners disagree
(report or objective).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import random
import statistics
import sys
import time
from fractions import Fraction

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from bench.generate import HUMANS, ROBOT, TAPE_VARIABLES, _other, _Truth, clean_table  # noqa: E402
from translator.model import KNOWN, UNKNOWN, InitialValue  # noqa: E402
from translator.options import PlanOptions  # noqa: E402

# the kind of each divergence: by attribute, cycling over the tapes (one `known` in three tapes)
KIND_OF = {"isIn": ("known", "unknown", "different"),
           "isBehind": ("unknown", "different", "unknown"),
           "isReachableBy": ("different", "unknown", "different")}
HUMAN = HUMANS[0]


def pairs(truth: _Truth) -> list[tuple[str, str, str, str]]:
    """(human, tape, attribute, kind) for every divergence, in a fixed order."""
    out = []
    for i, t in enumerate(truth.tapes):
        for a in TAPE_VARIABLES:
            out.append((HUMAN, t, a, KIND_OF[a][i % 3]))
    return out


def statements(truth: _Truth, pair, rng: random.Random) -> tuple[list[InitialValue], list[InitialValue]]:
    """The initial statements (and world statements) that switch one divergence on."""
    h, t, a, kind = pair
    if kind == "unknown":
        return [InitialValue(t, a, h, "=", UNKNOWN)], []
    if kind == "known":
        v = truth.value(t, a)
        if isinstance(v, list):
            world = [InitialValue(t, a, None, "<<=", x) for x in v] or [InitialValue(t, a, None, "=", frozenset())]
        else:
            world = [InitialValue(t, a, None, "=", v)]
        return [InitialValue(t, a, ROBOT, "=", UNKNOWN), InitialValue(t, a, h, "=", KNOWN)], world
    v = _other(rng, truth, t, a)
    if isinstance(v, list):
        return ([InitialValue(t, a, h, "=", UNKNOWN)]
                + [InitialValue(t, a, h, "<<=", x) for x in v]), []
    return [InitialValue(t, a, h, "=", v)], []


def configurations(base, truth: _Truth, seed: int):
    """Yield (mask, domain) for every subset of the divergences."""
    ps = pairs(truth)
    rng = random.Random(seed)
    on = [statements(truth, p, rng) for p in ps]
    for mask in range(2 ** len(ps)):
        init, world = list(base.initial), list(base.problem.world)
        for i in range(len(ps)):
            if mask >> i & 1:
                init += on[i][0]
                world += on[i][1]
        problem = dataclasses.replace(base.problem, world=tuple(world))
        yield mask, dataclasses.replace(base, initial=tuple(init), problem=problem)


_WORKER: dict = {}


def _init_worker(job) -> None:
    """Parse the scenario once per process and prepare every configuration's statements."""
    from translator.parser import parse_hatp
    tapes, seed, options, planner, shared = job
    base = parse_hatp(clean_table(tapes, 2, seed), f"clean_table_{tapes}_2_seed{seed}.hatp")
    truth = _Truth(tapes, 2, seed)
    rng = random.Random(seed)
    on = [statements(truth, p, rng) for p in pairs(truth)]
    planners = []     # (name, mask -> PlanResult)
    if planner in ("asp", "both"):
        if shared:
            planners.append(("asp", _shared_asp(base, on, options)))
        else:
            from translator.asp.solve import solve as asp_solve
            planners.append(("asp", lambda mask: asp_solve(_configuration(base, on, mask), options)))
    if planner in ("procedural", "both"):
        from translator.procedural import solve as proc_solve
        planners.append(("procedural", lambda mask: proc_solve(_configuration(base, on, mask), options)))
    _WORKER.update(planners=planners)


def _configuration(base, on, mask):
    init, world = list(base.initial), list(base.problem.world)
    for i, (extra, answers) in enumerate(on):
        if mask >> i & 1:
            init += extra
            world += answers
    return dataclasses.replace(base, initial=tuple(init),
                               problem=dataclasses.replace(base.problem, world=tuple(world)))


def _shared_asp(base, on, options):
    """The ASP planner with one ground program for every configuration: the initial values
    the configurations disagree on are externals (AspSession's variants), set per mask. The
    program is ground lazily by the first solves (their time includes it)."""
    from translator.asp.solve import AspSession
    variants = tuple(_configuration(base, on, mask) for mask in range(2 ** len(on)))
    session = {}

    def solve(mask):
        if "s" not in session:
            session["s"] = AspSession(base, options, variants)
        session["s"].select(mask)
        return session["s"].solve()
    return solve


def _plan_mask(mask: int) -> dict:
    """Plan one configuration: {planner: (report, communication kinds, seconds, objective)}."""
    out = {}
    for name, solve in _WORKER["planners"]:
        t0 = time.perf_counter()
        r = solve(mask)
        out[name] = (r.report, sorted({p.communication for p in r.primitives if p.communication}),
                     time.perf_counter() - t0, _objective(r))
    return out


def _objective(r):
    return [(int(p), Fraction(v)) for p, v in r.objective]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tapes", type=int, default=3)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--planner", choices=("asp", "procedural", "both"), default="asp")
    ap.add_argument("--limit", type=int, default=None, help="only the first N configurations")
    ap.add_argument("--max-steps", type=int, default=None)
    ap.add_argument("--jobs", type=int, default=1, help="worker processes (default: this one)")
    ap.add_argument("--asp", choices=("shared", "fresh"), default="shared",
                    help="shared (default): one ground program for all configurations, the "
                         "differing initial values as externals; fresh: ground each one anew")
    args = ap.parse_args(argv)

    from translator.checks import check_domain
    from translator.parser import parse_hatp
    text = clean_table(args.tapes, 2, args.seed)
    base = parse_hatp(text, f"clean_table_{args.tapes}_2_seed{args.seed}.hatp")
    truth = _Truth(args.tapes, 2, args.seed)
    k = len(pairs(truth))
    options = PlanOptions(max_steps=args.max_steps or 3 * args.tapes + k + 2)
    planners = [(name, None) for name in ("asp", "procedural") if args.planner in (name, "both")]

    print(f"clean-table, {args.tapes} tapes, 2 agents, seed {args.seed}; k = {k} divergences "
          f"({2 ** k} configurations), max_steps {options.max_steps}, ASP program: {args.asp}")
    for h, t, a, kind in pairs(truth):
        print(f"  {h} / {t}.{a}: {kind}")
    stats = {name: {"reports": {"OK": 0, "QUESTION": 0, "NO_PLAN": 0},
                    "comm": {"information": 0, "contradiction": 0, "question": 0},
                    "any_comm": 0, "times": []} for name, _ in planners}
    disagree: list[int] = []
    started = time.perf_counter()
    total = 2 ** k if args.limit is None else min(args.limit, 2 ** k)
    check_domain(base)
    job = (args.tapes, args.seed, options, args.planner, args.asp == "shared")
    if args.jobs > 1:
        import multiprocessing
        with multiprocessing.Pool(args.jobs, initializer=_init_worker, initargs=(job,)) as pool:
            outcomes = pool.map(_plan_mask, range(total), chunksize=8)
    else:
        _init_worker(job)
        outcomes = [_plan_mask(mask) for mask in range(total)]
    n = len(outcomes)
    for mask, results in enumerate(outcomes):
        for name, (report, kinds, seconds, obj) in results.items():
            s = stats[name]
            s["times"].append(seconds)
            s["reports"][report] += 1
            s["any_comm"] += bool(kinds)
            for c in kinds:
                s["comm"][c] += 1
        if len(results) == 2:
            a, p = results["asp"], results["procedural"]
            if a[0] != p[0] or (a[0] != "NO_PLAN" and a[3] != p[3]):
                disagree.append(mask)
    wall = time.perf_counter() - started

    print(f"\n{n} configurations, {wall:.1f} s wall clock")
    header = f"{'':32}" + "".join(f"{name:>14}" for name, _ in planners)
    print(header)
    def row(label, fn):
        print(f"{label:32}" + "".join(f"{fn(stats[name]):>14}" for name, _ in planners))
    pct = lambda x: f"{100 * x / n:.1f}%"
    row("success (OK or QUESTION)", lambda s: pct(s["reports"]["OK"] + s["reports"]["QUESTION"]))
    for rep in ("OK", "QUESTION", "NO_PLAN"):
        row(f"  {rep}", lambda s, rep=rep: pct(s["reports"][rep]))
    row("with a communication action", lambda s: pct(s["any_comm"]))
    for c in ("information", "contradiction", "question"):
        row(f"  with {c}", lambda s, c=c: pct(s["comm"][c]))
    row("planning time, total", lambda s: f"{sum(s['times']):.1f} s")
    row("planning time, median", lambda s: f"{statistics.median(s['times']):.3f} s")
    row("planning time, max", lambda s: f"{max(s['times']):.3f} s")
    if len(planners) == 2:
        print(f"\nplanners disagree on {len(disagree)} configuration(s)"
              + (f": masks {disagree[:20]}{' ...' if len(disagree) > 20 else ''}" if disagree else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
