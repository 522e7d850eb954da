"""The horizon after h (translator/asp/solve/horizon.py, docs/architecture.md "Horizons"): half as
many ticks again, or fewer, up to where the proof solve's branch would end if its work left
stretched as its work so far did."""

from __future__ import annotations

from pathlib import Path

import clingo
import pytest

import translator.asp.solve as S
from translator.asp.solve.horizon import estimate, next_horizon
from translator.asp.translate import reify
from translator.asp.measure import clean_table
from translator.frontend.load import load_scenario
from translator.options import PlanOptions
from translator.procedural import solve as procedural_solve


def run_with(left):
    """A truncated solve's symbols: at horizon left[0], list entries of left[1:] fewest ticks."""
    syms = [clingo.Function("occurs", [clingo.Number(1), clingo.Number(3)])]
    if left is not None:
        h, *ms = left
        syms += [clingo.Function("leftwork", [clingo.Number(h), clingo.Number(p), clingo.Number(m)])
                 for p, m in enumerate(ms, 1)]
    return {"symbols": syms}


def test_the_estimate_stretches_the_work_left_as_the_work_done():
    # 48 ticks held 48 - 6 = 42 fewest ticks of work: the 6 left (two entries, 4 + 2) take
    # ceil(6 * 48 / 42) = 7
    assert estimate(run_with((48, 4, 2)), 48, 48) == 55
    assert estimate(run_with((10, 3)), 10, 10) == 15      # ceil(3 * 10 / 7) = 5
    assert estimate(run_with((10, 1, 1, 1)), 10, 10) == 15
    # no leftwork of this horizon, or nothing done: no estimate
    assert estimate(run_with(None), 48, 48) is None
    assert estimate(run_with((47, 6)), 48, 48) is None
    assert estimate(run_with((20, 30)), 20, 30) is None
    assert estimate({}, 48, 48) is None


def test_the_next_horizon_takes_the_estimate_between_two_more_and_half_again():
    assert next_horizon(48, 272) == 72
    assert next_horizon(48, 272, 55) == 55
    assert next_horizon(48, 272, 100) == 72       # never past half again
    assert next_horizon(48, 272, 48) == 50        # at least two more
    assert next_horizon(48, 52, 60) == 52         # never past the cap
    assert next_horizon(3, 272, None) == 5


def test_a_clean_table_with_handovers_goes_straight_to_the_ticks_it_needs(tmp_path):
    # 4 tapes: the fewest ticks (12) count no handover and no communication action; growing
    # by half went to 18. The plan needs fewer, and the proof solve's branch says so.
    path = tmp_path / "ct4.hatp"
    path.write_text(clean_table(4))
    domain = load_scenario((str(path),))[0]
    asp = S.solve(domain, PlanOptions())
    hs = asp.stats["horizons"]
    assert (asp.report, asp.optimal) == ("OK", True)
    assert hs[0] == 12 and len(hs) == 2 and hs[1] < 18, hs
    proc = procedural_solve(domain, PlanOptions())
    assert asp.objective == proc.objective


def test_the_proof_solve_asks_for_one_branch_below_the_plan(monkeypatch, tmp_path):
    # with a plan of cost c and one cost level, the proof solve is one model within clasp's
    # bound c - 1, not an optimization; the answer is the same (both planners' optimum)
    seen = []
    orig = S.AspSession._solve_once

    def once(self, deadline, h, complete=True, give_up=None):
        conf = self.ctl.configuration.solve
        mode, models = conf.opt_mode, conf.models
        run = orig(self, deadline, h, complete=complete, give_up=give_up)
        seen.append((complete, mode, models, run.get("cost")))
        return run
    monkeypatch.setattr(S.AspSession, "_solve_once", once)
    # five tapes: the plan needs 19 ticks, one fewer than the horizon's bound, so the
    # proof solve runs (with four the plan needs the bound's 16 ticks: nothing to prove)
    path = tmp_path / "ct5.hatp"
    path.write_text(clean_table(5))
    domain = load_scenario((str(path),))[0]
    asp = S.solve(domain, PlanOptions())
    assert (asp.report, asp.optimal) == ("OK", True)
    assert asp.stats["horizons"][-1] < reify(domain, PlanOptions()).horizon
    plans = [(i, c) for i, (complete, _, _, c) in enumerate(seen) if complete and c]
    assert plans
    for i, cost in plans:
        complete, mode, models, _ = seen[i + 1]
        assert not complete and mode == f"opt,{cost[1] - 1}" and models == "1", seen
    assert asp.objective == procedural_solve(domain, PlanOptions()).objective


ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("planner", [S.solve, procedural_solve], ids=["asp", "procedural"])
def test_the_work_left_of_a_cut_branch_counts_in_the_proof(planner):
    domain = load_scenario((str(ROOT / "tests" / "cases" / "costly_work_left.hatp"),))[0]
    result = planner(domain, PlanOptions())
    assert (result.report, result.optimal, result.objective) == ("OK", True, [(1, 15)])
    assert [p.name for p in result.primitives] == ["X", "Big"]
    if planner is S.solve:
        # proven at the first horizon: the cut branch still holds Y, Z and Big (16)
        assert result.stats["horizons"] == [4]
