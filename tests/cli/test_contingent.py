"""Contingent plans (`hatp solve --contingent`, translator/contingent.py, docs/semantics.md S26).

Each branch of the tree must be what `hatp run` gives with that answer in the world block
(the scenario's text with its world block rewritten), with both planners; the two planners'
trees must have the same answers, reports and objectives; nested questions nest up to
--max-questions; the ASP planner plans every answer in one ground program.
"""

from __future__ import annotations

import json
import os
import re
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT))

import cli  # noqa: E402
from strategies import belief_configurations  # noqa: E402
from translator.contingent import answers, leaves, plan_tree, tree_json  # noqa: E402
from translator.driver import run_rounds  # noqa: E402
from translator.frontend.checks import check_domain  # noqa: E402
from translator.frontend.parser import parse_hatp  # noqa: E402
from translator.options import PlanOptions  # noqa: E402
from translator.plan import Contingent, PlanResult, Question  # noqa: E402

SCENARIO_6_2 = ROOT / "scenarios" / "clean_table_6_2.hatp"
PLANNERS = ("asp", "procedural")


def load(text: str, name: str = "scenario.hatp"):
    domain = parse_hatp(text, name)
    check_domain(domain)
    return domain


def invoke(*args: str):
    return CliRunner().invoke(cli.main, list(args), catch_exceptions=False)


def hatp_value(v) -> list[str]:
    """A value as world-block statements' right-hand sides: [("=", text)] or ("<<=", member)."""
    if isinstance(v, frozenset):
        return [("<<=", m) for m in sorted(v)] or [("=", "NULL")]
    return [("=", "NULL" if v is None else ("true" if v is True else "false" if v is False else str(v)))]


def with_world(text: str, domain, way) -> str:
    """The scenario's text with its world block rewritten: the values of `way` ((entity,
    attribute, value) triples) replace the world's values of those variables; the others stay."""
    given = {(e, a): v for e, a, v in way}
    statements = []
    for iv in (domain.problem.world if domain.problem else ()):
        if (iv.entity, iv.attr) not in given:
            statements.append(f"{iv.entity}.{iv.attr} {iv.op} {hatp_value(iv.value)[0][1]};")
    for (e, a), v in given.items():
        statements += [f"{e}.{a} {op} {x};" for op, x in hatp_value(v)]
    block = "world { " + " ".join(statements) + " };"
    new, n = re.subn(r"world\s*\{[^}]*\}\s*;?", lambda _m: block, text)
    if n == 0:      # no world block: the problem block is the text's last
        body = text.rstrip()
        assert body.endswith("}"), "the problem block ends the text"
        new = body[:-1] + block + "\n}\n"
    return new


def run_with(text: str, domain, way, planner: str, options: PlanOptions) -> PlanResult:
    """`hatp run` on the world-block variant: as many rounds as the leaf's answers, plus one.
    An empty set has no world-block statement (`<<=` adds a member, `= NULL` is refused for a
    set): such a way's world block is made in the model instead of the text."""
    if any(v == frozenset() for _, _, v in way):
        variant = with_world_model(domain, way)
    else:
        variant = load(with_world(text, domain, way))
    return run_rounds(variant, planner, options, max_rounds=len(way) + 1, echo=lambda s: None)


def with_world_model(domain, way):
    """The model with the world block's values of `way`'s variables replaced (with_world)."""
    import dataclasses
    from translator.model import InitialValue
    given = {(e, a): v for e, a, v in way}
    world = tuple(iv for iv in domain.problem.world if (iv.entity, iv.attr) not in given)
    world += tuple(InitialValue(e, a, None, "=", v) for (e, a), v in given.items())
    return dataclasses.replace(domain, problem=dataclasses.replace(domain.problem, world=world))


def same_plan(a: PlanResult, b: PlanResult) -> bool:
    return (a.report == b.report and a.objective == b.objective and a.steps() == b.steps()
            and (a.question == b.question))


def summary(tree) -> list:
    """The answers, reports and objectives of every leaf, in branch order."""
    return [(way, r.report, r.objective) for way, r in leaves(tree)]


# --------------------------------------------------------------------------- 6.2

