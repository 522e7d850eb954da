"""The result of planning: the JSON object of OUTPUT.md as dataclasses.

Both planners return a PlanResult; the validator replays one; the output module prints one.
It carries data only. Task ids are canonical so that plans of the two planners compare:
primitive tasks are numbered 1..n in step order, compound tasks n+1.. in pre-order of the
decomposition tree (root tasks in the order they were executed).

Communication actions are primitive tasks; in the tree they are children of the parent of the
action they were inserted for, immediately before it. A QUESTION result holds exactly one task,
the question action, which is also its only root.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Optional, Union

from .model import KNOWN, UNKNOWN, AttrName, StrVal, Value

Number = Union[int, Fraction]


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
