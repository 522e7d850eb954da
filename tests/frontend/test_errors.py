"""Every class of bad input gives a HatpError with the right message, line and column.

Inline cases mark the expected error position with `§` (removed before parsing), so that each
test states exactly where the error must point. The files in tests/bad/ are the same idea as
real files, also run through the CLI.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from click.testing import CliRunner

import cli
from translator.frontend.checks import check_domain
from translator.errors import HatpError
from translator.frontend.load import load_scenario
from translator.model import Pos, Var
from translator.frontend.parser import parse_hatp

BAD = Path(__file__).resolve().parents[1] / "bad"

FACTS = """factdatabase {
  define entityType Object;
  define entityType Location;
  define entityAttributes Agent { static atom string type; dynamic atom Location isAt;
    dynamic atom Object holding; }
  define entityAttributes Object { dynamic atom Location isAt; static atom number w;
    dynamic set Agent by; }
  ME = myself; H = new Agent; CUP = new Object; L1 = new Location;
}
"""
NO_MYSELF = FACTS.replace("ME = myself;", "ME = new Agent;")
ACTIONS = """
  action Go(Agent A, Location L) { preconditions { A.isAt != L; }; effects { A.isAt = L; }; }
  action Take(Agent A, Object O) { effects { A.holding = O; }; }
"""


def located(text: str) -> tuple[str, int, int]:
    """Remove the `§` marker; return the text and the marker's 1-based line and column."""
    index = text.index("§")
    before = text[:index]
    line = before.count("\n") + 1
    col = index - (before.rfind("\n") + 1) + 1
    return text.replace("§", "", 1), line, col


def load_text(tmp_path: Path, text: str, name: str = "case.hatp", **kwargs):
    path = tmp_path / name
    path.write_text(text)
    return load_scenario((str(path),), **kwargs), str(path)


def assert_error(tmp_path: Path, marked: str, fragment: str, **kwargs) -> HatpError:
    """Loading `marked` fails at the marker with a message containing `fragment`."""
    text, line, col = located(marked)
    path = tmp_path / "case.hatp"
    path.write_text(text)
    with pytest.raises(HatpError) as info:
        load_scenario((str(path),), **kwargs)
    err = info.value
    assert fragment in err.message, err.message
    assert (err.pos.file, err.pos.line, err.pos.col) == (str(path), line, col), str(err)
    return err


def htn(body: str, facts: str = FACTS, extra: str = "") -> str:
    return facts + "HTN {" + ACTIONS + body + "\n}\n" + extra


# --------------------------------------------------------------------------- syntax

def test_missing_semicolon_file_names_the_expected_token():
    with pytest.raises(HatpError) as info:
        load_scenario((str(BAD / "missing_semicolon.hatp"),))
    err = info.value
    assert (err.pos.line, err.pos.col) == (5, 1)
    assert err.message == "unexpected '}', expected ';'"


@pytest.mark.parametrize("marked, fragment", [
    ("factdatabase { §@ }", "unexpected character '@'"),
    ("factdatabase { X = new Agent; } HTN { action A(Agent R) { preconditions { R.isAt §= 1; }; } }",
     "unexpected '=', expected one of"),
    ("factdatabase { } HTN { method M() { { subtasks { 1: A() >§> 1; }; } } }", "unexpected '>'"),
    ("factdatabase { } §/* never closed", "unterminated comment: expected '*/'"),
    ('factdatabase { X = new Agent; X.type = §"robot\n; }', "unterminated string"),
    ("factdatabase { define §entityTypo T; } HTN { }", "expected one of 'entityAttributes', 'entityType'"),
    ("factdatabase { } HTN { } socialrules { undesirableState s { } penalty §-1; }",
     "unexpected '-', expected a number"),
    ("factdatabase { } HTN { } socialrules { intricateLinks { weight §-1; } }",
     "unexpected '-', expected a number"),
])
def test_syntax_errors(tmp_path, marked, fragment):
    err = assert_error(tmp_path, marked, fragment)
    for internal in ("SEMICOLON", "RBRACE", "LPAR", "__ANON", "_SEMI"):
        assert internal not in err.message


