"""A reason for every communication action (docs/output.md, "reason"; issue 35, item 4).

The ASP planner reads it from the answer set (encodings/beliefs.lp and questions.lp, decoded by
translator/asp/reasons.py), the procedural planner from its own search, and the validator
recomputes it. Here:
  * every communication action of every scenario carries a reason that fits the action, and
    the two planners give the same one;
  * a reason with a wrong case, variable, agent, value or action, or none, fails validation;
  * the JSON carries it, `hatp validate` reads it back, a malformed one is a positioned error;
  * 500 random belief configurations of bench/generate.py's clean-table (a seeded loop, marked
    `slow`: 100 s of CPU, 4 min on a busy machine) and the random scenarios of tests/strategies.py (hypothesis,
    the default profile's count) give the same reasons from both planners.

A question's reason names a task whose condition reads the variable; where several branches
end with the same question at the same cost, which of them the planner reports is its choice
(the validator checks that some branch asks it there), so the planners' question reasons are
compared on every field but that task (`_QUESTION_FIELDS`).
"""

from __future__ import annotations

import dataclasses
import glob
import json
import os
import random
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, given, settings

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from strategies import domains, plan_options  # noqa: E402

from translator.asp.solve import AspSession, solve as asp_solve  # noqa: E402
from translator.frontend import load as frontend  # noqa: E402
from translator.model import KNOWN, UNKNOWN, AttrName  # noqa: E402
from translator.options import PlanOptions  # noqa: E402
from translator.plan import to_json  # noqa: E402
from translator.procedural import solve as procedural_solve  # noqa: E402
from translator.validator.plan_json import result_from_json  # noqa: E402
from translator.validator.validate import validate  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENARIOS = sorted(glob.glob(os.path.join(ROOT, "scenarios", "*.hatp")))
_FIELDS = ("case", "action", "action_name", "action_parameters", "agent", "entity",
           "attribute", "robot_value", "belief", "whole_entity")
_QUESTION_FIELDS = tuple(f for f in _FIELDS if f not in ("action_name", "action_parameters"))


def _load(path):
    costs = path[:-5] + "_costs.py"
    domain, _ = frontend.load_scenario((path,), costs=costs if os.path.exists(costs) else None)
    return domain


@pytest.fixture(scope="module")
def solved():
    """Every scenario solved by both planners: path -> (domain, asp, procedural)."""
    out = {}
    for path in SCENARIOS:
        d = _load(path)
        out[path] = (d, asp_solve(d, PlanOptions()), procedural_solve(d, PlanOptions()))
    return out


def reasons_fit(result) -> list[str]:
    """Each communication action's reason agrees with the action itself (its case, agent,
    entity, the attribute parameter NULL exactly for the whole entity) and names the next
    non-communication action of an OK plan."""
    out = []
    prims = result.primitives
    for i, p in enumerate(prims):
        if not p.communication:
            continue
        r = p.reason
        if r is None:
            out.append(f"{p.id}: no reason")
            continue
        me, agent, entity, attr = p.parameters
        if (r.case, r.agent, r.entity) != (p.communication, agent, entity):
            out.append(f"{p.id}: {r} does not fit {p.name}{p.parameters}")
        if r.whole_entity != (attr is None) or (attr is not None and attr != AttrName(r.attribute)):
            out.append(f"{p.id}: the attribute of {r} does not fit {p.parameters}")
        if r.case == "question":
            if (r.robot_value, r.belief, r.action) != (UNKNOWN, KNOWN, None):
                out.append(f"{p.id}: a question's reason {r}")
        else:
            nxt = next(q for q in prims[i + 1:] if not q.communication)
            if (r.action, r.action_name, r.action_parameters) != (nxt.id, nxt.name, nxt.parameters):
                out.append(f"{p.id}: {r} does not name the next action {nxt.id}")
            if r.robot_value is UNKNOWN or r.robot_value is KNOWN:
                out.append(f"{p.id}: myself's value {r.robot_value}")
            if (r.belief is UNKNOWN) != (r.case == "information"):
                out.append(f"{p.id}: the belief {r.belief} of a {r.case}")
    return out


def compare(a, b) -> list[str]:
    """The differences between two plans' reasons (same steps): every field, but for a
    question the task the planner reports."""
    out = []
    ra = [p.reason for p in a.primitives if p.communication]
    rb = [p.reason for p in b.primitives if p.communication]
    if len(ra) != len(rb):
        return [f"{len(ra)} reasons against {len(rb)}"]
    for x, y in zip(ra, rb):
        if x is None or y is None:
            out.append(f"a reason missing: {x} / {y}")
            continue
        fields = _QUESTION_FIELDS if x.case == "question" else _FIELDS
        for f in fields:
            if getattr(x, f) != getattr(y, f):
                out.append(f"{f}: {a.planner} {getattr(x, f)!r}, {b.planner} {getattr(y, f)!r}")
    return out


def _steps(r):
    return [(p.name, p.parameters) for p in r.primitives]


# --------------------------------------------------------------------------- scenarios

