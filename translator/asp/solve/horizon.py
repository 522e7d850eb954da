"""The horizon strategy of the ASP planner (docs/architecture.md, "How the ASP planner finds and
proves the optimum"): which horizons are ground, which solves run at each, and when the search
stops with a proven optimum, a proven NO_PLAN, or a result reported with `optimal: false`.

The search is a small state machine over a session (session.py):

    GROUND   ground the program up to the horizon h (or the tick after which no task list is
             possible); past the deadline: DONE
    COMPLETE the complete solve at h (externals stop(h+1), cur(h)): the best branch finished
             within h ticks; DONE when that settles the search, else PROOF
    PROOF    the proof solve at h (trunc(h+1)): the cheapest branch still running after h
             ticks; DONE when no such branch can cost less, else GROUND at the next horizon
             (or at h again, unsliced, when a --first slice ran out and no branch runs past h)
    DONE     `result()` reads the best model back (decode.py)

Each state is one method that returns the next state; the facts it decides on (the best run so
far, the complete solve's run at h, whether its slice ran out) are named fields.
"""

from __future__ import annotations

import enum
import time
from typing import TYPE_CHECKING, Optional

from ...plan import PlanResult
from ...progress import Progress
from .decode import decode

if TYPE_CHECKING:
    from .session import AspSession


class State(enum.Enum):
    GROUND = "ground"
    COMPLETE = "complete"
    PROOF = "proof"
    DONE = "done"


class HorizonSearch:
    """One round of the planner on a session: `HorizonSearch(session, deadline).result()`."""

    def __init__(self, session: AspSession, deadline: Optional[float]):
        self.s = session
        self.deadline = deadline
        self.first = session.options.first
        self.H = session.facts.horizon                  # the translator's bound (or cap)
        self.h = min(session.facts.min_ticks, self.H)   # the fewest ticks of any branch
        self.best: Optional[dict] = None     # the best complete run with a model so far
        self.run: dict = {}                  # the complete solve's run at h
        self.complete_s = 0.0                # how long that solve took
        self.undecided = False               # its --first slice ran out without a model
        self.unsliced: Optional[int] = None  # the horizon solved again without a slice
        self.optimal = False
        self.models = 0
        self.solve_s = 0.0
        self.horizons: list[int] = []

    # -------------------------------------------------------------------- the machine

    def result(self) -> PlanResult:
        s = self.s
        s.rounds += 1
        start = time.perf_counter()
        s.progress = Progress("asp", s.options.progress, start=start)
        ground0 = 0.0 if s.rebuilt else s.ground_s
        s.rebuilt = False
        steps = {State.GROUND: self.ground, State.COMPLETE: self.complete, State.PROOF: self.proof}
        state = State.GROUND
        while state is not State.DONE:
            state = steps[state]()
        st = s.ctl.statistics
        stats = {
            "ground_s": round(s.ground_s - ground0, 4),
            "solve_s": round(self.solve_s, 4),
            "translate_s": round(s.translate_s, 4) if s.rounds == 1 else 0.0,
            "atoms": int(st["problem"]["lp"]["atoms"]),
            "rules": int(st["problem"]["lp"]["rules"]),
            "models": self.models,
            "horizons": self.horizons,
        }
        if s.rounds > 1:
            stats["resolve_s"] = round(time.perf_counter() - start, 4)
        if self.best is None:
            return PlanResult(report="NO_PLAN", planner="asp", optimal=self.optimal, stats=stats)
        result = decode(s.domain, s.facts, self.best["symbols"], self.best["cost"], s.plan_facts)
        result.optimal = self.optimal
        result.stats = stats
        return result

    def _done(self, optimal: bool) -> State:
        self.optimal = optimal
        return State.DONE

    def _last(self) -> bool:
        """No branch runs past h: h is the bound, or past it no task list is possible."""
        dead = self.s.dead_after
        return self.h >= self.H or (dead is not None and self.h >= dead)

    def _at_cap(self) -> bool:
        """h is the cap, not a bound: a branch may run past it."""
        dead = self.s.dead_after
        return self.h >= self.H and (dead is None or dead > self.H) and not self.s.facts.horizon_exact

    # -------------------------------------------------------------------- the states

    def ground(self) -> State:
        s = self.s
        if self.deadline is not None and time.perf_counter() >= self.deadline:
            return self._done(False)      # no larger horizon is ground past the limit
        if not s._ground_to(self.h, self.deadline):
            return self._done(False)
        if s.dead_after is not None and self.h > s.dead_after:
            self.h = s.dead_after
            if not s._ground_to(self.h, self.deadline):
                return self._done(False)
        return State.COMPLETE

    def complete(self) -> State:
        s, h = self.s, self.h
        self.horizons.append(h)
        s._set_mode(h, "complete")
        t0 = time.perf_counter()
        # --first below the last horizon: a horizon without a plan can take far longer to
        # refute than a larger one takes to give a plan (Transport pfile05: 67 ticks refuted
        # in 63 s, a plan at 100 ticks in 5 s), and every plan within h ticks is also one
        # within more. So the complete solve gets a slice (the grounding time so far, at
        # least 1 s); undecided, the horizon grows as if it had no plan, unless no branch
        # runs past h: then it is solved again without a slice.
        sliced = self.first and not self._last() and h != self.unsliced
        give_up = t0 + s._first_slice() if sliced else None
        run = s._solve_once(self.deadline, h, give_up=give_up)
        self.run = run
        self.undecided = run["gave_up"] and "symbols" not in run
        self.complete_s = time.perf_counter() - t0
        if s.progress.on:        # the text reads the solver's statistics: only if due
            s.progress.say(f"horizon {h}: {s._complete_text(run, h)}")
        self.solve_s += self.complete_s
        self.models += run["models"]
        if "symbols" in run:
            s.take_plan_facts()
            self.best = run
            s._best_so_far = (run, tuple(self.horizons))
        if not run["finished"]:
            return self._done(False)
        if run.get("at_floor"):
            # the plan costs the translator's floor: optimal, whatever lies beyond h
            return self._done(True)
        best = self.best
        if best is not None and self.first and not asked(best):
            return self._done(bool(best.get("proven"))
                              and ((h >= self.H and not self._at_cap())
                                   or (s.dead_after is not None and h >= s.dead_after)))
        if self._last() and not self._at_cap():
            # no branch runs past h: the search is complete (NO_PLAN is then proven too)
            return self._done(run["exhausted"] and (best is None or not self.first))
        return State.PROOF

    def proof(self) -> State:
        """Every branch still running after h costs at least ... (the optimality proof)."""
        s, h, best, run = self.s, self.h, self.best, self.run
        at_cap = self._at_cap()
        s._set_mode(h, "trunc")
        t0 = time.perf_counter()
        # without a plan to compare against (none yet, or --first), only whether such a
        # branch exists matters: a satisfiability question, not an optimization. Below the
        # cap it gets as long as the complete solve took (at least 0.5 s): giving up only
        # means that a branch may still run, so the horizon grows as if one did
        cost_matters = best is not None and not asked(best) and not self.first
        give_up = None if cost_matters or at_cap else t0 + max(0.5, self.complete_s)
        conf = s.ctl.configuration.solve
        # with a plan to beat and one level of cost, whether a branch costs less is one
        # model within the bound below the plan's, not the cheapest branch (the proof
        # compares the two: the same answer). Otherwise the cheapest branch is sought.
        bound = below(best) if cost_matters else None
        if not cost_matters:
            conf.models, conf.opt_mode = "1", "ignore"
        elif bound is not None:
            conf.models, conf.opt_mode = "1", f"opt,{bound}"
        try:
            tr = s._solve_once(self.deadline, h, complete=False, give_up=give_up)
        finally:
            conf.models, conf.opt_mode = ("1" if self.first else "0"), "opt"
        self.solve_s += time.perf_counter() - t0
        self.models += tr["models"]
        if s.progress.on:
            s.progress.say(f"horizon {h}: {s._proof_text(tr, h, best, cost_matters)}")
        if tr["gave_up"]:
            self.h = next_horizon(h, self.H)
            return State.GROUND
        if not tr["finished"]:
            return self._done(False)
        if not tr["sat"]:
            if self.undecided:
                self.unsliced = h
                return State.GROUND
            return self._done(run["exhausted"] and (best is None or not self.first))
        if cost_matters and bound is None and geq(tr["cost"], best["cost"]):
            return self._done(run["exhausted"] and not self.first)
        if at_cap:
            # a branch runs past the capped horizon and may do better: it was cut, no proof
            return self._done(False)
        # the estimate only where the optimum is sought: with --first, smaller steps are
        # more slices that run out (whole IPC side by side: Blocksworld p02 lost, 30-60 %
        # more memory in Transport), and a plan is as good past the horizon it needs
        self.h = next_horizon(h, self.H, None if self.first else estimate(tr, h, s.facts.min_ticks))
        return State.GROUND


