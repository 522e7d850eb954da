"""Benchmark: the IPC 2020 total-order HTN domains, through the HDDL front end.

Runs the first N instances of each domain with each planner and mode, one subprocess per run
(`python cli.py solve DOMAIN PROBLEM --format json ...`), so that a hang or a memory blow-up is
contained: a per-instance time limit (wall clock, for all the horizons tried together), an
address-space limit, wall time and the child's peak memory (ru_maxrss from wait4) measured.
Every plan is replayed by translator/validator/validate.py. Prints coverage and times per domain as a
table; `--csv FILE` writes one row per run.

Horizon (`--max-steps`): with `--max-steps auto` (the default) the bound starts at a lower
bound computed from the problem (the fewest actions each root task can decompose into, from
the methods, ignoring preconditions; for the ASP planner's first-plan runs at least the command
line's default, 64, since that planner deepens its own horizon within the bound) and doubles
until a plan is found, the instance's time is used up, or `--max-horizon` is passed. `--slice half` gives an attempt below `--max-horizon`
half the time left (if it runs out, the next bound is tried): good for the procedural planner,
for which failing to exhaust a too-small bound is the usual loss; `--slice all` gives every
attempt all the time left: good for the ASP planner, whose grounding grows with the bound. With `--mode both`, the optimal run of an instance is
one run with the bound set to the length of the plan the first-plan run found (with unit costs
the optimum is no longer) and the depth bound of that run (`--max-depth`, S17), so it is the
optimum among plans within that depth; it is skipped when the first-plan
run found none (it cannot do better in the same time). With `--mode optimal` alone the bound
deepens as above: the optimal plan at the first bound that has a plan is optimal overall.

The benchmark folder (DATA, the first argument) is the `total-order` folder of the IPC 2020
domain repository, one folder per domain with its `domain.hddl` and problems. Without it the
script reads tests/data/ipc2020-total-order, which holds only the problems the tests use (the
first two of each domain and a few more); a domain it lacks, or fewer problems than
`--instances` asks for, is an error that says to pass the folder, so that a run never reports
fewer instances than were asked for without saying so.

  python bench/ipc.py path/to/ipc2020-domains/total-order --instances 5 --limit 30 --mode both --csv ipc.csv
  python bench/ipc.py --domains Transport --instances 2 --limit 30
"""

from __future__ import annotations

import argparse
import csv
import glob
import json
import os
import resource
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from typing import Optional

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "bench"))
import results  # noqa: E402

HEADING = "IPC 2020 total-order domains through the HDDL front end: bench/ipc.py"

VENDORED = os.path.join(ROOT, "tests", "data", "ipc2020-total-order")
DOMAINS = ["Transport", "Blocksworld-GTOHP", "Childsnack", "Satellite-GTOHP", "Rover-GTOHP",
           "Depots", "Barman-BDI", "Robot", "Towers"]
# The goal to compare against (Aries, this machine, 30 s, first five instances).
ARIES = {"Transport": 5, "Childsnack": 5, "Rover-GTOHP": 4, "Satellite-GTOHP": 3,
         "Blocksworld-GTOHP": 2, "Depots": 2}


@dataclass
class Run:
    domain: str
    problem: str
    planner: str
    mode: str
    status: str = "error"           # solved | late (a plan after the limit) | no_plan | timeout | memory | error | invalid
    optimal: bool = False
    wall_s: float = 0.0
    peak_mb: float = 0.0
    steps: Optional[int] = None
    cost: Optional[float] = None
    horizon: Optional[int] = None
    horizons: list[int] = field(default_factory=list)
    ground_s: Optional[float] = None
    solve_s: Optional[float] = None
    message: str = ""


def problems(domain: str, data: str) -> list[str]:
    return sorted(p for p in glob.glob(os.path.join(data, domain, "*.hddl"))
                  if os.path.basename(p) != "domain.hddl")


def check_data(data: str, domains: list[str], instances: int) -> str:
    """What the benchmark folder lacks for the run asked for ('' when nothing): a domain
    folder without domain.hddl, or fewer problems than `instances`."""
    for dom in domains:
        if not os.path.isfile(os.path.join(data, dom, "domain.hddl")):
            return f"no {dom}/domain.hddl under {data}"
        found = len(problems(dom, data))
        if found < instances:
            return f"{os.path.join(data, dom)} has {found} problem(s), --instances asks for {instances}"
    return ""


# --------------------------------------------------------------------------- horizon

