"""Checks of a package's structure (docs/architecture.md, "Modules"), shared by the structure
tests of the front end, the ASP translator, the procedural planner and the validator: modules
of at most MAX_LINES lines, each with a docstring, none using another module's private names,
every attribute of a class first set in an __init__. Each check returns what breaks it."""

import ast
from pathlib import Path

MAX_LINES = 600


def _modules(package: Path) -> list[Path]:
    return sorted(package.glob("*.py"))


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


def long_modules(package: Path) -> list:
    return [(p.name, n) for p in _modules(package) if (n := len(p.read_text().splitlines())) > MAX_LINES]


def modules_without_docstring(package: Path) -> list:
    return [p.name for p in _modules(package) if not ast.get_docstring(ast.parse(p.read_text()))]


def private_names_used_across_modules(package: Path) -> list:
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


def attributes_first_set_outside_init(package: Path, inherited: bool = False) -> list:
    """(module, class) and the attributes its methods first set outside __init__; with
    `inherited`, an attribute set in the __init__ of a base class of the package counts."""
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
        for b in bases if inherited else ():
            if b in by_name:
                out |= init_attributes(by_name[b])
        return out

    found = []
    for key, (_, _, elsewhere) in classes.items():
        late = sorted(a for a in elsewhere if a not in init_attributes(key))
        if late:
            found.append((key, late))
    return found
