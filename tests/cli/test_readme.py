"""The README's first domain is scenarios/first_domain.hatp as shipped, and it plans as the
README says: `run` asks and gives the human's Carry, on both
planners. The README stays a user's page: under 200 lines."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from translator.driver import run_rounds
from translator.frontend.load import load_scenario
from translator.options import PlanOptions

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")
FIRST = ROOT / "scenarios" / "first_domain.hatp"


def test_the_readme_is_short():
    assert len(README.splitlines()) < 200


def test_the_readme_shows_the_first_domain_file_as_it_is():
    section = README.split("## A first domain", 1)[1]
    block = re.search(r"```\n(.*?)```", section, re.S).group(1)
    shipped = "".join(line for line in FIRST.read_text(encoding="utf-8").splitlines(True)
                      if not line.startswith("//"))
    assert block == shipped


@pytest.mark.parametrize("planner", ["asp", "procedural"])
def test_the_first_domain_asks_then_the_human_carries_the_cup(planner):
    """The question itself is tests/regressions/test_scenarios.py's case; here the round after it."""
    domain, warnings = load_scenario((str(FIRST),))
    assert warnings == []
    final = run_rounds(domain, planner, PlanOptions(), interactive=False, max_rounds=3,
                       echo=lambda _line: None)
    assert final.report == "OK"
    assert [(p.name, p.parameters) for p in final.primitives] == [
        ("Carry", ("HUMAN", "CUP", "TABLE"))]
    assert [list(level) for level in final.objective] == [[1, 2]]