def lower_bound(domain_file: str, problem_file: str) -> int:
    """The fewest actions the root tasks can decompose into (methods only, no preconditions)."""
    from translator.frontend.hddl import parse_hddl
    with open(domain_file) as f:
        dt = f.read()
    with open(problem_file) as f:
        pt = f.read()
    d = parse_hddl(dt, domain_file, pt, problem_file)
    INF = 10 ** 9
    best = {a.name: 1 for a in d.actions}
    for m in d.methods:
        best[m.name] = INF
    changed = True
    while changed:
        changed = False
        for m in d.methods:
            for alt in m.alternatives:
                v = sum(best.get(s.task, INF) for s in alt.subtasks)
                if v < best[m.name]:
                    best[m.name] = v
                    changed = True
    lb = sum(best.get(s.task, INF) for s in d.problem.tasks)
    return lb if lb < INF else 1


# --------------------------------------------------------------------------- one subprocess

def run_cli(args: list[str], timeout: float, memory_mb: int) -> tuple[int, str, str, float, float, bool]:
    """(exit code, stdout, stderr, wall seconds, peak MB, killed by the timeout)."""
    def limits() -> None:
        os.setsid()
        if memory_mb > 0:
            b = memory_mb * 1024 * 1024
            resource.setrlimit(resource.RLIMIT_AS, (b, b))

    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        start = time.perf_counter()
        p = subprocess.Popen([sys.executable, os.path.join(ROOT, "cli.py")] + args, cwd=ROOT,
                             stdout=out, stderr=err, preexec_fn=limits)
        killed = threading.Event()

        def kill() -> None:
            killed.set()
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass

        timer = threading.Timer(timeout, kill)
        timer.start()
        try:
            _, status, usage = os.wait4(p.pid, 0)
        finally:
            timer.cancel()
        p.returncode = os.waitstatus_to_exitcode(status)
        wall = time.perf_counter() - start
        out.seek(0)
        err.seek(0)
        return (p.returncode, out.read().decode(errors="replace"), err.read().decode(errors="replace"),
                wall, usage.ru_maxrss / 1024.0, killed.is_set())


# --------------------------------------------------------------------------- one instance

ASP_FIRST_STEPS = 64     # cli.py's default --max-steps


def run_instance(domain: str, problem: str, data: str, planner: str, mode: str, limit: float,
                 max_steps: str, max_horizon: int, memory_mb: int, validate: bool,
                 max_depth: Optional[int] = None, slice_: str = "half") -> Run:
    dfile = os.path.join(data, domain, "domain.hddl")
    r = Run(domain, os.path.basename(problem), planner, mode)
    if max_steps == "auto":
        try:
            h = max(2, lower_bound(dfile, problem))
        except Exception as e:  # a front-end error is reported as the run's error
            r.message = str(e)[:200]
            return r
        if planner == "asp" and mode == "first":
            # the ASP planner deepens its own horizon (ticks) within a bound, and a bound too
            # small to hold a plan costs a whole grounding and its refutation: start at the
            # command line's default bound unless the lower bound is larger
            h = max(h, ASP_FIRST_STEPS)
        fixed = False
    else:
        h = int(max_steps)
        fixed = True
    deadline = time.perf_counter() + limit
    while True:
        remaining = deadline - time.perf_counter()
        if remaining <= 0.5:
            r.status = "timeout"
            break
        r.horizons.append(h)
        last = fixed or h >= max_horizon
        # an attempt below the largest bound gets half of the time left, so that failing to
        # exhaust a too-small bound does not use up the instance's time
        if last or slice_ == "all":
            budget = remaining
        else:
            budget = max(remaining / 2, min(remaining, 5.0))
        args = ["solve", dfile, problem, "--format", "json", "--planner", planner,
                "--max-steps", str(h), "--time-limit", f"{max(budget - 1.0, 0.5):.1f}"]
        if mode == "first":
            args.append("--first")
        if max_depth is not None:
            args += ["--max-depth", str(max_depth)]
        code, out, err, wall, peak, killed = run_cli(args, budget + 3.0, memory_mb)
        r.wall_s += wall
        r.peak_mb = max(r.peak_mb, peak)
        if killed:
            r.status = "timeout"
            if last or budget >= remaining:
                break
            h = min(2 * h, max_horizon)
            continue
        try:
            obj = json.loads(out) if out.strip() else None
        except json.JSONDecodeError:
            obj = None
        if obj is None:
            r.status = "memory" if ("MemoryError" in err or "std::bad_alloc" in err or code < 0) else "error"
            r.message = (err.strip().splitlines() or [""])[-1][:200]
            break
        stats = obj.get("stats", {})
        r.ground_s = (r.ground_s or 0) + float(stats.get("ground_s", 0) or 0)
        r.solve_s = (r.solve_s or 0) + float(stats.get("solve_s", 0) or 0)
        if obj.get("report") == "OK":
            # a plan found after the instance's limit (the last grounding and the process's
            # start-up are not within the CLI's --time-limit) does not count
            r.status = "solved" if r.wall_s <= limit else "late"
            r.optimal = bool(obj.get("optimal"))
            r.horizon = h
            r.steps = sum(1 for t in obj.get("tasks", []) if t.get("primitive"))
            r.cost = obj.get("cost")
            if validate:
                problems_found = validate_plan(dfile, problem, obj, h, max_depth)
                if problems_found:
                    r.status = "invalid"
                    r.message = problems_found[0][:200]
            break
        # NO_PLAN: a proof that the bound has no plan, or the planner's time limit ran out
        # (optimal false; in first-plan mode the ASP planner reports optimal false for a
        # proof too, so the time it took tells the two apart)
        if not obj.get("optimal", True) and wall >= budget - 2.0:
            r.status = "timeout"
            if last or budget >= remaining:
                break
            h = min(2 * h, max_horizon)
            continue
        if fixed or h >= max_horizon:
            r.status = "no_plan"
            break
        h = min(2 * h, max_horizon)
    return r


