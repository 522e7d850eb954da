"""The procedural reference planner: HATP's `Tree_develop`, searched exhaustively.

This is docs/semantics.md (S1..S26) written as a program. The search is the paper's depth-first
decomposition of a task list (section 4.3.3), explored over *every* branch (alternatives,
binding candidates, linearizations of unordered siblings) with branch and bound on the
lexicographic objective, so that the plan returned is the true optimum within the bounds.

Reading guide (the sections below, in order):
  values and equality          S5 structural equality, numbers, the undefined value
  World                         static facts derived once from the Domain (indexes, lookups)
  State                         S1-S3 one value per state variable per agent
  Evaluation                    S4-S9 terms and conditions, with their reads
  effects                       S16 executing an action, S19 what it reads and writes
  Scorer / Prefix               S19-S22 the partial order, schedule and objective, incrementally
  Planner                       S10-S18 the search
  result                        canonical ids, streams, links (plan.py)

Nothing here is shared with the ASP planner or the validator: a disagreement finds a bug.

Readings chosen where docs/semantics.md leaves room (each is marked in the code):
  * S6: `v in s` / `v not in s` are false when the set is UNKNOWN or KNOWN (or not a set);
    an UNKNOWN element is just a value that is not in the set.
  * S10: an IF inside the effects of a non-communication action asks only when it is on the
    branch taken (its reads still count for S19 when it is not); FORALL filters in effects
    never ask. The agent asked for an IF is chosen as for the action (participants first).
  * S15: the consistency check runs before the preconditions are tested (as Tree_develop).
  * S16: effects apply in the order written, each on the value left by the previous ones:
    `<<=` / `=>>` change the current set (myself's current set for a plain target), so
    additions in a FORALL accumulate; an undefined right-hand side is NULL (also as the
    element of `<<=`); a target whose base is undefined writes nothing.
  * S17: a compound task deeper than max_depth fails before its goal is evaluated; only
    compound tasks count for the depth. A question is not limited by max_steps.
  * S19: the reads of effects are those of every IF branch and every FORALL object.
  * A reference to an attribute the entity's type does not have is an input error.
  * Streams list every agent of the domain (empty when it does nothing). An inserted
    communication action is labelled with its Table 1 type; a commAction used as a task with
    the first type it is mapped to (None if unmapped).

Of the linearizations of unordered siblings (and root tasks) the search follows only those
with no adjacent pair of commuting subtasks out of the order written (options.reduction;
translator/procedural/commute.py decides which ground tasks commute, docs/semantics.md): each
class of orders equal up to such swaps keeps its lexicographically least member, and every
member of a class gives the same plans up to the order of independent actions, so the
optimum is kept (a subtask that may ask a question goes before the ones it commutes with
otherwise: that order keeps every outcome of the other). With that analysis at hand, a dead end's state is the part of it the tasks
left can read or write.

The search explores one branch per distinct ground decomposition (two bindings or
alternatives giving the same ground subtasks in the same order give the same plans; the first
is kept, as a tie would be) and prunes with lower bounds that only grow along a branch: cost
so far plus the cost of the pending primitive tasks and a static minimum for the pending
compound tasks, undesirable states and sequences so far, intricate links so far, wasted time
so far (appending an action never moves an earlier one); effort balancing counts 0.
Where no branch can end with a question, a node whose search found no plan and cut nothing by
the bound is a dead end: the same state and task list (and named interchangeable objects)
with no more actions left is not searched again; where the objective is the actions' cost
alone, neither is one searched at a cost no higher (Planner.search,
docs/architecture.md).
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import sys
import time
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Iterator, Optional, Union

from ..costs import CostEvaluator
from ..errors import HatpError
from ..model import (AGENT, KNOWN, NOPOS, UNKNOWN, Action, And, Assign, AttrName, AttrRef,
                    BeliefLit, BinOp, Call, Compare, Domain, EffortBalancing,
                    ForallEff, IfEff, IntricateLinks, Lit, Member, Method, Myself, Not, ObjRef,
                    Or, Quant, SetAdd, SetRemove, Size, Subtask, UndesirableSequence,
                    UndesirableState, Value, Var, WastedTime)
from ..options import PlanOptions
from ..presentation.output import num as show_number, objective_text
from ..progress import Progress
from ..plan import Compound, Link, PlanResult, Primitive, Question, Reason

Number = Union[int, Fraction]


# =========================================================================== values

class _Bottom:
    """The undefined value ⊥ of S4 (a chain through NULL or a non-entity)."""
    __slots__ = ()

    def __repr__(self) -> str:
        return "⊥"


BOTTOM = _Bottom()
SHARED = "<shared state>"          # S3: the one state when no agent is `myself`


def is_number(v: object) -> bool:
    """S5: int and Fraction are numbers; bool is not (exact types: the values of the model)."""
    t = type(v)
    return t is int or t is Fraction


def same(a: object, b: object) -> bool:
    """S5 structural equality: bool is not a number, a string is not an entity name."""
    ta, tb = type(a), type(b)
    if ta is tb:
        if ta is frozenset:
            return len(a) == len(b) and all(any(same(x, y) for y in b) for x in a)
        return a == b
    return is_number(a) and is_number(b) and a == b          # 1 == Fraction(1)


def num(x: Number) -> Number:
    """Exact numbers, reported as int when integral (S23)."""
    if isinstance(x, Fraction) and x.denominator == 1:
        return int(x)
    return x


# =========================================================================== the world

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


# =========================================================================== evaluation (S4-S9)

class Evaluation:
    """Evaluates terms and conditions in a state and records what they read.

    `reads`: myself's state variables (E, a) read (S8); `belief_reads`: (X, E, a) for belief
    reads of another agent X (S4), which are not in `reads`.
    """

    def __init__(self, w: World, state: State):
        self.w = w
        self.state = state
        self.reads: set[tuple[str, str]] = set()
        self.belief_reads: set[tuple[str, str, str]] = set()

    # ----------------------------------------------------------------- terms (S4)

    def term(self, t: Any, env: dict[str, Value]) -> Any:
        tt = type(t)
        if tt is AttrRef:
            return self.attr_ref(t, env)
        if tt is Var:
            if t.name not in env:
                raise HatpError(t.pos, f"unbound variable '{t.name}'")
            return env[t.name]
        if tt is ObjRef:
            return t.name
        if tt is Lit or tt is BeliefLit:
            return t.value
        if tt is Myself:
            return self.w.myself if self.w.myself is not None else BOTTOM
        if isinstance(t, Size):
            s = self.term(t.ref, env)
            return len(s) if isinstance(s, frozenset) else BOTTOM
        if isinstance(t, BinOp):
            a, b = self.term(t.left, env), self.term(t.right, env)
            if not (is_number(a) and is_number(b)):
                return BOTTOM
            if t.op == "+":
                return num(Fraction(a) + b)
            if t.op == "-":
                return num(Fraction(a) - b)
            if t.op == "*":
                return num(Fraction(a) * b)
            return BOTTOM if b == 0 else num(Fraction(a) / b)
        if isinstance(t, Call):
            raise HatpError(t.pos, f"function '{t.name}' may be called only in costs and durations")
        raise HatpError(getattr(t, "pos", NOPOS), f"not a term: {t!r}")

    def attr_name(self, attr: Union[str, Var], env: dict[str, Value]) -> Any:
        """The attribute of a reference: a name, NULL (None) for an Attribute variable bound to
        NULL, or ⊥."""
        if isinstance(attr, str):
            return attr
        v = self.term(attr, env)
        if isinstance(v, AttrName):
            return v.name
        if v is None:
            return None
        return BOTTOM

    def belief_agent(self, ref: AttrRef, env: dict[str, Value]) -> Any:
        """None for myself's state (no agent, `myself`, or belief management off); the agent X
        for a belief of another agent; ⊥ when the agent term is not an agent."""
        if ref.agent is None:
            return None
        x = self.term(ref.agent, env)
        if self.w.myself is None:
            return None                                   # S3: one shared state
        if x == self.w.myself:
            return None
        if isinstance(x, str) and x in self.w.agent_set:
            return x
        return BOTTOM

    def has_attr(self, entity: str, attr: str) -> bool:
        """S4: an attribute E's type lacks (reachable through Entity-typed values) is ⊥."""
        return (entity, attr) in self.w.attr_index

    def attr_ref(self, ref: AttrRef, env: dict[str, Value]) -> Any:
        base = self.term(ref.base, env)
        agent = self.belief_agent(ref, env)
        attr = self.attr_name(ref.attr, env)
        if agent is BOTTOM or not self.w.is_entity(base) or attr is None or attr is BOTTOM:
            return BOTTOM
        if not self.has_attr(base, attr):
            return BOTTOM
        if agent is None:
            self.reads.add((base, attr))
            return self.state.get(self.w.self_key, base, attr)
        self.belief_reads.add((agent, base, attr))
        return self.state.get(agent, base, attr)

    # ----------------------------------------------------------------- conditions (S5-S7)

    def cond(self, c: Any, env: dict[str, Value]) -> bool:
        """Two-valued; every part is evaluated (no short-circuit), so that reads are complete."""
        tc = type(c)
        if tc is And:
            results = [self.cond(i, env) for i in c.items]
            return all(results)
        if tc is Compare:
            return self.compare(c, env)
        if tc is Or:
            results = [self.cond(i, env) for i in c.items]
            return any(results)
        if tc is Not:
            return not self.cond(c.item, env)
        if tc is Member:
            v = self.term(c.elem, env)
            s = self.term(c.set_ref, env)
            if v is BOTTOM or not isinstance(s, frozenset):     # ⊥, UNKNOWN, KNOWN sets: false
                return False
            inside = any(same(v, x) for x in s)
            return not inside if c.negated else inside
        if tc is Quant:
            results = []
            for o in self.w.objects_of(c.type):
                env2 = {**env, c.var: o}
                f = self.cond(c.filter, env2)
                b = self.cond(c.body, env2)
                results.append((f, b))
            if c.kind == "forall":
                return all(b for f, b in results if f)
            return any(f and b for f, b in results)
        raise HatpError(getattr(c, "pos", NOPOS), f"not a condition: {c!r}")

    def compare(self, c: Compare, env: dict[str, Value]) -> bool:
        left = self.term(c.left, env)
        right = self.term(c.right, env)
        if left is BOTTOM or right is BOTTOM:
            return False
        if type(c.left) is BeliefLit or type(c.right) is BeliefLit:
            special, other = (left, right) if type(c.left) is BeliefLit else (right, left)
            if c.op == "==":
                return other == special
            if c.op == "!=":
                return other != special
            return False
        if left in (UNKNOWN, KNOWN) or right in (UNKNOWN, KNOWN):
            return False
        if c.op == "==":
            return same(left, right)
        if c.op == "!=":
            return not same(left, right)
        if not (is_number(left) and is_number(right)):
            return False
        return {"<": left < right, "<=": left <= right,
                ">": left > right, ">=": left >= right}[c.op]


