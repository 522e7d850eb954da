"""Cost, duration and order-function values (docs/language.md section 6, docs/semantics.md S24).

HATP reads cost functions from a Python file; this module loads that file and evaluates the
expressions of `cost { }`, `duration { }` and SELECTORDERED order functions for ground
arguments. The expressions may read only parameters, literals and static attributes, so the
value of a ground action depends on its arguments alone and both planners can ask for it.
"""

from __future__ import annotations

import importlib.util
import math
import os
from fractions import Fraction
from types import ModuleType
from typing import Mapping, Optional, Union

from .errors import HatpError
from .model import (AttrName, AttrRef, BinOp, Call, Domain, Lit, Myself, ObjRef, Pos, StrVal,
                    Term, Value, Var, Action)

Number = Union[int, Fraction]


def load_costs_module(path: str) -> ModuleType:
    """Import the `--costs FILE.py` module; a file that does not load is a positioned error."""
    spec = importlib.util.spec_from_file_location("hatp_costs", path)
    if spec is None or spec.loader is None:
        raise HatpError(Pos(path, 1, 1), "cannot load the costs module")
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except FileNotFoundError:
        raise HatpError(Pos(path, 1, 1), "costs module not found")
    except (Exception, SystemExit, KeyboardInterrupt) as exc:  # the module is arbitrary code
        raise HatpError(_raised_at(path, exc), f"the costs module failed to load: "
                                               f"{_what_failed(exc)}")
    return module


def _what_failed(exc: BaseException) -> str:
    """What a costs module's exception says. SystemExit and KeyboardInterrupt are caught too:
    raised by the module (sys.exit(7) while loading or inside a cost function), they would
    otherwise end the planner with the module's exit code and no message. A real Ctrl-C never
    arrives as one: cli.py's run_and_exit takes SIGINT away from the main thread."""
    if isinstance(exc, SystemExit):
        return f"it called sys.exit({exc.code!r})"
    if isinstance(exc, KeyboardInterrupt):
        return "it raised KeyboardInterrupt"
    return str(exc) or type(exc).__name__


def _raised_at(path: str, exc: BaseException) -> Pos:
    """The line of the costs file where `exc` was raised (its innermost frame in that file),
    or the file's first line."""
    line = 1
    target = os.path.realpath(path)
    tb = exc.__traceback__
    while tb is not None:
        if os.path.realpath(tb.tb_frame.f_code.co_filename) == target:
            line = tb.tb_lineno
        tb = tb.tb_next
    return Pos(path, line, 1)


# The largest magnitude of any number a cost, duration or order expression evaluates to
# (its operands included), on every planner: clingo's integers are 32-bit signed, and a value
# the ASP planner could not even hold unscaled is refused everywhere, so that the planners
# accept the same values (docs/language.md, "Numbers and their range"). The ASP planner's
# further limits, after its scaling and over a plan's sum, are checked in translator/asp/translate/costs.py.
MAX_NUMBER = 2 ** 31 - 1


def show_number(x: Number) -> str:
    """A number for a message: in full up to 30 characters, else its size in digits."""
    text = str(x)
    if len(text) <= 30:
        return text
    digits = len(str(abs(math.floor(x))))
    return f"a {'negative ' if x < 0 else ''}number of {digits} digits"


def number_phrase(x: Number) -> str:
    """`the number 7`, or `a number of 401 digits` for one too long to print."""
    text = show_number(x)
    return text if text.startswith("a ") else f"the number {text}"


def to_number(x: object, pos: Pos, what: str) -> Number:
    """Numbers as exact values rounded to 3 decimals (docs/language.md section 6), at most
    MAX_NUMBER in magnitude. A float is converted exactly before it is rounded, so that no
    float arithmetic can overflow; inf and nan are errors."""
    if isinstance(x, bool) or not isinstance(x, (int, float, Fraction)):
        raise HatpError(pos, f"{what} must be a number, got {_short_repr(x)}")
    if isinstance(x, float):
        if not math.isfinite(x):
            raise HatpError(pos, f"{what} must be finite, got {x!r}")
        x = Fraction(x)
    if isinstance(x, Fraction):
        # cheap refusal first: a huge Fraction is not rounded digit by digit
        if abs(x.numerator) > (MAX_NUMBER + 1) * x.denominator:
            raise _out_of_range(pos, what, x)
        x = Fraction(round(x * 1000), 1000)
        if x.denominator == 1:
            x = int(x)
    if abs(x) > MAX_NUMBER:
        raise _out_of_range(pos, what, x)
    return x


def _out_of_range(pos: Pos, what: str, x: Number) -> HatpError:
    return HatpError(pos, f"{what} is {show_number(x)}, outside the supported range "
                          f"-{MAX_NUMBER} to {MAX_NUMBER} (docs/language.md, \"Numbers and their "
                          f"range\")")


def _short_repr(x: object) -> str:
    try:
        text = repr(x)
    except Exception:            # an arbitrary object of the user's module
        text = f"a {type(x).__name__}"
    return text if len(text) <= 60 else text[:57] + "..."


def ground_name(name: str, args: tuple) -> str:
    """`Name(a, b)` for messages about one ground action."""
    return f"{name}({', '.join(str(a) for a in args)})"


