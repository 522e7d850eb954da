"""The summary `python cli.py check` prints: what the scenario declares, and every initial
belief of another agent that differs from myself's (what communication will be about)."""

from __future__ import annotations

from ..frontend.beliefs import COMM_KINDS, initial_beliefs
from ..model import (AGENT, Domain, EffortBalancing, IntricateLinks, UndesirableSequence,
                    UndesirableState)
from ..frontend.printer import number, subtask, value


def summary(domain: Domain) -> str:
    lines = [f"scenario: {domain.source}"]
    lines.append("types: " + (", ".join(t.name for t in domain.types) or "(none)"))
    lines.append("objects:")
    for type_name in [AGENT] + [t.name for t in domain.types]:
        objs = [o.name for o in domain.objects if o.type == type_name]
        if objs:
            lines.append(f"  {type_name}: {', '.join(objs)}")
    lines.append("agents: " + (", ".join(_agent(domain, a) for a in domain.agents) or "(none)"))
    if domain.myself is None:
        lines.append("belief management: off (no agent is declared myself)")
    lines.append("methods: " + (", ".join(
        f"{m.name} ({len(m.alternatives)} alternative{'s' if len(m.alternatives) != 1 else ''})"
        for m in domain.methods) or "(none)"))
    lines.append("actions: " + (", ".join(a.name for a in domain.actions if not a.is_comm)
                                or "(none)"))
    lines.append("communication actions: " + (", ".join(a.name for a in domain.actions
                                                         if a.is_comm) or "(none)"))
    lines.append("beliefManagement: " + ", ".join(
        f"{kind} -> {domain.comm_action(kind) or '(none)'}" for kind in COMM_KINDS))
    lines.append("social rules:" + ("" if domain.social_rules else " (none)"))
    lines += ["  " + _rule(r) for r in domain.social_rules]
    tasks = domain.problem.tasks if domain.problem else ()
    lines.append("problem tasks: " + (" ".join(subtask(s) for s in tasks) or "(none)"))
    lines += _belief_lines(domain)
    return "\n".join(lines)


def _agent(domain: Domain, name: str) -> str:
    return f"{name} (myself)" if name == domain.myself else name


def _rule(r) -> str:
    prio = f", priority {r.priority}"
    if isinstance(r, UndesirableState):
        return f"undesirableState {r.name} (penalty {number(r.penalty)}{prio})"
    if isinstance(r, UndesirableSequence):
        steps = " ; ".join(f"{s.action}/{len(s.args)}" for s in r.pattern)
        return f"undesirableSequence {r.name}: {steps} (penalty {number(r.penalty)}{prio})"
    if isinstance(r, IntricateLinks):
        return f"{r.name} (weight {number(r.weight)}{prio})"
    kind = "effortBalancing" if isinstance(r, EffortBalancing) else "wastedTime"
    label = kind if r.name == kind else f"{kind} {r.name}"
    return f"{label}: {', '.join(r.agents)} (weight {number(r.weight)}{prio})"


def _belief_lines(domain: Domain) -> list[str]:
    """`HERAKLES believes BLACK_TAPE.isIn = unknown (myself: BLUE_TRASHBIN)` per difference."""
    if domain.myself is None:
        return []
    state, _ = initial_beliefs(domain)
    mine = state.get(domain.myself, {})
    out = []
    for agent in domain.agents:
        if agent == domain.myself:
            continue
        theirs = state.get(agent, {})
        for key in _ordered_keys(domain, set(mine) | set(theirs)):
            mv, av = mine.get(key, _default(domain, key)), theirs.get(key, _default(domain, key))
            if mv != av:
                out.append(f"  {agent} believes {key[0]}.{key[1]} = {_show(av)} "
                           f"(myself: {_show(mv)})")
    if not out:
        return ["initial beliefs of other agents: the same as myself's"]
    return ["initial beliefs that differ from myself's:"] + out


def _ordered_keys(domain: Domain, keys: set) -> list:
    """Variables in canonical order (S9): entity declaration, then attribute order."""
    obj_index = {o.name: i for i, o in enumerate(domain.objects)}

    def attr_index(key):
        obj = domain.object(key[0])
        names = [a.name for a in domain.attributes_of(obj.type)] if obj else []
        return names.index(key[1]) if key[1] in names else len(names)
    return sorted(keys, key=lambda k: (obj_index.get(k[0], len(obj_index)), attr_index(k), k))


def _default(domain: Domain, key):
    obj = domain.object(key[0])
    attr = domain.attribute(obj.type, key[1]) if obj else None
    return frozenset() if attr is not None and attr.is_set else None


def _show(v) -> str:
    if isinstance(v, frozenset):
        return "{" + ", ".join(sorted(value(x) for x in v)) + "}"
    return value(v)
