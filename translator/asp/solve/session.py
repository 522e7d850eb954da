"""The clingo session of the ASP planner: one Control, its program parts ground as the horizon
grows, the externals that select the kind of solve, and one solve in the current mode.

`AspSession` keeps the ground program between the rounds of the question/answer driver: an
answer sets the externals `answer(V,Q,X)` and solves again without re-grounding; an answer the
program cannot take as an external builds the program again from the domain with the answer
added. The horizon strategy (which horizons, which solves, when the optimum is proven) is
horizon.py's; reading the best model back into a plan is decode.py's.
"""

from __future__ import annotations

import threading
import time
from fractions import Fraction
from typing import Any, Optional

import clingo

from ...model import Domain
from ...options import PlanOptions
from ...plan import PlanResult
from ...presentation.output import num, objective_text
from ...progress import Progress
from ..translate import Facts, Values, reify
from .. import prune
from ..ticks import SplitProgram
from . import program
from .decode import decode

# --------------------------------------------------------------------------- the session

class AspSession:
    """One ground program; solve, answer a question, solve again without re-grounding."""

    # seconds a time-limited solve waits past its deadline for the planning thread to stop
    # by itself (it checks the clock between grounding calls and solves) before it returns
    # the best plan so far without it (solve())
    GRACE = 0.2

    def __init__(self, domain: Domain, options: PlanOptions, variants: tuple = (),
                 started: Optional[float] = None):
        self.domain = domain
        self.options = options
        self.variants = tuple(variants)
        self.progress = Progress("asp", None)      # solve() makes each round's
        # --time-limit covers translation, grounding and solving: it counts from `started`
        # (a perf_counter time: the command line gives its own start) or from here, and a
        # session with a limit builds its program in solve(), on the planning thread
        self.started = time.perf_counter() if started is None else started
        self.abandoned = False       # a time-limited solve returned without its thread
        self._worker = None          # that thread, still ending its clingo call
        self._best_so_far = None     # the planning thread's best run and horizons (solve())
        self.original = domain       # the domain as given, before any answer (_rebuild)
        self.told: list = []         # the answers given, (entity, attribute, value, agent)
        self.rounds = 0
        self.rebuilt = False         # the program was built again since the last round
        self._built = False
        if options.time_limit is None:
            self._build()

    def __getattr__(self, name: str):
        """A program attribute (facts, ctl, ...) asked for before a time-limited session has
        built its program: build it now (once; a name still missing then is an error)."""
        if name.startswith("__") or "options" not in self.__dict__ or self.__dict__.get("_building"):
            raise AttributeError(name)
        self._build()
        return getattr(self, name)

    def _build(self, deadline: Optional[float] = None) -> None:
        """Translate and ground the base part (the rest is ground as the horizon grows)."""
        self._building = True
        options, domain = self.options, self.domain
        t0 = time.perf_counter()
        self.facts: Facts = reify(domain, options, self.variants)
        self.translate_s = time.perf_counter() - t0
        args = program.clasp_arguments(options)
        self.ctl = clingo.Control(args, logger=lambda code, msg: None)
        t0 = time.perf_counter()
        self.grounded = 0          # steps ground
        self.ground_s = 0.0
        if self._stop(deadline):
            return                 # past the limit already: solve() reports what it has
        self.ctl.add("base", [], self.facts.text)
        table = prune.statements(program.encodings_text())
        for (part, params), text in program.base_parts(table).items():
            self.ctl.add(part, list(params), text)
        self.ctl.ground([("base", [])])
        self.base_atoms = len(self.ctl.symbolic_atoms)
        self.plan_facts: Optional[program.PlanFacts] = None      # take_plan_facts()
        # the other parts only with the statements that can fire for these facts (prune.py)
        sa = self.ctl.symbolic_atoms
        possible = {(n, a) for n, a, _ in sa.signatures if next(iter(sa.by_signature(n, a)), None)}
        self.statements = program.live_statements(table, possible, self.facts.step_rules)
        for (part, params), text in program.later_parts(self.statements).items():
            self.ctl.add(part, list(params), text)
        self.ctl.add("step", ["k"], self.facts.step_rules)
        # the ticks from split_from on are ground with per-tick names (ticks.py)
        self.split: Optional[SplitProgram] = None
        self.split_from: Optional[int] = None
        self.horizons: set[int] = set()
        self._modes: dict[tuple[str, int], bool] = {}   # the mode externals as set (_assign)
        self.dead_after: Optional[int] = None   # no task list is possible after this tick
        self.ground_s = time.perf_counter() - t0
        self.answers: list[clingo.Symbol] = []
        self._variant_syms = {a: clingo.parse_term(a) for atoms in self.facts.variant_externals
                              for a in atoms}
        self._built = True

    def take_plan_facts(self) -> None:
        """Keep the domain's facts the plan's schedule program reads (decode.py), once, on the
        planning thread between two solves: a model decoded after the planning thread was
        abandoned (_so_far) must not read the Control that thread may still be using. Taken
        when the first model is found, so that a run without one does not pay for them
        (50 ms on the 16-tape clean-table)."""
        if self.plan_facts is None:
            self.plan_facts = program.schedule_facts(self.ctl.symbolic_atoms)

    def _stop(self, deadline: Optional[float]) -> bool:
        """Whether the planning thread stops here: its solve() returned without it, or the
        deadline is past."""
        return self.abandoned or (deadline is not None and time.perf_counter() >= deadline)

    # -- a belief sweep: one ground program, one variant at a time
    def select(self, i: int) -> None:
        """Plan the i-th variant next: its initial values (externals of the translator, asp/translate/state.py) on, every
        other variant's off. The ground program, and what later solves ground, is shared."""
        mine = set(self.facts.variant_externals[i])
        for a, sym in self._variant_syms.items():
            self.ctl.assign_external(sym, a in mine)
        self.domain = self.variants[i]
        self.rounds = 0

    # ticks ground by one ground() call. Each call costs more than its rules (the part's
    # rules are instantiated anew and index what is already ground), so a call per tick
    # paid that for every tick. The 16-tape clean-table, 48 ticks without per-tick names:
    # one call per tick 7.3 s, 4 ticks per call 2.9 s (14 atoms more of 215 k), all 48 in
    # one call 18 s (the grounder's fixpoint over so large a part). With per-tick names,
    # to 55 ticks: 5.3-6.2 s against 3.0-3.5 s (8 per call: 3.0-4.0 s); Rover p03 and
    # Transport pfile05 to 60 and 67 ticks 4.6-5.7 s against 3.1-4.0 s (8: 2.4-3.0 s);
    # ct5u (unordered roots) 1.7-2.0 s against 2.0-2.1 s, but 4-5 s with 8 per call.
    TICKS_PER_CALL = 4

    def _ground_to(self, h: int, deadline: Optional[float] = None) -> bool:
        """Ground step(1..h+1) and horizon(h); False when the deadline (a perf_counter
        time) is past between two calls. A call begun before it may end after it: solve()
        then returns without waiting for it. What is ground stays, and a later call goes on
        from there."""
        t0 = time.perf_counter()
        while self.grounded < h + 1:
            if self._stop(deadline):
                self.ground_s += time.perf_counter() - t0
                return False
            first = self.grounded + 1
            if self.split is None and self._tick_names_from(first, h):
                self.split, self.split_from = program.split_encodings(
                    self.facts, prune.program(self.statements)), first
            ks = range(first, min(h + 1, first + self.TICKS_PER_CALL - 1) + 1)
            if self.split is None:
                self.ctl.ground([("step", [clingo.Number(k)]) for k in ks])
            else:
                parts = []
                for k in ks:
                    text = self.split.step_text(k)
                    if k == self.split_from:
                        text = self.split.bridge(k) + text
                    self.ctl.add(f"step_{k}", ["k"], text)
                    parts.append((f"step_{k}", [clingo.Number(k)]))
                self.ctl.ground(parts)
            self.grounded = ks[-1]
            if self.progress.quiet_for_long() and self.grounded < h + 1:
                self.progress.say(f"horizon {h}: grounding, {self.grounded} of {h + 1} ticks ground")
            if self.dead_after is None:
                for k in ks:
                    if self.ctl.symbolic_atoms[clingo.Function("alive", [clingo.Number(k + 1)])] is None:
                        self.dead_after = k
                        break
        if h not in self.horizons:
            if self._stop(deadline):
                self.ground_s += time.perf_counter() - t0
                return False
            self.horizons.add(h)
            self.ctl.ground([("horizon", [clingo.Number(h)])])
        self.ground_s += time.perf_counter() - t0
        return True

    def _tick_names_from(self, k: int, h: int) -> bool:
        """Whether tick k and the ticks after it are ground with per-tick names (ticks.py).
        They pay where a tick derives many atoms and many ticks are ground: then each
        tick's rules would scan large domains. Measured (atoms per tick over
        the first 8 ticks, docs/architecture.md): faster from 1 k atoms per tick (Rover p04
        74 s to 42 s, Childsnack p04 36 s to 28.5 s, clean-table, Depots p02), slower below
        0.6 k (Towers, Blocksworld, Transport, Barman, Robot, Satellite, Rover p01), where
        the per-tick parts cost more than the scans they save; so from 0.9 k atoms per tick,
        after tick 8, once at least 20 ticks are to be ground."""
        first = self.options.tick_names
        if first is not None:
            return first > 0 and k >= first
        if h + 1 < 20 or k <= 8:
            return False
        return (len(self.ctl.symbolic_atoms) - self.base_atoms) / (k - 1) >= 900

    def _first_slice(self) -> float:
        """Seconds a --first complete solve below the last horizon gets (solve())."""
        return max(1.0, self.ground_s)

    def _set_mode(self, h: int, mode: str) -> None:
        for k in range(2, self.grounded + 2):
            self._assign("stop", k, mode == "complete" and k == h + 1)
            self._assign("trunc", k, mode == "trunc" and k == h + 1)
        for g in self.horizons:
            self._assign("cur", g, mode == "complete" and g == h)
            self._assign("hz", g, g == h)

    def _assign(self, name: str, n: int, value: bool) -> None:
        """Set the mode external name(n), unless it already has that value: each
        assign_external costs about 0.1 ms, and a solve again on a warm program (the
        planning service, a round after an answer) would otherwise set every one of them at
        each mode switch, several milliseconds of a solve of a few."""
        key = (name, n)
        if self._modes.get(key) is not value:
            self.ctl.assign_external(clingo.Function(name, [clingo.Number(n)]), value)
            self._modes[key] = value

    # -- answering (S12)
    def answer(self, entity: str, attr: Optional[str], value: Any, agent: str) -> None:
        """S12: myself's and `agent`'s initial value of (entity, attr) become `value` for the
        next solve. A variable myself did not know initially is an external of the ground
        program (no re-grounding); anything else (a value the translator did not foresee, a
        set value) rebuilds the program from the domain with the answer added."""
        self.told.append((entity, attr, value, agent))
        key = (entity, attr)
        f = self.facts
        vs = None
        if key in f.answerable and not isinstance(value, frozenset):
            vs = Values(f.ns).val(value)
        if vs is None or vs not in f.ansvals.get(key, {}):
            self._rebuild()
            return
        vsym = clingo.parse_term(f.answerable[key])
        ext = clingo.Function("answer", [vsym, clingo.String(agent), clingo.parse_term(vs)])
        self.ctl.assign_external(ext, True)
        self.answers.append(ext)

    def forget_answers(self) -> None:
        """Take back every answer given (S12), so that the next solve plans from the initial
        values again (translator/contingent.py plans each answer of a question in turn): each
        answer external is set false, in the same ground program. A program rebuilt for an
        answer that could not be an external (answer()) is built once more from the domain
        without the answers."""
        rebuilt_for_answers = self.domain is not self.original and not self.variants
        self.told = []
        if rebuilt_for_answers:
            self.domain = self.original
            self._built = False
            self.rebuilt = True
            if self.options.time_limit is None:
                self._build()
            return
        for ext in self.__dict__.get("answers", ()):
            self.ctl.assign_external(ext, False)
        if "answers" in self.__dict__:
            self.answers = []

    def _rebuild(self) -> None:
        """The program built again from the original domain with every answer so far as
        initial values of myself and of the agent asked (S12): at once without a time limit,
        else on the next solve()'s planning thread, as a new session builds it. A belief sweep's
        variants are not carried over: the answered domain is the one planned."""
        import dataclasses
        from ...model import InitialValue
        me = self.original.myself
        extra = tuple(InitialValue(e, a, who, "=", v)
                      for (e, a, v, ag) in self.told for who in (me, ag))
        self.domain = dataclasses.replace(self.original, initial=self.original.initial + extra)
        self.variants = ()
        self._built = False
        self.rebuilt = True
        if self.options.time_limit is None:
            self._build()

    # -- solving
    def _solve_once(self, deadline, h, complete=True, give_up=None) -> dict:
        """One optimization run in the current mode: the best model's symbols and cost. At
        `give_up` (a perf_counter time) the run stops whatever it has ("gave_up"). The
        complete solve's models go to the progress lines (always with --time-limit)."""
        best: dict[str, Any] = {"models": 0, "finished": True, "gave_up": False}
        progress = self.progress
        floor = self.facts.cost_floor if complete else None
        every_model = complete and self.options.time_limit is not None

        def on_model(m: clingo.Model):
            best["models"] += 1
            best["symbols"] = m.symbols(shown=True)
            best["cost"] = dict(zip(m.priority, m.cost))
            best["proven"] = m.optimality_proven
            if complete:
                progress.say(f"horizon {h}: model {best['models']}, {self._cost_text(best['cost'])}",
                             always=every_model)
            # a complete plan at the translator's cost floor: nothing anywhere costs less,
            # so the search stops here, proven (only the actions' costs are in the objective)
            if floor is not None and best["cost"].get(1, 0) == floor and \
                    all(c == 0 for p, c in best["cost"].items() if p != 1):
                best["at_floor"] = True
                best["proven"] = True
                return False
            return True

        if deadline is not None or give_up is not None or progress.on:
            # anytime: stop at the deadline, with the best plan so far or none (then NO_PLAN
            # with optimal false, as the procedural planner: a limit, not a proof)
            with self.ctl.solve(on_model=on_model, async_=True) as handle:
                while True:
                    now = time.perf_counter()
                    if give_up is not None and now >= give_up:
                        handle.cancel()
                        best["gave_up"] = True
                        break
                    if handle.wait(0.05 if deadline is None else max(0.0, min(0.05, deadline - now))):
                        break
                    if progress.quiet_for_long():
                        if complete:
                            so_far = self._cost_text(best["cost"]) if "cost" in best else "none"
                            progress.say(f"horizon {h}: still searching plans within {h} "
                                         f"ticks; the best so far: {so_far}")
                        else:
                            progress.say(f"horizon {h}: still searching branches running "
                                         f"past {h} ticks")
                    now = time.perf_counter()
                    if deadline is not None and now >= deadline:
                        handle.cancel()
                        best["finished"] = False
                        break
                res = handle.get()
        else:
            res = self.ctl.solve(on_model=on_model)
        best["exhausted"] = bool(res.exhausted)
        best["sat"] = bool(res.satisfiable)
        if best["gave_up"] and (res.exhausted or best["models"]):
            best["gave_up"] = False      # it had finished (or found its model) all the same
        return best

    # ----------------------------------------------------------------- progress lines

    def _cost_text(self, cost: dict) -> str:
        """A model's cost levels in the user's units: a question's cost, or a plan's
        objective (objective.lp: level top+1 marks a question, level top holds its cost)."""
        top, unit = self.facts.top, self.facts.unit
        if cost.get(top + 1, 0):
            return f"a question of cost {num(Fraction(cost.get(top, 0), unit))}"
        levels = [(p, Fraction(c, unit)) for p, c in sorted(cost.items(), reverse=True) if p < top]
        return f"a plan of objective {objective_text(levels or [(1, 0)])}"

    def _conflicts(self) -> str:
        st = self.ctl.statistics
        return (f"{int(st['problem']['lp']['atoms'])} atoms, "
                f"{int(st['solving']['solvers']['conflicts'])} conflicts")

    def _complete_text(self, run: dict, h: int) -> str:
        if not run["finished"]:
            found = self._cost_text(run["cost"]) if "symbols" in run else "nothing"
            return f"stopped at the time limit; best within {h} ticks: {found}"
        if run["gave_up"] and "symbols" not in run:
            return f"no plan found within {h} ticks in the slice ({self._conflicts()})"
        if "symbols" not in run:
            return f"no plan within {h} ticks ({self._conflicts()})"
        return f"best within {h} ticks: {self._cost_text(run['cost'])} ({self._conflicts()})"

    def _proof_text(self, tr: dict, h: int, best, cost_matters: bool) -> str:
        if tr["gave_up"]:
            return f"undecided whether a branch runs past {h} ticks; the horizon grows"
        if not tr["finished"]:
            return "proof stopped at the time limit"
        if not tr["sat"]:
            what = f"running past {h} ticks costs less" if cost_matters else f"runs past {h} ticks"
            return f"no branch {what} ({self._conflicts()})"
        if cost_matters and geq(tr["cost"], best["cost"]):
            return f"every branch running past {h} ticks costs as much or more ({self._conflicts()})"
        return f"a branch runs past {h} ticks{' and may cost less' if cost_matters else ''} ({self._conflicts()})"

    def solve(self) -> PlanResult:
        """One round: the optimal plan, or with --time-limit the best found in the limit
        (counted from the session's creation in the first round: translation and grounding
        are in it). A time-limited round plans on a thread of its own; if that thread has
        not stopped by itself GRACE seconds past the deadline (a grounding call or a solve's
        preparation that clingo cannot interrupt), the round returns the best plan it had,
        optimal false, and the thread ends its call and stops on its own."""
        opts = self.options
        if opts.time_limit is None:
            return self._solve(None)
        if self._worker is not None:
            self._worker.join()          # the last round's thread, ending its clingo call
            self._worker = None
            self.abandoned = False
        # the first build counts from the session's start; a later one (after an answer
        # the program could not take, _rebuild) from this round's
        first = not self.__dict__.get("_built") and not self.rebuilt
        deadline = (self.started if first else time.perf_counter()) + opts.time_limit
        box: dict[str, Any] = {}

        def work() -> None:
            try:
                if not self.__dict__.get("_built"):
                    self._build(deadline)
                box["result"] = self._solve(deadline) if self.__dict__.get("_built") else None
            except BaseException as err:      # handed to the caller's thread
                box["error"] = err

        self._best_so_far = None
        worker = threading.Thread(target=work, name="hatp-asp-plan", daemon=True)
        worker.start()
        # (a limit beyond what a wait can take, 1e300 s, waits as long as one can)
        worker.join(min(max(0.0, deadline - time.perf_counter()) + self.GRACE, threading.TIMEOUT_MAX))
        if not worker.is_alive():
            if "error" in box:
                raise box["error"]
            if box.get("result") is not None:
                return box["result"]
        else:
            self.abandoned = True
            self._worker = worker
            ctl = self.__dict__.get("ctl")
            if ctl is not None:
                ctl.interrupt()
        return self._so_far()

    def _so_far(self) -> PlanResult:
        """The result of a round stopped at the limit outside _solve: the best plan the
        planning thread had found (optimal false), or NO_PLAN (optimal false)."""
        d = self.__dict__
        stats = {"ground_s": round(d.get("ground_s", 0.0), 4),
                 "translate_s": round(d.get("translate_s", 0.0), 4),
                 "stopped": "time limit"}
        got = self._best_so_far
        stats["horizons"] = list(got[1]) if got is not None else []
        stats["models"] = got[0].get("models", 0) if got is not None else 0
        if got is None or "symbols" not in got[0]:
            return PlanResult(report="NO_PLAN", planner="asp", optimal=False, stats=stats)
        result = decode(self.domain, self.facts, got[0]["symbols"], got[0]["cost"], self.plan_facts)
        result.optimal = False
        result.stats = stats
        return result

    def _solve(self, deadline: Optional[float]) -> PlanResult:
        """One round of the horizon strategy (horizon.py) on the program of this planning session."""
        from .horizon import HorizonSearch
        return HorizonSearch(self, deadline).result()


def solve(domain: Domain, options: PlanOptions) -> PlanResult:
    return AspSession(domain, options).solve()