def test_unexpected_end_of_file_points_at_the_end(tmp_path):
    err = assert_error(tmp_path, "factdatabase { X = new Agent;\n§", "unexpected end of the file")
    assert "'}'" in err.message and "a name" in err.message


# --------------------------------------------------------------------------- file structure

@pytest.mark.parametrize("marked, fragment", [
    ("§HTN { }", "expected a factdatabase block"),
    ("§factdatabase { }", "expected a HTN block"),
    ("factdatabase { } HTN { } §factdatabase { }", "a second factdatabase block"),
    ("factdatabase { define entityType §Agent; } HTN { }", "Agent is a predefined type"),
    ("factdatabase { A = myself; §B = myself; } HTN { }", "a second myself: A is already myself"),
])
def test_file_structure_errors(tmp_path, marked, fragment):
    assert_error(tmp_path, marked, fragment)


# --------------------------------------------------------------------------- names and types

def test_unknown_name_file():
    with pytest.raises(HatpError) as info:
        load_scenario((str(BAD / "unknown_name.hatp"),))
    assert (info.value.pos.line, info.value.pos.col) == (7, 32)
    assert info.value.message.startswith("unknown name NOBODY")


@pytest.mark.parametrize("marked, fragment", [
    (FACTS.replace("L1 = new Location;", "§L2 = new Place;") + "HTN { }", "undeclared type Place"),
    (FACTS.replace("dynamic set Agent by;", "§dynamic set Person by;") + "HTN { }",
     "undeclared type Person"),
    (htn("action X(§Thing T) { }"), "undeclared type Thing"),
    (htn("action X(Agent A) { preconditions { §FORALL(Thing T, { }, { }); }; }"),
     "undeclared type Thing"),
    (htn("method M(Agent A) { { subtasks { §L = SELECT(Place, { }); }; } }"), "undeclared type Place"),
])
def test_undeclared_types(tmp_path, marked, fragment):
    assert_error(tmp_path, marked, fragment)


@pytest.mark.parametrize("marked, fragment", [
    (htn("action X(§Attribute T) { }"), "type Attribute (parameter T) is only for the 4th "
                                         "parameter of a commAction"),
    (FACTS.replace("L1 = new Location;", "§L2 = new Entity;") + "HTN { }",
     "Entity (the type of L2) is every type at once"),
    (FACTS.replace("L1 = new Location;", "§L2 = new int;") + "HTN { }",
     "int (the type of L2) is a value type: expected an entity type"),
])
def test_predefined_types_in_the_wrong_place(tmp_path, marked, fragment):
    assert_error(tmp_path, marked, fragment)


@pytest.mark.parametrize("marked, fragment", [
    (htn("action X(Agent A) { preconditions { §A.colour == 1; }; }"),
     "undeclared attribute colour of Agent"),
    (htn("action X(Agent A) { preconditions { §A.holding.colour == 1; }; }"),
     "undeclared attribute colour of Object"),
    (FACTS.replace("}\n", "§CUP.colour = 1; }\n", 1)[:-1] + "\nHTN { }", "undeclared attribute colour"),
])
def test_undeclared_attributes(tmp_path, marked, fragment):
    # the third case puts the statement at the end of the fact database
    if "CUP.colour" in marked:
        marked = FACTS.rstrip().rstrip("}") + "  §CUP.colour = 1;\n}\nHTN { }"
    assert_error(tmp_path, marked, fragment)


