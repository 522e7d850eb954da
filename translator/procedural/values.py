"""The values of the procedural planner's states (docs/semantics.md S4, S5, S23): the undefined
value ⊥, structural equality, and exact numbers reported as int when integral. `same` is S5's
structural equality: a bool is not a number, a string is not an entity name."""

from __future__ import annotations

from fractions import Fraction
from typing import Union

Number = Union[int, Fraction]


class _Bottom:
    """The undefined value ⊥ of S4 (a chain through NULL or a non-entity)."""
    __slots__ = ()

    def __repr__(self) -> str:
        return "⊥"


BOTTOM = _Bottom()


def is_number(v: object) -> bool:
    """S5: int and Fraction are numbers; bool is not (exact types: the values of the model)."""
    t = type(v)
    return t is int or t is Fraction


def same(a: object, b: object) -> bool:
    """S5 structural equality: bool is not a number, a string is not an entity name."""
    ta, tb = type(a), type(b)
    if ta is tb:
        if ta is frozenset:
            return len(a) == len(b) and all(any(same(x, y) for y in b) for x in a)
        return a == b
    return is_number(a) and is_number(b) and a == b          # 1 == Fraction(1)


def num(x: Number) -> Number:
    """Exact numbers, reported as int when integral (S23)."""
    if isinstance(x, Fraction) and x.denominator == 1:
        return int(x)
    return x

