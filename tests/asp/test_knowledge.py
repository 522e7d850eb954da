"""translator/asp/translate/divergence.py, may_become_unknown: the variables an effect may make unknown to myself (S10, S16),
the ones the ASP program must have question actions for."""
from translator.asp.translate.divergence import may_become_unknown
from translator.model import (AGENT, Action, And, Assign, AttrName, AttrRef, BeliefLit, Compare,
                              ForallEff, IfEff, Lit, Myself, ObjRef, Param, UNKNOWN, Var)

ME, ANNA = "JIDO", "ANNA"
VARS = [("KEY", "isIn"), ("KEY", "colour"), ("CUP", "isIn")]


def action(effects, params=(Param("H", AGENT),), comm=False):
    return Action("A", tuple(params), And(()), tuple(effects), Lit(1), Lit(1), is_comm=comm)


def lost(effects, args=(ANNA,), initially=(), params=(Param("H", AGENT),), comm=False):
    a = action(effects, params, comm)
    env = {p.name: v for p, v in zip(a.params, args)}
    return may_become_unknown(ME, [(a, args, env)], set(initially), VARS)


def test_unknown_assigned_to_myself_is_lost_and_to_another_agent_is_not():
    forget = Assign(AttrRef(ObjRef("KEY"), "isIn", agent=Myself()), BeliefLit(UNKNOWN))
    assert lost([forget]) == {("KEY", "isIn")}
    other = Assign(AttrRef(ObjRef("KEY"), "isIn", agent=ObjRef(ANNA)), BeliefLit(UNKNOWN))
    assert lost([other]) == set()
    # a parameter bound to another agent by the ground action: not myself either
    param = Assign(AttrRef(ObjRef("KEY"), "isIn", agent=Var("H")), BeliefLit(UNKNOWN))
    assert lost([param]) == set() and lost([param], args=(ME,)) == {("KEY", "isIn")}


def test_another_agents_belief_copied_into_myselfs_state_is_lost():
    copy = Assign(AttrRef(ObjRef("KEY"), "isIn"), AttrRef(ObjRef("KEY"), "isIn", agent=Var("H")))
    assert lost([copy]) == {("KEY", "isIn")}
    # myself's own value copied: lost only if that one may be unknown (a fixpoint)
    own = Assign(AttrRef(ObjRef("CUP"), "isIn"), AttrRef(ObjRef("KEY"), "isIn"))
    assert lost([own]) == set()
    assert lost([own, copy]) == {("KEY", "isIn"), ("CUP", "isIn")}
    # a constant is known
    assert lost([Assign(AttrRef(ObjRef("KEY"), "isIn"), ObjRef("CUP"))]) == set()


def test_if_branches_and_an_unnamed_entity_count_everything_they_may_write():
    forget = Assign(AttrRef(Var("O"), "isIn", agent=Myself()), BeliefLit(UNKNOWN))
    eff = IfEff(And(()), (), (ForallEff("Entity", "O", And(()), (forget,)),))
    assert lost([eff]) == {("KEY", "isIn"), ("CUP", "isIn")}


def test_a_forall_over_agents_other_than_myself_never_writes_myself():
    hear = Assign(AttrRef(ObjRef("KEY"), "isIn", agent=Var("X")), BeliefLit(UNKNOWN))
    everyone = ForallEff(AGENT, "X", And(()), (hear,))
    others = ForallEff(AGENT, "X", And((Compare("!=", Var("X"), Myself()),)), (hear,))
    assert lost([everyone]) == {("KEY", "isIn")}
    assert lost([others]) == set()


COMM = (Param("A", AGENT), Param("B", AGENT), Param("E", "Entity"), Param("T", "Attribute"))


def test_a_communication_action_telling_myself_copies_the_speakers_belief():
    # the implicit effect E(B).T = E(A).T (docs/language.md section 7)
    assert lost([], args=(ANNA, ME, "KEY", AttrName("isIn")), params=COMM, comm=True) == {
        ("KEY", "isIn")}
    assert lost([], args=(ANNA, ME, "KEY", None), params=COMM, comm=True) == {
        ("KEY", "isIn"), ("KEY", "colour")}
    assert lost([], args=(ME, ANNA, "KEY", AttrName("isIn")), params=COMM, comm=True) == set()


def test_a_copy_of_every_attribute_copies_only_the_unknown_ones():
    # E(X).T = E(A).T with T NULL, A myself: attribute by attribute (S16), so only those
    # myself may not know are lost for X = myself
    copy = ForallEff(AGENT, "X", And(()), (Assign(AttrRef(Var("E"), Var("T"), agent=Var("X")),
                                                  AttrRef(Var("E"), Var("T"), agent=Var("A"))),))
    args = (ME, ANNA, "KEY", None)
    assert lost([copy], args=args, params=COMM, comm=True) == set()
    assert lost([copy], args=args, params=COMM, comm=True,
                initially={("KEY", "colour")}) == {("KEY", "colour")}
