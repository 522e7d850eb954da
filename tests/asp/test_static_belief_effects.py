"""Effects resolved by the translator with belief management (translate/effects.py
`static_belief_effects`, `static_copies`; encodings/state.lp): an action's constant writes
per agent (bwrite/batom) and a communication action's copies of myself's beliefs (scopy)
instead of effect leaves resolved at every tick."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import translator.asp.solve as S
from translator.asp.translate import reify, translate
from translator.asp.translate.effects import EffectWriter
from translator.frontend.load import load_scenario
from translator.options import PlanOptions
from translator.procedural import solve as procedural_solve

ROOT = Path(__file__).resolve().parents[2]


def _load(name):
    return load_scenario((str(ROOT / "scenarios" / name),))[0]


def _facts_of(text, pred, sym):
    return re.findall(rf"^{pred}\({sym},(.*)\)\.$", text, re.M)


def test_the_clean_table_actions_write_constants_to_named_agents():
    domain = _load("clean_table_7.hatp")
    t = translate(domain, PlanOptions())
    facts = t.facts
    sym = {(gt.name, gt.args): s for s, gt in t.network.tasks.items()}
    pick = sym[("PickObject", ("HERAKLES_HUMAN", "BLACK_TAPE"))]
    got = set(_facts_of(facts.text, "batom", pick))
    # A.hasInRightHand = O for myself and the participant; the FORALL tells every other agent
    assert {f'"{a}",var("HERAKLES_HUMAN","hasInRightHand"),"BLACK_TAPE"'
            for a in ("JIDO_ROBOT", "HERAKLES_HUMAN")} <= got
    # O.isIn = NULL: myself and the participant only
    assert '"JIDO_ROBOT",var("BLACK_TAPE","isIn"),null' in got
    assert not _facts_of(facts.text, "eff", pick)
    # a communication action copies myself's belief to the hearer (and to whoever is in
    # the room: here nobody else), reading what it copies and the room filter
    tell = next(s for (n, args), s in sym.items() if n == "GiveInformationAbout"
                and args[1:3] == ("HERAKLES_HUMAN", "BLACK_TAPE") and str(args[3]) != "None")
    copies = _facts_of(facts.text, "scopy", tell)
    assert copies and all(c.startswith('"HERAKLES_HUMAN",var("BLACK_TAPE",') for c in copies)
    assert set(c.split(",", 1)[1] for c in copies) <= set(_facts_of(facts.text, "sread", tell))
    assert not _facts_of(facts.text, "eff", tell)


@pytest.mark.parametrize("name", ["clean_table_6_1.hatp", "clean_table_7.hatp", "copresence.hatp"])
def test_the_same_plans_with_fewer_atoms(name, monkeypatch):
    domain = _load(name)
    static = S.solve(domain, PlanOptions())
    monkeypatch.setattr(EffectWriter, "static_belief_effects", lambda self, *a: None)
    monkeypatch.setattr(EffectWriter, "static_copies", lambda self, *a: None)
    leaves = S.solve(domain, PlanOptions())
    proc = procedural_solve(domain, PlanOptions())
    assert static.report == leaves.report == proc.report
    assert static.objective == leaves.objective == proc.objective
    assert static.optimal and leaves.optimal
    assert static.stats["atoms"] < leaves.stats["atoms"]