def validate_plan(dfile: str, pfile: str, obj: dict, h: int, depth: Optional[int]) -> list[str]:
    from translator.frontend.load import load_scenario
    from translator.options import PlanOptions
    from translator.validator.plan_json import result_from_json
    from translator.validator.validate import validate
    d, _ = load_scenario((dfile, pfile))
    result = result_from_json(d, obj)
    return validate(d, result, PlanOptions(max_steps=h, max_depth=depth,
                                           first=obj.get("optimal") is False))


# --------------------------------------------------------------------------- report

def table(runs: list[Run], instances: int) -> str:
    keys = []
    for r in runs:
        k = (r.planner, r.mode)
        if k not in keys:
            keys.append(k)
    lines = []
    for planner, mode in keys:
        lines.append(f"\nplanner {planner}, mode {mode}")
        lines.append("| domain | solved | optimal proven | valid | mean time (s) of solved | max peak MB | horizons | Aries |")
        lines.append("| --- | ---: | ---: | ---: | ---: | ---: | --- | ---: |")
        tot = [0, 0, 0, 0]
        doms = []
        for r in runs:
            if r.domain not in doms:
                doms.append(r.domain)
        for dom in doms:
            rs = [r for r in runs if r.domain == dom and r.planner == planner and r.mode == mode]
            if not rs:
                continue
            solved = [r for r in rs if r.status == "solved"]
            invalid = [r for r in rs if r.status == "invalid"]
            found = solved + invalid
            proven = [r for r in solved if r.optimal]
            t = sum(r.wall_s for r in solved) / len(solved) if solved else float("nan")
            hz = " ".join(f"{r.problem.split('.')[0]}:{r.status}@{r.horizons[-1] if r.horizons else '-'}"
                          for r in rs)
            lines.append(f"| {dom} | {len(found)}/{len(rs)} | {len(proven)} | {len(solved)}/{len(found)} | "
                         f"{t:.1f} | {max(r.peak_mb for r in rs):.0f} | {hz} | {ARIES.get(dom, '-')} |")
            tot[0] += len(found)
            tot[1] += len(rs)
            tot[2] += len(proven)
            tot[3] += len(solved)
        lines.append(f"| total | {tot[0]}/{tot[1]} | {tot[2]} | {tot[3]}/{tot[0]} | | | | |")
    return "\n".join(lines)


