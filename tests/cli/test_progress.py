"""Progress lines on stderr (translator/progress.py, cli.py --progress): what a long search
tells while it runs, and that a quick run or a redirected stderr stays quiet by default."""

import json
import re
import sys
from fractions import Fraction
from pathlib import Path

import pytest
from click.testing import CliRunner

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import cli  # noqa: E402
from translator import progress  # noqa: E402

SCENARIO = str(ROOT / "scenarios" / "clean_table_7.hatp")
OBJECTIVE = re.compile(r"objective (\[\[.*?\]\])")


def _solve(*args):
    res = CliRunner().invoke(cli.main, ["solve", *args], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout), res.stderr.splitlines()


def _objectives(lines):
    return [[[p, Fraction(str(v))] for p, v in json.loads(m.group(1))]
            for m in map(OBJECTIVE.search, lines) if m]


def _as_fractions(objective):
    return [[p, Fraction(str(v))] for p, v in objective]


@pytest.fixture
def clean_table_4u(tmp_path):
    """The unordered 4-tape clean-table: a search long enough for the procedural planner to
    pass 1,024 nodes (1.7 k), and for the ASP planner to wait on a solve."""
    from bench.generate import clean_table
    path = tmp_path / "ct4u.hatp"
    path.write_text(clean_table(4, agents=3, seed=1, roots="unordered"))
    return str(path)


def test_asp_progress_tells_each_horizon_and_the_proof():
    plan, lines = _solve(SCENARIO, "--progress", "--format", "json")
    assert lines and all(l.startswith("asp: horizon ") and l.endswith(" s") for l in lines)
    horizons = [int(re.match(r"asp: horizon (\d+):", l).group(1)) for l in lines]
    assert horizons == sorted(horizons) and set(horizons) == set(plan["stats"]["horizons"])
    last = plan["stats"]["horizons"][-1]
    best = [l for l in lines if f"horizon {last}: best within {last} ticks: a plan" in l]
    assert len(best) == 1
    assert _objectives(best) == [_as_fractions(plan["objective"])]
    assert f"no branch running past {last} ticks costs less" in lines[-1]
    # the models found on the way improve, down to the plan printed
    models = _objectives([l for l in lines if ": model " in l])
    assert models and models[-1] == _as_fractions(plan["objective"])
    assert all(a > b for a, b in zip(models, models[1:]))


def test_procedural_progress_tells_each_better_plan():
    plan, lines = _solve(SCENARIO, "--progress", "--format", "json", "--planner", "procedural")
    assert lines and all(l.startswith("procedural: better plan, objective ") for l in lines)
    found = _objectives(lines)
    assert found[-1] == _as_fractions(plan["objective"])
    assert all(a > b for a, b in zip(found, found[1:]))


@pytest.mark.parametrize("planner", ["asp", "procedural"])
@pytest.mark.parametrize("flag", [[], ["--no-progress"]])
def test_without_a_terminal_or_with_no_progress_the_run_is_quiet(planner, flag):
    # CliRunner's stderr is not a terminal: the default is then no lines
    _, lines = _solve(SCENARIO, "--planner", planner, "--format", "json", *flag)
    assert lines == []


@pytest.mark.parametrize("planner, prefix", [("asp", "asp: horizon "), ("procedural", "procedural: ")])
def test_the_time_limit_reports_every_better_plan_in_any_case(planner, prefix):
    plan, lines = _solve(SCENARIO, "--planner", planner, "--time-limit", "60", "--no-progress",
                         "--format", "json")
    assert lines and all(l.startswith(prefix) for l in lines)
    found = _objectives(lines)
    assert found and found[-1] == _as_fractions(plan["objective"])


def test_the_default_reports_when_stderr_is_a_terminal(monkeypatch):
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    assert cli._options(64, None, None, 1, False, (), False, None).progress == cli.PROGRESS_AFTER
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False, raising=False)
    assert cli._options(64, None, None, 1, False, (), False, None).progress is None
    assert cli._options(64, None, None, 1, False, (), False, True).progress == 0.0
    assert cli._options(64, None, None, 1, False, (), False, False).progress is None


def test_lines_start_only_once_the_run_has_lasted_long_enough(capsys):
    quiet = progress.Progress("asp", 3600.0)
    quiet.say("not yet")
    quiet.say("forced", always=True)
    loud = progress.Progress("asp", 0.0)
    loud.say("now")
    err = capsys.readouterr().err.splitlines()
    assert [l.rsplit(" at ", 1)[0] for l in err] == ["asp: forced", "asp: now"]


@pytest.mark.parametrize("planner, still", [
    ("procedural", "procedural: still searching: 1024 nodes, best plan objective "),
    ("asp", "asp: horizon 16: still searching plans within 16 ticks; the best so far: a plan"),
])
def test_a_long_search_says_it_is_still_searching(monkeypatch, clean_table_4u, planner, still):
    monkeypatch.setattr(progress, "EVERY", 0.0)     # a line at every check
    _, lines = _solve(clean_table_4u, "--planner", planner, "--progress", "--format", "json")
    assert any(l.startswith(still) for l in lines), lines
    monkeypatch.setattr(progress, "EVERY", 3600.0)
    _, lines = _solve(clean_table_4u, "--planner", planner, "--progress", "--format", "json")
    assert not any("still searching" in l for l in lines)


def test_the_still_searching_lines_thin_out_as_the_run_goes_on(monkeypatch):
    import time
    monkeypatch.setattr(progress, "EVERY", 5.0)
    p = progress.Progress("asp", 0.0)
    now = time.perf_counter()
    p.start, p.last = now - 60, now - 6          # a minute in: every 5 s
    assert p.quiet_for_long()
    p.start, p.last = now - 1000, now - 40       # 1,000 s in: every 50 s
    assert not p.quiet_for_long()
    p.last = now - 55
    assert p.quiet_for_long()
    p.start, p.last = now - 10 ** 5, now - 59    # never less often than every minute
    assert not p.quiet_for_long()
    p.last = now - 61
    assert p.quiet_for_long()


def test_run_reports_the_search_of_every_round():
    # 6.2: round 1 asks, round 2 plans on the same ground program; each round's search is told
    res = CliRunner().invoke(cli.main, ["run", str(ROOT / "scenarios" / "clean_table_6_2.hatp"),
                                        "--progress"], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    best = [l for l in res.stderr.splitlines() if ": best within " in l]
    assert len(best) == 2
    assert "a question of cost" in best[0] and "a plan of objective [[1, 6]]" in best[1]
