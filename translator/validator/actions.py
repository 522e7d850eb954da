"""Executing an action (docs/semantics.md S15, S16) and the communication S15 requires first.

`execute` applies an action's effects to a copy of the state, every right-hand side
evaluated in the state before and the writes applied in the order written (S16), and
records what it read and wrote (the variables the causal links of S19 are made of).
`required_communication` finds the first disagreement S15 step 2 resolves before an action
(participants first, then variables in S9 order). `participants` and `actor` name an
action's agents as S15 and S19 count them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from ..model import KNOWN, UNKNOWN, Action, Assign, AttrName, ForallEff, IfEff, SetAdd, Var
from .evaluate import Reads, attr_name, eval_term, holds, question_problem
from .state import Model, State
from .values import BOT, same, show_value


@dataclass
class Executed:
    """One action executed: the states around it and what it read and wrote (S19)."""
    before: State
    after: State
    pre_reads: Reads
    reads: set          # variables (E, a, X|None)
    writes: set
    if_question: Optional[str] = None
    if_reads: Optional[Reads] = None     # the reads of the IF condition that needed it


def participants(action: Action, args: tuple) -> list:
    out = []
    for i in action.participant_indexes:
        if i < len(args) and isinstance(args[i], str) and args[i] not in out:
            out.append(args[i])
    return out


def actor(action: Action, args: tuple) -> Optional[str]:
    ps = action.participant_indexes
    return args[ps[0]] if ps and ps[0] < len(args) else None


def execute(m: Model, st: State, action: Action, args: tuple, asking: bool = False) -> Executed:
    """S16: every right-hand side in the state before, effects applied in order."""
    env = {p.name: a for p, a in zip(action.params, args)}
    parts = [p for p in participants(action, args) if m.agent_key(p) is not None]
    pre = Reads()
    holds(m, action.preconditions, env, st, pre)
    eff = Reads()                   # reads of effects, every branch and object (S19)
    ifq: list = []
    writes_list: list = []          # (key, e, a, op, value)

    def visit(effects, env, live: bool):
        for ef in effects:
            if isinstance(ef, IfEff):
                crd = Reads()
                c = holds(m, ef.cond, env, st, crd)
                eff.state |= crd.state
                eff.beliefs |= crd.beliefs
                if live and asking and not action.is_comm:
                    q = question_problem(m, st, crd, f"an IF condition of {action.name}")
                    if q:
                        ifq.append((q, crd))
                visit(ef.then, env, live and c)
                visit(ef.otherwise, env, live and not c)
            elif isinstance(ef, ForallEff):
                for o in m.d.objects_of(ef.type):
                    e2 = dict(env)
                    e2[ef.var] = o.name
                    f = holds(m, ef.filter, e2, st, eff)
                    visit(ef.body, e2, live and f)
            else:
                target = ef.target
                base = eval_term(m, target.base, env, st, eff)
                agent = None
                if target.agent is not None:
                    agent = eval_term(m, target.agent, env, st, eff)
                a = attr_name(m, target.attr, env)
                ok = isinstance(base, str) and base in m.objects and a is not BOT and \
                    (target.agent is None or (isinstance(agent, str) and agent in m.objects))
                attrs = [a]
                if ok and a is None:
                    attrs = [at.name for at in m.attrs.get(base, ())]
                for an in attrs:
                    e2 = env
                    if a is None and isinstance(target.attr, Var):
                        e2 = dict(env)
                        e2[target.attr.name] = AttrName(an)
                    val = eval_term(m, ef.value, e2, st, eff)
                    if not live or not ok or not m.has_attr(base, an):
                        continue
                    if val is BOT:
                        val = None
                    op = "=" if isinstance(ef, Assign) else ("+" if isinstance(ef, SetAdd) else "-")
                    key = m.agent_key(agent)
                    if key is None:
                        for k in [None] + parts:
                            writes_list.append((k, base, an, op, val, None))
                    else:
                        writes_list.append((key, base, an, op, val, key))

    if action.is_comm and len(args) >= 4 and m.me is not None:
        a_, b_, e_, t_ = args[0], args[1], args[2], args[3]
        tnames = [at.name for at in m.attrs.get(e_, ())] if t_ is None else \
            [t_.name if isinstance(t_, AttrName) else str(t_)]
        for tn in tnames:
            if not m.has_attr(e_, tn):
                continue
            eff.state.add((e_, tn))
            src = st.get(m.agent_key(a_), e_, tn)
            kb = m.agent_key(b_)
            writes_list.append((kb, e_, tn, "=", src, kb))
    visit(action.effects, env, True)

    after = st.copy()
    writes = set()
    for k, e, a, op, val, belief_key in writes_list:
        writes.add((e, a, k))
        if op == "=":
            after.set(k, e, a, val)
        else:
            # each write on the value the writes before it left (a FORALL of additions
            # accumulates; `<<= H; =>> R` on one set does both): myself's set for a plain
            # target, X's set for a belief target (UNKNOWN counts as empty)
            old = after.get(belief_key, e, a)
            old = old if isinstance(old, frozenset) else frozenset()
            new = old | {val} if op == "+" else frozenset(x for x in old if not same(x, val))
            after.set(k, e, a, new)

    reads = {(e, a, None) for e, a in pre.state | eff.state}
    reads |= {(e, a, x) for e, a, x in pre.beliefs | eff.beliefs}
    if not action.is_comm:
        for p in parts:
            for e, a in pre.state:
                reads.add((e, a, p))
    return Executed(st, after, pre, reads, writes, ifq[0][0] if ifq else None, ifq[0][1] if ifq else None)


def required_communication(m: Model, st: State, action: Action, args: tuple, pre: Reads):
    """S15 step 2: the first inconsistency (participants first, then variables in S9 order),
    as (kind, P, E, attribute-or-None, reason) or None."""
    if m.me is None or action.is_comm:
        return None
    for p in participants(action, args):
        if p == m.me or m.agent_key(p) is None:
            continue
        for v in sorted(pre.state, key=m.var_key):
            mine = st.get(None, *v)
            theirs = st.get(p, *v)
            if theirs is KNOWN:
                continue
            if theirs is UNKNOWN:
                e = v[0]
                if all(st.get(p, e, at.name) is UNKNOWN for at in m.attrs.get(e, ())):
                    return ("information", p, e, None, f"{p} knows nothing about {e}")
                return ("information", p, e, AttrName(v[1]), f"{p} does not know {e}.{v[1]}")
            if not same(mine, theirs):
                return ("contradiction", p, v[0], AttrName(v[1]),
                        f"{p} believes {v[0]}.{v[1]} = {show_value(theirs)}, "
                        f"{m.me}: {show_value(mine)}")
    return None
