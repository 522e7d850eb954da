"""The front end's modules (translator/frontend/, docs/architecture.md): each of one job, said
in its docstring, none long, none using another module's private names, every attribute of a
class first set in an __init__ (its own or a base class's in the package)."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "translator" / "frontend"
MAX_LINES = 600


def _modules(package=None):
    return sorted((package or PACKAGE).glob("*.py"))


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def _defined_private_names(tree: ast.Module) -> set:
    """Functions, classes, methods, module-level names and `self._x` attributes named `_x`."""
    out = set()
    for node in tree.body:
        targets = (node.targets if isinstance(node, ast.Assign) else
                   [node.target] if isinstance(node, ast.AnnAssign) else [])
        out |= {t.id for t in targets if isinstance(t, ast.Name) and _private(t.id)}
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and _private(node.name):
            out.add(node.name)
        if isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store) \
                and isinstance(node.value, ast.Name) and node.value.id == "self" and _private(node.attr):
            out.add(node.attr)
    return out


def long_modules(package=None) -> list:
    return [(p.name, n) for p in _modules(package) if (n := len(p.read_text().splitlines())) > MAX_LINES]


def modules_without_docstring(package=None) -> list:
    return [p.name for p in _modules(package) if not ast.get_docstring(ast.parse(p.read_text()))]


def private_names_used_across_modules(package=None) -> list:
    trees = {p.name: ast.parse(p.read_text()) for p in _modules(package)}
    defined = {}
    for name, tree in trees.items():
        for private in _defined_private_names(tree):
            defined.setdefault(private, set()).add(name)
    found = []
    for name, tree in trees.items():
        for node in ast.walk(tree):
            used = node.attr if isinstance(node, ast.Attribute) else (
                node.id if isinstance(node, ast.Name) else None)
            if used in defined and name not in defined[used]:
                found.append((name, used))
            if isinstance(node, ast.ImportFrom):
                found += [(name, a.name) for a in node.names if _private(a.name)]
    return sorted(set(found))


def attributes_first_set_outside_init(package=None) -> list:
    classes = {}        # name -> (bases, attributes set in __init__, {attribute: method} elsewhere)
    for path in _modules(package):
        for cls in (n for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.ClassDef)):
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
            bases = [b.id for b in cls.bases if isinstance(b, ast.Name)]
            classes[(path.name, cls.name)] = (bases, in_init, elsewhere)
    by_name = {cls: key for key in classes for cls in [key[1]]}

    def init_attributes(key) -> set:
        bases, in_init, _ = classes[key]
        out = set(in_init)
        for b in bases:
            if b in by_name:
                out |= init_attributes(by_name[b])
        return out

    found = []
    for key, (_, _, elsewhere) in classes.items():
        late = sorted(a for a in elsewhere if a not in init_attributes(key))
        if late:
            found.append((key, late))
    return found


def test_no_module_of_the_front_end_is_long():
    assert long_modules() == []


def test_every_module_of_the_front_end_says_what_it_does():
    assert modules_without_docstring() == []


def test_no_module_of_the_front_end_uses_another_modules_private_names():
    assert private_names_used_across_modules() == []


def test_every_attribute_of_a_front_end_class_is_first_set_in_an_init():
    assert attributes_first_set_outside_init() == []


def test_the_checks_catch_what_they_are_for(tmp_path):
    # each check, on a small package made to break it
    (tmp_path / "a.py").write_text('"""A."""\n_X = 1\n\n\ndef _f():\n    return _X\n\n\n'
                                   'class Base:\n    def __init__(self):\n        self._seen = 0\n        self.count = 0\n'
                                   + "\n" * MAX_LINES)
    (tmp_path / "b.py").write_text("from .a import _f\nfrom . import a\n\n\n"
                                   "class Sub(a.Base):\n    def run(self):\n        self.late = a._X\n"
                                   "        return self._seen\n\n\n"
                                   "class Sub2(Base):\n    def run(self):\n        self.count = 2\n")
    assert long_modules(tmp_path) == [("a.py", MAX_LINES + 12)]
    assert modules_without_docstring(tmp_path) == ["b.py"]
    assert private_names_used_across_modules(tmp_path) == [("b.py", "_X"), ("b.py", "_f"), ("b.py", "_seen")]
    # Sub's base is named through the module (a.Base), which the check does not follow
    assert attributes_first_set_outside_init(tmp_path) == [(("b.py", "Sub"), ["late"])]
