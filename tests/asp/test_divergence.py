"""Which agent may believe otherwise than myself about which variable (translator/asp/translate/divergence.py):
only a read of such a variable can insert a communication action before an action (S10), so
only those count in the bound on the ticks (windows, horizon)."""

from __future__ import annotations

import dataclasses

from translator.asp.translate import reify, translate
from translator.asp.translate.divergence import Divergence
from translator.asp.measure import clean_table
from translator.asp.solve import solve as asp_solve
from translator.frontend.load import load_scenario
from translator.model import ForallEff
from translator.options import PlanOptions
from translator.procedural import solve as procedural_solve

H, A, J = "HERAKLES_HUMAN", "ATHENA_HUMAN", "JIDO_ROBOT"


def _domain(tmp_path, n):
    path = tmp_path / f"ct{n}.hatp"
    path.write_text(clean_table(n))
    return load_scenario([str(path)])[0]


def _reified(domain):
    return translate(domain, PlanOptions())


def test_who_may_believe_otherwise(tmp_path):
    r = _reified(_domain(tmp_path, 4))
    div = set(r.divergence.divergence())
    # an agent takes part in every action that changes its own hand
    assert (H, "hasInRightHand", H) not in div and (A, "hasInRightHand", A) not in div
    # a hand-over between the robot and Herakles changes two hands Athena does not see
    assert (H, "hasInRightHand", A) in div and (J, "hasInRightHand", A) in div
    # picking a tape up moves it away from the table, unseen by those who do not pick
    assert (("TAPE_0", "isOn", H) in div) and (("TAPE_0", "isOn", A) in div)
    # reachability and visibility: set for everyone at once, never written
    assert not any(a in ("isReachableBy", "isVisibleBy") for (_, a, _) in div)
    # myself's own beliefs are never "otherwise"
    assert not any(p == J for (_, _, p) in div)


def test_only_what_may_have_happened_before_an_action_counts(tmp_path):
    r = _reified(_domain(tmp_path, 4))
    bound = {(gt.name, gt.args): r.comm_bound[sym] for sym, gt in r.network.tasks.items() if gt.primitive}
    # nothing moves tape 1 before its first PickObject (only its own task's actions move it,
    # and PickObject comes first in each of its decompositions), though someone else's
    # PickObject or ThrowObject moves it out of sight of Herakles later
    assert ("TAPE_1", "isIn", H) in r.divergence.divergence()
    assert bound[("PickObject", (H, "TAPE_1"))] == 0
    # Athena believes tape 2 is behind the wrong box from the start: PickObject reads it
    assert bound[("PickObject", (A, "TAPE_2"))] == 1
    # a hand-over of an earlier tape between the robot and Athena may leave Herakles
    # believing the robot holds something else, until the robot picks tape 3 up in front
    # of everyone: the GiveObject right after that PickObject reads no hand in doubt
    sym = {(gt.name, gt.args): s for s, gt in r.network.tasks.items()}
    assert (J, "hasInRightHand", H) in r.divergence.divergent_before(sym[("PickObject", (J, "TAPE_3"))])
    assert (J, "hasInRightHand", H) not in r.divergence.divergent_before(sym[("GiveObject", (J, "TAPE_3", H))])
    assert bound[("GiveObject", (J, "TAPE_3", H))] == 0


def test_an_effect_that_tells_the_others_keeps_them_in_agreement(tmp_path):
    domain = _domain(tmp_path, 2)
    r = _reified(domain)
    pick = domain.action("PickObject")
    env = {"A": H, "O": "TAPE_0"}
    others = (H, A)
    told, untold = set(), set()
    r.divergence.diverging(pick.effects, env, {H}, None, others, told)
    # PickObject's FORALL(Agent X, {X != A;}, {A(X).hasInRightHand = O;}) beside
    # A.hasInRightHand = O: every other agent gets myself's new value
    assert not any(e == H and a == "hasInRightHand" for (e, a, _) in told)
    without = tuple(e for e in pick.effects if not isinstance(e, ForallEff))
    r.divergence.diverging(without, env, {H}, None, others, untold)
    assert (H, "hasInRightHand", A) in untold
    # the tape's place changes for Athena, who does not take part, in both
    assert ("TAPE_0", "isOn", A) in told and ("TAPE_0", "isOn", A) in untold


def test_only_reads_that_may_differ_bound_the_ticks(tmp_path, monkeypatch):
    domain = _domain(tmp_path, 5)
    tight = reify(domain, PlanOptions()).horizon
    results = {"asp": asp_solve(domain, PlanOptions()), "procedural": procedural_solve(domain, PlanOptions())}
    monkeypatch.setattr(Divergence, "divergence", lambda self: None)
    loose = reify(domain, PlanOptions()).horizon
    assert tight < loose
    assert results["asp"].report == results["procedural"].report == "OK"
    assert results["asp"].optimal and results["procedural"].optimal
    assert results["asp"].objective == results["procedural"].objective
    # a belief sweep may set any statement otherwise: nothing is known to agree
    r = translate(domain, PlanOptions(), variants=(domain, dataclasses.replace(domain)))
    assert r.divergence.divergence() is None