@pytest.mark.parametrize("marked, fragment", [
    (FACTS.rstrip().rstrip("}") + "§NOBODY.isAt = L1;\n}\nHTN { }", "undeclared object NOBODY"),
    (htn("action X(Agent A) { preconditions { A.isAt == §NOWHERE; }; }"), "unknown name NOWHERE"),
    (htn("", extra="problem { tasks { 1: Go(ME, §NOWHERE); }; }"), "unknown name NOWHERE"),
])
def test_undeclared_objects(tmp_path, marked, fragment):
    assert_error(tmp_path, marked, fragment)


@pytest.mark.parametrize("marked, fragment", [
    (htn("method M(Agent A) { { subtasks { §1: Fly(A); }; } }"),
     "undeclared task (method or action) Fly"),
    (htn("", extra="problem { tasks { §1: Fly(ME); }; }"), "undeclared task (method or action) Fly"),
    (htn("", extra="socialrules { undesirableSequence s { §Fly(X); } penalty 1; }"),
     "undeclared action Fly"),
])
def test_undeclared_tasks(tmp_path, marked, fragment):
    assert_error(tmp_path, marked, fragment)


def test_unknown_variable_in_a_model_from_another_front_end():
    """The parser never produces a free Var; check_domain still catches one (HDDL models)."""
    d = parse_hatp(htn(""), "m.hatp")
    go = d.action("Go")
    stray = Var("Q", Pos("m.hatp", 42, 7))
    bad_pre = dataclasses.replace(go.preconditions.items[0], right=stray)
    bad = dataclasses.replace(go, preconditions=dataclasses.replace(go.preconditions,
                                                                    items=(bad_pre,)))
    d = dataclasses.replace(d, actions=(bad,) + d.actions[1:])
    with pytest.raises(HatpError) as info:
        check_domain(d)
    assert info.value.message == "unknown variable Q" and info.value.pos == stray.pos


@pytest.mark.parametrize("marked, fragment", [
    (htn("method M(Agent A) { { subtasks { §1: Go(A); }; } }"), "Go takes 2 argument(s), got 1"),
    (htn("", extra="problem { tasks { §1: Take(ME, CUP, L1); }; }"), "Take takes 2 argument(s), got 3"),
    (htn("", extra="socialrules { undesirableSequence s { Go(X, Y); §Take(X); } penalty 1; }"),
     "Take takes 2 argument(s), got 1"),
])
def test_wrong_arity(tmp_path, marked, fragment):
    assert_error(tmp_path, marked, fragment)


def test_object_of_the_wrong_type_file():
    with pytest.raises(HatpError) as info:
        load_scenario((str(BAD / "wrong_argument_type.hatp"),))
    assert (info.value.pos.line, info.value.pos.col) == (12, 21)
    assert info.value.message == ("type mismatch: parameter L of Goto is an entity (Location), "
                                  "CUP is of type Object")


@pytest.mark.parametrize("marked, fragment", [
    (htn("method M(Agent A) { { subtasks { 1: Go(A, §CUP); }; } }"),
     "parameter L of Go is an entity (Location), CUP is of type Object"),
    (htn("method M(Agent A) { { subtasks { 1: Go(A, §\"kitchen\"); }; } }"),
     "parameter L of Go is an entity (Location), got a string"),
    (htn('action X(Agent A) { preconditions { §A.isAt == "kitchen"; }; }'),
     "cannot compare an entity (Location) with a string"),
    (htn('action X(Agent A) { preconditions { §"robot" != A; }; }'),
     "cannot compare a string with an entity (Agent)"),
    (htn("action X(Agent A) { effects { A.isAt = §CUP; }; }"),
     "attribute isAt is an entity (Location), CUP is of type Object"),
    (htn("action X(Agent A, Object O) { effects { A.isAt = §O; }; }"),
     "attribute isAt is an entity (Location), got an entity (Object)"),
    (htn("action X(Agent A) { effects { A.isAt = §3; }; }"),
     "attribute isAt is an entity (Location), got a number"),
    (FACTS.rstrip().rstrip("}") + "§CUP.isAt = H;\n}\nHTN { }",
     "isAt holds an entity (Location), H is of type Agent"),
    (FACTS.rstrip().rstrip("}") + "§ME.type = 3;\n}\nHTN { }", "type holds a string, got a number"),
])
def test_type_mismatches(tmp_path, marked, fragment):
    assert_error(tmp_path, marked, "type mismatch: " + fragment)


