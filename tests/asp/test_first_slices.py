"""--first below the last horizon (translator/asp/solve/horizon.py): the complete solve at a horizon
gets a time slice; undecided, the horizon grows, unless no branch runs past it, and then it is
solved again without a slice. The slices are forced to run out here (a solve given a slice
returns undecided at once), which is what a slow refutation looks like to the loop."""

from __future__ import annotations

from pathlib import Path

import pytest

import translator.asp.solve as S
from translator.frontend.load import load_scenario
from translator.options import PlanOptions
from translator.validator.validate import validate

from conftest import ipc_files

ROOT = Path(__file__).resolve().parents[2]


def load(rel: str):
    return load_scenario((str(ROOT / rel),))[0]


@pytest.fixture
def calls(monkeypatch):
    """Every complete solve's (horizon, whether it had a slice)."""
    seen: list[tuple[int, bool]] = []
    orig_set, orig_once = S.AspSession._set_mode, S.AspSession._solve_once
    mode = {}

    def set_mode(self, h, m):
        mode["now"] = (h, m)
        return orig_set(self, h, m)

    def once(self, deadline, h, complete=True, give_up=None):
        if mode["now"][1] == "complete":
            seen.append((mode["now"][0], give_up is not None))
        return orig_once(self, deadline, h, complete=complete, give_up=give_up)
    monkeypatch.setattr(S.AspSession, "_set_mode", set_mode)
    monkeypatch.setattr(S.AspSession, "_solve_once", once)
    return seen


@pytest.fixture
def slices_run_out(monkeypatch):
    orig = S.AspSession._solve_once

    def once(self, deadline, h, complete=True, give_up=None):
        if complete and give_up is not None:
            return {"models": 0, "finished": True, "gave_up": True, "exhausted": False, "sat": False}
        return orig(self, deadline, h, complete=complete, give_up=give_up)
    monkeypatch.setattr(S.AspSession, "_solve_once", once)


def test_only_first_mode_below_the_last_horizon_has_slices(calls):
    d = load("tests/cases/no_plan_past_several_horizons.hatp")
    r = S.solve(d, PlanOptions(first=True, max_steps=12))
    assert r.report == "NO_PLAN" and r.optimal
    hs = r.stats["horizons"]
    assert len(hs) > 2
    assert calls == [(h, h != hs[-1]) for h in hs]
    calls.clear()
    S.solve(d, PlanOptions(max_steps=12))           # optimal mode: never a slice
    assert calls and not any(sliced for _, sliced in calls)


def test_undecided_horizon_grows_and_the_plan_is_valid(slices_run_out):
    d = load("tests/cases/cycle_fewest_ticks.hatp")
    r = S.solve(d, PlanOptions(first=True, max_steps=12))
    assert r.report == "OK"
    assert len(r.stats["horizons"]) > 1         # 6 ticks hold a plan, but were not decided
    assert validate(d, r, PlanOptions(max_steps=12)) == []


def test_undecided_horizon_nothing_runs_past_is_solved_again(slices_run_out):
    # (6.1's plan now needs its horizon's bound, 8 ticks: no slice there)
    d = load("scenarios/clean_table_7.hatp")
    r = S.solve(d, PlanOptions(first=True))
    hs = r.stats["horizons"]
    assert r.report == "OK" and hs[-1] == hs[-2]
    assert validate(d, r, PlanOptions()) == []


def test_no_plan_still_proven_when_every_slice_runs_out(slices_run_out):
    d = load("tests/cases/no_plan_past_several_horizons.hatp")
    r = S.solve(d, PlanOptions(first=True, max_steps=12))
    assert r.report == "NO_PLAN" and r.optimal


def test_the_time_limit_stops_a_search_that_has_no_plan_yet():
    # Transport pfile05: the driver finds no first plan in minutes (README, HDDL). With
    # --time-limit the run stops at the limit, as the procedural planner's does: NO_PLAN,
    # optimal false (a limit, not a proof), and no larger horizon is ground past it. The
    # limit passes while the first horizon (45 ticks) is ground, which takes 0.3-0.9 s: with
    # a limit of 1 s a fast machine refutes 45 ticks within it and rightly goes on to 67,
    # which this test is not about.
    import time
    d = load_scenario([str(p) for p in ipc_files("Transport", "pfile05")])[0]
    t0 = time.perf_counter()
    r = S.solve(d, PlanOptions(first=True, time_limit=0.05))
    elapsed = time.perf_counter() - t0
    assert r.report == "NO_PLAN" and r.optimal is False
    assert len(r.stats["horizons"]) <= 1
    assert elapsed < 30, elapsed     # waiting for a first model took over 100 s
