"""The ASP planner's partial-order reduction of commuting siblings (docs/semantics.md, S25;
translator/asp/translate/commute.py, encodings/reduction.lp) and the time limit that covers
translation and grounding.

* On random scenarios with many unordered siblings (tests/strategies.py, commuting_domains),
  the reduced search gives the report and the proven optimal objective of the unreduced one,
  and its plan passes the validator.
* The commute facts on hand-made domains: independent items commute; a shared variable, a
  sequence rule that can match, wastedTime over a shared agent, a possible question: not.
* A mutation check: an analysis that ignores reads and writes makes a test of this file fail
  (test_an_analysis_blind_to_variables_is_caught runs the check on the mutant).
* `--time-limit S` returns soon after S seconds on a large clean-table, where grounding alone
  takes several times S.
"""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
import tempfile
import time
from fractions import Fraction

import pytest
from hypothesis import HealthCheck, Phase, find, given, settings
from hypothesis import strategies as st

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from strategies import commuting_domains, plan_options, to_hatp  # noqa: E402

import translator.asp.translate.commute as commute_mod  # noqa: E402
import translator.asp.solve as asp_solve  # noqa: E402
import translator.validator.validate as validate_mod  # noqa: E402
from translator.asp.translate import reify  # noqa: E402
from translator.frontend.load import load_scenario  # noqa: E402
from translator.options import PlanOptions  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import generate  # noqa: E402

# few examples in the default profile (each plans twice), the long profile's 2000
_EXAMPLES = settings.default.max_examples if settings.default.max_examples > 50 else 15
_SETTINGS = settings(max_examples=_EXAMPLES, deadline=None,
                     suppress_health_check=list(HealthCheck))


def objective(result):
    return [(int(p), Fraction(v)) for p, v in result.objective]


def commute_facts(domain, options=PlanOptions()) -> list[str]:
    text = reify(domain, options).text
    return [line for line in text.splitlines() if line.startswith(("commute(", "rcommute("))]


def reduction_problem(domain, options):
    """What is wrong with the reduced search against the unreduced one (None: nothing)."""
    reduced = asp_solve.solve(domain, dataclasses.replace(options, reduction=True))
    full = asp_solve.solve(domain, dataclasses.replace(options, reduction=False))
    if reduced.report != full.report:
        return f"reports differ: reduced {reduced.report}, unreduced {full.report}"
    if not (reduced.optimal and full.optimal):
        return "not both proven optimal"
    if full.report != "NO_PLAN" and objective(reduced) != objective(full):
        return f"objectives differ: reduced {objective(reduced)}, unreduced {objective(full)}"
    problems = validate_mod.validate(domain, reduced, options)
    if problems:
        return "the validator rejects the reduced plan: " + "; ".join(problems)
    return None


@_SETTINGS
@given(commuting_domains(), plan_options())
def test_reduced_and_unreduced_search_agree(domain, options):
    problem = reduction_problem(domain, options)
    assert problem is None, problem + "\n" + to_hatp(domain)


def test_the_strategy_draws_commuting_siblings():
    # the property above tests the reduction only if its scenarios have commute facts
    found = find(commuting_domains(), lambda d: bool(commute_facts(d)),
                 settings=settings(max_examples=300, database=None, deadline=None,
                                   phases=[Phase.generate],
                                   suppress_health_check=list(HealthCheck)))
    assert commute_facts(found)


# --------------------------------------------------------------------------- hand-made domains

def load(tmp_path, text: str, name: str = "s.hatp"):
    path = tmp_path / name
    path.write_text(text)
    domain, _ = load_scenario([str(path)])
    return domain


# Two items, two agents, no myself: Move(A, O) writes O.at only. `shared` makes both
# actions also write one counter; `rules` is a socialrules block; `who` the agent of each.
def items(shared: bool = False, rules: str = "", who=("H1", "H2"), unordered_method=False) -> str:
    counter = "COUNTER.n = true;" if shared else ""
    method = ("method Both() { { subtasks { 1: Move(H1, I1); 2: Move(H2, I2); }; } }"
              if unordered_method else "")
    tasks = ("1: Both();" if unordered_method else
             f"1: Fetch({who[0]}, I1); 2: Fetch({who[1]}, I2);")
    return f"""
factdatabase {{
  define entityType Item;
  define entityType Counter;
  define entityAttributes Item {{ dynamic atom bool at; }}
  define entityAttributes Counter {{ dynamic atom bool n; }}
  H1 = new Agent;
  H2 = new Agent;
  I1 = new Item;
  I2 = new Item;
  COUNTER = new Counter;
  I1.at = false;
  I2.at = false;
}}
HTN {{
  method Fetch(Agent A, Item O) {{ {{ subtasks {{ 1: Move(A, O); }}; }} }}
  {method}
  action Move(Agent A, Item O) {{
    preconditions {{ O.at == false; }};
    effects {{ O.at = true; {counter} }};
    cost {{ 1 }};
    duration {{ 1 }};
  }}
}}
{rules}
problem {{ tasks {{ {tasks} }}; }}
"""


