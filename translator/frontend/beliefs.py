"""The initial beliefs of a scenario (S2) and the communications they already need (Table 1
of the paper): what checks.py requires to be mapped in beliefManagement, and what `check`'s
summary shows. The functions read the model alone and raise nothing: an undeclared object is
skipped here and reported by checks.py.
"""

from __future__ import annotations

from ..model import KNOWN, UNKNOWN, Domain, InitialValue

COMM_KINDS = ("information", "contradiction", "question")


def initial_beliefs(domain: Domain) -> tuple[dict, dict]:
    """Apply Domain.initial in file order (S2): ({agent: {(E, a): value}}, {(agent, E, a): last
    InitialValue}). Unassigned variables are absent (NULL, or the empty set)."""
    agents = domain.agents
    state: dict[str, dict] = {a: {} for a in agents}
    last: dict[tuple, InitialValue] = {}
    for iv in domain.initial:
        obj = domain.object(iv.entity)
        if obj is None:
            continue
        attrs = ([a.name for a in domain.attributes_of(obj.type)] if iv.attr is None
                 else [iv.attr])
        targets = agents if iv.agent is None else (iv.agent,)
        for agent in targets:
            values = state.setdefault(agent, {})
            for attr in attrs:
                key = (iv.entity, attr)
                if iv.op == "<<=":
                    old = values.get(key, frozenset())
                    old = frozenset() if not isinstance(old, frozenset) else old
                    values[key] = old | {iv.value}
                else:
                    values[key] = iv.value
                last[(agent, iv.entity, attr)] = iv
    return state, last


def needed_communications(domain: Domain):
    """(kind, node, message) for each initial belief of another agent that needs a
    communication (Table 1 of the paper), in agent then variable order."""
    state, last = initial_beliefs(domain)
    me = domain.myself
    mine = state.get(me, {})
    for agent in domain.agents:
        if agent == me:
            continue
        theirs = state.get(agent, {})
        for key in sorted(set(mine) | set(theirs), key=lambda k: (k[0], k[1])):
            mv, av = mine.get(key), theirs.get(key)
            node = last.get((agent, *key)) or last.get((me, *key)) or domain
            var = f"{key[0]}.{key[1]}"
            if av is UNKNOWN and mv is not UNKNOWN:
                yield "information", node, f"{agent} does not know {var}"
            elif mv is UNKNOWN and av is KNOWN:
                yield "question", node, f"myself does not know {var} and {agent} knows it"
            elif mv not in (UNKNOWN, KNOWN) and av not in (UNKNOWN, KNOWN) and mv != av:
                yield "contradiction", node, f"{agent} believes {var} = {_show(av)} (myself: {_show(mv)})"


def _show(v: object) -> str:
    if v is None:
        return "NULL"
    if v is True:
        return "true"
    if v is False:
        return "false"
    if isinstance(v, frozenset):
        return "{" + ", ".join(sorted(_show(x) for x in v)) + "}"
    return str(v)
