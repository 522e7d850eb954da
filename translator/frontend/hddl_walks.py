"""Small functions over the HDDL reader's s-expressions and the model's conditions: the
conjuncts of a formula, the variables it mentions, the attributes and free variables of a
condition, conjunctions flattened, numbers, the order in which a method's free variables are
bound, and the acyclicity of a task network's ordering constraints (a HatpError at a cycle).
They change nothing they are given.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Optional, Union

from .hddl_declarations import Scope, err
from .hddl_sexp import Atom, SExp, SList
from ..model import And, AttrRef, Compare, Cond, Member, Not, Or, Quant, Var


def as_and(c: Cond) -> And:
    return c if isinstance(c, And) else And((c,))


def flatten(a: And) -> And:
    items: list[Cond] = []
    for c in a.items:
        if isinstance(c, And):
            items.extend(flatten(c).items)
        else:
            items.append(c)
    return And(tuple(items), a.pos)


def number(text: str) -> Optional[Union[int, Fraction]]:
    try:
        if "." in text or "e" in text.lower():
            f = Fraction(text)
            return int(f) if f.denominator == 1 else f
        return int(text)
    except (ValueError, ZeroDivisionError):
        return None


def conjuncts(f: SExp) -> list[SExp]:
    if isinstance(f, SList) and f.head() == "and":
        out = []
        for x in f.items[1:]:
            out.extend(conjuncts(x))
        return out
    if isinstance(f, SList) and not f.items:
        return []
    return [f]


def mentions(f: SExp, scope: Scope) -> set[str]:
    """The model names of the scope's variables a formula mentions (quantified ones excluded)."""
    out: set[str] = set()

    def walk(x: SExp, bound: frozenset) -> None:
        if isinstance(x, Atom):
            if x.low.startswith("?") and x.low not in bound and x.low in scope.vars:
                out.add(scope.vars[x.low][0])
            return
        if x.head() in ("forall", "exists") and len(x) == 3 and isinstance(x.items[1], SList):
            names = {a.low for a in x.items[1].items if isinstance(a, Atom) and a.low.startswith("?")}
            walk(x.items[2], bound | names)
            return
        for y in x.items:
            walk(y, bound)

    walk(f, frozenset())
    return out


def attrs_read(x) -> set[str]:
    """The attribute names a condition (or term) reads."""
    out: set[str] = set()

    def walk(y) -> None:
        if isinstance(y, AttrRef):
            if isinstance(y.attr, str):
                out.add(y.attr)
            walk(y.base)
        elif isinstance(y, Compare):
            walk(y.left)
            walk(y.right)
        elif isinstance(y, Member):
            walk(y.elem)
            walk(y.set_ref)
        elif isinstance(y, (And, Or)):
            for c in y.items:
                walk(c)
        elif isinstance(y, Not):
            walk(y.item)
        elif isinstance(y, Quant):
            walk(y.filter)
            walk(y.body)

    walk(x)
    return out


def cond_vars(x) -> set[str]:
    """The free variable names of a condition (or term)."""
    out: set[str] = set()

    def walk(y, bound: frozenset) -> None:
        if isinstance(y, Var):
            if y.name not in bound:
                out.add(y.name)
        elif isinstance(y, AttrRef):
            walk(y.base, bound)
        elif isinstance(y, Compare):
            walk(y.left, bound)
            walk(y.right, bound)
        elif isinstance(y, Member):
            walk(y.elem, bound)
            walk(y.set_ref, bound)
        elif isinstance(y, (And, Or)):
            for c in y.items:
                walk(c, bound)
        elif isinstance(y, Not):
            walk(y.item, bound)
        elif isinstance(y, Quant):
            walk(y.filter, bound | {y.var})
            walk(y.body, bound | {y.var})

    walk(x, frozenset())
    return out


def name_taken(name: str, scope: Scope) -> bool:
    return any(v[0] == name for v in scope.vars.values())


def binding_order(free: list[str], conj: list[tuple[Cond, set[str]]]) -> list[str]:
    """Bind first the variable that lets the most precondition parts be checked (greedy)."""
    order: list[str] = []
    remaining = list(free)
    first_seen = {}
    for k, (_, fv) in enumerate(conj):
        for v in fv:
            first_seen.setdefault(v, k)
    while remaining:
        done = set(order)

        def key(v: str):
            completes = sum(1 for _, fv in conj if v in fv and fv <= done | {v})
            return (-completes, first_seen.get(v, len(conj)), free.index(v))

        best = min(remaining, key=key)
        order.append(best)
        remaining.remove(best)
    return order


def check_acyclic(afters: list[list[int]], node) -> None:
    state = [0] * len(afters)

    def visit(i: int) -> None:
        if state[i] == 1:
            raise err(node, "the ordering constraints form a cycle")
        if state[i] == 2:
            return
        state[i] = 1
        for j in afters[i]:
            visit(j - 1)
        state[i] = 2

    for i in range(len(afters)):
        visit(i)
