"""Mutated HDDL files and mutated plan files load or fail with a positioned HatpError, never
another exception (the fuzz corpus of tests/corpus/).

HDDL: the pair under tests/corpus/hddl/ (domain and problem), mutated on the tokens of the HDDL
reader's lexer with test_mutation.py's mutations; the result is parsed and checked.
Plans: the JSON plans the procedural planner finds for the scenarios (and for the HDDL pair),
mutated as JSON trees (a value replaced, deleted, duplicated, swapped or nudged) or as text (a
character deleted or inserted, a cut); the result is read (plan.parse_plan_text,
validate.result_from_json) and, when it reads, replayed by the validator, which must answer
with a list of problems.

Examples: 50 per property under the default hypothesis profile, 2000 under
HYPOTHESIS_PROFILE=long.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from mutations import KINDS, apply_mutation
from translator.frontend.checks import check_domain
from translator.errors import HatpError
from translator.frontend.load import load_scenario
from translator.frontend.hddl import parse_hddl
from translator.frontend.hddl_sexp import _lark as hddl_lark
from translator.options import PlanOptions
from translator.plan import parse_plan_text, to_json
from translator.procedural import solve as procedural
from translator.validator.plan_json import result_from_json
from translator.validator.validate import validate

ROOT = Path(__file__).resolve().parents[2]
CORPUS = Path(__file__).resolve().parents[1] / "corpus"
HDDL_DOMAIN = CORPUS / "hddl" / "domain.hddl"
HDDL_PROBLEM = CORPUS / "hddl" / "problem.hddl"


def assert_positioned(err: HatpError, texts: dict[str, str]) -> None:
    """The error is at a line and column of one of the files it may come from."""
    assert err.pos.file in texts, str(err)
    lines = texts[err.pos.file].split("\n")
    assert 1 <= err.pos.line <= len(lines), str(err)
    assert 1 <= err.pos.col <= len(lines[err.pos.line - 1]) + 1, str(err)
    assert err.message and "Traceback" not in err.message


# --------------------------------------------------------------------------- HDDL

HDDL_TEXTS = {"domain.hddl": HDDL_DOMAIN.read_text(), "problem.hddl": HDDL_PROBLEM.read_text()}


def hddl_spans(text: str) -> list[tuple[int, int, str]]:
    spans = []
    try:
        for tok in hddl_lark().lex(text):
            spans.append((tok.start_pos, tok.end_pos, tok.type))
    except Exception:  # a mutation may leave a character the lexer does not know
        pass
    return spans


def load_hddl(texts: dict[str, str]):
    domain = parse_hddl(texts["domain.hddl"], "domain.hddl", texts["problem.hddl"], "problem.hddl")
    return domain, check_domain(domain)


def test_the_hddl_pair_is_valid_and_solves():
    domain, _ = load_hddl(HDDL_TEXTS)
    result = procedural(domain, PlanOptions())
    assert result.report == "OK" and result.cost == 7
    assert validate(domain, result, PlanOptions()) == []


def test_hddl_mutations_change_the_text():
    text = HDDL_TEXTS["domain.hddl"]
    spans = hddl_spans(text)
    assert len(spans) > 100
    for kind in KINDS:
        assert any(apply_mutation(text, spans, kind, i, 31) != text for i in range(10)), kind


@st.composite
def mutated_hddl(draw) -> dict[str, str]:
    texts = dict(HDDL_TEXTS)
    for _ in range(draw(st.integers(1, 3))):
        name = draw(st.sampled_from(sorted(texts)))
        kind = draw(st.sampled_from(KINDS + ["rename"] * 3))
        i, j = draw(st.integers(0, 10 ** 6)), draw(st.integers(0, 10 ** 6))
        texts[name] = apply_mutation(texts[name], hddl_spans(texts[name]), kind, i, j)
    return texts


@given(mutated_hddl())
def test_mutated_hddl_loads_or_fails_with_a_position(texts):
    try:
        load_hddl(texts)
    except HatpError as err:
        assert_positioned(err, texts)


# --------------------------------------------------------------------------- plans

def _plans() -> list[tuple[str, object, dict]]:
    """(name, domain, JSON plan) for each scenario whose plan the procedural planner finds."""
    cases = []
    for path in sorted((ROOT / "scenarios").glob("*.hatp")):
        costs = path.with_name(path.stem + "_costs.py")
        domain, _ = load_scenario((str(path),), costs=str(costs) if costs.exists() else None)
        cases.append((path.name, domain, to_json(procedural(domain, PlanOptions()))))
    domain, _ = load_hddl(HDDL_TEXTS)
    cases.append(("delivery.hddl", domain, to_json(procedural(domain, PlanOptions()))))
    return cases


PLANS = _plans()
PLAN_FILE = "plan.json"

# what a mutation may put in place of a value: every JSON type, the edges of the numbers, the
# names the validator knows, and nesting
VALUES = [None, True, False, 0, 1, -1, 2, 99, 1.5, -0.25, 10 ** 15, 10 ** 16, 10 ** 400, 1e308,
          1e-300, "", "x", "NULL", "unknown", "known", '"s"', "OK", "QUESTION", "NO_PLAN",
          "information", "question", [], {}, [1], [[1]], {"a": 1}, [[[[[]]]]], "\u00e9"]


def json_paths(v, where=()) -> list[tuple]:
    out = [where]
    if isinstance(v, dict):
        for k, x in v.items():
            out += json_paths(x, where + (k,))
    elif isinstance(v, list):
        for k, x in enumerate(v):
            out += json_paths(x, where + (k,))
    return out


def get(v, where):
    for k in where:
        v = v[k]
    return v


def mutate_tree(plan, kind: str, i: int, j: int, value):
    """One mutation of the JSON tree: the node picked by i (another by j)."""
    paths = json_paths(plan)
    where = paths[i % len(paths)]
    other = get(plan, paths[j % len(paths)])
    if not where:
        return copy.deepcopy(value if kind == "replace" else other)
    parent, key = get(plan, where[:-1]), where[-1]
    node = parent[key]
    if kind == "replace":
        parent[key] = copy.deepcopy(value)
    elif kind == "graft":                       # a value found elsewhere in the plan
        parent[key] = copy.deepcopy(other)
    elif kind == "delete":
        del parent[key]
    elif kind == "nudge" and isinstance(node, (int, float)) and not isinstance(node, bool):
        parent[key] = node + (1 if j % 2 else -1)
    elif kind == "duplicate" and isinstance(parent, list):
        parent.insert(key, copy.deepcopy(node))
    elif kind == "swap" and isinstance(parent, list) and len(parent) > 1:
        k2 = j % len(parent)
        parent[key], parent[k2] = parent[k2], parent[key]
    return plan


TREE_KINDS = ["replace", "graft", "delete", "nudge", "duplicate", "swap"]
TEXT_PIECES = ["[", "]", "{", "}", ",", ":", '"', "\\", "0", "-", "1e999", "NaN", "null", " ",
               "\n", "\ud800", "\\ud800", "9" * 30]


@st.composite
def mutated_plans(draw):
    name, domain, plan = draw(st.sampled_from(PLANS))
    plan = copy.deepcopy(plan)
    for _ in range(draw(st.integers(1, 4))):
        plan = mutate_tree(plan, draw(st.sampled_from(TREE_KINDS)), draw(st.integers(0, 10 ** 6)),
                           draw(st.integers(0, 10 ** 6)), draw(st.sampled_from(VALUES)))
    text = json.dumps(plan, indent=2)
    if draw(st.integers(0, 3)) == 0:             # and sometimes the text itself
        for _ in range(draw(st.integers(1, 3))):
            at = draw(st.integers(0, len(text)))
            how = draw(st.sampled_from(["delete", "insert", "cut"]))
            if how == "delete":
                text = text[:at] + text[at + 1:]
            elif how == "insert":
                text = text[:at] + draw(st.sampled_from(TEXT_PIECES)) + text[at:]
            else:
                text = text[:at]
    return name, domain, text


def replay(domain, text: str):
    plan = parse_plan_text(PLAN_FILE, text)
    result = result_from_json(domain, plan.data, plan.pos)
    return validate(domain, result, PlanOptions())


@pytest.mark.parametrize("case", PLANS, ids=[c[0] for c in PLANS])
def test_unmutated_plans_replay_as_valid(case):
    name, domain, plan = case
    assert replay(domain, json.dumps(plan, indent=2)) == [], name


def test_a_wrong_value_is_reported_at_its_line():
    name, domain, plan = PLANS[0]
    plan = copy.deepcopy(plan)
    plan["tasks"][2]["cost"] = "two"
    text = json.dumps(plan, indent=2)
    with pytest.raises(HatpError) as info:
        replay(domain, text)
    line = next(k for k, l in enumerate(text.split("\n"), 1) if '"two"' in l)
    assert (info.value.pos.line, info.value.pos.col) == (line, text.split("\n")[line - 1].index('"two"') + 1)
    assert info.value.message.startswith("tasks[2].cost: expected a number")


@given(mutated_plans())
def test_mutated_plans_replay_or_fail_with_a_position(case):
    name, domain, text = case
    try:
        problems = replay(domain, text)
    except HatpError as err:
        assert_positioned(err, {PLAN_FILE: text})
    else:
        assert isinstance(problems, list) and all(isinstance(p, str) for p in problems), name
        for p in problems:
            p.encode("utf-8")                     # printable: no lone surrogate reaches stdout


@pytest.mark.parametrize("file, old, new, message", [
    ("problem.hddl", "(= (toll depot) 1)", "( (toll depot) 1)", "unknown predicate '('"),  # the fuzz's
    ("domain.hddl", "(at ?t ?from) (or", "((at ?t ?from)) (or", "expected a condition"),
    ("domain.hddl", "(not (in ?p ?t)) (at ?p ?l)", "(not (in ?p ?t)) ((at ?p ?l))", "unknown predicate '('"),
])
def test_a_list_where_a_name_belongs_is_a_positioned_error(file, old, new, message):
    texts = dict(HDDL_TEXTS)
    assert old in texts[file]
    texts[file] = texts[file].replace(old, new, 1)
    with pytest.raises(HatpError) as info:
        load_hddl(texts)
    assert_positioned(info.value, texts)
    assert message in info.value.message
    offset = texts[file].index(new)
    line = texts[file].count("\n", 0, offset) + 1
    assert info.value.pos.file == file and info.value.pos.line == line
