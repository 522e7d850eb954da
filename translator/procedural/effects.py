"""The executor of actions (docs/semantics.md S16, S19): `Executor.run` applies an action's
effects to a state and tells what the action reads and writes, or the question an IF of its
effects asks (S10).

Effects apply in the order written, each on the value left by the previous ones: `<<=` /
`=>>` change the current set (myself's current set for a plain target), so additions in a
FORALL accumulate; an undefined right-hand side is NULL (also as the element of `<<=`); a
target whose base is undefined writes nothing. The reads are those of every IF branch and
every FORALL object (S19). An IF inside the effects of a non-communication action asks only
when it is on the branch taken (the agent asked is chosen as for the action: participants
first); FORALL filters in effects never ask. A communication action has the implicit effect
E(B).T = E(A).T first (`implicit_comm_effect`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional, Union

from ..errors import HatpError
from ..model import (NOPOS, Action, Assign, AttrName, AttrRef, ForallEff, IfEff, SetAdd,
                    SetRemove, Value, Var)
from .evaluation import Asked, Evaluation, NoKnower, question_for
from .values import BOTTOM, same
from .world import State, StateWriter, World

Var3 = tuple[Optional[str], str, str]     # (None, E, a) myself's state "E.a"; (X, E, a) "E(X).a"


@dataclass
class _Write:
    agent: Optional[str]          # None: a plain target (myself and the participants)
    entity: str
    attr: str
    op: str                       # "=", "<<=", "=>>"
    value: Any


def implicit_comm_effect(action: Action) -> Assign:
    """The implicit effect of a communication action: E(B).T = E(A).T (S16)."""
    a, b, e, t = (p.name for p in action.params[:4])
    return Assign(target=AttrRef(Var(e), Var(t), Var(b)), value=AttrRef(Var(e), Var(t), Var(a)))


class Executor:
    """Executes an action in a state (S16) and tells what it reads and writes (S19)."""

    def __init__(self, w: World):
        self.w = w

    def run(self, action: Action, args: tuple[Value, ...], state: State, asking: bool,
            pre: Optional[Evaluation] = None
            ) -> Union[tuple[State, frozenset, frozenset], Asked, NoKnower]:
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
            effects = (implicit_comm_effect(action),) + tuple(effects)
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
             participants) -> Union[None, Asked, NoKnower]:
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

