"""Preferred decompositions, from projections of the task network onto one state variable.

Why: where a method's free parameter picks the way through the state, as in Transport's
left recursion `get_to(?v, ?l3) -> get_to(?v, ?l2), drive(?v, ?l2, ?l3)`, the solver has to
pick ?l2 without knowing where the recursion will bottom out. Deciding choose/2 true, as
heuristic.lp does, says nothing about which candidate, and clasp's activity took the truck
round the cycle city_loc_0 <-> 2 and the self-loop road until the horizon ran out
(Transport pfile05, thousands of conflicts at 100 ticks without a plan).

What: for a state variable V that a decomposition's conditions read and actions write, the
task network projected onto V. Every condition is decided in V's value alone: whatever else
it reads counts as possibly true, so each projected run is a relaxation of some real run,
and a task's projected ticks (one per action, expansion and goal skip, as fewest_ticks
counts them) bound its real ticks from below, given V's value when it starts. From V's
value X at an expansion of task G, the decompositions P of G whose projected ticks are
fewest are preferred (`hpref(P,V,X)`); encodings/heuristic.lp tries them first. Only where
the projection tells G's decompositions apart, so that nothing is preferred at random.

It is a search order only: the solver still has every branch, and what it proves is
unchanged. Without belief management only (one shared state; with it, what myself believes
and a question's answer would have to be projected too)."""
from __future__ import annotations

from typing import Optional

from .domain_index import DomainIndex
from .network import Network
from .static import StaticEvaluator
from .values import Values, var

from ...model import (AttrRef, And, Assign, Compare, ForallEff, IfEff, Member, Not, Or, Quant,
                     SetAdd, SetRemove, KNOWN, UNKNOWN)

MAX_VALUES = 12         # a variable with more values reachable in the projection is not used
MAX_CHOICES = 100       # a task with more decompositions is left to the solver's own order
MAX_WORK = 300_000      # compositions over all variables; beyond, the rest are not used
ANY = ("*", "*")        # a read or write the translator cannot name: another agent's belief,
                        # or an attribute variable (E.T)


class _Source:
    """What a projection reads: the ground network, static evaluation and the fewest ticks."""
    __slots__ = ("net", "st", "ix", "fewest")

    def __init__(self, net: Network, static: StaticEvaluator, fewest):
        self.net, self.st, self.ix, self.fewest = net, static, static.ix, fewest


class _GiveUp(Exception):
    """The projection cannot follow this variable (a write it cannot resolve)."""


def preferences(net: Network, static: StaticEvaluator, fewest) -> list[tuple[int, tuple[str, str], object]]:
    """(full partial decomposition, (entity, attribute), value) for every preferred
    decomposition (module docstring) of the ground network; fewest: the fewest ticks of a
    ground task (bounds.Bounds.fewest_ticks()). For a network without belief management,
    question actions, belief-sweep variants or social rules (the caller checks)."""
    r = _Source(net, static, fewest)
    by_task = _by_task(r)
    # a task with a great many decompositions (Childsnack's serve binds a sandwich, a bread,
    # a content and a tray: thousands) would cost the translation seconds, where its
    # decompositions differ in what they may use rather than in how long they take
    choices = {g: ps for g, ps in by_task.items() if 1 < len(ps) <= MAX_CHOICES}
    if not choices:
        return []
    net = _Network(r, by_task, choices)
    readers: dict[tuple[str, str], list[str]] = {}
    for g in choices:
        for v in sorted(net.cond_reads[g]):
            if v[0] != "*" and v not in net.base:
                readers.setdefault(v, []).append(g)
    best: dict[str, tuple[int, list]] = {}      # task -> (how much it tells apart, prefs)
    for var, gs in readers.items():
        if not net.writers(var):
            continue                # never changes: the static evaluation has decided it
        if net.work > MAX_WORK:
            break
        try:
            prefs = _Projection(net, var, gs).preferred({g: choices[g] for g in gs})
        except _GiveUp:
            continue
        for g, (spread, ps) in prefs.items():
            if spread > best.get(g, (0, None))[0]:
                best[g] = (spread, ps)
    return [pref for g in sorted(best) for pref in best[g][1]]


