"""Replaying a plan: the third, independent implementation of docs/semantics.md (S1..S26).

The validator imports neither planner. It rebuilds the states from the model, walks the
decomposition tree of a PlanResult exactly as `Tree_develop` would have produced it, and checks
every decision the planners had to take. A disagreement between it and a planner is a bug in
one of the three.

`validate(domain, result, options) -> list[str]` returns an empty list for a valid result, else
one message per problem, each saying where ("step 3 Pick(HERAKLES, BLACK_TAPE): ...",
"task 9 Fetch(JIDO, TAPE): ...", "objective: ...").

What is checked for an OK result:
  * the tree: task ids canonical (primitives 1..n in step order, compounds n+1.. in pre-order),
    every task used once, the primitive leaves in tree order are the sequential plan;
  * the roots are the problem's tasks in an order respecting their `>` orderings (S13);
  * each compound (S14): a goal that holds forces the goal skip and a skip needs a goal that
    holds; the method index names an alternative whose preconditions hold; bindings are legal
    (SELECT: the candidate satisfies the filter; SELECTONCE / SELECTORDERED: the first candidate
    in declaration / order-function order); the children are the subtasks, arguments bound as
    above, in an order respecting `>` (communication children excepted); depth bound (S17);
  * each primitive (S15): the communication actions before it are exactly those S15 inserts, in
    order, each of the Table 1 type (name from beliefManagement, `communication` label,
    parameters (myself, P, E, attribute|NULL)); their preconditions hold; then the participants
    agree with myself on every variable the action's preconditions read, and the preconditions
    hold; cost, duration, agents and step number are the model's;
  * no question was needed (S10) by any condition evaluated along the way;
  * effects (S16) give the states; the problem goal holds at the end (S18); steps bound (S17);
  * the objective recomputed (S19-S22) equals the reported one field by field: cost, every
    penalty, objective vector, begin/end of each action, makespan, streams, causal links.

What is checked for a QUESTION result: the single task is the question action mapped in
beliefManagement, labelled "question", with parameters (myself, Q, E, a); `question` names the
same Q, E, a; cost, duration, penalties (none), objective ([[1, cost]]), schedule and streams of
the one action (S11). Then a branch search (BranchSearch: every branch of S13-S18, no objective)
checks that some branch ends with exactly this question (S10: the first unknown variable, Q
chosen as S10 says, the question's preconditions holding in the state reached), that no branch
ends with a cheaper question, and that no branch is a complete plan (a plan is always preferred).
The search is bounded (SEARCH_BUDGET nodes); when the budget runs out, what it found still
counts, and the rest falls back to the initial state: myself's value of E.a unknown, Q's known.

A NO_PLAN result must hold no tasks; when it claims optimality (`optimal`, i.e. no time limit
cut the search) the same branch search checks that no branch is a complete plan and none ends
with a question (that would be a QUESTION result). Not checked: that an OK plan is optimal.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Callable, Iterable, Optional, Union

from ..costs import CostEvaluator
from ..errors import HatpError
from ..model import (AGENT, Pos, ATTRIBUTE, PRIMITIVE_TYPES, KNOWN, UNKNOWN, Action, And, Assign, AttrName, AttrRef,
                    BeliefLit, BinOp, Call, Compare, Domain, EffortBalancing, ForallEff, IfEff,
                    IntricateLinks, Lit, Member, Method, Myself, Not, ObjRef, Or, Quant, SetAdd,
                    SetRemove, Size, StrVal, Subtask, UndesirableSequence, UndesirableState,
                    Value, Var, WastedTime)
from ..options import PlanOptions
from ..plan import Compound, HugeNumber, Link, NonFinite, PlanResult, Primitive, Question, Reason

COMM_KINDS = ("information", "contradiction", "question")
SEARCH_BUDGET = 50000   # nodes of the branch search that checks QUESTION and NO_PLAN results


# =========================================================================== values

class _Bot:
    """The undefined value of S4 (written ⊥)."""

    def __repr__(self) -> str:
        return "⊥"


BOT = _Bot()


def is_number(v: Any) -> bool:
    return isinstance(v, (int, Fraction)) and not isinstance(v, bool)


def same(a: Any, b: Any) -> bool:
    """Structural equality (S5): bool is not a number, a string is not an entity name."""
    if isinstance(a, bool) or isinstance(b, bool):
        return isinstance(a, bool) and isinstance(b, bool) and a == b
    if isinstance(a, frozenset) and isinstance(b, frozenset):
        return len(a) == len(b) and all(any(same(x, y) for y in b) for x in a)
    if type(a) is not type(b) and not (is_number(a) and is_number(b)):
        return False
    return a == b


def num_eq(a: Any, b: Any) -> bool:
    try:
        if isinstance(a, float) or isinstance(b, float):
            return abs(float(a) - float(b)) < 1e-9
        return Fraction(a) == Fraction(b)
    except (TypeError, ValueError):
        return False


def show_value(v: Any) -> str:
    if v is None:
        return "NULL"
    if isinstance(v, frozenset):
        return "{" + ", ".join(sorted(show_value(x) for x in v)) + "}"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, Fraction):
        return str(float(v)) if v.denominator != 1 else str(v.numerator)
    return str(v)


def show_call(name: str, params: Iterable[Any]) -> str:
    return f"{name}(" + ", ".join(show_value(p) for p in params) + ")"


def show_var(var: tuple) -> str:
    e, a, x = var
    return f"{e}.{a}" if x is None else f"{e}({x}).{a}"


# =========================================================================== states (S1, S2)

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


# =========================================================================== evaluation (S4-S8)

@dataclass
class Reads:
    """What an evaluation read: myself-state variables (E, a) and belief reads (E, a, X)."""
    state: set = field(default_factory=set)
    beliefs: set = field(default_factory=set)


def _attr_name(m: Model, attr: Any, env: dict) -> Any:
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
        a = _attr_name(m, t.attr, env)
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


# =========================================================================== actions (S15, S16, S19)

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
                a = _attr_name(m, target.attr, env)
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


def expected_reason(m: Model, st: State, action: Action, args: tuple, pre: Reads,
                    action_id: Optional[int]) -> Optional[Reason]:
    """The reason (docs/output.md, "reason") of the communication action S15 step 2 inserts
    before `action` in state `st`, recomputed from the beliefs: the first participant and
    variable read whose belief differs from myself's; None when they all agree."""
    if m.me is None or action.is_comm:
        return None
    for p in participants(action, args):
        if p == m.me or m.agent_key(p) is None:
            continue
        for e, a in sorted(pre.state, key=m.var_key):
            mine, theirs = st.get(None, e, a), st.get(p, e, a)
            if theirs is KNOWN:
                continue
            if theirs is UNKNOWN:
                whole = all(st.get(p, e, at.name) is UNKNOWN for at in m.attrs.get(e, ()))
                return Reason("information", action_id, action.name, tuple(args), p, e, a,
                              mine, UNKNOWN, whole)
            if not same(mine, theirs):
                return Reason("contradiction", action_id, action.name, tuple(args), p, e, a,
                              mine, theirs, False)
    return None


_REASON_FIELDS = ("case", "action", "action_name", "action_parameters", "agent", "entity",
                  "attribute", "robot_value", "belief", "whole_entity")


