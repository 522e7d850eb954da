"""Interchangeable objects (translator/frontend/symmetry.py, encodings/symmetry.lp): which SELECT
candidates can be reachable at all, and which must wait for their class predecessor.

The j-th member of a class (from 0) can be given to a subtask only once the j before it
are named (symmetry.lp). How many objects of a type can be named before a ground task is
decomposed has a bound that needs no state: each binding that gives a subtask names at
most one object, a task's subtree has at most so many such bindings (gives), and the
root tasks that can come before it have theirs. A candidate past the bound is never
reachable, so its facts are not written (Childsnack p05: 59 k decompositions, 14 k kept).

Guarantees: a candidate left out (too_late) is never reachable; names_first says when a
candidate must wait (bneed/2)."""

from __future__ import annotations

from typing import Optional

from ...model import Domain
from ...options import PlanOptions


class ClassBounds:
    """The bounds for one domain and its root tasks (root_syms: their ground tasks in order,
    root_after: root index -> the roots it comes after)."""

    def __init__(self, domain: Domain, options: PlanOptions, root_syms, root_after):
        self.d = domain
        self.root_syms = root_syms
        self.root_after = root_after
        # each class member -> the one before it
        self.pred = domain.predecessors() if options.symmetry else {}
        self.named_first = set(self.pred.values())
        self.class_index = {o: j for c in (domain.interchangeable if options.symmetry else ())
                            for j, o in enumerate(c)}
        self.class_type = {o.name: o.type for o in domain.objects if o.name in self.class_index}
        self._named_before: dict[tuple, float] = {}     # (ground task, type) -> bound
        self._gives: dict[str, dict[str, float]] = {}   # type -> gives()
        self._root_bounds: dict[str, list[tuple[float, float]]] = {}   # type -> root_bounds()
        self._root_order: Optional[tuple[dict, dict]] = None   # root_order()

    def gives(self, type_name: str) -> dict[str, float]:
        """Task name -> the most objects of the type its subtree can give subtasks (inf on a
        cycle through methods)."""
        g = self._gives.get(type_name)
        if g is not None:
            return g
        g = self._gives[type_name] = {}
        INF = float("inf")
        state: dict[str, int] = {}

        def of(name: str) -> float:
            if name in g:
                return g[name]
            m = self.d.method(name)
            if m is None:
                return 0
            if state.get(name) == 1:
                return INF
            state[name] = 1
            best = 0.0
            for alt in m.alternatives:
                svars = alt.subtask_vars
                n = sum(1 for b in alt.bindings
                        if b.var in svars and self.d.is_subtype(type_name, b.type))
                best = max(best, n + sum(of(st.task) for st in alt.subtasks))
            state[name] = 2
            g[name] = best
            return best

        for m in self.d.methods:
            of(m.name)
        return g

    def named_before(self, gt, type_name: str) -> float:
        """At most how many objects of the type are named before `gt` is decomposed."""
        key = (gt.sym, type_name)
        r = self._named_before.get(key)
        if r is not None:
            return r
        roots = self.d.problem.tasks if self.d.problem else ()
        reach, _ = self.root_order()
        r = 0.0
        for i, (rt, (as_root, inside)) in enumerate(zip(roots, self.root_bounds(type_name))):
            if self.root_syms[i] == gt.sym:
                r = max(r, as_root)
            if gt.name in reach.get(rt.task, ()):
                r = max(r, inside)
        self._named_before[key] = r
        return r

    def root_bounds(self, type_name: str) -> list[tuple[float, float]]:
        """Per root task: at most how many objects of the type are named before it is
        decomposed (by the roots that need not come after it), and before any task in its
        subtree is (those and its own subtree's)."""
        b = self._root_bounds.get(type_name)
        if b is None:
            g = self.gives(type_name)
            roots = self.d.problem.tasks if self.d.problem else ()
            _, after = self.root_order()
            b = []
            for i, rt in enumerate(roots):
                others = sum(g.get(x.task, 0) for j, x in enumerate(roots)
                             if j != i and i not in after.get(j, ()))
                b.append((others, others + g.get(rt.task, 0)))
            self._root_bounds[type_name] = b
        return b

    def root_order(self) -> tuple[dict, dict]:
        """(compound task name -> the task names strictly below it, root index j -> the roots
        j comes after, transitively)."""
        if self._root_order is None:
            below = {m.name: {st.task for alt in m.alternatives for st in alt.subtasks}
                     for m in self.d.methods}
            reach: dict[str, set] = {}
            for m in self.d.methods:
                seen, todo = set(), list(below[m.name])
                while todo:
                    x = todo.pop()
                    if x not in seen:
                        seen.add(x)
                        todo.extend(below.get(x, ()))
                reach[m.name] = seen
            after = {j: set(v) for j, v in self.root_after.items()}
            changed = True
            while changed:
                changed = False
                for j in after:
                    more = set().union(*(after[a] for a in after[j])) - after[j]
                    if more:
                        after[j] |= more
                        changed = True
            self._root_order = (reach, after)
        return self._root_order

    def too_late(self, gt, dec, bi, o) -> bool:
        """Binding bi of `dec` cannot give a subtask the class member o in time."""
        b = dec.bindings[bi]
        svars = dec.subtask_vars
        if b.var not in svars:
            return False
        t = self.class_type[o.name]
        earlier = sum(1 for x in dec.bindings[:bi] if x.var in svars and self.d.is_subtype(t, x.type))
        return self.class_index[o.name] > self.named_before(gt, t) + earlier

    def names_first(self, gt, dec, bi, env, before: str) -> bool:
        """Binding bi gives a subtask an object whose class predecessor `before` is neither an
        argument of the task nor given to a subtask by an earlier binding: then `before` must
        have been named by a task on the list first (symmetry.py, symmetry.lp)."""
        svars = dec.subtask_vars
        if dec.bindings[bi].var not in svars or before in gt.args:
            return False
        return not any(env.get(b.var) == before for b in dec.bindings[:bi] if b.var in svars)
