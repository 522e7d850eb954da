"""The ASP translator as a pipeline (translator/asp/translate/, docs/architecture.md "The ASP
translator's stages"): each stage returns its result and none changes an earlier stage's; each
module stays small and keeps its private names to itself."""

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))

import generate  # noqa: E402
from translator.asp.translate import reify, translate  # noqa: E402
from translator.frontend.load import load_scenario  # noqa: E402
from translator.options import PlanOptions  # noqa: E402
from translator.frontend.parser import parse_hatp  # noqa: E402
from package_structure import (attributes_first_set_outside_init, long_modules,  # noqa: E402
                               modules_without_docstring, private_names_used_across_modules)

PACKAGE = ROOT / "translator" / "asp" / "translate"


def _grounded_root_after(domain) -> dict:
    tasks = domain.problem.tasks
    ids = [s.id for s in tasks]
    return {j: [ids.index(a) for a in s.after if a in ids] for j, s in enumerate(tasks)}


def test_the_reduction_leaves_the_root_orderings_of_the_network_as_grounded():
    # the fetch family's unordered root tasks commute: the reduction fixes the written
    # order for the windows, in its own result; the network keeps the problem's orderings
    domain = parse_hatp(generate.fetch(5, 2, seed=3), "fetch.hatp")
    t = translate(domain, PlanOptions())
    assert t.network.root_after == _grounded_root_after(domain)
    assert t.reduction.root_after != t.network.root_after
    n = len(t.network.root_syms)
    assert t.reduction.root_after == {j: ([j - 1] if j else []) for j in range(n)}
    assert all(f"rrange({j},{j},{j})." in t.facts.text.splitlines() for j in range(1, n + 1))


def test_the_reduction_leaves_the_decompositions_of_the_network_as_grounded():
    domain, _ = load_scenario([str(ROOT / "tests" / "cases" / "front_runs_at_the_cut.hatp")])
    t = translate(domain, PlanOptions())
    made_total = {int(x) for x in re.findall(r"^dtotal\((\d+)\)\.$", "\n".join(t.reduction.facts), re.M)}
    assert made_total
    changed = 0
    for g, decs in t.network.dec_children.items():
        for k, (subs, after) in enumerate(decs):
            reduced = t.reduction.dec_children[g][k]
            assert reduced[0] == subs
            if after is not None and reduced[1] is None:
                changed += 1
    assert changed == len(made_total)
    # translating again from the same domain gives the same facts: nothing carried over
    assert reify(domain, PlanOptions()).text == t.facts.text


def test_no_module_of_the_translator_is_long():
    assert long_modules(PACKAGE) == []


def test_no_module_uses_another_modules_private_names():
    assert private_names_used_across_modules(PACKAGE) == []


def test_every_attribute_is_first_set_in_init():
    assert attributes_first_set_outside_init(PACKAGE) == []


def test_every_module_of_the_translator_says_what_it_does():
    assert modules_without_docstring(PACKAGE) == []
