"""The clean-table belief sweep, planned by `hatp sweep`.

    python bench/belief_sweep.py [--tapes 3] [--seed 7] [--dir DIR] [--write]
                                 [-- SWEEP OPTIONS...]

Writes two files into DIR (default: a new private temporary directory, removed afterwards):
bench/generate.py's clean-table with 2 agents (JIDO_ROBOT = myself and HERAKLES_HUMAN) and
`--tapes` tapes, and the --vary file of its k = 3 x tapes divergences, the (human, variable)
pairs HERAKLES_HUMAN x {isIn, isBehind, isReachableBy} of every tape (k = 9 for 3 tapes: 512
configurations). Each pair has one alternative of a fixed kind, cycling over the pairs in
order: unknown (the human does not know), different (the human believes another value, drawn
with the seed), known (myself does not know, the human does; the sweep's world answer is
myself's original value). Off: the human believes what myself believes.

Then it runs `python cli.py sweep SCENARIO --vary FILE --max-steps 3*tapes+k+2` with the
options after `--` (for example `-- --planner both --jobs 2`) and prints its output. With
--write the output goes, with the command, the commit and the machine, into bench/RESULTS.md
under its own heading (the section of this tapes and options, replaced if present).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import random
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from bench.generate import HUMANS, ROBOT, TAPE_VARIABLES, _other, _Truth, clean_table  # noqa: E402
from translator.model import KNOWN, UNKNOWN, InitialValue  # noqa: E402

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
    """The initial statements (and world statements) that switch one divergence on, as the
    sweep's --vary file gives them (vary.py), for tests that build configurations directly."""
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


def _configuration(base, on, mask):
    """The parsed scenario with the divergences of `mask` (bit i: pair i) switched on."""
    init, world = list(base.initial), list(base.problem.world)
    for i, (extra, answers) in enumerate(on):
        if mask >> i & 1:
            init += extra
            world += answers
    return dataclasses.replace(base, initial=tuple(init),
                               problem=dataclasses.replace(base.problem, world=tuple(world)))


def vary_text(truth: _Truth, seed: int) -> str:
    """The --vary file of the sweep: one entry per pair, its one alternative the pair's kind
    (the different values drawn as `statements` draws them)."""
    rng = random.Random(seed)
    lines = [f"// clean-table, {len(truth.tapes)} tapes, seed {seed}: bench/belief_sweep.py"]
    for h, t, a, kind in pairs(truth):
        if kind in ("unknown", "known"):
            value = kind
        else:
            v = _other(rng, truth, t, a)
            show = lambda x: "NULL" if x is None else str(x)      # noqa: E731
            value = "{" + ", ".join(show(x) for x in v) + "}" if isinstance(v, list) else show(v)
        lines.append(f"{t}({h}).{a} = {value};          // {kind}")
    return "\n".join(lines) + "\n"


def _commit() -> str:
    try:
        out = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--", "translator",
                                "encodings", "cli.py"], capture_output=True, text=True).stdout.strip()
        return out + (" with uncommitted changes" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _machine() -> str:
    load = " ".join(f"{x:.1f}" for x in os.getloadavg())
    return f"{os.cpu_count()} cores, {platform.python_implementation()} {platform.python_version()}, load {load}"


def write_results(heading: str, body: str, path: str) -> None:
    """Put `body` under `## heading` in `path`, replacing that section if present."""
    text = open(path, encoding="utf-8").read() if os.path.exists(path) else "# Benchmark results\n"
    section = f"## {heading}\n\n{body.rstrip()}\n"
    pattern = re.compile(rf"^## {re.escape(heading)}\n.*?(?=^## |\Z)", re.S | re.M)
    if pattern.search(text):
        text = pattern.sub(lambda _m: section + "\n", text).rstrip() + "\n"
    else:
        text = text.rstrip() + "\n\n" + section
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    extra = []
    if "--" in argv:
        extra = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tapes", type=int, default=3)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--dir", default=None, help="where the scenario and the --vary file are written")
    ap.add_argument("--write", action="store_true", help="put the output into bench/RESULTS.md")
    args = ap.parse_args(argv)

    truth = _Truth(args.tapes, 2, args.seed)
    k = len(pairs(truth))
    made = args.dir is None
    directory = tempfile.mkdtemp(prefix="hatp-belief-sweep-") if made else args.dir
    try:
        os.makedirs(directory, exist_ok=True)
        scenario = os.path.join(directory, f"clean_table_{args.tapes}_2_seed{args.seed}.hatp")
        vary = os.path.join(directory, f"clean_table_{args.tapes}_2_seed{args.seed}.vary")
        with open(scenario, "w", encoding="utf-8") as fh:
            fh.write(clean_table(args.tapes, 2, args.seed))
        with open(vary, "w", encoding="utf-8") as fh:
            fh.write(vary_text(truth, args.seed))
        cmd = [sys.executable, os.path.join(ROOT, "cli.py"), "sweep", scenario, "--vary", vary,
               "--max-steps", str(3 * args.tapes + k + 2)] + extra
        started = time.perf_counter()
        proc = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, text=True)
        wall = time.perf_counter() - started
        sys.stdout.write(proc.stdout)
    finally:
        if made:
            shutil.rmtree(directory, ignore_errors=True)
    if args.write and proc.returncode in (0, 1):
        shown = ["python", "bench/belief_sweep.py"] + (["--tapes", str(args.tapes)] if args.tapes != 3 else []) \
            + (["--seed", str(args.seed)] if args.seed != 7 else []) + (["--"] + extra if extra else [])
        heading = f"Belief sweep: `{shlex.join(shown)}`"
        body = (f"{2 ** k} configurations of k = {k} divergences ({args.tapes} tapes); commit "
                f"{_commit()}; {_machine()} (load: 1, 5, 15 min averages at the end); "
                f"{wall:.1f} s for the whole command, process start included.\n\n"
                f"```\n{proc.stdout.rstrip()}\n```\n")
        write_results(heading, body, os.path.join(ROOT, "bench", "RESULTS.md"))
    return proc.returncode


if __name__ == "__main__":
    sys.exit(main())
