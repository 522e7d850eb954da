"""The driver's answers: from the world block, from the user (refusing values outside the
attribute's domain), and the model update a re-plan starts from (S12)."""

from __future__ import annotations

import pytest

from translator import driver
from translator.errors import HatpError
from translator.model import (AGENT, Attribute, Domain, EntityType, InitialValue, Obj, Problem,
                              UNKNOWN, KNOWN)
from translator.plan import Question


def _domain(world=()):
    return Domain(
        types=(EntityType("Tape"), EntityType("Bin")),
        attributes=(Attribute("Tape", "isIn", False, False, "Bin"),
                    Attribute("Tape", "seenBy", False, True, AGENT)),
        objects=(Obj("ROBOT", AGENT), Obj("HUMAN", AGENT), Obj("TAPE", "Tape"),
                 Obj("PINK", "Bin"), Obj("BLUE", "Bin")),
        myself="ROBOT",
        initial=(InitialValue("TAPE", "isIn", "ROBOT", "=", UNKNOWN),
                 InitialValue("TAPE", "isIn", "HUMAN", "=", KNOWN)),
        methods=(), actions=(),
        problem=Problem(tasks=(), world=tuple(world)),
    )


def test_world_value_atom_takes_the_last_assignment():
    d = _domain([InitialValue("TAPE", "isIn", None, "=", "PINK"),
                 InitialValue("TAPE", "isIn", None, "=", "BLUE")])
    assert driver.world_value(d, "TAPE", "isIn") == "BLUE"


def test_world_value_set_collects_every_addition():
    d = _domain([InitialValue("TAPE", "seenBy", None, "<<=", "ROBOT"),
                 InitialValue("TAPE", "seenBy", None, "<<=", "HUMAN")])
    assert driver.world_value(d, "TAPE", "seenBy") == frozenset({"ROBOT", "HUMAN"})


def test_world_without_the_answer_is_a_positioned_error():
    with pytest.raises(HatpError) as err:
        driver.world_value(_domain(), "TAPE", "isIn")
    assert "no answer" in err.value.message and "TAPE.isIn" in err.value.message


def test_choices_are_the_objects_of_the_value_type_and_null():
    assert list(driver.answer_choices(_domain(), "TAPE", "isIn")) == ["NULL", "PINK", "BLUE"]


def test_interactive_answer_outside_the_choices_is_refused_and_asked_again():
    typed = iter(["GREEN", "ROBOT", "BLUE"])
    prompts: list[str] = []

    def ask(prompt, choices):
        prompts.append(prompt)
        return next(typed)

    value = driver._ask(_domain(), Question("HUMAN", "TAPE", "isIn"), ask)
    assert value == "BLUE"
    assert len(prompts) == 3 and "'GREEN' is not one of" in prompts[1]


def test_answer_sets_myself_and_the_asked_agent_only():
    d = driver.with_answer(_domain(), "TAPE", "isIn", "BLUE", "HUMAN")
    added = d.initial[-2:]
    assert {(iv.agent, iv.value) for iv in added} == {("ROBOT", "BLUE"), ("HUMAN", "BLUE")}
    assert all(iv.entity == "TAPE" and iv.attr == "isIn" and iv.op == "=" for iv in added)
