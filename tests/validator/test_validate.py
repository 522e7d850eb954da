"""The validator on hand-made models and plans (tests/plan_fixtures.py)."""

from __future__ import annotations

import dataclasses
import json

import pytest

from plan_fixtures import (clone, make_domain, ok_result, prim, question_domain,
                                    question_result)
from translator.model import KNOWN, UNKNOWN, AttrName, InitialValue, ObjRef, Subtask, Var
from translator.options import PlanOptions
from translator.plan import Compound, Link, PlanResult, to_json
from translator.validator.plan_json import result_from_json
from translator.validator.validate import validate

J, H, BT, GT, WT, PINK = "JIDO", "HERAKLES", "BLACK_TAPE", "GREY_TAPE", "WHITE_TAPE", "PINK_TRASHBIN"


def has(msgs, *words):
    """Some message contains every word."""
    return any(all(w in m for w in words) for m in msgs)


# --------------------------------------------------------------------------- valid plans

def test_hand_plan_is_valid():
    assert validate(make_domain(), ok_result()) == []


def test_json_round_trip_is_valid():
    d = make_domain()
    obj = json.loads(json.dumps(to_json(ok_result())))
    back = result_from_json(d, obj)
    assert back.primitives[0].parameters == (J, H, BT, AttrName("isIn"))
    assert back.objective == [(2, 3), (1, 17)]
    assert validate(d, back) == []


def test_json_null_attribute_and_strings():
    d = make_domain()
    obj = to_json(ok_result())
    obj["tasks"][0]["parameters"][3] = "NULL"
    back = result_from_json(d, obj)
    assert back.primitives[0].parameters[3] is None


def test_contradiction_plan_is_valid_and_information_is_wrong_type():
    d = make_domain(initial_extra=(InitialValue(BT, "isIn", H, "=", PINK),), hide_black=False)
    r = ok_result()
    r.primitives[0].name = "Force"
    r.primitives[0].communication = "contradiction"
    r.primitives[0].reason = dataclasses.replace(r.primitives[0].reason, case="contradiction",
                                                 belief=PINK)
    assert validate(d, r) == []
    msgs = validate(d, ok_result())
    assert has(msgs, "step 1", "wrong type", "[contradiction] Force(JIDO, HERAKLES, BLACK_TAPE, isIn)",
               "HERAKLES believes BLACK_TAPE.isIn = PINK_TRASHBIN, JIDO: BLUE_TRASHBIN")


def test_information_about_the_whole_entity():
    d = make_domain(initial_extra=(InitialValue(BT, None, H, "=", UNKNOWN),))
    r = ok_result()
    r.primitives[0].parameters = (J, H, BT, None)
    r.primitives[0].reason = dataclasses.replace(r.primitives[0].reason, whole_entity=True)
    r.links[0] = Link(1, 2, "causal", ["BLACK_TAPE(HERAKLES).isIn", "BLACK_TAPE(HERAKLES).isReachableBy"])
    assert validate(d, r) == []
    # with only isIn transmitted, HERAKLES still does not know BLACK_TAPE.isReachableBy
    msgs = validate(d, ok_result())
    assert has(msgs, "wrong parameters", "GiveInfo(JIDO, HERAKLES, BLACK_TAPE, NULL)")


def anyone_domain(method="Anyone"):
    return make_domain(problem_tasks=(Subtask(1, method, (ObjRef(J),)),), rules=())


def anyone_result(method="Anyone", tape=WT):
    return PlanResult(
        report="OK", planner="hand", objective=[(1, 3)], cost=3, penalties={},
        primitives=[prim(1, "Pick", (J, tape), (J,), 1, 1, 0), prim(2, "Throw", (J, tape, PINK), (J,), 2, 2, 1)],
        compounds=[Compound(3, method, (J,), 0, [4]), Compound(4, "Clean", (J, tape), 0, [1, 2])],
        streams={J: [1, 2], H: []}, links=[Link(1, 2, "causal", ["JIDO.hasInRightHand"])],
        root=[3], makespan=3)


