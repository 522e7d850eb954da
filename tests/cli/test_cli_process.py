"""`python cli.py` as a process: it ends through run_and_exit (os._exit, so that a large
ground program is not freed object by object), which must still hand over all of its output
and click's exit code: 0 a plan, 1 no plan, 2 bad input or usage."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "cli.py", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


def test_plan_printed_whole_through_a_pipe_and_exit_zero():
    done = cli("solve", "scenarios/clean_table_6_1.hatp", "--format", "json")
    assert done.returncode == 0
    plan = json.loads(done.stdout)          # the whole JSON document reached the pipe
    assert plan["report"] == "OK" and plan["tasks"]


def test_no_plan_exits_one_with_its_report():
    done = cli("run", "scenarios/clean_table_6_2.hatp", "--max-steps", "1", "--format", "json")
    assert done.returncode == 1
    assert json.loads(done.stdout)["report"] in ("NO_PLAN", "QUESTION")


def test_bad_input_exits_two_with_a_positioned_error():
    done = cli("check", "tests/bad/missing_semicolon.hatp")
    assert done.returncode == 2
    assert done.stderr.startswith("tests/bad/missing_semicolon.hatp:")
    assert ": error: " in done.stderr and "Traceback" not in done.stderr


def test_usage_error_exits_two_and_help_exits_zero():
    wrong = cli("solve", "--no-such-option")
    assert wrong.returncode == 2 and "No such option" in wrong.stderr
    helped = cli("--help")
    assert helped.returncode == 0 and "solve" in helped.stdout
