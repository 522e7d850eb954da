"""The search's best plan or question as a PlanResult (translator/plan.py): canonical ids
(primitives by step, compounds numbered after them in pre-order, root tasks in execution
order), the streams of every agent of the domain in declaration order (empty when it does
nothing), the causal links by target, and each communication action's reason. `Best` and
`BestQuestion` are what the search keeps of its best branch so far."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Optional

from ..model import KNOWN, UNKNOWN, Action
from ..plan import Compound, Link, PlanResult, Primitive, Question, Reason
from .evaluation import Asked
from .scorer import Prefix, Step
from .values import Number, num

if TYPE_CHECKING:
    from .planner import Planner


@dataclass
class Best:
    objective: tuple
    penalties: dict
    prefix: Prefix


@dataclass
class BestQuestion:
    cost: Number
    action: Action
    args: tuple
    asked: Asked
    task: tuple = ()            # (name, args) of the task whose condition reads the variable


def _primitive(step: Step, pid: int, index: int, times) -> Primitive:
    begin, end = times
    return Primitive(id=pid, name=step.action.name, parameters=step.args, agents=step.agents,
                     communication=step.comm, cost=num(step.cost),
                     duration=(num(step.duration[0]), num(step.duration[1])), step=index + 1,
                     begin=num(begin), end=num(end), reason=step.reason)


def _reason_actions(primitives: list[Primitive]) -> None:
    """Each reason names the action it was inserted for: the next non-communication action."""
    for i, p in enumerate(primitives):
        if p.reason is not None:
            nxt = next((q.id for q in primitives[i + 1:] if not q.communication), None)
            p.reason = dataclasses.replace(p.reason, action=nxt)


def build_plan(planner: Planner, best: Best, optimal: bool, stats: dict) -> PlanResult:
    """The PlanResult of a complete plan, with the canonical ids of plan.py."""
    w = planner.w
    prefix = best.prefix
    steps = prefix.steps
    n = len(steps)
    pid = {s.uid: i + 1 for i, s in enumerate(steps)}
    compounds: dict[int, tuple] = {}
    children: dict[Optional[int], list[int]] = {None: []}
    for ev in prefix.events:
        if ev[0] == "C":
            _, uid, parent, name, args, method, method_name = ev
            compounds[uid] = (name, args, method, method_name)
            children.setdefault(uid, [])
            children.setdefault(parent, []).append(uid)
        else:
            s = steps[ev[1]]
            children.setdefault(s.parent, []).append(s.uid)
    cid: dict[int, int] = {}

    def number(uid: int) -> None:            # pre-order, root tasks in execution order
        if uid in compounds:
            cid[uid] = n + 1 + len(cid)
            for c in children[uid]:
                number(c)
    for r in children[None]:
        number(r)
    ident = {**pid, **cid}
    result_compounds = sorted(
        (Compound(id=cid[uid], name=name, parameters=args, method=method,
                  children=[ident[c] for c in children[uid]], method_name=method_name)
         for uid, (name, args, method, method_name) in compounds.items()),
        key=lambda c: c.id)
    primitives = [_primitive(s, i + 1, i, prefix.times[i]) for i, s in enumerate(steps)]
    _reason_actions(primitives)
    streams = {a: [i + 1 for i, s in enumerate(steps) if a in s.participants]
               for a in w.agents}                     # every agent, in declaration order
    links = [Link(source=i + 1, target=j + 1, kind="causal",
                  variables=[w.var_name(v) for v in sorted(vs, key=w.var_key)])
             for i, j, vs in sorted(prefix.links, key=lambda l: (l[1], l[0]))]   # by target
    makespan = max((e for _, e in prefix.times), default=0)
    objective = [(p, num(v)) for p, v in zip(planner.scorer.priorities, best.objective)]
    return PlanResult(report="OK", planner="procedural", optimal=optimal and not planner.options.first,
                      objective=objective, cost=num(Fraction(prefix.cost)),
                      penalties=dict(best.penalties), primitives=primitives,
                      compounds=result_compounds, streams=streams, links=links,
                      root=[ident[r] for r in children[None]], makespan=num(makespan),
                      stats=stats)


def build_question(planner: Planner, q: BestQuestion, optimal: bool, stats: dict) -> PlanResult:
    """S11: the question action alone."""
    w = planner.w
    action, args = q.action, q.args
    lo, hi = planner.duration(action, args)
    agents = tuple(dict.fromkeys(w.participants(action, args)))
    prim = Primitive(id=1, name=action.name, parameters=args, agents=agents,
                     communication="question", cost=num(q.cost), duration=(num(lo), num(hi)),
                     step=1, begin=0, end=num(hi), reason=_question_reason(q))
    return PlanResult(report="QUESTION", planner="procedural", optimal=optimal,
                      objective=[(1, num(q.cost))], cost=num(q.cost), penalties={},
                      primitives=[prim], compounds=[], streams={a: [1] if a in agents else [] for a in w.agents},
                      links=[], root=[1], makespan=num(hi),
                      question=Question(agent=q.asked.agent, entity=q.asked.entity,
                                        attribute=q.asked.attr),
                      stats=stats)


def _question_reason(q: BestQuestion) -> Reason:
    """The question's reason: myself does not know the variable a task's condition reads, the
    agent asked knows it; the task is not in a QUESTION result (action None)."""
    name, args = q.task
    return Reason(case="question", action=None, action_name=name, action_parameters=tuple(args),
                  agent=q.asked.agent, entity=q.asked.entity, attribute=q.asked.attr,
                  robot_value=UNKNOWN, belief=KNOWN)