def test_select_accepts_any_candidate():
    assert validate(anyone_domain(), anyone_result(tape=WT)) == []
    assert validate(anyone_domain(), anyone_result(tape=GT)) == []


def test_select_rejects_a_candidate_failing_the_filter():
    msgs = validate(anyone_domain(), anyone_result(tape=BT))
    assert msgs and has(msgs, "task 3 Anyone(JIDO)")


def test_selectonce_must_take_the_first_candidate():
    assert validate(anyone_domain("Handle"), anyone_result("Handle", tape=GT)) == []
    msgs = validate(anyone_domain("Handle"), anyone_result("Handle", tape=WT))
    assert has(msgs, "task 3 Handle(JIDO)", "SELECTONCE must take the first candidate O = GREY_TAPE")


def goal_domain():
    return make_domain(initial_extra=(InitialValue(BT, "isIn", None, "=", PINK),), hide_black=False,
                       problem_tasks=(Subtask(1, "Clean", (ObjRef(H), ObjRef(BT))),))


def test_goal_that_holds_skips_the_task():
    skipped = PlanResult(report="OK", planner="hand", objective=[(2, 0), (1, 0)], cost=0,
                         penalties={"humanHolds": 0, "effortBalancing": 0, "pickThrow": 0,
                                    "intricateLinks": 0},
                         compounds=[Compound(1, "Clean", (H, BT), None, [])], root=[1], makespan=0)
    assert validate(goal_domain(), skipped) == []
    # and the same skip where the goal does not hold is wrong
    msgs = validate(make_domain(problem_tasks=(Subtask(1, "Clean", (ObjRef(H), ObjRef(BT))),)), skipped)
    assert has(msgs, "task 1 Clean(HERAKLES, BLACK_TAPE)", "goal-skipped", "does not hold")


def test_goal_that_holds_must_skip():
    r = PlanResult(report="OK", planner="hand", objective=[(1, 0)], cost=0,
                   primitives=[prim(1, "Pick", (H, BT), (H,), 1, 1, 0)],
                   compounds=[Compound(2, "Clean", (H, BT), 0, [1])], root=[2])
    msgs = validate(goal_domain(), r)
    assert has(msgs, "task 2 Clean(HERAKLES, BLACK_TAPE)", "goal holds", "must be skipped")


def test_no_plan_result_holds_no_tasks():
    bad = ok_result()
    bad.report = "NO_PLAN"
    assert has(validate(make_domain(), bad), "NO_PLAN")


# --------------------------------------------------------------------------- broken plans

def test_wrong_method():
    r = ok_result()
    r.compounds[0].method = 1          # alternative 1 is for robots only
    msgs = validate(make_domain(), r)
    assert has(msgs, "task 6 Clean(HERAKLES, BLACK_TAPE) (alternative 1)", "wrong method", "preconditions")


def test_method_index_out_of_range():
    r = ok_result()
    r.compounds[1].method = 3
    assert has(validate(make_domain(), r), "task 7 Handle(JIDO)", "out of range")


def without_communication() -> PlanResult:
    r = ok_result()
    prims = []
    for p in r.primitives[1:]:
        q = clone_prim(p)
        q.id -= 1
        q.step -= 1
        prims.append(q)
    return PlanResult(report="OK", planner="hand", objective=r.objective, cost=6, penalties=r.penalties,
                      primitives=prims,
                      compounds=[Compound(5, "Clean", (H, BT), 0, [1, 2]), Compound(6, "Handle", (J,), 0, [7]),
                                 Compound(7, "Clean", (J, GT), 0, [3, 4])],
                      root=[5, 6])


def clone_prim(p):
    import copy
    return copy.copy(p)


def test_skipped_communication():
    msgs = validate(make_domain(), without_communication())
    assert has(msgs, "step 1 Pick(HERAKLES, BLACK_TAPE)", "missing communication",
               "[information] GiveInfo(JIDO, HERAKLES, BLACK_TAPE, isIn)", "HERAKLES does not know BLACK_TAPE.isIn")


