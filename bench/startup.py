"""Fixed per-process cost of the command line: wall time of fresh processes.

    python bench/startup.py [-n 7] [--against REV [--paths FILE...]] [--bytecode]

Every command is run N times in fresh processes (round robin over the commands, so that the
load of a shared machine spreads over all of them alike), after one warm-up run each (lark's
grammar cache); the table gives the median wall time in seconds:

  python -c pass            the interpreter and site-packages (.pth files), our floor
  import cli                `python -c "import cli"`
  solve imports             the sum of the top-level imports of `cli.py solve` on 6_1, as
                            `python -X importtime` reports them (site included), the time a
                            solve spends importing whatever it imports, wherever it does it
  check SCENARIO            `cli.py check`: load, parse, static checks, summary; no clingo
  solve SCENARIO            `cli.py solve`: the same plus grounding and solving, text output

for the three paper scenarios. With --against REV the same commands also run, interleaved, in
a copy of commit REV (`git archive`, nothing in the repository changes) and the table gives
both columns and their ratio; with --paths, in a copy of the working tree with only those
files as they were at REV. The outputs (stdout but the stats line, and the exit code) of the
two trees are compared and any difference is reported.

The environment is passed on as it is: if PYTHONDONTWRITEBYTECODE is set (it is on this
machine) every project module is compiled from source in every process. --bytecode measures
the other case: bytecode written to and read from a temporary PYTHONPYCACHEPREFIX.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ["clean_table_6_1.hatp", "clean_table_6_2.hatp", "clean_table_7.hatp"]


def commands() -> list[tuple[str, list[str]]]:
    py = sys.executable
    out: list[tuple[str, list[str]]] = [
        ("python -c pass", [py, "-c", "pass"]),
        ("import cli", [py, "-c", "import cli"]),
        ("solve imports (6_1)", [py, "-X", "importtime", "cli.py", "solve",
                                 "scenarios/" + SCENARIOS[0]]),
    ]
    for name in SCENARIOS:
        out.append((f"check {name}", [py, "cli.py", "check", "scenarios/" + name]))
    for name in SCENARIOS:
        out.append((f"solve {name}", [py, "cli.py", "solve", "scenarios/" + name]))
    return out


def import_seconds(stderr: str) -> float:
    """The sum of the top-level entries of `-X importtime` (cumulative microseconds)."""
    total = 0
    for line in stderr.splitlines():
        if not line.startswith("import time:"):
            continue
        parts = line.split("|")
        if len(parts) == 3 and not parts[2].startswith("  ") and parts[1].strip().isdigit():
            total += int(parts[1])
    return total / 1e6


def run(cmd: list[str], cwd: Path, env: dict) -> tuple[float, str, int, str]:
    started = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - started
    if "importtime" in cmd:
        wall = import_seconds(p.stderr)
    return wall, p.stdout, p.returncode, p.stderr


def checkout(rev: str, into: Path, paths: list[str]) -> Path:
    """A copy of commit REV; with paths, a copy of the working tree (the tracked files as they
    are on disk, uncommitted changes included) with only those files from REV."""
    into.mkdir(parents=True)
    if not paths:
        archive = subprocess.run(["git", "archive", rev], cwd=ROOT, capture_output=True,
                                 check=True)
        subprocess.run(["tar", "-x", "-C", str(into)], input=archive.stdout, check=True)
        return into
    tracked = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True,
                             check=True).stdout.decode().split("\0")
    for name in filter(None, tracked):
        if (ROOT / name).is_file():
            (into / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, into / name)
    for path in paths:
        old = subprocess.run(["git", "show", f"{rev}:{path}"], cwd=ROOT, capture_output=True)
        if old.returncode == 0:
            (into / path).write_bytes(old.stdout)
        else:
            (into / path).unlink(missing_ok=True)    # not there yet at REV
    return into


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-n", type=int, default=7, help="runs per command (default 7)")
    ap.add_argument("--against", metavar="REV", help="also measure commit REV, interleaved")
    ap.add_argument("--paths", nargs="+", default=[], metavar="PATH",
                    help="with --against: the working tree, but these files as they were at "
                         "REV (what they changed, apart from the other changes since REV)")
    ap.add_argument("--bytecode", action="store_true",
                    help="let Python write and reuse bytecode (temporary PYTHONPYCACHEPREFIX)")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory(prefix="hatp-startup-") as tmp:
        env = dict(os.environ)
        env.pop("PYTHONPATH", None)   # each tree imports its own translator package
        if args.bytecode:
            env.pop("PYTHONDONTWRITEBYTECODE", None)
            env["PYTHONPYCACHEPREFIX"] = str(Path(tmp) / "pycache")
        trees = {"now": ROOT}
        if args.against:
            trees = {"before": checkout(args.against, Path(tmp) / "before", args.paths),
                     "now": ROOT}
        cmds = commands()
        times: dict[tuple[str, str], list[float]] = {}
        outputs: dict[tuple[str, str], tuple[str, int]] = {}
        for label, cmd in cmds:          # warm-up: lark's cache, bytecode, the OS file cache
            for tree, path in trees.items():
                _, out, rc, err = run(cmd, path, env)
                # the stats line holds the measured times
                outputs[tree, label] = ([x for x in out.splitlines()
                                         if not x.startswith("stats:")], rc)
                if rc not in (0, 1) or (label.startswith("solve") and rc != 0):
                    print(f"{tree}: {label}: exit {rc}\n{err}", file=sys.stderr)
        for _ in range(args.n):
            for label, cmd in cmds:
                for tree, path in trees.items():
                    times.setdefault((tree, label), []).append(run(cmd, path, env)[0])

        load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        mode = "bytecode reused" if args.bytecode else (
            "PYTHONDONTWRITEBYTECODE=1: every project module compiled per process"
            if os.environ.get("PYTHONDONTWRITEBYTECODE") else "default bytecode caching")
        print(f"median of {args.n} fresh processes, seconds; {mode}; load {load:.1f}")
        if args.against:
            print(f"{'command':<28} {'before':>8} {'now':>8} {'now/before':>11}")
        else:
            print(f"{'command':<28} {'median':>8} {'min':>8} {'max':>8}")
        for label, _ in cmds:
            now = times["now", label]
            if args.against:
                before = times["before", label]
                mb, mn = statistics.median(before), statistics.median(now)
                print(f"{label:<28} {mb:>8.3f} {mn:>8.3f} {mn / mb:>10.0%}")
            else:
                print(f"{label:<28} {statistics.median(now):>8.3f} {min(now):>8.3f} "
                      f"{max(now):>8.3f}")
        if args.against:
            differ = [label for label, _ in cmds if not label.startswith(("solve imports"))
                      and outputs["before", label] != outputs["now", label]]
            print("outputs (stdout but the stats line, exit code) identical in both trees"
                  if not differ
                  else "outputs DIFFER: " + ", ".join(differ))
    return 0


if __name__ == "__main__":
    sys.exit(main())