class CostEvaluator:
    """Evaluates cost/duration/order expressions of a domain for ground arguments."""

    def __init__(self, domain: Domain, module: Optional[ModuleType] = None):
        self.domain = domain
        if module is None and domain.costs_module:
            module = load_costs_module(domain.costs_module)
        self.module = module
        self._static = _static_values(domain)
        self._cache: dict[tuple, object] = {}

    def value(self, term: Term, env: Mapping[str, Value]) -> object:
        """The Python value of an expression; entity names as str, strings as str too."""
        if isinstance(term, Lit):
            v = term.value
            return v.text if isinstance(v, StrVal) else v
        if isinstance(term, ObjRef):
            return term.name
        if isinstance(term, Myself):
            return self.domain.myself
        if isinstance(term, Var):
            v = env[term.name]
            if isinstance(v, StrVal):
                return v.text
            if isinstance(v, AttrName):
                return v.name
            return v
        if isinstance(term, AttrRef):
            base = self.value(term.base, env)
            attr = term.attr if isinstance(term.attr, str) else str(self.value(term.attr, env))
            v = self._static.get((base, attr))
            return v.text if isinstance(v, StrVal) else v
        if isinstance(term, BinOp):
            a = self.value(term.left, env)
            b = self.value(term.right, env)
            a = to_number(a, _pos_of(term.left, term.pos), _operand(term.left))
            b = to_number(b, _pos_of(term.right, term.pos), _operand(term.right))
            if term.op == "+":
                return a + b
            if term.op == "-":
                return a - b
            if term.op == "*":
                return a * b
            if b == 0:
                raise HatpError(term.pos, "division by zero in a cost expression")
            return Fraction(a) / Fraction(b)
        if isinstance(term, Call):
            args = tuple(self.value(a, env) for a in term.args)
            key = (term.name, args)
            if key not in self._cache:
                fn = getattr(self.module, term.name, None) if self.module else None
                if not callable(fn):
                    raise HatpError(term.pos, f"cost function '{term.name}' is not defined"
                                    + ("" if self.module else " (no --costs module given)"))
                try:
                    self._cache[key] = fn(*args)
                except (SystemExit, KeyboardInterrupt) as exc:
                    # the module's error, at the line of the costs file that raised it
                    path = self.domain.costs_module or getattr(self.module, "__file__", "")
                    raise HatpError(_raised_at(path, exc),
                                    f"cost function '{term.name}' failed: {_what_failed(exc)} "
                                    f"(called at {term.pos})")
                except Exception as exc:
                    raise HatpError(term.pos, f"cost function '{term.name}' failed: {exc}")
            return self._cache[key]
        raise HatpError(getattr(term, "pos", Pos("<none>", 0, 0)),
                        f"this expression cannot be used as a cost: {term!r}")

    def cost(self, action: Action, args: tuple[Value, ...]) -> Number:
        env = {p.name: a for p, a in zip(action.params, args)}
        what = f"the cost of {ground_name(action.name, args)}"
        c = to_number(self.value(action.cost, env), action.cost.pos, what)
        if c < 0:
            raise HatpError(action.cost.pos, f"{what} is negative ({c})")
        return c

    def duration(self, action: Action, args: tuple[Value, ...]) -> tuple[Number, Number]:
        """(lo, hi); a single number d is (d, d); a function may return a (lo, hi) pair."""
        env = {p.name: a for p, a in zip(action.params, args)}
        d = action.duration
        what = f"the duration of {ground_name(action.name, args)}"
        if isinstance(d, tuple):
            lo = to_number(self.value(d[0], env), d[0].pos, what)
            hi = to_number(self.value(d[1], env), d[1].pos, what)
        else:
            v = self.value(d, env)
            if isinstance(v, (tuple, list)) and len(v) == 2:
                lo = to_number(v[0], d.pos, what)
                hi = to_number(v[1], d.pos, what)
            else:
                lo = hi = to_number(v, d.pos, what)
        if lo < 0 or hi < lo:
            raise HatpError(getattr(d, "pos", action.pos) if not isinstance(d, tuple) else d[0].pos,
                            f"{what} must be 0 <= lo <= hi, got ({lo}, {hi})")
        return lo, hi

    def order_key(self, call: Call, env: Mapping[str, Value]) -> Number:
        args = tuple(self.value(a, env) for a in call.args)
        return to_number(self.value(call, env), call.pos,
                         f"the value of order function {ground_name(call.name, args)}")


def _pos_of(term: Term, fallback: Pos) -> Pos:
    pos = getattr(term, "pos", None)
    return pos if isinstance(pos, Pos) and pos.line > 0 else fallback


def _operand(term: Term) -> str:
    """What an operand is, for a message: a function's value names the function."""
    return f"the value of cost function {term.name}" if isinstance(term, Call) else "an operand"


def _static_values(domain: Domain) -> dict[tuple[object, str], Value]:
    """Myself's initial values of atom attributes (what static attributes hold)."""
    out: dict[tuple[object, str], Value] = {}
    for iv in domain.initial:
        if iv.attr is not None and iv.op == "=" and iv.agent in (None, domain.myself):
            out[(iv.entity, iv.attr)] = iv.value
    return out