def test_plan_without_communication_is_valid_when_beliefs_agree():
    d = make_domain(hide_black=False)
    r = without_communication()
    # recomputed by hand: Pick H 0-1, Throw H 1-3, Pick J 0-1, Throw J 1-3; no cross-actor link
    for p, (b, e) in zip(r.primitives, [(0, 1), (1, 3), (0, 1), (1, 3)]):
        p.begin, p.end = b, e
    r.makespan = 3
    r.objective = [(2, 0), (1, 6 + 5 + 0 + 4)]
    r.penalties = {"humanHolds": 5, "effortBalancing": 0, "pickThrow": 4, "intricateLinks": 0}
    r.streams = {J: [3, 4], H: [1, 2]}
    r.links = [Link(1, 2, "causal", ["HERAKLES.hasInRightHand", "HERAKLES(HERAKLES).hasInRightHand"]),
               Link(3, 4, "causal", ["JIDO.hasInRightHand"])]
    assert validate(d, r) == []


def test_extra_communication():
    r = ok_result()
    extra = prim(2, "GiveInfo", (J, H, BT, AttrName("isIn")), (J, H), 1, 2, 2, "information")
    prims = [r.primitives[0], extra] + r.primitives[1:]
    for k, p in enumerate(prims, 1):
        p.id = p.step = k
    r.primitives = prims
    r.compounds = [Compound(7, "Clean", (H, BT), 0, [1, 2, 3, 4]), Compound(8, "Handle", (J,), 0, [9]),
                   Compound(9, "Clean", (J, GT), 0, [5, 6])]
    r.root = [7, 8]
    msgs = validate(make_domain(), r)
    assert has(msgs, "step 2 [information] GiveInfo(JIDO, HERAKLES, BLACK_TAPE, isIn)", "extra communication")


def test_trailing_communication_is_extra():
    prims = [prim(1, "Pick", (H, BT), (H,), 1, 1, 0), prim(2, "Throw", (H, BT, PINK), (H,), 2, 2, 1),
             prim(3, "GiveInfo", (J, H, BT, AttrName("isIn")), (J, H), 1, 2, 3, "information"),
             prim(4, "Pick", (J, GT), (J,), 1, 1, 5), prim(5, "Throw", (J, GT, PINK), (J,), 2, 2, 6)]
    r = PlanResult(report="OK", planner="hand", primitives=prims,
                   compounds=[Compound(6, "Clean", (H, BT), 0, [1, 2, 3]), Compound(7, "Handle", (J,), 0, [8]),
                              Compound(8, "Clean", (J, GT), 0, [4, 5])], root=[6, 7])
    msgs = validate(make_domain(hide_black=False), r)
    assert has(msgs, "step 3 [information] GiveInfo", "extra communication", "not followed")


def test_wrong_type():
    r = ok_result()
    r.primitives[0].name = "Force"
    r.primitives[0].communication = "contradiction"
    msgs = validate(make_domain(), r)
    assert has(msgs, "step 1 [contradiction] Force(JIDO, HERAKLES, BLACK_TAPE, isIn)", "wrong type",
               "expected [information] GiveInfo")


def test_precondition_violated():
    d = make_domain(problem_tasks=(Subtask(1, "Clean", (ObjRef(J), ObjRef(BT))),), rules=())
    r = PlanResult(report="OK", planner="hand", objective=[(1, 3)], cost=3,
                   primitives=[prim(1, "Pick", (J, BT), (J,), 1, 1, 0), prim(2, "Throw", (J, BT, PINK), (J,), 2, 2, 1)],
                   compounds=[Compound(3, "Clean", (J, BT), 0, [1, 2])], root=[3], makespan=3,
                   streams={J: [1, 2]}, links=[Link(1, 2, "causal", ["JIDO.hasInRightHand"])])
    msgs = validate(d, r)
    assert has(msgs, "step 1 Pick(JIDO, BLACK_TAPE): precondition fails")


def test_wrong_cost():
    r = ok_result()
    r.primitives[2].cost = 3
    r.cost = 8
    r.objective = [(2, 3), (1, 18)]
    msgs = validate(make_domain(), r)
    assert has(msgs, "step 3 Throw(HERAKLES, BLACK_TAPE, PINK_TRASHBIN)", "wrong cost 3", "model gives 2")
    assert has(msgs, "objective", "wrong cost 8", "recomputed 7")
    assert has(msgs, "wrong objective")


