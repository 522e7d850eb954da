"""`hatp sweep`, the command's body (cli.py parses the options): which configurations, where
they are planned, what is printed and written."""

from __future__ import annotations

import os
import random
import sys
import time
from typing import Callable, Optional

from ..model import Domain
from ..options import PlanOptions
from . import engine, results
from .vary import VarySpec, parse_vary, read_vary_text
from .worker import SweepJob


def selected(spec: VarySpec, sample: Optional[int], seed: int) -> list[int]:
    """Every configuration, or `sample` of them drawn with `seed` (sorted; all of them when
    the sample is as large as the sweep)."""
    total = spec.total
    if sample is None or sample >= total:
        return list(range(total))
    return sorted(random.Random(seed).sample(range(total), sample))


class Bar:
    """A progress bar on stderr, drawn only when stderr is a terminal."""

    def __init__(self, total: int, stream=None):
        self.stream = stream or sys.stderr
        self.on = self.stream.isatty()
        self.total, self.done = total, 0
        self.start = time.perf_counter()
        self.last = 0.0

    def advance(self, n: int) -> None:
        self.done += n
        now = time.perf_counter()
        if not self.on or (now - self.last < 0.1 and self.done < self.total):
            return
        self.last = now
        width = 30
        full = width * self.done // max(1, self.total)
        self.stream.write(f"\rsweep [{'#' * full}{'.' * (width - full)}] {self.done}/{self.total} "
                          f"configurations, {now - self.start:.1f} s")
        self.stream.flush()

    def end(self) -> None:
        if self.on:
            self.stream.write("\n")
            self.stream.flush()


def execution_for(jobs: int, dask: Optional[str]):
    if dask is not None:
        return engine.Dask(dask, jobs if jobs > 1 else (os.cpu_count() or 2))
    if jobs > 1:
        return engine.LocalProcesses(jobs)
    return engine.Serial()


def sweep(base: Domain, paths, costs, task, vary_path: str, options: PlanOptions, planner: str,
          run: bool, max_rounds: int, sample: Optional[int], seed: int, jobs: int,
          dask: Optional[str], chunk: Optional[int], out: Optional[str],
          echo: Callable[[str], None]) -> int:
    """Plan the configurations, print the summary, write the files; the exit code (1 when
    the planners disagree on a configuration)."""
    text = read_vary_text(vary_path)
    spec = parse_vary(text, vary_path, base)
    job = SweepJob(tuple(paths), costs, task, vary_path, text, options, planner, run, max_rounds)
    indices = selected(spec, sample, seed)
    if out is not None:
        os.makedirs(out, exist_ok=True)
    started = time.perf_counter()          # the wall clock includes starting the workers
    execution = execution_for(jobs, dask)
    echo(f"{len(spec.entries)} varied beliefs, {spec.total} configurations"
         + (f", {len(indices)} sampled (seed {seed})" if len(indices) < spec.total else ""))
    bar = Bar(len(indices))
    try:
        rows = engine.run_sweep(job, indices, execution, chunk,
                                on_chunk=lambda n, _rows: bar.advance(n))
    finally:
        execution.close()
        bar.end()
    wall = time.perf_counter() - started
    text = results.summary(rows, job.planners(), run, wall)
    echo(text)
    if out is not None:
        cols = results.columns([e.target for e in spec.entries])
        results.write_csv(rows, os.path.join(out, "results.csv"), cols)
        written = [os.path.join(out, "results.csv")]
        if results.write_parquet(rows, os.path.join(out, "results.parquet"), cols):
            written.append(os.path.join(out, "results.parquet"))
        with open(os.path.join(out, "summary.txt"), "w", encoding="utf-8") as fh:
            fh.write(text + "\n")
        written.append(os.path.join(out, "summary.txt"))
        from .plots import write_plots
        written += write_plots(rows, job.planners(), out)
        echo("wrote " + ", ".join(written))
    return 1 if results.disagreements(rows) else 0
