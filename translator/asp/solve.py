"""Grounding, solving and reading a model back (the ASP planner).

`solve(domain, options)` grounds the facts of translator/asp/facts.py with the fixed encodings
of encodings/*.lp once, solves (optimization; first model; anytime with a time limit), and turns
the best model into a PlanResult. `AspSession` keeps the ground program between the rounds of
the question/answer driver: an answer sets the externals `answer(V,Q,X)` and solves again
without re-grounding.

Decoding is bookkeeping, not planning: the model gives the events of each tick (which
decomposition and linearization, which action, the question); Python replays the task list to
name the tree nodes canonically (plan.py), and derives causal links, precedence and the
schedule (S19-S21) from the reads and writes the model reports for each action.
"""

from __future__ import annotations

import importlib.resources
import os
import re
import threading
import time
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional, Union

import clingo

from ..errors import HatpError
from ..model import Pos
from ..model import AGENT, KNOWN, UNKNOWN, AttrName, Domain, StrVal, EffortBalancing, WastedTime, IntricateLinks, UndesirableState, UndesirableSequence
from ..options import PlanOptions
from ..plan import Compound, Link, PlanResult, Primitive, Question
from ..presentation.output import num, objective_text
from ..progress import Progress
from .translate import Facts, reify, q
from . import disk_cache, prune, reasons
from .ticks import SplitProgram, split_program

if TYPE_CHECKING:
    from importlib.resources.abc import Traversable

MANIFEST = "hatp.lp"      # names the encodings, in order, with #include lines
_INCLUDE = re.compile(r'#include\s+"([A-Za-z0-9_]+\.lp)"\s*\.\s*(%.*)?')
# a directory to read the encodings from instead of the package's (bench/tightness.py points
# it at another version of them); None: encodings_dir()
ENC_DIR: Optional[str] = None
_ENCODINGS_TEXT: dict = {}


def encodings_dir() -> Union[Path, Traversable]:
    """Where the encodings are: inside the installed package (the wheel holds encodings/*.lp
    as translator/encodings/, pyproject.toml), else in the source checkout the package lies
    in (`python3 cli.py`, `pip install -e .`), whose encodings/ is beside translator/. An
    installation without them gets the package's place, where reading them fails."""
    if ENC_DIR is not None:
        return Path(ENC_DIR)
    installed = importlib.resources.files("translator") / "encodings"
    if installed.is_dir():
        return installed
    checkout = Path(__file__).resolve().parent.parent.parent
    if (checkout / "pyproject.toml").is_file() and (checkout / "encodings").is_dir():
        return checkout / "encodings"
    return installed


def encoding_names() -> list[tuple[str, Pos]]:
    """The encodings the manifest includes, in its order, each with the position of its
    #include line (where a missing file is reported). An unreadable manifest, a line
    that is neither a comment nor an #include of a file of the directory, or no include at
    all is an error: the planner never grounds a partial program."""
    where = encodings_dir()
    manifest = f"{where}/{MANIFEST}"
    text = _read(where / MANIFEST, Pos(manifest, 1, 1))
    names = []
    for n, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if not stripped or stripped.startswith("%"):
            continue
        m = _INCLUDE.fullmatch(stripped)
        if m is None:
            raise HatpError(Pos(manifest, n, line.find(stripped) + 1),
                            'the encodings manifest holds only comments and lines #include "NAME.lp".')
        names.append((m.group(1), Pos(manifest, n, line.find(stripped) + 1)))
    if not names:
        raise HatpError(Pos(manifest, 1, 1), "the encodings manifest includes no encoding")
    return names


def _read(resource, pos: Pos) -> str:
    try:
        return resource.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        raise HatpError(pos, f"cannot read the encoding {resource}: {reason} "
                             "(the installation is incomplete)") from None


def encodings_text() -> str:
    """The encodings the manifest names, concatenated in its order, each after a comment line
    naming it (prune.py reads the statements from this text; `hatp translate` prints it).
    Read once per process and directory."""
    where = encodings_dir()
    text = _ENCODINGS_TEXT.get(str(where))
    if text is None:
        text = "\n".join(f"% ---- encodings/{name}\n" + _read(where / name, pos)
                         for name, pos in encoding_names())
        _ENCODINGS_TEXT[str(where)] = text
    return text