def read_variables(net: Network, static: StaticEvaluator, fewest) -> list[tuple[str, str]]:
    """The variables, outside the static ones, that some decomposition's conditions read:
    those a projection may prefer by."""
    r = _Source(net, static, fewest)
    net = _Network(r, _by_task(r))
    out: dict = {}
    for g, reads in net.cond_reads.items():
        out.update((v, None) for v in sorted(reads) if v[0] != "*" and v not in net.base)
    return list(out)


def fewest_ticks_from(net: Network, static: StaticEvaluator, fewest, var: tuple[str, str]) -> Optional[dict]:
    """Ground task -> V's value at its start -> {V's value at its end: the fewest ticks},
    in the projection onto var, for the tasks whose subtrees read or write var (None where
    the projection cannot follow var)."""
    r = _Source(net, static, fewest)
    try:
        return _Projection(_Network(r, _by_task(r)), var).tables()
    except _GiveUp:
        return None


def _subtrees(r, by_task, tops) -> set[str]:
    """The tasks of the subtrees of tops (None: every task)."""
    if tops is None:
        return set(r.net.tasks)
    out = set(tops)
    todo = list(tops)
    while todo:
        for p in by_task.get(todo.pop(), ()):
            for s in r.net.full_decs[p][1]:
                if s not in out:
                    out.add(s)
                    todo.append(s)
    return out


def _by_task(r) -> dict[str, list[int]]:
    """Compound task -> its full decompositions."""
    by_task: dict[str, list[int]] = {}
    for p, (g, _, _, _) in r.net.full_decs.items():
        by_task.setdefault(g, []).append(p)
    return by_task