def reason_difference(want: Reason, got: Optional[Reason], fields=_REASON_FIELDS) -> Optional[str]:
    """None when `got` is `want` in the given fields, else the difference as text."""
    if got is None:
        return "no reason"
    for f in fields:
        w, g = getattr(want, f), getattr(got, f)
        if f == "action_parameters":
            ok = len(w) == len(g) and all(same(x, y) for x, y in zip(w, g))
        elif f in ("robot_value", "belief"):
            ok = same(w, g) and (w is UNKNOWN) == (g is UNKNOWN) and (w is KNOWN) == (g is KNOWN)
        else:
            ok = w == g
        if not ok:
            shown = (lambda v: show_call("", v)[1:-1]) if f == "action_parameters" else show_value
            return f"reason {f} is {shown(g)}, recomputed {shown(w)}"
    return None


# =========================================================================== objective (S19-S22)

@dataclass
class Derived:
    links: dict                 # (i, j) -> set of variables (1-based step numbers)
    begin: list
    end: list
    makespan: Any
    streams: dict               # agent -> [step numbers]
    cost: Any
    penalties: dict             # rule name -> value
    objective: list             # [(priority, value)], highest first
    explain: list               # (name, priority, value, explanation)


def derive(m: Model, steps: list, options: PlanOptions) -> Derived:
    """steps: list of (action, args, Executed, cost, (lo, hi)) in plan order."""
    n = len(steps)
    parts = [set(participants(a, args)) for a, args, _, _, _ in steps]
    actors = [actor(a, args) for a, args, _, _, _ in steps]
    links: dict = {}
    last_writer: dict = {}
    for j, (_, _, ex, _, _) in enumerate(steps):
        for v in ex.reads:
            if v in last_writer:
                links.setdefault((last_writer[v], j), set()).add(v)
        for v in ex.writes:
            last_writer[v] = j
    begin, end = [], []
    for j in range(n):
        b = 0
        for i in range(j):
            ex_i, ex_j = steps[i][2], steps[j][2]
            if parts[i] & parts[j] or (i, j) in links or ex_j.writes & (ex_i.reads | ex_i.writes):
                b = max(b, end[i])
        begin.append(b)
        end.append(b + steps[j][4][1])
    makespan = max(end) if end else 0
    streams = {}
    for ag in m.d.agents:
        ids = [j + 1 for j in range(n) if ag in parts[j]]
        streams[ag] = ids
    cost = sum((s[3] for s in steps), 0)
    penalties: dict = {}
    explain: list = []
    by_prio: dict = {1: cost}
    for rule in m.d.social_rules:
        if rule.name in options.disabled_rules:
            continue
        if isinstance(rule, UndesirableState):
            count = 0
            for _, _, ex, _, _ in steps:
                if holds(m, rule.cond, {}, ex.after, Reads()):
                    count += 1
            val = rule.penalty * count
            text = f"undesirableState: {count} state(s) where it holds x penalty {show_value(rule.penalty)}"
        elif isinstance(rule, UndesirableSequence):
            names_comm = any(getattr(m.d.action(ps.action), "is_comm", False) for ps in rule.pattern)
            seq = [(a.name, args) for a, args, _, _, _ in steps if names_comm or not a.is_comm]
            count = 0
            k = len(rule.pattern)
            for i in range(len(seq) - k + 1) if k else []:
                if _pattern_matches(m, rule.pattern, seq[i:i + k]):
                    count += 1
            val = rule.penalty * count
            text = f"undesirableSequence: {count} occurrence(s) x penalty {show_value(rule.penalty)}"
        elif isinstance(rule, EffortBalancing):
            effort = {ag: 0 for ag in rule.agents}
            for (a, args, _, c, _), act in zip(steps, actors):
                if act in effort:
                    effort[act] += c
            total = sum((abs(effort[x] - effort[y]) for x, y in itertools.combinations(rule.agents, 2)), 0)
            val = rule.weight * total
            text = ("effortBalancing: efforts " + ", ".join(f"{ag} {show_value(effort[ag])}" for ag in rule.agents)
                    + f"; sum of pairwise differences {show_value(total)} x weight {show_value(rule.weight)}")
        elif isinstance(rule, WastedTime):
            total = 0
            parts_text = []
            for ag in rule.agents:
                ids = [j for j in range(n) if ag in parts[j]]
                idle = 0
                if ids:
                    idle = end[ids[-1]] - begin[ids[0]] - sum((steps[j][4][1] for j in ids), 0)
                total += idle
                parts_text.append(f"{ag} idle {show_value(idle)}")
            val = rule.weight * total
            text = f"wastedTime: {', '.join(parts_text)} x weight {show_value(rule.weight)}"
        elif isinstance(rule, IntricateLinks):
            count = sum(1 for (i, j) in links if actors[i] != actors[j])
            val = rule.weight * count
            text = f"intricateLinks: {count} causal link(s) between different actors x weight {show_value(rule.weight)}"
        else:
            continue
        val = _norm(val)
        penalties[rule.name] = _norm(penalties.get(rule.name, 0) + val)
        by_prio[rule.priority] = by_prio.get(rule.priority, 0) + val
        explain.append((rule.name, rule.priority, val, text))
    objective = [(p, _norm(by_prio[p])) for p in sorted(by_prio, reverse=True)]
    return Derived(links, begin, end, makespan, streams, _norm(cost), penalties, objective, explain)


def _norm(x: Any) -> Any:
    if isinstance(x, Fraction) and x.denominator == 1:
        return int(x)
    return x


def _pattern_matches(m: Model, pattern, window) -> bool:
    binding: dict = {}
    for ps, (name, args) in zip(pattern, window):
        if ps.action != name or len(ps.args) != len(args):
            return False
        for t, v in zip(ps.args, args):
            if isinstance(t, Var):
                if t.name in binding:
                    if not same(binding[t.name], v):
                        return False
                else:
                    binding[t.name] = v
            else:
                c = eval_term(m, t, {}, None, Reads()) if isinstance(t, (Lit, ObjRef, Myself)) else BOT
                if c is BOT or not same(c, v):
                    return False
    return True


# =========================================================================== sequential replay

def simulate(domain: Domain, result: PlanResult, model: Optional[Model] = None) -> list:
    """Replay the sequential plan alone (no tree, no checks): [(action, args, Executed, cost,
    duration)]. Raises KeyError for an action the domain does not have."""
    m = model or Model(domain)
    st = m.initial_state()
    out = []
    for p in result.primitives:
        a = domain.action(p.name)
        if a is None:
            raise KeyError(p.name)
        args = tuple(p.parameters)
        ex = execute(m, st, a, args)
        out.append((a, args, ex, m.costs.cost(a, args), m.costs.duration(a, args)))
        st = ex.after
    return out


def objective_explanation(domain: Domain, result: PlanResult, options: PlanOptions = PlanOptions()):
    """(name, priority, value, explanation) per social rule, recomputed from the plan; [] if the
    plan cannot be replayed on this domain."""
    try:
        return derive(Model(domain), simulate(domain, result), options).explain
    except (KeyError, HatpError, ValueError, TypeError):
        return []


# =========================================================================== branch search

class _Stop(Exception):
    pass