def test_wrong_penalty():
    r = ok_result()
    r.penalties["humanHolds"] = 10
    msgs = validate(make_domain(), r)
    assert has(msgs, "wrong penalty humanHolds = 10", "recomputed 5")
    r = ok_result()
    del r.penalties["pickThrow"]
    assert has(validate(make_domain(), r), "penalty pickThrow = 4 missing")


def test_disabled_rule_changes_the_objective():
    r = ok_result()
    msgs = validate(make_domain(), r, PlanOptions(disabled_rules=frozenset({"intricateLinks"})))
    assert has(msgs, "intricateLinks reported but no such active rule")
    r.penalties.pop("intricateLinks")
    r.objective = [(1, 17)]
    assert validate(make_domain(), r, PlanOptions(disabled_rules=frozenset({"intricateLinks"}))) == []


def test_wrong_makespan_and_schedule():
    r = ok_result()
    r.makespan = 6
    assert has(validate(make_domain(), r), "wrong makespan 6", "recomputed 5")
    r = ok_result()
    r.primitives[3].begin, r.primitives[3].end = 0, 1     # Pick(JIDO) cannot start before the information
    assert has(validate(make_domain(), r), "step 4 Pick(JIDO, GREY_TAPE): scheduled 0-1", "recomputed 2-3")


def test_wrong_links_and_streams():
    r = ok_result()
    r.links.pop(0)
    r.links.append(Link(3, 5, "causal", ["PINK_TRASHBIN.isReachableBy"]))
    msgs = validate(make_domain(), r)
    assert has(msgs, "causal link 1 -> 2 missing", "BLACK_TAPE(HERAKLES).isIn")
    assert has(msgs, "3 -> 5 is not a causal link")
    r = ok_result()
    r.streams[H] = [2, 3]
    assert has(validate(make_domain(), r), "streams: HERAKLES is [2, 3], recomputed [1, 2, 3]")


def test_violated_ordering():
    # Handle(JIDO) > Clean(HERAKLES, BLACK_TAPE) in the problem; execute Handle first
    prims = [prim(1, "Pick", (J, GT), (J,), 1, 1, 0), prim(2, "Throw", (J, GT, PINK), (J,), 2, 2, 1),
             prim(3, "GiveInfo", (J, H, BT, AttrName("isIn")), (J, H), 1, 2, 3, "information"),
             prim(4, "Pick", (H, BT), (H,), 1, 1, 5), prim(5, "Throw", (H, BT, PINK), (H,), 2, 2, 6)]
    r = PlanResult(report="OK", planner="hand", objective=[(2, 3), (1, 17)], cost=7, primitives=prims,
                   compounds=[Compound(6, "Handle", (J,), 0, [7]), Compound(7, "Clean", (J, GT), 0, [1, 2]),
                              Compound(8, "Clean", (H, BT), 0, [3, 4, 5])], root=[6, 8])
    msgs = validate(make_domain(), r)
    assert has(msgs, "root tasks", "violated ordering")


def test_children_in_the_wrong_order():
    r = ok_result()
    # swap the two primitives of Clean(JIDO, GREY_TAPE) in the plan and the tree
    a, b = r.primitives[3], r.primitives[4]
    a.name, b.name = b.name, a.name
    a.parameters, b.parameters = b.parameters, a.parameters
    msgs = validate(make_domain(), r)
    assert has(msgs, "task 8 Clean(JIDO, GREY_TAPE)", "violated ordering")


def test_wrong_children():
    r = ok_result()
    r.primitives[1].parameters = (H, GT)
    msgs = validate(make_domain(), r)
    assert has(msgs, "task 6 Clean(HERAKLES, BLACK_TAPE)", "not the subtasks", "Pick(HERAKLES, BLACK_TAPE)")