# =========================================================================== questions (S10)

@dataclass(frozen=True)
class Asked:
    """The branch ends with a question about (entity, attr) to agent."""
    entity: str
    attr: str
    agent: str


class _NoKnower:
    __repr__ = lambda self: "NO_KNOWER"


NO_KNOWER = _NoKnower()      # S10: a variable myself does not know and nobody knows: no plan


def question_for(w: World, state: State, reads: set[tuple[str, str]],
                 participants: tuple[str, ...] = ()) -> Union[None, Asked, _NoKnower]:
    """S10: None when myself knows every variable read; else NO_KNOWER or the question."""
    if w.myself is None:
        return None
    unknown = sorted((v for v in reads if state.get(w.myself, *v) == UNKNOWN),
                     key=w.state_var_key)
    if not unknown:
        return None
    for e, a in unknown:
        if not any(state.get(x, e, a) == KNOWN for x in w.others):
            return NO_KNOWER
    e, a = unknown[0]
    for p in participants:
        if p != w.myself and state.get(p, e, a) == KNOWN:
            return Asked(e, a, p)
    q = next(x for x in w.others if state.get(x, e, a) == KNOWN)
    return Asked(e, a, q)


# =========================================================================== effects (S16, S19)

Var3 = tuple[Optional[str], str, str]     # (None, E, a) myself's state "E.a"; (X, E, a) "E(X).a"


@dataclass(frozen=True)
class Step:
    """One action of the sequential plan, with what it reads and writes (S19)."""
    uid: int
    parent: Optional[int]                  # uid of the compound it belongs to (None: a root)
    action: Action
    args: tuple[Value, ...]
    participants: tuple[str, ...]          # parameter order, duplicates kept (first: actor)
    comm: Optional[str]                    # "information" | "contradiction" | "question" | None
    cost: Number
    duration: tuple[Number, Number]
    reads: frozenset
    writes: frozenset
    reason: Optional[Reason] = None        # an inserted communication action: why (uid unset)

    @property
    def actor(self) -> Optional[str]:
        return self.participants[0] if self.participants else None

    @property
    def agents(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(self.participants))


@dataclass
class _Write:
    agent: Optional[str]          # None: a plain target (myself and the participants)
    entity: str
    attr: str
    op: str                       # "=", "<<=", "=>>"
    value: Any


def _implicit_comm_effect(action: Action) -> Assign:
    """The implicit effect of a communication action: E(B).T = E(A).T (S16)."""
    a, b, e, t = (p.name for p in action.params[:4])
    return Assign(target=AttrRef(Var(e), Var(t), Var(b)), value=AttrRef(Var(e), Var(t), Var(a)))


