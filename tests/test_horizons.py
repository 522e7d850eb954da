"""The horizon after h (translator/asp/solve.py, docs/architecture.md "Horizons"): half as
many ticks again, or fewer, up to where the proof solve's branch would end if its work left
stretched as its work so far did."""

from __future__ import annotations

import clingo

import translator.asp.solve as S
from translator.asp.measure import clean_table
from translator.frontend import load_scenario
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
    assert S._estimate(run_with((48, 4, 2)), 48, 48) == 55
    assert S._estimate(run_with((10, 3)), 10, 10) == 15      # ceil(3 * 10 / 7) = 5
    assert S._estimate(run_with((10, 1, 1, 1)), 10, 10) == 15
    # no leftwork of this horizon, or nothing done: no estimate
    assert S._estimate(run_with(None), 48, 48) is None
    assert S._estimate(run_with((47, 6)), 48, 48) is None
    assert S._estimate(run_with((20, 30)), 20, 30) is None
    assert S._estimate({}, 48, 48) is None


def test_the_next_horizon_takes_the_estimate_between_two_more_and_half_again():
    assert S._next_horizon(48, 272) == 72
    assert S._next_horizon(48, 272, 55) == 55
    assert S._next_horizon(48, 272, 100) == 72       # never past half again
    assert S._next_horizon(48, 272, 48) == 50        # at least two more
    assert S._next_horizon(48, 52, 60) == 52         # never past the cap
    assert S._next_horizon(3, 272, None) == 5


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