# --------------------------------------------------------------------------- effects, beliefs

def test_effect_on_a_static_attribute_file():
    with pytest.raises(HatpError) as info:
        load_scenario((str(BAD / "static_effect.hatp"),))
    assert (info.value.pos.line, info.value.pos.col) == (9, 13)
    assert info.value.message.startswith("type is static: an effect cannot change it")


def test_effect_on_a_static_attribute_inside_if(tmp_path):
    assert_error(tmp_path, htn("action X(Agent A, Object O) { effects { IF { } { §O.w = 2; }; }; }"),
                 "w is static: an effect cannot change it")


@pytest.mark.parametrize("marked, fragment", [
    (FACTS.rstrip().rstrip("}") + "§CUP(ME).isAt = known;\n}\nHTN { }",
     "'known' is only for agents other than myself"),
    (FACTS.rstrip().rstrip("}") + "§CUP.isAt = known;\n}\nHTN { }",
     "'known' is only for agents other than myself"),
    (htn("action X(Agent A, Object O) { effects { O.isAt = §known; }; }"),
     "'known' is only for agents other than myself"),
])
def test_known_for_myself(tmp_path, marked, fragment):
    assert_error(tmp_path, marked, fragment)


@pytest.mark.parametrize("marked, fragment", [
    (NO_MYSELF.rstrip().rstrip("}") + "§CUP(H).isAt = unknown;\n}\nHTN { }",
     "CUP(H) needs belief management"),
    (NO_MYSELF.rstrip().rstrip("}") + "§CUP(H) = unknown;\n}\nHTN { }",
     "CUP(H) needs belief management"),
    (htn("action X(Agent A, Object O) { preconditions { §O(A).isAt == L1; }; }", facts=NO_MYSELF),
     "a belief E(A).a needs belief management"),
    (htn("action X(Agent A, Object O) { effects { §O(A).isAt = L1; }; }", facts=NO_MYSELF),
     "a belief E(A).a needs belief management"),
    (htn("action X(Agent A) { preconditions { A != §myself; }; }", facts=NO_MYSELF),
     "myself needs belief management"),
])
def test_belief_forms_without_myself(tmp_path, marked, fragment):
    err = assert_error(tmp_path, marked, fragment)
    assert "expected an agent declared 'X = myself;'" in err.message


def test_myself_as_an_agent_name_without_myself(tmp_path):
    assert_error(tmp_path, NO_MYSELF.rstrip().rstrip("}") + "CUP(§myself).isAt = L1;\n}\nHTN { }",
                 "myself is used but no agent is declared myself")


# --------------------------------------------------------------------------- duplicates

@pytest.mark.parametrize("marked, fragment", [
    (htn("method M() { }\n  §method M() { }"), "method M is declared twice"),
    (htn("§action Go(Agent A) { }"), "action Go is declared twice"),
    (htn("§method Take() { }"), "method Take is declared twice"),
    (FACTS.replace("L1 = new Location;", "L1 = new Location; §CUP = new Location;") + "HTN { }",
     "object CUP is declared twice"),
    (FACTS.replace("H = new Agent;", "H = new Agent; §ME = new Agent;") + "HTN { }",
     "object ME is declared twice"),
])
def test_declared_twice(tmp_path, marked, fragment):
    assert_error(tmp_path, marked, fragment)


# --------------------------------------------------------------------------- orderings

def test_ordering_cycle_file():
    with pytest.raises(HatpError) as info:
        load_scenario((str(BAD / "ordering_cycle.hatp"),))
    assert (info.value.pos.line, info.value.pos.col) == (8, 5)
    assert info.value.message == "the subtask ordering of Twice makes a cycle: 1 > 2 > 1"