class BranchSearch:
    """An exhaustive depth-first walk of the branches of S13-S18 (no objective, no pruning),
    used to check what a QUESTION or NO_PLAN result claims: whether some branch is a complete
    plan, and which questions (S10, S11) the branches end with. `budget` bounds the nodes; when
    it runs out `exhausted` stays False and only what was found is definitive."""

    def __init__(self, domain: Domain, options: PlanOptions, budget: int = 50000, model=None):
        self.d = domain
        self.o = options
        self.m = model or Model(domain)
        self.budget = budget
        self.nodes = 0
        self.plan: Optional[list] = None         # the first complete plan found (labels)
        self.questions: dict = {}                # (Q, E, a) -> cost of the question action
        self.askers: dict = {}                   # (Q, E, a) -> {(task name, args)} asking it
        self.exhausted = False
        self.trace: list = []

    def run(self) -> "BranchSearch":
        prob = self.d.problem
        if prob is None:
            return self
        st = self.m.initial_state()
        specs = [(s, s.task, self._args(s.args, {}, st)) for s in prob.tasks]
        try:
            for lin in linearizations(specs):
                self.go(tuple((name, args, 1) for _, name, args in lin), st, 0)
            self.exhausted = True
        except _Stop:
            pass
        return self

    def _args(self, terms, env, st) -> tuple:
        out = []
        for t in terms:
            v = eval_term(self.m, t, env, st, Reads())
            out.append(None if v is BOT else v)
        return tuple(out)

    def ended(self, rd: Reads, st: State, action: Optional[Action] = None, args: tuple = (),
              task: Optional[tuple] = None) -> bool:
        """S10: True when the branch ends here (a question, recorded with the task (name,
        args) whose condition asks it, or no plan)."""
        m = self.m
        if m.me is None:
            return False
        unk = unknown_reads(m, st, rd)
        if not unk:
            return False
        if any(not any(st.get(x, *v) is KNOWN for x in m.others) for v in unk):
            return True
        v = unk[0]
        q = None
        if action is not None:
            q = next((p for p in participants(action, args)
                      if p != m.me and m.agent_key(p) is not None and st.get(p, *v) is KNOWN), None)
        if q is None:
            q = next(x for x in self.d.agents if x != m.me and st.get(x, *v) is KNOWN)
        name = self.d.comm_action("question")
        qa = self.d.action(name) if name else None
        if qa is None:
            return True
        qargs = (m.me, q, v[0], AttrName(v[1]))
        qenv = {p.name: a for p, a in zip(qa.params, qargs)}
        if holds(m, qa.preconditions, qenv, st, Reads()):
            cost = m.costs.cost(qa, qargs)
            key = (q, v[0], v[1])
            self.questions[key] = min(cost, self.questions.get(key, cost))
            if task is None and action is not None:
                task = (action.name, tuple(args))
            if task is not None:
                self.askers.setdefault(key, set()).add((task[0], tuple(task[1])))
        return True

    def tick(self) -> None:
        self.nodes += 1
        if self.nodes > self.budget:
            raise _Stop()

    def go(self, tasks: tuple, st: State, nsteps: int) -> None:
        self.tick()
        if not tasks:
            goal = self.d.problem.goal if self.d.problem else None
            if goal is None or holds(self.m, goal, {}, st, Reads()):
                self.plan = list(self.trace)
                raise _Stop()
            return
        (name, args, depth), rest = tasks[0], tasks[1:]
        meth = self.d.method(name)
        if meth is not None:
            self.compound(meth, args, depth, rest, st, nsteps)
            return
        a = self.d.action(name)
        if a is None or a.is_comm:
            return
        self.primitive(a, args, rest, st, nsteps)

    def compound(self, meth: Method, args, depth, rest, st, nsteps) -> None:
        if depth > self.o.depth_bound or len(args) != len(meth.params):
            return
        env = {p.name: v for p, v in zip(meth.params, args)}
        if meth.goal is not None:
            rd = Reads()
            g = holds(self.m, meth.goal, env, st, rd)
            if self.ended(rd, st, task=(meth.name, args)):
                return
            if g:
                self.go(rest, st, nsteps)
                return
        for alt in meth.alternatives:
            rd = Reads()
            ok = holds(self.m, alt.preconditions, env, st, rd)
            if self.ended(rd, st, task=(meth.name, args)) or not ok:
                continue
            for env2 in self.bindings(alt, env, st, 0, (meth.name, args)):
                specs = [(s, s.task, self._args(s.args, env2, st)) for s in alt.subtasks]
                for lin in linearizations(specs):
                    self.go(tuple((n, a, depth + 1) for _, n, a in lin) + rest, st, nsteps)

    def bindings(self, alt, env, st, i, task=None):
        if i == len(alt.bindings):
            yield env
            return
        b = alt.bindings[i]
        cands = [o.name for o in self.d.objects_of(b.type)]
        if b.mode == "selectordered" and b.order_fn is not None:
            keyed = [(self.m.costs.order_key(b.order_fn, {**env, b.var: o}), o) for o in cands]
            keyed.sort(key=lambda x: x[0], reverse=(b.order_dir == ">"))
            cands = [o for _, o in keyed]
        for o in cands:
            e2 = {**env, b.var: o}
            rd = Reads()
            ok = holds(self.m, b.filter, e2, st, rd)
            if self.ended(rd, st, task=task):
                if b.mode == "select":
                    continue
                return
            if ok:
                yield from self.bindings(alt, e2, st, i + 1, task)
                if b.mode != "select":
                    return

    def primitive(self, a: Action, args, rest, st, nsteps) -> None:
        env = {p.name: v for p, v in zip(a.params, args)}
        mark = len(self.trace)
        try:
            while True:
                rd = Reads()
                holds(self.m, a.preconditions, env, st, rd)
                if self.ended(rd, st, a, args):
                    return
                need = required_communication(self.m, st, a, args, rd)
                if need is None:
                    break
                kind, who, ent, attr, _ = need
                cname = self.d.comm_action(kind)
                ca = self.d.action(cname) if cname else None
                if ca is None or nsteps + 1 > self.o.max_steps:
                    return
                cargs = (self.m.me, who, ent, attr)
                if not holds(self.m, ca.preconditions, {p.name: v for p, v in zip(ca.params, cargs)}, st, Reads()):
                    return
                st = execute(self.m, st, ca, cargs).after
                nsteps += 1
                self.trace.append(f"[{kind}] " + show_call(cname, cargs))
            if not holds(self.m, a.preconditions, env, st, Reads()) or nsteps + 1 > self.o.max_steps:
                return
            ex = execute(self.m, st, a, args, asking=True)
            if ex.if_reads is not None:
                self.ended(ex.if_reads, st, a, args)
                return
            self.trace.append(show_call(a.name, args))
            self.go(rest, ex.after, nsteps + 1)
        finally:
            del self.trace[mark:]


def linearizations(specs: list):
    """Every order of the subtasks consistent with their `>` orderings (S13, S14.3)."""
    ids = {s[0].id for s in specs}

    def rec(done: set, left: list):
        if not left:
            yield []
            return
        for i, sp in enumerate(left):
            if all(k in done or k not in ids for k in sp[0].after):
                for tail in rec(done | {sp[0].id}, left[:i] + left[i + 1:]):
                    yield [sp] + tail

    yield from rec(set(), list(specs))


# =========================================================================== tree replay

class _Fatal(Exception):
    pass


