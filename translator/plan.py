"""The result of planning: the JSON object of docs/output.md as dataclasses.

Both planners return a PlanResult; the validator replays one; the output module prints one.
It carries data only. Task ids are canonical so that plans of the two planners compare:
primitive tasks are numbered 1..n in step order, compound tasks n+1.. in pre-order of the
decomposition tree (root tasks in the order they were executed).

Communication actions are primitive tasks; in the tree they are children of the parent of the
action they were inserted for, immediately before it. A QUESTION result holds exactly one task,
the question action, which is also its only root.
"""

from __future__ import annotations

import itertools
import json
import re
from dataclasses import dataclass, field
from fractions import Fraction
from json.decoder import scanstring
from json.scanner import NUMBER_RE as _NUMBER
from typing import Any, Optional, Union

from .model import KNOWN, UNKNOWN, AttrName, Pos, StrVal, Value

Number = Union[int, Fraction]


@dataclass(frozen=True)
class Reason:
    """Why a communication action is in the plan (docs/output.md, "reason"; Table 1 of the
    paper): the action whose preconditions read the variable, the variable, myself's value and
    what the other agent believes of it.

    case: "information" (myself knows a value, the agent's is unknown), "contradiction" (the
    agent believes another value) or "question" (myself does not know, the agent does).
    action: the id of the action that reads the variable (the next non-communication action
    of the plan); None for a question (a QUESTION result holds only the question action).
    action_name and action_parameters name it in either case; for a question they name the task
    whose condition reads the variable (an action, or a method whose goal, preconditions or
    binding filter read it), one of those on a branch that ends with this question.
    agent: the other agent (told, or asked). entity, attribute: the variable read.
    robot_value: myself's value (UNKNOWN for a question). belief: the agent's value (UNKNOWN,
    KNOWN for a question, or another value). whole_entity: the agent knows nothing of the
    entity, so the communication is about every attribute (its attribute parameter is NULL).
    """
    case: str
    action: Optional[int]
    action_name: str
    action_parameters: tuple[Value, ...]
    agent: str
    entity: str
    attribute: str
    robot_value: Value
    belief: Value
    whole_entity: bool = False


@dataclass
class Primitive:
    id: int
    name: str
    parameters: tuple[Value, ...]
    agents: tuple[str, ...]
    communication: Optional[str]          # "information" | "contradiction" | "question" | None
    cost: Number
    duration: tuple[Number, Number]       # (lo, hi); scheduled with hi
    step: int                             # 1-based position in the sequential plan
    begin: Number = 0
    end: Number = 0
    reason: Optional[Reason] = None       # for a communication action: why it is there


@dataclass
class Compound:
    id: int
    name: str
    parameters: tuple[Value, ...]
    method: Optional[int]                 # index of the alternative; None: the goal held
    children: list[int] = field(default_factory=list)
    method_name: Optional[str] = None     # HDDL method name, where the domain gives one


@dataclass
class Link:
    source: int
    target: int
    kind: str                             # "causal"
    variables: list[str]                  # "E.a" (myself's state) or "E(X).a" (X's belief)


@dataclass
class Question:
    agent: str
    entity: str
    attribute: Optional[str]


@dataclass
class PlanResult:
    report: str                           # "OK" | "QUESTION" | "NO_PLAN"
    planner: str                          # "asp" | "procedural"
    optimal: bool = True
    objective: list[tuple[int, Number]] = field(default_factory=list)  # highest priority first
    cost: Number = 0
    penalties: dict[str, Number] = field(default_factory=dict)
    primitives: list[Primitive] = field(default_factory=list)          # step order
    compounds: list[Compound] = field(default_factory=list)
    streams: dict[str, list[int]] = field(default_factory=dict)
    links: list[Link] = field(default_factory=list)
    root: list[int] = field(default_factory=list)
    makespan: Number = 0
    question: Optional[Question] = None
    rounds: list[dict[str, Any]] = field(default_factory=list)
    stats: dict[str, Any] = field(default_factory=dict)

    def steps(self) -> list[tuple[str, tuple[Value, ...]]]:
        """The sequential plan as (action name, parameters) pairs."""
        return [(p.name, p.parameters) for p in self.primitives]


@dataclass
class Branch:
    """One answer to a contingent plan's question and what follows it: a plan (OK or NO_PLAN)
    or, where the planner must ask again, the subtree.

    stopped: why a QUESTION result is a leaf rather than a subtree: "max_questions" (the
    tree's depth bound) or "asked_again" (S12: a variable answered above is asked again);
    None otherwise."""
    answer: Value
    result: Union[PlanResult, "Contingent"]
    stopped: Optional[str] = None


