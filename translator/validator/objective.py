"""The objective of a sequential plan recomputed (docs/semantics.md S19-S22): causal links,
begin and end of each action, makespan, streams, cost, every social rule's penalty, and the
objective vector, highest priority first.

`derive` is a function of the executed steps alone, so that a plan's reported objective can
be compared field by field with it. `simulate` replays the sequential plan without checking
anything, and `objective_explanation` gives each rule's value with how it was computed (for
the text output), or nothing when the plan does not replay on the domain."""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Optional

from ..errors import HatpError
from ..model import (Domain, EffortBalancing, IntricateLinks, Lit, Myself, ObjRef, UndesirableSequence,
                     UndesirableState, Var, WastedTime)
from ..options import PlanOptions
from ..plan import PlanResult
from .actions import actor, execute, participants
from .evaluate import Reads, eval_term, holds
from .state import Model
from .values import BOT, same, show_value


@dataclass
class Derived:
    links: dict                 # (i, j) -> set of variables (1-based step numbers)
    begin: list
    end: list
    makespan: Any
    streams: dict               # agent -> [step numbers]
    cost: Any
    penalties: dict             # rule name -> value
    objective: list             # [(priority, value)], highest first
    explain: list               # (name, priority, value, explanation)


def derive(m: Model, steps: list, options: PlanOptions) -> Derived:
    """steps: list of (action, args, Executed, cost, (lo, hi)) in plan order."""
    n = len(steps)
    parts = [set(participants(a, args)) for a, args, _, _, _ in steps]
    actors = [actor(a, args) for a, args, _, _, _ in steps]
    links: dict = {}
    last_writer: dict = {}
    for j, (_, _, ex, _, _) in enumerate(steps):
        for v in ex.reads:
            if v in last_writer:
                links.setdefault((last_writer[v], j), set()).add(v)
        for v in ex.writes:
            last_writer[v] = j
    begin, end = [], []
    for j in range(n):
        b = 0
        for i in range(j):
            ex_i, ex_j = steps[i][2], steps[j][2]
            if parts[i] & parts[j] or (i, j) in links or ex_j.writes & (ex_i.reads | ex_i.writes):
                b = max(b, end[i])
        begin.append(b)
        end.append(b + steps[j][4][1])
    makespan = max(end) if end else 0
    streams = {}
    for ag in m.d.agents:
        ids = [j + 1 for j in range(n) if ag in parts[j]]
        streams[ag] = ids
    cost = sum((s[3] for s in steps), 0)
    penalties: dict = {}
    explain: list = []
    by_prio: dict = {1: cost}
    for rule in m.d.social_rules:
        if rule.name in options.disabled_rules:
            continue
        if isinstance(rule, UndesirableState):
            count = 0
            for _, _, ex, _, _ in steps:
                if holds(m, rule.cond, {}, ex.after, Reads()):
                    count += 1
            val = rule.penalty * count
            text = f"undesirableState: {count} state(s) where it holds x penalty {show_value(rule.penalty)}"
        elif isinstance(rule, UndesirableSequence):
            names_comm = any(getattr(m.d.action(ps.action), "is_comm", False) for ps in rule.pattern)
            seq = [(a.name, args) for a, args, _, _, _ in steps if names_comm or not a.is_comm]
            count = 0
            k = len(rule.pattern)
            for i in range(len(seq) - k + 1) if k else []:
                if _pattern_matches(m, rule.pattern, seq[i:i + k]):
                    count += 1
            val = rule.penalty * count
            text = f"undesirableSequence: {count} occurrence(s) x penalty {show_value(rule.penalty)}"
        elif isinstance(rule, EffortBalancing):
            effort = {ag: 0 for ag in rule.agents}
            for (a, args, _, c, _), act in zip(steps, actors):
                if act in effort:
                    effort[act] += c
            total = sum((abs(effort[x] - effort[y]) for x, y in itertools.combinations(rule.agents, 2)), 0)
            val = rule.weight * total
            text = ("effortBalancing: efforts " + ", ".join(f"{ag} {show_value(effort[ag])}" for ag in rule.agents)
                    + f"; sum of pairwise differences {show_value(total)} x weight {show_value(rule.weight)}")
        elif isinstance(rule, WastedTime):
            total = 0
            parts_text = []
            for ag in rule.agents:
                ids = [j for j in range(n) if ag in parts[j]]
                idle = 0
                if ids:
                    idle = end[ids[-1]] - begin[ids[0]] - sum((steps[j][4][1] for j in ids), 0)
                total += idle
                parts_text.append(f"{ag} idle {show_value(idle)}")
            val = rule.weight * total
            text = f"wastedTime: {', '.join(parts_text)} x weight {show_value(rule.weight)}"
        elif isinstance(rule, IntricateLinks):
            count = sum(1 for (i, j) in links if actors[i] != actors[j])
            val = rule.weight * count
            text = f"intricateLinks: {count} causal link(s) between different actors x weight {show_value(rule.weight)}"
        else:
            continue
        val = _norm(val)
        penalties[rule.name] = _norm(penalties.get(rule.name, 0) + val)
        by_prio[rule.priority] = by_prio.get(rule.priority, 0) + val
        explain.append((rule.name, rule.priority, val, text))
    objective = [(p, _norm(by_prio[p])) for p in sorted(by_prio, reverse=True)]
    return Derived(links, begin, end, makespan, streams, _norm(cost), penalties, objective, explain)


def _norm(x: Any) -> Any:
    if isinstance(x, Fraction) and x.denominator == 1:
        return int(x)
    return x


def _pattern_matches(m: Model, pattern, window) -> bool:
    binding: dict = {}
    for ps, (name, args) in zip(pattern, window):
        if ps.action != name or len(ps.args) != len(args):
            return False
        for t, v in zip(ps.args, args):
            if isinstance(t, Var):
                if t.name in binding:
                    if not same(binding[t.name], v):
                        return False
                else:
                    binding[t.name] = v
            else:
                c = eval_term(m, t, {}, None, Reads()) if isinstance(t, (Lit, ObjRef, Myself)) else BOT
                if c is BOT or not same(c, v):
                    return False
    return True


def simulate(domain: Domain, result: PlanResult, model: Optional[Model] = None) -> list:
    """Replay the sequential plan alone (no tree, no checks): [(action, args, Executed, cost,
    duration)]. Raises KeyError for an action the domain does not have."""
    m = model or Model(domain)
    st = m.initial_state()
    out = []
    for p in result.primitives:
        a = domain.action(p.name)
        if a is None:
            raise KeyError(p.name)
        args = tuple(p.parameters)
        ex = execute(m, st, a, args)
        out.append((a, args, ex, m.costs.cost(a, args), m.costs.duration(a, args)))
        st = ex.after
    return out


def objective_explanation(domain: Domain, result: PlanResult, options: PlanOptions = PlanOptions()):
    """(name, priority, value, explanation) per social rule, recomputed from the plan; [] if the
    plan cannot be replayed on this domain."""
    try:
        return derive(Model(domain), simulate(domain, result), options).explain
    except (KeyError, HatpError, ValueError, TypeError):
        return []
