"""The world and its states (docs/semantics.md S1-S3, S9): `World`, the static facts derived once
from a Domain (indexes, lookups, the canonical order of variables), and `State`, one value per
state variable per agent key, never mutated once built (`StateWriter` makes the next one by
copy on write). `initial_state` applies S2; an initial statement naming an unknown entity,
agent or attribute is an input error."""

from __future__ import annotations

from typing import Optional

from ..errors import HatpError
from ..model import UNKNOWN, Action, Domain, Value

SHARED = "<shared state>"          # S3: the one state when no agent is `myself`


class World:
    """Static facts derived once from the Domain: indexes, lookups, the canonical order (S9)."""

    def __init__(self, domain: Domain):
        self.domain = domain
        self.myself: Optional[str] = domain.myself
        self.agents: tuple[str, ...] = domain.agents
        self.others: tuple[str, ...] = tuple(a for a in self.agents if a != self.myself)
        self.agent_set = frozenset(self.agents)
        self.agent_index = {a: i for i, a in enumerate(self.agents)}
        # the keys of the per-agent maps of a State; the first is myself's (the planner's) state
        self.self_key: str = self.myself if self.myself is not None else SHARED
        self.state_keys: tuple[str, ...] = ((self.myself,) + self.others
                                            if self.myself is not None else (SHARED,))
        self.obj_type = {o.name: o.type for o in domain.objects}
        self.obj_index = {o.name: i for i, o in enumerate(domain.objects)}
        self.attrs: dict[str, tuple[str, ...]] = {}            # entity -> attribute names
        self.attr_index: dict[tuple[str, str], int] = {}
        self.is_set: dict[tuple[str, str], bool] = {}
        for o in domain.objects:
            attrs = domain.attributes_of(o.type)
            self.attrs[o.name] = tuple(a.name for a in attrs)
            for i, a in enumerate(attrs):
                self.attr_index[(o.name, a.name)] = i
                self.is_set[(o.name, a.name)] = a.is_set
        self.all_attr_names = frozenset(a.name for a in domain.attributes)
        self.methods = {m.name: m for m in domain.methods}
        self.actions = {a.name: a for a in domain.actions}
        self._objects_of: dict[str, tuple[str, ...]] = {}

    def objects_of(self, type_name: str) -> tuple[str, ...]:
        if type_name not in self._objects_of:
            self._objects_of[type_name] = tuple(o.name for o in self.domain.objects_of(type_name))
        return self._objects_of[type_name]

    def is_entity(self, v: object) -> bool:
        return isinstance(v, str) and v in self.obj_type

    def var_key(self, var: tuple[Optional[str], str, str]) -> tuple[int, int, int]:
        """S9, extended to belief variables: entity, attribute, then myself's state first and
        other agents' beliefs in declaration order."""
        agent, e, a = var
        return (self.obj_index[e], self.attr_index[(e, a)],
                -1 if agent is None else self.agent_index.get(agent, len(self.agents)))

    def state_var_key(self, ea: tuple[str, str]) -> tuple[int, int]:
        return (self.obj_index[ea[0]], self.attr_index[ea])

    def var_name(self, var: tuple[Optional[str], str, str]) -> str:
        agent, e, a = var
        return f"{e}.{a}" if agent is None else f"{e}({agent}).{a}"

    def participants(self, action: Action, args: tuple[Value, ...]) -> tuple[str, ...]:
        """The values of the Agent parameters, in parameter order (the first is the actor)."""
        return tuple(args[i] for i in action.participant_indexes
                     if i < len(args) and args[i] in self.agent_set)


# =========================================================================== states (S1-S3)

class State:
    """One value per state variable (E, a) per agent key (S1). Never mutated once built."""
    __slots__ = ("maps", "_key")

    def __init__(self, maps: dict[str, dict[tuple[str, str], Value]]):
        self.maps = maps
        self._key = None

    def get(self, agent: str, entity: str, attr: str) -> Value:
        return self.maps[agent][(entity, attr)]

    def key(self, sizes: dict[str, int]) -> tuple:
        """The whole state as a hashable value, computed once (the state never changes). The
        values alone, in the order of the variables: every map holds the variables of the
        initial state (`sizes`: how many) in its order, since a state only replaces values;
        a map with more (none so far) is keyed by its items."""
        if self._key is None:
            self._key = tuple(tuple(m.values()) if len(m) == sizes.get(a) else
                              (a, frozenset(m.items())) for a, m in self.maps.items())
        return self._key


class StateWriter:
    """Copy-on-write construction of the state after an action."""

    def __init__(self, state: State):
        self.maps = dict(state.maps)
        self.copied: set[str] = set()

    def get(self, agent: str, entity: str, attr: str) -> Value:
        return self.maps[agent][(entity, attr)]

    def set(self, agent: str, entity: str, attr: str, value: Value) -> None:
        if agent not in self.copied:
            self.maps[agent] = dict(self.maps[agent])
            self.copied.add(agent)
        self.maps[agent][(entity, attr)] = value

    def done(self) -> State:
        return State(self.maps)


def initial_state(w: World) -> State:
    """S2: defaults (NULL, empty set), then Domain.initial in file order."""
    maps: dict[str, dict[tuple[str, str], Value]] = {k: {} for k in w.state_keys}
    for e, attrs in w.attrs.items():
        for a in attrs:
            default: Value = frozenset() if w.is_set[(e, a)] else None
            for k in w.state_keys:
                maps[k][(e, a)] = default
    for iv in w.domain.initial:
        if iv.entity not in w.attrs:
            raise HatpError(iv.pos, f"unknown entity '{iv.entity}'")
        if iv.agent is None:
            keys = w.state_keys
        elif w.myself is None:
            raise HatpError(iv.pos, f"'{iv.entity}({iv.agent})' needs an agent declared myself")
        elif iv.agent not in w.agent_set:
            raise HatpError(iv.pos, f"unknown agent '{iv.agent}'")
        else:
            keys = (iv.agent,)
        attrs = w.attrs[iv.entity] if iv.attr is None else (iv.attr,)
        for a in attrs:
            if (iv.entity, a) not in w.attr_index:
                raise HatpError(iv.pos, f"'{iv.entity}' has no attribute '{a}'")
            for k in keys:
                if iv.attr is None:
                    maps[k][(iv.entity, a)] = UNKNOWN
                elif iv.op == "<<=":
                    cur = maps[k][(iv.entity, a)]
                    base = cur if isinstance(cur, frozenset) else frozenset()   # UNKNOWN: {v}
                    maps[k][(iv.entity, a)] = base | {iv.value}
                else:
                    maps[k][(iv.entity, a)] = iv.value
    return State(maps)


def set_world_value(w: World, state: State, entity: str, attr: str, value: Value,
                    agents: tuple[str, ...]) -> State:
    """A helper for tests and drivers: the state with (entity, attr) set for some agent keys."""
    wr = StateWriter(state)
    for k in agents:
        wr.set(k, entity, attr, value)
    return wr.done()