@dataclass
class Contingent:
    """A plan for every answer (`--contingent`, docs/output.md): the QUESTION result whose one
    task is the question action, and one branch per answer the asked agent can give.

    prefix: the shared prefix (docs/semantics.md, S26): the (name, parameters) of the first
    actions of every planned leaf below, which can be executed before the question.
    worst, best: the leaves of greatest and least rank (S26), each as (the answers on the way
    to it as (entity, attribute, value) triples, the leaf's result)."""
    question: PlanResult
    branches: list[Branch] = field(default_factory=list)
    prefix: list[tuple[str, tuple[Value, ...]]] = field(default_factory=list)
    worst: Optional[tuple[tuple[tuple[str, str, Value], ...], PlanResult]] = None
    best: Optional[tuple[tuple[tuple[str, str, Value], ...], PlanResult]] = None


# --------------------------------------------------------------------------- JSON

def value_to_json(v: Value) -> Any:
    """Values as HATP prints them: entity names bare, strings quoted, NULL as "NULL"."""
    if v is None:
        return "NULL"
    if v is UNKNOWN or v is KNOWN:
        return str(v)
    if isinstance(v, StrVal):
        return str(v)
    if isinstance(v, AttrName):
        return v.name
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, Fraction)):
        return number_to_json(v)
    if isinstance(v, frozenset):
        return sorted(value_to_json(x) for x in v)
    return v


def number_to_json(x: Number) -> Union[int, float]:
    if isinstance(x, Fraction):
        return int(x) if x.denominator == 1 else float(x)
    return x


def reason_to_json(r: Reason) -> dict[str, Any]:
    """The `reason` object of a communication task (docs/output.md)."""
    return {"case": r.case, "action": r.action, "action_name": r.action_name,
            "action_parameters": [value_to_json(v) for v in r.action_parameters],
            "agent": r.agent, "entity": r.entity, "attribute": r.attribute,
            "robot_value": value_to_json(r.robot_value), "belief": value_to_json(r.belief),
            "whole_entity": r.whole_entity}


def to_json(result: PlanResult) -> dict[str, Any]:
    tasks: list[dict[str, Any]] = []
    for p in result.primitives:
        tasks.append({
            "id": p.id, "primitive": True, "name": p.name,
            "agents": list(p.agents), "parameters": [value_to_json(v) for v in p.parameters],
            "communication": p.communication, "cost": number_to_json(p.cost),
            "begin": number_to_json(p.begin), "end": number_to_json(p.end),
            "duration": [number_to_json(p.duration[0]), number_to_json(p.duration[1])],
            "step": p.step,
        })
        if p.reason is not None:
            tasks[-1]["reason"] = reason_to_json(p.reason)
    for c in result.compounds:
        entry = {"id": c.id, "primitive": False, "name": c.name,
                 "parameters": [value_to_json(v) for v in c.parameters],
                 "method": c.method, "children": list(c.children)}
        if c.method_name is not None:
            entry["method_name"] = c.method_name
        tasks.append(entry)
    return {
        "report": result.report,
        "planner": result.planner,
        "optimal": result.optimal,
        "objective": [[p, number_to_json(v)] for p, v in result.objective],
        "cost": number_to_json(result.cost),
        "penalties": {k: number_to_json(v) for k, v in result.penalties.items()},
        "tasks": tasks,
        "streams": {a: list(ids) for a, ids in result.streams.items()},
        "links": [{"from": l.source, "to": l.target, "kind": l.kind, "variables": list(l.variables)}
                  for l in result.links],
        "root": list(result.root),
        "makespan": number_to_json(result.makespan),
        "question": None if result.question is None else {
            "agent": result.question.agent, "entity": result.question.entity,
            "attribute": result.question.attribute},
        "rounds": list(result.rounds),
        "stats": dict(result.stats),
    }


def dumps(result: PlanResult) -> str:
    return json.dumps(to_json(result), indent=2)


# --------------------------------------------------------------------------- reading a plan file

# How deep a plan file's JSON may nest (docs/language.md, "Limits"): a plan nests five levels
# (plan, tasks, task, parameters, a set's members); json's decoder recurses and would fail
# far deeper with a RecursionError.
MAX_JSON_DEPTH = 64

_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.S)
_NOT_BRACKET = re.compile(r'[^\[\]{}]+')
_DEPTH_STEP = {"[": 1, "{": 1, "]": -1, "}": -1}
_WS = re.compile(r"[ \t\n\r]*")
_LITERAL = re.compile(r"true|false|null|NaN|-?Infinity")


class HugeNumber(str):
    """An integer of a plan file with too many digits to be a plan's number (json would read it
    into an int of any size, or refuse it with a ValueError past 4300 digits)."""


class NonFinite(str):
    """`NaN`, `Infinity` or `-Infinity` in a plan file: JavaScript's words, not JSON numbers."""


def _json_int(text: str) -> Union[int, HugeNumber]:
    return HugeNumber(text) if len(text) > 40 else int(text)


