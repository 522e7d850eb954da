"""Every option checked, as the user meets it: `python3 cli.py ...` as a separate process.

Numeric options out of their range are click's usage errors (exit 2, an `Error: Invalid value
for '--option'` line, no traceback), and the boundary values still plan. `--no-rule` accepts
only the domain's rule names; a `world` block cannot give one variable two values; a costs
module's sys.exit and KeyboardInterrupt are the module's positioned errors; the end of input
at the `--interactive` prompt exits 3, and Ctrl-C exits 130, each with one line on stderr.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from translator.options import MAX_STEPS, MAX_THREADS, PlanOptions

ROOT = Path(__file__).resolve().parents[2]
CT61 = "scenarios/clean_table_6_1.hatp"      # 5 actions, objective [[1, 7]]; no social rules
CT62 = "scenarios/clean_table_6_2.hatp"      # a question, answered by its world block
WASTED = "scenarios/wasted_time.hatp"        # one rule, wastedTime: [[1, 9]]; without [[1, 8]]
FETCH = "scenarios/fetch_deliver.hatp"       # calls costFn and durationFn of its costs module


def cli(*args: str, stdin: str = "") -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "cli.py", *args], cwd=ROOT, capture_output=True,
                          text=True, input=stdin, timeout=300)


def one_line(stderr: str) -> str:
    """The single line on stderr, with no traceback."""
    assert "Traceback" not in stderr
    lines = stderr.splitlines()
    assert len(lines) == 1, stderr
    return lines[0]


def usage_error(done: subprocess.CompletedProcess, option: str) -> str:
    """click's usage error for `option`: exit 2, a usage line and a hint may come first, then
    one `Error:` line; the text after `Invalid value for '--option': ` is returned."""
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr and done.stdout == ""
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("Error:")]
    assert len(errors) == 1 and lines[-1] == errors[0], done.stderr
    assert all(line.startswith(("Usage:", "Try ")) for line in lines[:-1]), done.stderr
    head = f"Error: Invalid value for '{option}': "
    assert errors[0].startswith(head), errors[0]
    return errors[0][len(head):]


def planned(done: subprocess.CompletedProcess) -> dict:
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr and "Error" not in done.stderr
    return json.loads(done.stdout)


# --------------------------------------------------------------------------- numeric ranges

@pytest.mark.parametrize("option, value, says", [
    ("--max-steps", "0", f"0 is not in the range 1<=x<={MAX_STEPS}."),
    ("--max-steps", "-1", f"-1 is not in the range 1<=x<={MAX_STEPS}."),
    ("--max-steps", str(MAX_STEPS + 1), f"{MAX_STEPS + 1} is not in the range"),
    ("--max-steps", "3000000000", "is not in the range"),      # would wrap in clingo
    ("--max-depth", "0", f"0 is not in the range 1<=x<={MAX_STEPS}."),
    ("--max-depth", str(MAX_STEPS + 1), "is not in the range"),
    ("--time-limit", "-5", "-5.0 is not in the range x>0."),
    ("--time-limit", "0", "0.0 is not in the range x>0."),
    ("--time-limit", "nan", "nan is not a finite number of seconds."),
    ("--time-limit", "inf", "inf is not a finite number of seconds."),
    ("--time-limit", "-inf", "-inf is not in the range x>0."),
    ("--threads", "0", f"0 is not in the range 1<=x<={MAX_THREADS}."),
    ("--threads", "100000", f"100000 is not in the range 1<=x<={MAX_THREADS}."),
    ("--threads", str(MAX_THREADS + 1), "is not in the range"),   # clasp's lookahead solver
    ("--threads", "64", "is not in the range"),
])
def test_a_numeric_option_out_of_range_is_a_usage_error(option, value, says):
    assert says in usage_error(cli("solve", CT61, option, value), option)


def test_max_rounds_below_one_is_a_usage_error():
    assert "0 is not in the range x>=1." in usage_error(cli("run", CT62, "--max-rounds", "0"),
                                                         "--max-rounds")


@pytest.mark.parametrize("options", [
    ("--max-steps", str(MAX_STEPS)),
    ("--max-depth", str(MAX_STEPS)),
    ("--max-depth", "1"),                      # 6.1's actions are the root tasks' children
    ("--threads", str(MAX_THREADS)),
    ("--time-limit", "1e300"),
])
def test_the_accepted_boundary_values_still_plan(options):
    plan = planned(cli("solve", CT61, "--format", "json", *options))
    assert plan["report"] == "OK" and plan["objective"] == [[1, 7]]
    assert len(plan["tasks"]) > 0


def test_the_lowest_bounds_are_accepted_and_answered():
    """1 step, one round: accepted, and the answer is "no plan" (exit 1), not an option
    error."""
    done = cli("solve", CT61, "--format", "json", "--max-steps", "1")
    assert done.returncode == 1 and "Error" not in done.stderr, done.stderr
    assert json.loads(done.stdout)["report"] == "NO_PLAN"
    done = cli("run", CT62, "--max-rounds", "1")
    assert done.returncode == 1 and "Error" not in done.stderr, done.stderr
    assert "stopped after 1 rounds with a question still open" in done.stdout


def test_a_tiny_time_limit_is_accepted():
    done = cli("solve", CT61, "--format", "json", "--time-limit", "1e-9")
    assert done.returncode in (0, 1) and "Error" not in done.stderr, done.stderr
    assert json.loads(done.stdout)["report"] in ("OK", "NO_PLAN")


def test_help_says_each_range_and_default():
    text = "".join(cli("solve", "--help").stdout.split())      # click wraps at any space
    assert f"[default:64;1<=x<={MAX_STEPS}]" in text
    assert f"(default:--max-steps).[1<=x<={MAX_STEPS}]" in text
    assert f"[default:1;1<=x<={MAX_THREADS}]" in text
    assert "(default:none)" in text and "[x>0]" in text
    assert "[default:10;x>=1]" in "".join(cli("run", "--help").stdout.split())


def test_plan_options_refuse_what_the_planners_cannot_represent():
    for bad in ({"max_steps": MAX_STEPS + 1}, {"max_steps": -1}, {"max_depth": MAX_STEPS + 1},
                {"threads": 0}, {"threads": MAX_THREADS + 1}, {"time_limit": float("nan")},
                {"time_limit": float("inf")}, {"time_limit": 0.0}):
        with pytest.raises(ValueError):
            PlanOptions(**bad)
    assert PlanOptions(max_steps=MAX_STEPS, max_depth=MAX_STEPS, threads=MAX_THREADS,
                       time_limit=1e300).depth_bound == MAX_STEPS


# --------------------------------------------------------------------------- --no-rule

def test_a_rule_name_of_another_case_is_refused_naming_the_rules():
    says = usage_error(cli("solve", WASTED, "--no-rule", "wastedtime"), "--no-rule")
    assert says == ("'wastedtime' is not a social rule of the domain (names are "
                    "case-sensitive: did you mean 'wastedTime'?); it declares: wastedTime.")


def test_an_unknown_rule_name_is_refused_in_every_planning_command():
    for command in ("solve", "translate", "compare", "run"):
        says = usage_error(cli(command, WASTED, "--no-rule", "wastedTime", "--no-rule", "lazy"),
                           "--no-rule")
        assert says == "'lazy' is not a social rule of the domain; it declares: wastedTime."


def test_a_domain_without_rules_says_so():
    says = usage_error(cli("solve", CT61, "--no-rule", "wastedTime"), "--no-rule")
    assert says == "'wastedTime': the domain declares no social rules."


def test_a_declared_rule_is_switched_off():
    """Figure 2 with the rule, Figure 1 without (docs/scenarios.md)."""
    assert planned(cli("solve", WASTED, "--format", "json"))["objective"] == [[1, 9]]
    off = planned(cli("solve", WASTED, "--format", "json", "--no-rule", "wastedTime"))
    assert off["objective"] == [[1, 8]]


# --------------------------------------------------------------------------- world block

def _world(tmp_path: Path, *extra: str) -> tuple[Path, int]:
    """6.2 with statements added to its world block, and the line of its own one."""
    lines = (ROOT / CT62).read_text().splitlines()
    first = next(i for i, line in enumerate(lines) if "BLACK_TAPE.isIn = BLUE_TRASHBIN;" in line
                 and i > next(j for j, l in enumerate(lines) if l.strip() == "world {"))
    lines[first + 1:first + 1] = [f"    {s}" for s in extra]
    path = tmp_path / "world.hatp"
    path.write_text("\n".join(lines) + "\n")
    return path, first + 1


def test_a_second_value_in_the_world_block_is_an_error_at_it(tmp_path):
    path, line = _world(tmp_path, "BLACK_TAPE.isIn = PINK_TRASHBIN;")
    for command in ("check", "run"):
        done = cli(command, str(path))
        assert done.returncode == 2 and done.stdout == ""
        assert one_line(done.stderr) == (
            f"{path}:{line + 1}:5: error: BLACK_TAPE.isIn is given a second value in the world "
            f"block: PINK_TRASHBIN here, BLUE_TRASHBIN at {path}:{line}:5")


def test_the_same_world_value_twice_is_no_conflict(tmp_path):
    path, _ = _world(tmp_path, "BLACK_TAPE.isIn = BLUE_TRASHBIN;")
    done = cli("run", str(path))
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr
    assert "answer: BLACK_TAPE.isIn = BLUE_TRASHBIN (from the world block)" in done.stdout


# --------------------------------------------------------------------------- costs module

COSTS_AT_LOAD = {
    "exit": ("import sys\nsys.exit(7)\n", 2, "the costs module failed to load: it called "
                                             "sys.exit(7)"),
    "interrupt": ("X = 1\nraise KeyboardInterrupt\n", 2, "the costs module failed to load: it "
                                                         "raised KeyboardInterrupt"),
}


@pytest.mark.parametrize("case", sorted(COSTS_AT_LOAD))
def test_a_costs_module_ending_the_process_while_loading_is_its_error(tmp_path, case):
    text, line, message = COSTS_AT_LOAD[case]
    costs = tmp_path / "costs.py"
    costs.write_text(text)
    for command in ("check", "solve"):
        done = cli(command, FETCH, "--costs", str(costs))
        assert done.returncode == 2 and done.stdout == ""
        assert one_line(done.stderr) == f"{costs}:{line}:1: error: {message}"


@pytest.mark.parametrize("raises, says", [("import sys; sys.exit(7)", "it called sys.exit(7)"),
                                          ("raise KeyboardInterrupt", "it raised KeyboardInterrupt")])
@pytest.mark.parametrize("planner", ["asp", "procedural"])
def test_a_cost_function_ending_the_process_is_the_modules_error(tmp_path, raises, says, planner):
    costs = tmp_path / "costs.py"
    costs.write_text(f"def costFn(x):\n    {raises}\n\n\ndef durationFn(lo, hi):\n"
                     f"    return (lo, hi)\n")
    done = cli("solve", FETCH, "--costs", str(costs), "--planner", planner)
    assert done.returncode == 2 and done.stdout == ""
    line = one_line(done.stderr)
    assert line.startswith(f"{costs}:2:1: error: cost function 'costFn' failed: {says} "
                           f"(called at {FETCH}:"), line


# --------------------------------------------------------------------------- exit codes 3, 130

def test_end_of_input_at_the_interactive_prompt_exits_three():
    done = cli("run", CT62, "--interactive", stdin="")
    assert done.returncode == 3
    assert one_line(done.stderr) == ("error: end of input at the prompt: HERAKLES_HUMAN's "
                                     "answer about BLACK_TAPE.isIn was not given")
    assert "QUESTION to HERAKLES_HUMAN about BLACK_TAPE.isIn" in done.stdout


def test_the_driver_says_which_question_the_ended_input_left_open():
    from translator.driver import NoAnswer, run_rounds
    from translator.frontend.load import load_scenario
    domain, _ = load_scenario((str(ROOT / CT62),))

    def ended(prompt, choices):
        assert "BLACK_TAPE.isIn" in prompt and "BLUE_TRASHBIN" in choices
        raise EOFError

    with pytest.raises(NoAnswer, match="HERAKLES_HUMAN's answer about BLACK_TAPE.isIn"):
        run_rounds(domain, "procedural", PlanOptions(), interactive=True, echo=lambda s: None,
                   ask_user=ended)


def test_an_answer_at_the_prompt_plans():
    done = cli("run", CT62, "--interactive", stdin="BLUE_TRASHBIN\n")
    assert done.returncode == 0 and "report: OK" in done.stdout, done.stderr


def test_help_tells_the_exit_codes():
    text = cli("--help").stdout
    for code, meaning in (("0", "a plan"), ("1", "no plan"), ("2", "bad input"),
                          ("3", "the input ended at the prompt"), ("130", "interrupted")):
        assert any(line.split()[:1] == [code] and meaning in line
                   for line in text.splitlines()), (code, text)


def _start(*args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "cli.py", *args], cwd=ROOT, stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _interrupt(proc: subprocess.Popen) -> tuple[int, str]:
    assert proc.poll() is None, "the run ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    return proc.returncode, err.decode()


def test_ctrl_c_during_a_long_solve_exits_130(tmp_path):
    """An unordered 8-tape clean-table takes about a minute to prove optimal: interrupted
    after 2 s, inside clingo's grounding or solving, the process ends with 130 and one line."""
    from bench.generate import clean_table
    path = tmp_path / "ct8u.hatp"
    path.write_text(clean_table(8, seed=1, roots="unordered"))
    for planner in ("asp", "procedural"):
        proc = _start("solve", str(path), "--planner", planner, "--no-progress")
        time.sleep(2)
        code, err = _interrupt(proc)
        assert code == 130 and one_line(err) == "interrupted", (planner, err)


def test_ctrl_c_at_the_interactive_prompt_exits_130():
    proc = _start("run", CT62, "--interactive")
    seen = b""
    deadline = time.monotonic() + 120
    while b"what is BLACK_TAPE.isIn?" not in seen and time.monotonic() < deadline:
        chunk = os.read(proc.stdout.fileno(), 4096)
        if not chunk:
            break
        seen += chunk
    assert b"what is BLACK_TAPE.isIn?" in seen, seen
    code, err = _interrupt(proc)
    assert code == 130 and one_line(err) == "interrupted", err
