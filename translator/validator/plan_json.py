"""A plan's JSON (docs/output.md) read back into a PlanResult, field by field, with the
position of every wrong value.

`result_from_json` resolves parameters to model values (entity names, AttrName for Attribute
parameters, None for "NULL", StrVal for strings). Every value of the wrong type, a number out
of range (above MAX_PLAN_NUMBER in magnitude, or not finite) and text that is not Unicode is a
HatpError at the value's position in the file, never another exception. Whether the plan is
right is validate.py's to say."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any, Callable, Optional, Union

from ..errors import HatpError
from ..model import ATTRIBUTE, KNOWN, UNKNOWN, AttrName, Domain, Pos, StrVal, Value
from ..plan import Compound, HugeNumber, Link, NonFinite, PlanResult, Primitive, Question, Reason


# The largest number a plan file may hold, in magnitude (docs/language.md, "Limits"): far above
# any cost, duration or time a planner writes, and small enough that a float's rounding error
# stays below one unit where a number is compared.
_MAX_PLAN_DIGITS = 15
MAX_PLAN_NUMBER = 10 ** _MAX_PLAN_DIGITS


def _number(x: Any) -> Any:
    if isinstance(x, bool):
        return x
    if isinstance(x, float):
        f = Fraction(str(x))
        return int(f) if f.denominator == 1 else f
    return x


def _kind(v: Any) -> str:
    """What a JSON value is, in the words of an error message."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (HugeNumber, NonFinite)):
        return str(v)[:20] + ("..." if len(v) > 20 else "")
    if isinstance(v, (int, float)):
        return "a number"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list):
        return "an array"
    return "an object"


def _show_where(where: tuple) -> str:
    text = ""
    for k in where:
        text += f"[{k}]" if isinstance(k, int) else (f".{k}" if text else k)
    return text or "the plan"