class _Replay:
    def __init__(self, domain: Domain, result: PlanResult, options: PlanOptions):
        self.d = domain
        self.r = result
        self.o = options
        self.m = Model(domain)
        self.errors: list[str] = []
        self.st = self.m.initial_state()
        self.steps: list = []            # (action, args, Executed, cost, duration)
        self.next_step = 0
        self.prims = {p.id: p for p in result.primitives}
        self.comps = {c.id: c for c in result.compounds}

    # ---- helpers
    def err(self, msg: str) -> None:
        self.errors.append(msg)

    def fatal(self, msg: str) -> None:
        raise _Fatal(msg)

    def node_text(self, nid: int) -> str:
        if nid in self.prims:
            p = self.prims[nid]
            label = f"[{p.communication}] " if p.communication else ""
            return f"step {p.step} {label}{show_call(p.name, p.parameters)}"
        if nid in self.comps:
            c = self.comps[nid]
            return f"task {nid} {show_call(c.name, c.parameters)}"
        return f"task {nid} (no such task)"

    def eval_args(self, terms, env) -> tuple:
        out = []
        for t in terms:
            v = eval_term(self.m, t, env, self.st, Reads())
            out.append(None if v is BOT else v)
        return tuple(out)

    def is_comm_node(self, nid: int) -> bool:
        p = self.prims.get(nid)
        if p is None:
            return False
        a = self.d.action(p.name)
        return bool(p.communication) or (a is not None and a.is_comm)

    # ---- structure
    def check_structure(self) -> None:
        n = len(self.r.primitives)
        for k, p in enumerate(self.r.primitives, 1):
            if p.step != k:
                self.err(f"step {k} {show_call(p.name, p.parameters)}: its step field is {p.step}")
            if p.id != k:
                self.err(f"step {k} {show_call(p.name, p.parameters)}: id {p.id}, canonical id is {k}")
        if n > self.o.max_steps:
            self.err(f"the plan has {n} steps, more than max_steps = {self.o.max_steps} (S17)")
        seen: set = set()
        order: list = []
        leaves: list = []

        def walk(nid: int):
            if nid in seen:
                self.fatal(f"{self.node_text(nid)} is used more than once in the tree")
            seen.add(nid)
            if nid in self.prims:
                leaves.append(nid)
                return
            if nid not in self.comps:
                self.fatal(f"task {nid} is referenced but not in the result")
            order.append(nid)
            for ch in self.comps[nid].children:
                walk(ch)

        for rid in self.r.root:
            walk(rid)
        unused = [t for t in list(self.prims) + list(self.comps) if t not in seen]
        if unused:
            self.fatal("tasks not in the tree: " + ", ".join(self.node_text(t) for t in unused))
        if leaves != [p.id for p in self.r.primitives]:
            self.fatal("the primitive leaves in tree order are not the sequential plan: tree order "
                       + " ".join(map(str, leaves)) + ", steps " + " ".join(str(p.id) for p in self.r.primitives))
        canon = list(range(n + 1, n + 1 + len(order)))
        if order != canon:
            self.err(f"compound ids are not canonical (pre-order {order}, expected {canon})")

    # ---- task lists
    def units(self, ids: list, where: str) -> list:
        """[(comm ids before, node id)]; trailing communication is extra."""
        out, pending = [], []
        for nid in ids:
            if self.is_comm_node(nid):
                pending.append(nid)
            else:
                out.append((pending, nid))
                pending = []
        if pending:
            self.fatal(f"{self.node_text(pending[0])}: extra communication in {where}: "
                       "it is not followed by the action it would be inserted for")
        for comms, nid in out:
            if comms and nid not in self.prims:
                self.fatal(f"{self.node_text(comms[0])}: extra communication in {where}: it comes "
                           f"before {self.node_text(nid)}, a compound task")
        return out

    def match(self, units: list, specs: list, where: str) -> None:
        """specs: [(Subtask, name, args)]. The non-communication nodes must be the subtasks, in an
        order respecting `>`."""
        nodes = [nid for _, nid in units]

        def name_args(nid):
            t = self.prims.get(nid) or self.comps.get(nid)
            return t.name, tuple(t.parameters)

        def fits(nid, spec):
            name, args = name_args(nid)
            return name == spec[1] and len(args) == len(spec[2]) and all(same(x, y) for x, y in zip(args, spec[2]))

        ids = {s[0].id: i for i, s in enumerate(specs)}

        def search(i, used, ordered):
            if i == len(nodes):
                return True
            for j, spec in enumerate(specs):
                if used[j] or not fits(nodes[i], spec):
                    continue
                if ordered and any(k in ids and not used[ids[k]] for k in spec[0].after):
                    continue
                used[j] = True
                if search(i + 1, used, ordered):
                    return True
                used[j] = False
            return False

        if len(nodes) == len(specs) and search(0, [False] * len(specs), True):
            return
        want = ", ".join(show_call(s[1], s[2]) for s in specs)
        got = ", ".join(show_call(*name_args(n)) for n in nodes)
        if len(nodes) == len(specs) and search(0, [False] * len(specs), False):
            self.fatal(f"{where}: violated ordering: the children {got} do not respect the `>` "
                       f"orderings of the subtasks {want}")
        self.fatal(f"{where}: the children [{got}] are not the subtasks [{want}]")

    def run_list(self, ids: list, specs: list, depth: int, where: str) -> None:
        us = self.units(ids, where)
        self.match(us, specs, where)
        for comms, nid in us:
            if nid in self.prims:
                self.primitive(comms, nid)
            else:
                self.compound(nid, depth)

    # ---- compound tasks (S14)
    def ask(self, cond, env, what) -> bool:
        rd = Reads()
        ok = holds(self.m, cond, env, self.st, rd)
        q = question_problem(self.m, self.st, rd, what)
        if q:
            self.fatal(q)
        return ok

    def compound(self, nid: int, depth: int) -> None:
        c = self.comps[nid]
        where = self.node_text(nid)
        meth = self.d.method(c.name)
        if meth is None:
            self.fatal(f"{where}: no method {c.name} in the domain")
        if len(c.parameters) != len(meth.params):
            self.fatal(f"{where}: {len(c.parameters)} parameters, method {c.name} has {len(meth.params)}")
        if depth > self.o.depth_bound:      # S17: before the goal too (S14 step 1 is decomposing)
            self.fatal(f"{where}: decomposed at depth {depth} > max_depth {self.o.depth_bound} (S17)")
        env = {p.name: v for p, v in zip(meth.params, c.parameters)}
        if meth.goal is not None:
            g = self.ask(meth.goal, env, f"{where}: the goal")
            if g:
                if c.method is not None or c.children:
                    self.fatal(f"{where}: its goal holds, so the task must be skipped (no method, no children)")
                return
        if c.method is None:
            self.fatal(f"{where}: goal-skipped, but " + ("its goal does not hold" if meth.goal is not None
                                                          else "the method has no goal"))
        idx = c.method
        if not isinstance(idx, int) or not (0 <= idx < len(meth.alternatives)):
            self.fatal(f"{where}: method index {idx} out of range ({len(meth.alternatives)} alternatives)")
        alt = meth.alternatives[idx]
        if alt.name is not None and c.method_name is not None and alt.name != c.method_name:
            self.err(f"{where}: method_name {c.method_name} but alternative {idx} is {alt.name}")
        where = f"{where} (alternative {idx})"
        if not self.ask(alt.preconditions, env, f"{where}: the preconditions"):
            self.fatal(f"{where}: wrong method: the alternative's preconditions do not hold")
        # bindings: every legal choice is tried until the children match
        errors: list = []

        def bind(i, env):
            if i == len(alt.bindings):
                specs = [(s, s.task, self.eval_args(s.args, env)) for s in alt.subtasks]
                try:
                    self.match(self.units(list(c.children), where), specs, where)
                except _Fatal as exc:
                    errors.append(str(exc))
                    return None
                return specs
            b = alt.bindings[i]
            cands = list(self.d.objects_of(b.type))
            if b.mode == "selectordered" and b.order_fn is not None:
                keyed = []
                for o in cands:
                    e2 = dict(env)
                    e2[b.var] = o.name
                    try:
                        keyed.append((self.m.costs.order_key(b.order_fn, e2), o))
                    except HatpError as exc:
                        self.fatal(f"{where}: order function: {exc.message}")
                keyed.sort(key=lambda x: x[0], reverse=(b.order_dir == ">"))
                cands = [o for _, o in keyed]
            tried = False
            held: list = []
            for o in cands:
                e2 = dict(env)
                e2[b.var] = o.name
                rd = Reads()
                ok = holds(self.m, b.filter, e2, self.st, rd)
                q = question_problem(self.m, self.st, rd, f"{where}: the filter of {b.var} = {o.name}")
                if b.mode == "select":
                    if q or not ok:
                        if q:
                            errors.append(q)
                        continue
                    tried = True
                    held.append(o.name)
                    res = bind(i + 1, e2)
                    if res is not None:
                        return res
                    continue
                if q:
                    self.fatal(q)
                if ok:
                    tried = True
                    res = bind(i + 1, e2)
                    if res is None and errors:
                        errors.append(f"{where}: {b.mode.upper()} must take the first candidate "
                                      f"{b.var} = {o.name}")
                    return res
            if not tried:
                errors.append(f"{where}: binding {b.var}: no candidate satisfies the filter")
            elif b.mode == "select":
                errors.append(f"{where}: no SELECT candidate for {b.var} (of {', '.join(held)}) "
                              "gives these children")
            return None

        specs = bind(0, env)
        if specs is None:
            firsts = [e for e in errors if "first candidate" in e]
            selects = [e for e in errors if "no SELECT candidate" in e]
            if firsts:
                self.fatal(firsts[-1] + "; " + errors[0])
            if selects:
                self.fatal(selects[-1] + "; " + errors[0])
            self.fatal(errors[-1] if errors else f"{where}: no binding gives these children")
        self.run_list(list(c.children), specs, depth + 1, where)

    # ---- primitive tasks (S15)
    def check_prim_fields(self, p: Primitive, a: Action, args: tuple):
        where = self.node_text(p.id)
        cost = self.m.costs.cost(a, args)
        dur = self.m.costs.duration(a, args)
        if not num_eq(p.cost, cost):
            self.err(f"{where}: wrong cost {show_value(p.cost)}, the model gives {show_value(cost)}")
        if not (num_eq(p.duration[0], dur[0]) and num_eq(p.duration[1], dur[1])):
            self.err(f"{where}: wrong duration {list(map(show_value, p.duration))}, "
                     f"the model gives {list(map(show_value, dur))}")
        parts = participants(a, args)
        got = []
        for x in p.agents:
            if x not in got:
                got.append(x)
        if got != parts:
            self.err(f"{where}: agents {list(p.agents)}, the participants are {parts}")
        for prm, v in zip(a.params, args):
            if prm.type == ATTRIBUTE:
                if not (v is None or isinstance(v, AttrName)):
                    self.err(f"{where}: parameter {prm.name} is not an attribute name")
            elif prm.type in PRIMITIVE_TYPES:
                continue
            elif not isinstance(v, str) or v not in self.m.objects or \
                    not self.d.is_subtype(self.m.objects[v].type, prm.type):
                self.err(f"{where}: parameter {prm.name} = {show_value(v)} is not a {prm.type}")
        return cost, dur

    def check_reason(self, p: Primitive, want: Optional[Reason], fields=_REASON_FIELDS) -> None:
        """A communication action's reason must be the one recomputed (docs/output.md)."""
        if want is None:
            return
        diff = reason_difference(want, p.reason, fields)
        if diff:
            self.err(f"{self.node_text(p.id)}: wrong reason: {diff}")

    def question_reason(self, p: Primitive, q: str, e: str, attr: str,
                        askers: Optional[set] = None) -> None:
        """The question's reason: myself does not know e.attr, q knows it, and the task named
        is one whose condition asks it on some branch (`askers`, from the branch search when it
        was exhaustive; else a task of the domain). Which one, of the branches that end with
        this question, is the planner's choice."""
        r = p.reason
        want = Reason("question", None, "", (), q, e, attr, UNKNOWN, KNOWN)
        self.check_reason(p, want, tuple(f for f in _REASON_FIELDS
                                         if f not in ("action_name", "action_parameters")))
        if r is None:
            return
        named = show_call(r.action_name, r.action_parameters)
        task = self.d.action(r.action_name) or self.d.method(r.action_name)
        if task is None or len(task.params) != len(r.action_parameters):
            self.err(f"{self.node_text(p.id)}: wrong reason: no task {named} in the domain")
        elif askers is not None and not any(
                n == r.action_name and len(a) == len(r.action_parameters)
                and all(same(x, y) for x, y in zip(a, r.action_parameters)) for n, a in askers):
            self.err(f"{self.node_text(p.id)}: wrong reason: no branch asks this question at "
                     f"{named} (it is asked at "
                     + ", ".join(sorted(show_call(n, a) for n, a in askers)) + ")")

    def take_step(self, nid: int) -> Primitive:
        p = self.prims[nid]
        if self.next_step >= len(self.r.primitives) or self.r.primitives[self.next_step].id != nid:
            self.fatal(f"{self.node_text(nid)}: reached out of step order")
        self.next_step += 1
        return p

    def primitive(self, comms: list, nid: int) -> None:
        p = self.prims[nid]
        where = self.node_text(nid)
        a = self.d.action(p.name)
        if a is None:
            self.fatal(f"{where}: no action {p.name} in the domain")
        if a.is_comm:
            self.fatal(f"{where}: a communication action used as a subtask")
        if p.communication:
            self.err(f"{where}: labelled {p.communication} but it is not a communication action")
        if p.reason is not None:
            self.err(f"{where}: a reason, but it is not a communication action")
        args = tuple(p.parameters)
        if len(args) != len(a.params):
            self.fatal(f"{where}: {len(args)} parameters, {a.name} has {len(a.params)}")
        env = {q.name: v for q, v in zip(a.params, args)}
        pending = list(comms)
        while True:
            rd = Reads()
            holds(self.m, a.preconditions, env, self.st, rd)
            q = question_problem(self.m, self.st, rd, f"{where}: the preconditions")
            if q:
                self.fatal(q)
            need = required_communication(self.m, self.st, a, args, rd)
            if need is None:
                break
            kind, who, ent, attr, reason = need
            name = self.d.comm_action(kind)
            want = (self.m.me, who, ent, attr)
            want_text = f"[{kind}] {show_call(name or '<unmapped ' + kind + '>', want)} ({reason})"
            if name is None:
                self.fatal(f"{where}: needs {want_text} but no {kind} action is mapped in beliefManagement")
            if not pending:
                self.fatal(f"{where}: missing communication: it needs {want_text} first")
            cid = pending.pop(0)
            cp = self.take_step(cid)
            cwhere = self.node_text(cid)
            if cp.name != name or cp.communication != kind:
                self.fatal(f"{cwhere}: wrong type: expected {want_text}")
            cargs = tuple(cp.parameters)
            if len(cargs) != 4 or not all(same(x, y) for x, y in zip(cargs, want)):
                self.fatal(f"{cwhere}: wrong parameters: expected {want_text}")
            ca = self.d.action(name)
            if ca is None:
                self.fatal(f"{cwhere}: no action {name} in the domain")
            cenv = {q.name: v for q, v in zip(ca.params, cargs)}
            if not holds(self.m, ca.preconditions, cenv, self.st, Reads()):
                self.fatal(f"{cwhere}: precondition fails")
            cost, dur = self.check_prim_fields(cp, ca, cargs)
            self.check_reason(cp, expected_reason(self.m, self.st, a, args, rd, nid))
            ex = execute(self.m, self.st, ca, cargs)
            self.steps.append((ca, cargs, ex, cost, dur))
            self.st = ex.after
        if pending:
            self.fatal(f"{self.node_text(pending[0])}: extra communication: {where} needs no "
                       "(further) communication (participants already agree)")
        self.take_step(nid)
        if not holds(self.m, a.preconditions, env, self.st, Reads()):
            self.fatal(f"{where}: precondition fails")
        cost, dur = self.check_prim_fields(p, a, args)
        ex = execute(self.m, self.st, a, args, asking=True)
        if ex.if_question:
            self.fatal(f"{where}: {ex.if_question}")
        self.steps.append((a, args, ex, cost, dur))
        self.st = ex.after

    # ---- the whole plan
    def run_ok(self) -> None:
        self.check_structure()
        prob = self.d.problem
        if prob is None:
            self.fatal("the domain has no problem (no root tasks) to check the plan against")
        specs = [(s, s.task, self.eval_args(s.args, {})) for s in prob.tasks]
        self.run_list(list(self.r.root), specs, 1, "the root tasks")
        if self.next_step != len(self.r.primitives):
            self.fatal(f"only {self.next_step} of {len(self.r.primitives)} steps were reached")
        if prob.goal is not None and not holds(self.m, prob.goal, {}, self.st, Reads()):
            self.err("the problem goal does not hold in the final state (S18)")
        self.check_objective()

    def check_objective(self) -> None:
        r = self.r
        dv = derive(self.m, self.steps, self.o)
        if not num_eq(r.cost, dv.cost):
            self.err(f"objective: wrong cost {show_value(r.cost)}, recomputed {show_value(dv.cost)}")
        for name in sorted(set(r.penalties) | set(dv.penalties)):
            if name not in dv.penalties:
                self.err(f"objective: penalty {name} reported but no such active rule")
            elif name not in r.penalties:
                self.err(f"objective: penalty {name} = {show_value(dv.penalties[name])} missing")
            elif not num_eq(r.penalties[name], dv.penalties[name]):
                self.err(f"objective: wrong penalty {name} = {show_value(r.penalties[name])}, "
                         f"recomputed {show_value(dv.penalties[name])}")
        got = [(p, v) for p, v in r.objective]
        if len(got) != len(dv.objective) or any(p1 != p2 or not num_eq(v1, v2)
                                                for (p1, v1), (p2, v2) in zip(got, dv.objective)):
            self.err(f"objective: wrong objective {[[p, show_value(v)] for p, v in got]}, "
                     f"recomputed {[[p, show_value(v)] for p, v in dv.objective]}")
        for k, p in enumerate(r.primitives):
            if k >= len(dv.begin):
                break
            if not (num_eq(p.begin, dv.begin[k]) and num_eq(p.end, dv.end[k])):
                self.err(f"{self.node_text(p.id)}: scheduled {show_value(p.begin)}-{show_value(p.end)}, "
                         f"recomputed {show_value(dv.begin[k])}-{show_value(dv.end[k])} (S21)")
        if not num_eq(r.makespan, dv.makespan):
            self.err(f"objective: wrong makespan {show_value(r.makespan)}, recomputed {show_value(dv.makespan)}")
        ids = [p.id for p in r.primitives]
        for ag in sorted(set(r.streams) | set(dv.streams)):
            want = [ids[j - 1] for j in dv.streams.get(ag, [])]
            if list(r.streams.get(ag, [])) != want:
                self.err(f"streams: {ag} is {list(r.streams.get(ag, []))}, recomputed {want}")
        want_links = {(ids[i], ids[j]): {show_var(v) for v in vs} for (i, j), vs in dv.links.items()}
        got_links: dict = {}
        for l in r.links:
            if l.kind != "causal":
                continue
            if (l.source, l.target) in got_links:
                self.err(f"links: {l.source} -> {l.target} listed twice")
            got_links[(l.source, l.target)] = set(l.variables)
        for key in sorted(set(want_links) | set(got_links)):
            if key not in want_links:
                self.err(f"links: {key[0]} -> {key[1]} is not a causal link (S20)")
            elif key not in got_links:
                self.err(f"links: causal link {key[0]} -> {key[1]} missing "
                         f"({', '.join(sorted(want_links[key]))})")
            elif got_links[key] != want_links[key]:
                self.err(f"links: {key[0]} -> {key[1]} carries {sorted(got_links[key])}, "
                         f"recomputed {sorted(want_links[key])}")

    def run_question(self) -> None:
        r = self.r
        if len(r.primitives) != 1 or r.compounds:
            self.fatal(f"a QUESTION result must hold exactly one task, the question action "
                       f"(it has {len(r.primitives)} primitive and {len(r.compounds)} compound tasks)")
        p = r.primitives[0]
        where = self.node_text(p.id)
        name = self.d.comm_action("question")
        if self.m.me is None:
            self.fatal("a QUESTION result but no agent is myself (S3: no question is ever asked)")
        if name is None:
            self.fatal("a QUESTION result but no question action is mapped in beliefManagement")
        if p.name != name or p.communication != "question":
            self.fatal(f"{where}: the question must be [question] {name}(...)")
        if r.root != [p.id]:
            self.err(f"root is {r.root}, the question action {p.id} must be the only root")
        if p.id != 1 or p.step != 1:
            self.err(f"{where}: id {p.id} / step {p.step}, expected 1 / 1")
        args = tuple(p.parameters)
        a = self.d.action(name)
        if a is None:
            self.fatal(f"{where}: no action {name} in the domain")
        if len(args) != 4:
            self.fatal(f"{where}: a question has 4 parameters (myself, Q, E, attribute)")
        me, q, e, t = args
        if me != self.m.me:
            self.err(f"{where}: the first parameter must be myself ({self.m.me})")
        attr = t.name if isinstance(t, AttrName) else None
        if attr is None or not self.m.has_attr(e, attr):
            self.fatal(f"{where}: {show_value(e)}.{show_value(t)} is not a state variable")
        if q not in self.m.others:
            self.fatal(f"{where}: {show_value(q)} is not another agent")
        if r.question is None or (r.question.agent, r.question.entity, r.question.attribute) != (q, e, attr):
            self.err(f"question field {r.question} does not match the action ({q}, {e}, {attr})")
        search = BranchSearch(self.d, self.o, SEARCH_BUDGET, self.m).run()
        if search.plan is not None:
            self.err("a complete plan exists, and a complete plan is always preferred to a question "
                     "(S11): " + "; ".join(search.plan))
        cost_q = self.m.costs.cost(a, args)
        cheaper = sorted((c, k) for k, c in search.questions.items() if c < cost_q)
        if cheaper:
            c, (kq, ke, ka) = cheaper[0]
            self.err(f"{where}: a cheaper question ends another branch: ask {kq} about {ke}.{ka} "
                     f"(cost {show_value(c)}) (S11)")
        if (q, e, attr) in search.questions:
            pass                            # reached by a branch: right by construction
        elif search.exhausted:
            self.err(f"{where}: no branch ends with this question (S10: the branches ask "
                     + (", ".join(f"{k[0]} about {k[1]}.{k[2]}" for k in search.questions) or "nothing")
                     + ")")
        else:                               # search budget spent: the initial state only
            if self.st.get(None, e, attr) is not UNKNOWN:
                self.err(f"{where}: {self.m.me} knows {e}.{attr} initially "
                         f"({show_value(self.st.get(None, e, attr))}): no question about it")
            if self.st.get(q, e, attr) is not KNOWN:
                self.err(f"{where}: {q} is not known to know {e}.{attr} initially "
                         f"({show_value(self.st.get(q, e, attr))})")
        cost, dur = self.check_prim_fields(p, a, args)
        self.question_reason(p, q, e, attr, search.askers.get((q, e, attr)) if search.exhausted else None)
        if not num_eq(r.cost, cost):
            self.err(f"objective: wrong cost {show_value(r.cost)}, the question costs {show_value(cost)}")
        if r.penalties:
            self.err(f"objective: a QUESTION result has no penalties, got {r.penalties} (S11)")
        if len(r.objective) != 1 or r.objective[0][0] != 1 or not num_eq(r.objective[0][1], cost):
            self.err(f"objective: wrong objective {r.objective}, expected [[1, {show_value(cost)}]] (S11)")
        if not (num_eq(p.begin, 0) and num_eq(p.end, dur[1])):
            self.err(f"{where}: scheduled {show_value(p.begin)}-{show_value(p.end)}, expected 0-{show_value(dur[1])}")
        if not num_eq(r.makespan, dur[1]):
            self.err(f"objective: wrong makespan {show_value(r.makespan)}, expected {show_value(dur[1])}")
        for ag in participants(a, args):
            if r.streams.get(ag) != [p.id]:
                self.err(f"streams: {ag} is {r.streams.get(ag)}, expected [{p.id}]")


