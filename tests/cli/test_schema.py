"""docs/plan.schema.json against the JSON the command line prints: `solve --format json` on
every scenario of scenarios/ with both planners, `run --format json` on every scenario with a
world block, and a NO_PLAN and an HDDL case; and outputs broken in one place each, which the
schema must reject (a schema that accepts everything would pass the first half)."""

from __future__ import annotations

import copy
import glob
import json
import os

import jsonschema
import pytest
from click.testing import CliRunner

from cli import main
from translator.frontend.load import load_scenario

from conftest import FEATURES

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCHEMA_PATH = os.path.join(ROOT, "docs", "plan.schema.json")
SCENARIOS = sorted(glob.glob(os.path.join(ROOT, "scenarios", "*.hatp")))
PLANNERS = ["asp", "procedural"]


def _schema() -> dict:
    with open(SCHEMA_PATH, encoding="utf-8") as fh:
        return json.load(fh)


VALIDATOR = jsonschema.Draft202012Validator(_schema())


def _costs_file(path: str) -> str | None:
    """scenarios/NAME_costs.py, the cost functions of scenarios/NAME.hatp, where there is one."""
    costs = path[:-5] + "_costs.py"
    return costs if os.path.exists(costs) else None


def _costs(path: str) -> list[str]:
    costs = _costs_file(path)
    return ["--costs", costs] if costs else []


def _has_world(path: str) -> bool:
    domain, _ = load_scenario((path,), costs=_costs_file(path))
    return bool(domain.problem is not None and domain.problem.world)


WORLD = [p for p in SCENARIOS if _has_world(p)]

_OUTPUTS: dict = {}


def cli_json(command: str, paths: list[str], planner: str, *extra: str) -> dict:
    """The JSON object a command prints on stdout (each command runs once per test session);
    its exit code is the one docs/output.md gives for its report."""
    key = (command, tuple(paths), planner, extra)
    if key not in _OUTPUTS:
        res = CliRunner().invoke(main, [command, *paths, *extra, "--planner", planner,
                                        "--format", "json"])
        assert res.exception is None or isinstance(res.exception, SystemExit), res.output
        data = json.loads(res.stdout)
        ok = ("OK", "QUESTION") if command == "solve" else ("OK",)
        assert res.exit_code == (0 if data["report"] in ok else 1), res.output
        _OUTPUTS[key] = data
    return copy.deepcopy(_OUTPUTS[key])


def errors(instance) -> list[str]:
    return [f"{'/'.join(map(str, e.absolute_path))}: {e.message}" for e in VALIDATOR.iter_errors(instance)]


def test_the_schema_is_a_draft_2020_12_schema():
    schema = _schema()
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(schema)


def test_every_scenario_is_seen():
    # the scenarios with a world block are those the paper's question rounds need
    assert len(SCENARIOS) >= 10
    assert {"clean_table_6_2.hatp", "question_in_select.hatp"} <= {os.path.basename(p) for p in WORLD}


@pytest.mark.parametrize("planner", PLANNERS)
@pytest.mark.parametrize("path", SCENARIOS, ids=os.path.basename)
def test_solve_json_matches_the_schema(path, planner):
    data = cli_json("solve", [path, *_costs(path)], planner)
    assert data["planner"] == planner
    assert errors(data) == []


@pytest.mark.parametrize("planner", PLANNERS)
@pytest.mark.parametrize("path", WORLD, ids=os.path.basename)
def test_run_json_matches_the_schema(path, planner):
    data = cli_json("run", [path, *_costs(path)], planner)
    assert data["rounds"], "a scenario with a world block and a question has rounds"
    assert errors(data) == []


@pytest.mark.parametrize("planner", PLANNERS)
def test_no_plan_json_matches_the_schema(planner):
    path = os.path.join(ROOT, "tests", "cases", "no_plan_past_several_horizons.hatp")
    data = cli_json("solve", [path], planner, "--max-steps", "12")
    assert data["report"] == "NO_PLAN"
    assert errors(data) == []


@pytest.mark.parametrize("planner", PLANNERS)
def test_hddl_json_matches_the_schema(planner):
    paths = [str(FEATURES / "synonymes-domain.hddl"), str(FEATURES / "synonymes.hddl")]
    data = cli_json("solve", paths, planner, "--max-steps", "8")
    assert data["report"] == "OK"
    assert any("method_name" in t for t in data["tasks"])
    assert errors(data) == []


# --------------------------------------------------------------------------- not vacuous

def _plan() -> dict:
    """A plan with a communication action, links and compounds (the paper's first example)."""
    return cli_json("solve", [os.path.join(ROOT, "scenarios", "clean_table_6_1.hatp")], "asp")


def _question() -> dict:
    return cli_json("solve", [os.path.join(ROOT, "scenarios", "clean_table_6_2.hatp")], "procedural")


