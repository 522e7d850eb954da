"""The translator's facts and both planners' plans are those recorded in
tests/golden/expected.json (tests/golden/record.py says which inputs and how): a refactor of the
translator or of the driver must not change a single fact or plan. A deliberate change of
behaviour is recorded again with `python3 tests/golden/record.py --write`."""

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "golden"))
import record  # noqa: E402

EXPECTED = json.loads(record.EXPECTED.read_text())
CASES = record.cases()


def test_the_recorded_inputs_are_the_current_inputs():
    assert sorted(CASES) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(CASES))
def test_facts_and_plans_are_unchanged(name):
    domain, planners = CASES[name]
    got = record.record_one(domain, planners)
    want = EXPECTED[name]
    assert got["facts_count"] == want["facts_count"]
    assert got["facts_sha256"] == want["facts_sha256"]
    for planner in planners:
        assert got[planner] == want[planner], planner