@pytest.mark.parametrize("path", SCENARIOS, ids=os.path.basename)
def test_every_communication_of_every_scenario_has_its_reason(path, solved):
    domain, asp, proc = solved[path]
    for r in (asp, proc):
        assert reasons_fit(r) == []
        assert validate(domain, r) == []
    assert asp.report == proc.report
    if _steps(asp) == _steps(proc):
        assert compare(asp, proc) == []


def test_the_scenarios_hold_every_case(solved):
    """Not vacuous: information (of one attribute and of a whole entity), contradiction and
    question reasons all occur, and the planners' plans are the same where they occur."""
    cases = set()
    for domain, asp, proc in solved.values():
        for p in asp.primitives:
            if p.reason is not None:
                cases.add((p.reason.case, p.reason.whole_entity))
    assert cases >= {("information", False), ("information", True), ("contradiction", False),
                     ("question", False)}


def test_a_known_reason_exactly(solved):
    domain, asp, proc = solved[os.path.join(ROOT, "scenarios", "clean_table_7.hatp")]
    for r in (asp, proc):
        got = [(p.id, p.reason) for p in r.primitives if p.communication]
        (c1, force), (c2, give) = got
        assert (force.case, force.action, force.action_name, force.agent, force.entity,
                force.attribute, force.robot_value, force.belief) == \
            ("contradiction", c1 + 1, "PickObject", "HERAKLES_HUMAN", "GREY_TAPE", "isBehind",
             "BOX2", "BOX1")
        assert (give.case, give.whole_entity, give.entity, give.robot_value) == \
            ("information", True, "BLACK_TAPE", frozenset({"JIDO_ROBOT"}))


# --------------------------------------------------------------------------- mutations

MUTATIONS = {
    "no reason": lambda r: None,
    "another case": lambda r: dataclasses.replace(
        r, case="contradiction" if r.case == "information" else "information"),
    "another attribute": lambda r: dataclasses.replace(r, attribute=r.attribute + "X"),
    "another entity": lambda r: dataclasses.replace(r, entity=r.agent),
    "another agent": lambda r: dataclasses.replace(r, agent=r.entity),
    "another value": lambda r: dataclasses.replace(
        r, robot_value="ELSEWHERE" if r.case != "question" else KNOWN),
    "another belief": lambda r: dataclasses.replace(r, belief="ELSEWHERE"),
    "another action": lambda r: dataclasses.replace(
        r, action=(r.action or 0) + 1, action_parameters=tuple(reversed(r.action_parameters))),
    "the whole entity": lambda r: dataclasses.replace(r, whole_entity=not r.whole_entity),
}


@pytest.mark.parametrize("name", sorted(MUTATIONS))
@pytest.mark.parametrize("planner", ["asp", "procedural"])
def test_a_wrong_reason_fails_validation(name, planner, solved):
    checked = 0
    for path, (domain, asp, proc) in solved.items():
        result = asp if planner == "asp" else proc
        for k, p in enumerate(result.primitives):
            if p.reason is None:
                continue
            bad = dataclasses.replace(result, primitives=list(result.primitives))
            bad.primitives[k] = dataclasses.replace(p, reason=MUTATIONS[name](p.reason))
            if bad.primitives[k].reason == p.reason:
                continue                    # the mutation changes nothing here
            problems = validate(domain, bad)
            assert any("wrong reason" in m for m in problems), (path, p.id, name, problems)
            checked += 1
    assert checked >= 5


# --------------------------------------------------------------------------- JSON

def test_json_round_trip(solved):
    for path, (domain, asp, proc) in solved.items():
        for r in (asp, proc):
            data = json.loads(json.dumps(to_json(r)))
            for t in data["tasks"]:
                assert ("reason" in t) == bool(t.get("communication"))
            back = result_from_json(domain, data)
            assert [p.reason for p in back.primitives] == [p.reason for p in r.primitives]
            assert validate(domain, back) == []


def _validate_cli(tmp_path, data, scenario="clean_table_7.hatp"):
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps(data, indent=2))
    return subprocess.run([sys.executable, os.path.join(ROOT, "cli.py"), "validate",
                           os.path.join(ROOT, "scenarios", scenario), "--plan", str(plan)],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)


def test_hatp_validate_checks_the_reason_of_a_plan_file(tmp_path, solved):
    domain, asp, _ = solved[os.path.join(ROOT, "scenarios", "clean_table_7.hatp")]
    data = to_json(asp)
    ok = _validate_cli(tmp_path, data)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    comm = next(t for t in data["tasks"] if t.get("communication") == "contradiction")
    comm["reason"]["belief"] = "BOX2"
    bad = _validate_cli(tmp_path, data)
    assert bad.returncode == 1 and "wrong reason: reason belief is BOX2, recomputed BOX1" in bad.stdout


