"""Paper scenarios: whole-process time of `cli.py solve`, and the cost of re-planning.

    python bench/paper.py [--repeat 5]

Target (issue 6): each paper scenario proven optimal in under 0.3 s for the whole process;
the second round after a question at most 30 % of the first. Times are the median of
--repeat runs, all measured in this one run of the script.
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
PAPER = ["clean_table_6_1.hatp", "clean_table_6_2.hatp", "clean_table_7.hatp", "figure3.hatp"]


def whole_process(path: Path, planner: str) -> tuple[float, dict]:
    started = time.perf_counter()
    out = subprocess.run([sys.executable, str(ROOT / "cli.py"), "solve", str(path),
                          "--format", "json", "--planner", planner],
                         capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - started
    return wall, json.loads(out.stdout)


def replan_rounds(path: Path) -> list[float]:
    """Per-round solve times of `run` in one process (the ASP session reuses its grounding)."""
    sys.path.insert(0, str(ROOT))
    from translator.driver import run_rounds
    from translator.frontend.load import load_scenario
    from translator.options import PlanOptions
    domain, _ = load_scenario((str(path),))
    result = run_rounds(domain, "asp", PlanOptions(), echo=lambda s: None)
    return [r["time_s"] for r in result.rounds]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    print(f"{'scenario':<24} {'planner':<11} {'report':<9} {'optimal':<8} {'median s':>9} {'max s':>7}")
    for name in PAPER:
        for planner in ("asp", "procedural"):
            times, data = [], {}
            for _ in range(args.repeat):
                t, data = whole_process(ROOT / "scenarios" / name, planner)
                times.append(t)
            print(f"{name:<24} {planner:<11} {data['report']:<9} {str(data['optimal']):<8} "
                  f"{statistics.median(times):>9.3f} {max(times):>7.3f}")
    rounds = replan_rounds(ROOT / "scenarios" / "clean_table_6_2.hatp")
    print()
    print("re-planning, clean_table_6_2 (asp, one process): rounds "
          + ", ".join(f"{t:.3f} s" for t in rounds))
    if len(rounds) >= 2 and rounds[0] > 0:
        print(f"second round / first round = {rounds[1] / rounds[0]:.0%}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
