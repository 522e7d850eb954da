"""Where the chunks of a sweep are planned: this process, local processes, or a Dask cluster.

The configurations are cut into chunks (consecutive indices); each chunk is one task, and
every process keeps its warm program across the chunks it receives (worker.plan_chunk). The
rows are collected per chunk and each chunk is taken once, so a chunk planned twice (a worker
that died after it started) is never counted twice, and the rows come out sorted by
configuration whatever the order the chunks finished in.

* `Serial()`: this process, chunk after chunk.
* `LocalProcesses(n)`: n processes of concurrent.futures (started with `spawn`, so each
  imports the code this process imported, from the same sys.path). A process that dies
  breaks the pool: the chunks that had not come back are submitted again to a new pool, at
  most `RETRIES` times each.
* `Dask(address)`: a Dask distributed scheduler (`Client(address)`), or `Dask("local", n)`,
  a LocalCluster of n worker processes of one thread each, with its scratch directory in a
  new private temporary directory and the workers' profiler and GIL monitor off. Dask reschedules the tasks of a worker that dies
  (distributed.scheduler.allowed-failures); the workers of a remote cluster need hatp-asp
  installed and the scenario files at the same paths.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from typing import Callable, Optional

from .worker import SweepJob, plan_chunk

class EngineError(Exception):
    """The execution cannot start (no distributed package, no scheduler at the address):
    an error of the --dask option."""


OnChunk = Callable[[int, list], None]      # (configurations in the chunk, its rows)
RETRIES = 3


def chunks(indices: list[int], workers: int, size: Optional[int] = None) -> list[list[int]]:
    """Consecutive runs of `indices`: `size` each, or by default about eight per worker (so
    that a slow chunk does not leave the others idle), at most 32 configurations."""
    if size is None:
        size = max(1, min(32, math.ceil(len(indices) / (8 * max(1, workers)))))
    return [indices[i:i + size] for i in range(0, len(indices), size)]


class Serial:
    workers = 1

    def run(self, job: SweepJob, parts: list[list[int]], on_chunk: OnChunk) -> dict[int, list]:
        out = {}
        for n, part in enumerate(parts):
            out[n] = plan_chunk(job, part)
            on_chunk(len(part), out[n])
        return out

    def worker_pids(self) -> list[int]:
        return [os.getpid()]

    def close(self) -> None:
        pass


class LocalProcesses:
    def __init__(self, workers: int):
        self.workers = workers
        self.pool = None

    def _new_pool(self):
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor
        self.pool = ProcessPoolExecutor(self.workers, mp_context=multiprocessing.get_context("spawn"))

    def run(self, job: SweepJob, parts: list[list[int]], on_chunk: OnChunk) -> dict[int, list]:
        from concurrent.futures import FIRST_COMPLETED, wait
        from concurrent.futures.process import BrokenProcessPool
        out: dict[int, list] = {}
        tries = {n: 0 for n in range(len(parts))}
        while len(out) < len(parts):
            self._new_pool()
            pending = {}
            for n, part in enumerate(parts):
                if n not in out:
                    tries[n] += 1
                    if tries[n] > RETRIES + 1:
                        raise RuntimeError(f"a chunk of the sweep failed {RETRIES + 1} times: its "
                                           f"worker process died each time")
                    pending[self.pool.submit(plan_chunk, job, part)] = n
            broken = False
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    n = pending.pop(f)
                    try:
                        rows = f.result()
                    except BrokenProcessPool:
                        broken = True
                        continue
                    if n not in out:
                        out[n] = rows
                        on_chunk(len(parts[n]), rows)
            self.pool.shutdown(wait=True, cancel_futures=True)
            self.pool = None
            if not broken:
                break
        return out

    def worker_pids(self) -> list[int]:
        pool = self.pool
        return [] if pool is None else list((getattr(pool, "_processes", None) or {}).keys())

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
            self.pool = None


class Dask:
    def __init__(self, address: str, workers: int = 2):
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise EngineError("--dask needs dask's distributed package: pip install "
                              "'hatp-asp[sweep]'") from None
        import logging
        from distributed import Client, LocalCluster
        self.cluster = None
        self.scratch = None
        if address == "local":
            import dask
            # the workers' statistical profiler (every 10 ms) and GIL monitor (every 1 ms)
            # take CPU from the planner in each worker process; the nannies pass this
            # configuration on to the workers they start
            dask.config.set({"distributed.worker.profile.enabled": False,
                             "distributed.admin.system-monitor.gil.enabled": False})
            self.scratch = tempfile.mkdtemp(prefix="hatp-sweep-dask-")     # mode 0700, ours
            self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                        dashboard_address=None, local_directory=self.scratch,
                                        silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
        else:
            try:
                self.client = Client(address, timeout=10)
            except (OSError, TimeoutError, ValueError) as err:
                raise EngineError(f"cannot reach the Dask scheduler {address}: {err}") from None
        self.workers = max(1, len(self.client.scheduler_info().get("workers", {})) or workers)

    def run(self, job: SweepJob, parts: list[list[int]], on_chunk: OnChunk) -> dict[int, list]:
        from distributed import as_completed
        token = job.token
        futures = {self.client.submit(plan_chunk, job, part, key=f"hatp-sweep-{token}-{n}",
                                      pure=False): n for n, part in enumerate(parts)}
        out: dict[int, list] = {}
        for f in as_completed(list(futures)):
            n = futures[f]
            rows = f.result()         # a task that failed on every retry raises (KilledWorker)
            if n not in out:
                out[n] = rows
                on_chunk(len(parts[n]), rows)
            f.release()
        return out

    def worker_pids(self) -> list[int]:
        return list(self.client.run(os.getpid).values())

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        if self.scratch is not None:
            shutil.rmtree(self.scratch, ignore_errors=True)


def run_sweep(job: SweepJob, indices: list[int], execution, chunk: Optional[int] = None,
              on_chunk: Optional[OnChunk] = None) -> list[dict]:
    """Every row of the configurations `indices`, sorted by configuration (then planner, in
    the job's order)."""
    parts = chunks(list(indices), execution.workers, chunk)
    out = execution.run(job, parts, on_chunk or (lambda n, rows: None))
    order = {p: i for i, p in enumerate(job.planners())}
    rows = [r for n in sorted(out) for r in out[n]]
    rows.sort(key=lambda r: (r["configuration"], order[r["planner"]]))
    return rows
