"""`hatp sweep` (docs/sweep.md): the --vary file, the shared program, the executions,
the rows, the summary and the plots.

The small sweeps are divergences of scenarios/clean_table_7.hatp, whose plan (docs/scenarios.md)
has a contradiction about where the grey tape is hidden and an information about the black
tape: the human believes GREY_TAPE.isBehind = BOX1 where myself believes BOX2.
"""

from __future__ import annotations

import csv
import os
import random
import signal
import xml.etree.ElementTree as ET

import pytest
from click.testing import CliRunner

import cli
from translator.asp.solve import solve as asp_solve
from translator.errors import HatpError
from translator.frontend.load import load_scenario
from translator.options import PlanOptions
from translator.sweep import engine, results
from translator.sweep.command import Bar, selected
from translator.sweep.vary import parse_vary
from translator.sweep.worker import Planner, SweepJob

CT7 = "scenarios/clean_table_7.hatp"
CT62 = "scenarios/clean_table_6_2.hatp"
OPTS = PlanOptions(max_steps=20)

# off: the contradiction; BOX2: the human believes what myself believes; known: myself does
# not know, the human does (a question, answered BOX2, myself's value, with --run)
HAND = "GREY_TAPE(HERAKLES_HUMAN).isBehind = BOX2 | known;\n"
# four entries of every form: an object, unknown, known, a set, an added value
WIDE = """\
GREY_TAPE(HERAKLES_HUMAN).isBehind = BOX2 | known;
WHITE_TAPE(HERAKLES_HUMAN).isReachableBy = {HERAKLES_HUMAN} | unknown;
BLACK_TAPE(JIDO_ROBOT).isOn = unknown;
PINK_TRASHBIN(HERAKLES_HUMAN).isReachableBy <<= JIDO_ROBOT;
"""


def _base(path=CT7):
    return load_scenario((path,))[0]


def _job(tmp_path, text, planner="asp", run=False, path=CT7):
    vary = tmp_path / "sweep.vary"
    vary.write_text(text)
    return SweepJob((path,), None, None, str(vary), text, OPTS, planner, run)


def _no_time(rows):
    return [{k: v for k, v in r.items() if k not in ("time_s", "cpu_s")} for r in rows]


# ------------------------------------------------------------------ bad --vary files

BAD = [
    ("WHITE_TAPE(HERAKLES_HUMAN).isOn = unknown |;\n", 1, 44, "unexpected ';'"),
    ("WHITE_TAPE(HERAKLES_HUMAN).isOn = ;\n", 1, 35, "unexpected ';'"),
    ("// nothing\n", 1, 1, "no varied belief"),
    ("NOPE_TAPE(HERAKLES_HUMAN).isOn = unknown;\n", 1, 34, "undeclared object NOPE_TAPE"),
    ("WHITE_TAPE(HERAKLES_HUMAN).isUnder = unknown;\n", 1, 38, "undeclared attribute isUnder"),
    ("\nWHITE_TAPE(HERAKLES_HUMAN).isOn = unknown | BOX1;\n", 2, 45, "type mismatch"),
    ("WHITE_TAPE(JIDO_ROBOT).isOn = known;\n", 1, 31, "'known' is only for agents other than myself"),
    ("WHITE_TAPE(HERAKLES_HUMAN).isOn = unknown | unknown;\n", 1, 45, "alternative of this entry twice"),
    ("WHITE_TAPE(HERAKLES_HUMAN).isOn = unknown;\nWHITE_TAPE(HERAKLES_HUMAN).isOn = NULL;\n", 2, 1,
     "varied twice"),
    # known for the human makes myself's value unknown: myself's own entry is the same belief
    ("GREY_TAPE(HERAKLES_HUMAN).isBehind = known;\nGREY_TAPE(JIDO_ROBOT).isBehind = unknown;\n", 2, 1,
     "GREY_TAPE(JIDO_ROBOT).isBehind is varied twice"),
    ("WHITE_TAPE(HERAKLES_HUMAN).isOn = {EXP_TABLE};\n", 1, 35, "is not a set"),
    ("WHITE_TAPE(HERAKLES_HUMAN).isReachableBy = JIDO_ROBOT;\n", 1, 44, "is a set"),
    ("WHITE_TAPE(HERAKLES_HUMAN).isOn = unknown;\nworld { WHITE_TAPE(HERAKLES_HUMAN).isOn = EXP_TABLE; }\n",
     2, 9, "the world block gives the true values"),
]


