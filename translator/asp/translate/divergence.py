"""Belief divergence: which agent may believe otherwise than myself about which variable, and
when (S10, S15), so that a communication action is foreseen only where a read may need one;
and which variables myself may come not to know (the variables a question can be about).

Divergence(network, ...) answers on the ground network: divergence() the (E, a, P) that may
differ and after which actions, divergent_before(sym) those that may differ when action sym
comes, comm_bounds() the communication actions that can come before each action (for the
horizon and the windows). Guarantees: over-approximations (None: anything may differ), so
that a bound built on them is sound.

Which variables myself may come not to know (may_become_unknown):
Which state variables myself may come not to know (S10, S16): the variables a question
can be about.

A question is asked when a condition myself evaluates reads a variable whose myself-value is
UNKNOWN. The ASP program can ask only about variables it has a question action for (qact/3),
so the translator must foresee every such variable: those myself does not know initially,
and those an effect can make UNKNOWN to myself. S16 copies UNKNOWN as it is, so an
assignment whose right-hand side is the literal `unknown`, another agent's belief, or a
variable myself may not know, written to myself, makes it unknown to myself.

The analysis is over the ground actions the decomposition can reach, flow-insensitive and
coarse (IF conditions and FORALL filters are taken to hold; a target or a read whose entity,
attribute or agent is not a name stands for all of them), so it over-approximates: a
variable it misses would be a question the ASP planner cannot ask, one too many only costs
a few facts.
"""

from __future__ import annotations

from typing import Iterable, Optional

from ...model import (AGENT, KNOWN, UNKNOWN, Action, And, Assign, AttrName, AttrRef, BeliefLit,
                      Compare, ForallEff, IfEff, Lit, Myself, ObjRef, Quant, SetAdd, SetRemove,
                      Var)
from .domain_index import DomainIndex
from .graphs import predecessors
from .reads import Reads
from .static import UNDECIDED, StaticEvaluator