def validate(domain: Domain, result: PlanResult, options: PlanOptions = PlanOptions()) -> list[str]:
    """Replay `result` on `domain`; [] when valid, else one message per problem found.

    The replay stops at the first structural problem (a wrong decision makes the rest
    meaningless); field mismatches (cost, schedule, ...) are all collected."""
    rp = _Replay(domain, result, options)
    try:
        if result.report == "OK":
            rp.run_ok()
        elif result.report == "QUESTION":
            rp.run_question()
        elif result.report == "NO_PLAN":
            if result.primitives or result.compounds or result.root:
                rp.err("a NO_PLAN result must hold no tasks")
            if result.optimal and domain.problem is not None:
                search = BranchSearch(domain, options, SEARCH_BUDGET, rp.m).run()
                if search.plan is not None:
                    rp.err("NO_PLAN, but a complete plan exists within the bounds: "
                           + "; ".join(search.plan))
                elif search.questions:
                    k = next(iter(search.questions))
                    rp.err(f"NO_PLAN, but a branch ends with a question (ask {k[0]} about "
                           f"{k[1]}.{k[2]}): the result must be QUESTION (S11)")
        else:
            rp.err(f"unknown report {result.report!r}")
    except _Fatal as exc:
        rp.err(str(exc))
    except HatpError as exc:
        rp.err(f"evaluating a cost or duration: {exc.message}")
    return rp.errors