_SPLIT_CACHE: dict = {}


def split_encodings(facts: Facts, encodings: Optional[str] = None) -> SplitProgram:
    """The encodings (by default as written; the session gives those it grounds, prune.py)
    and the facts' step rules with per-tick predicate names (ticks.py).
    Rewriting takes about 0.7 s, so the result is kept per process and in the temporary
    directory (as lark keeps its parser), keyed by the hash of the text and of ticks.py."""
    text = ("#program step(k).\n" + facts.step_rules + "\n"
            + (encodings_text() if encodings is None else encodings))
    sp = _SPLIT_CACHE.get(text)
    if sp is None:
        from . import ticks
        sp = disk_cache.cached(
            "ticks", ticks.__file__, text, split_program,
            lambda sp: {"step": sp.step_template,
                        "split": [[n, a, i] for (n, a), i in sp.split.items()],
                        "low": sp.low, "high": sp.high},
            lambda d: SplitProgram(d["step"], {(n, a): i for n, a, i in d["split"]},
                                   d["low"], d["high"]))
        _SPLIT_CACHE[text] = sp
    # the facts define no tick predicate (tests/asp/test_ticks.py checks it on every scenario)
    return sp


# The first lines of `hatp translate`: how the planner solves the program it prints
MULTI_SHOT_NOTE = """\
% A multi-shot program (docs/architecture.md, "How the ASP planner finds and proves the
% optimum"): the planner grounds #program base, then step(k) for k = 1, 2, ... and horizon(h),
% and at each horizon h solves twice, with the external stop(h+1) (the best branch finished
% within h ticks) and with trunc(h+1) (a branch still running after h ticks: the optimality
% proof), deepening h until no such branch can cost less. clingo run on this text alone grounds
% base only; the encodings' manifest is encodings/hatp.lp.
"""


def program_text(domain: Domain, options: PlanOptions) -> str:
    """Facts and encodings, as one clingo program. solve.py grounds `base`, then `step(k)`
    for k = 1, 2, ... up to the horizon h + 1 and `horizon(h)`, solving with the externals
    stop(h+1) (a finished branch) and trunc(h+1) (the optimality proof), deepening h."""
    facts = reify(domain, options)
    return (MULTI_SHOT_NOTE + "% ---- facts (translator/asp/facts.py)\n#program base.\n" + facts.text
            + "#program step(k).\n" + facts.step_rules + "\n" + encodings_text()
            + f"\n% horizon bound of the translator: {facts.horizon} ticks\n")


# --------------------------------------------------------------------------- values back

def sym_value(s: clingo.Symbol, ns: int) -> Any:
    if s.type == clingo.SymbolType.String:
        return s.string
    if s.type == clingo.SymbolType.Number:
        return s.number
    if s.name == "null":
        return None
    if s.name == "unknown":
        return UNKNOWN
    if s.name == "known":
        return KNOWN
    if s.name == "true":
        return True
    if s.name == "false":
        return False
    if s.name == "num":
        v = Fraction(s.arguments[0].number, ns)
        return int(v) if v.denominator == 1 else v
    if s.name == "s":
        return StrVal(s.arguments[0].string)
    if s.name == "attr":
        return AttrName(s.arguments[0].string)
    return str(s)


def var_name(v: clingo.Symbol, agent: Optional[str] = None) -> str:
    e, a = v.arguments[0].string, v.arguments[1].string
    return f"{e}.{a}" if agent is None else f"{e}({agent}).{a}"


