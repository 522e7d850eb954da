"""The procedural planner as modules of one job each (translator/procedural/, docs/architecture.md
"Modules"): each module says what it does in its docstring, stays small, keeps its private
names to itself, reads no other object's private attributes, and sets every attribute of
its classes first in __init__ (the checks of tests/asp/test_translate_pipeline.py)."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "translator" / "procedural"


def _modules():
    return sorted(PACKAGE.glob("*.py"))


def _trees():
    return [(path, ast.parse(path.read_text())) for path in _modules()]


def test_the_package_has_its_modules():
    names = {p.stem for p in _modules()}
    assert {"planner", "commute", "world", "evaluation", "effects", "scorer"} <= names
    assert "search" not in names


def test_every_module_says_what_it_does():
    for path, tree in _trees():
        doc = ast.get_docstring(tree)
        assert doc and len(doc.split()) >= 10, path.name


def test_no_module_of_the_procedural_planner_is_long():
    for path in _modules():
        assert len(path.read_text().splitlines()) <= 600, path.name


def test_no_module_calls_another_modules_private_names():
    # a private name (`_x`) defined in one module of the package and used in another
    defined = {}
    for path, tree in _trees():
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and node.name.startswith("_") \
                    and not node.name.startswith("__"):
                defined.setdefault(node.name, set()).add(path.name)
            elif isinstance(node, ast.Assign) and node in tree.body:
                for t in node.targets:
                    if isinstance(t, ast.Name) and t.id.startswith("_"):
                        defined.setdefault(t.id, set()).add(path.name)
    assert defined
    for path, tree in _trees():
        for node in ast.walk(tree):
            name = node.attr if isinstance(node, ast.Attribute) else (
                node.id if isinstance(node, ast.Name) else None)
            if name in defined:
                assert path.name in defined[name], (path.name, name)
            if isinstance(node, ast.ImportFrom):
                assert not any(a.name.startswith("_") for a in node.names), (path.name, node.module)


def test_no_module_reads_another_objects_private_attributes():
    # `x._y` only on self: an object's private state is its own class's
    for path, tree in _trees():
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr.startswith("_") \
                    and not node.attr.startswith("__"):
                assert isinstance(node.value, ast.Name) and node.value.id == "self", \
                    (path.name, node.lineno, node.attr)


def test_every_attribute_is_first_set_in_init():
    for path, tree in _trees():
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
