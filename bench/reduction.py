"""The partial-order reduction of commuting siblings (docs/semantics.md, S25), measured.

    python bench/reduction.py [--limit S] [--items 2,4,8,16,32,64] [--tapes 4-12]
                              [--rules none,undesirableState,...] [--write]

Families (bench/generate.py):
- fetch: N unordered, independent Fetch(item) tasks, two agents of different reach, one
  belief divergence per item (different / unknown / entity), no social rule; and the same
  with each of the five rules switched on alone (--rule);
- clean-table: the unordered clean-table with all five rules, N tapes.
For each instance and each mode (the reduction on, and --no-reduction), one process of
`cli.py solve FILE --format json --time-limit S --progress`: its wall time, whether the
optimum is proven, the solver's conflicts (the last progress line's count), the ground
atoms; and per family and mode the fitted growth exponent in N (the least-squares slope of
log time over log N over the proven instances). Once an instance is not proven within the
limit, the larger ones of its family and mode are not run. --write puts the table into
bench/RESULTS.md under its own heading, with the command, the commit and the machine.
Scenario files go to a private temporary directory (mkdtemp: only this user can write it).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from typing import Optional

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import generate  # noqa: E402
from results import commit, machine  # noqa: E402

HEADING = "## Partial-order reduction of commuting siblings (ASP planner)"
CONFLICTS = re.compile(r"\((\d+) atoms, (\d+) conflicts\)")


def run(path: str, limit: float, reduction: bool) -> dict:
    args = [sys.executable, os.path.join(ROOT, "cli.py"), "solve", path, "--format", "json",
            "--time-limit", str(limit), "--progress"]
    if not reduction:
        args.append("--no-reduction")
    t0 = time.perf_counter()
    done = subprocess.run(args, capture_output=True, text=True, cwd=ROOT, timeout=limit * 4 + 60)
    wall = time.perf_counter() - t0
    out = {"time": wall, "optimal": False, "report": "?", "conflicts": None, "atoms": None}
    try:
        plan = json.loads(done.stdout)
    except json.JSONDecodeError:
        out["report"] = f"exit {done.returncode}"
        return out
    out["optimal"] = bool(plan.get("optimal"))
    out["report"] = plan.get("report", "?")
    out["atoms"] = plan.get("stats", {}).get("atoms")
    found = CONFLICTS.findall(done.stderr)
    if found:
        out["conflicts"] = int(found[-1][1])
    return out


def slope(points: list[tuple[int, float]]) -> Optional[float]:
    """Least-squares slope of log t over log N (None with fewer than two points)."""
    pts = [(math.log(n), math.log(max(t, 1e-3))) for n, t in points]
    if len(pts) < 2:
        return None
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    den = sum((x - mx) ** 2 for x, _ in pts)
    return None if den == 0 else sum((x - mx) * (y - my) for x, y in pts) / den


def cell(r: Optional[dict]) -> str:
    if r is None:
        return "not run | | |"
    proven = "yes" if r["optimal"] else ("no" if r["report"] in ("OK", "NO_PLAN", "QUESTION") else r["report"])
    conf = "" if r["conflicts"] is None else str(r["conflicts"])
    atoms = "" if r["atoms"] is None else str(r["atoms"])
    return f"{r['time']:.2f} | {proven} | {conf} | {atoms}"


def family_instances(args) -> list[tuple[str, list[tuple[int, str]]]]:
    """(family label, [(N, scenario text)]) in the order run."""
    out = []
    for rule in args.rules:
        label = "fetch" + ("" if rule == "none" else f" + {rule}")
        out.append((label, [(n, generate.fetch(n, seed=args.seed, rule=None if rule == "none" else rule))
                            for n in args.items]))
    if args.tapes:
        out.append(("clean-table unordered, all rules",
                    [(n, generate.clean_table(n, seed=args.seed, roots="unordered")) for n in args.tapes]))
    return out


def parse_range(text: str) -> list[int]:
    if "-" in text and "," not in text:
        lo, hi = text.split("-")
        return list(range(int(lo), int(hi) + 1))
    return [int(x) for x in text.split(",") if x]


def main(argv: Optional[list[str]] = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--limit", type=float, default=60.0, help="seconds per process (--time-limit)")
    p.add_argument("--items", default="2,4,8,16,32,64", help="fetch N (comma-separated)")
    p.add_argument("--tapes", default="4-12", help="clean-table N: a range LO-HI or a list; '' for none")
    p.add_argument("--rules", default="none," + ",".join(generate.FETCH_RULES),
                   help="fetch variants: none and/or rule names")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--write", action="store_true", help="write the table into bench/RESULTS.md")
    args = p.parse_args(argv)
    args.items = parse_range(args.items)
    args.tapes = parse_range(args.tapes) if args.tapes else []
    args.rules = [r for r in args.rules.split(",") if r]
    command = "python3 bench/reduction.py " + " ".join(argv if argv is not None else sys.argv[1:])
    lines = [f"| family | N | reduced: s | proven | conflicts | atoms | --no-reduction: s | proven | conflicts | atoms |",
             "| --- | ---: | ---: | --- | ---: | ---: | ---: | --- | ---: | ---: |"]
    slopes = []
    tmp = tempfile.mkdtemp(prefix="hatp-reduction-")
    try:
        for label, instances in family_instances(args):
            stopped = {True: False, False: False}
            proven = {True: [], False: []}
            for n, text in instances:
                path = os.path.join(tmp, f"{label.split()[0]}_{n}.hatp")
                with open(path, "w") as fh:
                    fh.write(text)
                res = {}
                for mode in (True, False):
                    if stopped[mode]:
                        res[mode] = None
                        continue
                    r = res[mode] = run(path, args.limit, mode)
                    if r["optimal"]:
                        proven[mode].append((n, r["time"]))
                    else:
                        stopped[mode] = True
                row = f"| {label} | {n} | {cell(res[True])} | {cell(res[False])} |"
                print(row, flush=True)
                lines.append(row)
            fit = {m: slope(proven[m]) for m in (True, False)}
            slopes.append(f"| {label} | " + " | ".join(
                "n/a" if fit[m] is None else f"{fit[m]:.2f} (N = {proven[m][0][0]}..{proven[m][-1][0]})"
                for m in (True, False)) + " |")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    lines += ["", "Growth exponent (slope of log time over log N, proven instances only):", "",
              "| family | reduced | --no-reduction |", "| --- | --- | --- |"] + slopes
    print("\n".join(lines[-(len(slopes) + 5):]))
    if args.write:
        section = "\n".join([HEADING, "", f"Command: `{command}`  ", f"Commit: {commit()}  ",
                             f"Machine: {machine()}", "",
                             "Time is the wall time of one `cli.py solve --format json` process "
                             f"with `--time-limit {args.limit:g}` (Python's start included); "
                             "proven: the optimum is proven; conflicts: clasp's, the last "
                             "progress line's count; atoms: the ground program's. "
                             "\"not run\": a smaller N of the same family and mode was not "
                             "proven within the limit.", ""] + lines) + "\n"
        path = os.path.join(HERE, "RESULTS.md")
        old = open(path).read() if os.path.exists(path) else "# Benchmark results\n"
        if HEADING in old:
            start = old.index(HEADING)
            nxt = old.find("\n## ", start + len(HEADING))
            old = old[:start] + section + ("" if nxt < 0 else old[nxt:])
        else:
            old = old.rstrip("\n") + "\n\n" + section
        with open(path, "w") as fh:
            fh.write(old)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