@pytest.mark.parametrize("text, line, col, message", BAD)
def test_bad_vary_entries_are_positioned_errors(text, line, col, message):
    with pytest.raises(HatpError) as err:
        parse_vary(text, "bad.vary", _base())
    assert (err.value.pos.file, err.value.pos.line, err.value.pos.col) == ("bad.vary", line, col)
    assert message in err.value.message


def test_world_answer_the_scenario_gives_is_an_error():
    text = "BLACK_TAPE(HERAKLES_HUMAN).isIn = unknown;\nworld { BLACK_TAPE.isIn = BLUE_TRASHBIN; }\n"
    with pytest.raises(HatpError) as err:
        parse_vary(text, "w.vary", _base(CT62))
    assert (err.value.pos.line, err.value.pos.col) == (2, 9)
    assert "world block gives BLACK_TAPE.isIn already" in err.value.message


def test_the_command_prints_one_positioned_line_and_exits_2(tmp_path):
    vary = tmp_path / "bad.vary"
    vary.write_text("\n  WHITE_TAPE(HERAKLES_HUMAN).isOn = unknown | BOX1;\n")
    res = CliRunner().invoke(cli.main, ["sweep", CT7, "--vary", str(vary)])
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines() if hasattr(res, "stderr") else res.output.strip().splitlines()
    assert lines == [f"{vary}:2:47: error: type mismatch: isOn holds a Table, BOX1 is of type Box"] or \
        (len(lines) == 1 and lines[0].startswith(f"{vary}:2:47: error: type mismatch"))
    missing = CliRunner().invoke(cli.main, ["sweep", CT7, "--vary", str(tmp_path / "none.vary")])
    assert missing.exit_code == 2
    assert f"{tmp_path / 'none.vary'}:1:1: error: cannot read the --vary file" in missing.output


# ------------------------------------------------------------------ configurations

def test_known_adds_myself_unknown_and_the_world_answer():
    spec = parse_vary(HAND, "h.vary", _base())
    (entry,) = spec.entries
    assert spec.total == 3 and [a.label for a in entry.alternatives] == ["BOX2", "known"]
    known = entry.alternatives[1]
    assert [(iv.agent, iv.value) for iv in known.initial] == [("JIDO_ROBOT", known.initial[0].value),
                                                             ("HERAKLES_HUMAN", known.initial[1].value)]
    assert str(known.initial[0].value) == "unknown" and str(known.initial[1].value) == "known"
    # myself's value in the scenario answers the question
    assert [(iv.entity, iv.attr, iv.value) for iv in known.world] == [("GREY_TAPE", "isBehind", "BOX2")]
    # the vary file's own world block, when given, answers instead
    other = parse_vary(HAND + "world { GREY_TAPE.isBehind = BOX1; }\n", "h.vary", _base())
    assert [iv.value for iv in other.entries[0].alternatives[1].world] == ["BOX1"]


def test_choices_are_the_mixed_radix_digits_of_the_index():
    spec = parse_vary(WIDE, "w.vary", _base())
    assert spec.radices == (3, 3, 2, 2) and spec.total == 36
    seen = set()
    for i in range(spec.total):
        c = spec.choices(i)
        assert spec.index(c) == i
        seen.add(c)
    assert len(seen) == 36
    assert spec.choices(1) == (1, 0, 0, 0) and spec.choices(3) == (0, 1, 0, 0)


def test_sample_is_seeded_distinct_and_sorted():
    spec = parse_vary(WIDE, "w.vary", _base())
    a = selected(spec, 10, seed=3)
    assert a == selected(spec, 10, seed=3) and a == sorted(set(a)) and len(a) == 10
    assert a != selected(spec, 10, seed=4)
    assert selected(spec, 100, seed=3) == list(range(36))