class Executor:
    """Executes an action in a state (S16) and tells what it reads and writes (S19)."""

    def __init__(self, w: World):
        self.w = w

    def run(self, action: Action, args: tuple[Value, ...], state: State, asking: bool,
            pre: Optional[Evaluation] = None
            ) -> Union[tuple[State, frozenset, frozenset], Asked, _NoKnower]:
        """`pre`: the evaluation of the preconditions in `state`, if already done."""
        w = self.w
        env = {p.name: v for p, v in zip(action.params, args)}
        participants = w.participants(action, args)
        if pre is None:
            pre = Evaluation(w, state)
            pre.cond(action.preconditions, env)
        pre_reads = set(pre.reads)
        ev = Evaluation(w, state)                  # everything the action reads (S19)
        ev.reads |= pre.reads
        ev.belief_reads |= pre.belief_reads
        effects = action.effects
        if action.is_comm:
            effects = (_implicit_comm_effect(action),) + tuple(effects)
        out: list[_Write] = []
        stop = self.walk(effects, env, ev, out, True, asking, participants)
        if stop is not None:
            return stop
        new_state, writes = self.apply(state, out, participants)
        reads: set[Var3] = {(None, e, a) for e, a in ev.reads}
        reads |= set(ev.belief_reads)
        if not action.is_comm and w.myself is not None:
            reads |= {(p, e, a) for p in participants if p != w.myself for e, a in pre_reads}
        return new_state, frozenset(reads), frozenset(writes)

    def walk(self, effects, env, ev: Evaluation, out: list[_Write], active: bool, asking: bool,
             participants) -> Union[None, Asked, _NoKnower]:
        """Evaluate every effect in the state before the action, recording the writes of the
        active ones. Every part is evaluated (both IF branches, every FORALL object), so that
        the reads are complete (docs/language.md section 5: all branches of OR and IF count)."""
        for eff in effects:
            if isinstance(eff, (Assign, SetAdd, SetRemove)):
                self.simple(eff, env, ev, out, active)
            elif isinstance(eff, IfEff):
                sub = Evaluation(self.w, ev.state)
                holds = sub.cond(eff.cond, env)
                ev.reads |= sub.reads
                ev.belief_reads |= sub.belief_reads
                if asking and active:       # an IF of a branch not taken is not asked about
                    q = question_for(self.w, ev.state, sub.reads, participants)
                    if q is not None:
                        return q
                r = self.walk(eff.then, env, ev, out, active and holds, asking, participants)
                if r is not None:
                    return r
                r = self.walk(eff.otherwise, env, ev, out, active and not holds, asking,
                              participants)
                if r is not None:
                    return r
            elif isinstance(eff, ForallEff):
                for o in self.w.objects_of(eff.type):
                    env2 = {**env, eff.var: o}
                    f = ev.cond(eff.filter, env2)
                    r = self.walk(eff.body, env2, ev, out, active and f, asking, participants)
                    if r is not None:
                        return r
            else:
                raise HatpError(getattr(eff, "pos", NOPOS), f"not an effect: {eff!r}")
        return None

    def simple(self, eff, env, ev: Evaluation, out: list[_Write], active: bool) -> None:
        target: AttrRef = eff.target
        op = "=" if isinstance(eff, Assign) else "<<=" if isinstance(eff, SetAdd) else "=>>"
        base = ev.term(target.base, env)
        agent = ev.belief_agent(target, env)
        attr = ev.attr_name(target.attr, env)
        if attr is None and isinstance(target.attr, Var) and self.w.is_entity(base):
            # an Attribute variable bound to NULL: once per attribute of E, in order (S16)
            for a in self.w.attrs[base]:
                env2 = {**env, target.attr.name: AttrName(a)}
                value = ev.term(eff.value, env2)
                if active and agent is not BOTTOM:
                    out.append(_Write(agent, base, a, op, value))
            return
        value = ev.term(eff.value, env)
        if not self.w.is_entity(base) or attr is None or attr is BOTTOM or agent is BOTTOM:
            return
        if not ev.has_attr(base, attr):
            return
        if active:
            out.append(_Write(agent, base, attr, op, value))

    def apply(self, state: State, out: list[_Write], participants) -> tuple[State, set[Var3]]:
        """Apply the writes in the order written (S16), each on the value left by the writes
        before it: `<<=` / `=>>` add to / remove from the current set (myself's current set
        for a plain target, so that a FORALL of additions accumulates)."""
        w = self.w
        wr = StateWriter(state)
        writes: set[Var3] = set()
        others = tuple(dict.fromkeys(p for p in participants if p != w.myself))
        for x in out:
            value = None if x.value is BOTTOM else x.value
            if x.agent is None:
                new = _updated(wr.get(w.self_key, x.entity, x.attr), x.op, value)
                keys = (w.self_key,) + (others if w.myself is not None else ())
                for k in keys:
                    wr.set(k, x.entity, x.attr, new)
                writes.add((None, x.entity, x.attr))
                if w.myself is not None:
                    writes |= {(p, x.entity, x.attr) for p in others}
            else:
                new = _updated(wr.get(x.agent, x.entity, x.attr), x.op, value)
                wr.set(x.agent, x.entity, x.attr, new)
                writes.add((x.agent, x.entity, x.attr))
        return wr.done(), writes


def _updated(current: Value, op: str, value: Value) -> Value:
    if op == "=":
        return value
    base = current if isinstance(current, frozenset) else frozenset()   # UNKNOWN counts as empty
    if op == "<<=":
        return base if any(same(value, x) for x in base) else base | {value}
    return frozenset(x for x in base if not same(x, value))


# =========================================================================== objective (S19-S22)

@dataclass(frozen=True)
class Prefix:
    """The plan built so far on a branch, with its schedule and partial objective.

    Appending an action never changes the schedule or the links of earlier ones, so each field
    is computed once, when its action is appended.
    """
    steps: tuple[Step, ...] = ()
    times: tuple[tuple[Number, Number], ...] = ()          # (begin, end) per step (S21)
    links: tuple[tuple[int, int, frozenset], ...] = ()     # causal links (i, j, variables)
    last_writer: dict = field(default_factory=dict)        # variable -> index of its last writer
    events: tuple = ()              # tree events in processing order: ("C", ...) or ("S", index)
    cost: Number = 0
    partials: tuple = ()            # per active social rule: its value so far (a lower bound)
    agent_time: dict = field(default_factory=dict)         # agent -> (first begin, last end, sum)


