"""The range of numbers (docs/language.md, "Numbers and their range").

Out of range, every planner refuses a number with one positioned line on stderr and exit 2,
before planning: never a wrapped sum reported as an optimum (a cost of 4294967297 wrapped to
1 in clingo's 32-bit weights), never a traceback (clingo's "weight too large" at 2147483648, an
OverflowError for a cost function's 1e308), never a ground program that grows with a
duration. Each case runs as its own `python3 cli.py solve` process. At the largest accepted
values both planners answer, with the same exact objective.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import translator.procedural as procedural  # noqa: E402
from translator.asp import solve as asp_solve  # noqa: E402
from translator.asp.translate import costs as asp_costs, reify  # noqa: E402
from translator.costs import MAX_NUMBER  # noqa: E402
from translator.errors import HatpError  # noqa: E402
from translator.frontend.load import load_scenario  # noqa: E402
from translator.options import PlanOptions  # noqa: E402

ERROR_LINE = re.compile(r"^(?P<file>[^\n]+?):(?P<line>\d+):(?P<col>\d+): error: [^\n]+\n?$")

# One task with two one-action decompositions: Cheap (cost 10) and Dear (@COST@), or only
# Dear (@ONLY@ removes Cheap's alternative). `@@` marks where an error must point.
DOMAIN = """factdatabase {
  define entityType Thing;
  define entityAttributes Thing { dynamic atom bool done; static atom number w; }
  define entityAttributes Agent { dynamic atom Thing holds; }
  R = new Agent;
  H = new Agent;
  T = new Thing;
  T.done = false;
  @WORLD@
}
HTN {
  method Do(Thing O) {
    goal { O.done == true; };
    @CHEAP@
    { subtasks { 1: Dear(R, O); 2: Tidy(H, O); 3: Tidy(R, O); }; }
  }
  action Cheap(Agent A, Thing O) {
    effects { O.done = true; };
    cost { 10 };
  }
  action Dear(Agent A, Thing O) {
    effects { O.done = true; };
    cost { @COST@ };
    duration { @DURATION@ };
  }
  action Tidy(Agent A, Thing O) {
    cost { @TIDY@ };
  }
}
@RULES@
problem { tasks { 1: Do(T); }; }
"""
CHEAP = "{ subtasks { 1: Cheap(R, O); }; }"


def domain_text(cost="7", duration="1", tidy="0", cheap=True, world="T.w = 1;", rules=""):
    return (DOMAIN.replace("@COST@", cost).replace("@DURATION@", duration)
            .replace("@TIDY@", tidy).replace("@CHEAP@", CHEAP if cheap else "")
            .replace("@WORLD@", world).replace("@RULES@", rules))


def write_case(tmp_path: Path, text: str, costs: str = "") -> tuple[Path, list[str], tuple]:
    """The file (without the marker), the extra options, and the marker's (line, col)."""
    mark = text.index("@@")
    line = text.count("\n", 0, mark) + 1
    col = mark - (text.rfind("\n", 0, mark) + 1) + 1
    path = tmp_path / "case.hatp"
    path.write_text(text.replace("@@", ""))
    extra = []
    if costs:
        module = tmp_path / "case_costs.py"
        module.write_text("from fractions import Fraction\n" + costs)
        extra = ["--costs", str(module)]
    return path, extra, (line, col)


def solve_process(path: Path, *options: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "cli.py", "solve", str(path), *options], cwd=ROOT,
                          capture_output=True, text=True, timeout=120,
                          env={**os.environ, "HATP_ASP_PARSE_CACHE": "0"})


def assert_positioned_error(done: subprocess.CompletedProcess, path: Path, at: tuple,
                            fragment: str) -> None:
    assert done.returncode == 2, (done.returncode, done.stdout, done.stderr)
    assert "Traceback" not in done.stderr and done.stderr.count("\n") <= 1, done.stderr
    m = ERROR_LINE.match(done.stderr)
    assert m, done.stderr
    assert (m["file"], int(m["line"]), int(m["col"])) == (str(path), *at), done.stderr
    assert fragment in done.stderr, done.stderr


def fn(value: str) -> str:
    return f"def f(a, o):\n    return {value}\n"