def test_the_shared_program_plans_each_configuration_as_its_own_program(tmp_path):
    """The worker's one program (the scenario and each alternative alone as variants) gives
    every combination, which no variant is, the plan of a program of that combination."""
    job = _job(tmp_path, WIDE)
    planner = Planner(job)
    spec, base = planner.spec, planner.base
    kinds = set()
    for i in [0, 35] + random.Random(5).sample(range(1, 35), 7):
        (row,) = planner.plan(i)
        fresh = asp_solve(spec.configuration(base, spec.choices(i)), OPTS)
        counts = {c: sum(1 for p in fresh.primitives if p.communication == c)
                  for c in ("information", "contradiction", "question")}
        assert (row["report"], row["objective"], row["optimal"], row["actions"]) == \
            (fresh.report, results_objective(fresh), fresh.optimal, len(fresh.primitives)), i
        assert {c: row[c] for c in counts} == counts, i
        kinds.add(row["report"])
    assert {"OK", "QUESTION"} <= kinds


def results_objective(r):
    import json
    from translator.plan import value_to_json
    return json.dumps([[p, value_to_json(v)] for p, v in r.objective])


# ------------------------------------------------------------------ the summary, by hand

def test_summary_counts_match_the_hand_count(tmp_path):
    """HAND's three configurations: off (information and contradiction, objective 14), BOX2
    (information only: the human believes where the grey tape is), known (a question)."""
    rows = engine.run_sweep(_job(tmp_path, HAND, planner="both"), range(3), engine.Serial())
    asp = [r for r in rows if r["planner"] == "asp"]
    assert [r["report"] for r in asp] == ["OK", "OK", "QUESTION"]
    assert [(r["information"], r["contradiction"], r["question"]) for r in asp] == \
        [(1, 1, 0), (1, 0, 0), (0, 0, 1)]
    assert [r["divergences"] for r in asp] == [0, 1, 1]
    s = results.stats(asp, run=False)
    assert s["configurations"] == 3 and s["success"] == 3
    assert s["reports"] == {"OK": 2, "QUESTION": 1, "NO_PLAN": 0}
    assert s["with"] == {"information": 2, "contradiction": 1, "question": 1}
    assert s["any_communication"] == 3 and s["communication_median"] == 1
    text = results.summary(rows, ("asp", "procedural"), run=False)
    assert "  with information                         66.7%         66.7%" in text
    assert "  with contradiction                       33.3%         33.3%" in text
    assert "planners disagree on 0 configuration(s)" in text


def test_run_answers_the_question_and_counts_rounds(tmp_path):
    rows = engine.run_sweep(_job(tmp_path, HAND, planner="both", run=True), range(3), engine.Serial())
    for r in rows:
        if r["configuration"] == 2:      # asked, answered BOX2 from the world, planned again
            assert (r["first_report"], r["report"], r["rounds"], r["question"]) == ("QUESTION", "OK", 2, 1)
        else:
            assert (r["first_report"], r["report"], r["rounds"]) == ("OK", "OK", 1)
    s = results.stats([r for r in rows if r["planner"] == "asp"], run=True)
    assert s["success"] == 3 and s["rounds_median"] == 1


def test_planners_agree_on_every_configuration(tmp_path):
    rows = engine.run_sweep(_job(tmp_path, WIDE, planner="both"), range(36), engine.Serial())
    assert len(rows) == 72
    assert results.disagreements(rows) == []
    by = {}
    for r in rows:
        by.setdefault(r["configuration"], {})[r["planner"]] = r
    for i, pair in by.items():
        a, p = pair["asp"], pair["procedural"]
        assert (a["report"], a["objective"]) == (p["report"], p["objective"]), i
    # the sweep is not uniform: the comparison covers several outcomes
    assert len({(r["report"], r["objective"]) for r in rows}) >= 3


# ------------------------------------------------------------------ executions

# every third configuration of WIDE, two per chunk: six chunks over two workers
SOME = list(range(0, 36, 3))


@pytest.fixture(scope="module")
def serial_rows(tmp_path_factory):
    job = _job(tmp_path_factory.mktemp("serial"), WIDE)
    return job, engine.run_sweep(job, SOME, engine.Serial(), chunk=2)


def _run(job, execution, kill=False):
    killed = []

    def on_chunk(n, rows):
        if kill and not killed:
            pids = [p for p in execution.worker_pids() if p != os.getpid()]
            assert pids, "no worker process to kill"
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])
    try:
        rows = engine.run_sweep(job, SOME, execution, chunk=2, on_chunk=on_chunk)
    finally:
        execution.close()
    if kill:
        assert killed
    return rows