class Divergence:
    """The divergence analyses over one ground network (its tasks, decompositions and root
    tasks, as network.Network holds them); each computed once, on first use."""

    def __init__(self, net, index: DomainIndex, static: StaticEvaluator, reads: Reads,
                 bm: bool, variants: tuple = ()):
        self.net = net
        self.ix = index
        self.d = index.d
        self.st = static
        self.rd = reads
        self.me = index.me
        self.bm = bm
        self.variants = variants
        self._divergent: object = False                 # divergence(), once computed
        self._prim_bits: Optional[dict] = None
        self._gen: dict[str, frozenset] = {}          # divergence(): what each action sets apart
        self._kill: dict[str, frozenset] = {}         # ... and what it makes agree
        self._before: Optional[dict] = None           # divergent_before(), once computed
        self._may_precede: Optional[dict] = None

    def comm_bounds(self) -> dict[str, int]:
        """Action -> the number of communication actions that can come before each action, for
        the windows and the horizon (none without belief management): one per participant P
        other than myself and per read of its preconditions on which P may then believe
        otherwise than myself (S10, `divergence`)."""
        bound: dict[str, int] = {}
        if not self.bm:
            return bound
        for sym, gt, a, env in self.net.ground_actions():
            others = dict.fromkeys(gt.args[i] for i in a.participant_indexes
                                   if isinstance(gt.args[i], str) and gt.args[i] != self.me)
            bound[sym] = sum(self.count_reads(a.preconditions, env, p, sym) for p in others)
        return bound

    def divergence(self) -> Optional[dict]:
        """(E, a, P) -> the actions (a bit set over the ground primitives, -1: from the
        start) after which agent P's belief of E.a may differ from myself's (None in a
        place: any), or None when anything may (a belief sweep). Only a read of such a
        variable can insert a communication action for P before an action (S10).
        - From the start: a statement sets P's belief apart (`E(P).a = ...`, `E(P) =
          unknown`), or myself's own value alone (`E(myself).a`, unknown/known).
        - After an action W: W writes myself's E.a and P does not take part in it (S15:
          effects apply to myself and the participants), unless W gives P the same constant
          (`FORALL(Agent X, {X != A;}, {A(X).h = O;})` beside `A.h = O`); or W writes P's
          belief otherwise.
        A communication action's effects that pass on its actor's belief (the actor being
        myself) keep P's belief myself's; its other effects count from the start; a question
        ends the plan (as in static_state). Computed once, on the ground actions of the task
        trees."""
        if self._divergent is not False:
            return self._divergent
        if self.variants:
            self._divergent = None
            return None
        me = self.me
        others = tuple(a for a in self.d.agents if a != me)
        out: dict = {}

        def add(triples, bits):
            for t in triples:
                out[t] = out.get(t, 0) | bits
        start = set()
        for iv in self.d.initial:
            if iv.agent is not None and iv.agent != me:
                start.add((iv.entity, iv.attr, iv.agent))
            elif iv.agent == me or iv.value in (UNKNOWN, KNOWN):
                start.add((iv.entity, iv.attr, None))
        add(start, -1)
        questions = {v for k, v in self.d.belief_management if k == "question"}
        named = {st.task for m in self.d.methods for dec in m.alternatives for st in dec.subtasks}
        bit = self.primitive_bits()
        for sym, gt, a, env in self.net.ground_actions():
            found: set = set()
            kills: set = set()
            if self.bm and a.is_comm and a.name not in named:
                if a.name not in questions and a.params:
                    self.diverging(a.effects, env, {me}, a.params[0].name, others, found, kills)
                add(found, -1)
                continue
            parts = {gt.args[i] for i in a.participant_indexes if isinstance(gt.args[i], str)}
            self.diverging(a.effects, env, parts, None, others, found, kills)
            add(found, bit[sym])
            self._gen[sym], self._kill[sym] = frozenset(found), frozenset(kills)
        self._divergent = out
        return out

    def divergent_before(self, sym: str) -> Optional[frozenset]:
        """The (E, a, P) of divergence that may hold when action `sym` comes, or None (any).
        Where `sym` directly follows a primitive sibling W in a decomposition in written
        order, what holds then is what held before W, less what W makes agree (it gives
        myself and P the same constant: P takes part, or is told), plus what W sets apart;
        elsewhere, whatever may have happened before it (may_precede). A fixpoint over the
        ground decompositions (clean-table: GiveObject(A, O, B) right after PickObject(A, O),
        which shows everyone what A holds, reads no hand anyone may believe otherwise)."""
        if self.divergence() is None:
            return None
        if self._before is None:
            self._before = self._divergence_fixpoint()
        return self._before.get(sym, frozenset())

    def _divergence_fixpoint(self) -> dict[str, frozenset]:
        div = self.divergence()
        pre = self.may_precede()
        prims = [sym for sym, gt in self.net.tasks.items() if gt.primitive]
        base = {}
        for sym in prims:
            before = pre.get(sym, 0)
            base[sym] = frozenset(t for t, bits in div.items() if bits == -1 or bits & before)
        follows: dict[str, list[str]] = {}
        loose: set[str] = set(self.net.root_syms)
        for syms, after in (d for decs in self.net.dec_children.values() for d in decs):
            for i, c in enumerate(syms):
                if not self.net.tasks[c].primitive:
                    continue
                w = syms[i - 1] if i > 0 and after is None else None
                if w is not None and w in self._gen:
                    follows.setdefault(c, []).append(w)
                else:
                    loose.add(c)
        out = {sym: (base[sym] if sym in loose or sym not in follows else frozenset()) for sym in prims}
        changed = True
        while changed:
            changed = False
            for sym, ws in follows.items():
                v = set(out[sym])
                for w in ws:
                    v |= (out[w] - self._kill[w]) | self._gen[w]
                if len(v) != len(out[sym]):
                    out[sym] = frozenset(v)
                    changed = True
        return out

    def primitive_bits(self) -> dict[str, int]:
        """A bit per ground primitive of the task trees (the sets of may_precede)."""
        if self._prim_bits is None:
            self._prim_bits = {sym: 1 << i for i, sym in
                               enumerate(s for s, gt in self.net.tasks.items() if gt.primitive)}
        return self._prim_bits

    def may_precede(self) -> dict[str, int]:
        """Task -> the ground primitives (bits) that may come before it starts in some plan:
        those of every root task that is not ordered after its root, and of every sibling
        not ordered after it or after an ancestor, in any decomposition. A fixpoint over the
        task graph (recursive tasks)."""
        if self._may_precede is not None:
            return self._may_precede
        bit = self.primitive_bits()
        inside: dict[str, int] = {sym: bit.get(sym, 0) for sym in self.net.tasks}
        changed = True
        while changed:
            changed = False
            for sym, decs in self.net.dec_children.items():
                v = inside[sym]
                for syms, _ in decs:
                    for c in syms:
                        v |= inside.get(c, 0)
                if v != inside[sym]:
                    inside[sym] = v
                    changed = True

        def earlier(syms, after):
            """Per sibling: the siblings that may come before it (not ordered after it)."""
            n = len(syms)
            if after is None:
                return [range(i) for i in range(n)]
            succ = {i: set() for i in range(n)}
            for i, js in after.items():
                for j in js:
                    succ[j].add(i)
            out = []
            for i in range(n):
                later = predecessors(succ, i)     # the closure of "ordered after i"
                out.append([j for j in range(n) if j != i and j not in later])
            return out
        pre: dict[str, int] = {}
        work = []

        def offer(sym, v):
            if v & ~pre.get(sym, 0) or sym not in pre:
                pre[sym] = pre.get(sym, 0) | v
                work.append(sym)
        roots = self.net.root_syms
        for i, js in enumerate(earlier(roots, self.net.root_after)):
            v = 0
            for j in js:
                v |= inside.get(roots[j], 0)
            offer(roots[i], v)
        while work:
            sym = work.pop()
            for syms, after in self.net.dec_children.get(sym, []):
                for i, js in enumerate(earlier(syms, after)):
                    v = pre[sym]
                    for j in js:
                        v |= inside.get(syms[j], 0)
                    offer(syms[i], v)
        self._may_precede = pre
        return pre

    def diverging(self, effs, env, parts, actor, others, out: set, kills: Optional[set] = None) -> None:
        """divergence()'s triples for one ground action's effects (env: its parameters) into
        out, and into kills those it makes agree (a constant given to myself and to P)."""
        def key(t):
            ent, an = self.rd.read_key(t, env, {})
            return (ent if isinstance(ent, str) else None), an

        def const(v):
            if isinstance(v, (Var, ObjRef, Lit)):
                x = self.st.term(v, env)
                return None if x is UNDECIDED else ("v", x)
            return None

        def agent_of(t, bound=None):
            if isinstance(t, Myself):
                return self.me
            if isinstance(t, Var):
                if t.name == bound:
                    return "*bound"
                x = env.get(t.name)
                return x if isinstance(x, str) else None
            if isinstance(t, ObjRef):
                return t.name
            return None

        # myself's unconditional assignments of a constant, and who else gets it
        plain = {}
        for e in effs:
            if isinstance(e, Assign) and e.target.agent is None:
                k, c = key(e.target), const(e.value)
                if None not in k and c is not None:
                    plain[k] = c
        covered: dict = {}
        matched: set = set()
        for e in effs:
            if isinstance(e, Assign) and e.target.agent is not None:
                k = key(e.target)
                x = agent_of(e.target.agent)
                if k in plain and const(e.value) == plain[k] and x is not None:
                    covered.setdefault(k, set()).add(x)
                    matched.add(id(e))
            elif isinstance(e, ForallEff) and e.type == AGENT:
                conds = e.filter.items if isinstance(e.filter, And) else ()
                excl = set()
                ok = True
                for c in conds:
                    if isinstance(c, Compare) and c.op == "!=" and c.left == Var(e.var):
                        x = agent_of(c.right)
                        if x is None:
                            ok = False
                        excl.add(x)
                    else:
                        ok = False
                if not ok:
                    continue
                for b in e.body:
                    if isinstance(b, Assign) and agent_of(b.target.agent, e.var) == "*bound":
                        k = key(b.target)
                        if k in plain and const(b.value) == plain[k]:
                            covered.setdefault(k, set()).update(set(others) - excl)
                            matched.add(id(b))

        def passes_on(e) -> bool:
            v, t = e.value, e.target
            return (isinstance(e, Assign) and isinstance(v, AttrRef) and isinstance(v.agent, Var)
                    and v.agent.name == actor and v.attr == t.attr and v.base == t.base)

        def walk(items, top, bound):
            for e in items:
                if isinstance(e, (Assign, SetAdd, SetRemove)):
                    if id(e) in matched or (actor is not None and passes_on(e)):
                        continue
                    ent, an = key(e.target)
                    if e.target.agent is None:
                        safe = parts | (covered.get((ent, an), set())
                                        if top and isinstance(e, Assign) and (ent, an) in plain else set())
                        for p in others:
                            if p not in safe:
                                out.add((ent, an, p))
                    else:
                        x = agent_of(e.target.agent)
                        out.add((ent, an, None if x is None or x == self.me or
                                 (isinstance(e.target.agent, Var) and e.target.agent.name in bound) else x))
                elif isinstance(e, IfEff):
                    walk(e.then, False, bound)
                    walk(e.otherwise, False, bound)
                elif isinstance(e, ForallEff):
                    walk(e.body, False, bound | {e.var})
        walk(effs, True, frozenset())
        if kills is not None:
            for k in plain:
                for p in (parts | covered.get(k, set())) & set(others):
                    kills.add((k[0], k[1], p))

    def count_reads(self, c, env, agent: str, sym: str) -> int:
        """The reads of c (S8: every link of a chain; a quantifier's body once per object)
        on which `agent` may believe otherwise than myself when action `sym` comes
        (divergence, may_precede): the communication actions for it that can come before
        the action."""
        div = None if self.divergence() is None else self.divergent_before(sym)
        n = 0

        def may_differ(ent, an) -> bool:
            if div is None:
                return True
            for (e, a, p) in div:
                if p is not None and p != agent:
                    continue
                if a is not None and an is not None and a != an:
                    continue
                if e is None or self.rd.may_name(ent, e):
                    return True
            return False

        def walk(x, env):
            nonlocal n
            if isinstance(x, AttrRef):
                if may_differ(*self.rd.read_key(x, env, {})):
                    n += 1
                walk(x.base, env)
                walk(x.agent, env)
            elif isinstance(x, Quant):
                for o in self.ix.objects_of(x.type):
                    inner = dict(env, **{x.var: o.name})
                    walk(x.filter, inner)
                    walk(x.body, inner)
            elif isinstance(x, (tuple, list)):
                for y in x:
                    walk(y, env)
            elif hasattr(x, "__dataclass_fields__"):
                for f in x.__dataclass_fields__:
                    if f != "pos":
                        walk(getattr(x, f), env)
        walk(c, env)
        return n