class _Network:
    """What every projection of one ground task network shares: its decompositions, its
    actions, and which variables each reads and writes ("*" for an entity the translator
    cannot tell: any). Only the subtrees of tops (None: every task): a value V takes only
    outside them cannot be told apart from one it takes in them, so it goes without
    preferences, which is all a projection is for."""

    def __init__(self, r, by_task, tops=None):
        self.r = r
        self.base = dict(r.st.values or {})
        self.by_task = by_task
        inside = _subtrees(r, by_task, tops)
        # ordered containers throughout: the work budget must run out at the same place in
        # every process (str hashes differ between processes)
        within = [g for g in r.net.tasks if g in inside]
        self.parents: dict[str, dict[str, None]] = {}
        for g in within:
            for p in by_task.get(g, ()):
                for s in r.net.full_decs[p][1]:
                    self.parents.setdefault(s, {})[g] = None
        self.prims = {sym: (a, env) for sym, _, a, env in r.net.ground_actions() if sym in inside}
        self.prim_reads: dict[str, set] = {}
        self.prim_writes: dict[str, set] = {}
        for sym, (a, env) in self.prims.items():
            reads, writes = set(), set()
            self._cond(a.preconditions, env, reads)
            self._effects(a.effects, env, reads, writes)
            self.prim_reads[sym], self.prim_writes[sym] = reads, writes
        self.cond_reads: dict[str, set] = {}
        self.dec_conds: dict[int, list] = {}    # full partial -> its conditions that read
        for g in within:
            gt = r.net.tasks[g]
            if gt.primitive:
                continue
            reads: set = set()
            for p in self.by_task.get(g, ()):
                self.dec_conds[p] = []
                for c, env in r.net.full_decs[p][3]:
                    rs: set = set()
                    self._cond(c, env, rs)
                    if rs:
                        self.dec_conds[p].append((c, env, rs))
                    reads |= rs
            m = r.net.domain.method(gt.name)
            if m.goal is not None:
                self._cond(m.goal, {q.name: v for q, v in zip(m.params, gt.args)}, reads)
            self.cond_reads[g] = reads
        self.work = 0                          # compositions so far (_Projection._then)
        self.any_write = any(ANY in ws for ws in self.prim_writes.values())
        self._writers: dict[str, list[str]] = {}
        self._writers_of: dict[tuple, list[str]] = {}
        for sym, ws in self.prim_writes.items():
            for v in ws:
                self._writers.setdefault(v[1], []).append(sym)

    def writers(self, var) -> list[str]:
        """The actions that may write var."""
        w = self._writers_of.get(var)
        if w is None:
            w = self._writers_of[var] = [s for s in self._writers.get(var[1], ())
                                         if var in self.prim_writes[s] or ("*", var[1]) in self.prim_writes[s]]
        return w

    def touches(self, sym, var) -> bool:
        """Whether a ground task's own conditions (an action's: also its effects) read or
        write var."""
        any_e = ("*", var[1])
        for vs in (self.prim_reads.get(sym), self.prim_writes.get(sym), self.cond_reads.get(sym)):
            if vs and (var in vs or any_e in vs or ANY in vs):
                return True
        return False

    # -- what a condition or an effect reads and writes
    def _cond(self, c, env, out: set) -> None:
        if isinstance(c, (And, Or)):
            for x in c.items:
                self._cond(x, env, out)
        elif isinstance(c, Not):
            self._cond(c.item, env, out)
        elif isinstance(c, Compare):
            self._term(c.left, env, out)
            self._term(c.right, env, out)
        elif isinstance(c, Member):
            self._term(c.elem, env, out)
            self._term(c.set_ref, env, out)
        elif isinstance(c, Quant):
            for o in self.r.ix.objects_of(c.type):
                e2 = dict(env)
                e2[c.var] = o.name
                self._cond(c.filter, e2, out)
                self._cond(c.body, e2, out)

    def _term(self, t, env, out: set) -> None:
        if isinstance(t, AttrRef):
            out.add(self._var(t, env))
            self._term(t.base, env, out)
        elif hasattr(t, "ref"):                 # Size
            self._term(t.ref, env, out)
        elif hasattr(t, "left") and hasattr(t, "right"):    # BinOp
            self._term(t.left, env, out)
            self._term(t.right, env, out)
        elif hasattr(t, "args"):                # Call
            for x in t.args:
                self._term(x, env, out)

    def _var(self, t, env) -> tuple[str, str]:
        if t.agent is not None or not isinstance(t.attr, str):
            return ANY
        e = self.r.st.term(t.base, env, self.base)
        return (e, t.attr) if type(e) is str else ("*", t.attr)

    def _effects(self, effs, env, reads: set, writes: set) -> None:
        for e in effs:
            if isinstance(e, (Assign, SetAdd, SetRemove)):
                writes.add(self._var(e.target, env))
                self._term(e.target.base, env, reads)
                self._term(e.value, env, reads)
            elif isinstance(e, IfEff):
                self._cond(e.cond, env, reads)
                self._effects(e.then, env, reads, writes)
                self._effects(e.otherwise, env, reads, writes)
            elif isinstance(e, ForallEff):
                for o in self.r.ix.objects_of(e.type):
                    e2 = dict(env)
                    e2[e.var] = o.name
                    self._cond(e.filter, e2, reads)
                    self._effects(e.body, e2, reads, writes)


