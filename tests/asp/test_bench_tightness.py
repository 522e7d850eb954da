"""bench/tightness.py: the loop finder over positive dependencies, and its input errors."""

import importlib.util
from pathlib import Path

import pytest

from conftest import ipc_files

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("tightness", ROOT / "bench" / "tightness.py")
tightness = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tightness)


def test_a_chain_has_no_loop():
    assert tightness.loops({1: {2}, 2: {3}, 3: set()}) == []


def test_loops_are_the_components_of_more_than_one_atom():
    deps = {1: {2}, 2: {1, 3}, 3: {4}, 4: {5}, 5: {3}, 6: {6}, 7: {1}}
    found = sorted(sorted(c) for c in tightness.loops(deps))
    # 1 <-> 2 and 3 -> 4 -> 5 -> 3; a self-dependency (6) and a rule into a loop (7) are not
    assert found == [[1, 2], [3, 4, 5]]


def test_recorder_keeps_positive_body_atoms_only():
    r = tightness.RuleRecorder()
    r.rule(False, [1], [2, -3])
    r.weight_rule(False, [4], 1, [(5, 1), (-6, 1)])
    assert dict(r.deps) == {1: {2}, 4: {5}}


def test_a_deep_chain_does_not_recurse():
    n = 200_000
    deps = {i: {i + 1} for i in range(n)}
    deps[n] = {0}
    found = tightness.loops(deps)
    assert len(found) == 1 and len(found[0]) == n + 1


def test_bad_input_is_an_error_line_and_exit_2(capsys, tmp_path):
    assert tightness.main([str(tmp_path / "missing.hatp")]) == 2
    assert ": error: " in capsys.readouterr().err


def test_without_belief_management_no_action_supports_its_own_preconditions():
    # decomposition.lp derives the contexts of executed actions' preconditions for
    # communication actions only (and with belief management): an executed action then no
    # longer supports the evaluation of its own preconditions, so no loop holds occurs/2
    h, found = tightness.ground_loops([str(p) for p in ipc_files("Transport", "pfile01")], horizon=8)
    assert h == 8
    in_loops = {s.name for comp in found for s in comp if s is not None}
    assert "occurs" not in in_loops and "execok" not in in_loops


@pytest.mark.parametrize("domain,problem,horizon", [
    ("Transport", "pfile01.hddl", 12),          # SELECT filters after method preconditions
    ("Satellite-GTOHP", "p01.hddl", 21),
    ("Rover-GTOHP", "p01.hddl", 12),            # recursive navigation, bindings three deep
    ("Blocksworld-GTOHP", "p01.hddl", 6),
])
def test_without_belief_management_the_program_is_tight(domain, problem, horizon):
    # conditions.py shares condition nodes within one stage only (a task's preconditions, its
    # i-th binding's filters, an action's effects): the evaluation a later stage needs no
    # longer supports a node an earlier stage rests on. With nodes shared across stages the
    # first problem of every IPC domain had loops (Transport pfile01 to 18 ticks: 43 of
    # 1,441 atoms; Rover p01 to 28 ticks: 24 of 11,286)
    h, found = tightness.ground_loops([str(p) for p in ipc_files(domain, problem)], horizon=horizon)
    assert h == horizon
    assert found == [], f"{len(found)} loops, the largest {max(map(len, found))} atoms"


@pytest.mark.parametrize("scenario,horizon", [
    ("clean_table_6_1.hatp", 6),
    ("clean_table_6_2.hatp", 6),            # a question action
    ("clean_table_7.hatp", 12),             # information and contradiction inserted
    ("question_after_hiding.hatp", None),
    ("wasted_time.hatp", None),
])
def test_with_belief_management_the_program_is_tight(scenario, horizon):
    # an inserted communication action's preconditions are nodes of their own (grounding.py,
    # stage "comm") and no executed action derives its own preconditions' contexts
    # (decomposition.lp). Otherwise clean_table_7 to 9 ticks has 10 loops of 4,318 atoms:
    # the inserted action's evaluation supports the reads that insert it
    h, found = tightness.ground_loops([str(ROOT / "scenarios" / scenario)], horizon=horizon)
    assert horizon is None or h == horizon
    assert found == [], f"{len(found)} loops, the largest {max(map(len, found))} atoms"