class Scorer:
    """Social rules and the lexicographic objective (S22), computed incrementally."""

    def __init__(self, w: World, options: PlanOptions):
        self.w = w
        self.rules = tuple(r for r in w.domain.social_rules
                           if r.name not in options.disabled_rules)
        self.priorities = tuple(sorted({1} | {r.priority for r in self.rules}, reverse=True))
        self.pidx = {p: i for i, p in enumerate(self.priorities)}
        comm_names = {a.name for a in w.domain.actions if a.is_comm}
        # S22: communication actions are skipped unless some pattern step names one
        self.seq_all = {id(r): any(s.action in comm_names for s in r.pattern)
                        for r in self.rules if isinstance(r, UndesirableSequence)}

    def empty(self) -> Prefix:
        return Prefix(partials=tuple(0 for _ in self.rules))

    def compound(self, prefix: Prefix, event: tuple) -> Prefix:
        return dataclasses.replace(prefix, events=prefix.events + (event,))

    def append(self, prefix: Prefix, step: Step, after: State) -> Prefix:
        j = len(prefix.steps)
        link_vars: dict[int, set] = {}
        for v in step.reads:
            i = prefix.last_writer.get(v)
            if i is not None:
                link_vars.setdefault(i, set()).add(v)
        mine = set(step.participants)
        begin: Number = 0
        for i, s in enumerate(prefix.steps):
            if (i in link_vars or mine & set(s.participants)
                    or step.writes & (s.reads | s.writes)):
                begin = max(begin, prefix.times[i][1])
        end = begin + step.duration[1]
        new_links = tuple((i, j, frozenset(vs)) for i, vs in sorted(link_vars.items()))
        last_writer = dict(prefix.last_writer)
        for v in step.writes:
            last_writer[v] = j
        agent_time = dict(prefix.agent_time)
        for a in step.agents:
            if a in agent_time:
                first, _, total = agent_time[a]
                agent_time[a] = (first, end, total + step.duration[1])
            else:
                agent_time[a] = (begin, end, step.duration[1])
        steps = prefix.steps + (step,)
        partials = tuple(self._partial(r, old, steps, new_links, agent_time, after)
                         for r, old in zip(self.rules, prefix.partials))
        return Prefix(steps=steps, times=prefix.times + ((begin, end),),
                      links=prefix.links + new_links, last_writer=last_writer,
                      events=prefix.events + (("S", j),), cost=prefix.cost + step.cost,
                      partials=partials, agent_time=agent_time)

    def _partial(self, rule, old, steps, new_links, agent_time, after: State) -> Number:
        """The rule's value over the prefix `steps` (the newest step last); never decreases
        when an action is appended, except effort balancing, which counts 0 here."""
        if isinstance(rule, UndesirableState):
            holds = Evaluation(self.w, after).cond(rule.cond, {})
            return old + (rule.penalty if holds else 0)
        if isinstance(rule, UndesirableSequence):
            return old + rule.penalty * self._matches_ending(rule, steps)
        if isinstance(rule, IntricateLinks):
            n = sum(1 for i, j, _ in new_links if steps[i].actor != steps[j].actor)
            return old + rule.weight * n
        if isinstance(rule, WastedTime):
            return rule.weight * sum(_idle(agent_time, a) for a in rule.agents)
        return 0            # effortBalancing: can shrink, so it bounds nothing

    def _matches_ending(self, rule: UndesirableSequence, steps: tuple[Step, ...]) -> int:
        """1 if the pattern matches the last actions ending with the newest step, else 0."""
        last = steps[-1]
        if last.action.is_comm and not self.seq_all[id(rule)]:
            return 0
        seq = steps if self.seq_all[id(rule)] else [s for s in steps if not s.action.is_comm]
        k = len(rule.pattern)
        if k == 0 or len(seq) < k:
            return 0
        return 1 if self._match(rule, seq[len(seq) - k:]) else 0

    def _match(self, rule: UndesirableSequence, window) -> bool:
        binding: dict[str, Value] = {}
        for pstep, s in zip(rule.pattern, window):
            if pstep.action != s.action.name or len(pstep.args) != len(s.args):
                return False
            for term, value in zip(pstep.args, s.args):
                if isinstance(term, Var):
                    if term.name in binding:
                        if not same(binding[term.name], value):
                            return False
                    else:
                        binding[term.name] = value
                elif isinstance(term, ObjRef):
                    if value != term.name:
                        return False
                elif isinstance(term, Lit):
                    if not same(term.value, value):
                        return False
                elif isinstance(term, Myself):
                    if value != self.w.myself:
                        return False
                else:
                    raise HatpError(getattr(term, "pos", NOPOS),
                                    "a pattern argument must be a variable or a constant")
        return True

    def bound(self, prefix: Prefix, pending_cost: Number) -> tuple:
        vec = [0] * len(self.priorities)
        vec[self.pidx[1]] += prefix.cost + pending_cost
        for r, v in zip(self.rules, prefix.partials):
            vec[self.pidx[r.priority]] += v
        return tuple(vec)

    def final(self, prefix: Prefix) -> tuple[tuple, dict[str, Number]]:
        vec = [0] * len(self.priorities)
        vec[self.pidx[1]] += prefix.cost
        penalties: dict[str, Number] = {}
        for r, v in zip(self.rules, prefix.partials):
            if isinstance(r, EffortBalancing):
                effort = {a: 0 for a in r.agents}
                for s in prefix.steps:
                    if s.actor in effort:
                        effort[s.actor] += s.cost
                agents = list(dict.fromkeys(r.agents))
                v = r.weight * sum(abs(effort[a] - effort[b])
                                   for a, b in itertools.combinations(agents, 2))
            vec[self.pidx[r.priority]] += v
            penalties[r.name] = num(Fraction(penalties.get(r.name, 0)) + v)
        return tuple(num(Fraction(x)) for x in vec), penalties


def _idle(agent_time: dict, agent: str) -> Number:
    if agent not in agent_time:
        return 0
    first, last, total = agent_time[agent]
    return last - first - total


# =========================================================================== the search (S10-S18)

@dataclass(frozen=True)
class Pending:
    """A task of the task list."""
    uid: int
    parent: Optional[int]
    name: str
    args: tuple[Value, ...]
    depth: int
    pos: Any = NOPOS

    @functools.cached_property
    def key(self) -> tuple:
        """What the search below depends on (Planner.dead_key), made once."""
        return (self.name, self.args, self.depth)


# the dead ends remembered at most (Planner.search): 1 to 2 kB each (Satellite p04: 82 state
# variables, lists of about 60 tasks)
DEAD_ENDS_KEPT = 1_000_000
INF = float("inf")


class _Stop(Exception):
    """Ends the search: the time limit is reached, or `first` found a plan."""


@dataclass
class _Best:
    objective: tuple
    penalties: dict
    prefix: Prefix


@dataclass
class _BestQuestion:
    cost: Number
    action: Action
    args: tuple
    asked: Asked
    task: tuple = ()            # (name, args) of the task whose condition reads the variable


# Planner._static_bounds: (the objects they were computed from, the bounds), a few domains
_STATIC_BOUNDS: dict = {}


