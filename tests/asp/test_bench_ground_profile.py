"""bench/ground_profile.py: its call table is the session's ground() calls, its totals the
program's, and its costliest statements come first."""

import importlib.util
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("ground_profile", ROOT / "bench" / "ground_profile.py")
ground_profile = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ground_profile)


def test_the_calls_cover_the_ticks_four_at_a_time_and_sum_to_the_atoms(capsys):
    from translator.asp.solve import AspSession
    from translator.frontend.load import load_scenario
    from translator.options import PlanOptions
    path = str(ROOT / "scenarios" / "clean_table_6_1.hatp")
    assert ground_profile.main([path, "--horizon", "8", "--top", "3"]) == 0
    out = capsys.readouterr().out
    calls = re.findall(r"^\| (step\(\d+\)(?: \.\. step\(\d+\))?|horizon\(\d+\)) \|", out, re.M)
    assert calls == ["step(1) .. step(4)", "step(5) .. step(8)", "step(9)", "horizon(8)"]
    sess = AspSession(load_scenario([path])[0], PlanOptions())
    sess._ground_to(8)
    total = int(re.search(r"^\| total \| [\d.]+ \| (\d+) \|", out, re.M).group(1))
    assert total == len(sess.ctl.symbolic_atoms)
    top = [float(x) for x in re.findall(r"^\| ([\d.]+) \| `", out, re.M)]
    assert len(top) == 3 and top == sorted(top, reverse=True)


def test_bad_input_is_an_error_line_and_exit_2(capsys, tmp_path):
    assert ground_profile.main([str(tmp_path / "missing.hatp")]) == 2
    assert "error:" in capsys.readouterr().err


def test_cost_functions_and_bounds_are_the_command_lines(capsys):
    # fetch_deliver.hatp's costs are functions of a Python file: without it, an error line
    path = str(ROOT / "scenarios" / "fetch_deliver.hatp")
    assert ground_profile.main([path]) == 2
    assert "cost function" in capsys.readouterr().err
    costs = str(ROOT / "scenarios" / "fetch_deliver_costs.py")
    assert ground_profile.main([path, "--costs", costs, "--max-steps", "12"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("base: ") and "| total |" in out
