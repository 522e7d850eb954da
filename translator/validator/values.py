"""The values of a replay (docs/semantics.md S4, S5): the undefined value BOT, structural
equality, and values shown as the messages write them.

`same` is S5's equality: a bool is not a number, a string is not an entity name, sets are
equal member by member. `num_eq` compares the numbers a plan reports with those recomputed
(exact for ints and fractions, within 1e-9 for a float). Nothing here reads a state."""

from __future__ import annotations

from fractions import Fraction
from typing import Any, Iterable


class _Bot:
    """The undefined value of S4 (written ⊥)."""

    def __repr__(self) -> str:
        return "⊥"


BOT = _Bot()


def is_number(v: Any) -> bool:
    return isinstance(v, (int, Fraction)) and not isinstance(v, bool)


def same(a: Any, b: Any) -> bool:
    """Structural equality (S5): bool is not a number, a string is not an entity name."""
    if isinstance(a, bool) or isinstance(b, bool):
        return isinstance(a, bool) and isinstance(b, bool) and a == b
    if isinstance(a, frozenset) and isinstance(b, frozenset):
        return len(a) == len(b) and all(any(same(x, y) for y in b) for x in a)
    if type(a) is not type(b) and not (is_number(a) and is_number(b)):
        return False
    return a == b


def num_eq(a: Any, b: Any) -> bool:
    try:
        if isinstance(a, float) or isinstance(b, float):
            return abs(float(a) - float(b)) < 1e-9
        return Fraction(a) == Fraction(b)
    except (TypeError, ValueError):
        return False


def show_value(v: Any) -> str:
    if v is None:
        return "NULL"
    if isinstance(v, frozenset):
        return "{" + ", ".join(sorted(show_value(x) for x in v)) + "}"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, Fraction):
        return str(float(v)) if v.denominator != 1 else str(v.numerator)
    return str(v)


def show_call(name: str, params: Iterable[Any]) -> str:
    return f"{name}(" + ", ".join(show_value(p) for p in params) + ")"


def show_var(var: tuple) -> str:
    e, a, x = var
    return f"{e}.{a}" if x is None else f"{e}({x}).{a}"
