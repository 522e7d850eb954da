"""Terms and conditions evaluated in a state, with what they read (docs/semantics.md S4-S10).

`Evaluation` is two-valued and evaluates every part of a condition (no short-circuit), so
that its reads are complete (S8, S19). `question_for` applies S10 to those reads: nothing to
ask, no agent knows (NO_KNOWER: no plan on the branch), or the question to ask and whom.
Reading chosen where docs/semantics.md leaves room (S6): `v in s` / `v not in s` are false
when the set is UNKNOWN or KNOWN (or not a set); an UNKNOWN element is just a value that is
not in the set. An attribute E's type lacks, reached through an Entity-typed value, is ⊥
(S4)."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Union

from ..errors import HatpError
from ..model import (KNOWN, NOPOS, UNKNOWN, And, AttrName, AttrRef, BeliefLit, BinOp, Call,
                    Compare, Lit, Member, Myself, Not, ObjRef, Or, Quant, Size, Value, Var)
from .values import BOTTOM, is_number, num, same
from .world import State, World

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


class NoKnower:
    __repr__ = lambda self: "NO_KNOWER"


NO_KNOWER = NoKnower()      # S10: a variable myself does not know and nobody knows: no plan


def question_for(w: World, state: State, reads: set[tuple[str, str]],
                 participants: tuple[str, ...] = ()) -> Union[None, Asked, NoKnower]:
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

