"""Persistent preconditions of HDDL methods: what a method's subtasks need that nothing done
before them within the method can change, so that it can be checked when the method is chosen.

Why: HDDL methods often bind a parameter that only a later action constrains. In Transport,
`m_deliver(?l1 ...)` picks any location ?l1 for `get_to(?v, ?l1)` and `load(?v, ?l1, ?p)`;
only `pick_up`, under `load`, needs `(at ?p ?l1)`. A planner that decomposes depth first
finds that out after planning the whole drive to ?l1, for every ?l1. But the drive only
moves vehicles, and ?p is a package: `(at ?p ?l1)` holds at `pick_up` exactly when it holds
at the choice of the method. Checked there (as a binding filter, hddl_formulas.py), it fixes ?l1.

Soundness (docs/hddl.md): a method's subtasks are done contiguously in their order (S14, and
without belief management nothing else runs in between, S3), so a condition that must hold
when subtask j starts and that no action reachable from subtasks 1..j-1 can write holds when
the method is chosen, or the branch fails at j anyway. What must hold when a task starts
(`needs`): an action's preconditions; for a compound task, what every one of its methods
checks at its start over the task's parameters, or hoists from its own subtasks. Computed
as a least fixpoint (recursive tasks start from needing nothing), so it only ever removes
branches that cannot end in a plan. Conditions are plain literals only (comparisons and
memberships over attributes of parameters or constants); writes are told apart by attribute
and by the type of the written entity (a vehicle's `at` is not a package's).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

from ..model import (Action, And, Assign, AttrRef, Compare, Cond, ForallEff, IfEff, Lit, Member,
                    ObjRef, SetAdd, SetRemove, Subtask, Var)

@dataclass
class MethodInfo:
    """What the analysis needs of one method (hddl_formulas.py's first pass)."""
    task: str                          # the compound task's name
    subtasks: tuple[Subtask, ...]
    at_start: tuple[Cond, ...]         # checked at the choice, over the task's parameters only
    var_types: dict[str, str]          # the method's variables -> their static types
    free: frozenset[str]               # the variables bound like SELECT
    impossible: bool                   # the method never applies


def persistent_preconditions(infos: list[MethodInfo], actions: dict[str, Action],
                             task_params: Callable[[str], list[str]],
                             is_sub: Callable[[str, str], bool],
                             object_type: Callable[[str], Optional[str]],
                             subst: Callable[[Cond, dict], Cond],
                             cond_vars: Callable[[Cond], set[str]]) -> list[list[Cond]]:
    """For each method (in the order given), the literals its subtasks need that can be
    checked when it is chosen: over its variables, in the subtasks' terms. The callbacks are
    the reader's (hddl.py): task parameter names, subtyping, object types, substitution, the
    free variables of a condition."""
    writes_of_action = {name: _writes(a) for name, a in actions.items()}
    children: dict[str, set[str]] = {}
    for info in infos:
        children.setdefault(info.task, set()).update(s.task for s in info.subtasks)
    writes_of_task: dict[str, frozenset] = {}

    def writes(task: str) -> frozenset:
        got = writes_of_task.get(task)
        if got is None:
            seen, stack, out = {task}, [task], set()
            while stack:
                t = stack.pop()
                out |= writes_of_action.get(t, set())
                for c in children.get(t, ()):
                    if c not in seen:
                        seen.add(c)
                        stack.append(c)
            got = writes_of_task[task] = frozenset(out)
        return got

    action_needs = {name: frozenset(c for c in _conjuncts(a.preconditions) if _literal(c))
                    for name, a in actions.items()}
    needs: dict[str, frozenset] = {info.task: frozenset() for info in infos}
    orders = [_linear(info.subtasks) for info in infos]

    def hoist(i: int) -> list[Cond]:
        info, order = infos[i], orders[i]
        if order is None or info.impossible:
            return []
        written: set = set()
        out: list[Cond] = []
        for s in order:
            callee = action_needs.get(s.task, needs.get(s.task, frozenset()))
            if callee:
                mapping = dict(zip(task_params(s.task), s.args))
                for c in sorted(callee, key=_written_order):
                    c2 = subst(c, mapping)
                    if c2 not in out and not _conflicts(_reads(c2, info.var_types, object_type), written, is_sub):
                        out.append(c2)
            written |= writes(s.task)
        return out

    hoisted: list[list[Cond]] = [[] for _ in infos]
    for _ in range(100):                     # a bound only: the sets grow, finitely
        hoisted = [hoist(i) for i in range(len(infos))]
        new: dict[str, Optional[frozenset]] = {t: None for t in needs}
        for info, h in zip(infos, hoisted):
            if info.impossible:
                continue
            mine = frozenset(c for c in info.at_start if _literal(c)) | \
                frozenset(c for c in h if not (cond_vars(c) & info.free))
            new[info.task] = mine if new[info.task] is None else new[info.task] & mine
        fixed = {t: v or frozenset() for t, v in new.items()}
        if fixed == needs:
            break
        needs = fixed
    return hoisted


# --------------------------------------------------------------------------- helpers

def _written_order(c) -> tuple:
    """A condition's place in the files, for iterating a set of them in one fixed order: set
    order follows hashes, and hash(None), in the conditions' fields, differs from process to
    process before Python 3.12 (Depots p02 got its bindings in a different order per run)."""
    pos = getattr(c, "pos", None)
    return (pos.file, pos.line, pos.col, repr(c)) if pos is not None else ("", 0, 0, repr(c))


def _conjuncts(c) -> tuple:
    return c.items if isinstance(c, And) else (c,)


def _linear(subtasks: tuple[Subtask, ...]) -> Optional[list[Subtask]]:
    """The subtasks in the one order their orderings allow, or None if there are several."""
    left = {s.id: s for s in subtasks}
    out: list[Subtask] = []
    while left:
        ready = [s for s in left.values() if not any(a in left for a in s.after)]
        if len(ready) != 1:
            return None
        out.append(ready[0])
        del left[ready[0].id]
    return out


def _simple_term(t) -> bool:
    return isinstance(t, (Var, ObjRef, Lit)) or \
        isinstance(t, AttrRef) and isinstance(t.attr, str) and isinstance(t.base, (Var, ObjRef))


def _literal(c) -> bool:
    """A comparison or membership over attributes of variables or constants (no quantifier)."""
    if isinstance(c, Compare):
        return _simple_term(c.left) and _simple_term(c.right)
    if isinstance(c, Member):
        return _simple_term(c.elem) and _simple_term(c.set_ref)
    return False


def _reads(c, types: dict[str, str], object_type) -> set:
    terms = (c.left, c.right) if isinstance(c, Compare) else (c.elem, c.set_ref)
    out = set()
    for t in terms:
        if isinstance(t, AttrRef):
            out.add((t.attr, _base_type(t.base, types, object_type)))
    return out


def _base_type(b, types: dict[str, str], object_type) -> Optional[str]:
    if isinstance(b, Var):
        return types.get(b.name)
    if isinstance(b, ObjRef):
        return object_type(b.name)
    return None


def _conflicts(reads: set, written: set, is_sub) -> bool:
    for attr, rt in reads:
        for wattr, wt in written:
            if wattr != attr and wattr != "*":
                continue
            if rt is None or wt is None or is_sub(rt, wt) or is_sub(wt, rt):
                return True
    return False


def _writes(a: Action) -> set:
    """(attribute, type of the written entity or None) of every effect of the action."""
    types = {p.name: p.type for p in a.params}
    out: set = set()

    def walk(effs, types) -> None:
        for e in effs:
            if isinstance(e, (Assign, SetAdd, SetRemove)):
                t = e.target
                attr = t.attr if isinstance(t.attr, str) else "*"
                b = t.base
                # a constant's or a computed entity's attribute: any entity, conservatively
                out.add((attr, types.get(b.name) if isinstance(b, Var) else None))
            elif isinstance(e, IfEff):
                walk(e.then, types)
                walk(e.otherwise, types)
            elif isinstance(e, ForallEff):
                inner = dict(types)
                inner[e.var] = e.type
                walk(e.body, inner)
    walk(a.effects, types)
    return out
