"""Evaluating terms and conditions in a state (docs/semantics.md S4-S8), and the S10 test of
an evaluation that needed a question.

`eval_term` gives a term's value or BOT (S4: an undefined term); `holds` gives a condition's
two-valued truth and, with no short-circuit (S8), records in a Reads every state variable
and belief it read. `unknown_reads` and `question_problem` tell from those reads whether
myself would have had to ask (S10). Evaluation never changes a state."""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Optional

from ..errors import HatpError
from ..model import (KNOWN, UNKNOWN, And, AttrName, AttrRef, BeliefLit, BinOp, Call, Compare, Lit,
                     Member, Myself, Not, ObjRef, Or, Quant, Size, Var)
from .state import Model, State
from .values import BOT, is_number, same


@dataclass
class Reads:
    """What an evaluation read: myself-state variables (E, a) and belief reads (E, a, X)."""
    state: set = field(default_factory=set)
    beliefs: set = field(default_factory=set)


def attr_name(m: Model, attr: Any, env: dict) -> Any:
    """The attribute of an AttrRef: a name, None (an attribute variable bound to NULL), or BOT."""
    if isinstance(attr, str):
        return attr
    v = env.get(attr.name, BOT)
    if isinstance(v, AttrName):
        return v.name
    if v is None:
        return None
    if isinstance(v, str):
        return v
    return BOT


def eval_term(m: Model, t: Any, env: dict, st: State, rd: Reads) -> Any:
    if isinstance(t, Lit):
        return t.value
    if isinstance(t, BeliefLit):
        return t.value
    if isinstance(t, ObjRef):
        return t.name
    if isinstance(t, Myself):
        return m.me if m.me is not None else BOT
    if isinstance(t, Var):
        return env.get(t.name, BOT)
    if isinstance(t, AttrRef):
        base = eval_term(m, t.base, env, st, rd)
        agent = None
        if t.agent is not None:
            agent = eval_term(m, t.agent, env, st, rd)
            if agent is BOT or not (isinstance(agent, str) and agent in m.objects):
                return BOT
        if not (isinstance(base, str) and base in m.objects):
            return BOT
        a = attr_name(m, t.attr, env)
        if a is BOT:
            return BOT
        key = m.agent_key(agent)
        if a is None:           # every attribute read, no single value
            for at in m.attrs.get(base, ()):
                if key is None:
                    rd.state.add((base, at.name))
                else:
                    rd.beliefs.add((base, at.name, key))
            return BOT
        if not m.has_attr(base, a):
            return BOT
        if key is None:
            rd.state.add((base, a))
        else:
            rd.beliefs.add((base, a, key))
        return st.get(key, base, a)
    if isinstance(t, Size):
        v = eval_term(m, t.ref, env, st, rd)
        return len(v) if isinstance(v, frozenset) else BOT
    if isinstance(t, BinOp):
        a = eval_term(m, t.left, env, st, rd)
        b = eval_term(m, t.right, env, st, rd)
        if not (is_number(a) and is_number(b)):
            return BOT
        if t.op == "+":
            return a + b
        if t.op == "-":
            return a - b
        if t.op == "*":
            return a * b
        if b == 0:
            return BOT
        r = Fraction(a) / Fraction(b)
        return int(r) if r.denominator == 1 else r
    if isinstance(t, Call):
        args = [eval_term(m, x, env, st, rd) for x in t.args]
        if any(x is BOT for x in args):
            return BOT
        try:
            return m.costs.value(Call(t.name, tuple(Var(f"_{i}") for i in range(len(args))), t.pos),
                                 {f"_{i}": v for i, v in enumerate(args)})
        except HatpError:
            return BOT
    return BOT


def holds(m: Model, c: Any, env: dict, st: State, rd: Reads) -> bool:
    """Two-valued truth of a condition; reads everything (no short-circuit, S8)."""
    if isinstance(c, And):
        res = [holds(m, x, env, st, rd) for x in c.items]
        return all(res)
    if isinstance(c, Or):
        res = [holds(m, x, env, st, rd) for x in c.items]
        return any(res)
    if isinstance(c, Not):
        return not holds(m, c.item, env, st, rd)
    if isinstance(c, Quant):
        results = []
        for o in m.d.objects_of(c.type):
            e2 = dict(env)
            e2[c.var] = o.name
            f = holds(m, c.filter, e2, st, rd)
            b = holds(m, c.body, e2, st, rd)
            results.append((f, b))
        if c.kind == "forall":
            return all(b for f, b in results if f)
        return any(f and b for f, b in results)
    if isinstance(c, Compare):
        lv = eval_term(m, c.left, env, st, rd)
        rv = eval_term(m, c.right, env, st, rd)
        if lv is BOT or rv is BOT:
            return False
        if isinstance(c.left, BeliefLit) or isinstance(c.right, BeliefLit):
            special, other = (lv, rv) if isinstance(c.left, BeliefLit) else (rv, lv)
            if c.op == "==":
                return other is special
            if c.op == "!=":
                return other is not special
            return False
        if lv is UNKNOWN or lv is KNOWN or rv is UNKNOWN or rv is KNOWN:
            return False
        if c.op == "==":
            return same(lv, rv)
        if c.op == "!=":
            return not same(lv, rv)
        if not (is_number(lv) and is_number(rv)):
            return False
        return {"<": lv < rv, "<=": lv <= rv, ">": lv > rv, ">=": lv >= rv}.get(c.op, False)
    if isinstance(c, Member):
        v = eval_term(m, c.elem, env, st, rd)
        s = eval_term(m, c.set_ref, env, st, rd)
        if v is BOT or not isinstance(s, frozenset):
            return False
        inside = any(same(v, x) for x in s)
        return (not inside) if c.negated else inside
    raise ValueError(f"not a condition: {c!r}")


def unknown_reads(m: Model, st: State, rd: Reads) -> list:
    """S10: the variables read whose myself-value is UNKNOWN, in canonical order (S9)."""
    return sorted((v for v in rd.state if st.get(None, *v) is UNKNOWN), key=m.var_key)


def question_problem(m: Model, st: State, rd: Reads, what: str) -> Optional[str]:
    """The S10 message when an asking evaluation read an unknown variable, else None."""
    if m.me is None:
        return None
    unk = unknown_reads(m, st, rd)
    if not unk:
        return None
    for v in unk:
        if not any(st.get(x, *v) is KNOWN for x in m.others):
            return (f"{what} reads {v[0]}.{v[1]}, unknown to {m.me} and known by nobody "
                    f"(S10: this branch has no plan)")
    v = unk[0]
    knower = next(x for x in m.d.agents if x != m.me and st.get(x, *v) is KNOWN)
    return (f"{what} reads {v[0]}.{v[1]}, unknown to {m.me} (known by {knower}): "
            f"a question was needed (S10)")