def main(argv: Optional[list[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--domains", default=",".join(DOMAINS), help="comma-separated domain directories")
    ap.add_argument("--instances", type=int, default=5, help="the first N problems of each domain")
    ap.add_argument("--limit", type=float, default=60.0, help="seconds per instance (all horizons)")
    ap.add_argument("--mode", choices=["first", "optimal", "both"], default="both")
    ap.add_argument("--planner", choices=["asp", "procedural", "both"], default="asp")
    ap.add_argument("--max-steps", default="auto", help="a fixed bound, or auto (deepening)")
    ap.add_argument("--max-depth", type=int, default=None,
                    help="decomposition depth bound (S17; default: the planners' default, --max-steps)")
    ap.add_argument("--max-horizon", type=int, default=512, help="largest bound tried by auto")
    ap.add_argument("--slice", choices=["auto", "half", "all"], default="auto",
                    help="time of an attempt below the largest bound: half of what is left, or "
                         "all of it (auto: all for asp, whose grounding grows with the bound; "
                         "half for procedural)")
    ap.add_argument("--memory-mb", type=int, default=4096, help="address-space limit of a run (0: none)")
    ap.add_argument("--no-validate", action="store_true")
    ap.add_argument("data", nargs="?", default=None, metavar="DATA",
                    help="the IPC 2020 total-order folder (DOMAIN/domain.hddl, problems); "
                         "default: the few problems vendored in tests/data")
    ap.add_argument("--csv", help="write one row per run to this file")
    ap.add_argument("--write", action="store_true", help="write the tables into bench/RESULTS.md")
    a = ap.parse_args(argv)
    machine = results.machine()
    domains = [d.strip() for d in a.domains.split(",") if d.strip()]
    data = a.data if a.data is not None else VENDORED
    missing = check_data(data, domains, a.instances)
    if missing:
        hint = ("pass the IPC 2020 total-order folder as DATA" if a.data is None
                else "DATA must be the IPC 2020 total-order folder")
        ap.error(f"{missing}; {hint}")
    planners = ["asp", "procedural"] if a.planner == "both" else [a.planner]
    modes = ["first", "optimal"] if a.mode == "both" else [a.mode]
    runs: list[Run] = []
    first_runs: dict[tuple[str, str], Run] = {}
    for dom in domains:
        probs = problems(dom, data)[: a.instances]
        for planner in planners:
            for mode in modes:
                for p in probs:
                    steps = a.max_steps
                    depth = a.max_depth
                    prev = first_runs.get((planner, p))
                    if mode == "optimal" and prev is not None and a.max_steps == "auto":
                        if prev.status not in ("solved", "late"):
                            r = Run(dom, os.path.basename(p), planner, mode, status="skipped",
                                    message="first mode found no plan")
                            runs.append(r)
                            print(f"{dom:18s} {r.problem:18s} {planner:10s} {mode:7s} skipped",
                                  file=sys.stderr, flush=True)
                            continue
                        steps = str(prev.steps if prev.steps else 1)
                        depth = a.max_depth if a.max_depth is not None else prev.horizon
                    r = run_instance(dom, p, data, planner, mode, a.limit, steps,
                                     a.max_horizon, a.memory_mb, not a.no_validate, depth,
                                     a.slice if a.slice != "auto" else
                                     ("all" if planner == "asp" else "half"))
                    if mode == "first":
                        first_runs[(planner, p)] = r
                    runs.append(r)
                    print(f"{dom:18s} {r.problem:18s} {planner:10s} {mode:7s} {r.status:8s} "
                          f"opt={int(r.optimal)} {r.wall_s:6.1f}s {r.peak_mb:7.0f}MB steps={r.steps} "
                          f"h={r.horizons} {r.message}", file=sys.stderr, flush=True)
    print(table(runs, a.instances))
    if a.write:
        where = ("the problems vendored in tests/data/ipc2020-total-order" if a.data is None
                 else "the IPC 2020 total-order folder given as DATA")
        note = (f"The first {a.instances} problems of each domain, from {where}; one process per "
                f"run, {a.limit:g} s per instance for all the horizons tried, every plan replayed "
                "by the validator. The Aries column is the number of the first five instances "
                "Aries solves in 30 s on this machine, the goal to compare against.")
        results.write_section(HEADING, [note] + table(runs, a.instances).split("\n"), machine)
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["domain", "problem", "planner", "mode", "status", "optimal", "wall_s",
                        "peak_mb", "steps", "cost", "horizon", "horizons", "ground_s", "solve_s", "message"])
            for r in runs:
                w.writerow([r.domain, r.problem, r.planner, r.mode, r.status, int(r.optimal),
                            f"{r.wall_s:.2f}", f"{r.peak_mb:.0f}", r.steps, r.cost, r.horizon,
                            " ".join(map(str, r.horizons)), r.ground_s, r.solve_s, r.message])
    return 0


if __name__ == "__main__":
    sys.exit(main())