# =========================================================================== JSON back to a result

# The largest number a plan file may hold, in magnitude (docs/language.md, "Limits"): far above
# any cost, duration or time a planner writes, and small enough that a float's rounding error
# stays below one unit where a number is compared.
_MAX_PLAN_DIGITS = 15
MAX_PLAN_NUMBER = 10 ** _MAX_PLAN_DIGITS


def _number(x: Any) -> Any:
    if isinstance(x, bool):
        return x
    if isinstance(x, float):
        f = Fraction(str(x))
        return int(f) if f.denominator == 1 else f
    return x


def _kind(v: Any) -> str:
    """What a JSON value is, in the words of an error message."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (HugeNumber, NonFinite)):
        return str(v)[:20] + ("..." if len(v) > 20 else "")
    if isinstance(v, (int, float)):
        return "a number"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list):
        return "an array"
    return "an object"


def _show_where(where: tuple) -> str:
    text = ""
    for k in where:
        text += f"[{k}]" if isinstance(k, int) else (f".{k}" if text else k)
    return text or "the plan"


class _PlanReader:
    """The JSON of a plan checked field by field against docs/output.md's format: every value of the
    wrong type, a number out of range or text that is not Unicode is a HatpError at the value
    (`locate(path)` gives its position in the file)."""

    def __init__(self, domain: Domain, locate: Optional[Callable[[tuple], Pos]]):
        self.domain = domain
        self.locate = locate or (lambda where: Pos("<plan>", 1, 1))

    def fail(self, where: tuple, message: str) -> HatpError:
        return HatpError(self.locate(where), f"{_show_where(where)}: {message}")

    def expect(self, v: Any, where: tuple, wanted: str) -> HatpError:
        return self.fail(where, f"expected {wanted}, got {_kind(v)}")

    def obj(self, v: Any, where: tuple) -> dict:
        if not isinstance(v, dict):
            raise self.expect(v, where, "an object")
        return v

    def array(self, v: Any, where: tuple) -> list:
        if not isinstance(v, list):
            raise self.expect(v, where, "an array")
        return v

    def field(self, o: dict, key: str, where: tuple, read: Callable, default: Any = None,
              required: bool = False) -> Any:
        if key not in o:
            if required:
                raise self.fail(where, f"missing field '{key}'")
            return default
        return read(o[key], where + (key,))

    def string(self, v: Any, where: tuple) -> str:
        if not isinstance(v, str) or isinstance(v, (HugeNumber, NonFinite)):
            raise self.expect(v, where, "a string")
        try:
            v.encode("utf-8")
        except UnicodeEncodeError:
            raise self.fail(where, "not valid Unicode text (a lone surrogate escape)") from None
        return v

    def opt_string(self, v: Any, where: tuple) -> Optional[str]:
        return None if v is None else self.string(v, where)

    def boolean(self, v: Any, where: tuple) -> bool:
        if not isinstance(v, bool):
            raise self.expect(v, where, "true or false")
        return v

    def number(self, v: Any, where: tuple) -> Any:
        if isinstance(v, NonFinite):
            raise self.fail(where, f"{v} is not a number of JSON: expected a finite number")
        if isinstance(v, HugeNumber) or (isinstance(v, float) and not math.isfinite(v)) or \
                (isinstance(v, (int, float)) and not isinstance(v, bool) and abs(v) > MAX_PLAN_NUMBER):
            shown = f"the number {_kind(v)}" if isinstance(v, HugeNumber) else \
                "the number (too large for a float)" if isinstance(v, float) and math.isinf(v) else f"the number {v:.6g}"
            raise self.fail(where, f"{shown} is out of range: a plan's numbers are at most "
                                   f"10^{_MAX_PLAN_DIGITS} in magnitude")
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.expect(v, where, "a number")
        return _number(v)

    def integer(self, v: Any, where: tuple) -> int:
        if isinstance(v, bool) or not isinstance(v, (int, float, HugeNumber, NonFinite)):
            raise self.expect(v, where, "an integer")
        n = self.number(v, where)
        if not isinstance(n, int) or isinstance(v, float):
            raise self.expect(v, where, "an integer")
        return n

    def opt_integer(self, v: Any, where: tuple) -> Optional[int]:
        return None if v is None else self.integer(v, where)

    def list_of(self, read: Callable) -> Callable:
        return lambda v, where: [read(x, where + (k,)) for k, x in enumerate(self.array(v, where))]

    def map_of(self, read: Callable) -> Callable:
        return lambda v, where: {self.string(k, where): read(x, where + (k,))
                                 for k, x in self.obj(v, where).items()}

    def parameter(self, v: Any, where: tuple, type_name: Optional[str], inner: bool = False) -> Value:
        if isinstance(v, list) and not inner:   # a set: its members, themselves no sets
            return frozenset(self.parameter(x, where + (k,), None, True) for k, x in enumerate(v))
        if isinstance(v, bool):
            return v
        if isinstance(v, (int, float, HugeNumber, NonFinite)):
            return self.number(v, where)
        if not isinstance(v, str):
            raise self.expect(v, where, "a string, a number, true or false" +
                              ("" if inner else ", or an array of them (a set)"))
        return _param(self.domain, self.string(v, where), type_name)

    def parameters(self, t: dict, where: tuple, types: list) -> tuple:
        values = self.field(t, "parameters", where, self.array, [])
        return tuple(self.parameter(v, where + ("parameters", k), types[k] if k < len(types) else None)
                     for k, v in enumerate(values))

    def task(self, t: Any, where: tuple) -> Union[Primitive, Compound]:
        t = self.obj(t, where)
        tid = self.field(t, "id", where, self.integer, required=True)
        name = self.field(t, "name", where, self.string, required=True)
        if self.field(t, "primitive", where, self.boolean, False):
            a = self.domain.action(name)
            params = self.parameters(t, where, [p.type for p in a.params] if a else [])
            dur = self.field(t, "duration", where, self.list_of(self.number), [1, 1])
            if len(dur) != 2:
                raise self.fail(where + ("duration",), f"expected two numbers [low, high], got {len(dur)}")
            return Primitive(id=tid, name=name, parameters=params,
                             agents=tuple(self.field(t, "agents", where, self.list_of(self.string), [])),
                             communication=self.field(t, "communication", where, self.opt_string),
                             cost=self.field(t, "cost", where, self.number, 0),
                             duration=(dur[0], dur[1]), step=self.field(t, "step", where, self.integer, 0),
                             begin=self.field(t, "begin", where, self.number, 0),
                             end=self.field(t, "end", where, self.number, 0),
                             reason=self.field(t, "reason", where, self.reason))
        meth = self.domain.method(name)
        params = self.parameters(t, where, [p.type for p in meth.params] if meth else [])
        return Compound(id=tid, name=name, parameters=params,
                        method=self.field(t, "method", where, self.opt_integer),
                        children=self.field(t, "children", where, self.list_of(self.integer), []),
                        method_name=self.field(t, "method_name", where, self.opt_string))

    _CASES = ("information", "contradiction", "question")

    def reason(self, v: Any, where: tuple) -> Optional[Reason]:
        """A communication task's `reason` (docs/output.md): every field present and of its
        type; the action and variable named must be the domain's, the values of the
        variable's type (checking them against the plan is validate()'s)."""
        if v is None:
            return None
        o = self.obj(v, where)
        req = dict(where=where, required=True)
        case = self.field(o, "case", read=self.string, **req)
        if case not in self._CASES:
            raise self.fail(where + ("case",), f"expected one of {', '.join(self._CASES)}, got {case!r}")
        action = self.field(o, "action", where, self.opt_integer, required=True)
        name = self.field(o, "action_name", read=self.string, **req)
        task = self.domain.action(name) or self.domain.method(name)
        if task is None:
            raise self.fail(where + ("action_name",), f"no task '{name}' in the domain")
        values = self.field(o, "action_parameters", read=self.array, **req)
        types = [p.type for p in task.params]
        if len(values) != len(types):
            raise self.fail(where + ("action_parameters",),
                            f"{name} takes {len(types)} parameter(s), got {len(values)}")
        params = tuple(self.parameter(x, where + ("action_parameters", k), types[k])
                       for k, x in enumerate(values))
        agent = self.field(o, "agent", read=self.string, **req)
        if agent not in self.domain.agents:
            raise self.fail(where + ("agent",), f"'{agent}' is not an agent of the domain")
        entity = self.field(o, "entity", read=self.string, **req)
        ent = self.domain.object(entity)
        if ent is None:
            raise self.fail(where + ("entity",), f"'{entity}' is not an entity of the domain")
        attribute = self.field(o, "attribute", read=self.string, **req)
        if not any(a.name == attribute for a in self.domain.attributes_of(ent.type)):
            raise self.fail(where + ("attribute",), f"'{attribute}' is not an attribute of {entity}")
        robot = self.parameter(self.field(o, "robot_value", where, lambda x, w: x, required=True),
                               where + ("robot_value",), None)
        belief = self.parameter(self.field(o, "belief", where, lambda x, w: x, required=True),
                                where + ("belief",), None)
        whole = self.field(o, "whole_entity", where, self.boolean, False)
        return Reason(case, action, name, params, agent, entity, attribute, robot, belief, whole)

    def objective_level(self, v: Any, where: tuple) -> tuple:
        pair = self.array(v, where)
        if len(pair) != 2:
            raise self.fail(where, f"expected [priority, value], got {len(pair)} element(s)")
        return self.integer(pair[0], where + (0,)), self.number(pair[1], where + (1,))

    def link(self, v: Any, where: tuple) -> Link:
        o = self.obj(v, where)
        return Link(self.field(o, "from", where, self.integer, required=True),
                    self.field(o, "to", where, self.integer, required=True),
                    self.field(o, "kind", where, self.string, "causal"),
                    self.field(o, "variables", where, self.list_of(self.string), []))

    def question(self, v: Any, where: tuple) -> Optional[Question]:
        if v is None:
            return None
        o = self.obj(v, where)
        return Question(self.field(o, "agent", where, self.string, required=True),
                        self.field(o, "entity", where, self.string, required=True),
                        self.field(o, "attribute", where, self.opt_string))

    def result(self, obj: Any) -> PlanResult:
        top = ()
        obj = self.obj(obj, top)
        prims, comps = [], []
        for task in self.field(obj, "tasks", top, self.list_of(self.task), []):
            (prims if isinstance(task, Primitive) else comps).append(task)
        prims.sort(key=lambda p: p.step)
        return PlanResult(
            report=self.field(obj, "report", top, self.string, "NO_PLAN"),
            planner=self.field(obj, "planner", top, self.string, ""),
            optimal=self.field(obj, "optimal", top, self.boolean, True),
            objective=self.field(obj, "objective", top, self.list_of(self.objective_level), []),
            cost=self.field(obj, "cost", top, self.number, 0),
            penalties=self.field(obj, "penalties", top, self.map_of(self.number), {}),
            primitives=prims, compounds=comps,
            streams=self.field(obj, "streams", top, self.map_of(self.list_of(self.integer)), {}),
            links=self.field(obj, "links", top, self.list_of(self.link), []),
            root=self.field(obj, "root", top, self.list_of(self.integer), []),
            makespan=self.field(obj, "makespan", top, self.number, 0),
            question=self.field(obj, "question", top, self.question),
            rounds=self.field(obj, "rounds", top, self.array, []),
            stats=self.field(obj, "stats", top, self.obj, {}))


def _param(domain: Domain, v: Any, type_name: Optional[str]) -> Value:
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, float)):
        return _number(v)
    if isinstance(v, list):
        return frozenset(_param(domain, x, None) for x in v)
    if not isinstance(v, str):
        return v
    if v == "NULL":
        return None
    if type_name == ATTRIBUTE:
        return AttrName(v)
    if len(v) >= 2 and v[0] == '"' and v[-1] == '"':
        return StrVal(v[1:-1])
    if v == "unknown":
        return UNKNOWN
    if v == "known":
        return KNOWN
    if type_name is None and domain.object(v) is None and any(at.name == v for at in domain.attributes):
        return AttrName(v)
    return v


def result_from_json(domain: Domain, obj: Any,
                     locate: Optional[Callable[[tuple], Pos]] = None) -> PlanResult:
    """Read docs/output.md's JSON back into a PlanResult, parameters resolved to model values
    (entity names, AttrName for Attribute parameters, None for "NULL", StrVal for strings).
    Every value of the wrong shape is a HatpError at `locate(path)` (plan.PlanFile.pos; without
    it, at <plan>:1:1), never another exception."""
    return _PlanReader(domain, locate).result(obj)