# (name, domain text with @@ at the error, costs module, fragment of the message).
# Refused by both planners: each number itself is out of range.
BOTH = [
    ("literal cost 4294967297 (wrapped to 1, reported optimal)",
     domain_text(cost="@@4294967297"), "", "the number 4294967297 is outside the supported range"),
    ("literal cost 2147483648 (clingo: weight too large)",
     domain_text(cost="@@2147483648"), "", "the number 2147483648 is outside the supported range"),
    ("literal duration 10**30", domain_text(duration="@@1000000000000000000000000000000"), "",
     "the duration of Dear: a number of 31 digits is outside the supported range"),
    ("cost function 10**400", domain_text(cost="@@f(A, O)"), fn("10**400"),
     "the cost of Dear(R, T) is a number of 401 digits"),
    ("cost function 1e308 (OverflowError)", domain_text(cost="@@f(A, O)"), fn("1e308"),
     "the cost of Dear(R, T) is a number of 309 digits"),
    ("cost function -1e308", domain_text(cost="@@f(A, O)"), fn("-1e308"),
     "is a negative number of 309 digits"),
    ("cost function inf", domain_text(cost="@@f(A, O)"), fn("float('inf')"), "must be finite"),
    ("cost function nan", domain_text(cost="@@f(A, O)"), fn("float('nan')"), "must be finite"),
    ("cost function huge Fraction", domain_text(cost="@@f(A, O)"), fn("Fraction(10**400, 3)"),
     "is a number of 400 digits"),
    ("cost function 2**31", domain_text(cost="@@f(A, O)"), fn("2**31"), "is 2147483648"),
    ("cost operand", domain_text(cost="1 + @@f(A, O)"), fn("2**40"),
     "the value of cost function f is 1099511627776"),
    ("cost sum", domain_text(cost="@@2147483647 + 1"), "", "is 2147483648"),
    ("duration function 10**400", domain_text(duration="@@f(A, O)"), fn("10**400"),
     "the duration of Dear(R, T) is a number of 401 digits"),
    ("duration pair inf", domain_text(duration="@@f(A, O)"), fn("(1, float('inf'))"),
     "must be finite"),
    ("penalty 3000000000",
     domain_text(rules="socialrules { @@undesirableState u { H.holds != NULL; } penalty 3000000000; }"),
     "", "u: the penalty 3000000000 is outside the supported range"),
    ("weight 2**31",
     domain_text(rules="socialrules { @@intricateLinks { weight 2147483648; } }"),
     "", "the weight 2147483648 is outside the supported range"),
    ("penalty with 7 decimals",
     domain_text(rules="socialrules { @@undesirableState u { H.holds != NULL; } penalty 0.0000001; }"),
     "", "has more than 6 decimals"),
    ("priority 3000000000",
     domain_text(rules="socialrules { @@undesirableState u { H.holds != NULL; } penalty 1 priority 3000000000; }"),
     "", "the priority 3000000000 is outside the supported range"),
]

# Refused by the ASP planner only: the number fits, its scaled value or a sum over a plan
# would not (the procedural planner computes exactly and answers).
ASP_ONLY = [
    ("cost 2**31-1 times 64 actions", domain_text(cost="@@2147483647"), "", [],
     "the ASP planner's objective at priority 1 could reach", Fraction(10)),
    ("cost at the limit plus one", domain_text(cost="@@33038210"), "", [],
     "objective at priority 1 could reach 2147483650", Fraction(10)),
    ("decimal cost scaled past 32 bits", domain_text(cost="@@2147483.649"), "", [],
     "in the ASP planner's units", Fraction(10)),
    ("state value 3000000000", domain_text(world="@@T.w = 3000000000;"), "", [],
     "the number 3000000000 is beyond clingo's 2147483647", Fraction(7)),
    ("penalty times 64 actions",
     domain_text(rules="socialrules { @@undesirableState u { H.holds == NULL; } penalty 100000000; }"),
     "", [], "the penalty of u (100000000): the ASP planner's objective at priority 1", None),
    ("duration of 2,000,000,000 with wastedTime (24 GB before)",
     domain_text(cost="20", duration="@@2000000000",
                 rules="socialrules { wastedTime { agents R; weight 1; } }"),
     "", ["--time-limit", "2"], "beyond the 65536 the ASP planner's wastedTime", None),
    ("duration of 20000 with intricateLinks",
     domain_text(cost="20", duration="@@20000", rules="socialrules { intricateLinks { weight 1; } }"),
     "", [], "makes a schedule of up to", None),
]


@pytest.mark.parametrize("name,text,costs,fragment", BOTH, ids=[c[0] for c in BOTH])
@pytest.mark.parametrize("planner", ["asp", "procedural"])
def test_out_of_range_numbers_are_positioned_errors_on_both_planners(tmp_path, name, text,
                                                                     costs, fragment, planner):
    path, extra, at = write_case(tmp_path, text, costs)
    done = solve_process(path, *extra, "--planner", planner)
    assert_positioned_error(done, path, at, fragment)