# ------------------------------------------------------------------------ horizons and costs

def next_horizon(h: int, H: int, estimate: Optional[int] = None) -> int:
    """The horizon after h: half as many ticks again (at least 2 more), at most H; or fewer,
    up to the estimate of where a branch still running after h ends (estimate())."""
    step = max(2, h // 2)
    if estimate is not None:
        step = min(step, max(2, estimate - h))
    return min(H, h + step)


def estimate(run: dict, h: int, fewest: int) -> Optional[int]:
    """Where the branch the truncated solve found still running after h would end, if the
    work it has left (its list's fewest ticks, leftwork/3) stretched as its work so far did:
    h ticks for the fewest - left ticks done (fewest: the whole plan's, min_ticks). A guess
    for the next horizon, never a bound (any horizon is sound: the proof is the truncated
    solve's). Growing by half overshoots: the 16-tape clean-table needs 55 ticks, the bound
    gave 48 and the next horizon by half would be 72 (docs/architecture.md, "Horizons")."""
    entries = [s.arguments[2].number for s in run.get("symbols", ())
               if s.name == "leftwork" and s.arguments[0].number == h]
    if not entries:
        return None
    left = sum(entries)
    done = fewest - left
    if done <= 0:
        return None
    return h + -(-left * h // done)


def below(run: dict) -> Optional[int]:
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


def asked(run: dict) -> bool:
    """The run's model ends with a question."""
    return any(s.name == "ask" for s in run["symbols"])


def geq(a: dict, b: dict) -> bool:
    """Lexicographic a >= b over the priorities of either (higher priority first)."""
    for p in sorted(set(a) | set(b), reverse=True):
        x, y = a.get(p, 0), b.get(p, 0)
        if x != y:
            return x > y
    return True
