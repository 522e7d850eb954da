"""Belief management on random belief configurations of the clean-the-table family.

The scenario is bench/generate.py's clean-table (the domain of scenarios/clean_table_7.hatp,
2..3 tapes, 2 or 3 agents, reachability split between them, all five social rules). Each
relevant variable of each human (a tape's isIn, isBehind, isReachableBy) is drawn from: the
same as myself, a different value, unknown, known while myself does not know, or the whole
tape unknown (tests/strategies.py, belief_configurations). For each configuration:

  * both planners agree on the outcome (plan, question or none) and on the objective;
  * every communication action has the type Table 1 of the paper gives for the beliefs just
    before it: myself v / other unknown -> information (NULL attribute: every attribute of the
    entity unknown to the other), v / v' -> contradiction, unknown / known -> question; the
    beliefs are replayed along the plan here, independently of the planners and the validator;
  * the validator accepts every result;
  * simulated execution against the world block (translator.driver.run_rounds, ASP and
    procedural) ends in a complete plan within (variables myself does not know) + 1 rounds.
"""

from __future__ import annotations

import dataclasses
import os
import sys

from hypothesis import HealthCheck, given, settings

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from strategies import belief_configurations  # noqa: E402
from translator.model import KNOWN, UNKNOWN, AttrName  # noqa: E402
from translator.options import PlanOptions  # noqa: E402
import translator.asp.solve as asp_solve  # noqa: E402
import translator.frontend.parser as parser  # noqa: E402
import translator.procedural as procedural  # noqa: E402
import translator.validator.validate as validate_mod  # noqa: E402

