"""The procedural planner's partial-order reduction (docs/semantics.md, "Commuting subtasks";
translator/procedural/commute.py, Linearizer.linearize): the reduced search gives the report and
the optimal objective of the search over every order, its plans replay, it visits fewer nodes
where tasks are independent, and the analysis says "no" where the order can show."""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import given, settings, strategies as st

import strategies
import translator.procedural.expansion as expansion_module
import translator.validator.validate as validate_module
from translator.frontend.checks import check_domain
from translator.options import PlanOptions
from translator.frontend.parser import parse_hatp
from translator.procedural import Planner, solve
from translator.procedural.commute import CommuteAnalysis


def _examples(n: int) -> int:
    """n examples under the default profile; the long profile's number under it."""
    return n if settings.default.max_examples <= 50 else settings.default.max_examples


def _domain(text: str):
    domain = parse_hatp(text, "<test>")
    check_domain(domain)
    return domain


def _same(domain, options: PlanOptions):
    """Solve with and without the reduction; both answers must agree."""
    reduced = solve(domain, dataclasses.replace(options, reduction=True))
    full = solve(domain, dataclasses.replace(options, reduction=False))
    assert reduced.report == full.report
    assert reduced.optimal == full.optimal
    assert reduced.objective == full.objective
    if reduced.report == "QUESTION":
        assert reduced.cost == full.cost
    if reduced.report in ("OK", "QUESTION"):
        assert validate_module.validate(domain, reduced, options) == []
    return reduced, full


# --------------------------------------------------------------------------- the fetch family

KINDS = ("none", "info", "contradiction", "question")


def fetch_text(items, agents: int = 2, rule: str = "", nested: bool = False,
               orders: tuple = (), trolley: bool = False, inspect: int = -1) -> str:
    """N Bring tasks, one per item. `items`: per item (agents reaching it (indexes), the
    belief divergence of KINDS, heavy). A heavy item is fetched with the trolley, which the
    first agent to use it keeps (a variable shared by the heavy items' tasks, so their order
    matters). `nested`: the tasks are the subtasks of one method instead of root tasks;
    `orders`: (later, earlier) pairs of task numbers. `inspect` >= 0: a first task
    Inspect(ITEM_inspect), cheap once the item is in the box and dear before (it reads what
    that item's Bring writes, so their order matters)."""
    names = ["ROBOT", "HUMAN", "HELPER"][:agents]
    out = ["factdatabase {",
           "  define entityType Item, Place, Trolley;",
           "  define entityAttributes Agent { static atom int effort; }",
           "  define entityAttributes Item { dynamic atom Place isIn; static set Agent reachableBy; "
           "static atom bool heavy; }",
           "  define entityAttributes Trolley { dynamic atom Agent usedBy; }",
           "  ROBOT = myself;"]
    out += [f"  {a} = new Agent;" for a in names[1:]]
    out += ["  BOX = new Place;", "  OTHER = new Place;", "  TROLLEY = new Trolley;"]
    out += [f"  {a}.effort = {[3, 2, 4][k]};" for k, a in enumerate(names)]
    for i, (reach, kind, heavy) in enumerate(items):
        it = f"ITEM_{i}"
        out += [f"  SHELF_{i} = new Place;", f"  {it} = new Item;", f"  {it}.isIn = SHELF_{i};",
                f"  {it}.heavy = {'true' if heavy and trolley else 'false'};"]
        out += [f"  {it}.reachableBy <<= {names[k % agents]};" for k in reach]
        if kind == "info":
            out.append(f"  {it}(HUMAN).isIn = unknown;")
        elif kind == "contradiction":
            out.append(f"  {it}(HUMAN).isIn = OTHER;")
        elif kind == "question":
            out += [f"  {it}(ROBOT).isIn = unknown;", f"  {it}(HUMAN).isIn = known;"]
    out += ["}", "HTN {",
            "  method Bring(Item O) {",
            "    goal { O.isIn == BOX; };",
            "    { preconditions { O.heavy == false; };",
            "      subtasks { A = SELECT(Agent, { A in O.reachableBy; }); 1: Fetch(A, O); }; }",
            "    { preconditions { O.heavy == true; };",
            "      subtasks { A = SELECT(Agent, { A in O.reachableBy; }); 1: Haul(A, O); }; }",
            "  }",
            "  action Fetch(Agent A, Item O) {",
            "    preconditions { A in O.reachableBy; O.isIn != BOX; O.isIn != NULL; };",
            "    effects { O.isIn = BOX; };",
            "    cost { A.effort }; duration { A.effort };",
            "  }",
            "  action Haul(Agent A, Item O) {",
            "    preconditions { A in O.reachableBy; O.isIn != BOX; "
            "OR { TROLLEY.usedBy == NULL; } { TROLLEY.usedBy == A; }; };",
            "    effects { O.isIn = BOX; TROLLEY.usedBy = A; };",
            "    cost { A.effort }; duration { 1 };",
            "  }",
            "  commAction GiveInformationAbout(Agent A, Agent B, Entity E, Attribute T) { cost { 1 }; }",
            "  commAction ForceInformation(Agent A, Agent B, Entity E, Attribute T) { cost { 2 }; }",
            "  commAction AskForInformation(Agent A, Agent B, Entity E, Attribute T) { cost { 1 }; }",
            "  beliefManagement { information { GiveInformationAbout; }; "
            "contradiction { ForceInformation; }; question { AskForInformation; }; }"]
    out += ["  method Inspect(Item O) {",
            "    { preconditions { O.isIn == BOX; }; subtasks { 1: Look(O); }; }",
            "    { preconditions { O.isIn != BOX; }; subtasks { 1: Search(O); }; }",
            "  }",
            "  action Look(Item O) { cost { 1 }; }",
            "  action Search(Item O) { cost { 4 }; }"]
    shift = 1 if inspect >= 0 else 0

    def after(k):
        prev = [str(b + shift) for a, b in orders if a == k]
        return (" > " + ", ".join(prev)) if prev else ""
    subs = " ".join(f"{k + 1 + shift}: Bring(ITEM_{k}){after(k + 1)};" for k in range(len(items)))
    if inspect >= 0:
        subs = f"1: Inspect(ITEM_{inspect}); " + subs
    if nested:
        out += ["  method BringAll() { { subtasks { " + subs + " }; } }"]
    out.append("}")
    if rule:
        out += ["socialrules {", "  " + rule, "}"]
    out += ["problem {", "  tasks { " + ("1: BringAll();" if nested else subs) + " };", "}"]
    return "\n".join(out) + "\n"


