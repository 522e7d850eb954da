"""Terse builders of model objects for the procedural planner's hand-made test domains.

Terms: "?X" is a variable, "myself" the keyword, "unknown"/"known" belief literals, "NULL"
the null literal, any other str an object name, int/Fraction/bool literals, tuples attribute
references: ("R", "at") is R.at, ("O", "at", "H") is O(H).at, nested for chains.
"""

from __future__ import annotations

from fractions import Fraction

from translator.model import (AGENT, KNOWN, UNKNOWN, Action, And, Assign, Attribute, AttrRef,
                              BeliefLit, Binding, Compare, Decomposition, Domain, EntityType,
                              ForallEff, IfEff, InitialValue, Lit, Member, Method, Myself, Not,
                              Obj, ObjRef, Or, Param, Problem, Quant, SetAdd, SetRemove, Subtask,
                              Var)


def T(x):
    if isinstance(x, tuple):
        if len(x) == 2:
            return AttrRef(T(x[0]), x[1] if not x[1].startswith("?") else Var(x[1][1:]))
        return AttrRef(T(x[0]), x[1] if not x[1].startswith("?") else Var(x[1][1:]), T(x[2]))
    if isinstance(x, str):
        if x.startswith("?"):
            return Var(x[1:])
        if x == "myself":
            return Myself()
        if x == "unknown":
            return BeliefLit(UNKNOWN)
        if x == "known":
            return BeliefLit(KNOWN)
        if x == "NULL":
            return Lit(None)
        return ObjRef(x)
    return Lit(x)


def eq(a, b):
    return Compare("==", T(a), T(b))


def ne(a, b):
    return Compare("!=", T(a), T(b))


def cmp(op, a, b):
    return Compare(op, T(a), T(b))


def member(v, ref, negated=False):
    return Member(T(v), T(ref), negated)


def conds(*items):
    return And(tuple(items))


def Or_(*blocks):
    return Or(tuple(And(tuple(b)) for b in blocks))


def Not_(*items):
    return Not(And(tuple(items)))


def forall(type_, var, filt, body, kind="forall"):
    return Quant(kind, type_, var, And(tuple(filt)), And(tuple(body)))


def assign(target, value):
    return Assign(T(target), T(value))


def add(target, value):
    return SetAdd(T(target), T(value))


def remove(target, value):
    return SetRemove(T(target), T(value))


def if_(cond, then, otherwise=()):
    return IfEff(And(tuple(cond)), tuple(then), tuple(otherwise))


def forall_eff(type_, var, filt, body):
    return ForallEff(type_, var, And(tuple(filt)), tuple(body))


def params(spec):
    """"Agent R, Obj O" -> (Param R Agent, Param O Obj)."""
    out = []
    for part in spec.split(","):
        part = part.strip()
        if part:
            ty, name = part.split()
            out.append(Param(name, ty))
    return tuple(out)


def action(name, spec, pre=(), eff=(), cost=1, duration=1, comm=False):
    dur = (Lit(duration[0]), Lit(duration[1])) if isinstance(duration, tuple) else T(duration)
    return Action(name, params(spec), And(tuple(pre)), tuple(eff), T(cost), dur, is_comm=comm)


def sub(i, task, *args, after=()):
    return Subtask(i, task, tuple(T(a) for a in args), tuple(after))


def alt(subtasks=(), pre=(), bindings=(), name=None):
    return Decomposition(And(tuple(pre)), tuple(bindings), tuple(subtasks), name)


def select(var, type_, filt=(), mode="select", order_fn=None, order_dir="<"):
    return Binding(var, mode, type_, And(tuple(filt)), order_fn, order_dir)


def method(name, spec, *alternatives, goal=None):
    return Method(name, params(spec), None if goal is None else And(tuple(goal)),
                  tuple(alternatives))


def attr(owner, name, vtype, is_set=False, static=False):
    return Attribute(owner, name, static, is_set, vtype)


def init(entity, attr_, value, agent=None, op="="):
    return InitialValue(entity, attr_, agent, op, value)


def domain(*, types=(), attributes=(), objects=(), myself=None, initial=(), methods=(),
           actions=(), tasks=(), goal=None, rules=(), bm=(), costs_module=None):
    objs = []
    for spec in objects:
        name, ty = spec.split(":")
        objs.append(Obj(name, ty))
    return Domain(types=tuple(EntityType(t) for t in types), attributes=tuple(attributes),
                  objects=tuple(objs), myself=myself, initial=tuple(initial),
                  methods=tuple(methods), actions=tuple(actions), belief_management=tuple(bm),
                  social_rules=tuple(rules),
                  problem=Problem(tuple(tasks), (), None if goal is None else And(tuple(goal))),
                  costs_module=costs_module)


# The communication actions of docs/language.md section 7, with costs 1 / 2 / 3 so that tests can
# tell them apart.
INFORM = action("Inform", "Agent A, Agent B, Entity E, Attribute T", cost=1, duration=2,
                comm=True)
CONTRADICT = action("Contradict", "Agent A, Agent B, Entity E, Attribute T", cost=2,
                    duration=2, comm=True)
ASK = action("Ask", "Agent A, Agent B, Entity E, Attribute T", cost=3, duration=1, comm=True)
BM = (("information", "Inform"), ("contradiction", "Contradict"), ("question", "Ask"))
F = Fraction