# ASP takes seconds per clean-table instance: a tenth of the profile's count (5 in CI, 200 long)
_SETTINGS = settings(max_examples=max(4, settings.default.max_examples // 10), deadline=None,
                     suppress_health_check=list(HealthCheck))


def load(config):
    from translator.frontend.checks import check_domain
    domain = parser.parse_hatp(config.hatp(), f"clean_table_{config.tapes}_{config.agents}.hatp")
    check_domain(domain)
    return domain


def options_for(config) -> PlanOptions:
    # 2 or 3 actions per tape, and room for the communication actions the divergences need
    return PlanOptions(max_steps=3 * config.tapes + 2 * len(config.beliefs) + 2)


# --------------------------------------------------------------------------- replaying beliefs

SPECIAL = (UNKNOWN, KNOWN)


def initial_beliefs(domain) -> dict[str, dict[tuple[str, str], object]]:
    """S1, S2: every agent's value of every (entity, attribute), from the initial statements."""
    beliefs = {a: {} for a in domain.agents}
    for o in domain.objects:
        for att in domain.attributes_of(o.type):
            for a in domain.agents:
                beliefs[a][(o.name, att.name)] = frozenset() if att.is_set else None
    for iv in domain.initial:
        who = domain.agents if iv.agent is None else (iv.agent,)
        obj = domain.object(iv.entity)
        names = ([att.name for att in domain.attributes_of(obj.type)] if iv.attr is None
                 else [iv.attr])
        for a in who:
            for name in names:
                key = (iv.entity, name)
                if iv.attr is None:
                    beliefs[a][key] = UNKNOWN
                elif iv.op == "<<=":
                    old = beliefs[a][key]
                    beliefs[a][key] = (old if isinstance(old, frozenset) else frozenset()) | {iv.value}
                else:
                    beliefs[a][key] = iv.value
    return beliefs


def attributes_of_entity(domain, entity: str) -> list[str]:
    return [att.name for att in domain.attributes_of(domain.object(entity).type)]


def table1_type(domain, beliefs, myself: str, other: str, entity: str, attr) -> str:
    """The communication type Table 1 gives (or a description of why none applies)."""
    if attr is None:
        if all(beliefs[other][(entity, a)] is UNKNOWN for a in attributes_of_entity(domain, entity)):
            return "information"
        return "no type: NULL attribute but not every attribute is unknown to " + other
    mine, theirs = beliefs[myself][(entity, attr)], beliefs[other][(entity, attr)]
    if mine is UNKNOWN and theirs is KNOWN:
        return "question"
    if mine not in SPECIAL and theirs is UNKNOWN:
        return "information"
    if mine not in SPECIAL and theirs not in SPECIAL and mine != theirs:
        return "contradiction"
    return f"no type: myself {mine!r}, {other} {theirs!r}"


def apply_step(domain, beliefs, myself: str, name: str, params: tuple, communication) -> None:
    """The effects of the clean-table actions (bench/generate.py), written out by hand."""
    agents = domain.agents
    room = {a: beliefs[myself][(a, "isInRoom")] for a in agents}

    def write(targets, key, value):
        for a in targets:
            beliefs[a][key] = value

    if communication is not None:
        if communication == "question":
            return                          # a question plan ends there (the driver answers)
        a, b, entity, attr = params
        attrs = attributes_of_entity(domain, entity) if attr is None else [attr.name if isinstance(attr, AttrName) else attr]
        listeners = [x for x in agents if x not in (a, b) and room[x] == room[a]]
        for t in attrs:
            key = (entity, t)
            beliefs[b][key] = beliefs[a][key]               # implicit E(B).T = E(A).T
            for x in listeners:                              # co-presence: E(X).T = E(A).T
                beliefs[x][key] = beliefs[a][key]
        return
    if name == "PickObject":
        a, o = params
        who = {myself, a}
        write(who, (a, "hasInRightHand"), o)
        for t in ("isIn", "isOn", "isBehind"):
            write(who, (o, t), None)
        write([x for x in agents if x != a], (a, "hasInRightHand"), o)
    elif name == "ThrowObject":
        a, o, c = params
        who = {myself, a}
        write(who, (a, "hasInRightHand"), None)
        write(who, (o, "isIn"), c)
        write([x for x in agents if x != a], (a, "hasInRightHand"), None)
    elif name == "GiveObject":
        a, o, b = params
        who = {myself, a, b}
        write(who, (a, "hasInRightHand"), None)
        write(who, (b, "hasInRightHand"), o)
    else:
        raise AssertionError(f"an action the clean-table family does not have: {name}")


def check_table1(domain, result) -> None:
    myself = domain.myself
    beliefs = initial_beliefs(domain)
    for p in result.primitives:
        if p.communication is not None:
            a, b, entity, attr = p.parameters
            attr_name = None if attr is None else (attr.name if isinstance(attr, AttrName) else attr)
            assert a == myself, f"step {p.step}: a communication action not from myself: {p}"
            expected = table1_type(domain, beliefs, myself, b, entity, attr_name)
            assert p.communication == expected, (
                f"step {p.step} {p.name}{p.parameters}: labelled {p.communication}, Table 1 "
                f"gives {expected}\n{describe(result)}")
            assert p.name == domain.comm_action(p.communication), p
        apply_step(domain, beliefs, myself, p.name, p.parameters, p.communication)


def unknown_to_myself(domain) -> int:
    beliefs = initial_beliefs(domain)
    return sum(1 for v in beliefs[domain.myself].values() if v is UNKNOWN)


def describe(result) -> str:
    return f"{result.planner} {result.report} {result.objective}: " + "; ".join(
        f"{p.name}({', '.join(map(str, p.parameters))})"
        + (f"[{p.communication}]" if p.communication else "") for p in result.primitives)


# --------------------------------------------------------------------------- the properties

@_SETTINGS
@given(belief_configurations(max_tapes=2))
def test_planners_agree_and_communication_follows_table_1(config):
    domain = load(config)
    options = options_for(config)
    proc = procedural.solve(domain, options)
    asp = asp_solve.solve(domain, options)
    context = f"\n{config.hatp()}\n{describe(proc)}\n{describe(asp)}"
    assert asp.report == proc.report, "reports differ" + context
    if proc.report != "NO_PLAN":
        assert [tuple(x) for x in asp.objective] == [tuple(x) for x in proc.objective], \
            "objectives differ" + context
    for r in (proc, asp):
        check_table1(domain, r)
        if r.report == "NO_PLAN":   # validated as a claim that no branch ends in a plan or question
            r = dataclasses.replace(r, optimal=True)
        problems = validate_mod.validate(domain, r, options)
        assert not problems, f"validator rejects {r.planner}: {problems}" + context


@_SETTINGS
@given(belief_configurations(max_tapes=2))
def test_execution_against_the_world_ends_in_a_complete_plan(config):
    from translator.driver import run_rounds
    domain = load(config)
    options = options_for(config)
    bound = unknown_to_myself(domain) + 1
    for planner in ("asp", "procedural"):
        result = run_rounds(domain, planner, options, interactive=False, max_rounds=bound,
                            echo=lambda s: None)
        assert result.report == "OK", (
            f"{planner}: {result.report} after {len(result.rounds)} round(s), bound {bound}: "
            f"{result.rounds}\n{config.hatp()}")
        assert len(result.rounds) <= bound
        check_table1(domain_after(domain, result), result)


def domain_after(domain, result):
    """The model the last round planned on: the answers given so far applied (S12)."""
    from translator.driver import with_answer
    for entry in result.rounds:
        q = entry.get("question")
        if q is None:
            continue
        from translator.driver import world_value
        value = world_value(domain, q["entity"], q["attribute"])
        domain = with_answer(domain, q["entity"], q["attribute"], value, q["agent"])
    return domain