def test_two_local_jobs_give_the_serial_rows(serial_rows):
    job, serial = serial_rows
    assert _no_time(_run(job, engine.LocalProcesses(2))) == _no_time(serial)


def test_a_dask_local_cluster_gives_the_serial_rows(serial_rows):
    job, serial = serial_rows
    assert _no_time(_run(job, engine.Dask("local", 2))) == _no_time(serial)


def test_a_killed_local_worker_loses_and_doubles_nothing(serial_rows):
    job, serial = serial_rows
    rows = _run(job, engine.LocalProcesses(2), kill=True)
    assert [r["configuration"] for r in rows] == SOME
    assert _no_time(rows) == _no_time(serial)


def test_a_killed_dask_worker_loses_and_doubles_nothing(serial_rows):
    job, serial = serial_rows
    rows = _run(job, engine.Dask("local", 2), kill=True)
    assert [r["configuration"] for r in rows] == SOME
    assert _no_time(rows) == _no_time(serial)


def test_chunks_cover_every_index_once():
    parts = engine.chunks(list(range(100)), 2)
    assert [i for p in parts for i in p] == list(range(100))
    assert len(parts) >= 8 and max(len(p) for p in parts) <= 32
    assert engine.chunks(list(range(5)), 4, size=2) == [[0, 1], [2, 3], [4]]


# ------------------------------------------------------------------ files

def test_csv_parquet_and_plots_are_written(tmp_path):
    vary = tmp_path / "s.vary"
    vary.write_text(HAND)
    out = tmp_path / "out"
    res = CliRunner().invoke(cli.main, ["sweep", CT7, "--vary", str(vary), "--max-steps", "20",
                                        "--out", str(out), "--planner", "both"])
    assert res.exit_code == 0, res.output
    with open(out / "results.csv", newline="") as fh:
        reader = csv.DictReader(fh)
        assert reader.fieldnames == ["configuration", "planner", "divergences",
                                     "GREY_TAPE(HERAKLES_HUMAN).isBehind", "statements", "report",
                                     "first_report", "objective", "optimal", "actions", "information",
                                     "contradiction", "question", "communication", "rounds", "time_s",
                                     "cpu_s"]
        table = list(reader)
    assert [(r["configuration"], r["planner"]) for r in table] == \
        [(str(i), p) for i in range(3) for p in ("asp", "procedural")]
    assert [r["GREY_TAPE(HERAKLES_HUMAN).isBehind"] for r in table[::2]] == ["", "BOX2", "known"]
    assert table[4]["statements"] == "GREY_TAPE(HERAKLES_HUMAN).isBehind = known"
    assert [r["report"] for r in table[::2]] == ["OK", "OK", "QUESTION"]
    assert table[0]["objective"] == "[[1, 14]]"
    assert all(float(r["time_s"]) > 0 for r in table)
    pq = pytest.importorskip("pyarrow.parquet")
    back = pq.read_table(out / "results.parquet").to_pylist()
    assert [str(r["configuration"]) for r in back] == [r["configuration"] for r in table]
    assert [r["report"] for r in back] == [r["report"] for r in table]
    for stem in ("communication_by_divergences", "planning_time"):
        png = (out / f"{stem}.png").read_bytes()
        assert len(png) > 1000 and png.startswith(b"\x89PNG\r\n\x1a\n")
        root = ET.parse(out / f"{stem}.svg").getroot()
        assert root.tag == "{http://www.w3.org/2000/svg}svg"
        assert len(list(root.iter())) > 20
    assert (out / "summary.txt").read_text().startswith("3 configurations")
    assert "with contradiction" in res.output


def test_the_progress_bar_draws_on_a_terminal_only():
    class Stream:
        def __init__(self, tty):
            self.tty, self.text = tty, ""

        def isatty(self):
            return self.tty

        def write(self, s):
            self.text += s

        def flush(self):
            pass
    quiet, shown = Stream(False), Stream(True)
    for stream in (quiet, shown):
        bar = Bar(4, stream)
        bar.advance(4)
        bar.end()
    assert quiet.text == ""
    assert "4/4 configurations" in shown.text and "#" * 30 in shown.text