class PlanFile:
    """A plan file read as JSON: `data`, and `pos(where)`, the position of the value at a path
    of keys and indexes (e.g. ("tasks", 3, "begin")), found by reading the text again only when
    an error needs it."""

    def __init__(self, path: str, text: str, data: Any):
        self.path, self.text, self.data = path, text, data
        self._offsets: Optional[dict[tuple, int]] = None

    def pos(self, where: tuple) -> Pos:
        if self._offsets is None:
            try:
                self._offsets = _json_offsets(self.text, MAX_JSON_DEPTH)
            except (ValueError, _TooDeep):      # cannot happen for a text json has read
                self._offsets = {}
        for k in range(len(where), -1, -1):
            if where[:k] in self._offsets:
                return _offset_pos(self.path, self.text, self._offsets[where[:k]])
        return Pos(self.path, 1, 1)


def read_plan_file(path: str) -> PlanFile:
    """Read a plan file (bounded like the scenario files, frontend.read_input_bytes) as JSON;
    HatpError at the position of a syntax error or of the first bracket nested too deeply."""
    from .errors import HatpError
    from .frontend.load import read_input_bytes
    raw = read_input_bytes(path)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        raise HatpError(Pos(path, 1, 1), f"not a UTF-8 text file ({err.reason})") from None
    return parse_plan_text(path, text)


def parse_plan_text(path: str, text: str) -> PlanFile:
    """The JSON of a plan file's text; HatpError (at `path`) as read_plan_file says."""
    from .errors import HatpError
    # the depth first, from the brackets outside strings (fast), and where only if too deep
    brackets = _NOT_BRACKET.sub("", _STRING.sub("", text))
    if brackets and max(itertools.accumulate(map(_DEPTH_STEP.__getitem__, brackets))) > MAX_JSON_DEPTH:
        try:
            _json_offsets(text, MAX_JSON_DEPTH)
        except _TooDeep as deep:
            raise HatpError(_offset_pos(path, text, deep.offset),
                            f"not a JSON plan: arrays and objects nested more than "
                            f"{MAX_JSON_DEPTH} levels deep") from None
        except ValueError:      # a syntax error first: json.loads below says which
            pass
    try:
        data = json.loads(text, parse_int=_json_int, parse_constant=NonFinite)
    except json.JSONDecodeError as err:
        raise HatpError(Pos(path, err.lineno, err.colno), f"not a JSON plan: {err.msg}") from None
    except RecursionError:      # only past MAX_JSON_DEPTH, which is refused above
        raise HatpError(Pos(path, 1, 1), f"not a JSON plan: arrays and objects nested more "
                                         f"than {MAX_JSON_DEPTH} levels deep") from None
    return PlanFile(path, text, data)


class _TooDeep(Exception):
    def __init__(self, offset: int):
        super().__init__(offset)
        self.offset = offset


def _offset_pos(path: str, text: str, offset: int) -> Pos:
    line = text.count("\n", 0, offset) + 1
    return Pos(path, line, offset - (text.rfind("\n", 0, offset) + 1) + 1)


def _json_offsets(text: str, limit: int) -> dict[tuple, int]:
    """The offset of every value of a JSON text, by its path of keys and indexes (the first
    character of the text after a byte-order mark is offset 0). Iterative: _TooDeep at the
    first '[' or '{' nested more than `limit` levels, ValueError at a syntax error."""
    offsets: dict[tuple, int] = {}
    stack: list[list] = []          # [kind '[' or '{', path of the container, next index]
    where: tuple = ()
    i = 0

    def key_at(i: int) -> tuple[str, int]:
        i = _WS.match(text, i).end()
        if not text.startswith('"', i):
            raise ValueError("expected a key")
        key, i = scanstring(text, i + 1)
        i = _WS.match(text, i).end()
        if not text.startswith(":", i):
            raise ValueError("expected ':'")
        return key, i + 1

    while True:
        # one value at `where`
        i = _WS.match(text, i).end()
        offsets[where] = i
        c = text[i:i + 1]
        opened = False
        if c in ("[", "{"):
            if len(stack) >= limit:
                raise _TooDeep(i)
            j = _WS.match(text, i + 1).end()
            if text.startswith("]" if c == "[" else "}", j):
                i = j + 1
            elif c == "[":
                stack.append(["[", where, 0])
                where, i, opened = where + (0,), j, True
            else:
                key, i = key_at(j)
                stack.append(["{", where, 0])
                where, opened = where + (key,), True
        elif c == '"':
            i = scanstring(text, i + 1)[1]
        else:
            m = _NUMBER.match(text, i) or _LITERAL.match(text, i)
            if m is None:
                raise ValueError("expected a value")
            i = m.end()
        if opened:
            continue
        # after a value: a comma, or the end of the containers it closes
        while True:
            if not stack:
                return offsets
            i = _WS.match(text, i).end()
            top = stack[-1]
            c = text[i:i + 1]
            if c == ",":
                if top[0] == "[":
                    top[2] += 1
                    where, i = top[1] + (top[2],), i + 1
                else:
                    key, i = key_at(i + 1)
                    where = top[1] + (key,)
                break
            if c == ("]" if top[0] == "[" else "}"):
                stack.pop()
                i += 1
                continue
            raise ValueError("expected ',' or a closing bracket")