@pytest.mark.parametrize("marked, fragment", [
    (htn("method M(Agent A) { { subtasks { 1: Go(A, L1); §2: Go(A, L1) > 3; }; } }"),
     "subtask 2 comes after 3, but M has no subtask 3"),
    (htn("method M(Agent A) { { subtasks { 1: Go(A, L1); §1: Go(A, L1); }; } }"),
     "subtask id 1 is used twice in M"),
    (htn("method M(Agent A) { { subtasks { §1: Go(A, L1) > 1; }; } }"),
     "makes a cycle: 1 > 1"),
    (htn("", extra="problem { tasks { §1: Go(ME, L1) > 2; 2: Go(H, L1) > 1; }; }"),
     "the subtask ordering of the problem makes a cycle: 1 > 2 > 1"),
    (htn("method M(Agent A) { { subtasks { 1: Go(A, L1) > §1.5; }; } }"),
     "expected an integer subtask id, got 1.5"),
])
def test_orderings(tmp_path, marked, fragment):
    assert_error(tmp_path, marked, fragment)


# --------------------------------------------------------------------------- costs

@pytest.fixture
def costs_file(tmp_path):
    path = tmp_path / "costs.py"
    path.write_text("def costFn(x):\n    return 2 * x\n\ndef order(a, b):\n    return 1\n")
    return str(path)


@pytest.mark.parametrize("marked, name", [
    (htn("action X(Agent A) { cost { 1 + §missingFn(A) }; }"), "missingFn"),
    (htn("action X(Agent A) { cost { costFn(1) }; duration { 1, §slowFn(2) }; }"), "slowFn"),
    (htn("method M(Agent A) { { subtasks { L = SELECTORDERED(Location, { }, §far(A, L), <); }; } }"),
     "far"),
])
def test_cost_function_missing_from_the_costs_module(tmp_path, costs_file, marked, name):
    err = assert_error(tmp_path, marked, f"cost function '{name}' is not defined in",
                       costs=costs_file)
    assert err.message.endswith("costs.py")


def test_cost_functions_without_a_costs_module_only_warn(tmp_path):
    (domain, warnings), path = load_text(tmp_path, htn("action X(Agent A) { cost { costFn(1) }; }"))
    assert [w.message for w in warnings if "costFn" in w.message] == [
        "cost function(s) costFn used but no --costs module is given: planning will fail "
        "when it needs them"]


@pytest.mark.parametrize("marked", [
    htn("action X(Agent A) { cost { §A.isAt }; }"),
    htn("action X(Agent A, Object O) { duration { 1, 2 * §A.holding.w }; }"),
    htn("action X(Agent A, Object O) { cost { costFn(§A.holding) }; }"),
])
def test_cost_expression_reading_a_dynamic_attribute(tmp_path, costs_file, marked):
    assert_error(tmp_path, marked, "reads the dynamic attribute", costs=costs_file)


def test_cost_expression_may_read_static_attributes(tmp_path, costs_file):
    (domain, _), _ = load_text(tmp_path, htn("action X(Agent A, Object O) { cost { costFn(O.w) * 2 }; }"),
                               costs=costs_file)
    assert domain.costs_module == costs_file


# --------------------------------------------------------------------------- communication

COMMS = """
  commAction Tell(Agent A, Agent B, Entity E, Attribute T) { }
  commAction Ask(Agent A, Agent B, Entity E, Attribute T) { }
"""


def test_information_needed_but_not_mapped_file():
    with pytest.raises(HatpError) as info:
        load_scenario((str(BAD / "information_not_mapped.hatp"),))
    assert (info.value.pos.line, info.value.pos.col) == (10, 2)
    assert info.value.message == (
        "HERAKLES does not know TAPE.isIn: an 'information' communication action is needed; "
        "expected 'information { Name; }' in beliefManagement")


