"""The text table and the IPC 2020 plan of translator/presentation/output.py on hand-made plans."""

from __future__ import annotations

import re

from plan_fixtures import make_domain, ok_result, question_domain, question_result
from translator.presentation.output import hddl_plan, text
from translator.plan import Compound, PlanResult


def table_rows(out: str) -> list[list[str]]:
    lines = out.splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("time"))
    rows = []
    for l in lines[start + 2:]:
        if not l.strip():
            break
        rows.append([c.strip() for c in l.split(" | ")])
    return [[c.strip() for c in lines[start].split(" | ")]] + rows


def test_text_table_has_one_column_per_agent_and_one_row_per_begin_time():
    out = text(make_domain(), ok_result())
    every = table_rows(out)
    # a row with no time is the reason under the communication action above it
    reason_rows = [r for r in every[1:] if not r[0]]
    rows = [r for r in every if r[0]]
    assert len(reason_rows) == 1 and reason_rows[0][1].startswith("why 1: information: HERAKLES does not know BLACK_TAPE.isIn")
    assert every[2] == reason_rows[0]                           # right under the action
    assert rows[0] == ["time", "JIDO", "HERAKLES"]
    assert [r[0] for r in rows[1:]] == ["0", "2", "3"]          # begin times 0, 2, 3
    # the joint information action is in both columns of row 0, marked with its type
    label = "1: [information] GiveInfo(JIDO, HERAKLES, BLACK_TAPE, isIn) (0-2)"
    assert rows[1][1] == label and rows[1][2] == label
    # at time 2 each agent picks its own tape
    assert rows[2][1] == "4: Pick(JIDO, GREY_TAPE) (2-3)"
    assert rows[2][2] == "2: Pick(HERAKLES, BLACK_TAPE) (2-3)"
    assert "5: Throw(JIDO, GREY_TAPE, PINK_TRASHBIN) (3-5)" in rows[3][1]


def test_text_objective_explains_every_penalty():
    out = text(make_domain(), ok_result())
    assert "objective: [[2, 3], [1, 17]]" in out
    assert "priority 2: 3 = intricateLinks 3" in out
    assert "priority 1: 17 = cost 7 + humanHolds 5 + effortBalancing 1 + pickThrow 4" in out
    assert re.search(r"humanHolds \(undesirableState, priority 1\): 5 = 1 state\(s\) where it holds x penalty 5", out)
    assert re.search(r"effortBalancing \(effortBalancing, priority 1\): 1 = efforts JIDO 4, HERAKLES 3", out)
    assert re.search(r"pickThrow \(undesirableSequence, priority 1\): 4 = 2 occurrence", out)
    assert re.search(r"intricateLinks \(intricateLinks, priority 2\): 3 = 1 causal link", out)
    assert "cost: 7 = sum of the 5 action costs (1 communication action(s): 1)" in out
    assert "1 -> 2  (JIDO -> HERAKLES: BLACK_TAPE(HERAKLES).isIn)" in out
    assert out.splitlines()[-2] == "report: OK"
    assert out.splitlines()[-1].startswith("stats: planner hand")


def test_text_question_and_no_plan():
    out = text(question_domain(), question_result())
    assert "[question] Ask(JIDO, HERAKLES, BLACK_TAPE, isIn)" in out
    assert "report: QUESTION: ask HERAKLES about BLACK_TAPE.isIn" in out
    out = text(make_domain(), PlanResult(report="NO_PLAN", planner="asp", stats={"solve_s": 0.5}))
    assert out.splitlines() == ["report: NO_PLAN: no plan within the bounds", "stats: planner asp, solve_s 0.5"]
    # stopped by the time limit: no proof
    out = text(make_domain(), PlanResult(report="NO_PLAN", planner="asp", optimal=False))
    assert out.splitlines()[0] == ("report: NO_PLAN: none found before the search stopped "
                                   "(not a proof that none exists)")


def test_text_rounds_are_listed():
    r = ok_result()
    r.rounds = [{"round": 1, "report": "QUESTION", "question": {"agent": "HERAKLES", "entity": "BLACK_TAPE",
                                                               "attribute": "isIn"}, "answer": "BLUE_TRASHBIN",
                 "time_s": 0.1},
                {"round": 2, "report": "OK", "time_s": 0.2}]
    lines = text(make_domain(), r).splitlines()
    assert lines[0] == "round 1: QUESTION, asked HERAKLES about BLACK_TAPE.isIn, answer BLUE_TRASHBIN (0.1 s)"
    assert lines[1] == "round 2: OK (0.2 s)"


def test_hddl_plan_structure():
    out = hddl_plan(make_domain(), ok_result()).splitlines()
    assert out[0] == "==>" and out[-1] == "<=="
    assert out[1:6] == ["1 (GiveInfo JIDO HERAKLES BLACK_TAPE isIn)", "2 (Pick HERAKLES BLACK_TAPE)",
                        "3 (Throw HERAKLES BLACK_TAPE PINK_TRASHBIN)", "4 (Pick JIDO GREY_TAPE)",
                        "5 (Throw JIDO GREY_TAPE PINK_TRASHBIN)"]
    assert out[6] == "root 6 7"
    assert out[7:10] == ["6 (Clean HERAKLES BLACK_TAPE) -> Clean_0 1 2 3", "7 (Handle JIDO) -> Handle_0 8",
                         "8 (Clean JIDO GREY_TAPE) -> Clean_0 4 5"]
    # every id mentioned as a child or root is defined exactly once
    defined = [int(l.split()[0]) for l in out[1:-1] if not l.startswith("root")]
    assert sorted(defined) == list(range(1, 9))


def test_hddl_method_names_and_goal_skips():
    r = ok_result()
    r.compounds[0].method_name = "m_clean_human"
    r.compounds.append(Compound(9, "Clean", ("JIDO", "WHITE_TAPE"), None, []))
    r.root.append(9)
    out = hddl_plan(make_domain(), r).splitlines()
    assert "6 (Clean HERAKLES BLACK_TAPE) -> m_clean_human 1 2 3" in out
    assert "9 (Clean JIDO WHITE_TAPE) -> Clean_goal" in out
    assert "root 6 7 9" in out


def test_hddl_question_plan():
    out = hddl_plan(question_domain(), question_result()).splitlines()
    assert out == ["==>", "1 (Ask JIDO HERAKLES BLACK_TAPE isIn)", "root 1", "<=="]
