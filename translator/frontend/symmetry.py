"""Interchangeable objects of an HDDL problem: classes of objects that any permutation maps
to the same problem.

Why: HDDL methods bind parameters the task does not give (hddl_formulas.py binds them like
SELECT), and a planner tries every candidate. Where objects are alike, most candidates are the same
branch under another name. Childsnack p05 has 17 sandwiches that no fact tells apart, 8
gluten-free and 5 other breads, contents likewise, and 3 trays: `serve` has 3,264 candidate
decompositions per child, and every plan has 17! renamings of its sandwiches alone.

What is computed: objects a, b of the same type are interchangeable when the transposition
(a b) maps the problem to itself: the initial facts to the initial facts (a synthetic tuple
object of a k-ary predicate to the one with the swapped components), with neither named by
the domain (a constant), the initial task network or the goal. If (r a) and (r b) are such
symmetries, so is (a b) = (r a)(r b)(r a): every class found from one representative is
closed under all its permutations. Only for a problem whose state is one shared state (no
`myself`, no social rules, no cost module, no world block) and whose bindings are all
SELECT (a SELECTONCE takes the first candidate in declaration order, which a renaming
changes).

How the planners use it (docs/hddl.md, "Interchangeable objects"): for a class o1, o2, ...
in declaration order, a plan whose objects of the class first appear in the order o1, o2, ...
is kept, every other is a renaming of one kept. An object appears when a task naming it is
put on the task list; at the same tick, earlier bindings come first. So a binding may give a
subtask oj (j >= 2) only when o(j-1) is on the list or was before, or an earlier binding of
the same decomposition gives it to a subtask. The optimum is unchanged, since a renaming of a
plan is a plan with the same actions up to names and the same cost.
"""

from __future__ import annotations

import dataclasses

from ..model import AGENT, Domain, InitialValue, ObjRef

Fact = tuple      # (entity, attr, agent, op, value) of an InitialValue


def interchangeable_classes(domain: Domain, composites: dict[str, tuple[str, tuple[str, ...]]]
                            ) -> tuple[tuple[str, ...], ...]:
    """The classes of interchangeable objects (two or more members, declaration order).

    composites: synthetic object name -> (predicate, component object names), the tuple
    objects hddl.py makes for k-ary predicates; a renaming maps one to the one with renamed
    components.
    """
    if not _applies(domain):
        return ()
    fixed = named_objects(domain)
    facts = {_fact(v) for v in domain.initial}
    by_key = {(pred, comps): name for name, (pred, comps) in composites.items()}
    mentions: dict[str, list[Fact]] = {}
    inside: dict[str, list[str]] = {}          # object -> the composites naming it
    for name, (_, comps) in composites.items():
        for c in set(comps):
            inside.setdefault(c, []).append(name)
    for f in facts:
        for n in (f[0], f[4]):
            if isinstance(n, str):
                mentions.setdefault(n, []).append(f)

    def related(o: str) -> list[Fact]:
        out = list(mentions.get(o, ()))
        for t in inside.get(o, ()):
            out += mentions.get(t, ())
        return out

    def renamed(n, a: str, b: str):
        if not isinstance(n, str):
            return n
        if n == a:
            return b
        if n == b:
            return a
        c = composites.get(n)
        if c is None:
            return n
        comps = tuple(b if x == a else a if x == b else x for x in c[1])
        return by_key.get((c[0], comps))        # None: no such tuple object, not a symmetry

    def swaps(a: str, b: str) -> bool:
        for f in related(a) + related(b):
            e, v = renamed(f[0], a, b), renamed(f[4], a, b)
            if e is None or (v is None and f[4] is not None):
                return False
            if (e, f[1], f[2], f[3], v) not in facts:
                return False
        return True

    types = {}
    for o in domain.objects:
        if o.name in fixed or o.name in composites or o.type == AGENT or o.name.startswith("__"):
            continue
        types.setdefault(o.type, []).append(o.name)
    classes = []
    for names in types.values():
        same = set(names)
        buckets: dict[tuple, list[str]] = {}
        for o in names:
            buckets.setdefault(_shape(o, same, related(o), composites), []).append(o)
        for bucket in buckets.values():
            rest = list(bucket)
            while len(rest) > 1:
                r = rest[0]
                cls = [r] + [o for o in rest[1:] if swaps(r, o)]
                rest = [o for o in rest[1:] if o not in cls]
                if len(cls) > 1:
                    classes.append(tuple(cls))
    order = {o.name: i for i, o in enumerate(domain.objects)}
    return tuple(sorted((tuple(sorted(c, key=order.__getitem__)) for c in classes),
                        key=lambda c: order[c[0]]))


def _applies(domain: Domain) -> bool:
    if domain.myself is not None or domain.social_rules or domain.costs_module \
            or domain.belief_management or (domain.problem is not None and domain.problem.world):
        return False
    return all(b.mode == "select" for m in domain.methods for alt in m.alternatives
               for b in alt.bindings)


def named_objects(domain: Domain) -> set[str]:
    """Objects named in the domain's actions and methods (constants) or in the problem's
    tasks and goal: a renaming must leave them in place."""
    out: set[str] = set()

    def walk(x) -> None:
        if isinstance(x, ObjRef):
            out.add(x.name)
        elif dataclasses.is_dataclass(x) and not isinstance(x, type):
            for f in dataclasses.fields(x):
                if f.name != "pos":
                    walk(getattr(x, f.name))
        elif isinstance(x, (tuple, list, frozenset, set)):
            for y in x:
                walk(y)

    walk(domain.actions)
    walk(domain.methods)
    if domain.problem is not None:
        walk(domain.problem.tasks)
        walk(domain.problem.goal)
    return out


def _fact(v: InitialValue) -> Fact:
    return (v.entity, v.attr, v.agent, v.op, v.value)


def _shape(o: str, same: set[str], facts: list[Fact],
           composites: dict[str, tuple[str, tuple[str, ...]]]) -> tuple:
    """The facts about o with o written * and other objects of its type #: equal for
    interchangeable objects (a cheap filter before the exact test)."""
    def mark(n):
        if not isinstance(n, str):
            return ("v", repr(n))
        if n == o:
            return "*"
        if n in same:
            return "#"
        c = composites.get(n)
        if c is not None:
            return (c[0],) + tuple(mark(x) for x in c[1])
        return n

    return tuple(sorted(repr((mark(f[0]), f[1], f[2], f[3], mark(f[4]))) for f in facts))


def with_classes(domain: Domain, composites: dict[str, tuple[str, tuple[str, ...]]],
                 enabled: bool = True) -> Domain:
    """The domain with its interchangeable classes recorded (Domain.interchangeable)."""
    classes = interchangeable_classes(domain, composites) if enabled else ()
    return dataclasses.replace(domain, interchangeable=classes) if classes else domain