def test_tree_must_use_every_task_once_in_step_order():
    r = ok_result()
    r.compounds[2].children = [5, 4]
    assert has(validate(make_domain(), r), "not the sequential plan")
    r = ok_result()
    r.compounds[0].children = [1, 2]
    assert has(validate(make_domain(), r), "not in the tree", "step 3")


def test_step_bound():
    msgs = validate(make_domain(), ok_result(), PlanOptions(max_steps=4))
    assert has(msgs, "5 steps", "max_steps = 4")


def test_depth_bound():
    msgs = validate(make_domain(), ok_result(), PlanOptions(max_depth=1))
    assert has(msgs, "task 8 Clean(JIDO, GREY_TAPE)", "depth 2")
    assert validate(make_domain(), ok_result(), PlanOptions(max_depth=2)) == []


def test_question_needed_is_reported():
    msgs = validate(question_domain(), ok_result())
    assert has(msgs, "BLACK_TAPE.isIn", "unknown to JIDO", "question was needed")


def test_unknown_to_everybody_is_no_plan():
    d = make_domain(initial_extra=(InitialValue(BT, "isIn", J, "=", UNKNOWN),))
    assert has(validate(d, ok_result()), "known by nobody")


# --------------------------------------------------------------------------- QUESTION results

def test_question_result_valid():
    assert validate(question_domain(), question_result()) == []


def test_question_result_checks():
    r = question_result()
    r.cost = 2
    r.objective = [(1, 2)]
    msgs = validate(question_domain(), r)
    assert has(msgs, "wrong cost 2") and has(msgs, "wrong objective")
    # JIDO knows BLACK_TAPE.isIn in the first domain: there is a complete plan, no question
    msgs = validate(make_domain(), question_result())
    assert has(msgs, "a complete plan exists", "[information] GiveInfo(JIDO, HERAKLES, BLACK_TAPE, isIn); "
               "Pick(HERAKLES, BLACK_TAPE)")
    assert has(msgs, "JIDO knows BLACK_TAPE.isIn initially")     # the search stopped at the plan
    r = question_result()
    r.primitives[0].name = "GiveInfo"
    assert has(validate(question_domain(), r), "the question must be [question] Ask")
    r = question_result()
    r.penalties = {"humanHolds": 0}
    assert has(validate(question_domain(), r), "no penalties")


def test_question_unknown_to_the_asked_agent():
    d = make_domain(initial_extra=(InitialValue(BT, "isIn", J, "=", UNKNOWN),))
    assert has(validate(d, question_result()), "no branch ends with this question")


def test_question_checks_fall_back_to_the_initial_state_without_search(monkeypatch):
    import translator.validator.validate as V
    monkeypatch.setattr(V, "SEARCH_BUDGET", 0)
    d = make_domain(initial_extra=(InitialValue(BT, "isIn", J, "=", UNKNOWN),))
    assert has(validate(d, question_result()), "HERAKLES is not known to know BLACK_TAPE.isIn")
    assert has(validate(make_domain(), question_result()), "JIDO knows BLACK_TAPE.isIn")
    assert validate(question_domain(), question_result()) == []


def test_question_must_be_the_cheapest(tmp_path):
    from dataclasses import replace
    from translator.model import Call
    # two tapes unknown to JIDO, known by HERAKLES, unordered root tasks: either question ends a
    # branch; asking about GREY_TAPE costs 1, about BLACK_TAPE 3 (a --costs function)
    costs = tmp_path / "qcosts.py"
    costs.write_text("def qcost(a, b, e, t):\n    return 3 if e == 'BLACK_TAPE' else 1\n")
    d = make_domain(initial_extra=(InitialValue(BT, "isIn", J, "=", UNKNOWN), InitialValue(BT, "isIn", H, "=", KNOWN),
                                   InitialValue(GT, "isIn", J, "=", UNKNOWN), InitialValue(GT, "isIn", H, "=", KNOWN)),
                    problem_tasks=(Subtask(1, "Clean", (ObjRef(H), ObjRef(BT))),
                                   Subtask(2, "Clean", (ObjRef(J), ObjRef(GT)))))
    qcost = Call("qcost", (Var("A"), Var("B"), Var("E"), Var("T")))
    d = replace(d, costs_module=str(costs),
                actions=tuple(replace(x, cost=qcost) if x.name == "Ask" else x for x in d.actions))
    r = question_result()
    r.primitives[0].cost = 3
    r.cost = 3
    r.objective = [(1, 3)]
    assert has(validate(d, r), "a cheaper question ends another branch: ask HERAKLES about GREY_TAPE.isIn (cost 1)")
    r = question_result()
    r.primitives[0].parameters = (J, H, GT, AttrName("isIn"))
    r.primitives[0].reason = replace(r.primitives[0].reason, entity=GT, action_parameters=(J, GT))
    r.question.entity = GT
    assert validate(d, r) == []


