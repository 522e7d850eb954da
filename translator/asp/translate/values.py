"""How a model value is written in the facts: clingo strings for names, num(N) for numbers
scaled by the number scale (S23), and the fixed constants of the vocabulary. Used by every
stage that writes facts; it keeps no state but the number scale."""

from __future__ import annotations

import functools
from fractions import Fraction

from ...errors import HatpError
from ...model import KNOWN, NOPOS, UNKNOWN, AttrName, StrVal

NOMYSELF = "$world"      # the one shared state when no agent is myself (S3)


def q(s: str) -> str:
    """A clingo string literal."""
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


# the literal of a name, memoised: a binding tree spells the same object names ever again
name_literal = functools.lru_cache(maxsize=None)(q)


def decimals(x) -> int:
    """The decimals of a number, at most 6 (the number scale's and the durations' unit)."""
    x = Fraction(x)
    d = 0
    while (x * 10 ** d).denominator != 1 and d < 6:
        d += 1
    return d


def num_text(v) -> str:
    """An exact decimal for a range error's message; the printer is imported only then, so
    that planning never loads it (tests/cli/test_startup.py)."""
    from ...frontend.printer import number
    return number(v)


def var(e: str, a: str) -> str:
    """The term of state variable E.a."""
    return f"var({q(e)},{q(a)})"


class Values:
    """The value encoder for one number scale `ns`."""

    def __init__(self, ns: int):
        self.ns = ns

    def val(self, v) -> str:
        """The term of a model value; a number must be an integer once scaled."""
        if type(v) is str:              # an object name, by far the most frequent
            return name_literal(v)
        if v is None:
            return "null"
        if v == UNKNOWN:
            return "unknown"
        if v == KNOWN:
            return "known"
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, Fraction)):
            n = Fraction(v) * self.ns
            if n.denominator != 1:
                raise HatpError(NOPOS, f"number {v} has more decimals than the domain allows")
            return f"num({int(n)})"
        if isinstance(v, StrVal):
            return f"s({q(v.text)})"
        if isinstance(v, AttrName):
            return f"attr({q(v.name)})"
        if isinstance(v, str):
            return q(v)
        raise HatpError(NOPOS, f"value {v!r} cannot be used here")
