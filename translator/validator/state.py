"""The states of a replay (docs/semantics.md S1, S2, S9) and the model's lookups.

`State` holds one value per state variable (E, a) per agent: key None is myself's state (the
only one without belief management, S3), the other keys the other agents' beliefs.
`Model` derives from a Domain the lookups every replay function shares (objects, their
attributes in S9 order, the other agents, the cost evaluator) and builds the initial state
(S2: every attribute NULL or the empty set, then the initial statements in order). It
decides nothing about a plan."""

from __future__ import annotations

from typing import Any, Iterable, Optional

from ..costs import CostEvaluator
from ..model import Domain
from .values import BOT


class State:
    """One value per state variable (E, a) per agent. Key None: myself's state (the only one
    when belief management is off, S3); other keys: the other agents' beliefs."""

    def __init__(self, vals: dict):
        self.vals = vals

    def copy(self) -> "State":
        return State({k: dict(v) for k, v in self.vals.items()})

    def get(self, agent: Optional[str], e: str, a: str) -> Any:
        return self.vals[agent].get((e, a), BOT)

    def set(self, agent: Optional[str], e: str, a: str, v: Any) -> None:
        self.vals[agent][(e, a)] = v


class Model:
    """Lookups derived from the Domain, shared by the replay functions."""

    def __init__(self, domain: Domain, costs: Optional[CostEvaluator] = None):
        self.d = domain
        self.me = domain.myself
        self.objects = {o.name: o for o in domain.objects}
        self.obj_index = {o.name: i for i, o in enumerate(domain.objects)}
        self.attrs: dict[str, tuple] = {}        # entity -> its attributes, S9 order
        for o in domain.objects:
            self.attrs[o.name] = domain.attributes_of(o.type)
        self.attr_index = {(e, a.name): i for e, lst in self.attrs.items() for i, a in enumerate(lst)}
        self.others = tuple(a for a in domain.agents if a != self.me) if self.me else ()
        self.costs = costs if costs is not None else CostEvaluator(domain)

    def var_key(self, var: tuple) -> tuple:
        """S9: entity declaration index, then attribute index."""
        e, a = var[0], var[1]
        return (self.obj_index.get(e, 1 << 30), self.attr_index.get((e, a), 1 << 30), a)

    def agent_key(self, agent: Optional[str]) -> Optional[str]:
        """The State key of an agent's beliefs: None for myself (and with no myself)."""
        if agent is None or agent == self.me or self.me is None:
            return None
        return agent

    def has_attr(self, e: str, a: str) -> bool:
        return (e, a) in self.attr_index

    def is_set_attr(self, e: str, a: str) -> bool:
        for at in self.attrs.get(e, ()):
            if at.name == a:
                return at.is_set
        return False

    def initial_state(self, extra: Iterable = ()) -> State:
        base = {}
        for e, lst in self.attrs.items():
            for at in lst:
                base[(e, at.name)] = frozenset() if at.is_set else None
        vals = {None: dict(base)}
        for x in self.others:
            vals[x] = dict(base)
        st = State(vals)
        for iv in list(self.d.initial) + list(extra):
            if iv.agent is None:
                keys = list(vals)
            else:
                keys = [self.agent_key(iv.agent)]
            for k in keys:
                if k not in vals:
                    continue
                if iv.attr is None:
                    for at in self.attrs.get(iv.entity, ()):
                        vals[k][(iv.entity, at.name)] = iv.value
                elif iv.op == "<<=":
                    old = vals[k].get((iv.entity, iv.attr))
                    old = old if isinstance(old, frozenset) else frozenset()
                    vals[k][(iv.entity, iv.attr)] = old | {iv.value}
                else:
                    vals[k][(iv.entity, iv.attr)] = iv.value
        return st
