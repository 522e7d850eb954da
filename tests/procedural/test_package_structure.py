"""The procedural planner as modules of one job each (translator/procedural/, docs/architecture.md
"Modules"): each module says what it does in its docstring, stays small, keeps its private
names to itself, reads no other object's private attributes, and sets every attribute of
its classes first in __init__ (the checks of tests/asp/test_translate_pipeline.py)."""

import ast
from pathlib import Path

from package_structure import (attributes_first_set_outside_init, long_modules,
                               private_names_used_across_modules)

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
    assert long_modules(PACKAGE) == []


def test_no_module_calls_another_modules_private_names():
    assert private_names_used_across_modules(PACKAGE) == []


def test_no_module_reads_another_objects_private_attributes():
    # `x._y` only on self: an object's private state is its own class's
    for path, tree in _trees():
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr.startswith("_") \
                    and not node.attr.startswith("__"):
                assert isinstance(node.value, ast.Name) and node.value.id == "self", \
                    (path.name, node.lineno, node.attr)


def test_every_attribute_is_first_set_in_init():
    assert attributes_first_set_outside_init(PACKAGE) == []