def test_independent_items_commute(tmp_path):
    assert commute_facts(load(tmp_path, items())) == ["rcommute(1,2)."]


def test_unordered_subtasks_of_a_decomposition_commute(tmp_path):
    facts = commute_facts(load(tmp_path, items(unordered_method=True)))
    assert len(facts) == 1 and facts[0].startswith("commute(") and facts[0].endswith(",1,2).")


def test_a_shared_variable_does_not_commute(tmp_path):
    assert commute_facts(load(tmp_path, items(shared=True))) == []


def test_a_sequence_rule_that_can_match_does_not_commute(tmp_path):
    rules = "socialrules { undesirableSequence twice { Move(A, O); Move(B, P); } penalty 1; }"
    assert commute_facts(load(tmp_path, items(rules=rules))) == []


def test_a_sequence_rule_on_other_actions_lets_them_commute(tmp_path):
    text = items(rules="socialrules { undesirableSequence never { Other(A); } penalty 1; }")
    text = text.replace("HTN {", "HTN {\n  action Other(Agent A) { cost { 1 }; duration { 1 }; }")
    assert commute_facts(load(tmp_path, text)) == ["rcommute(1,2)."]


def test_wasted_time_with_a_shared_agent_does_not_commute(tmp_path):
    rules = "socialrules { wastedTime { agents H1; weight 1; } }"
    assert commute_facts(load(tmp_path, items(rules=rules, who=("H1", "H1")))) == []
    # the same rule with disjoint agents: no stream order can change
    assert commute_facts(load(tmp_path, items(rules=rules), "b.hatp")) == ["rcommute(1,2)."]


def test_an_undesirable_state_on_a_written_variable_does_not_commute(tmp_path):
    rules = "socialrules { undesirableState late { I1.at == false; } penalty 1; }"
    assert commute_facts(load(tmp_path, items(rules=rules))) == []


def test_the_order_free_rules_let_items_commute(tmp_path):
    rules = ("socialrules { effortBalancing { agents H1, H2; weight 1; } "
             "intricateLinks { weight 1; } }")
    assert commute_facts(load(tmp_path, items(rules=rules))) == ["rcommute(1,2)."]


def test_a_possible_question_does_not_commute(tmp_path):
    # item 1 of the fetch family is unknown to myself: its task may end in a question
    text = generate.fetch(3, seed=1, kinds=("known",))
    facts = commute_facts(load(tmp_path, text))
    assert facts == []
    text = generate.fetch(3, seed=1, kinds=("different", "unknown", "entity"))
    assert commute_facts(load(tmp_path, text, "b.hatp")) == [
        "rcommute(1,2).", "rcommute(1,3).", "rcommute(2,3)."]


def test_a_belief_divergence_on_a_shared_variable_does_not_commute(tmp_path):
    # the consistency check (S15) inserts the communication before whichever comes first
    text = items().replace("I1.at = false;", "I1.at = false;\n  ROBOT = myself;\n  I1(H1).at = true;")
    text = text.replace("HTN {", """HTN {
  commAction Tell(Agent A, Agent B, Entity E, Attribute T) { cost { 1 }; duration { 1 }; }
  commAction Force(Agent A, Agent B, Entity E, Attribute T) { cost { 1 }; duration { 1 }; }
  beliefManagement { information { Tell; }; contradiction { Force; }; }""")
    text = text.replace("preconditions { O.at == false; };", "preconditions { O.at == false; COUNTER.n == false; };")
    text = text.replace("effects { O.at = true;  };", "effects { O.at = true; COUNTER(H1).n = true; };")
    domain = load(tmp_path, text)
    assert commute_facts(domain) == []


def test_no_reduction_emits_no_fact(tmp_path):
    assert commute_facts(load(tmp_path, items()), PlanOptions(reduction=False)) == []


# --------------------------------------------------------------------------- the mutation check

# Pass(D) needs D open; Open(D) opens it: only the order 2, 1 (against the written order)
# has a plan. Claiming the two commute cuts exactly that order.
ORDER_MATTERS = """
factdatabase {
  define entityType Door;
  define entityAttributes Door { dynamic atom bool open; dynamic atom bool passed; }
  H = new Agent;
  D = new Door;
  D.open = false;
  D.passed = false;
}
HTN {
  action Pass(Agent A, Door X) { preconditions { X.open == true; }; effects { X.passed = true; };
                                 cost { 1 }; duration { 1 }; }
  action Open(Agent A, Door X) { effects { X.open = true; }; cost { 1 }; duration { 1 }; }
}
problem { tasks { 1: Pass(H, D); 2: Open(H, D); }; }
"""


def blind_commute(self, x, y):
    """The mutant: commute() without its conditions on reads and writes."""
    a, b = self.tree(x), self.tree(y)
    return not (a.asks or b.asks)


def test_order_dependent_tasks_keep_both_orders(tmp_path):
    domain = load(tmp_path, ORDER_MATTERS)
    assert commute_facts(domain) == []
    assert reduction_problem(domain, PlanOptions(max_steps=6)) is None


