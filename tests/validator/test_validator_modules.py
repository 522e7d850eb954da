"""The validator as modules of one job each (translator/validator/, docs/architecture.md): each
module says what it does, stays small, keeps its private names to itself, sets its objects'
attributes in __init__, and the package imports neither planner."""

import ast
from pathlib import Path

from package_structure import (attributes_first_set_outside_init, long_modules,
                               modules_without_docstring, private_names_used_across_modules)

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "translator" / "validator"
MODULES = sorted(PACKAGE.glob("*.py"))


def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(), str(path))


def test_the_package_is_split():
    # the replay, the objective, the branch search and the JSON reader are modules of their own
    names = {p.stem for p in MODULES}
    assert {"values", "state", "evaluate", "actions", "reasons", "objective", "branch_search",
            "validate", "plan_json"} <= names


def test_every_module_has_a_docstring_and_is_short():
    assert modules_without_docstring(PACKAGE) == []
    assert long_modules(PACKAGE) == []


def test_no_module_uses_another_modules_private_names():
    assert private_names_used_across_modules(PACKAGE) == []


def test_every_attribute_is_first_set_in_init():
    assert attributes_first_set_outside_init(PACKAGE) == []


def _imports(path: Path) -> set:
    """The absolute names of the translator's modules a module of the package imports."""
    out = set()
    for node in ast.walk(_tree(path)):
        if isinstance(node, ast.ImportFrom):
            base = "translator.validator" if node.level == 1 else \
                "translator" if node.level == 2 else ""
            mod = ".".join(x for x in (base, node.module) if x)
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return out


def test_the_replay_imports_neither_planner():
    # compare.py runs both planners; every other module is the independent implementation
    for path in MODULES:
        if path.name == "compare.py":
            assert any(m.startswith("translator.asp") for m in _imports(path))
            continue
        bad = {m for m in _imports(path)
               if m.startswith(("translator.asp", "translator.procedural"))}
        assert not bad, (path.name, bad)