class _PlanReader:
    """The JSON of a plan checked field by field against docs/output.md's format: every value of the
    wrong type, a number out of range or text that is not Unicode is a HatpError at the value
    (`locate(path)` gives its position in the file)."""

    def __init__(self, domain: Domain, locate: Optional[Callable[[tuple], Pos]]):
        self.domain = domain
        self.locate = locate or (lambda where: Pos("<plan>", 1, 1))

    def fail(self, where: tuple, message: str) -> HatpError:
        return HatpError(self.locate(where), f"{_show_where(where)}: {message}")

    def expect(self, v: Any, where: tuple, wanted: str) -> HatpError:
        return self.fail(where, f"expected {wanted}, got {_kind(v)}")

    def obj(self, v: Any, where: tuple) -> dict:
        if not isinstance(v, dict):
            raise self.expect(v, where, "an object")
        return v

    def array(self, v: Any, where: tuple) -> list:
        if not isinstance(v, list):
            raise self.expect(v, where, "an array")
        return v

    def field(self, o: dict, key: str, where: tuple, read: Callable, default: Any = None,
              required: bool = False) -> Any:
        if key not in o:
            if required:
                raise self.fail(where, f"missing field '{key}'")
            return default
        return read(o[key], where + (key,))

    def string(self, v: Any, where: tuple) -> str:
        if not isinstance(v, str) or isinstance(v, (HugeNumber, NonFinite)):
            raise self.expect(v, where, "a string")
        try:
            v.encode("utf-8")
        except UnicodeEncodeError:
            raise self.fail(where, "not valid Unicode text (a lone surrogate escape)") from None
        return v

    def opt_string(self, v: Any, where: tuple) -> Optional[str]:
        return None if v is None else self.string(v, where)

    def boolean(self, v: Any, where: tuple) -> bool:
        if not isinstance(v, bool):
            raise self.expect(v, where, "true or false")
        return v

    def number(self, v: Any, where: tuple) -> Any:
        if isinstance(v, NonFinite):
            raise self.fail(where, f"{v} is not a number of JSON: expected a finite number")
        if isinstance(v, HugeNumber) or (isinstance(v, float) and not math.isfinite(v)) or \
                (isinstance(v, (int, float)) and not isinstance(v, bool) and abs(v) > MAX_PLAN_NUMBER):
            shown = f"the number {_kind(v)}" if isinstance(v, HugeNumber) else \
                "the number (too large for a float)" if isinstance(v, float) and math.isinf(v) else f"the number {v:.6g}"
            raise self.fail(where, f"{shown} is out of range: a plan's numbers are at most "
                                   f"10^{_MAX_PLAN_DIGITS} in magnitude")
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.expect(v, where, "a number")
        return _number(v)

    def integer(self, v: Any, where: tuple) -> int:
        if isinstance(v, bool) or not isinstance(v, (int, float, HugeNumber, NonFinite)):
            raise self.expect(v, where, "an integer")
        n = self.number(v, where)
        if not isinstance(n, int) or isinstance(v, float):
            raise self.expect(v, where, "an integer")
        return n

    def opt_integer(self, v: Any, where: tuple) -> Optional[int]:
        return None if v is None else self.integer(v, where)

    def list_of(self, read: Callable) -> Callable:
        return lambda v, where: [read(x, where + (k,)) for k, x in enumerate(self.array(v, where))]

    def map_of(self, read: Callable) -> Callable:
        return lambda v, where: {self.string(k, where): read(x, where + (k,))
                                 for k, x in self.obj(v, where).items()}

    def parameter(self, v: Any, where: tuple, type_name: Optional[str], inner: bool = False) -> Value:
        if isinstance(v, list) and not inner:   # a set: its members, themselves no sets
            return frozenset(self.parameter(x, where + (k,), None, True) for k, x in enumerate(v))
        if isinstance(v, bool):
            return v
        if isinstance(v, (int, float, HugeNumber, NonFinite)):
            return self.number(v, where)
        if not isinstance(v, str):
            raise self.expect(v, where, "a string, a number, true or false" +
                              ("" if inner else ", or an array of them (a set)"))
        return _param(self.domain, self.string(v, where), type_name)

    def parameters(self, t: dict, where: tuple, types: list) -> tuple:
        values = self.field(t, "parameters", where, self.array, [])
        return tuple(self.parameter(v, where + ("parameters", k), types[k] if k < len(types) else None)
                     for k, v in enumerate(values))

    def task(self, t: Any, where: tuple) -> Union[Primitive, Compound]:
        t = self.obj(t, where)
        tid = self.field(t, "id", where, self.integer, required=True)
        name = self.field(t, "name", where, self.string, required=True)
        if self.field(t, "primitive", where, self.boolean, False):
            a = self.domain.action(name)
            params = self.parameters(t, where, [p.type for p in a.params] if a else [])
            dur = self.field(t, "duration", where, self.list_of(self.number), [1, 1])
            if len(dur) != 2:
                raise self.fail(where + ("duration",), f"expected two numbers [low, high], got {len(dur)}")
            return Primitive(id=tid, name=name, parameters=params,
                             agents=tuple(self.field(t, "agents", where, self.list_of(self.string), [])),
                             communication=self.field(t, "communication", where, self.opt_string),
                             cost=self.field(t, "cost", where, self.number, 0),
                             duration=(dur[0], dur[1]), step=self.field(t, "step", where, self.integer, 0),
                             begin=self.field(t, "begin", where, self.number, 0),
                             end=self.field(t, "end", where, self.number, 0),
                             reason=self.field(t, "reason", where, self.reason))
        meth = self.domain.method(name)
        params = self.parameters(t, where, [p.type for p in meth.params] if meth else [])
        return Compound(id=tid, name=name, parameters=params,
                        method=self.field(t, "method", where, self.opt_integer),
                        children=self.field(t, "children", where, self.list_of(self.integer), []),
                        method_name=self.field(t, "method_name", where, self.opt_string))

    _CASES = ("information", "contradiction", "question")

    def reason(self, v: Any, where: tuple) -> Optional[Reason]:
        """A communication task's `reason` (docs/output.md): every field present and of its
        type; the action and variable named must be the domain's, the values of the
        variable's type (checking them against the plan is validate()'s)."""
        if v is None:
            return None
        o = self.obj(v, where)
        req = dict(where=where, required=True)
        case = self.field(o, "case", read=self.string, **req)
        if case not in self._CASES:
            raise self.fail(where + ("case",), f"expected one of {', '.join(self._CASES)}, got {case!r}")
        action = self.field(o, "action", where, self.opt_integer, required=True)
        name = self.field(o, "action_name", read=self.string, **req)
        task = self.domain.action(name) or self.domain.method(name)
        if task is None:
            raise self.fail(where + ("action_name",), f"no task '{name}' in the domain")
        values = self.field(o, "action_parameters", read=self.array, **req)
        types = [p.type for p in task.params]
        if len(values) != len(types):
            raise self.fail(where + ("action_parameters",),
                            f"{name} takes {len(types)} parameter(s), got {len(values)}")
        params = tuple(self.parameter(x, where + ("action_parameters", k), types[k])
                       for k, x in enumerate(values))
        agent = self.field(o, "agent", read=self.string, **req)
        if agent not in self.domain.agents:
            raise self.fail(where + ("agent",), f"'{agent}' is not an agent of the domain")
        entity = self.field(o, "entity", read=self.string, **req)
        ent = self.domain.object(entity)
        if ent is None:
            raise self.fail(where + ("entity",), f"'{entity}' is not an entity of the domain")
        attribute = self.field(o, "attribute", read=self.string, **req)
        if not any(a.name == attribute for a in self.domain.attributes_of(ent.type)):
            raise self.fail(where + ("attribute",), f"'{attribute}' is not an attribute of {entity}")
        robot = self.parameter(self.field(o, "robot_value", where, lambda x, w: x, required=True),
                               where + ("robot_value",), None)
        belief = self.parameter(self.field(o, "belief", where, lambda x, w: x, required=True),
                                where + ("belief",), None)
        whole = self.field(o, "whole_entity", where, self.boolean, False)
        return Reason(case, action, name, params, agent, entity, attribute, robot, belief, whole)

    def objective_level(self, v: Any, where: tuple) -> tuple:
        pair = self.array(v, where)
        if len(pair) != 2:
            raise self.fail(where, f"expected [priority, value], got {len(pair)} element(s)")
        return self.integer(pair[0], where + (0,)), self.number(pair[1], where + (1,))

    def link(self, v: Any, where: tuple) -> Link:
        o = self.obj(v, where)
        return Link(self.field(o, "from", where, self.integer, required=True),
                    self.field(o, "to", where, self.integer, required=True),
                    self.field(o, "kind", where, self.string, "causal"),
                    self.field(o, "variables", where, self.list_of(self.string), []))

    def question(self, v: Any, where: tuple) -> Optional[Question]:
        if v is None:
            return None
        o = self.obj(v, where)
        return Question(self.field(o, "agent", where, self.string, required=True),
                        self.field(o, "entity", where, self.string, required=True),
                        self.field(o, "attribute", where, self.opt_string))

    def result(self, obj: Any) -> PlanResult:
        top = ()
        obj = self.obj(obj, top)
        prims, comps = [], []
        for task in self.field(obj, "tasks", top, self.list_of(self.task), []):
            (prims if isinstance(task, Primitive) else comps).append(task)
        prims.sort(key=lambda p: p.step)
        return PlanResult(
            report=self.field(obj, "report", top, self.string, "NO_PLAN"),
            planner=self.field(obj, "planner", top, self.string, ""),
            optimal=self.field(obj, "optimal", top, self.boolean, True),
            objective=self.field(obj, "objective", top, self.list_of(self.objective_level), []),
            cost=self.field(obj, "cost", top, self.number, 0),
            penalties=self.field(obj, "penalties", top, self.map_of(self.number), {}),
            primitives=prims, compounds=comps,
            streams=self.field(obj, "streams", top, self.map_of(self.list_of(self.integer)), {}),
            links=self.field(obj, "links", top, self.list_of(self.link), []),
            root=self.field(obj, "root", top, self.list_of(self.integer), []),
            makespan=self.field(obj, "makespan", top, self.number, 0),
            question=self.field(obj, "question", top, self.question),
            rounds=self.field(obj, "rounds", top, self.array, []),
            stats=self.field(obj, "stats", top, self.obj, {}))


def _param(domain: Domain, v: Any, type_name: Optional[str]) -> Value:
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, float)):
        return _number(v)
    if isinstance(v, list):
        return frozenset(_param(domain, x, None) for x in v)
    if not isinstance(v, str):
        return v
    if v == "NULL":
        return None
    if type_name == ATTRIBUTE:
        return AttrName(v)
    if len(v) >= 2 and v[0] == '"' and v[-1] == '"':
        return StrVal(v[1:-1])
    if v == "unknown":
        return UNKNOWN
    if v == "known":
        return KNOWN
    if type_name is None and domain.object(v) is None and any(at.name == v for at in domain.attributes):
        return AttrName(v)
    return v


def result_from_json(domain: Domain, obj: Any,
                     locate: Optional[Callable[[tuple], Pos]] = None) -> PlanResult:
    """Read docs/output.md's JSON back into a PlanResult, parameters resolved to model values
    (entity names, AttrName for Attribute parameters, None for "NULL", StrVal for strings).
    Every value of the wrong shape is a HatpError at `locate(path)` (plan.PlanFile.pos; without
    it, at <plan>:1:1), never another exception."""
    return _PlanReader(domain, locate).result(obj)