def test_no_plan_result_is_checked_by_search():
    msgs = validate(make_domain(), PlanResult(report="NO_PLAN", planner="hand"))
    assert has(msgs, "NO_PLAN, but a complete plan exists")
    msgs = validate(question_domain(), PlanResult(report="NO_PLAN", planner="hand"))
    assert has(msgs, "NO_PLAN, but a branch ends with a question (ask HERAKLES about BLACK_TAPE.isIn)")
    nobody = make_domain(initial_extra=(InitialValue(BT, "isIn", J, "=", UNKNOWN),))
    assert validate(nobody, PlanResult(report="NO_PLAN", planner="hand")) == []
    # not proven optimal (time limit): nothing is claimed, nothing checked
    assert validate(make_domain(), PlanResult(report="NO_PLAN", planner="hand", optimal=False)) == []


def test_select_message_names_the_candidates():
    msgs = validate(anyone_domain(), anyone_result(tape=BT))
    assert has(msgs, "no SELECT candidate for O (of GREY_TAPE, WHITE_TAPE) gives these children",
               "Clean(JIDO, BLACK_TAPE)")


def test_set_effects_accumulate_in_the_order_written():
    """S16: each <<= / =>> works on the set the writes before it left."""
    from translator.model import Action, And, AttrRef, ForallEff, Lit, Param, SetAdd, SetRemove, Var
    from translator.validator.actions import execute
    from translator.validator.state import Model
    d = make_domain()
    share = Action("Share", (Param("A", "Agent"), Param("O", "GameArtifact")), And(()),
                   (ForallEff("Agent", "X", And(()), (SetAdd(AttrRef(Var("O"), "isReachableBy"), Var("X")),)),
                    SetRemove(AttrRef(Var("O"), "isReachableBy"), Var("A"))), Lit(1), Lit(1))
    m = Model(d)
    ex = execute(m, m.initial_state(), share, (H, WT))
    assert ex.after.get(None, WT, "isReachableBy") == frozenset({J})
    assert ex.after.get(H, WT, "isReachableBy") == frozenset({J})      # the participant too
    assert (WT, "isReachableBy", H) in ex.writes and (WT, "isReachableBy", None) in ex.writes


@pytest.mark.parametrize("mutate", [
    lambda r: setattr(r.primitives[1], "name", "Fly"),
    lambda r: setattr(r.primitives[1], "parameters", (H,)),
    lambda r: setattr(r.primitives[1], "parameters", (3, None)),
    lambda r: setattr(r.compounds[0], "name", "Nothing"),
    lambda r: setattr(r.compounds[0], "parameters", ()),
    lambda r: setattr(r.compounds[0], "method", "0"),
    lambda r: setattr(r.compounds[0], "children", [1, 2, 3, 42]),
    lambda r: setattr(r.compounds[1], "children", [7]),
    lambda r: setattr(r, "root", []),
    lambda r: setattr(r, "report", "MAYBE"),
    lambda r: setattr(r.primitives[0], "parameters", (J, H, "NOWHERE", AttrName("isIn"))),
    lambda r: setattr(r.primitives[0], "parameters", (J, H, BT, AttrName("colour"))),
], ids=lambda f: "")
def test_malformed_results_give_messages_not_exceptions(mutate):
    r = ok_result()
    mutate(r)
    msgs = validate(make_domain(), r)
    assert msgs and all(isinstance(m, str) for m in msgs)
