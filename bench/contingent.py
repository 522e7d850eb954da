"""Contingent plans (`solve --contingent`, docs/semantics.md S26): the targets of issue 35.

    python3 bench/contingent.py [--repeat 5] [--tapes 3] [--seed 1] [--write]

1. The paper's 6.2 (scenarios/clean_table_6_2.hatp): `cli.py solve --contingent --format
   json` plans every answer, each branch is `cli.py run --format json` on the scenario with
   that answer in its world block (the same report, objective and actions), and the tree
   takes less than twice the time of `cli.py run` on the scenario (end-to-end process time,
   median of --repeat runs each).
2. A generated clean-table (bench/generate.py, --tapes tapes, 2 agents, --seed) in which
   myself does not know where each of the first three tapes is and the human does ("known"
   divergences on isIn): three questions in sequence, so a tree nested three deep, which is
   to take less than 5 s end to end (median).

Both with each planner. --write puts the table into bench/RESULTS.md under its own heading,
with the command, the commit and the machine.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from typing import Optional

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, ROOT)

import generate  # noqa: E402
import results  # noqa: E402

HEADING = "Contingent plans: bench/contingent.py"
SCENARIO_6_2 = os.path.join(ROOT, "scenarios", "clean_table_6_2.hatp")
PLANNERS = ("asp", "procedural")


def cli(*args: str) -> tuple[float, dict]:
    """Seconds of one `cli.py` process and the JSON it printed."""
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, os.path.join(ROOT, "cli.py"), *args], cwd=ROOT,
                         capture_output=True, text=True, timeout=600)
    seconds = time.perf_counter() - t0
    if out.returncode not in (0, 1):
        raise SystemExit(f"cli.py {' '.join(args)}: exit {out.returncode}: {out.stderr}")
    return seconds, json.loads(out.stdout)


def timed(repeat: int, *args: str) -> tuple[float, dict]:
    times, data = [], None
    for _ in range(repeat):
        seconds, data = cli(*args)
        times.append(seconds)
    return statistics.median(times), data


def leaves(tree: dict, way: tuple = ()):
    """(answers on the way, branch) of every leaf of a tree's JSON."""
    q = tree["question"]
    for b in tree["branches"]:
        step = way + ((q["entity"], q["attribute"], b["answer"]),)
        if b["tree"] is not None:
            yield from leaves(b["tree"], step)
        else:
            yield step, b


def depth(tree: dict) -> int:
    return 1 + max((depth(b["tree"]) for b in tree["branches"] if b["tree"] is not None), default=0)


def with_world(text: str, world: dict) -> Optional[str]:
    """The text with its world block replaced by `world` ((entity, attribute) -> JSON
    value); None where a value has no world-block statement (the empty set)."""
    statements = []
    for (e, a), v in world.items():
        if isinstance(v, list):
            if not v:
                return None
            statements += [f"{e}.{a} <<= {x};" for x in v]
        else:
            statements.append(f"{e}.{a} = {str(v).lower() if isinstance(v, bool) else v};")
    return re.sub(r"world\s*\{[^}]*\}\s*;?", "world { " + " ".join(statements) + " };", text)


def world_of(text: str) -> dict:
    """The world block's statements of a generated or scenario text, as a dict."""
    m = re.search(r"world\s*\{([^}]*)\}", text)
    out: dict = {}
    for st in (m.group(1).split(";") if m else []):
        st = st.strip()
        if "<<=" in st:
            k, v = st.split("<<=")
            e, a = k.strip().split(".")
            out.setdefault((e, a), []).append(v.strip())
        elif "=" in st:
            k, v = st.split("=")
            e, a = k.strip().split(".")
            out[(e, a)] = v.strip()
    return out


def plain(plan: dict) -> tuple:
    return (plan["report"], plan["objective"],
            [(t["name"], t["parameters"]) for t in plan["tasks"] if t["primitive"]])


def branches_equal_run(text: str, tree: dict, planner: str, tmp: str) -> tuple[int, int]:
    """(leaves equal to `run` with their answers in the world block, leaves compared)."""
    base = world_of(text)
    equal = compared = 0
    for i, (way, branch) in enumerate(leaves(tree)):
        world = dict(base)
        for e, a, v in way:
            world[(e, a)] = v
        variant = with_world(text, world)
        if variant is None:
            continue
        path = os.path.join(tmp, f"leaf_{planner}_{i}.hatp")
        with open(path, "w") as fh:
            fh.write(variant)
        _, ran = cli("run", path, "--planner", planner, "--format", "json",
                     "--max-rounds", str(len(way) + 1))
        compared += 1
        equal += plain(ran) == plain(branch["plan"])
    return equal, compared


def main(argv: Optional[list[str]] = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeat", type=int, default=5, help="runs per command (the median is shown)")
    p.add_argument("--tapes", type=int, default=3, help="tapes of the generated scenario (3..20)")
    p.add_argument("--seed", type=int, default=1, help="seed of the generated scenario")
    p.add_argument("--write", action="store_true", help="write the table into bench/RESULTS.md")
    args = p.parse_args(argv)
    machine_text = results.machine()        # the load average before the run
    tmp = tempfile.mkdtemp(prefix="hatp-contingent-")
    lines = ["| scenario | planner | questions (depth) | leaves | leaves equal to `run` | "
             "`run`: s | `solve --contingent`: s | ratio | target |",
             "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |"]
    try:
        names = generate.tape_names(args.tapes)
        beliefs = {("HERAKLES_HUMAN", t, "isIn"): "known" for t in names[:3]}
        generated = os.path.join(tmp, f"clean_table_{args.tapes}_three_questions.hatp")
        with open(generated, "w") as fh:
            fh.write(generate.clean_table(args.tapes, 2, seed=args.seed, beliefs=beliefs))
        cases = [("6.2", SCENARIO_6_2), (f"clean-table {args.tapes} tapes, 3 known", generated)]
        for label, path in cases:
            text = open(path).read()
            for planner in PLANNERS:
                run_s, _ = timed(args.repeat, "run", path, "--planner", planner, "--format", "json")
                tree_s, tree = timed(args.repeat, "solve", path, "--contingent", "--planner",
                                     planner, "--format", "json")
                n_questions = sum(1 for _ in _questions(tree))
                found = list(leaves(tree))
                equal, compared = branches_equal_run(text, tree, planner, tmp)
                if label == "6.2":
                    target = "< 2 x run: " + ("met" if tree_s < 2 * run_s else "missed")
                else:
                    target = "< 5 s: " + ("met" if tree_s < 5 else "missed")
                row = (f"| {label} | {planner} | {n_questions} ({depth(tree)}) | {len(found)} | "
                       f"{equal} of {compared} | {run_s:.2f} | {tree_s:.2f} | "
                       f"{tree_s / run_s:.2f} | {target} |")
                print(row, flush=True)
                lines.append(row)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if args.write:
        results.write_section(HEADING, [
            "Times are the median wall time of `--repeat` `cli.py` processes (Python's start "
            "included), on a machine shared with other work: `run --format json` on the "
            "scenario as it is, and `solve --contingent --format json`. A leaf equals `run` "
            "when `cli.py run` on the scenario with the leaf's answers in its world block "
            "gives the same report, objective and actions (an empty-set answer has no "
            "world-block statement and is not compared).", ""] + lines, machine_text)
    return 0


def _questions(tree: dict):
    yield tree["question"]
    for b in tree["branches"]:
        if b["tree"] is not None:
            yield from _questions(b["tree"])


if __name__ == "__main__":
    sys.exit(main())