def _rules(n: int, agents: int) -> st.SearchStrategy[str]:
    item = st.integers(0, n - 1).map(lambda i: f"ITEM_{i}")
    agent = st.sampled_from(["ROBOT", "HUMAN", "HELPER"][:agents])
    return st.one_of(
        st.just(""),
        item.map(lambda it: f"undesirableState late {{ {it}.isIn != BOX; }} penalty 1;"),
        st.tuples(agent, item, agent).map(
            lambda t: f"undesirableSequence pair {{ Fetch({t[0]}, {t[1]}); Fetch({t[2]}, O); }} "
                      "penalty 1;"),
        st.just("effortBalancing { agents ROBOT, HUMAN; weight 1; }"),
        agent.map(lambda a: f"wastedTime {{ agents {a}; weight 1; }}"),
        st.just("intricateLinks { weight 1; }"))


@st.composite
def fetch_domains(draw):
    n = draw(st.integers(2, 4))
    agents = draw(st.integers(2, 3))
    items = [(tuple(draw(st.sets(st.integers(0, agents - 1), min_size=1))),
              draw(st.sampled_from(KINDS)), draw(st.booleans())) for _ in range(n)]
    orders = tuple((a, b) for a in range(2, n + 1) for b in range(1, a)
                   if draw(st.integers(0, 5)) == 0)
    text = fetch_text(items, agents, draw(_rules(n, agents)), draw(st.booleans()), orders,
                      trolley=draw(st.booleans()), inspect=draw(st.integers(-1, n - 1)))
    return _domain(text)


@settings(max_examples=_examples(40))
@given(fetch_domains())
def test_reduced_search_agrees_on_fetch_domains(domain):
    _same(domain, PlanOptions(max_steps=14))


@settings(max_examples=_examples(40))
@given(strategies.domains_with_rules(), strategies.plan_options())
def test_reduced_search_agrees_on_random_domains(domain, options):
    _same(domain, options)


@settings(max_examples=_examples(15))
@given(strategies.domains(), strategies.plan_options())
def test_reduced_search_agrees_on_random_domains_first_plans_too(domain, options):
    """With --first both searches still find a plan exactly when there is one."""
    reduced = solve(domain, dataclasses.replace(options, first=True, reduction=True))
    full = solve(domain, dataclasses.replace(options, first=True, reduction=False))
    assert reduced.report == full.report
    if reduced.report == "OK":
        assert validate_module.validate(domain, reduced, options) == []


@pytest.mark.parametrize("n", [3, 4, 5])
def test_fewer_nodes_on_independent_items(n):
    items = [((0, 1), ("info", "contradiction", "none")[i % 3], False) for i in range(n)]
    domain = _domain(fetch_text(items))
    reduced, full = _same(domain, PlanOptions(max_steps=3 * n))
    assert reduced.report == "OK"
    assert reduced.stats["nodes"] < full.stats["nodes"]


