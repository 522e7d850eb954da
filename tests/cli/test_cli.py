"""The command line as a user meets it: exit codes, `validate`, `run`, help (docs/output.md)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

import cli

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def invoke(*args: str):
    return CliRunner().invoke(cli.main, list(args), catch_exceptions=False)


@pytest.fixture(scope="module")
def plan_7(tmp_path_factory) -> Path:
    out = invoke("solve", str(SCENARIOS / "clean_table_7.hatp"), "--format", "json")
    assert out.exit_code == 0
    path = tmp_path_factory.mktemp("plans") / "plan7.json"
    path.write_text(out.stdout)
    return path


def test_validate_accepts_the_planners_own_plan(plan_7):
    out = invoke("validate", str(SCENARIOS / "clean_table_7.hatp"), "--plan", str(plan_7))
    assert out.exit_code == 0 and out.stdout.strip().endswith("valid")


def test_validate_rejects_a_plan_without_its_contradiction(plan_7, tmp_path):
    data = json.loads(plan_7.read_text())
    comm = next(t for t in data["tasks"] if t.get("communication") == "contradiction")
    data["tasks"] = [t for t in data["tasks"] if t["id"] != comm["id"]]
    for t in data["tasks"]:
        if not t["primitive"]:
            t["children"] = [c for c in t["children"] if c != comm["id"]]
    data["root"] = [r for r in data["root"] if r != comm["id"]]
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    out = invoke("validate", str(SCENARIOS / "clean_table_7.hatp"), "--plan", str(bad))
    assert out.exit_code == 1
    assert "problem(s)" in out.stdout


def test_validate_on_malformed_json_is_a_positioned_error(tmp_path):
    bad = tmp_path / "x.json"
    bad.write_text("{\n  oops")
    out = invoke("validate", str(SCENARIOS / "clean_table_7.hatp"), "--plan", str(bad))
    assert out.exit_code == 2
    assert out.stderr.startswith(f"{bad}:2:3: error: not a JSON plan")


def test_solve_exit_codes_question_is_zero_no_plan_is_one():
    question = invoke("solve", str(SCENARIOS / "clean_table_6_2.hatp"), "--format", "json")
    assert question.exit_code == 0 and json.loads(question.stdout)["report"] == "QUESTION"
    # With one step allowed the question is still reachable, but a complete plan never is;
    # run must then stop at the question: exit 1 (no complete plan).
    run = invoke("run", str(SCENARIOS / "clean_table_6_2.hatp"), "--max-steps", "1",
                 "--format", "json")
    assert run.exit_code == 1
    assert json.loads(run.stdout)["report"] in ("NO_PLAN", "QUESTION")


def test_run_lists_every_round_in_json():
    out = invoke("run", str(SCENARIOS / "clean_table_6_2.hatp"), "--format", "json")
    data = json.loads(out.stdout)
    assert out.exit_code == 0 and data["report"] == "OK"
    assert [r["report"] for r in data["rounds"]] == ["QUESTION", "OK"]
    assert data["rounds"][0]["answer"] == "BLUE_TRASHBIN"


def test_help_names_every_command():
    out = invoke("--help")
    for command in ("check", "translate", "solve", "run", "compare", "render", "validate"):
        assert command in out.stdout


@pytest.mark.parametrize("command", ["solve", "run"])
def test_the_asp_session_lives_until_the_process_ends(command, monkeypatch):
    # run_and_exit ends the process with os._exit so that nothing is freed; the ground
    # program is not freed before the plan is printed either: the session is retained
    retained = []
    monkeypatch.setattr(cli, "_RETAINED", retained)
    result = invoke(command, str(SCENARIOS / "clean_table_6_1.hatp"))
    assert result.exit_code == 0, result.output
    from translator.asp.solve import AspSession
    assert len(retained) == 1 and isinstance(retained[0], AspSession)
    assert len(retained[0].ctl.symbolic_atoms) > 0      # its ground program, not freed
