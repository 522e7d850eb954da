"""Static evaluation: the truth of a condition, and the value of a term, in every state,
where what decides them reads only attributes no effect can change for myself (S8). The
translator leaves out what never holds (alternatives, candidates, actions) and writes a
decided condition as its truth; projection.py decides conditions in one variable's values.
Guarantees: a value it returns holds at every tick of every plan; None means "the solver
decides"."""

from __future__ import annotations

from typing import Optional

from ...model import (KNOWN, UNKNOWN, And, Assign, AttrRef, Compare, ForallEff, IfEff,
                      Lit, Member, Not, ObjRef, Or, Quant, SetAdd, SetRemove, Var)
from .domain_index import DomainIndex

UNDECIDED = object()    # term(): the value depends on the state


def _and3(vals) -> Optional[bool]:
    """Three-valued AND of decided (True/False) and undecided (None) values."""
    return False if False in vals else (True if all(v is True for v in vals) else None)


def _or3(vals) -> Optional[bool]:
    return True if True in vals else (False if all(v is False for v in vals) else None)


def _plain(x) -> bool:
    """NULL, a boolean or an object name: the values value() compares (structurally)."""
    return x is None or type(x) is bool or type(x) is str


class StaticEvaluator:
    def __init__(self, index: DomainIndex, me: str, bm: bool, variants: tuple = ()):
        self.ix = index
        self.d = index.d
        self.me = me
        self.bm = bm
        self.variants = variants
        self._static_memo: dict = {}
        self._dead: dict[tuple, bool] = {}
        self.values = static_state(index, me, bm, variants)   # None: not usable

    def reified(self, c, env) -> Optional[bool]:
        """The truth cond() (conditions.py) may write for c in place of its tree: value(), strict; never
        with belief management, where a precondition's reads decide the communication
        actions for the other participants (S10) whatever myself's value is."""
        return None if self.bm else self.value(c, env, strict=True)

    def value(self, c, env, strict: bool = False, values: Optional[dict] = None) -> Optional[bool]:
        """The truth of condition c in every state, when what decides it reads only static
        attributes (static_state) and takes only the plain forms decided here; None when the
        solver has to decide it. `==`/`!=` between NULL, booleans and object names
        (structural, S5), `in` and `not in` a set of objects (S6), AND, OR, NOT, and
        FORALL/EXIST expanded over the objects like ConditionWriter.cond() does (S7). A term that may be
        undefined (a NULL base, an entity without the attribute) is left to the solver.
        strict: decided only when every variable c reads is static (all branches, every
        object of a FORALL/EXIST: S8), so that reifying c as its truth loses no read that a
        causal link or the precedence of the schedule could rest on (S19-S20); otherwise a
        false conjunct decides a conjunction whatever else it reads, which is what pruning
        needs. Memoised on (c, env): a precondition is asked for under every binding.
        values: decide c in these values instead of static_state's (projection.py gives the
        static ones and one variable's value), not memoised."""
        if values is not None:
            return self._value(c, env, strict, values)
        if self.values is None:
            return None
        if self.bm:
            # with belief management a condition is decided only when all it reads is
            # myself's static knowledge: a read of what myself does not know would end the
            # branch with a question (S8), however a false conjunct decides the rest
            strict = True
        try:
            key = (id(c), strict, frozenset(env.items()))
        except TypeError:
            key = None
        hit = self._static_memo.get(key) if key is not None else None
        if hit is not None:
            return hit[1]
        v = self._value(c, env, strict)
        if key is not None:
            self._static_memo[key] = (c, v)     # c kept alive, so that its id is not reused
        return v

    def _value(self, c, env, strict: bool, values: Optional[dict] = None) -> Optional[bool]:
        if isinstance(c, (And, Or, Not)):
            vals = [self.value(x, env, strict, values)
                    for x in (c.items if not isinstance(c, Not) else (c.item,))]
            if strict and None in vals:
                return None
            if isinstance(c, Not):
                return None if vals[0] is None else not vals[0]
            return _and3(vals) if isinstance(c, And) else _or3(vals)
        if isinstance(c, Compare):
            if c.op not in ("==", "!="):
                return None
            l, r = self.term(c.left, env, values), self.term(c.right, env, values)
            if not (_plain(l) and _plain(r)):
                return None
            eq = type(l) is type(r) and l == r
            return eq if c.op == "==" else not eq
        if isinstance(c, Member):
            x, st = self.term(c.elem, env, values), self.term(c.set_ref, env, values)
            if type(x) is not str or not isinstance(st, frozenset):
                return None
            return (x in st) != c.negated
        if isinstance(c, Quant):
            # FORALL: every object's filter -> body; EXIST: some object's filter and body
            parts = []
            for o in self.ix.objects_of(c.type):
                e2 = dict(env)
                e2[c.var] = o.name
                f = self.value(c.filter, e2, strict, values)
                # a false filter decides the object's part, except where its body's reads count
                b = None if f is False and not strict else self.value(c.body, e2, strict, values)
                if strict and (f is None or b is None):
                    return None
                if c.kind == "forall":
                    part = _or3([None if f is None else not f, b])
                else:
                    part = _and3([f, b])
                decisive = c.kind != "forall"     # a false part decides FORALL, a true one EXIST
                if not strict and part is decisive:
                    return part
                parts.append(part)
            return _and3(parts) if c.kind == "forall" else _or3(parts)
        return None

    def term(self, t, env, values: Optional[dict] = None):
        """A term's value in every state (see value()), or UNDECIDED."""
        if values is None:
            values = self.values
        if isinstance(t, Lit):
            return t.value
        if isinstance(t, ObjRef):
            return t.name
        if isinstance(t, Var):
            return env.get(t.name, UNDECIDED)
        if isinstance(t, AttrRef) and t.agent is None and isinstance(t.attr, str):
            e = self.term(t.base, env, values)
            if type(e) is not str or self.ix.object(e) is None or values is None:
                return UNDECIDED
            return values.get((e, t.attr), UNDECIDED)
        return UNDECIDED

    def dead_action(self, name: str, args: tuple) -> bool:
        """A primitive task whose preconditions are false in every state (value()): a
        decomposition holding it never completes, since only a question ends a branch before
        its list is done, and there are none without belief management."""
        key = (name, args)
        r = self._dead.get(key)
        if r is None:
            a = self.ix.action_of(name)
            r = False
            if a is not None and not a.is_comm and len(a.params) == len(args):
                r = self.value(a.preconditions, {p.name: v for p, v in zip(a.params, args)}) is False
            self._dead[key] = r
        return r

    def dead_decomposition(self, dec, env) -> bool:
        """Whether the decomposition, bound by env, holds a dead action (dead_action)."""
        if self.values is None:
            return False
        for st in dec.subtasks:
            if self.ix.action_of(st.task) is not None and self.dead_action(st.task, self.ix.ground_args(st, env)):
                return True
        return False