def _rounds() -> dict:
    return cli_json("run", [os.path.join(ROOT, "scenarios", "clean_table_6_2.hatp")], "asp")


def _no_plan() -> dict:
    path = os.path.join(ROOT, "tests", "cases", "no_plan_past_several_horizons.hatp")
    return cli_json("solve", [path], "procedural", "--max-steps", "12")


def _first(data: dict, primitive: bool) -> dict:
    return next(t for t in data["tasks"] if t["primitive"] is primitive)


MUTATIONS = {
    "a required field missing": (_plan, lambda d: d.pop("makespan")),
    "an unknown top-level field": (_plan, lambda d: d.update(plan_length=5)),
    "optimal as a string": (_plan, lambda d: d.update(optimal="true")),
    "an unknown report": (_plan, lambda d: d.update(report="PARTIAL")),
    "an unknown planner": (_plan, lambda d: d.update(planner="clingo")),
    "an objective level of three numbers": (_plan, lambda d: d["objective"][0].append(0)),
    "a fractional priority": (_plan, lambda d: d["objective"][0].__setitem__(0, 1.5)),
    "a negative cost": (_plan, lambda d: d.update(cost=-1)),
    "a penalty as text": (_plan, lambda d: d["penalties"].update(wastedTime="2")),
    "a primitive task without its step": (_plan, lambda d: _first(d, True).pop("step")),
    "a primitive task with children": (_plan, lambda d: _first(d, True).update(children=[])),
    "an unknown communication type": (_plan, lambda d: _first(d, True).update(communication="chat")),
    "a duration of one number": (_plan, lambda d: _first(d, True).update(duration=[1])),
    "task id 0": (_plan, lambda d: _first(d, True).update(id=0)),
    "a compound task without its method": (_plan, lambda d: _first(d, False).pop("method")),
    "a parameter that is an object": (_plan, lambda d: _first(d, False)["parameters"].append({"x": 1})),
    "a link of another kind": (_plan, lambda d: d["links"][0].update(kind="temporal")),
    "a link with no variables": (_plan, lambda d: d["links"][0].update(variables=[])),
    "a stream of names": (_plan, lambda d: d["streams"].update(JIDO_ROBOT=["PickObject"])),
    "a question in a complete plan": (_plan, lambda d: d.update(
        question={"agent": "A", "entity": "E", "attribute": "a"})),
    "asp stats without ground_s": (_plan, lambda d: d["stats"].pop("ground_s")),
    "asp stats with an unknown key": (_plan, lambda d: d["stats"].update(nodes=3)),
    "a question result without the question": (_question, lambda d: d.update(question=None)),
    "a question result with two tasks": (_question, lambda d: d["tasks"].append(copy.deepcopy(d["tasks"][0]))),
    "a question without its agent": (_question, lambda d: d["question"].pop("agent")),
    "a reason of an unknown case": (_plan, lambda d: _first(d, True)["reason"].update(case="hint")),
    "a reason with an unknown field": (_plan, lambda d: _first(d, True)["reason"].update(why="x")),
    "a question without its reason": (_question, lambda d: d["tasks"][0].pop("reason")),
    "a question's reason of another case": (_question, lambda d: d["tasks"][0]["reason"].update(
        case="information")),
    "a reason without its variable": (_question, lambda d: d["tasks"][0]["reason"].pop("attribute")),
    "procedural stats without nodes": (_question, lambda d: d["stats"].pop("nodes")),
    "no plan with tasks": (_plan, lambda d: d.update(report="NO_PLAN")),
    "no plan with a cost": (_no_plan, lambda d: d.update(cost=3)),
    "no plan with a stream": (_no_plan, lambda d: d["streams"].update(JIDO=[])),
    "an answered round without its question": (_rounds, lambda d: d["rounds"][0].pop("question")),
    "a complete round with a question": (_rounds, lambda d: d["rounds"][-1].update(
        question=d["rounds"][0]["question"])),
    "round 0": (_rounds, lambda d: d["rounds"][0].update(round=0)),
}


# --------------------------------------------------------------------------- contingent trees

def _tree(path: str = os.path.join(ROOT, "scenarios", "clean_table_6_2.hatp"),
          planner: str = "asp", *extra: str) -> dict:
    key = ("tree", path, planner, extra)
    if key not in _OUTPUTS:
        res = CliRunner().invoke(main, ["solve", path, "--contingent", "--planner", planner,
                                        "--format", "json", *extra])
        assert res.exit_code == 0, res.output
        _OUTPUTS[key] = json.loads(res.stdout)
    return copy.deepcopy(_OUTPUTS[key])


def _nested_path(tmp_dir=[]) -> str:
    """A clean-table scenario with two questions in sequence (myself does not know where
    either tape is; the human does)."""
    if not tmp_dir:
        import tempfile
        from bench.generate import clean_table
        beliefs = {("HERAKLES_HUMAN", t, "isIn"): "known" for t in ("BLACK_TAPE", "GREY_TAPE")}
        d = tempfile.mkdtemp(prefix="hatp-schema-")
        path = os.path.join(d, "two_questions.hatp")
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(clean_table(2, 2, seed=1, beliefs=beliefs))
        tmp_dir.append(path)
    return tmp_dir[0]