def test_an_analysis_blind_to_variables_is_caught(tmp_path, monkeypatch):
    domain = load(tmp_path, ORDER_MATTERS)
    monkeypatch.setattr(commute_mod.Commute, "commute", blind_commute)
    assert commute_facts(domain) == ["rcommute(1,2)."]
    problem = reduction_problem(domain, PlanOptions(max_steps=6))
    assert problem is not None and "reports differ" in problem


# Order-sensitive roots: 2..4 unordered root actions over four flags, each maybe needing a
# flag's value and setting one: whether a plan exists, and its cost, depend on the order.
@st.composite
def flag_scenarios(draw) -> str:
    n = draw(st.integers(2, 4))
    acts, tasks = [], []
    for i in range(n):
        pre = ""
        if draw(st.booleans()):
            pre = f"F{draw(st.integers(0, 3))}.v == {draw(st.sampled_from(['true', 'false']))};"
        eff = f"F{draw(st.integers(0, 3))}.v = {draw(st.sampled_from(['true', 'false']))};"
        acts.append(f"  action A{i}(Agent X) {{ preconditions {{ {pre} }}; effects {{ {eff} }}; "
                    f"cost {{ {draw(st.integers(1, 3))} }}; duration {{ 1 }}; }}")
        tasks.append(f"{i + 1}: A{i}(H);")
    return ("factdatabase {\n  define entityType Flag;\n  define entityAttributes Flag { dynamic atom bool v; }\n"
            "  H = new Agent;\n" + "".join(f"  F{k} = new Flag;\n  F{k}.v = false;\n" for k in range(4))
            + "}\nHTN {\n" + "\n".join(acts) + "\n}\n"
            + f"problem {{ tasks {{ {' '.join(tasks)} }}; }}\n")


def flag_problem(text: str):
    with tempfile.TemporaryDirectory() as d:      # private: mkdtemp's mode 0700
        path = os.path.join(d, "flags.hatp")
        with open(path, "w") as fh:
            fh.write(text)
        domain, _ = load_scenario([path])
    return reduction_problem(domain, PlanOptions(max_steps=6))


@settings(max_examples=max(25, _EXAMPLES), deadline=None, suppress_health_check=list(HealthCheck))
@given(flag_scenarios())
def test_reduction_keeps_the_optimum_of_order_sensitive_roots(text):
    problem = flag_problem(text)
    assert problem is None, problem + "\n" + text


def reads_blind_commute(self, x, y):
    """The mutant: commute() that sees writes against writes only, not against reads."""
    a, b = self.tree(x), self.tree(y)
    return not (a.asks or b.asks or a.writes & b.writes)


@pytest.mark.parametrize("mutant", [blind_commute, reads_blind_commute])
def test_a_mutant_fails_the_order_sensitive_property(monkeypatch, mutant):
    # the property above, run on the mutant, finds a scenario it gets wrong
    monkeypatch.setattr(commute_mod.Commute, "commute", mutant)
    found = find(flag_scenarios(), lambda t: flag_problem(t) is not None,
                 settings=settings(max_examples=300, database=None, deadline=None,
                                   phases=[Phase.generate], suppress_health_check=list(HealthCheck)))
    assert flag_problem(found) is not None


# --------------------------------------------------------------------------- the time limit

def _wall(args, cwd) -> tuple[float, subprocess.CompletedProcess]:
    t0 = time.perf_counter()
    done = subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=300)
    return time.perf_counter() - t0, done


@pytest.mark.parametrize("tapes", [12, 20])
def test_the_time_limit_covers_translation_and_grounding(tmp_path, tapes):
    # grounding alone takes several times the limit here (7 s at 12 tapes, 50 s at 20)
    path = tmp_path / f"ct{tapes}.hatp"
    path.write_text(generate.clean_table(tapes, roots="unordered"))
    limit = 2.0
    # what the limit cannot cover: starting the interpreter, before cli.py's first line
    start, _ = _wall([sys.executable, "-c", "pass"], ROOT)
    wall, done = _wall([sys.executable, "cli.py", "solve", str(path), "--time-limit", str(limit),
                        "--format", "json"], ROOT)
    assert done.returncode in (0, 1), done.stderr
    assert "Traceback" not in done.stderr and "clingo" not in done.stderr.lower()
    plan = json.loads(done.stdout)
    assert plan["optimal"] is False
    assert plan["report"] in ("OK", "NO_PLAN")
    # Without the limit covering grounding this run takes 12 s (12 tapes) to 77 s (20 tapes);
    # the margin here is wide so that a loaded machine cannot fail the test: the S + 0.5 s
    # figure itself is measured by bench/reduction.py.
    assert wall - start <= limit + 3.0, (wall, start)


def test_a_time_limited_session_still_plans(tmp_path):
    # the limit's thread returns the optimum when there is time for it, and the session
    # answers and plans again (driver rounds)
    domain = load(tmp_path, items())
    result = asp_solve.AspSession(domain, PlanOptions(time_limit=30)).solve()
    assert result.report == "OK" and result.optimal and objective(result) == [(1, Fraction(2))]