@pytest.mark.parametrize("planner", PLANNERS)
def test_6_2_every_answer_is_planned_and_equals_run_with_it_in_the_world(planner):
    text = SCENARIO_6_2.read_text()
    domain = load(text, str(SCENARIO_6_2))
    tree = plan_tree(domain, planner, PlanOptions())
    assert isinstance(tree, Contingent)
    assert tree.question.question == Question("HERAKLES_HUMAN", "BLACK_TAPE", "isIn")
    assert [b.answer for b in tree.branches] == [None, "PINK_TRASHBIN", "BLUE_TRASHBIN"]
    for b in tree.branches:
        assert isinstance(b.result, PlanResult)
        ran = run_with(text, domain, [("BLACK_TAPE", "isIn", b.answer)], planner, PlanOptions())
        assert same_plan(b.result, ran), (b.answer, b.result.steps(), ran.steps())
    reports = [b.result.report for b in tree.branches]
    assert reports == ["NO_PLAN", "OK", "OK"]          # NULL: nobody can pick the tape
    assert tree.prefix == []                           # the paper's 6.2: the question is first
    assert tree.worst[1].report == "NO_PLAN" and tree.worst[0] == (("BLACK_TAPE", "isIn", None),)
    assert tree.best[1].objective == [(1, 6)]


def test_6_2_json_and_text_on_the_command_line():
    res = invoke("solve", str(SCENARIO_6_2), "--contingent", "--format", "json")
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    assert data["contingent"] is True and data["prefix"] == []
    assert data["question"]["action"]["name"] == "AskForInformation"
    assert [b["answer"] for b in data["branches"]] == ["NULL", "PINK_TRASHBIN", "BLUE_TRASHBIN"]
    null = data["branches"][0]
    assert null["report"] == "NO_PLAN" and null["objective"] is None and null["plan"]["report"] == "NO_PLAN"
    ok = data["branches"][2]
    assert ok["objective"] == [[1, 6]] and ok["follows"] == [1, 2, 3, 4]
    assert data["worst"]["report"] == "NO_PLAN" and data["best"]["objective"] == [[1, 6]]
    res = invoke("solve", str(SCENARIO_6_2), "--contingent")
    assert res.exit_code == 0
    lines = res.output.splitlines()
    assert lines[1] == "shared prefix: none (the question comes first)"
    heads = [l for l in lines if l.startswith("answer ")]
    assert heads[0] == "answer BLACK_TAPE.isIn = NULL: NO_PLAN"
    assert heads[2].startswith("answer BLACK_TAPE.isIn = BLUE_TRASHBIN: OK, objective [[1, 6]]")
    # each branch's plan is indented under its answer
    i = lines.index(heads[2])
    assert lines[i + 1].startswith("    plan: 4 action(s)")


def test_a_plan_without_a_question_is_printed_plain():
    path = str(ROOT / "scenarios" / "clean_table_6_1.hatp")
    plain = invoke("solve", path, "--format", "json")
    tree = invoke("solve", path, "--format", "json", "--contingent")
    assert tree.exit_code == plain.exit_code == 0
    a, b = json.loads(plain.output), json.loads(tree.output)
    for d in (a, b):
        d.pop("stats")
    assert a == b and "contingent" not in b


# --------------------------------------------------------------------------- random beliefs

def _options(config) -> PlanOptions:
    return PlanOptions(max_steps=3 * config.tapes + 2 * len(config.beliefs) + 2)