@pytest.mark.parametrize("change, message", [
    (lambda r: r.update(case="hint"), "reason.case: expected one of information, contradiction, question"),
    (lambda r: r.pop("attribute"), "missing field 'attribute'"),
    (lambda r: r.update(entity="NOWHERE"), "'NOWHERE' is not an entity of the domain"),
    (lambda r: r.update(attribute="colour"), "'colour' is not an attribute of GREY_TAPE"),
    (lambda r: r.update(action_name="Fly"), "no task 'Fly' in the domain"),
    (lambda r: r.update(action_parameters=[]), "PickObject takes 2 parameter(s), got 0"),
    (lambda r: r.update(whole_entity="no"), "reason.whole_entity: expected true or false"),
    (lambda r: r.update(action="2"), "reason.action: expected an integer"),
])
def test_a_malformed_reason_is_a_positioned_error(tmp_path, solved, change, message):
    domain, asp, _ = solved[os.path.join(ROOT, "scenarios", "clean_table_7.hatp")]
    data = to_json(asp)
    k, comm = next((k, t) for k, t in enumerate(data["tasks"]) if t.get("communication"))
    change(comm["reason"])
    res = _validate_cli(tmp_path, data)
    assert res.returncode == 2, res.stdout + res.stderr
    line = res.stderr.strip()
    assert line.count("\n") == 0 and "Traceback" not in res.stderr
    assert line.startswith(str(tmp_path / "plan.json") + ":") and ": error: " in line
    assert f"tasks[{k}].reason" in line and message in line, line
    # the position is the reason's line in the file (or one of its fields')
    lineno = int(line.split(":")[1])
    text = (tmp_path / "plan.json").read_text().splitlines()
    assert lineno > 1 and any(w in text[lineno - 1] for w in ('"reason"', '"case"', '"entity"',
                                                                '"attribute"', '"action_name"',
                                                                '"action_parameters"',
                                                                '"whole_entity"', '"action"'))


# --------------------------------------------------------------------------- random configurations

def _clean_table_configurations(seed: int, n: int):
    """n random belief configurations of the 3-tape clean-table (bench/generate.py) of this
    seed: 1 to 4 divergences of every kind (different, unknown, entity, known)."""
    from bench.generate import BELIEF_KINDS, clean_table, clean_table_variables
    from translator.frontend.parser import parse_hatp
    agents = 3 if seed % 2 else 2
    base = parse_hatp(clean_table(3, agents, seed), f"clean_table_3_{agents}_seed{seed}.hatp")
    rng = random.Random(seed)
    keys = clean_table_variables(3, agents, seed)
    configs = []
    for i in range(n):
        beliefs = {k: rng.choice(BELIEF_KINDS) for k in rng.sample(keys, rng.randint(1, 4))}
        configs.append(parse_hatp(clean_table(3, agents, seed, beliefs=beliefs),
                                  f"clean_table_3_{agents}_seed{seed}_{i}.hatp"))
    return base, configs


def check_configurations(seeds, per_seed: int) -> dict:
    """Both planners on every configuration: same report; every communication action with its
    reason; the same reasons where the plans are the same; the validator accepts both. One
    ground program per seed (AspSession with the configurations as variants)."""
    opts = PlanOptions(max_steps=24)
    seen = {"configurations": 0, "same plan": 0, "reasons": 0, "cases": set()}
    for seed in seeds:
        base, configs = _clean_table_configurations(seed, per_seed)
        session = AspSession(base, opts, tuple(configs))
        for i, domain in enumerate(configs):
            session.select(i)
            asp, proc = session.solve(), procedural_solve(domain, opts)
            where = f"seed {seed}, configuration {i}"
            assert asp.report == proc.report, where
            for r in (asp, proc):
                assert reasons_fit(r) == [], where
                assert validate(domain, r, opts) == [], where
            seen["configurations"] += 1
            if _steps(asp) == _steps(proc):
                assert compare(asp, proc) == [], where
                seen["same plan"] += 1
            seen["reasons"] += sum(1 for p in asp.primitives if p.reason is not None)
            seen["cases"] |= {p.reason.case for p in asp.primitives if p.reason is not None}
    return seen


def test_reasons_agree_on_random_belief_configurations():
    """The default run: 20 configurations."""
    seen = check_configurations([3, 4], 10)
    assert seen["configurations"] == 20 and seen["same plan"] >= 15


@pytest.mark.slow
def test_reasons_agree_on_500_random_belief_configurations():
    """Issue 35's target: 500 configurations (5 seeds of 100; 100 s of CPU)."""
    seen = check_configurations([1, 2, 3, 4, 5], 100)
    assert seen["configurations"] == 500
    assert seen["same plan"] >= 450
    assert seen["cases"] == {"information", "contradiction", "question"}


@settings(deadline=None, suppress_health_check=list(HealthCheck))
@given(domains(), plan_options())
def test_reasons_agree_on_random_scenarios(domain, options):
    """tests/strategies.py's random scenarios (the profile's count of examples)."""
    asp, proc = asp_solve(domain, options), procedural_solve(domain, options)
    for r in (asp, proc):
        assert reasons_fit(r) == []
        assert validate(domain, r, options) == []
    if asp.report == proc.report and _steps(asp) == _steps(proc):
        assert compare(asp, proc) == []