@pytest.mark.parametrize("statements, mapping, kind", [
    ("§CUP(H) = unknown;", "contradiction { Tell; }; question { Ask; };", "information"),
    ("CUP.isAt = L1; §CUP(H).isAt = NULL;", "information { Tell; };", "contradiction"),
    ("CUP(ME).isAt = unknown; §CUP(H).isAt = known;", "information { Tell; };", "question"),
])
def test_communication_needed_but_not_mapped(tmp_path, statements, mapping, kind):
    marked = htn(COMMS + f"beliefManagement {{ {mapping} }}",
                 facts=FACTS.rstrip().rstrip("}") + statements + "\n}\n")
    article = "an" if kind == "information" else "a"
    assert_error(tmp_path, marked, f"{article} '{kind}' communication action is needed")


@pytest.mark.parametrize("mapping, fragment", [
    ("information { §Go; };", "information is mapped to Go, which is not a commAction"),
    ("question { §Nobody; };", "question is mapped to Nobody, which is not declared"),
])
def test_mapped_to_something_that_is_not_a_comm_action(tmp_path, mapping, fragment):
    assert_error(tmp_path, htn(COMMS + f"beliefManagement {{ {mapping} }}"), fragment)


def test_comm_action_needs_the_four_parameters(tmp_path):
    assert_error(tmp_path, htn("§commAction Bad(Agent A, Entity E) { }"),
                 "expected the parameters (Agent A, Agent B, Entity E, Attribute T)")


# --------------------------------------------------------------------------- warnings

def test_unused_methods_and_unreachable_tasks_are_warnings(tmp_path):
    text = htn("method Root() { { subtasks { 1: Take(ME, CUP); }; } }\n  method Spare() { }",
               extra="problem { tasks { 1: Root(); }; }")
    (domain, warnings), path = load_text(tmp_path, text)
    messages = sorted(w.message for w in warnings)
    assert messages == ["method Spare is never used as a subtask or a problem task",
                        "task Go is not reachable from the problem's tasks"]
    spare = next(w for w in warnings if "Spare" in w.message)
    assert spare.pos.line == text.count("\n", 0, text.index("method Spare")) + 1


def _endless(warnings):
    return sorted(w.message for w in warnings if "never finish" in w.message)


def _why_endless(name):
    return (f"method {name} can never finish: each of its alternatives needs a task that never "
            f"finishes (a recursion without a base case?)")


# Loop -> Take, Loop has no way out, and Ping <-> Pong only call each other: no finite
# decomposition for any arguments, and Root, which needs Ping, has none either
ENDLESS = htn("method Loop() { { subtasks { 1: Take(ME, CUP); 2: Loop() > 1; }; } }\n"
              "  method Ping() { { subtasks { 1: Pong(); }; } }\n"
              "  method Pong() { { subtasks { 1: Ping(); }; } { subtasks { 1: Pong(); 2: Take(ME, CUP); }; } }\n"
              "  method Root() { { subtasks { 1: Ping(); }; } }",
              extra="problem { tasks { 1: Take(ME, CUP); 2: Loop() > 1; 3: Root() > 2; }; }")
# an empty alternative, an alternative of actions, or a goal (the task may be skipped) lets
# each recursion end, whatever the preconditions say
ENDING = htn("method Empty() { { subtasks { 1: Take(ME, CUP); 2: Empty() > 1; }; } { subtasks { }; } }\n"
             "  method Acts() { { subtasks { 1: Acts(); }; } { subtasks { 1: Take(ME, CUP); }; } }\n"
             "  method Goal() { goal { ME.holding == CUP; }; { subtasks { 1: Goal(); }; } }\n"
             "  method Root() { { subtasks { 1: Empty(); 2: Acts() > 1; 3: Goal() > 2; }; } }",
             extra="problem { tasks { 1: Root(); }; }")