def test_nested_unordered_subtasks_are_reduced_too():
    items = [((0,), "none", False)] * 4
    domain = _domain(fetch_text(items, nested=True))
    reduced, full = _same(domain, PlanOptions())
    # four tasks that commute: one order of 24 is searched (the others are cut by the bound
    # or the dead ends after a few nodes each)
    assert reduced.stats["nodes"] * 10 < full.stats["nodes"]


# --------------------------------------------------------------------------- the analysis

def _analysis(domain, options=PlanOptions()):
    p = Planner(domain, options)
    return CommuteAnalysis(p.w, p.scorer.rules, p.questions_possible, p.members)


def _bring(i):
    return ("Bring", (f"ITEM_{i}",))


def test_independent_items_commute():
    a = _analysis(_domain(fetch_text([((0, 1), "info", False), ((0, 1), "contradiction", False),
                                      ((1,), "none", False)])))
    assert a.commute(_bring(0), _bring(1)) and a.commute(_bring(1), _bring(2))
    s = a.summary(_bring(0))
    # the information and contradiction actions the planner may insert are in the network
    assert ("HUMAN", "ITEM_0", "isIn") in s.writes
    assert {n for n, _ in s.acts} == {"Fetch", "GiveInformationAbout", "ForceInformation"}


def test_a_shared_variable_does_not_commute():
    a = _analysis(_domain(fetch_text([((0, 1), "none", True), ((0, 1), "none", True),
                                      ((0,), "none", False)], trolley=True)))
    assert not a.commute(_bring(0), _bring(1))          # both may take the trolley
    assert a.commute(_bring(0), _bring(2))              # the light item does not


def test_a_question_does_not_commute():
    a = _analysis(_domain(fetch_text([((0,), "question", False), ((0,), "none", False),
                                      ((0,), "none", False)])))
    assert a.asks(_bring(0)) and not a.asks(_bring(1))
    assert not a.commute(_bring(0), _bring(1))
    assert a.commute(_bring(1), _bring(2))
    # but the task that may ask can go first: the orders it starts keep every outcome
    assert a.relation(_bring(1), _bring(0)) == _bring(0)
    b = _analysis(_domain(fetch_text([((0,), "question", False)] * 2)))
    assert b.relation(_bring(0), _bring(1)) is None      # which question first matters


def test_questions_first_keeps_the_answer():
    items = [((0,), "none", False), ((0, 1), "info", False), ((0,), "question", False),
             ((1,), "contradiction", False), ((0,), "question", False)]
    reduced, full = _same(_domain(fetch_text(items)), PlanOptions(max_steps=12))
    assert reduced.report == "QUESTION"
    assert reduced.stats["nodes"] < full.stats["nodes"]


def test_a_matching_sequence_rule_does_not_commute():
    rule = "undesirableSequence pair { Fetch(ROBOT, ITEM_0); Fetch(R, O); } penalty 1;"
    a = _analysis(_domain(fetch_text([((0,), "none", False)] * 3, rule=rule)))
    assert not a.commute(_bring(0), _bring(1))          # Fetch(ROBOT, ITEM_0) matches
    assert not a.commute(_bring(1), _bring(2))          # Fetch(R, O) matches any fetch
    rule = "undesirableSequence pair { Fetch(HUMAN, ITEM_0); Fetch(HUMAN, ITEM_1); } penalty 1;"
    a = _analysis(_domain(fetch_text([((0,), "none", False)] * 3, rule=rule)))
    assert a.commute(_bring(0), _bring(1))              # only the robot reaches them


TWO_AGENTS = """
factdatabase {
  define entityType Thing;
  define entityAttributes Thing { dynamic atom bool done; }
  P = new Agent; Q = new Agent; A = new Thing; B = new Thing; C = new Thing;
}
HTN {
  method Do(Agent X, Thing T) { { subtasks { 1: Work(X, T); }; } }
  action Work(Agent X, Thing T) { effects { T.done = true; }; duration { 2 }; }
}
socialrules { wastedTime { agents P; weight 1; } }
problem { tasks { 1: Do(P, A); 2: Do(P, B); 3: Do(Q, C); }; }
"""


def test_wasted_time_with_a_shared_agent_does_not_commute():
    a = _analysis(_domain(TWO_AGENTS))
    assert not a.commute(("Do", ("P", "A")), ("Do", ("P", "B")))    # both P's
    assert a.commute(("Do", ("P", "A")), ("Do", ("Q", "C")))        # P's and Q's
    # with belief management an agent's fetch may need an information action from the
    # robot: every item's task then shares the robot
    rule = "wastedTime { agents HUMAN; weight 1; }"
    a = _analysis(_domain(fetch_text([((0,), "none", False), ((1,), "none", False)], rule=rule)))
    assert not a.commute(_bring(0), _bring(1))
    _same(_domain(TWO_AGENTS), PlanOptions())


