"""The front end's modules (translator/frontend/, docs/architecture.md): each of one job, said
in its docstring, none long, none using another module's private names, every attribute of a
class first set in an __init__ (its own or a base class's in the package)."""

from pathlib import Path

from package_structure import (MAX_LINES, attributes_first_set_outside_init, long_modules,
                               modules_without_docstring, private_names_used_across_modules)

PACKAGE = Path(__file__).resolve().parents[2] / "translator" / "frontend"


def test_no_module_of_the_front_end_is_long():
    assert long_modules(PACKAGE) == []


def test_every_module_of_the_front_end_says_what_it_does():
    assert modules_without_docstring(PACKAGE) == []


def test_no_module_of_the_front_end_uses_another_modules_private_names():
    assert private_names_used_across_modules(PACKAGE) == []


def test_every_attribute_of_a_front_end_class_is_first_set_in_an_init():
    assert attributes_first_set_outside_init(PACKAGE, inherited=True) == []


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
    assert attributes_first_set_outside_init(tmp_path, inherited=True) == [(("b.py", "Sub"), ["late"])]
    # without inheritance, Sub2's count (set in Base's __init__) is its own method's first
    assert attributes_first_set_outside_init(tmp_path) == [(("b.py", "Sub"), ["late"]),
                                                           (("b.py", "Sub2"), ["count"])]