@pytest.mark.parametrize("text,expected", [
    (ENDLESS, [_why_endless(m) for m in ("Loop", "Ping", "Pong", "Root")]
              + ["problem task 2 (Loop) can never finish: no complete plan exists",
                 "problem task 3 (Root) can never finish: no complete plan exists"]),
    (ENDING, []),
], ids=["endless", "ending"])
def test_a_recursion_without_a_base_case_is_a_warning(tmp_path, text, expected):
    (domain, warnings), path = load_text(tmp_path, text)
    assert _endless(warnings) == expected


def test_the_endless_warnings_point_at_the_method_and_the_problem_task(tmp_path):
    (domain, warnings), path = load_text(tmp_path, ENDLESS)
    loop = next(w for w in warnings if w.message.startswith("method Loop"))
    assert loop.pos.line == ENDLESS.count("\n", 0, ENDLESS.index("method Loop")) + 1
    task = next(w for w in warnings if w.message.startswith("problem task 2"))
    assert task.pos.line == ENDLESS.count("\n", 0, ENDLESS.index("problem {")) + 1


def test_the_scenarios_and_the_cases_have_no_endless_task():
    root = Path(__file__).resolve().parents[2]
    for path in sorted((root / "scenarios").glob("*.hatp")) + sorted((root / "tests" / "cases").glob("*.hatp")):
        costs = root / "scenarios" / "fetch_deliver_costs.py" if path.stem == "fetch_deliver" else None
        _, warnings = load_scenario((str(path),), costs=str(costs) if costs else None)
        assert _endless(warnings) == [], path.name


# --------------------------------------------------------------------------- front end, CLI

def test_missing_file_is_an_error_at_line_1_column_1(tmp_path):
    path = str(tmp_path / "nowhere.hatp")
    with pytest.raises(HatpError) as info:
        load_scenario((path,))
    assert info.value.pos == Pos(path, 1, 1) and info.value.message == "file not found"


def test_missing_costs_module_is_an_error(tmp_path):
    (tmp_path / "a.hatp").write_text("factdatabase { } HTN { }")
    costs = str(tmp_path / "nocosts.py")
    with pytest.raises(HatpError) as info:
        load_scenario((str(tmp_path / "a.hatp"),), costs=costs)
    assert info.value.pos == Pos(costs, 1, 1)
    assert info.value.message == "costs module not found: expected a Python file"


def test_a_byte_order_mark_is_not_an_error(tmp_path):
    (tmp_path / "bom.hatp").write_bytes("\ufefffactdatabase { } HTN { }".encode("utf-8"))
    domain, warnings = load_scenario((str(tmp_path / "bom.hatp"),))
    assert domain.methods == () and warnings == []


def test_hatp_takes_exactly_one_file(tmp_path):
    (tmp_path / "a.hatp").write_text("factdatabase { } HTN { }")
    with pytest.raises(HatpError) as info:
        load_scenario((str(tmp_path / "a.hatp"), str(tmp_path / "a.hatp")))
    assert "a HATP scenario is one file, got 2 files" in info.value.message


def test_hddl_needs_a_domain_and_a_problem(tmp_path):
    (tmp_path / "d.hddl").write_text("; comment\n(define (domain d))")
    with pytest.raises(HatpError) as info:
        load_scenario((str(tmp_path / "d.hddl"),))
    assert "HDDL needs two files (domain and problem), got 1" in info.value.message


def test_hddl_is_told_by_content_and_goes_to_the_hddl_front_end(tmp_path, monkeypatch):
    import translator.frontend.hddl as hddl
    seen = []
    sample = parse_hatp(htn(""), "stand-in")

    def fake_parse_hddl(domain_text, domain_file, problem_text, problem_file):
        seen.append((domain_text, domain_file, problem_text, problem_file))
        return sample

    monkeypatch.setattr(hddl, "parse_hddl", fake_parse_hddl)
    dom, prob = tmp_path / "d.pddl", tmp_path / "p.txt"       # extensions do not matter
    dom.write_text("; HDDL domain\n(define (domain d))")
    prob.write_text("(define (problem p) (:domain d))")
    domain, _ = load_scenario((str(dom), str(prob)))
    assert seen == [(dom.read_text(), str(dom), prob.read_text(), str(prob))]
    assert domain == sample