ANY = None        # a target or read that is not a name: every entity, attribute or agent
NOT_ME = object()  # an agent variable that is never myself (a FORALL filter says so)
_UNBOUND = object()


def may_become_unknown(me: str, actions: Iterable[tuple[Action, tuple, dict]],
                       initially: Iterable[tuple[str, str]],
                       variables: Iterable[tuple[str, str]]) -> set[tuple[str, str]]:
    """The variables (E, a) among `variables` whose myself-value may be UNKNOWN at some tick,
    given those UNKNOWN initially and the ground actions (action, arguments, parameter
    environment) that may run."""
    actions = list(actions)
    unknown: set[tuple[Optional[str], Optional[str]]] = set(initially)
    while True:
        found = set(unknown)
        for action, args, env in actions:
            for target in _writes_of_unknown(action, args, env, me, unknown):
                found.add(target)
        if found == unknown:
            break
        unknown = found
    return {(e, a) for e, a in variables if _overlaps(unknown, e, a)}


def _same(x, y) -> bool:
    """Whether two names (either may be ANY) may stand for the same thing."""
    return x is ANY or y is ANY or x == y


def _overlaps(pairs, entity, attr) -> bool:
    """Whether (entity, attribute), either part ANY, may be one of the pairs."""
    return any(_same(pe, entity) and _same(pa, attr) for pe, pa in pairs)


