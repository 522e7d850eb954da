"""print_hatp(model) parses back to an equal model, for every scenario and sample, and for
every mutated source that still parses (so the printer covers whatever the parser accepts)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings

from mutations import SOURCES, mutated_sources
from translator.errors import HatpError
from translator.frontend.parser import parse_hatp
from translator.frontend.printer import number, print_hatp
from fractions import Fraction


@pytest.mark.parametrize("name, text", SOURCES, ids=[n for n, _ in SOURCES])
def test_printed_scenarios_parse_back_to_an_equal_model(name, text):
    domain = parse_hatp(text, name)
    printed = print_hatp(domain)
    again = parse_hatp(printed, name)
    assert again == domain
    assert print_hatp(again) == printed          # printing is a fixpoint


def test_equality_ignores_positions_but_not_content():
    name, text = SOURCES[0]
    domain = parse_hatp(text, name)
    shifted = parse_hatp("\n\n  " + text, name)
    assert shifted == domain and shifted.objects[0].pos != domain.objects[0].pos
    changed = parse_hatp(text.replace("penalty 5", "penalty 6"), name)
    assert changed != domain


@pytest.mark.parametrize("value, text", [
    (3, "3"), (-3, "-3"), (Fraction(5, 2), "2.5"), (Fraction(-1, 8), "-0.125"),
    (Fraction(1, 1000), "0.001"), (Fraction(40, 1), "40"),
])
def test_numbers_print_as_exact_decimals(value, text):
    assert number(value) == text


@given(mutated_sources())
def test_whatever_parses_round_trips(source):
    name, text = source
    try:
        domain = parse_hatp(text, name)
    except HatpError:
        return
    assert parse_hatp(print_hatp(domain), name) == domain


# Random well-formed domains built directly as models (tests/strategies.py, written for the
# planners' property tests): the printer must express them and the checks must accept them.
import strategies  # noqa: E402


def _hatp_expressible(domain):
    """HATP has no problem goal and names no costs module in the file."""
    import dataclasses
    problem = domain.problem
    if problem is not None:
        problem = dataclasses.replace(problem, goal=None)
    return dataclasses.replace(domain, costs_module=None, problem=problem)


@settings(max_examples=max(10, settings.default.max_examples // 2))   # generation is slow
@given(strategies.domains_with_rules())
def test_generated_domains_pass_the_checks_and_round_trip(domain):
    from translator.frontend.checks import check_domain
    check_domain(domain)   # raises HatpError on anything the checks think is wrong
    domain = _hatp_expressible(domain)
    assert parse_hatp(print_hatp(domain), domain.source) == domain