def static_state(index: DomainIndex, me: str, bm: bool, variants: tuple) -> Optional[dict]:
    """(E, a) -> myself's value, for every attribute no effect can change for myself, as
    the initial statements fix it (no belief-sweep variants). Atoms default to NULL
    (None), sets to the empty set (S1). A (E, a) missing from the map (unknown to myself,
    an unusual statement) is not decided here. Without belief management myself's state
    is the one shared state. With it, conditions are still evaluated in myself's beliefs
    (S8), which change only by effects: a communication action's effects that pass on its
    actor's own belief (`E(X).T = E(A).T`, the actor A being myself) leave them as they
    are, and a question ends the plan (S11), so neither counts as a write."""
    if variants:
        return None
    written: set[str] = set()

    def passes_on(e, actor) -> bool:
        v, t = e.value, e.target
        return (isinstance(e, Assign) and isinstance(v, AttrRef) and isinstance(v.agent, Var)
                and v.agent.name == actor and v.attr == t.attr and v.base == t.base)

    def walk(effs, actor=None):
        for e in effs:
            if isinstance(e, (Assign, SetAdd, SetRemove)):
                if actor is not None and passes_on(e, actor):
                    continue
                # an attribute variable (E(X).T = ...) may write any attribute: "*"
                written.add(e.target.attr if isinstance(e.target.attr, str) else "*")
            elif isinstance(e, IfEff):
                walk(e.then, actor)
                walk(e.otherwise, actor)
            elif isinstance(e, ForallEff):
                walk(e.body, actor)
    questions = {v for k, v in index.d.belief_management if k == "question"}
    # a communication action a method names as a subtask may have any actor: its
    # effects count like any action's
    named = {st.task for m in index.d.methods for dec in m.alternatives for st in dec.subtasks}
    for a in index.d.actions:
        if bm and a.is_comm and a.name not in named:
            if a.name not in questions:
                walk(a.effects, a.params[0].name if a.params else None)
        else:
            walk(a.effects)
    if "*" in written:
        return None
    static = {a.name for a in index.d.attributes if a.name not in written}
    values: dict = {}
    undecided: set = set()
    for o in index.d.objects:
        for a in index.attributes_of(o.type):
            if a.name in static:
                values[(o.name, a.name)] = frozenset() if a.is_set else None
    for iv in index.d.initial:
        if iv.agent is not None and iv.agent != me:
            continue            # another agent's belief: not what conditions read
        if iv.attr is None:     # E(myself) = unknown: every attribute of E
            undecided.update(k for k in values if k[0] == iv.entity)
            continue
        key = (iv.entity, iv.attr)
        if key not in values:
            continue
        if iv.value in (UNKNOWN, KNOWN):
            undecided.add(key)
        elif iv.op == "<<=" and isinstance(values[key], frozenset):
            values[key] = values[key] | {iv.value}
        elif iv.op == "=":
            values[key] = iv.value
        else:
            undecided.add(key)
    for key in undecided:
        values.pop(key, None)
    return values or None