class Planner:
    def __init__(self, domain: Domain, options: PlanOptions):
        self.w = World(domain)
        self.options = options
        self.costs = CostEvaluator(domain)
        self.exe = Executor(self.w)
        self.scorer = Scorer(self.w, options)
        self.best: Optional[_Best] = None
        self.best_question: Optional[_BestQuestion] = None
        self.nodes = 0
        self.timed_out = False
        self._uid = itertools.count(1)
        self._cost_cache: dict = {}
        self._dur_cache: dict = {}
        self.deadline = (time.monotonic() + options.time_limit
                         if options.time_limit is not None else None)
        # each better plan on stderr (always with --time-limit: the anytime mode's report),
        # and a line now and then while none comes (translator/progress.py)
        self.progress = Progress("procedural", options.progress)
        self.min_actions, self.min_cost, copies_unknown = self._static_bounds()
        self.questions_possible = self._questions_possible(copies_unknown)
        # interchangeable objects (Domain.interchangeable): each class member -> the one
        # before it; a binding may give a subtask a member only once that one is named
        self.before = domain.predecessors() if options.symmetry else {}
        self.members = frozenset(self.before) | frozenset(self.before.values())
        # dead ends: (state, task list, objects named) -> (actions left, cost so far) of a
        # search of the node that found nothing better than the best plan (search()). Only
        # where a branch's future depends on nothing else: without questions
        self.dead: Optional[dict] = None if self.questions_possible else {}
        self.additive = not self.scorer.rules     # the objective: the actions' cost alone
        self.state_sizes: dict[str, int] = {}     # variables per agent key (run(), State.key)
        self.dead_hits = 0
        self.completions = 0      # complete() calls
        self.bound_cuts = 0       # branches cut by the objective's bound (pruned())
        # the partial-order reduction (options.reduction, linearize()): the independence
        # analysis, made on the first decomposition with unordered subtasks; `reducing` once
        # two subtasks commute (then dead ends are keyed on what the tasks left touch)
        self.commute = None
        self.reducing = False
        self._commuting: dict = {}
        self._relevant: dict = {}

    # ----------------------------------------------------------------- helpers

    def cost(self, action: Action, args: tuple) -> Number:
        key = (action.name, args)
        if key not in self._cost_cache:
            self._cost_cache[key] = self.costs.cost(action, args)
        return self._cost_cache[key]

    def duration(self, action: Action, args: tuple) -> tuple[Number, Number]:
        key = (action.name, args)
        if key not in self._dur_cache:
            self._dur_cache[key] = self.costs.duration(action, args)
        return self._dur_cache[key]

    def ask(self, cond: And, env: dict, state: State, participants: tuple[str, ...] = ()
            ) -> Union[bool, Asked, _NoKnower]:
        """Evaluate a condition myself evaluates (S10 applies): its truth, or the question."""
        ev = Evaluation(self.w, state)
        holds = ev.cond(cond, env)
        q = question_for(self.w, state, ev.reads, participants)
        return holds if q is None else q

    def holds(self, cond: Optional[And], env: dict, state: State) -> bool:
        """Evaluate a condition that never asks (S10: social rules, communication actions,
        the problem goal)."""
        return cond is None or Evaluation(self.w, state).cond(cond, env)

    def _min_actions(self) -> dict[str, int]:
        """A lower bound on the number of actions each compound task needs (0 with a goal),
        the least fixpoint computed from below, capped at max_steps + 1."""
        cap = self.options.max_steps + 1
        ms = {m: 0 for m in self.w.methods}

        def of(name: str) -> int:
            if name in self.w.methods:
                return ms[name]
            return 1 if name in self.w.actions else 0
        for _ in range(cap + 1):
            changed = False
            for m in self.w.methods.values():
                if m.goal is not None:
                    v = 0
                else:
                    v = min((sum(of(s.task) for s in alt.subtasks) for alt in m.alternatives),
                            default=cap)
                v = min(v, cap)
                if v != ms[m.name]:
                    ms[m.name], changed = v, True
            if not changed:
                break
        return ms

    def _min_action_cost(self, action: Action) -> Number:
        """The least cost of the action over every grounding of its parameters by objects
        of their types (or NULL); 0 when that cannot be enumerated (a primitive-typed
        parameter, too many groundings). A grounding whose cost cannot be evaluated is left
        out: reaching it is an error anyway."""
        choices = []
        for p in action.params:
            if p.type in ("string", "bool", "int", "number", "Attribute"):
                return 0
            choices.append(self.w.objects_of(p.type) + (None,))
        size = 1
        for c in choices:
            size *= len(c)
        if size > 2000:
            return 0
        best: Optional[Number] = None
        for args in itertools.product(*choices):
            try:
                c = self.cost(action, tuple(args))
            except HatpError:
                continue
            best = c if best is None or c < best else best
        return 0 if best is None else best

    def _min_costs(self) -> dict[str, Number]:
        """A lower bound on the cost of the actions each compound task needs, computed like
        `_min_actions` (0 with a goal; least fixpoint from below)."""
        action_min = {a.name: self._min_action_cost(a) for a in self.w.domain.actions
                      if not a.is_comm}
        mc: dict[str, Number] = {m: 0 for m in self.w.methods}

        def of(name: str) -> Number:
            return mc[name] if name in self.w.methods else action_min.get(name, 0)
        for _ in range(self.options.max_steps + 2):
            changed = False
            for m in self.w.methods.values():
                if m.goal is not None or not m.alternatives:
                    continue
                v = min(sum((of(s.task) for s in alt.subtasks), 0) for alt in m.alternatives)
                if v != mc[m.name]:
                    mc[m.name], changed = v, True
            if not changed:
                break
        return mc

    def _static_bounds(self) -> tuple[dict[str, int], dict[str, Number], bool]:
        """`_min_actions()`, `_min_costs()` and `_may_copy_unknown()`: what depends on the
        domain's methods, actions, objects and cost functions and not on its initial values.
        A warm caller (the planning service, a belief sweep) plans one domain under many
        initial states, and these walks are about a third of a small plan's time, so they
        are kept for the last few domains. An entry holds the very objects it was computed
        from and serves only those (compared by identity): another domain never meets
        another's bounds."""
        d = self.w.domain
        sources = (d.methods, d.actions, d.objects, d.types, d.problem)
        key = tuple(id(x) for x in sources) + (d.costs_module, self.options.max_steps)
        entry = _STATIC_BOUNDS.get(key)
        if entry is not None and all(a is b for a, b in zip(entry[0], sources)):
            return entry[1]
        bounds = (self._min_actions(), self._min_costs(), self._may_copy_unknown())
        if len(_STATIC_BOUNDS) >= 8:
            _STATIC_BOUNDS.pop(next(iter(_STATIC_BOUNDS)))
        _STATIC_BOUNDS[key] = (sources, bounds)
        return bounds

    def _questions_possible(self, copies_unknown: bool) -> bool:
        """Can a branch end with a question at all? (Only then must branches that cannot
        complete within max_steps still be explored.) `copies_unknown`:
        `_may_copy_unknown()`."""
        w = self.w
        if w.myself is None or w.domain.comm_action("question") is None:
            return False
        state = initial_state(w)
        if any(v == UNKNOWN for v in state.maps[w.myself].values()):
            return True
        return copies_unknown

    def _may_copy_unknown(self) -> bool:
        """Whether an effect, or a communication action used as a task, may copy a belief
        (perhaps unknown) into myself's state."""
        w = self.w
        found = False

        def visit(x: Any) -> None:
            nonlocal found
            if found:
                return
            if isinstance(x, BeliefLit) or (isinstance(x, AttrRef) and x.agent is not None):
                found = True
            elif dataclasses.is_dataclass(x) and not isinstance(x, type):
                for f in dataclasses.fields(x):
                    visit(getattr(x, f.name))
            elif isinstance(x, tuple):
                for y in x:
                    visit(y)
        for a in w.domain.actions:
            visit(a.effects)
        # a communication action used as a task may write myself's state (E(B).T = E(A).T)
        comm = {a.name for a in w.domain.actions if a.is_comm}
        tasks = [s.task for m in w.domain.methods for alt in m.alternatives for s in alt.subtasks]
        tasks += [s.task for s in (w.domain.problem.tasks if w.domain.problem else ())]
        return found or any(t in comm for t in tasks)

    def _objective_text(self, objective: tuple) -> str:
        return objective_text(zip(self.scorer.priorities, objective))

    def _best_text(self) -> str:
        if self.best is not None:
            return f"best plan objective {self._objective_text(self.best.objective)}"
        if self.best_question is not None:
            return f"best a question of cost {show_number(self.best_question.cost)}"
        return "no plan yet"

    def new_uid(self) -> int:
        return next(self._uid)

    def tick(self) -> None:
        self.nodes += 1
        if not self.nodes & 1023 and self.progress.quiet_for_long():
            self.progress.say(f"still searching: {self.nodes} nodes, {self._best_text()}")
        if self.deadline is not None and time.monotonic() > self.deadline:
            self.timed_out = True
            raise _Stop()

    # ----------------------------------------------------------------- the driver

    def run(self) -> PlanResult:
        t0 = time.monotonic()
        w = self.w
        problem = w.domain.problem
        tasks = problem.tasks if problem is not None else ()
        state = initial_state(w)
        self.state_sizes = {a: len(m) for a, m in state.maps.items()}
        old_limit = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old_limit, 20000))
        stopped = False
        try:
            for order in self.linearize(tasks, {}, state):                      # S13
                roots = tuple(Pending(self.new_uid(), None, s.task, args, 1, s.pos)
                              for s, args in order)
                self.search(roots, state, self.scorer.empty())
        except _Stop:
            stopped = True
        finally:
            sys.setrecursionlimit(old_limit)
        optimal = not stopped
        stats = {"solve_s": round(time.monotonic() - t0, 6), "nodes": self.nodes,
                 "dead_ends_kept": len(self.dead or ()), "dead_ends_reused": self.dead_hits}
        if self.best is not None:
            return build_plan(self, self.best, optimal, stats)
        if self.best_question is not None:
            return build_question(self, self.best_question, optimal, stats)
        return PlanResult(report="NO_PLAN", planner="procedural", optimal=optimal, stats=stats)

    # ----------------------------------------------------------------- one node

    def search(self, tasks: tuple[Pending, ...], state: State, prefix: Prefix) -> None:
        self.tick()
        if self.pruned(tasks, prefix):
            return
        if self.dead is None or not tasks:
            self.expand(tasks, state, prefix)
            return
        # A dead end: what follows a node depends only on the state, the task list (with
        # each task's depth, S17), the actions left under max_steps and, with interchangeable
        # objects, which of them are named. A node whose search found no plan (none
        # completed, none cut by the bound, so it was exhausted) has none with as many actions
        # left or fewer: it is not searched again. Where the objective is the actions' cost
        # alone, a node searched at cost c also bounds what follows it: every completion
        # was found or cut against a best plan no better than the best B now, so it costs at
        # least B - c; reached again at a cost c' >= c, nothing after it beats B. Skipping
        # such a subtree changes neither the first plan found nor the optimum (complete()
        # keeps the first of equal plans), only the nodes visited.
        # (the key is made only when there is something to look up or to keep: with social
        # rules nearly every node cuts by the bound, and then none is ever kept)
        left = self.options.max_steps - len(prefix.steps)
        key = None
        if self.dead:
            key = self.dead_key(tasks, state, prefix)
            seen = self.dead.get(key)
            if seen is not None and seen[0] >= left and prefix.cost >= seen[1]:
                self.dead_hits += 1
                return
        marks = (self.completions, self.bound_cuts)
        self.expand(tasks, state, prefix)
        if (self.completions, self.bound_cuts) == marks:
            entry = (left, -INF)
        elif self.additive:
            entry = (left, prefix.cost)
        else:
            return
        if key is None:
            key = self.dead_key(tasks, state, prefix)
        seen = self.dead.get(key)
        if seen is None and len(self.dead) < DEAD_ENDS_KEPT or \
                seen is not None and entry[0] >= seen[0] and entry[1] <= seen[1]:
            self.dead[key] = entry

    def dead_key(self, tasks: tuple[Pending, ...], state: State, prefix: Prefix) -> tuple:
        """What the search below a node depends on (search()). Once the reduction has
        found subtasks that commute, the state is projected onto the variables the tasks left (and the
        problem's goal) may read or write (procedural_commute.Summary): the other variables
        change nothing below the node, so tasks that commute are not searched again for each
        way the tasks before them were done."""
        names = tuple(t.key for t in tasks)
        relevant = self.relevant(names) if self.reducing else None
        if relevant is None:
            key = (state.key(self.state_sizes), names)
        else:
            maps = state.maps
            key = (tuple(maps[k][ea] for k, ea in relevant), names)
        if self.before:
            key += (self.named(tasks[0], tasks[1:], prefix) & self.members,)
        return key

    def relevant(self, names: tuple) -> Optional[tuple]:
        """The state variables (agent key, (E, a)) the tasks `names` (Pending.key) and the
        problem's goal may read or write, in a fixed order; None when one of the tasks
        cannot be analysed. Memoised per task list."""
        cache = self._relevant
        if names in cache:
            return cache[names]
        out: Optional[tuple] = None
        variables: set = set()
        goal = self.w.domain.problem.goal if self.w.domain.problem else None
        for name, args, _ in names:
            s = self.commute.summary((name, args))
            if s is None:
                break
            variables |= s.reads | s.writes
        else:
            if goal is not None:
                variables |= self.commute.condition_reads(goal)
            key = self.w.self_key
            out = tuple(sorted(((key if x is None else x), (e, a)) for x, e, a in variables))
        cache[names] = out
        return out

    def expand(self, tasks: tuple[Pending, ...], state: State, prefix: Prefix) -> None:
        """One node: the goal at the end, or the front task's decomposition or execution."""
        if not tasks:                                                          # S18
            goal = self.w.domain.problem.goal if self.w.domain.problem else None
            if self.holds(goal, {}, state):
                self.complete(prefix)
            return
        t, rest = tasks[0], tasks[1:]
        if t.name in self.w.methods:
            self.decompose(t, rest, state, prefix)
        elif t.name in self.w.actions:
            self.primitive(t, rest, state, prefix)
        else:
            raise HatpError(t.pos, f"unknown task '{t.name}'")

    def pruned(self, tasks: tuple[Pending, ...], prefix: Prefix) -> bool:
        """Branch and bound, with bounds that are valid for every completion of the branch."""
        if self.best is None and self.questions_possible:
            return False        # a branch that cannot complete may still end with a question
        need = sum(self.min_actions.get(t.name, 1) if t.name in self.w.methods else 1
                   for t in tasks)
        if len(prefix.steps) + need > self.options.max_steps:                    # S17
            return True
        if self.best is None:
            return False
        if self.scorer.bound(prefix, self.pending_cost(tasks)) >= self.best.objective:
            self.bound_cuts += 1
            return True
        return False

    def pending_cost(self, tasks: tuple[Pending, ...]) -> Number:
        """A lower bound on the cost of the tasks still in the list: each primitive task will
        be an action (costs are functions of the arguments, S24; one that cannot be evaluated
        counts 0 here, since the action may never be reached), each compound task at least
        its `min_cost`."""
        total: Number = 0
        for t in tasks:
            action = self.w.actions.get(t.name)
            if action is not None and len(t.args) == len(action.params):
                try:
                    total += self.cost(action, t.args)
                except HatpError:
                    pass
            elif t.name in self.min_cost:
                total += self.min_cost[t.name]
        return total

    def complete(self, prefix: Prefix) -> None:
        self.completions += 1
        objective, penalties = self.scorer.final(prefix)
        if self.best is None or objective < self.best.objective:
            self.best = _Best(objective, penalties, prefix)
            self.progress.say(f"better plan, objective {self._objective_text(objective)} "
                              f"after {self.nodes} nodes",
                              always=self.options.time_limit is not None)
        if self.options.first:
            raise _Stop()

    def offer_question(self, state: State, asked: Asked, task: tuple) -> None:
        """S11: the question plan, if the question action is mapped and applicable. task: the
        (name, args) of the task whose condition reads the variable, for the reason."""
        w = self.w
        name = w.domain.comm_action("question")
        if name is None:
            return
        action = self.comm_action_named(name, "question")
        args = (w.myself, asked.agent, asked.entity, AttrName(asked.attr))
        env = {p.name: v for p, v in zip(action.params, args)}
        if not self.holds(action.preconditions, env, state):
            return
        cost = self.cost(action, args)
        if self.best_question is None or cost < self.best_question.cost:
            self.best_question = _BestQuestion(cost, action, args, asked, task)
            if self.best is None:
                self.progress.say(f"better question, cost {show_number(cost)} after {self.nodes} "
                                  f"nodes", always=self.options.time_limit is not None)

    def comm_action_named(self, name: str, kind: str) -> Action:
        action = self.w.actions.get(name)
        if action is None or not action.is_comm or len(action.params) < 4:
            raise HatpError(self.w.domain.pos,
                            f"beliefManagement {kind}: '{name}' is not a communication action "
                            "with parameters (Agent, Agent, Entity, Attribute)")
        return action

    # ----------------------------------------------------------------- compound tasks (S14)

    def decompose(self, t: Pending, rest: tuple, state: State, prefix: Prefix) -> None:
        m: Method = self.w.methods[t.name]
        if len(t.args) != len(m.params):
            raise HatpError(t.pos, f"'{t.name}' takes {len(m.params)} arguments, "
                                   f"got {len(t.args)}")
        if t.depth > self.options.depth_bound:                                   # S17
            return
        env = {p.name: v for p, v in zip(m.params, t.args)}
        if m.goal is not None:
            r = self.ask(m.goal, env, state)
            if isinstance(r, Asked):
                self.offer_question(state, r, (t.name, t.args))
                return
            if r is NO_KNOWER:
                return
            if r:
                event = ("C", t.uid, t.parent, t.name, t.args, None, None)
                self.search(rest, state, self.scorer.compound(prefix, event))
                return
        # Two branches giving the same ground subtasks in the same order are the same branch
        # but for the alternative's index: the first found is kept (a later one could only tie),
        # e.g. with a SELECT whose variable the subtasks do not use.
        seen: set = set()
        for i, alt in enumerate(m.alternatives):
            r = self.ask(alt.preconditions, env, state)
            if isinstance(r, Asked):
                self.offer_question(state, r, (t.name, t.args))
                continue
            if r is not True:
                continue
            event = ("C", t.uid, t.parent, t.name, t.args, i, alt.name)
            after = self.scorer.compound(prefix, event)
            named = self.named(t, rest, prefix) if self.before and alt.bindings else None
            for env2 in self.bind(alt.bindings, env, state, named, alt.subtask_vars,
                                   (t.name, t.args)):
                for order in self.linearize(alt.subtasks, env2, state):
                    key = tuple((s.task, args) for s, args in order)
                    if key in seen:
                        continue
                    seen.add(key)
                    children = tuple(Pending(self.new_uid(), t.uid, s.task, args, t.depth + 1,
                                             s.pos)
                                     for s, args in order)
                    self.search(children + rest, state, after)

    def named(self, t: Pending, rest: tuple, prefix: Prefix) -> frozenset:
        """The objects named by a task put on the list so far on this branch: the tasks
        still on it and those done (compound events and steps)."""
        out = set(t.args)
        for p in rest:
            out.update(p.args)
        for e in prefix.events:
            out.update(e[4] if e[0] == "C" else prefix.steps[e[1]].args)
        return frozenset(a for a in out if isinstance(a, str))

    def bind(self, bindings: tuple, env: dict, state: State, named: Optional[frozenset] = None,
             svars: frozenset = frozenset(), task: tuple = ()) -> Iterator[dict]:
        """S14.2: every way of binding the variables, in order. With `named` (interchangeable
        objects): a SELECT giving a subtask a class member whose predecessor is not yet named
        is no branch; a member it gives is named for the later bindings."""
        if not bindings:
            yield env
            return
        b, rest = bindings[0], bindings[1:]
        candidates = self.w.objects_of(b.type)
        if b.mode == "select":
            gives = named is not None and b.var in svars
            for o in candidates:
                if gives and o in self.before and self.before[o] not in named:
                    continue
                env2 = {**env, b.var: o}
                r = self.ask(b.filter, env2, state)
                if isinstance(r, Asked):
                    self.offer_question(state, r, task)  # ends only this candidate's branch
                elif r is True:
                    yield from self.bind(rest, env2, state, named | {o} if gives else named, svars,
                                         task)
            return
        if b.mode == "selectordered":
            if b.order_fn is None:
                raise HatpError(b.pos, "SELECTORDERED needs an order function")
            keys = {o: self.costs.order_key(b.order_fn, {**env, b.var: o}) for o in candidates}
            candidates = tuple(sorted(candidates, key=lambda o: keys[o],
                                      reverse=(b.order_dir == ">")))   # stable for ties
        elif b.mode != "selectonce":
            raise HatpError(b.pos, f"unknown binding mode '{b.mode}'")
        for o in candidates:
            env2 = {**env, b.var: o}
            r = self.ask(b.filter, env2, state)
            if isinstance(r, Asked):
                self.offer_question(state, r, task)     # ends the branch
                return
            if r is NO_KNOWER:
                return
            if r:
                yield from self.bind(rest, env2, state, named, svars, task)
                return

    def linearize(self, subtasks: tuple[Subtask, ...], env: dict, state: State
                  ) -> Iterator[list[tuple[Subtask, tuple]]]:
        """Every order of the subtasks consistent with `>` (S13, S14.3); orders giving the same
        sequence of ground tasks are one branch (they give the same plans)."""
        ev = Evaluation(self.w, state)
        ground = []
        for s in subtasks:
            args = tuple(None if v is BOTTOM else v for v in (ev.term(a, env) for a in s.args))
            ground.append((s, args))
        ids = {s.id for s in subtasks}
        preds = {s.id: frozenset(k for k in s.after if k in ids) for s in subtasks}
        seen: set = set()
        if self.options.reduction and len(ground) > 1:
            free = self.commuting(ground, preds)
            if free is not None:
                yield from self.reduced(ground, preds, free, seen)
                return

        def rec(done: frozenset, order: list) -> Iterator[list]:
            if len(order) == len(ground):
                key = tuple((s.task, args) for s, args in order)
                if key not in seen:
                    seen.add(key)
                    yield list(order)
                return
            for s, args in ground:
                if s.id not in done and preds[s.id] <= done:
                    order.append((s, args))
                    yield from rec(done | {s.id}, order)
                    order.pop()
        yield from rec(frozenset(), [])

    def commuting(self, ground: list, preds: dict) -> Optional[tuple]:
        """The commuting pairs of a decomposition's subtasks (docs/semantics.md, "Commuting
        subtasks"), by position: for each position, the positions it commutes with, and the
        rank of each position in the order the representatives keep (`reduced`); None when
        no two commute. Subtasks that a `>` ordering relates, directly or
        transitively, never commute; a totally ordered list asks the analysis nothing.
        Memoised per list of ground subtasks and orderings."""
        n = len(ground)
        if all(ground[i - 1][0].id in preds[ground[i][0].id] for i in range(1, n)):
            return None                 # a chain in the order written: one linearization
        pos = {s.id: i for i, (s, _) in enumerate(ground)}
        key = (tuple((s.task, args) for s, args in ground),
               tuple(frozenset(pos[k] for k in preds[s.id]) for s, _ in ground))
        cache = self._commuting
        if key in cache:
            return cache[key]
        before = [set(p) for p in key[1]]           # transitive closure of the orderings
        changed = True
        while changed:
            changed = False
            for i in range(n):
                extra = set().union(*(before[k] for k in before[i])) - before[i]
                if extra:
                    before[i] |= extra
                    changed = True
        pairs = [(i, j) for i in range(n) for j in range(i + 1, n)
                 if i not in before[j] and j not in before[i]]
        out: Optional[tuple] = None
        if pairs:
            if self.commute is None:
                from .commute import CommuteAnalysis
                self.commute = CommuteAnalysis(self.w, self.scorer.rules, self.questions_possible,
                                               self.members)
            free = [set() for _ in range(n)]
            first: set = set()
            for i, j in pairs:
                rel = self.commute.relation(key[0][i], key[0][j])
                if rel is not None:
                    free[i].add(j)
                    free[j].add(i)
                    if rel == key[0][i]:
                        first.add(i)
                    elif rel == key[0][j]:
                        first.add(j)
            if any(free):
                # the order the representatives keep: a subtask that may ask a question before
                # one that commutes with it and cannot, else the order written
                rank = tuple((0 if i in first else 1, i) for i in range(n))
                out = (tuple(frozenset(f) for f in free), rank)
                self.reducing = True
        cache[key] = out
        return out

    def reduced(self, ground: list, preds: dict, relation: tuple, seen: set
                ) -> Iterator[list[tuple[Subtask, tuple]]]:
        """The linearizations with no adjacent commuting pair out of order (the
        representatives of docs/semantics.md; the order is `rank`: written order, but a
        subtask that may ask a question comes before one that commutes with it and cannot).
        Each class of orders equal up to swapping adjacent commuting subtasks keeps at least
        its least member; a swap that puts the asking subtask first loses no outcome (a
        question is then asked at least as early, every complete branch is kept), so from
        any order such swaps lead to a representative with every outcome it had.
        Only prefixes that some such linearization extends are followed (`viable`, memoised
        on the subtasks placed and the last one): no search starts on an order that cannot
        be completed."""
        n = len(ground)
        full = (1 << n) - 1
        pos = {s.id: i for i, (s, _) in enumerate(ground)}
        need = [sum(1 << pos[k] for k in preds[s.id]) for s, _ in ground]
        memo: dict = {}

        free, rank = relation

        def allowed(last: Optional[int], i: int) -> bool:
            return last is None or not (rank[i] < rank[last] and i in free[last])

        def possible(done: int, last: Optional[int]) -> bool:
            """A quick necessary test: after the last subtask placed, every subtask left can
            be reached through subtasks that may follow one another; at the start, every one
            but a first can follow some other."""
            left = [i for i in range(n) if not done >> i & 1]
            if last is None:
                orphans = sum(1 for z in left if not any(w != z and allowed(w, z) for w in left))
                return orphans <= 1
            reached = {last}
            todo = [last]
            while todo:
                u = todo.pop()
                for v in left:
                    if v not in reached and allowed(u, v):
                        reached.add(v)
                        todo.append(v)
            return len(reached) == len(left) + 1

        deadline = self.deadline

        def viable(done: int, last: Optional[int]) -> bool:
            if done == full:
                return True
            key = (done, last)
            hit = memo.get(key)
            if hit is None:
                if deadline is not None and time.monotonic() > deadline:
                    self.timed_out = True
                    raise _Stop()
                hit = possible(done, last) and any(
                    not done >> i & 1 and not need[i] & ~done and allowed(last, i)
                    and viable(done | 1 << i, i) for i in range(n))
                memo[key] = hit
            return hit

        def rec(done: int, last: Optional[int], order: list) -> Iterator[list]:
            if done == full:
                key = tuple((s.task, args) for s, args in order)
                if key not in seen:
                    seen.add(key)
                    yield list(order)
                return
            for i in range(n):
                if (not done >> i & 1 and not need[i] & ~done and allowed(last, i)
                        and viable(done | 1 << i, i)):
                    order.append(ground[i])
                    yield from rec(done | 1 << i, i, order)
                    order.pop()
        yield from rec(0, None, [])

    # ----------------------------------------------------------------- primitive tasks (S15)

    def primitive(self, t: Pending, rest: tuple, state: State, prefix: Prefix) -> None:
        w = self.w
        action: Action = w.actions[t.name]
        if len(t.args) != len(action.params):
            raise HatpError(t.pos, f"'{t.name}' takes {len(action.params)} arguments, "
                                   f"got {len(t.args)}")
        env = {p.name: v for p, v in zip(action.params, t.args)}
        participants = w.participants(action, t.args)
        belief = w.myself is not None and not action.is_comm
        while True:
            pre = Evaluation(w, state)               # the preconditions, once per state
            holds = pre.cond(action.preconditions, env)
            if belief:
                q = question_for(w, state, pre.reads, participants)              # S15.1
                if isinstance(q, Asked):
                    self.offer_question(state, q, (t.name, t.args))
                    return
                if q is NO_KNOWER:
                    return
                need = self.inconsistency(pre.reads, state, participants)        # S15.2
                if need is not None:
                    step_state = self.communicate(need, t, state, prefix)
                    if step_state is None:
                        return
                    state, prefix = step_state
                    self.tick()
                    if self.pruned((t,) + rest, prefix):
                        return
                    continue
            if not holds:                                                        # S15.3
                return
            r = self.exe.run(action, t.args, state, asking=belief, pre=pre)
            if isinstance(r, Asked):
                self.offer_question(state, r, (t.name, t.args))
                return
            if r is NO_KNOWER:
                return
            if len(prefix.steps) + 1 > self.options.max_steps:                   # S17
                return
            new_state, reads, writes = r
            step = Step(t.uid, t.parent, action, t.args, participants,
                        self.kind_of(action), self.cost(action, t.args),
                        self.duration(action, t.args), reads, writes)
            self.search(rest, new_state, self.scorer.append(prefix, step, new_state))
            return

    def kind_of(self, action: Action) -> Optional[str]:
        if not action.is_comm:
            return None
        return next((k for k, n in self.w.domain.belief_management if n == action.name), None)

    def inconsistency(self, reads: set, state: State, participants: tuple[str, ...]
                      ) -> Optional[tuple]:
        """S15.2: the first participant and variable (of those the preconditions read) whose
        belief differs from myself's: (kind, P, E, attribute or None for the whole entity,
        the attribute read)."""
        w = self.w
        variables = sorted(reads, key=w.state_var_key)
        for p in participants:
            if p == w.myself:
                continue
            for e, a in variables:
                theirs = state.get(p, e, a)
                if theirs == KNOWN:
                    continue
                if theirs == UNKNOWN:
                    whole = all(state.get(p, e, x) == UNKNOWN for x in w.attrs[e])
                    return ("information", p, e, None if whole else a, a)
                if not same(theirs, state.get(w.myself, e, a)):
                    return ("contradiction", p, e, a, a)
        return None

    def communicate(self, need: tuple, t: Pending, state: State, prefix: Prefix
                    ) -> Optional[tuple[State, Prefix]]:
        """Insert and execute one communication action before t (S15.2, S16)."""
        w = self.w
        kind, p, e, a, read = need
        name = w.domain.comm_action(kind)
        if name is None:
            return None                       # S15: the type is not mapped: no plan
        action = self.comm_action_named(name, kind)
        args = (w.myself, p, e, None if a is None else AttrName(a))
        env = {q.name: v for q, v in zip(action.params, args)}
        if not self.holds(action.preconditions, env, state):
            return None
        if len(prefix.steps) + 1 > self.options.max_steps:                       # S17
            return None
        new_state, reads, writes = self.exe.run(action, args, state, asking=False)
        step = Step(self.new_uid(), t.parent, action, args, w.participants(action, args),
                    kind, self.cost(action, args), self.duration(action, args), reads, writes,
                    self.reason_for(need, t, state))
        return new_state, self.scorer.append(prefix, step, new_state)

    def reason_for(self, need: tuple, t: Pending, state: State) -> Reason:
        """Why the communication action `need` (inconsistency()) goes before t, in the state
        before it (docs/output.md, "reason"); its action id is set when the plan is built."""
        kind, p, e, a, read = need
        me = self.w.myself
        return Reason(case=kind, action=None, action_name=t.name, action_parameters=tuple(t.args),
                      agent=p, entity=e, attribute=read, robot_value=state.get(me, e, read),
                      belief=UNKNOWN if kind == "information" else state.get(p, e, read),
                      whole_entity=a is None)


# =========================================================================== results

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


def build_plan(planner: Planner, best: _Best, optimal: bool, stats: dict) -> PlanResult:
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


def build_question(planner: Planner, q: _BestQuestion, optimal: bool, stats: dict) -> PlanResult:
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


def _question_reason(q: _BestQuestion) -> Reason:
    """The question's reason: myself does not know the variable a task's condition reads, the
    agent asked knows it; the task is not in a QUESTION result (action None)."""
    name, args = q.task
    return Reason(case="question", action=None, action_name=name, action_parameters=tuple(args),
                  agent=q.asked.agent, entity=q.asked.entity, attribute=q.asked.attr,
                  robot_value=UNKNOWN, belief=KNOWN)


def solve(domain: Domain, options: Optional[PlanOptions] = None) -> PlanResult:
    """Plan for the domain's problem: the optimal plan, a question, or NO_PLAN."""
    return Planner(domain, options or PlanOptions()).run()
