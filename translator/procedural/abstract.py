"""Abstract evaluation for the independence analysis (commute.py): the values a term may take in
any state, and every state or belief variable a term, condition or effect may read or write.

An over-approximation of every state: a value read from the state may be any object of the
attribute's type (so a chain `A.holding.isAt` reads `isAt` of every such object), a FORALL
ranges over every object whatever its filter, both IF branches count. Variables are (None, E,
a) for myself's state and (X, E, a) for X's belief, as in docs/semantics.md S19. A term it
does not follow raises Opaque: the task it belongs to commutes with nothing."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional

from ..model import (ENTITY, KNOWN, UNKNOWN, And, Assign, AttrName, AttrRef, BeliefLit, BinOp,
                    Call, Compare, ForallEff, IfEff, Lit, Member, Myself, Not, ObjRef, Or, Quant,
                    SetAdd, SetRemove, Size, Var)


class _Top:
    """Any value (a number, a string, ...): the analysis does not follow it."""
    __repr__ = lambda self: "TOP"


TOP = _Top()


class Opaque(Exception):
    """The network cannot be analysed: the task commutes with nothing."""


@dataclass
class Direct:
    """What one ground task does itself, without its descendants."""
    reads: set
    writes: set
    acts: set                       # ground actions (name, args)
    agents: set
    children: set                   # ground tasks (name, args)
    names_members: bool = False     # a binding may name an interchangeable object


class AbstractEvaluator:
    """The abstract evaluation over one planner's World `w`, memoised per attribute type."""

    def __init__(self, w):
        self.w = w
        self._types: dict[tuple, Any] = {}

    def _plain_values(self, t, env) -> Optional[frozenset]:
        """The values of a variable, object, literal or `myself`; None for another term."""
        tt = type(t)
        if tt is Var:
            if t.name not in env:
                raise Opaque()
            return env[t.name]
        if tt is ObjRef:
            return frozenset((t.name,))
        if tt is Lit or tt is BeliefLit:
            return frozenset((t.value,))
        if tt is Myself:
            return frozenset((self.w.myself,))
        return None

    def simple_term(self, t, env) -> frozenset:
        """The values a subtask argument may take (Linearizer.linearize evaluates them)."""
        values = self._plain_values(t, env)
        if values is None:
            raise Opaque()         # a state-dependent argument: not followed
        return values


    def effects(self, effects, env, d: Direct, others: tuple) -> None:
        for eff in effects:
            if isinstance(eff, (Assign, SetAdd, SetRemove)):
                self._write(eff, env, d, others)
            elif isinstance(eff, IfEff):
                self.cond(eff.cond, env, d.reads)
                self.effects(eff.then, env, d, others)
                self.effects(eff.otherwise, env, d, others)
            elif isinstance(eff, ForallEff):
                env2 = {**env, eff.var: frozenset(self.w.objects_of(eff.type))}
                self.cond(eff.filter, env2, d.reads)
                self.effects(eff.body, env2, d, others)
            else:
                raise Opaque()

    def _write(self, eff, env, d: Direct, others: tuple) -> None:
        w = self.w
        target: AttrRef = eff.target
        bases = self.term(target.base, env, d.reads)
        agents = self.agents(target, env, d.reads)
        attrs = self.attrs(target.attr, env, d.reads)
        self.term(eff.value, self.each_attribute(target, bases, env), d.reads)
        for e in self.entities(bases):
            names = w.attrs[e] if attrs is TOP or None in attrs else \
                [a for a in attrs if isinstance(a, str)]
            for a in names:
                if (e, a) not in w.attr_index:
                    continue
                for x in agents:
                    if x is None:                   # myself's state and the participants'
                        d.writes.add((None, e, a))
                        if w.myself is not None:
                            d.writes.update((p, e, a) for p in others)
                    else:
                        d.writes.add((x, e, a))

    def each_attribute(self, target: AttrRef, bases, env) -> dict:
        """The environment for a write's right-hand side: an Attribute variable in the target
        may also name each attribute of the entity (bound to NULL, the effect applies once per
        attribute with the variable bound to it, S16)."""
        if not isinstance(target.attr, Var) or target.attr.name not in env:
            return env
        names = {AttrName(a) for e in self.entities(bases) for a in self.w.attrs[e]}
        return {**env, target.attr.name: env[target.attr.name] | names}

    def entities(self, vals) -> tuple:
        w = self.w
        if vals is TOP:
            return tuple(w.obj_type)
        return tuple(v for v in vals if isinstance(v, str) and v in w.obj_type)

    def agents(self, ref: AttrRef, env, reads: set) -> tuple:
        """The agent keys a reference may address: None for myself's state, else an agent."""
        w = self.w
        if ref.agent is None:
            return (None,)
        vals = self.term(ref.agent, env, reads)
        if w.myself is None:
            return (None,)                                   # S3: one shared state
        cands = w.agents if vals is TOP else tuple(v for v in vals if v in w.agent_set)
        return tuple(dict.fromkeys(None if x == w.myself else x for x in cands))

    def attrs(self, attr, env, reads: set):
        """Attribute names a reference may address: a tuple (None: every attribute, for an
        Attribute variable bound to NULL) or TOP."""
        if isinstance(attr, str):
            return (attr,)
        vals = self.term(attr, env, reads)
        if vals is TOP:
            return TOP
        out = []
        for v in vals:
            if isinstance(v, AttrName):
                out.append(v.name)
            elif v is None:
                out.append(None)
        return tuple(out)

    def term(self, t, env, reads: set):
        """The values a term may take (a frozenset, or TOP), adding what it may read."""
        tt = type(t)
        if tt is AttrRef:
            return self.ref(t, env, reads)
        values = self._plain_values(t, env)
        if values is not None:
            return values
        if tt is Size:
            self.ref(t.ref, env, reads)
            return TOP
        if tt is BinOp:
            self.term(t.left, env, reads)
            self.term(t.right, env, reads)
            return TOP
        if tt is Call:
            return TOP
        raise Opaque()

    def ref(self, ref: AttrRef, env, reads: set):
        w = self.w
        bases = self.term(ref.base, env, reads)
        agents = self.agents(ref, env, reads)
        attrs = self.attrs(ref.attr, env, reads)
        values: set = set()
        top = False
        for e in self.entities(bases):
            names = w.attrs[e] if attrs is TOP else [a for a in attrs if isinstance(a, str)]
            for a in names:
                if (e, a) not in w.attr_index:
                    continue
                for x in agents:
                    reads.add((x, e, a))
                vt = self._value_type(e, a)
                if vt is TOP:
                    top = True
                else:
                    values |= vt
        return TOP if top else frozenset(values)

    def _value_type(self, e: str, a: str):
        """The values (e, a) may hold: objects of its type, NULL, unknown, known; TOP for a
        primitive type."""
        hit = self._types.get((e, a))
        if hit is None:
            w = self.w
            attr = w.domain.attribute(w.obj_type[e], a)
            if attr is None or attr.value_type in ("string", "bool", "int", "number"):
                hit = TOP
            else:
                vt = attr.value_type
                objs = w.objects_of(vt) if vt != ENTITY else tuple(w.obj_type)
                hit = frozenset(objs) | {None, UNKNOWN, KNOWN}
            self._types[(e, a)] = hit
        return hit

    def cond(self, c, env, reads: set) -> None:
        tc = type(c)
        if tc is And:
            for i in c.items:
                self.cond(i, env, reads)
        elif tc is Compare:
            self.term(c.left, env, reads)
            self.term(c.right, env, reads)
        elif tc is Or:
            for i in c.items:
                self.cond(i, env, reads)
        elif tc is Not:
            self.cond(c.item, env, reads)
        elif tc is Member:
            self.term(c.elem, env, reads)
            self.term(c.set_ref, env, reads)
        elif tc is Quant:
            env2 = {**env, c.var: frozenset(self.w.objects_of(c.type))}
            self.cond(c.filter, env2, reads)
            self.cond(c.body, env2, reads)
        else:
            raise Opaque()

