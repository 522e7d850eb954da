"""The reason of each communication action, read from the answer set (docs/output.md, "reason").

The encodings show, per tick k of a communication action or a question:
  reason(k, Case, P, var(E,A))  the Table 1 case (information, contradiction, question), the
                                agent told or asked, and the variable (beliefs.lp, questions.lp);
  reasonval(k, mine|theirs, X)  myself's value of the variable and, for a contradiction, P's
                                (a set's status is `elems`, its members in reasonmem/3);
  front(k, G)                   the task at the front of the list: the action whose
                                preconditions read the variable (for a question, the task
                                whose condition reads it).
`attach` turns them into plan.Reason values on the result's primitives.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any, Iterable

import clingo

from ..model import KNOWN, UNKNOWN, AttrName, StrVal
from ..plan import PlanResult, Reason
from .translate import Facts


def read(symbols: Iterable[clingo.Symbol]) -> dict[str, dict]:
    """The reason atoms of a model, by tick: {"reason": {k: (case, P, E, A)},
    "val": {(k, who): X}, "mem": {(k, who): [X...]}, "front": {k: task symbol}}."""
    out: dict[str, dict] = {"reason": {}, "val": {}, "mem": {}, "front": {}}
    for s in symbols:
        n, a = s.name, s.arguments
        if n == "reason":
            v = a[3].arguments
            out["reason"][a[0].number] = (a[1].name, a[2].string, v[0].string, v[1].string)
        elif n == "reasonval":
            out["val"][(a[0].number, a[1].name)] = a[2]
        elif n == "reasonmem":
            out["mem"].setdefault((a[0].number, a[1].name), []).append(a[2])
        elif n == "front":
            out["front"][a[0].number] = str(a[1])
    return out


def sym_value(s: clingo.Symbol, ns: int) -> Any:
    """The model value of a value term of the facts (translate/values.py writes them)."""
    if s.type == clingo.SymbolType.String:
        return s.string
    if s.type == clingo.SymbolType.Number:
        return s.number
    if s.name == "null":
        return None
    if s.name == "unknown":
        return UNKNOWN
    if s.name == "known":
        return KNOWN
    if s.name == "true":
        return True
    if s.name == "false":
        return False
    if s.name == "num":
        v = Fraction(s.arguments[0].number, ns)
        return int(v) if v.denominator == 1 else v
    if s.name == "s":
        return StrVal(s.arguments[0].string)
    if s.name == "attr":
        return AttrName(s.arguments[0].string)
    return str(s)


def _value(atoms: dict, k: int, who: str, ns: int) -> Any:
    x = atoms["val"].get((k, who))
    if x is None:
        return UNKNOWN
    if x.type == clingo.SymbolType.Function and x.name == "elems" and not x.arguments:
        return frozenset(sym_value(m, ns) for m in atoms["mem"].get((k, who), ()))
    return sym_value(x, ns)


def attach(facts: Facts, symbols: Iterable[clingo.Symbol], result: PlanResult,
           tick_of: dict[int, int]) -> None:
    """Set `reason` on every communication primitive of `result` (tick_of: primitive id -> the
    tick of its event). The action a communication is inserted for is the next
    non-communication action of the plan, the front of the list at the communication's tick;
    a QUESTION result holds no such action (action None)."""
    atoms = read(symbols)
    prims = result.primitives
    for i, p in enumerate(prims):
        if not p.communication or p.id not in tick_of:
            continue
        k = tick_of[p.id]
        got = atoms["reason"].get(k)
        front = atoms["front"].get(k)
        if got is None or front is None:
            continue                        # a communication action given as a task
        case, agent, entity, attr = got
        gt = facts.tasks[front]
        action = None
        if result.report == "OK":
            action = next((q.id for q in prims[i + 1:] if not q.communication), None)
        if case == "question":
            robot, belief = UNKNOWN, KNOWN
        else:
            robot = _value(atoms, k, "mine", facts.ns)
            belief = UNKNOWN if case == "information" else _value(atoms, k, "theirs", facts.ns)
        whole = case == "information" and len(p.parameters) >= 4 and p.parameters[3] is None
        p.reason = Reason(case=case, action=action, action_name=gt.name,
                          action_parameters=tuple(gt.args), agent=agent, entity=entity,
                          attribute=attr, robot_value=robot, belief=belief, whole_entity=whole)
