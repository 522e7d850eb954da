"""Benchmark table: the ASP planner against the procedural planner (and GTPyhop), one run.

    python bench/run.py                       # default families and sizes, 60 s per instance
    python bench/run.py --family clean-table --sizes 2,4,8,16 --agents 3 --timeout 20
    python bench/run.py --csv bench/results.csv

For each instance (written as a seeded .hatp file under bench/instances/, so anyone can rerun
it) every planner runs in its own process (`cli.py solve --format json`), so that a timeout or
a memory blow-up is contained and the peak memory is that process's own (wait4's ru_maxrss).
The table gives the ASP planner's grounding and solving time, ground atoms and rules, peak
memory and whether optimality was proven; the procedural planner's time; their ratio measured
in this same run; per family, the largest size each planner solves to proven optimality within
10 s and the growth exponent of the ground program with N (least-squares fit of
log(atoms + rules) against log N).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field, asdict
from pathlib import Path
from typing import Optional

ROOT = Path(__file__).resolve().parent.parent
INSTANCES = ROOT / "bench" / "instances"
PROVEN_WITHIN_S = 10.0


@dataclass
class Run:
    """One planner on one instance."""
    planner: str
    wall_s: Optional[float] = None        # None: timed out or crashed
    report: str = ""
    optimal: bool = False
    objective: list = field(default_factory=list)
    ground_s: Optional[float] = None
    solve_s: Optional[float] = None
    atoms: Optional[int] = None
    rules: Optional[int] = None
    peak_mib: Optional[float] = None
    error: str = ""


def run_planner(path: Path, planner: str, timeout: float, extra: list[str]) -> Run:
    """`cli.py solve` in a child process; wall time, peak memory and the JSON stats."""
    cmd = [sys.executable, str(ROOT / "cli.py"), "solve", str(path), "--format", "json",
           "--planner", planner, *extra]
    started = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    out, err, status, peak = _wait(proc, timeout)
    wall = time.perf_counter() - started
    if status is None:
        return Run(planner, error=f"timeout {timeout:g} s", peak_mib=peak)
    run = Run(planner, wall_s=wall, peak_mib=peak)
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 1):
        run.error = (err.decode(errors="replace").strip().splitlines() or ["crashed"])[-1][:80]
        return run
    data = json.loads(out)
    stats = data.get("stats", {})
    run.report, run.optimal, run.objective = data["report"], data["optimal"], data["objective"]
    run.ground_s, run.solve_s = stats.get("ground_s"), stats.get("solve_s")
    run.atoms, run.rules = stats.get("atoms"), stats.get("rules")
    return run


def _wait(proc: subprocess.Popen, timeout: float):
    """Drain the pipes in threads and reap the child with wait4, which gives its own peak
    resident memory (ru_maxrss, KiB on Linux); kill it at the timeout (status None)."""
    chunks: dict[str, bytes] = {}
    readers = [threading.Thread(target=lambda n=n, f=f: chunks.__setitem__(n, f.read()))
               for n, f in (("out", proc.stdout), ("err", proc.stderr))]
    for r in readers:
        r.start()
    deadline = time.monotonic() + timeout
    status = None
    while True:
        pid, st, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            status = st
            break
        if time.monotonic() > deadline:
            proc.kill()
            _, _, usage = os.wait4(proc.pid, 0)
            break
        time.sleep(0.01)
    proc.returncode = 0  # reaped here: keep subprocess from waiting on it again
    for r in readers:
        r.join()
    return chunks.get("out", b""), chunks.get("err", b""), status, usage.ru_maxrss / 1024


def generate(family: str, size: int, agents: int, seed: int) -> Path:
    """The seeded instance file (made by bench/generate.py, reused when already there)."""
    INSTANCES.mkdir(parents=True, exist_ok=True)
    if family == "clean-table":
        path = INSTANCES / f"clean_table_n{size}_a{agents}_s{seed}.hatp"
        args = ["clean-table", "--tapes", str(size), "--agents", str(agents)]
    else:
        path = INSTANCES / f"fetch_deliver_l{size}_o{max(1, size // 2)}_s{seed}.hatp"
        args = ["fetch-deliver", "--locations", str(size), "--objects", str(max(1, size // 2))]
    if not path.exists():
        subprocess.run([sys.executable, str(ROOT / "bench" / "generate.py"), *args,
                        "--seed", str(seed), "-o", str(path)], check=True, cwd=ROOT)
    return path


def growth_exponent(sizes: list[int], program: list[Optional[int]]) -> Optional[float]:
    """Slope of log(program size) against log N over the instances that grounded."""
    points = [(math.log(n), math.log(p)) for n, p in zip(sizes, program) if p and n > 1]
    if len(points) < 2:
        return None
    mx = statistics.fmean(x for x, _ in points)
    my = statistics.fmean(y for _, y in points)
    sxx = sum((x - mx) ** 2 for x, _ in points)
    return sum((x - mx) * (y - my) for x, y in points) / sxx if sxx else None


def _fmt(x, spec=".2f") -> str:
    return "-" if x is None else format(x, spec)


def main(argv: Optional[list[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--family", choices=["clean-table", "fetch-deliver", "all"], default="all")
    ap.add_argument("--sizes", default="2,4,6,8,10,12,16,20",
                    help="N: tapes (clean-table) or locations (fetch-deliver)")
    ap.add_argument("--agents", default="2,3", help="agents for clean-table")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per planner and instance")
    ap.add_argument("--planners", default="asp,procedural")
    ap.add_argument("--gtpyhop", action="store_true", help="also time GTPyhop to the first plan")
    ap.add_argument("--max-steps", type=int, default=None)
    ap.add_argument("--csv", type=Path, default=None)
    args = ap.parse_args(argv)

    sizes = [int(s) for s in args.sizes.split(",")]
    planners = args.planners.split(",")
    families = ["clean-table", "fetch-deliver"] if args.family == "all" else [args.family]
    extra = ["--max-steps", str(args.max_steps)] if args.max_steps else []
    rows: list[dict] = []
    header = (f"{'instance':<30} {'asp s':>7} {'ground':>7} {'solve':>7} {'atoms':>8} {'rules':>8} "
              f"{'MiB':>6} {'opt':>4} {'proc s':>8} {'ratio':>7} {'agree':>5}"
              + (f" {'gtpyhop s':>9}" if args.gtpyhop else ""))
    print(header)
    print("-" * len(header))
    for family in families:
        for agents in ([int(a) for a in args.agents.split(",")] if family == "clean-table" else [1]):
            for n in sizes:
                path = generate(family, n, agents, args.seed)
                runs = {p: run_planner(path, p, args.timeout, extra) for p in planners}
                row = _row(family, n, agents, path, runs)
                if args.gtpyhop and family == "clean-table":
                    from gtpyhop_peer import time_first_plan
                    row["gtpyhop_s"] = time_first_plan(path, args.timeout)
                rows.append(row)
                _print_row(row, args.gtpyhop)
    _summary(rows)
    if args.csv:
        with args.csv.open("w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        print(f"wrote {args.csv}")
    return 0


def _row(family: str, n: int, agents: int, path: Path, runs: dict[str, Run]) -> dict:
    asp, proc = runs.get("asp", Run("asp")), runs.get("procedural", Run("procedural"))
    ratio = proc.wall_s / asp.wall_s if asp.wall_s and proc.wall_s else None
    agree = None
    if asp.wall_s is not None and proc.wall_s is not None and asp.optimal and proc.optimal:
        agree = asp.report == proc.report and asp.objective == proc.objective
    return {"family": family, "n": n, "agents": agents, "instance": path.name,
            "asp_s": asp.wall_s, "asp_ground_s": asp.ground_s, "asp_solve_s": asp.solve_s,
            "asp_atoms": asp.atoms, "asp_rules": asp.rules, "asp_peak_mib": asp.peak_mib,
            "asp_optimal": asp.optimal, "asp_report": asp.report or asp.error,
            "proc_s": proc.wall_s, "proc_optimal": proc.optimal,
            "proc_report": proc.report or proc.error, "ratio_proc_over_asp": ratio,
            "agree": agree}


def _print_row(r: dict, with_gtpyhop: bool) -> None:
    name = f"{r['family']} n={r['n']}" + (f" a={r['agents']}" if r["family"] == "clean-table" else "")
    asp_s = _fmt(r["asp_s"]) if r["asp_s"] is not None else r["asp_report"][:7]
    proc_s = _fmt(r["proc_s"]) if r["proc_s"] is not None else r["proc_report"][:8]
    line = (f"{name:<30} {asp_s:>7} {_fmt(r['asp_ground_s']):>7} {_fmt(r['asp_solve_s']):>7} "
            f"{_fmt(r['asp_atoms'], 'd'):>8} {_fmt(r['asp_rules'], 'd'):>8} "
            f"{_fmt(r['asp_peak_mib'], '.0f'):>6} {('yes' if r['asp_optimal'] else 'no'):>4} "
            f"{proc_s:>8} {_fmt(r['ratio_proc_over_asp'], '.1f'):>7} "
            f"{'-' if r['agree'] is None else ('yes' if r['agree'] else 'NO'):>5}")
    if with_gtpyhop:
        line += f" {_fmt(r.get('gtpyhop_s'), '.3f'):>9}"
    print(line, flush=True)


def _summary(rows: list[dict]) -> None:
    print()
    print(f"{'family':<24} {'largest N proven optimal in ' + str(int(PROVEN_WITHIN_S)) + ' s':>34}"
          f" {'ground growth ~ N^k':>20}")
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["family"], r["agents"]), []).append(r)
    for (family, agents), rs in groups.items():
        def largest(prefix: str) -> str:
            ok = [r["n"] for r in rs if r[f"{prefix}_s"] is not None and r[f"{prefix}_optimal"]
                  and r[f"{prefix}_s"] <= PROVEN_WITHIN_S]
            return str(max(ok)) if ok else "none"
        k = growth_exponent([r["n"] for r in rs],
                            [(r["asp_atoms"] or 0) + (r["asp_rules"] or 0) or None for r in rs])
        label = family + (f" a={agents}" if family == "clean-table" else "")
        print(f"{label:<24} {'asp ' + largest('asp') + ', procedural ' + largest('proc'):>34}"
              f" {_fmt(k):>20}")


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    sys.exit(main())
