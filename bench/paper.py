"""The paper's scenarios: the whole-process time of `hatp solve` per planner, and the cost of
re-planning after a question.

    python3 bench/paper.py [--repeat 5] [--write]

Each scenario is solved by one `cli.py solve --format json` process per run, with each
planner; the table gives the median and the slowest of --repeat runs, the report and whether
the optimum is proven. The re-planning line is `hatp run` on clean_table_6_2 in one process:
the ASP session keeps its ground program, so the round after the answer costs a fraction of
the first. Every figure is measured in this one run of the script. --write puts the table
into bench/RESULTS.md.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))
import results  # noqa: E402

PAPER = ["clean_table_6_1.hatp", "clean_table_6_2.hatp", "clean_table_7.hatp", "figure3.hatp"]
HEADING = "The paper's scenarios: bench/paper.py"


def whole_process(path: Path, planner: str) -> tuple[float, dict]:
    started = time.perf_counter()
    out = subprocess.run([sys.executable, str(ROOT / "cli.py"), "solve", str(path),
                          "--format", "json", "--planner", planner],
                         capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - started
    return wall, json.loads(out.stdout)


def replan_rounds(path: Path) -> list[float]:
    """Per-round times of `run` in one process (the ASP session reuses its grounding)."""
    from translator.driver import run_rounds
    from translator.frontend.load import load_scenario
    from translator.options import PlanOptions
    domain, _ = load_scenario((str(path),))
    result = run_rounds(domain, "asp", PlanOptions(), echo=lambda s: None)
    return [r["time_s"] for r in result.rounds]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="runs per cell (the median is shown)")
    ap.add_argument("--write", action="store_true", help="write the table into bench/RESULTS.md")
    args = ap.parse_args()
    machine = results.machine()
    lines = ["| scenario | planner | report | objective | proven | median | slowest |",
             "| --- | --- | --- | --- | --- | ---: | ---: |"]
    for name in PAPER:
        for planner in ("asp", "procedural"):
            times, data = [], {}
            for _ in range(args.repeat):
                t, data = whole_process(ROOT / "scenarios" / name, planner)
                times.append(t)
            lines.append(f"| {name} | {planner} | {data['report']} | {data['objective']} | "
                         f"{'yes' if data['optimal'] else 'no'} | {statistics.median(times):.3f} s | "
                         f"{max(times):.3f} s |")
            print(lines[-1], flush=True)
    rounds = replan_rounds(ROOT / "scenarios" / "clean_table_6_2.hatp")
    lines += ["", f"Re-planning (`hatp run scenarios/clean_table_6_2.hatp`, ASP, one process): "
              + ", ".join(f"round {i + 1} {t * 1000:.1f} ms" for i, t in enumerate(rounds))
              + (f"; the second round takes {rounds[1] / rounds[0]:.0%} of the first."
                 if len(rounds) >= 2 and rounds[0] > 0 else ".")]
    print(lines[-1])
    if args.write:
        results.write_section(HEADING, lines, machine)
    return 0


if __name__ == "__main__":
    sys.exit(main())
