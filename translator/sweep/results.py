"""The rows of a sweep as files (CSV, Parquet) and the summary table (docs/sweep.md).

A row is one configuration planned by one planner: its index, the planner, the number of
divergences on, each entry's alternative (empty: off), the statements, the report (the last
round's; `first_report` the first's), the objective as JSON, whether it is proven optimal,
the number of actions, the count of each communication type over every round, the number of
rounds, the seconds it took and the CPU seconds of its process meanwhile (which a machine
shared with other work does not inflate as it does the seconds).
"""

from __future__ import annotations

import csv
import statistics
from typing import Optional

from .worker import COMM_TYPES

FIXED_BEFORE = ["configuration", "planner", "divergences"]
FIXED_AFTER = ["statements", "report", "first_report", "objective", "optimal", "actions",
               *COMM_TYPES, "communication", "rounds", "time_s", "cpu_s"]


def columns(entry_targets: list[str]) -> list[str]:
    return FIXED_BEFORE + list(entry_targets) + FIXED_AFTER


def write_csv(rows: list[dict], path: str, cols: list[str]) -> None:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({c: r[c] for c in cols})


def write_parquet(rows: list[dict], path: str, cols: list[str]) -> bool:
    """The rows as a Parquet file; False (nothing written) without pyarrow."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return False
    table = pa.table({c: [r[c] for r in rows] for c in cols})
    pq.write_table(table, path)
    return True


def disagreements(rows: list[dict]) -> list[int]:
    """Configurations on which the planners differ: report, or objective of a plan."""
    by: dict[int, dict] = {}
    for r in rows:
        by.setdefault(r["configuration"], {})[r["planner"]] = r
    out = []
    for i, rs in sorted(by.items()):
        if len(rs) < 2:
            continue
        a, p = rs["asp"], rs["procedural"]
        if a["report"] != p["report"] or (a["report"] != "NO_PLAN" and a["objective"] != p["objective"]):
            out.append(i)
    return out


def stats(rows: list[dict], run: bool) -> dict:
    """The summary of one planner's rows: counts and medians."""
    n = len(rows)
    reports = {k: sum(1 for r in rows if r["report"] == k) for k in ("OK", "QUESTION", "NO_PLAN")}
    success = reports["OK"] if run else reports["OK"] + reports["QUESTION"]
    times = [r["time_s"] for r in rows]
    return {"configurations": n, "success": success, "reports": reports,
            "any_communication": sum(1 for r in rows if r["communication"]),
            "with": {c: sum(1 for r in rows if r[c]) for c in COMM_TYPES},
            "communication_median": statistics.median(r["communication"] for r in rows) if n else 0,
            "rounds_median": statistics.median(r["rounds"] for r in rows) if n else 0,
            "time_total": sum(times), "time_median": statistics.median(times) if n else 0.0,
            "time_max": max(times) if n else 0.0, "cpu_total": sum(r["cpu_s"] for r in rows)}


def summary(rows: list[dict], planners: tuple[str, ...], run: bool,
            wall: Optional[float] = None) -> str:
    """The table HATPEHDA's studies report, one column per planner."""
    per = {p: stats([r for r in rows if r["planner"] == p], run) for p in planners}
    n = next(iter(per.values()))["configurations"] if per else 0
    lines = [f"{n} configurations" + (f", {wall:.1f} s wall clock" if wall is not None else ""),
             f"{'':34}" + "".join(f"{p:>14}" for p in planners)]

    def row(label, fn):
        lines.append(f"{label:34}" + "".join(f"{fn(per[p]):>14}" for p in planners))

    def pct(x):
        return f"{100 * x / n:.1f}%" if n else "-"
    row("success (OK)" if run else "success (OK or QUESTION)", lambda s: pct(s["success"]))
    for rep in ("OK", "QUESTION", "NO_PLAN"):
        row(f"  {rep}", lambda s, rep=rep: pct(s["reports"][rep]))
    row("with a communication action", lambda s: pct(s["any_communication"]))
    for c in COMM_TYPES:
        row(f"  with {c}", lambda s, c=c: pct(s["with"][c]))
    row("communication actions, median", lambda s: f"{s['communication_median']:g}")
    if run:
        row("rounds, median", lambda s: f"{s['rounds_median']:g}")
    row("planning time, total", lambda s: f"{s['time_total']:.1f} s")
    row("planning time, median", lambda s: f"{s['time_median']:.3f} s")
    row("planning time, max", lambda s: f"{s['time_max']:.3f} s")
    row("planning CPU time, total", lambda s: f"{s['cpu_total']:.1f} s")
    if len(planners) == 2:
        d = disagreements(rows)
        lines.append(f"planners disagree on {len(d)} configuration(s)"
                     + (f": {d[:20]}{' ...' if len(d) > 20 else ''}" if d else ""))
    return "\n".join(lines)
