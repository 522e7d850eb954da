"""The last tick at which a variable can be read (rdend/2, translate/windows.py `read_ends`): the last
writers of intricateLinks (encodings/schedule.lp, lw/3) are kept only up to it."""

from __future__ import annotations

import re

import clingo

import translator.asp.solve as S
from translator.asp.translate import reify
from translator.asp.measure import clean_table
from translator.frontend.load import load_scenario
from translator.options import PlanOptions
from translator.procedural import solve as procedural_solve


def _load(tmp_path, n):
    path = tmp_path / f"ct{n}.hatp"
    path.write_text(clean_table(n))
    return load_scenario([str(path)])[0]


def _read_ends(text):
    return {(m.group(1), m.group(2)): int(m.group(3))
            for m in re.finditer(r'rdend\(var\("(\w+)","(\w+)"\),(\d+)\)\.', text)}


def test_a_tapes_variables_are_read_only_within_its_tasks(tmp_path):
    facts = reify(_load(tmp_path, 4), PlanOptions())
    ends = _read_ends(facts.text)
    tape = [ends[(f"TAPE_{j}", "isOn")] for j in range(4)]
    hand = ends[("JIDO_ROBOT", "hasInRightHand")]
    # every tape's task comes after the one before it: its last read is later. The hand
    # of the robot is read by the robot's actions on any tape, so past the first tape's
    assert tape == sorted(set(tape))
    assert max(tape + [hand]) <= facts.horizon + 1
    assert tape[0] < tape[1] < hand


def test_no_last_writer_is_kept_past_the_last_read(tmp_path):
    domain = _load(tmp_path, 4)
    session = S.AspSession(domain, PlanOptions())
    ends = _read_ends(session.facts.text)
    session._ground_to(16)
    kept = 0
    for a in session.ctl.symbolic_atoms:
        s = a.symbol
        m = re.fullmatch(r"lw(?:__t(\d+))?", s.name) if s.type == clingo.SymbolType.Function else None
        if not m:
            continue
        tick = int(m.group(1)) if m.group(1) else s.arguments[-1].number
        key = s.arguments[0]
        var = key.arguments[-1]
        end = ends[(var.arguments[0].string, var.arguments[1].string)]
        assert tick <= end, (str(s), end)
        kept += 1
    assert kept > 0


def test_the_links_count_as_the_procedural_planner_counts_them(tmp_path):
    for n in (3, 5):
        domain = _load(tmp_path, n)
        asp = S.solve(domain, PlanOptions())
        proc = procedural_solve(domain, PlanOptions())
        assert asp.report == proc.report == "OK"
        assert asp.optimal and proc.optimal
        assert asp.objective == proc.objective
