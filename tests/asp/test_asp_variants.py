"""One ground program for many belief configurations (the belief sweep, bench/belief_sweep.py).

AspSession(base, options, variants) reifies the initial values the variants disagree on as
externals; select(i) switches them to variant i. Each variant's result must be the one a
fresh program of that variant gives: same report, objective, actions and optimality claim.
"""

from __future__ import annotations

import random

import pytest

from bench.belief_sweep import _configuration, pairs, statements
from bench.generate import _Truth, clean_table
from translator.asp.solve import AspSession, solve
from translator.options import PlanOptions
from translator.frontend.parser import parse_hatp


def _key(r):
    return (r.report, [(int(p), v) for p, v in r.objective],
            [(p.name, p.parameters, p.communication) for p in r.primitives], r.optimal,
            None if r.question is None else (r.question.agent, r.question.entity, r.question.attribute))


@pytest.fixture(scope="module")
def sweep():
    base = parse_hatp(clean_table(3, 2, 7), "clean_table_3_2_seed7.hatp")
    truth = _Truth(3, 2, 7)
    rng = random.Random(7)
    on = [statements(truth, p, rng) for p in pairs(truth)]
    # masks with no divergence, every single divergence, and a few random combinations
    masks = [0] + [1 << i for i in range(len(on))] + random.Random(3).sample(range(2 ** len(on)), 6)
    variants = tuple(_configuration(base, on, m) for m in masks)
    return base, masks, variants


def test_every_variant_plans_as_its_own_program(sweep):
    base, masks, variants = sweep
    opts = PlanOptions(max_steps=20)
    session = AspSession(base, opts, variants)
    kinds = set()
    for i in range(len(variants)):
        session.select(i)
        shared = session.solve()
        fresh = solve(variants[i], opts)
        assert _key(shared) == _key(fresh), f"mask {masks[i]}"
        kinds |= {p.communication for p in shared.primitives if p.communication}
        kinds.add(shared.report)
    # the sample exercises each kind of outcome, so the comparison is not vacuous
    assert {"OK", "QUESTION", "information", "contradiction", "question"} <= kinds


def test_selecting_back_gives_the_first_answer_again(sweep):
    """Externals of an earlier variant are switched off: planning 0, 1, 0 gives 0's plan twice."""
    base, masks, variants = sweep
    opts = PlanOptions(max_steps=20)
    session = AspSession(base, opts, variants)
    session.select(0)
    first = _key(session.solve())
    session.select(1)
    other = _key(session.solve())
    session.select(0)
    assert _key(session.solve()) == first
    assert other != first
