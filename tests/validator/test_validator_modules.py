"""The validator as modules of one job each (translator/validator/, docs/architecture.md): each
module says what it does, stays small, keeps its private names to itself, sets its objects'
attributes in __init__, and the package imports neither planner."""

import ast
from pathlib import Path

import pytest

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


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_every_module_has_a_docstring_and_is_short(path):
    assert ast.get_docstring(_tree(path)), path.name
    assert len(path.read_text().splitlines()) <= 600, path.name


def _private_definitions() -> dict:
    """Private names (`_x`) defined at a module's top level (functions, classes, constants),
    with the modules defining them."""
    defined: dict = {}
    for path in MODULES:
        for node in _tree(path).body:
            names = []
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                names = [node.name]
            elif isinstance(node, (ast.Assign, ast.AnnAssign)):
                targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                names = [t.id for t in targets if isinstance(t, ast.Name)]
            for name in names:
                if name.startswith("_") and not name.startswith("__"):
                    defined.setdefault(name, set()).add(path.name)
    return defined


def test_no_module_uses_another_modules_private_names():
    defined = _private_definitions()
    assert defined        # the walk sees private names (e.g. validate.py's _Replay)
    for path in MODULES:
        for node in ast.walk(_tree(path)):
            name = node.attr if isinstance(node, ast.Attribute) else (
                node.id if isinstance(node, ast.Name) else None)
            if name in defined:
                assert path.name in defined[name], (path.name, name)
            if isinstance(node, ast.ImportFrom):
                assert not any(a.name.startswith("_") for a in node.names), (path.name, node.module)


def test_every_attribute_is_first_set_in_init():
    for path in MODULES:
        for cls in (n for n in ast.walk(_tree(path)) if isinstance(n, ast.ClassDef)):
            in_init, elsewhere = set(), {}
            for fn in (n for n in cls.body if isinstance(n, ast.FunctionDef)):
                for node in ast.walk(fn):
                    targets = (node.targets if isinstance(node, ast.Assign) else
                               [node.target] if isinstance(node, (ast.AnnAssign, ast.AugAssign)) else [])
                    for t in targets:
                        for x in ast.walk(t):
                            if isinstance(x, ast.Attribute) and isinstance(x.value, ast.Name) \
                                    and x.value.id == "self":
                                if fn.name == "__init__":
                                    in_init.add(x.attr)
                                else:
                                    elsewhere.setdefault(x.attr, fn.name)
            late = {a: fn for a, fn in elsewhere.items() if a not in in_init}
            assert not late, (path.name, cls.name, late)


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