_SETTINGS = settings(max_examples=max(3, settings.default.max_examples // 12), deadline=None,
                     suppress_health_check=list(HealthCheck))


@_SETTINGS
@given(belief_configurations(max_tapes=2))
def test_run_with_the_world_gives_the_branch_of_its_answer(config):
    # myself does not know where the first tape is, and the human does: a question at least
    import dataclasses
    key = ("HERAKLES_HUMAN", "BLACK_TAPE", "isIn")
    config = dataclasses.replace(config, beliefs=((key, "known"),) + tuple(
        (k, kind) for k, kind in config.beliefs if k != key))
    text = config.hatp()
    domain = load(text)
    options = _options(config)
    trees = {}
    for planner in PLANNERS:
        tree = plan_tree(domain, planner, options, max_questions=1)
        trees[planner] = tree
        for way, leaf in leaves(tree):
            ran = run_with(text, domain, list(way), planner, options)
            assert same_plan(leaf, ran), (planner, way, leaf.steps(), ran.steps(), text)
    assert summary(trees["asp"]) == summary(trees["procedural"]), text


# --------------------------------------------------------------------------- nesting

def known_positions(tapes: int, known: int, seed: int = 1) -> str:
    """A clean-table scenario in which myself does not know where the first `known` tapes are
    and the human does: one question per tape, in sequence."""
    from bench.generate import clean_table, tape_names
    names = tape_names(tapes)
    beliefs = {("HERAKLES_HUMAN", names[i], "isIn"): "known" for i in range(known)}
    return clean_table(tapes, 2, seed=seed, beliefs=beliefs)


def depth(tree) -> int:
    if isinstance(tree, PlanResult):
        return 0
    return 1 + max(depth(b.result) for b in tree.branches)


@pytest.mark.parametrize("planner", PLANNERS)
def test_questions_in_sequence_nest_and_are_cut_at_max_questions(planner):
    text = known_positions(2, 2)
    domain = load(text)
    full = plan_tree(domain, planner, PlanOptions(), max_questions=3)
    assert depth(full) == 2
    assert all(isinstance(b.result, Contingent) for b in full.branches)
    assert all(r.report != "QUESTION" for _, r in leaves(full))
    cut = plan_tree(domain, planner, PlanOptions(), max_questions=1)
    assert depth(cut) == 1
    assert [b.stopped for b in cut.branches] == ["max_questions"] * len(cut.branches)
    assert all(b.result.report == "QUESTION" and b.result.question.entity == "GREY_TAPE"
               for b in cut.branches)
    # the nested tree's leaves are `run` with both answers in the world block
    for way, leaf in leaves(full):
        assert same_plan(leaf, run_with(text, domain, list(way), planner, PlanOptions()))


def test_nested_trees_of_both_planners_agree():
    domain = load(known_positions(2, 2))
    asp, proc = (plan_tree(domain, p, PlanOptions()) for p in PLANNERS)
    assert summary(asp) == summary(proc)


def test_a_cut_branch_is_a_question_leaf_in_the_json():
    domain = load(known_positions(2, 2))
    data = tree_json(plan_tree(domain, "procedural", PlanOptions(), max_questions=1))
    b = data["branches"][0]
    assert b["report"] == "QUESTION" and b["stopped"] == "max_questions" and b["tree"] is None
    assert b["plan"]["question"]["entity"] == "GREY_TAPE"
    assert data["worst"]["report"] == "QUESTION"


@pytest.mark.parametrize("planner", PLANNERS)
def test_the_shared_prefix_is_what_every_branch_begins_with_before_the_question(planner):
    # the black tape goes first (the root tasks are ordered) and myself knows where it is;
    # the question is about the grey tape, so every branch begins with the black tape's actions
    from bench.generate import clean_table
    text = clean_table(2, 2, seed=1, beliefs={("HERAKLES_HUMAN", "GREY_TAPE", "isIn"): "known"})
    tree = plan_tree(load(text), planner, PlanOptions())
    black = [("PickObject", ("JIDO_ROBOT", "BLACK_TAPE")),
             ("ThrowObject", ("JIDO_ROBOT", "BLACK_TAPE", "PINK_TRASHBIN"))]
    assert tree.prefix == black
    for b in tree.branches:
        assert b.result.report == "OK" and b.result.steps()[:2] == black
    data = tree_json(tree)
    assert [(p["step"], p["name"]) for p in data["prefix"]] == [(1, "PickObject"), (2, "ThrowObject")]
    for b in data["branches"]:
        steps = {t["id"]: t["step"] for t in b["plan"]["tasks"] if t["primitive"]}
        assert sorted(steps[i] for i in b["follows"]) == list(range(3, len(steps) + 1))
    from translator.presentation.output import contingent_text
    lines = contingent_text(load(text), tree).splitlines()
    assert lines[1].startswith("shared prefix (every branch begins with it")
    assert lines[4] == "1    | PickObject(JIDO_ROBOT, BLACK_TAPE)"


def test_a_common_beginning_that_reads_the_asked_variable_is_no_prefix():
    # 6.2 with the ASP planner: the plans of both answers with a plan begin alike (the human
    # picks the black tape and throws it), but PickObject reads the position asked about
    domain = load(SCENARIO_6_2.read_text())
    tree = plan_tree(domain, "asp", PlanOptions())
    ok = [b.result.steps() for b in tree.branches if b.result.report == "OK"]
    assert len(ok) == 2 and ok[0][:2] == ok[1][:2]
    assert tree.prefix == []


def test_a_variable_nobody_knows_gives_no_branch():
    # myself does not know where the tape is and neither does the human: S10 asks nobody,
    # so there is no question and no tree, only NO_PLAN
    text = SCENARIO_6_2.read_text().replace("BLACK_TAPE(HERAKLES_HUMAN).isIn = known;",
                                            "BLACK_TAPE(HERAKLES_HUMAN).isIn = unknown;")
    domain = load(text)
    for planner in PLANNERS:
        result = plan_tree(domain, planner, PlanOptions())
        assert isinstance(result, PlanResult) and result.report == "NO_PLAN"


def test_answers_of_sets_and_booleans():
    domain = load(SCENARIO_6_2.read_text())
    subsets = answers(domain, Question("HERAKLES_HUMAN", "BLACK_TAPE", "isReachableBy"))
    assert sorted(map(sorted, subsets)) == sorted(
        [[], ["JIDO_ROBOT"], ["HERAKLES_HUMAN"], ["HERAKLES_HUMAN", "JIDO_ROBOT"]])


# --------------------------------------------------------------------------- one ground program

def test_the_asp_tree_is_planned_in_one_ground_program(monkeypatch):
    from translator.asp.solve import AspSession
    builds = []
    real = AspSession._build

    def counted(self, *args, **kwargs):
        builds.append(1)
        return real(self, *args, **kwargs)

    monkeypatch.setattr(AspSession, "_build", counted)
    tree = plan_tree(load(known_positions(2, 2)), "asp", PlanOptions())
    assert len(list(leaves(tree))) == 9       # 3 answers, then 3 for each
    assert len(builds) == 1


# --------------------------------------------------------------------------- bad input

INT_QUESTION = """
factdatabase {
  define entityType Box;
  define entityAttributes Box { dynamic atom int weight; }
  ROBOT = myself;
  HUMAN = new Agent;
  BOX = new Box;
  BOX(ROBOT).weight = unknown;
  BOX(HUMAN).weight = known;
}
HTN {
  method Lift(Box B) { { preconditions { }; subtasks { 1: Take(ROBOT, B); }; } }
  action Take(Agent A, Box B) { preconditions { B.weight < 5; }; effects { }; cost { 1 }; }
  commAction Ask(Agent A, Agent B, Entity E, Attribute T) { }
  beliefManagement { question { Ask; }; }
}
problem { tasks { 1: Lift(BOX); }; world { BOX.weight = 3; }; }
"""


@pytest.mark.parametrize("args", [
    ["--contingent", "--max-questions", "0"],
    ["--contingent", "--max-questions", "11"],
    ["--max-questions", "2"],
    ["--contingent", "--first"],
    ["--contingent", "--format", "hddl"],
])
def test_bad_options_are_usage_errors(args):
    res = CliRunner().invoke(cli.main, ["solve", str(SCENARIO_6_2)] + args)
    assert res.exit_code == 2
    assert "Traceback" not in res.output


@pytest.mark.parametrize("planner", PLANNERS)
def test_a_question_about_a_number_is_one_positioned_error(tmp_path, planner):
    path = tmp_path / "weight.hatp"
    path.write_text(INT_QUESTION)
    res = CliRunner().invoke(cli.main, ["solve", str(path), "--contingent", "--planner", planner])
    assert res.exit_code == 2, res.output
    lines = [l for l in res.output.splitlines() if l]
    assert len(lines) == 1
    assert re.match(rf"{re.escape(str(path))}:4:\d+: error: --contingent cannot plan every "
                    r"answer about BOX\.weight: a int has infinitely many values", lines[0]), lines