def test_an_undesirable_state_reading_a_written_variable_does_not_commute():
    rule = "undesirableState late { ITEM_0.isIn != BOX; } penalty 1;"
    a = _analysis(_domain(fetch_text([((0,), "none", False)] * 3, rule=rule)))
    assert not a.commute(_bring(0), _bring(1))
    assert a.commute(_bring(1), _bring(2))


def test_effort_balancing_and_intricate_links_do_not_stop_commuting():
    for rule in ("effortBalancing { agents ROBOT, HUMAN; weight 1; }", "intricateLinks { weight 1; }"):
        a = _analysis(_domain(fetch_text([((0, 1), "info", False)] * 2, rule=rule)))
        assert a.commute(_bring(0), _bring(1))


CHAIN = """
factdatabase {
  define entityType Thing;
  define entityAttributes Agent { dynamic atom Thing holding; }
  define entityAttributes Thing { dynamic atom bool clean; }
  R = myself; A = new Thing; B = new Thing;
}
HTN {
  method Touch(Agent X) { { subtasks { 1: Wipe(X); }; } }
  method Soil(Thing T) { { subtasks { 1: Dirty(T); }; } }
  action Wipe(Agent X) { preconditions { X.holding != NULL; }; effects { X.holding.clean = true; }; }
  action Dirty(Thing T) { effects { T.clean = false; }; }
}
problem { tasks { 1: Touch(R); 2: Soil(B); }; }
"""


def test_a_chain_target_writes_every_object_it_may_reach():
    a = _analysis(_domain(CHAIN))
    # R.holding is A or B or NULL: the wipe may write B.clean, which Soil(B) writes
    assert (None, "B", "clean") in a.summary(("Touch", ("R",))).writes
    assert not a.commute(("Touch", ("R",)), ("Soil", ("B",)))


ORDER_MATTERS = """
factdatabase {
  define entityType Switch;
  define entityAttributes Switch { dynamic atom bool on; }
  S = new Switch;
}
HTN {
  method Check() {
    { preconditions { S.on == true; }; subtasks { 1: Cheap(); }; }
    { preconditions { S.on == false; }; subtasks { 1: Dear(); }; }
  }
  method Set() { { subtasks { 1: TurnOn(); }; } }
  action Cheap() { cost { 1 }; }
  action Dear() { cost { 5 }; }
  action TurnOn() { effects { S.on = true; }; cost { 1 }; }
}
problem { tasks { 1: Check(); 2: Set(); }; }
"""


def test_the_order_of_a_read_and_a_write_is_searched():
    domain = _domain(ORDER_MATTERS)
    assert not _analysis(domain).commute(("Check", ()), ("Set", ()))
    reduced, _ = _same(domain, PlanOptions())
    assert reduced.objective == [(1, 2)]         # Set first, then the cheap check


@pytest.mark.parametrize("dropped", ["reads", "writes"])
def test_mutation_an_analysis_that_drops_reads_or_writes_is_caught(monkeypatch, dropped):
    """A variant of the analysis that ignores what tasks read (or write) lets the reduction
    skip the only cheap order: the agreement check above then fails."""
    original = CommuteAnalysis._summarise

    def mutated(self, task):
        s = original(self, task)
        return dataclasses.replace(s, **{dropped: frozenset()})
    monkeypatch.setattr(CommuteAnalysis, "_summarise", mutated)
    with pytest.raises(AssertionError):
        _same(_domain(ORDER_MATTERS), PlanOptions())


def test_nothing_is_analysed_where_nothing_is_unordered(monkeypatch):
    calls = []
    monkeypatch.setattr(CommuteAnalysis, "commute",
                        lambda self, a, b: calls.append((a, b)) or False)
    text = ORDER_MATTERS.replace("2: Set();", "2: Set() > 1;")
    solve(_domain(text), PlanOptions())
    assert calls == []


def test_a_network_beyond_the_limit_commutes_with_nothing(monkeypatch):
    monkeypatch.setattr(expansion_module, "GROUND_LIMIT", 1)
    a = _analysis(_domain(fetch_text([((0,), "none", False)] * 2)))
    assert not a.commute(_bring(0), _bring(1))


def test_nodes_grow_at_most_quadratically_on_independent_items():
    """Independent items: one root order, and the dead ends keyed on the variables the tasks
    left touch stop the search of the items after one from being repeated for each way that
    one was done at no lower cost. (Each better choice found for an item searches the items
    after it again, once: at most quadratic.)"""
    def nodes(n):
        items = [((0, 1), ("info", "contradiction", "none")[i % 3], False) for i in range(n)]
        r = solve(_domain(fetch_text(items)), PlanOptions(max_steps=2 * n + 2))
        assert r.report == "OK" and r.optimal
        return r.stats["nodes"]
    small, large = nodes(8), nodes(16)
    assert large <= 4 * small