@pytest.mark.parametrize("name,text,costs,options,fragment,objective", ASP_ONLY,
                         ids=[c[0] for c in ASP_ONLY])
def test_numbers_the_asp_planner_cannot_hold_are_positioned_errors(tmp_path, name, text, costs,
                                                                   options, fragment, objective):
    path, extra, at = write_case(tmp_path, text, costs)
    done = solve_process(path, *extra, *options)
    assert_positioned_error(done, path, at, fragment)


@pytest.mark.parametrize("name,text,costs,options,fragment,objective", ASP_ONLY,
                         ids=[c[0] for c in ASP_ONLY])
def test_the_procedural_planner_answers_where_only_the_asp_planner_refuses(
        tmp_path, name, text, costs, options, fragment, objective):
    path, extra, _ = write_case(tmp_path, text, costs)
    done = solve_process(path, *extra, *options, "--planner", "procedural", "--format", "json")
    # (with --time-limit the procedural planner tells each better plan on stderr)
    assert done.returncode == 0 and "error" not in done.stderr, done.stderr
    assert "Traceback" not in done.stderr
    import json
    plan = json.loads(done.stdout)
    assert plan["report"] == "OK" and plan["optimal"] is True
    if objective is not None:
        assert Fraction(str(plan["objective"][0][1])) == objective


# --------------------------------------------------------------------------- the largest values

def load(tmp_path: Path, text: str, name: str = "edge.hatp"):
    path = tmp_path / name
    path.write_text(text)
    domain, _ = load_scenario((str(path),))
    return domain


def objective(result):
    return [(int(p), Fraction(v)) for p, v in result.objective]


def both_planners(domain, options):
    asp = asp_solve.solve(domain, options)
    proc = procedural.solve(domain, options)
    assert asp.report == proc.report == "OK" and asp.optimal and proc.optimal
    assert objective(asp) == objective(proc)
    return asp


def refused_by_asp(domain, options) -> bool:
    try:
        reify(domain, options)
    except HatpError:
        return True
    return False


def test_the_largest_cost_of_a_plan_of_three_dear_actions(tmp_path):
    # Dear plus two Tidy actions of the same cost C, --max-steps 3: the bound of level 1 is
    # 3 C (the actions) + 3 C (the least costs charged in advance), so C = MAX // 6 is the
    # largest accepted; the plan costs 3 C = 1073741823, past 2^30, on both planners alike
    c = MAX_NUMBER // 6
    options = PlanOptions(max_steps=3)
    text = domain_text(cost=str(c), tidy=str(c), cheap=False)
    asp = both_planners(load(tmp_path, text), options)
    assert objective(asp) == [(1, Fraction(3 * c))]
    assert refused_by_asp(load(tmp_path, domain_text(cost=str(c + 1), tidy=str(c), cheap=False),
                               "over.hatp"), options)