def test_task_option_errors_point_into_the_task_text(tmp_path):
    text = htn("")
    path = tmp_path / "t.hatp"
    path.write_text(text)
    with pytest.raises(HatpError) as info:
        load_scenario((str(path),), task="Go(ME, NOWHERE)")
    assert info.value.pos == Pos("<--task>", 1, 8)
    assert info.value.message.startswith("unknown name NOWHERE")
    with pytest.raises(HatpError) as info:
        load_scenario((str(path),), task="Go(ME L1)")
    assert info.value.pos == Pos("<--task>", 1, 7)
    with pytest.raises(HatpError) as info:
        load_scenario((str(path),), task="Go(ME)")
    assert info.value.message == "Go takes 2 argument(s), got 1"


def test_task_option_replaces_the_problem_tasks_and_keeps_the_world(tmp_path):
    text = htn("", extra="problem { tasks { 1: Take(ME, CUP); }; world { CUP.isAt = L1; }; }")
    (domain, _), _ = load_text(tmp_path, text, task="Go(H, L1)")
    assert [(s.id, s.task, tuple(a.name for a in s.args)) for s in domain.problem.tasks] == [
        (1, "Go", ("H", "L1"))]
    assert len(domain.problem.world) == 1


def test_cli_prints_file_line_col_error_and_exits_2():
    path = str(BAD / "ordering_cycle.hatp")
    result = CliRunner().invoke(cli.main, ["check", path])
    assert result.exit_code == 2
    assert result.stderr.strip() == (f"{path}:8:5: error: the subtask ordering of Twice makes "
                                     f"a cycle: 1 > 2 > 1")
    assert "Traceback" not in result.output


def test_cli_check_prints_the_summary(tmp_path):
    from conftest import CLEAN_TABLE
    path = tmp_path / "clean.hatp"
    path.write_text(CLEAN_TABLE)
    result = CliRunner().invoke(cli.main, ["check", str(path)])
    assert result.exit_code == 0, result.output
    assert "agents: JIDO (myself), HERAKLES" in result.stdout
    assert "methods: CleanTable (1 alternative), Throw (2 alternatives)" in result.stdout
    assert ("HERAKLES believes BLACK_TAPE.isIn = unknown (myself: BLUE_TRASHBIN)"
            in result.stdout)
    assert "beliefManagement: information -> GiveInformationAbout, contradiction -> (none)" \
        in result.stdout
    assert "warning: cost function(s) effort used" in result.stderr


def test_summary_without_myself_and_with_set_differences(tmp_path):
    from translator.presentation.summary import summary
    text = NO_MYSELF.rstrip().rstrip("}") + "CUP.by <<= H;\n}\nHTN {" + ACTIONS + "}\n"
    (domain, _), _ = load_text(tmp_path, text)
    out = summary(domain)
    assert "belief management: off (no agent is declared myself)" in out
    assert "believes" not in out
    me_text = FACTS.rstrip().rstrip("}") + "CUP.by <<= H; CUP(H).by <<= ME;\n}\nHTN {" + ACTIONS + "}\n"
    (domain, _), _ = load_text(tmp_path, htn("", facts=me_text.split("HTN {")[0]).replace(
        "HTN {", "HTN {" + "commAction T(Agent A, Agent B, Entity E, Attribute X) { }"
        " beliefManagement { contradiction { T; }; }", 1))
    lines = summary(domain).splitlines()
    assert "  H believes CUP.by = {H, ME} (myself: {H})" in lines
    assert "objects:" in lines and "  Agent: ME, H" in lines and "  Object: CUP" in lines