def _num(x: Fraction):
    x = Fraction(x)
    return int(x) if x.denominator == 1 else x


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
        # --no-init-moms: clasp otherwise gives every variable an initial score from its
        # binary implications (MOMS); without that initialisation the 16-tape clean-table's
        # search takes half the time and Rover p04's preparation at 102 ticks a fifth less,
        # the IPC coverage unchanged
        args = ["--opt-mode=opt", "--heuristic=Domain", "--no-init-moms", "-W", "none"]
        if options.threads and options.threads > 1:
            args += ["-t", str(options.threads)]
        if options.first:
            args += ["--models=1"]
        else:
            args += ["--models=0"]
        self.ctl = clingo.Control(args, logger=lambda code, msg: None)
        t0 = time.perf_counter()
        self.grounded = 0          # steps ground
        self.ground_s = 0.0
        self.rounds = 0
        if self._stop(deadline):
            return                 # past the limit already: solve() reports what it has
        self.ctl.add("base", [], self.facts.text)
        table = prune.statements(encodings_text())
        for (part, params), text in prune.by_part(table, ("base",)).items():
            self.ctl.add(part, list(params), text)
        self.ctl.ground([("base", [])])
        self.base_atoms = len(self.ctl.symbolic_atoms)
        # the other parts only with the statements that can fire for these facts (prune.py)
        sa = self.ctl.symbolic_atoms
        possible = {(n, a) for n, a, _ in sa.signatures if next(iter(sa.by_signature(n, a)), None)}
        extra = prune.read_statements("#program step(k).\n" + self.facts.step_rules)
        possible.update(g for s in extra for g in s.gives)
        self.statements = prune.live(table, possible)
        for (part, params), text in prune.by_part(
                [s for s in self.statements if s.part != "base"]).items():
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
        self.rounds = 0
        self.told: list = []
        self.original = domain
        self.rebuilt = False
        self._variant_syms = {a: clingo.parse_term(a) for atoms in self.facts.variant_externals
                              for a in atoms}
        self._built = True

    def _stop(self, deadline: Optional[float]) -> bool:
        """Whether the planning thread stops here: its solve() returned without it, or the
        deadline is past."""
        return self.abandoned or (deadline is not None and time.perf_counter() >= deadline)

    # -- a belief sweep: one ground program, one variant at a time
    def select(self, i: int) -> None:
        """Plan the i-th variant next: its initial values (externals of facts.py) on, every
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
                self.split, self.split_from = split_encodings(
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
            from .translate import Values as Reifier
            vs = Reifier.val(_ValProxy(f.ns), value)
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
        if self.__dict__.get("_built") and self.domain is not self.original and not self.variants:
            self.__init__(self.original, self.options)
            self.rebuilt = True
            return
        for ext in self.__dict__.get("answers", ()):
            self.ctl.assign_external(ext, False)
        if "answers" in self.__dict__:
            self.answers = []
            self.told = []

    def _rebuild(self) -> None:
        import dataclasses
        from ..model import InitialValue
        extra = []
        for (e, a, v, ag) in self.told:
            me = self.original.myself
            for who in (me, ag):
                extra.append(InitialValue(e, a, who, "=", v))
        domain = dataclasses.replace(self.original, initial=self.original.initial + tuple(extra))
        told, rounds, orig = self.told, self.rounds, self.original
        self.__init__(domain, self.options)
        self.original = orig
        self.told, self.rounds = told, rounds
        self.rebuilt = True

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
        if cost_matters and _geq(tr["cost"], best["cost"]):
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
        first = not self.__dict__.get("_built")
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
        result = decode(self.domain, self.facts, got[0]["symbols"])
        result.optimal = False
        result.stats = stats
        return result

    def _solve(self, deadline: Optional[float]) -> PlanResult:
        opts = self.options
        self.rounds += 1
        start = time.perf_counter()
        self.progress = Progress("asp", opts.progress, start=start)
        ground0 = 0.0 if self.rebuilt else self.ground_s
        self.rebuilt = False
        H = self.facts.horizon
        h = min(self.facts.min_ticks, H)
        models = 0
        best = None
        optimal = False
        solve_s = 0.0
        horizons = []
        unsliced = None
        while True:
            if deadline is not None and time.perf_counter() >= deadline:
                optimal = False      # no larger horizon is ground past the limit
                break
            if not self._ground_to(h, deadline):
                optimal = False
                break
            if self.dead_after is not None and h > self.dead_after:
                h = self.dead_after
                if not self._ground_to(h, deadline):
                    optimal = False
                    break
            horizons.append(h)
            self._set_mode(h, "complete")
            t0 = time.perf_counter()
            # --first below the last horizon: a horizon without a plan can take far longer to
            # refute than a larger one takes to give a plan (Transport pfile05: 67 ticks
            # refuted in 63 s, a plan at 100 ticks in 5 s), and every plan within h ticks is
            # also one within more. So the complete solve gets a slice (the grounding time so
            # far, at least 1 s); undecided, the horizon grows as if it had no plan, unless no
            # branch runs past h: then it is solved again without a slice.
            last = h >= H or (self.dead_after is not None and h >= self.dead_after)
            sliced = opts.first and not last and h != unsliced
            give_up = t0 + self._first_slice() if sliced else None
            run = self._solve_once(deadline, h, give_up=give_up)
            undecided = run["gave_up"] and "symbols" not in run
            complete_s = time.perf_counter() - t0
            if self.progress.on:        # the text reads the solver's statistics: only if due
                self.progress.say(f"horizon {h}: {self._complete_text(run, h)}")
            solve_s += complete_s
            models += run["models"]
            if "symbols" in run:
                best = run
                self._best_so_far = (best, tuple(horizons))
            if not run["finished"]:
                optimal = False
                break
            if run.get("at_floor"):
                # the plan costs the translator's floor: optimal, whatever lies beyond h
                optimal = True
                break
            is_question = best is not None and _asked(best)
            at_cap = h >= H and (self.dead_after is None or self.dead_after > H) and not self.facts.horizon_exact
            if best is not None and opts.first and not is_question:
                optimal = bool(best.get("proven")) and ((h >= H and not at_cap) or (self.dead_after is not None and h >= self.dead_after))
                break
            if (h >= H or (self.dead_after is not None and h >= self.dead_after)) and not at_cap:
                # no branch runs past h: the search is complete (NO_PLAN is then proven too)
                optimal = run["exhausted"] and (best is None or not opts.first)
                break
            # the optimality proof: every branch still running after h costs at least ...
            self._set_mode(h, "trunc")
            t0 = time.perf_counter()
            # without a plan to compare against (none yet, or --first), only whether such a
            # branch exists matters: a satisfiability question, not an optimization. Below the
            # cap it gets as long as the complete solve took (at least 0.5 s): giving up only
            # means that a branch may still run, so the horizon grows as if one did
            cost_matters = best is not None and not is_question and not opts.first
            give_up = None if cost_matters or at_cap else t0 + max(0.5, complete_s)
            conf = self.ctl.configuration.solve
            # with a plan to beat and one level of cost, whether a branch costs less is one
            # model within the bound below the plan's, not the cheapest branch (the proof
            # compares the two: the same answer). Otherwise the cheapest branch is sought.
            below = _below(best) if cost_matters else None
            if not cost_matters:
                conf.models, conf.opt_mode = "1", "ignore"
            elif below is not None:
                conf.models, conf.opt_mode = "1", f"opt,{below}"
            try:
                tr = self._solve_once(deadline, h, complete=False, give_up=give_up)
            finally:
                conf.models, conf.opt_mode = ("1" if opts.first else "0"), "opt"
            solve_s += time.perf_counter() - t0
            models += tr["models"]
            if self.progress.on:
                self.progress.say(f"horizon {h}: {self._proof_text(tr, h, best, cost_matters)}")
            if tr["gave_up"]:
                h = _next_horizon(h, H)
                continue
            if not tr["finished"]:
                optimal = False
                break
            if not tr["sat"]:
                if undecided:
                    unsliced = h
                    continue
                optimal = run["exhausted"] and (best is None or not opts.first)
                break
            if cost_matters and below is None and _geq(tr["cost"], best["cost"]):
                optimal = run["exhausted"] and not opts.first
                break
            if at_cap:
                # a branch runs past the capped horizon and may do better: it was cut, no proof
                optimal = False
                break
            # the estimate only where the optimum is sought: with --first, smaller steps are
            # more slices that run out (whole IPC side by side: Blocksworld p02 lost, 30-60 %
            # more memory in Transport), and a plan is as good past the horizon it needs
            h = _next_horizon(h, H, None if opts.first else _estimate(tr, h, self.facts.min_ticks))
        st = self.ctl.statistics
        stats = {
            "ground_s": round(self.ground_s - ground0, 4),
            "solve_s": round(solve_s, 4),
            "translate_s": round(self.translate_s, 4) if self.rounds == 1 else 0.0,
            "atoms": int(st["problem"]["lp"]["atoms"]),
            "rules": int(st["problem"]["lp"]["rules"]),
            "models": models,
            "horizons": horizons,
        }
        if self.rounds > 1:
            stats["resolve_s"] = round(time.perf_counter() - start, 4)
        if best is None:
            return PlanResult(report="NO_PLAN", planner="asp", optimal=optimal, stats=stats)
        result = decode(self.domain, self.facts, best["symbols"])
        result.optimal = optimal
        result.stats = stats
        return result


def _next_horizon(h: int, H: int, estimate: Optional[int] = None) -> int:
    """The horizon after h: half as many ticks again (at least 2 more), at most H; or fewer,
    up to the estimate of where a branch still running after h ends (_estimate)."""
    step = max(2, h // 2)
    if estimate is not None:
        step = min(step, max(2, estimate - h))
    return min(H, h + step)


def _estimate(run: dict, h: int, fewest: int) -> Optional[int]:
    """Where the branch the truncated solve found still running after h would end, if the
    work it has left (its list's fewest ticks, leftwork/3) stretched as its work so far did:
    h ticks for the fewest - left ticks done (fewest: the whole plan's, min_ticks). A guess
    for the next horizon, never a bound (any horizon is sound: the proof is the truncated
    solve's). The doubling it replaces overshot: the 16-tape clean-table needs 55 ticks, the
    bound gave 48 and the next horizon was 72 (docs/architecture.md, "Horizons")."""
    entries = [s.arguments[2].number for s in run.get("symbols", ())
               if s.name == "leftwork" and s.arguments[0].number == h]
    if not entries:
        return None
    left = sum(entries)
    done = fewest - left
    if done <= 0:
        return None
    return h + -(-left * h // done)


def _below(run: dict) -> Optional[int]:
    """One less than the plan's cost, as clasp's initial bound (a model costs at most the
    bound); None unless the objective has one level: clasp bounds each level by itself,
    which is not the lexicographic order of several. (The same bound on the next horizon's
    complete solve, at the plan's cost, made ct5u's 21-tick search slower: 10.0 and 13.9 s
    against 7.7 and 11.6 s.)"""
    cost = run.get("cost") or {}
    if len(cost) != 1:
        return None
    (c,) = cost.values()
    return c - 1


def _asked(run) -> bool:
    return any(s.name == "ask" for s in run["symbols"])


def _geq(a: dict, b: dict) -> bool:
    """Lexicographic a >= b over the priorities of either (higher priority first)."""
    for p in sorted(set(a) | set(b), reverse=True):
        x, y = a.get(p, 0), b.get(p, 0)
        if x != y:
            return x > y
    return True


class _ValProxy:
    """The value encoder of facts.Reifier without a domain (for answers)."""
    def __init__(self, ns):
        self.ns = ns


def solve(domain: Domain, options: PlanOptions) -> PlanResult:
    return AspSession(domain, options).solve()


# --------------------------------------------------------------------------- decoding

def decode(domain: Domain, facts: Facts, symbols) -> PlanResult:
    occurs: dict[int, str] = {}
    choose: dict[int, int] = {}
    skip: set[int] = set()
    rlin: dict[int, int] = {}
    lin: dict[int, dict[int, int]] = {}
    ask = None
    qaction = None
    qagent = None
    qv = None
    uhits: list[tuple[str, int]] = []
    seqs: list[tuple[str, int]] = []
    reads: dict[int, set] = {}
    writes: dict[int, set] = {}
    me = facts.myself
    for s in symbols:
        n, a = s.name, s.arguments
        if n == "occurs":
            occurs[a[0].number] = str(a[1])
            static = facts.static_reads.get(str(a[1]))
            if static:
                reads.setdefault(a[0].number, set()).update(
                    (None, clingo.parse_term(v)) for v in static)
        elif n == "choose":
            choose[a[0].number] = a[1].number
        elif n == "skip":
            skip.add(a[0].number)
        elif n == "rlin":
            rlin[a[1].number] = a[0].number
        elif n == "lin":
            lin.setdefault(a[0].number, {})[a[2].number] = a[1].number
        elif n == "ask":
            ask = a[0].number
        elif n == "qaction":
            qaction = str(a[1])
        elif n == "qagent":
            qagent = a[1].string
        elif n == "qv":
            qv = a[1]
        elif n == "uhit":
            uhits.append((a[0].string, a[1].number))
        elif n == "seqmatch":
            seqs.append((a[0].string, a[1].number))
        elif n == "stepread":
            reads.setdefault(a[0].number, set()).add((None, a[1]))
        elif n == "stepbread":
            reads.setdefault(a[0].number, set()).add((a[1].string, a[2]))
        elif n == "written":
            ag = a[1].string
            writes.setdefault(a[0].number, set()).add((None if ag == me else ag, a[2]))

    def prim(sym: str, pid: int, step: int) -> Primitive:
        gt = facts.tasks[sym]
        act = domain.action(gt.name)
        agents = []
        for i in act.participant_indexes:
            if gt.args[i] not in agents:
                agents.append(gt.args[i])
        lo, hi = facts.durations[sym]
        return Primitive(id=pid, name=gt.name, parameters=tuple(gt.args), agents=tuple(agents),
                         communication=gt.comm, cost=facts.costs[sym], duration=(lo, hi), step=step)

    if ask is not None:
        p = prim(qaction, 1, 1)
        p.communication = "question"
        p.begin, p.end = 0, p.duration[1]
        gt = facts.tasks[qaction]
        ent, attr = gt.args[2], gt.args[3]
        res = PlanResult(report="QUESTION", planner="asp", objective=[(1, p.cost)], cost=p.cost,
                         primitives=[p], root=[1], makespan=p.end,
                         streams={ag: ([1] if ag in p.agents else []) for ag in domain.agents},
                         question=Question(agent=qagent, entity=ent,
                                           attribute=attr.name if isinstance(attr, AttrName) else attr))
        reasons.attach(facts, symbols, res, {1: ask})
        return res

    # replay the task list: entries (task sym, parent node or None)
    nodes: list[dict] = []
    roots: list[dict] = []
    lst = [(facts.roots[rlin[i] - 1], None) for i in sorted(rlin)]
    prims: list[tuple[int, dict]] = []
    k = 1
    while lst:
        sym, parent = lst[0]
        siblings = parent["children"] if parent is not None else roots
        gt = facts.tasks[sym]
        if k in skip:
            node = {"kind": "c", "sym": sym, "method": None, "children": []}
            siblings.append(node)
            lst.pop(0)
        elif k in choose:
            alt, dec, subs = facts.dls[choose[k]]
            order = lin.get(k, {})
            ch = [subs[order[i] - 1] for i in sorted(order)]
            node = {"kind": "c", "sym": sym, "method": alt, "children": []}
            siblings.append(node)
            lst = [(c, node) for c in ch] + lst[1:]
        elif k in occurs:
            asym = occurs[k]
            node = {"kind": "p", "sym": asym, "tick": k, "children": []}
            siblings.append(node)
            prims.append((k, node))
            if asym == sym and gt.primitive:
                lst.pop(0)
        else:
            raise RuntimeError(f"the model has no event at tick {k} for {sym}")
        k += 1
        if k > facts.horizon + 2:
            raise RuntimeError("the model runs past the horizon")
    primitives = []
    tick_of = {}
    for i, (tk, node) in enumerate(prims, 1):
        node["id"] = i
        tick_of[i] = tk
        primitives.append(prim(node["sym"], i, i))
    compounds: list[Compound] = []
    nid = len(primitives)

    def num(node):
        nonlocal nid
        if node["kind"] == "c":
            nid += 1
            node["id"] = nid
            compounds.append(None)
            idx = len(compounds) - 1
            for c in node["children"]:
                num(c)
            gt = facts.tasks[node["sym"]]
            compounds[idx] = Compound(id=node["id"], name=gt.name, parameters=tuple(gt.args),
                                      method=node["method"], children=[c["id"] for c in node["children"]],
                                      method_name=_method_name(domain, gt.name, node["method"]))
    for r in roots:
        num(r)
    result = PlanResult(report="OK", planner="asp", primitives=primitives, compounds=compounds,
                        root=[r["id"] for r in roots])
    schedule(domain, facts, result, {i: reads.get(tick_of[i], set()) for i in tick_of},
             {i: writes.get(tick_of[i], set()) for i in tick_of})
    objective(domain, facts, result, uhits, seqs)
    reasons.attach(facts, symbols, result, tick_of)
    return result


def _method_name(domain, name, alt):
    if alt is None:
        return None
    m = domain.method(name)
    if m is None or alt >= len(m.alternatives):
        return None
    return m.alternatives[alt].name


def _vkey(domain, facts, agent, v):
    return var_name(v, agent)


def schedule(domain: Domain, facts: Facts, result: PlanResult, reads, writes) -> None:
    """S19-S21: causal links, precedence, begin/end, makespan, streams."""
    prims = result.primitives
    last_writer: dict[tuple, int] = {}
    links: list[Link] = []
    ends: dict[int, Any] = {}
    order = {}
    for o_i, o in enumerate(domain.objects):
        order[o.name] = o_i
    agent_idx = {a: i for i, a in enumerate(domain.agents)}

    def vsort(item):
        ag, v = item
        e, a = v.arguments[0].string, v.arguments[1].string
        ob = domain.object(e)
        ai = [x.name for x in domain.attributes_of(ob.type)].index(a) if ob else 0
        return (order.get(e, 0), ai, -1 if ag is None else agent_idx.get(ag, 0))

    for p in prims:
        j = p.id
        rd = {(ag, str(v)): (ag, v) for ag, v in reads[j]}
        wr = {(ag, str(v)): (ag, v) for ag, v in writes[j]}
        causal: dict[int, list] = {}
        for key, item in rd.items():
            i = last_writer.get(key)
            if i is not None:
                causal.setdefault(i, []).append(item)
        preds = set(causal)
        for q_ in prims[: j - 1]:
            i = q_.id
            if set(q_.agents) & set(p.agents):
                preds.add(i)
            else:
                rdi = {(ag, str(v)) for ag, v in reads[i]}
                wri = {(ag, str(v)) for ag, v in writes[i]}
                if any(k in rdi or k in wri for k in wr):
                    preds.add(i)
        for i in sorted(causal):
            items = sorted(causal[i], key=vsort)
            links.append(Link(source=i, target=j, kind="causal",
                              variables=[var_name(v, ag) for ag, v in items]))
        begin = max((ends[i] for i in preds), default=0)
        p.begin = begin
        p.end = _num(Fraction(begin) + Fraction(p.duration[1]))
        ends[j] = p.end
        for key in wr:
            last_writer[key] = j
    result.links = links
    result.makespan = max(ends.values(), default=0)
    result.streams = {a: [p.id for p in prims if a in p.agents] for a in domain.agents}


def objective(domain: Domain, facts: Facts, result: PlanResult, uhits, seqs) -> None:
    """S22 in the original units, from the plan (and the rule matches the model reports)."""
    prims = result.primitives
    result.cost = _num(sum((Fraction(p.cost) for p in prims), Fraction(0)))
    levels: dict[int, Fraction] = {1: Fraction(result.cost)}
    pens: dict[str, Fraction] = {}
    for r in facts.rules:
        levels.setdefault(r.priority, Fraction(0))
        if isinstance(r, UndesirableState):
            v = Fraction(r.penalty) * sum(1 for n, _ in uhits if n == r.name)
        elif isinstance(r, UndesirableSequence):
            v = Fraction(r.penalty) * sum(1 for n, _ in seqs if n == r.name)
        elif isinstance(r, EffortBalancing):
            eff = {a: Fraction(0) for a in r.agents}
            for p in prims:
                if p.agents and p.agents[0] in eff:
                    eff[p.agents[0]] += Fraction(p.cost)
            ags = list(r.agents)
            v = Fraction(r.weight) * sum(abs(eff[ags[i]] - eff[ags[j]]) for i in range(len(ags))
                                         for j in range(i + 1, len(ags)))
        elif isinstance(r, WastedTime):
            v = Fraction(0)
            for a in r.agents:
                st = [p for p in prims if a in p.agents]
                if st:
                    v += Fraction(max(p.end for p in st)) - Fraction(min(p.begin for p in st)) \
                        - sum(Fraction(p.duration[1]) for p in st)
            v *= Fraction(r.weight)
        elif isinstance(r, IntricateLinks):
            actor = {p.id: (p.agents[0] if p.agents else None) for p in prims}
            v = Fraction(r.weight) * sum(1 for l in result.links if actor[l.source] != actor[l.target])
        else:
            continue
        pens[r.name] = pens.get(r.name, Fraction(0)) + v
        levels[r.priority] += v
    result.penalties = {k: _num(v) for k, v in pens.items()}
    result.objective = [(p, _num(levels[p])) for p in sorted(levels, reverse=True)]
