"""The procedural planner on N independent fetch tasks, with and without the partial-order
reduction (docs/semantics.md, "Commuting subtasks").

    python bench/reduction_procedural.py [--sizes 2,4,8] [--limit 60] [--write]

The family: N unordered root tasks Bring(ITEM_i), each item on its own shelf. Two or three
agents (ROBOT is myself, HUMAN, HELPER) reach different items (`reachableBy`, static); an
agent's fetch costs its own `effort`. Each item has a belief divergence of one of the kinds
of the paper's Table 1, drawn at random with a fixed seed:
  info           the human does not know where the item is (information),
  contradiction  the human believes it is on another shelf (contradiction),
  question       the robot does not know and the human knows (question).
Every variable a Bring task reads or writes is its item's (or a belief about it), so the
tasks commute, but for an item of the question kind: a task that may ask commutes with
nothing (a question ends the branch), and the answer is then a question. The first row
draws from all three kinds; the others from information and contradiction only, with no
rule or one social rule (RULES) switched on.

Each cell is one process, `python3 cli.py solve FILE --planner procedural --format json`
(with --no-reduction for the unreduced rows, and --max-steps 2N + 2: each item needs a
fetch and at most one communication action), timed from outside: its time, in brackets the
search's own time (stats.solve_s), the nodes the search visited, and whether the answer is
proven optimal. A run past --limit seconds is stopped and shown as "> limit"; the larger
sizes of that row are not run. The growth exponents are the slope of log(time) over log(N)
between the two largest sizes solved: of the process time over at least 2 s (below that it
is mostly the process's start), and of the search time over at least 0.05 s.

--write replaces this script's section of bench/RESULTS.md with the table.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEADING = "## Procedural planner: independent fetch tasks, with and without reduction"

KINDS = ("info", "contradiction", "question")
RULES = {
    "none": "",
    "undesirableState": "undesirableState firstLate { ITEM_0.isIn != BOX; } penalty 1;",
    "undesirableSequence": "undesirableSequence pair { Fetch(HUMAN, ITEM_0); Fetch(ROBOT, ITEM_1); } "
                           "penalty 1;",
    "effortBalancing": "effortBalancing { agents ROBOT, HUMAN; weight 1; }",
    "wastedTime": "wastedTime { agents HUMAN; weight 1; }",
    "intricateLinks": "intricateLinks { weight 1; }",
}


def fetch_text(n: int, seed: int = 1, agents: int = 2, rule: str = "none",
               kinds: tuple[str, ...] = KINDS) -> str:
    """The HATP text of the family with n items (see the module's docstring)."""
    rnd = random.Random(seed * 1000 + n)
    names = ["ROBOT", "HUMAN", "HELPER"][:agents]
    lines = ["factdatabase {",
             "  define entityType Item, Place;",
             "  define entityAttributes Agent { static atom int effort; }",
             "  define entityAttributes Item { dynamic atom Place isIn; static set Agent reachableBy; }",
             "  ROBOT = myself;"]
    lines += [f"  {a} = new Agent;" for a in names[1:]]
    lines += ["  BOX = new Place;"]
    lines += [f"  SHELF_{i} = new Place;" for i in range(n)]
    lines += ["  OTHER_SHELF = new Place;"]
    for k, a in enumerate(names):
        lines.append(f"  {a}.effort = {[3, 2, 4][k]};")
    for i in range(n):
        item = f"ITEM_{i}"
        lines.append(f"  {item} = new Item;")
        lines.append(f"  {item}.isIn = SHELF_{i};")
        reach = [a for a in names if rnd.random() < 0.6] or [rnd.choice(names)]
        lines += [f"  {item}.reachableBy <<= {a};" for a in reach]
        kind = rnd.choice(kinds)
        if kind == "info":
            lines.append(f"  {item}(HUMAN).isIn = unknown;")
        elif kind == "contradiction":
            lines.append(f"  {item}(HUMAN).isIn = OTHER_SHELF;")
        elif kind == "question":
            lines.append(f"  {item}(ROBOT).isIn = unknown;")
            lines.append(f"  {item}(HUMAN).isIn = known;")
    lines.append("}")
    lines += [
        "HTN {",
        "  method Bring(Item O) {",
        "    goal { O.isIn == BOX; };",
        "    { subtasks { A = SELECT(Agent, { A in O.reachableBy; }); 1: Fetch(A, O); }; }",
        "  }",
        "  action Fetch(Agent A, Item O) {",
        "    preconditions { A in O.reachableBy; O.isIn != BOX; O.isIn != NULL; };",
        "    effects { O.isIn = BOX; };",
        "    cost { A.effort };",
        "    duration { A.effort };",
        "  }",
        "  commAction GiveInformationAbout(Agent A, Agent B, Entity E, Attribute T) { cost { 1 }; }",
        "  commAction ForceInformation(Agent A, Agent B, Entity E, Attribute T) { cost { 2 }; }",
        "  commAction AskForInformation(Agent A, Agent B, Entity E, Attribute T) { cost { 1 }; }",
        "  beliefManagement {",
        "    information { GiveInformationAbout; };",
        "    contradiction { ForceInformation; };",
        "    question { AskForInformation; };",
        "  }",
        "}",
    ]
    if RULES[rule]:
        lines += ["socialrules {", "  " + RULES[rule], "}"]
    tasks = " ".join(f"{i + 1}: Bring(ITEM_{i});" for i in range(n))
    lines += ["problem {", f"  tasks {{ {tasks} }};", "}"]
    return "\n".join(lines) + "\n"


def run_one(path: str, reduction: bool, limit: float, max_steps: int = 64) -> dict:
    """One process; its wall time, nodes, report and proven optimality (None: over limit)."""
    cmd = [sys.executable, str(ROOT / "cli.py"), "solve", path, "--planner", "procedural",
           "--format", "json", "--max-steps", str(max_steps)] + ([] if reduction else ["--no-reduction"])
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=limit, cwd=ROOT)
    except subprocess.TimeoutExpired:
        return {"time": None}
    elapsed = time.monotonic() - t0
    if p.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    data = json.loads(p.stdout)
    return {"time": elapsed, "nodes": data.get("stats", {}).get("nodes"),
            "solve": data.get("stats", {}).get("solve_s"),
            "report": data.get("report"), "optimal": data.get("optimal"),
            "objective": data.get("objective")}