def _nested() -> dict:
    return _tree(_nested_path(), "procedural")


def _cut() -> dict:
    return _tree(_nested_path(), "procedural", "--max-questions", "1")


@pytest.mark.parametrize("planner", PLANNERS)
def test_contingent_json_matches_the_schema(planner):
    for data in (_tree(planner=planner), _tree(_nested_path(), planner),
                 _tree(_nested_path(), planner, "--max-questions", "1")):
        assert data["contingent"] is True
        assert errors(data) == []
    nested = _tree(_nested_path(), planner)
    assert all(b["tree"] is not None for b in nested["branches"])
    cut = _tree(_nested_path(), planner, "--max-questions", "1")
    assert {b["stopped"] for b in cut["branches"]} == {"max_questions"}


MUTATIONS.update({
    "a tree without its branches": (_tree, lambda d: d.pop("branches")),
    "a tree with no branch": (_tree, lambda d: d.update(branches=[])),
    "a tree that is not contingent": (_tree, lambda d: d.update(contingent=False)),
    "a tree with a plan's field": (_tree, lambda d: d.update(report="OK")),
    "a tree whose question is a complete plan": (_tree, lambda d: d["question"].update(
        plan=cli_json("solve", [os.path.join(ROOT, "scenarios", "clean_table_6_1.hatp")], "asp"))),
    "a prefix step 0": (_tree, lambda d: d["prefix"].append({"step": 0, "name": "A", "parameters": []})),
    "a branch without its answer": (_tree, lambda d: d["branches"][1].pop("answer")),
    "an OK branch without its objective": (_tree, lambda d: d["branches"][1].update(objective=None)),
    "a NO_PLAN branch with an objective": (_tree, lambda d: d["branches"][0].update(objective=[[1, 6]])),
    "a branch with neither plan nor tree": (_tree, lambda d: d["branches"][1].update(plan=None)),
    "a branch with a plan and a tree": (_nested, lambda d: d["branches"][0].update(
        plan=d["branches"][0]["tree"]["branches"][0]["plan"])),
    "an OK branch whose plan is NO_PLAN": (_tree, lambda d: d["branches"][1].update(
        plan=d["branches"][0]["plan"])),
    "an unknown reason to stop": (_cut, lambda d: d["branches"][0].update(stopped="tired")),
    "a stopped branch that is OK": (_nested, lambda d: d["branches"][0]["tree"]["branches"][1].update(
        stopped="max_questions")),
    "a worst leaf without answers": (_tree, lambda d: d["worst"].update(answers=[])),
    "a best leaf of an unknown report": (_tree, lambda d: d["best"].update(report="MAYBE")),
})


@pytest.mark.parametrize("name", sorted(MUTATIONS))
def test_a_broken_output_is_rejected(name):
    make, mutate = MUTATIONS[name]
    data = make()
    assert errors(data) == []           # the output as printed is valid ...
    mutate(data)
    assert errors(data), f"{name}: accepted"   # ... and broken in one place it is not


# --------------------------------------------------------------------------- docs/output.md

def test_output_md_names_every_command_option_and_json_field():
    """docs/output.md documents the command line as cli.py defines it and the JSON as the
    schema does: a command, option or field added without its documentation fails here."""
    with open(os.path.join(ROOT, "docs", "output.md"), encoding="utf-8") as fh:
        doc = fh.read()
    missing = []
    for name, command in main.commands.items():
        if f"`{name}`" not in doc:
            missing.append(name)
        for param in command.params:
            for opt in list(param.opts) + list(param.secondary_opts):
                if opt.startswith("-") and opt not in ("-h", "--help") and f"`{opt}" not in doc:
                    missing.append(f"{name} {opt}")
    schema = _schema()
    fields = list(schema["$defs"]["plan"]["properties"])
    for kind in ("contingent", "branch", "leaf"):
        fields += list(schema["$defs"][kind]["properties"])
    fields += list(schema["$defs"]["contingent"]["properties"]["question"]["properties"])
    for kind in ("primitive", "compound", "round", "reason"):
        fields += list(schema["$defs"][kind]["properties"])
    for kind in ("asp_stats", "procedural_stats"):
        fields += list(schema["$defs"][kind]["properties"])
    missing += [f for f in fields if f"`{f}`" not in doc]
    assert missing == []


def test_the_json_example_of_output_md_matches_the_schema():
    import re
    with open(os.path.join(ROOT, "docs", "output.md"), encoding="utf-8") as fh:
        blocks = re.findall(r"```json\n(.*?)```", fh.read(), re.S)
    assert blocks
    for block in blocks:
        assert errors(json.loads(block)) == []