def _writes_of_unknown(action: Action, args: tuple, env: dict, me: str, unknown):
    """The (entity, attribute) targets, ANY where not a name, that an effect of the action
    may set to a value myself does not know, in myself's own state."""
    if action.is_comm and len(args) >= 4:
        # the implicit effect E(B).T = E(A).T (docs/language.md section 7)
        speaker, hearer, entity, attr = args[:4]
        if hearer == me and speaker != me:
            yield entity, _attr_name(attr)
    yield from _leaves(action.effects, env, me, unknown)


def _leaves(effects, env, me, unknown):
    for eff in effects:
        if isinstance(eff, IfEff):
            yield from _leaves(eff.then, env, me, unknown)
            yield from _leaves(eff.otherwise, env, me, unknown)
        elif isinstance(eff, ForallEff):
            bound = NOT_ME if _excludes_me(eff, env, me) else _UNBOUND
            yield from _leaves(eff.body, {**env, eff.var: bound}, me, unknown)
        elif isinstance(eff, Assign):
            tgt = eff.target
            agent = ANY if tgt.agent is None else _name(tgt.agent, env, me)
            if tgt.agent is not None and agent not in (ANY, me):
                continue            # another agent's belief only
            entity = _entity(tgt.base, env, me)
            value = eff.value
            if _copies_every_attribute(tgt, value, env, me):
                # E(X).T = E(Y).T with T NULL: once per attribute (S16), each from its own
                entity_read = _entity(value.base, env, me)
                for pe, pa in list(unknown):
                    if _same(pe, entity_read):
                        yield entity, pa
            elif _may_be_unknown(value, env, me, unknown):
                yield entity, _attr(tgt.attr, env)


