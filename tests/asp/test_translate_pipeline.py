"""The ASP translator as a pipeline (translator/asp/translate/, docs/architecture.md "The ASP
translator's stages"): each stage returns its result and none changes an earlier stage's; each
module stays small and keeps its private names to itself."""

import ast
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


def _modules():
    return sorted(PACKAGE.glob("*.py"))


def test_no_module_of_the_translator_is_long():
    for path in _modules():
        assert len(path.read_text().splitlines()) <= 600, path.name


def test_no_module_calls_another_modules_private_names():
    # a private name (`_x`) defined in one module of the package and used in another
    defined = {}
    for path in _modules():
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and node.name.startswith("_") \
                    and not node.name.startswith("__"):
                defined.setdefault(node.name, set()).add(path.name)
    for path in _modules():
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            name = node.attr if isinstance(node, ast.Attribute) else (
                node.id if isinstance(node, ast.Name) else None)
            if name in defined:
                assert path.name in defined[name], (path.name, name)
            if isinstance(node, ast.ImportFrom):
                assert not any(a.name.startswith("_") for a in node.names), (path.name, node.module)


def test_every_attribute_is_first_set_in_init():
    for path in _modules():
        tree = ast.parse(path.read_text())
        for cls in (n for n in ast.walk(tree) if isinstance(n, ast.ClassDef)):
            in_init, elsewhere = set(), {}
            for fn in (n for n in cls.body if isinstance(n, ast.FunctionDef)):
                for node in ast.walk(fn):
                    targets = (node.targets if isinstance(node, ast.Assign) else
                               [node.target] if isinstance(node, (ast.AnnAssign, ast.AugAssign)) else [])
                    for t in targets:
                        for x in ast.walk(t):
                            if isinstance(x, ast.Attribute) and isinstance(x.value, ast.Name) and x.value.id == "self":
                                (in_init.add(x.attr) if fn.name == "__init__" else elsewhere.setdefault(x.attr, fn.name))
            late = {a: fn for a, fn in elsewhere.items() if a not in in_init}
            assert not late, (path.name, cls.name, late)