class _Projection:
    """The task network projected onto one variable (module docstring). Only the tasks
    whose subtrees read or write it are followed; every other task takes its fewest ticks
    (bounds.py's fewest_ticks, which no state decides) and leaves the value as it is."""

    def __init__(self, net: _Network, var, tops=None):
        self.net, self.r, self.var = net, net.r, var
        if net.any_write:
            raise _GiveUp           # an attribute variable or another agent's belief
        self.is_set = var[1] in self.r.ix.set_attrs
        self.followed = self._followed(tops)
        prims = [s for s in net.prims if s in self.followed]
        self.views: dict = {}       # value -> the static values and V's (_view)
        self.values = self._reachable(prims)
        self.steps = {sym: self._step(*net.prims[sym]) for sym in prims}
        self._possible: dict[tuple[int, object], bool] = {}

    def _followed(self, tops) -> set[str]:
        """The tasks that read or write V, and every task above them, within the subtrees
        of tops (None: every task)."""
        within = _subtrees(self.r, self.net.by_task, tops)
        out = {s for s in within if self.net.touches(s, self.var)}
        todo = list(out)
        while todo:
            for q in self.net.parents.get(todo.pop(), ()):
                if q in within and q not in out:
                    out.add(q)
                    todo.append(q)
        return out

    def _view(self, x) -> dict:
        view = self.views.get(x)
        if view is None:
            view = self.views[x] = {**self.net.base, self.var: x}
        return view

    # -- one action
    def _after(self, a, env, x) -> Optional[frozenset]:
        """The values V can have after action a from value x; None: a cannot run from x."""
        view = self._view(x)
        if self.r.st.value(a.preconditions, env, values=view) is False:
            return None
        return frozenset(self._effects(a.effects, env, view, {x}))

    def _effects(self, effs, env, view, curs: set) -> set:
        for e in effs:
            if isinstance(e, (Assign, SetAdd, SetRemove)):
                t = e.target
                if t.attr != self.var[1]:
                    continue
                ent = self.r.st.term(t.base, env, view)
                if type(ent) is not str:
                    raise _GiveUp           # it may write V
                if ent != self.var[0]:
                    continue
                v = self.r.st.term(e.value, env, view)
                if isinstance(e, Assign):
                    if self.is_set and not isinstance(v, frozenset) or v is UNKNOWN or v is KNOWN \
                            or not self.is_set and not (v is None or isinstance(v, (str, bool, int))):
                        raise _GiveUp
                    curs = {v}
                else:
                    if type(v) is not str:
                        raise _GiveUp
                    curs = {c | {v} if isinstance(e, SetAdd) else c - {v} for c in curs}
            elif isinstance(e, IfEff):
                c = self.r.st.value(e.cond, env, values=view)
                out = set()
                if c is not False:
                    out |= self._effects(e.then, env, view, set(curs))
                if c is not True:
                    out |= self._effects(e.otherwise, env, view, set(curs))
                curs = out
            elif isinstance(e, ForallEff):
                if self._writes(e.body):
                    raise _GiveUp
        return curs

    def _writes(self, effs) -> bool:
        for e in effs:
            if isinstance(e, (Assign, SetAdd, SetRemove)):
                if e.target.attr == self.var[1]:
                    return True
            elif isinstance(e, IfEff) and (self._writes(e.then) or self._writes(e.otherwise)):
                return True
            elif isinstance(e, ForallEff) and self._writes(e.body):
                return True
        return False

    def _initial(self):
        ent, attr = self.var
        v = frozenset() if self.is_set else None
        for iv in self.r.net.domain.initial:
            if iv.agent is not None or iv.entity != ent or iv.attr != attr:
                continue
            if iv.value in (UNKNOWN, KNOWN):
                raise _GiveUp
            if iv.op == "<<=" and self.is_set:
                v = v | {iv.value}
            elif iv.op == "=":
                v = iv.value
            else:
                raise _GiveUp
        return v

    def _reachable(self, prims) -> list:
        """V's values reachable from its initial one by the actions that write it, each
        run where its preconditions may hold in V's value."""
        mine = set(self.net.writers(self.var))
        writers = [self.net.prims[s] for s in prims if s in mine]
        start = self._initial()
        seen = {start: None}
        todo = [start]
        while todo:
            x = todo.pop()
            for a, env in writers:
                for y in sorted(self._after(a, env, x) or (), key=_order):
                    if y not in seen:
                        seen[y] = None
                        todo.append(y)
                        if len(seen) > MAX_VALUES:
                            raise _GiveUp
        return sorted(seen, key=_order)

    def _step(self, a, env) -> dict:
        """value -> {value after: 1 tick}, for each value a may run from."""
        out = {}
        for x in self.values:
            ys = self._after(a, env, x)
            if ys is not None:
                out[x] = {y: 1 for y in ys}
        return out

    # -- tasks
    def _then(self, runs: dict, s: str, tables: dict) -> dict:
        """Runs (value -> ticks so far) followed by task s: the fewest ticks to each value
        after it."""
        table = tables.get(s)
        if table is None:           # not followed: V stays, s takes its fewest ticks
            f = self.r.fewest(s)
            self.net.work += len(runs)
            return {x: c + f for x, c in runs.items()}
        out: dict = {}
        for x, c in runs.items():
            for y, d in table.get(x, {}).items():
                self.net.work += 1
                if c + d < out.get(y, c + d + 1):
                    out[y] = c + d
        if self.net.work > MAX_WORK:
            raise _GiveUp
        return out

    def _dec(self, p, x, tables) -> Optional[dict]:
        """Value -> fewest ticks after decomposition p from value x (its expansion's tick
        counted), or None where its conditions fail in x."""
        g, subs, total, _ = self.r.net.full_decs[p]
        ok = self._possible.get((p, x))
        if ok is None:
            # a condition that does not read V is decided as in every state: the
            # translator kept the decomposition, so it may hold
            view, v, any_e = self._view(x), self.var, ("*", self.var[1])
            ok = self._possible[(p, x)] = not any(
                self.r.st.value(c, env, values=view) is False
                for c, env, rs in self.net.dec_conds[p] if v in rs or any_e in rs or ANY in rs)
        if not ok:
            return None
        if not total:
            # a linearization is chosen by the solver: the static bound, any value after
            fewest = self.r.fewest
            return {y: 1 + sum(fewest(s) for s in subs) for y in self.values}
        runs = {x: 1}
        for s in subs:
            runs = self._then(runs, s, tables)
            if not runs:
                break
        return runs

    def _task(self, g, tables) -> dict:
        gt = self.r.net.tasks[g]
        m = self.r.net.domain.method(gt.name)
        env = {p.name: a for p, a in zip(m.params, gt.args)}
        out = {}
        for x in self.values:
            best: dict = {}
            goal = None if m.goal is None else self.r.st.value(m.goal, env, values=self._view(x))
            if m.goal is not None and goal is not False:
                best[x] = 1                 # the goal may hold: skipped in one tick
            if goal is not True:
                for p in self.net.by_task.get(g, ()):
                    for y, c in (self._dec(p, x, tables) or {}).items():
                        if c < best.get(y, c + 1):
                            best[y] = c
            if best:
                out[x] = best
        return out

    def tables(self) -> dict:
        """Followed task -> value -> {value after: fewest ticks}: the least fixpoint,
        compound tasks starting from no run at all (a recursion's run is found from its
        base case up)."""
        tables = dict(self.steps)
        comps = [g for g in self.r.net.tasks if g in self.followed and not self.r.net.tasks[g].primitive]
        for g in comps:
            tables[g] = {}
        todo = list(comps)
        queued = set(todo)
        while todo:
            g = todo.pop()
            queued.discard(g)
            new = self._task(g, tables)
            if new != tables[g]:
                tables[g] = new
                for q in self.net.parents.get(g, ()):
                    if q in self.followed and q not in queued:
                        queued.add(q)
                        todo.append(q)
        return tables

    def preferred(self, choices) -> dict[str, tuple[int, list]]:
        """Task -> (how many of its decompositions are put behind, the preferences)."""
        tables = self.tables()
        out = {}
        for g, ps in choices.items():
            prefs, spread = [], 0
            for x in self.values:
                if self.is_set and len(x) != 1:
                    continue        # heuristic.lp tells a set's value by its one member
                least = {}
                for p in ps:
                    runs = self._dec(p, x, tables)
                    if runs:
                        least[p] = min(runs.values())
                if len(least) < 2:
                    continue
                m = min(least.values())
                behind = sum(1 for c in least.values() if c > m)
                if behind:
                    spread += behind
                    v = next(iter(x)) if self.is_set else x
                    prefs += [(p, self.var, v) for p, c in least.items() if c == m]
            if prefs:
                out[g] = (spread, prefs)
        return out


def _order(v) -> tuple:
    """A value's place in a fixed order (sets by their sorted members)."""
    if isinstance(v, frozenset):
        return (1, tuple(sorted(map(str, v))))
    return (0, repr(v))


def preference_facts(prefs, index: DomainIndex, values: Values) -> list[str]:
    """hpref/3 (hprefm/3 for a set variable, by its one member) of preferences()."""
    out = []
    for p, (e, a), x in prefs:
        kind = "hprefm" if a in index.set_attrs else "hpref"
        out.append(f"{kind}({p},{var(e, a)},{values.val(x)}).")
    return out