def exponent(points: list[tuple[int, float]], floor: float) -> str:
    pts = [(n, t) for n, t in points if t is not None and t >= floor]
    if len(pts) < 2:
        return "-"
    (n1, t1), (n2, t2) = pts[-2], pts[-1]
    return f"{math.log(t2 / t1) / math.log(n2 / n1):.2f}"


def cell(r: dict, limit: float) -> str:
    if r["time"] is None:
        return f"> {limit:g} s"
    opt = "" if r["optimal"] else ", not proven"
    return f"{r['time']:.2f} s ({r['solve']:.3f} s), {r['nodes']:,} nodes{opt}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="2,4,8,16,32,64")
    ap.add_argument("--limit", type=float, default=60.0, help="seconds per process")
    ap.add_argument("--agents", type=int, default=2, choices=(2, 3))
    ap.add_argument("--rules", default=",".join(RULES),
                    help="rows: none and/or rule names; the rule rows draw no question kind")
    ap.add_argument("--no-question-row", action="store_true",
                    help="leave out the row of all three kinds (no rule)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--write", action="store_true", help="write the table to bench/RESULTS.md")
    args = ap.parse_args(argv)
    sizes = [int(x) for x in args.sizes.split(",")]
    no_question = ("info", "contradiction")
    plan = [] if args.no_question_row else [("none", "all three", KINDS)]
    plan += [(rule, "info, contradiction", no_question) for rule in args.rules.split(",")]
    rows = []
    with tempfile.TemporaryDirectory(prefix="hatp-fetch-") as tmp:
        for rule, label, kinds in plan:
            for reduction in (True, False):
                points, solves, cells, stop = [], [], [], False
                for n in sizes:
                    if stop:
                        cells.append("not run")
                        continue
                    path = os.path.join(tmp, f"fetch_{n}_{rule}_{len(kinds)}.hatp")
                    with open(path, "w") as f:
                                f.write(fetch_text(n, args.seed, args.agents, rule, kinds))
                    r = run_one(path, reduction, args.limit, 2 * n + 2)
                    points.append((n, r["time"]))
                    solves.append((n, r.get("solve")))
                    cells.append(cell(r, args.limit))
                    stop = r["time"] is None        # larger sizes take longer still
                    print(f"{rule} reduction={reduction} N={n}: {cells[-1]} "
                          f"{r.get('report', '')} {r.get('objective', '')}", file=sys.stderr)
                rows.append((rule, label, "yes" if reduction else "no", cells,
                             exponent(points, 2.0), exponent(solves, 0.05)))
    head = ("| rule | divergences | reduction | " + " | ".join(f"N = {n}" for n in sizes)
            + " | exponent (process) | exponent (search) |")
    sep = "| --- | --- | --- | " + " | ".join("---:" for _ in sizes) + " | ---: | ---: |"
    table = [head, sep] + [f"| {r} | {k} | {red} | " + " | ".join(c) + f" | {e} | {e2} |"
                           for r, k, red, c, e, e2 in rows]
    text = "\n".join(table)
    print(text)
    if args.write:
        write_section(text, argv if argv is not None else sys.argv[1:])
    return 0


def write_section(table: str, argv: list[str]) -> None:
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip() or "unknown"
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    when = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    machine = f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    body = "\n".join([
        HEADING, "",
        f"`python3 bench/reduction_procedural.py {' '.join(argv)}` at {commit}"
        f"{' (with uncommitted changes)' if dirty else ''}, {when}, {machine}. One process per "
        "cell (`cli.py solve FILE --planner procedural --format json`, and `--no-reduction`), "
        "timed from outside: wall time, in brackets the search's own time (stats.solve_s), "
        "nodes, and \"not proven\" for an answer not proven optimal. The family and the "
        "exponents are described in the script's docstring.", "",
        table, ""])
    path = ROOT / "bench" / "RESULTS.md"
    old = path.read_text() if path.exists() else "# Benchmark results\n"
    start = old.find(HEADING)
    if start < 0:
        new = old.rstrip("\n") + "\n\n" + body
    else:
        end = old.find("\n## ", start + len(HEADING))
        new = old[:start] + body + ("" if end < 0 else old[end:])
    path.write_text(new)


if __name__ == "__main__":
    sys.exit(main())