def _excludes_me(eff: ForallEff, env, me) -> bool:
    """Whether the FORALL's filter says `X != A` (or `A != X`) with A myself: its variable
    is then never myself."""
    for c in eff.filter.items:
        if isinstance(c, Compare) and c.op == "!=":
            for a, b in ((c.left, c.right), (c.right, c.left)):
                if isinstance(a, Var) and a.name == eff.var and _name(b, env, me) == me:
                    return True
    return False


def _copies_every_attribute(tgt: AttrRef, value, env, me) -> bool:
    return (isinstance(value, AttrRef) and isinstance(tgt.attr, Var) and
            isinstance(value.attr, Var) and tgt.attr.name == value.attr.name and
            _attr(tgt.attr, env) is ANY and
            (value.agent is None or _name(value.agent, env, me) == me))


def _may_be_unknown(term, env, me, unknown) -> bool:
    """Whether the value of `term`, read by myself, may be UNKNOWN (or KNOWN)."""
    if isinstance(term, BeliefLit):
        return True
    if not isinstance(term, AttrRef):
        return False
    if term.agent is not None:
        agent = _name(term.agent, env, me)
        if agent != me:
            return True      # another agent's belief (or an agent not known here)
    return _overlaps(unknown, _entity(term.base, env, me), _attr(term.attr, env))


def _name(term, env, me) -> Optional[str]:
    if isinstance(term, ObjRef):
        return term.name
    if isinstance(term, Myself):
        return me
    if isinstance(term, Var):
        v = env.get(term.name, _UNBOUND)
        if v is NOT_ME:
            return NOT_ME
        return v if isinstance(v, str) else ANY
    return ANY        # a chain: any entity


def _entity(term, env, me) -> Optional[str]:
    e = _name(term, env, me)
    return ANY if e is NOT_ME else e


def _attr(attr, env) -> Optional[str]:
    if isinstance(attr, str):
        return attr
    return _attr_name(env.get(attr.name, _UNBOUND))


def _attr_name(value) -> Optional[str]:
    if isinstance(value, AttrName):
        return value.name
    return ANY        # NULL (every attribute) or not bound