def test_the_largest_decimal_cost(tmp_path):
    # costs of 3 decimals are scaled by 1000: 3 actions of 357913.941 make 1073741823 units
    c = Fraction(MAX_NUMBER // 6, 1000)
    options = PlanOptions(max_steps=3)
    text = domain_text(cost=str(float(c)), tidy=str(float(c)), cheap=False)
    asp = both_planners(load(tmp_path, text), options)
    assert objective(asp) == [(1, 3 * c)]
    over = str(float(c + Fraction(1, 1000)))
    assert refused_by_asp(load(tmp_path, domain_text(cost=over, tidy=str(float(c)), cheap=False),
                               "over.hatp"), options)


def test_the_largest_cost_at_the_default_bound_is_still_chosen_right(tmp_path):
    # 33038209 is accepted at --max-steps 64 (64 C + C <= MAX): both planners choose Cheap.
    # Before the check, 4294967297 wrapped to 1 and the ASP planner "proved" Dear optimal.
    options = PlanOptions()
    domain = load(tmp_path, domain_text(cost="33038209"))
    asp = both_planners(domain, options)
    assert objective(asp) == [(1, Fraction(10))]
    assert [p.name for p in asp.primitives] == ["Cheap"]
    assert refused_by_asp(load(tmp_path, domain_text(cost="33038210"), "over.hatp"), options)


def test_the_largest_penalty(tmp_path):
    # a state rule that holds after each of the 3 actions: level 1 is bounded by
    # 3 x (the costs) + 3 x the penalty; the plan pays it 3 times
    rules = "socialrules { undesirableState u { H.holds == NULL; } penalty @P@; }"
    options = PlanOptions(max_steps=3)
    pen = (MAX_NUMBER - 3 * 1 - 3 * 1) // 3
    domain = load(tmp_path, domain_text(cost="1", tidy="1", cheap=False,
                                        rules=rules.replace("@P@", str(pen))))
    asp = both_planners(domain, options)
    assert objective(asp) == [(1, Fraction(3 + 3 * pen))]
    assert refused_by_asp(load(tmp_path, domain_text(cost="1", tidy="1", cheap=False,
                                                     rules=rules.replace("@P@", str(pen + 1))),
                               "over.hatp"), options)


def test_the_longest_duration_the_schedule_accepts(tmp_path, monkeypatch):
    # wastedTime needs the schedule: min(--max-steps, ticks) x the longest duration (in
    # quanta of the gcd of the durations) at most SCHEDULE_LIMIT. With 3 actions and
    # durations 1 and D, D = SCHEDULE_LIMIT // 3 is the longest accepted. The limit is
    # lowered here so that the case at the limit grounds in a moment (at 65536 it takes
    # some 450 MB: docs/language.md); the boundary is computed the same way.
    monkeypatch.setattr(asp_costs, "SCHEDULE_LIMIT", 300)
    d = asp_costs.SCHEDULE_LIMIT // 3
    options = PlanOptions(max_steps=3)
    rules = "socialrules { wastedTime { agents R, H; weight 1; } }"
    domain = load(tmp_path, domain_text(cost="1", tidy="1", cheap=False, duration=str(d),
                                        rules=rules))
    asp = both_planners(domain, options)
    assert asp.primitives and max(p.end for p in asp.primitives) >= d
    assert refused_by_asp(load(tmp_path, domain_text(cost="1", tidy="1", cheap=False,
                                                     duration=str(d + 1), rules=rules),
                               "over.hatp"), options)


def test_durations_without_a_schedule_rule_are_not_limited_by_the_schedule(tmp_path):
    # without wastedTime or intricateLinks the durations are only arithmetic on the plan
    domain = load(tmp_path, domain_text(cost="1", tidy="1", cheap=False, duration="2000000000"))
    asp = both_planners(domain, PlanOptions(max_steps=3))
    assert max(p.end for p in asp.primitives) >= 2000000000


def test_the_objective_unit_is_the_least_that_makes_the_weights_integers(tmp_path):
    # costs in eighths, an effortBalancing weight in thousandths, a half duration: the
    # product of the powers of ten of the decimals in use would be 10^3 x 10 x 10^3; the
    # least unit that makes every cost, weight x cost and weight x time quantum an integer
    # is 8 x 1000 (wastedTime's 2 x 1/2 is an integer already)
    rules = "socialrules { effortBalancing { agents R, H; weight 0.001; } wastedTime { agents H; weight 2; } }"
    text = domain_text(cost="2.125", tidy="0.5", cheap=False, duration="0.5", rules=rules)
    facts = reify(load(tmp_path, text), PlanOptions(max_steps=3))
    assert facts.unit == 8 * 1000
    both_planners(load(tmp_path, text, "again.hatp"), PlanOptions(max_steps=3))


# --------------------------------------------------------------------------- the strategies

def test_the_differential_strategies_draw_large_values_the_asp_planner_accepts():
    # tests/properties/test_differential.py compares both planners on these domains; the large values
    # must be there (not all dropped by fits_asp) and within the ASP planner's range
    from hypothesis import HealthCheck, Phase, find, settings
    sys.path.insert(0, str(ROOT / "tests"))
    from strategies import domains, domains_with_rules, fits_asp

    # generation only: shrinking the example found would reify every candidate again
    quick = settings(max_examples=1000, database=None, phases=(Phase.generate,), derandomize=True,
                     suppress_health_check=list(HealthCheck))
    big_cost = find(domains(), lambda d: any(isinstance(a.cost.value, int) and a.cost.value >= 2 ** 20
                                             for a in d.actions if hasattr(a.cost, "value")),
                    settings=quick)
    assert fits_asp(big_cost)
    big_weight = find(domains_with_rules(),
                      lambda d: any(getattr(r, "penalty", getattr(r, "weight", 0)) >= 10 ** 5
                                    for r in d.social_rules), settings=quick)
    assert fits_asp(big_weight)


def test_fits_asp_tells_the_asp_planners_range(tmp_path):
    sys.path.insert(0, str(ROOT / "tests"))
    from strategies import fits_asp
    # at max_steps 10 (plan_options' largest): 10 C + C <= MAX
    assert fits_asp(load(tmp_path, domain_text(cost=str(MAX_NUMBER // 11))))
    assert not fits_asp(load(tmp_path, domain_text(cost=str(MAX_NUMBER // 11 + 1)), "over.hatp"))
