"""Planning configurations of a sweep: one warm program per process, kept across chunks.

A `SweepJob` says what to sweep (the scenario's paths, --costs, --task, the --vary file's
text) and how to plan (options, planner, --run). It is small and picklable: every process
that plans, the command's own or a worker (translator/sweep/engine.py), loads the scenario
and the --vary file itself (the parsed model comes from the private parse cache) and keeps a
`Planner` per job in `_PLANNERS`, so a worker that receives chunk after chunk of one sweep
plans them all with the same ground program.

The ASP planner grounds one program for every configuration of the sweep: the program of
`AspSession(base, options, variants)` where the variants are the scenario itself and each
alternative alone (1 + the number of alternatives, not the product). The initial values they
disagree on are externals; since no two entries set the same belief (vary.py), a
configuration's value of each such belief is the base's or that of the one chosen alternative
that sets it, so its externals are those atoms, switched on per configuration (`_select`).
Answers (--run) are the session's answer externals, switched off again after the
configuration; an answer the program cannot take (the session rebuilds itself without the
variants) makes the next configuration build the shared program anew.
"""

from __future__ import annotations

import hashlib
import pickle
import threading
import time
from dataclasses import dataclass
from typing import Optional

from ..model import Domain
from ..options import PlanOptions
from ..plan import PlanResult, value_to_json

COMM_TYPES = ("information", "contradiction", "question")


@dataclass(frozen=True)
class SweepJob:
    paths: tuple[str, ...]
    costs: Optional[str]
    task: Optional[str]
    vary_file: str
    vary_text: str
    options: PlanOptions
    planner: str                 # asp, procedural or both
    run: bool = False            # plan, ask, re-plan (driver.py) instead of one round
    max_rounds: int = 10

    @property
    def token(self) -> str:
        """The job's identity: a worker keeps one planner per token."""
        return hashlib.sha256(pickle.dumps(self)).hexdigest()[:16]

    def planners(self) -> tuple[str, ...]:
        return ("asp", "procedural") if self.planner == "both" else (self.planner,)


def load(job: SweepJob):
    """(base domain, VarySpec) of the job."""
    from ..frontend.load import load_scenario
    from .vary import parse_vary
    base, _warnings = load_scenario(job.paths, costs=job.costs, task=job.task)
    return base, parse_vary(job.vary_text, job.vary_file, base)


class Planner:
    """Plans configurations of one job; the ASP program is built at the first one."""

    def __init__(self, job: SweepJob):
        self.job = job
        self.base, self.spec = load(job)
        self.session = None
        self.base_atoms: dict = {}
        self.changed: dict = {}

    # ------------------------------------------------------------------ the shared program
    def _asp_session(self):
        if self.session is not None and self.session.variants:
            return self.session
        from ..asp.solve import AspSession
        import clingo
        spec, base = self.spec, self.base
        slots = [(None, None)] + [(i, j) for i, e in enumerate(spec.entries)
                                  for j in range(1, len(e.alternatives) + 1)]
        variants = []
        for i, j in slots:
            choices = tuple(j if n == i else 0 for n in range(len(spec.entries)))
            variants.append(spec.configuration(base, choices))
        session = AspSession(base, self.job.options, tuple(variants))

        def by_key(atoms):
            out: dict = {}
            for a in atoms:
                sym = clingo.parse_term(a)
                out.setdefault((str(sym.arguments[0]), str(sym.arguments[1])), []).append(a)
            return out
        ext = session.facts.variant_externals
        self.base_atoms = by_key(ext[0])
        self.changed = {}
        for n, (i, j) in enumerate(slots[1:], start=1):
            mine = by_key(ext[n])
            self.changed[(i, j)] = {k: v for k, v in mine.items() if sorted(v) != sorted(self.base_atoms.get(k, []))}
        self.session = session
        return session

    def _select(self, session, domain: Domain, choices) -> None:
        atoms = dict(self.base_atoms)
        for i, c in enumerate(choices):
            if c:
                atoms.update(self.changed[(i, c)])
        on = {a for v in atoms.values() for a in v}
        for a, sym in session._variant_syms.items():
            session.ctl.assign_external(sym, a in on)
        session.domain = domain
        session.original = domain     # what a rebuilding answer (AspSession._rebuild) starts from
        session.rounds = 0

    def _reset_answers(self, session) -> None:
        for ext in session.answers:
            session.ctl.assign_external(ext, False)
        session.answers = []
        session.told = []

    # ------------------------------------------------------------------ planning
    def plan(self, index: int) -> list[dict]:
        """The rows of configuration `index`, one per planner."""
        choices = self.spec.choices(index)
        domain = self.spec.configuration(self.base, choices)
        rows = []
        for name in self.job.planners():
            t0, c0 = time.perf_counter(), time.process_time()
            if name == "asp":
                session = self._asp_session()
                self._select(session, domain, choices)
                results = self._rounds(session, domain)
                if session.variants:
                    self._reset_answers(session)
            else:
                from ..driver import _ProceduralSession
                results = self._rounds(_ProceduralSession(domain, self.job.options), domain)
            seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
            rows.append(self._row(index, choices, name, results, seconds, cpu))
        return rows

    def _rounds(self, session, domain: Domain) -> list[PlanResult]:
        """One round, or with --run the rounds of driver.run_rounds: answers from the world
        block, until a plan, no plan, a question asked again, or the round limit."""
        from ..driver import world_value
        results = [session.solve()]
        asked = set()
        while self.job.run and results[-1].report == "QUESTION" and len(results) < self.job.max_rounds:
            q = results[-1].question
            if (q.entity, q.attribute) in asked:
                break
            asked.add((q.entity, q.attribute))
            session.answer(q.entity, q.attribute, world_value(domain, q.entity, q.attribute), q.agent)
            results.append(session.solve())
        return results

    def _row(self, index, choices, planner, results: list[PlanResult], seconds: float,
             cpu: float) -> dict:
        import json
        spec = self.spec
        last = results[-1]
        counts = {c: 0 for c in COMM_TYPES}
        for r in results:
            for p in r.primitives:
                if p.communication in counts:
                    counts[p.communication] += 1
        row = {"configuration": index, "planner": planner,
               "divergences": sum(1 for c in choices if c)}
        for e, c in zip(spec.entries, choices):
            row[e.target] = e.alternatives[c - 1].label if c else ""
        row["statements"] = "; ".join(e.statement(c) for e, c in zip(spec.entries, choices) if c)
        row["report"] = last.report
        row["first_report"] = results[0].report
        row["objective"] = json.dumps([[p, value_to_json(v)] for p, v in last.objective])
        row["optimal"] = bool(last.optimal)
        row["actions"] = len(last.primitives)
        row.update(counts)
        row["communication"] = sum(counts.values())
        row["rounds"] = len(results)
        row["time_s"] = round(seconds, 6)
        row["cpu_s"] = round(cpu, 6)
        return row


_PLANNERS: dict[str, Planner] = {}
_LOCK = threading.Lock()       # a worker of several threads plans one chunk at a time


def plan_chunk(job: SweepJob, indices) -> list[dict]:
    """The rows of the configurations `indices`, planned by this process's planner of `job`
    (built at its first chunk, kept for the next)."""
    with _LOCK:
        planner = _PLANNERS.get(job.token)
        if planner is None:
            _PLANNERS.clear()        # one sweep at a time per process: free the last one's
            planner = _PLANNERS[job.token] = Planner(job)
        rows = []
        for i in indices:
            rows += planner.plan(i)
        return rows
