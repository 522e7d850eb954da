"""An action's effects as facts: the leaves in written order with their guards
(eff/eguard, ifcond/ifguard), or, where the net result is the same at every tick, that
result (swrite/satom/sset/sin/stouch without belief management, bwrite/batom with it, and
scopy/sread for a communication action that copies myself's beliefs), so that
encodings/state.lp grounds nothing per leaf. Guarantees: both forms give the same states
(S16: the last write per variable and per set element wins)."""

from __future__ import annotations

from typing import Optional

from ...model import (AttrName, AttrRef, Assign, BeliefLit, ForallEff, IfEff, Lit, Myself,
                      ObjRef, SetAdd, SetRemove, Var)
from .conditions import ConditionWriter
from .domain_index import DomainIndex
from .reads import Reads
from .static import StaticEvaluator
from .values import Values, q, var


class EffectWriter:
    """Writes effect facts into `out`, with condition nodes from `conds` (the "e" stage for
    the leaves' terms and guards)."""

    def __init__(self, conds: ConditionWriter, static: StaticEvaluator, index: DomainIndex,
                 reads: Reads, values: Values, bm: bool, out: list[str]):
        self.cw = conds
        self.st = static
        self.ix = index
        self.rd = reads
        self.values = values
        self.me = index.me
        self.bm = bm
        self.out = out
        self.eff_idx = 0      # global: effect ids are unique, increasing in written order
        self.if_idx = 0

    def write(self, sym, a, effs, env, parts) -> Optional[tuple[str, ...]]:
        """The facts of action a's effects `effs` (ground task sym, parameters env,
        participants parts); the variables a static copy reads (sread), or None."""
        static = None
        copied = None
        if not a.is_comm:
            static = (self.static_belief_effects(sym, effs, env, parts) if self.bm
                      else self.static_effects(sym, effs, env))
        elif self.bm:
            got = self.static_copies(sym, effs, env)
            if got is not None:
                static, copied = got
        if static is None:
            with self.cw.in_stage("e"):
                self.effects(sym, effs, env, (), asking=not a.is_comm)
        else:
            self.out.extend(static)
        return copied

    def effects(self, sym, effs, env, guards, asking: bool) -> None:
        for e in effs:
            if isinstance(e, IfEff):
                r = self.cw.cond(e.cond, env)
                if asking:
                    # S10: myself evaluates the IF when executing the action; ifcond/3 in walk
                    # order, with the guards that make it active (encodings/questions.lp)
                    self.if_idx += 1
                    self.out.append(f"ifcond({sym},{self.if_idx},{r}).")
                    for (gr, pol) in guards:
                        self.out.append(f"ifguard({sym},{self.if_idx},{gr},{pol}).")
                self.effects(sym, e.then, env, guards + ((r, "pos"),), asking)
                self.effects(sym, e.otherwise, env, guards + ((r, "neg"),), asking)
            elif isinstance(e, ForallEff):
                for o in self.ix.objects_of(e.type):
                    e2 = dict(env)
                    e2[e.var] = o.name
                    r = self.cw.cond(e.filter, e2)
                    self.effects(sym, e.body, e2, guards + ((r, "pos"),), asking)
            else:
                op = "set" if isinstance(e, Assign) else ("add" if isinstance(e, SetAdd) else "rem")
                t = e.target
                tb = self.cw.term(t.base, env)
                tag = "plain"
                if t.agent is not None:
                    ag = self.ix.term_value(t.agent, env)
                    if ag != self.me:
                        tag = q(ag)
                attr = self.cw.attr_name(t.attr, env)
                names = [attr] if attr is not None else None
                if names is None:   # T bound to NULL: once per attribute of E, attribute order
                    ev = self.ix.term_value(t.base, env)
                    ob = self.ix.object(ev)
                    names = [a.name for a in self.ix.attributes_of(ob.type)] if ob else []
                for an in names:
                    vt = e.value
                    if isinstance(vt, AttrRef) and attr is None:
                        vt = AttrRef(vt.base, an, vt.agent)
                    vn = self.cw.term(vt, env)
                    self.eff_idx += 1
                    i = self.eff_idx
                    self.out.append(f"eff({sym},{i},{op},{tb},{tag},{q(an)},{vn}).")
                    for (r, pol) in guards:
                        self.out.append(f"eguard({sym},{i},{r},{pol}).")

    def static_effects(self, sym, effs, env) -> Optional[list[str]]:
        """The effects of an action as their net result, when that is the same at every tick:
        without belief management (only myself is written), every leaf unguarded (no IF, no
        FORALL), its target a named entity and its value a constant, no whole-set assignment.
        The last write per atom variable and per set element wins (S16) here, at translation,
        so that encodings/state.lp grounds nothing per effect leaf for such an action (swrite,
        satom, sset, sin, stouch facts; None: the general eff/eguard path)."""
        writes: dict[str, tuple] = {}        # var -> ("atom", value or None) | ("set", {x: in?})
        order: list[str] = []
        for e in effs:
            if not isinstance(e, (Assign, SetAdd, SetRemove)):
                return None
            t = e.target
            if t.agent is not None:
                continue                       # a belief target writes nothing without bm
            if not isinstance(t.base, (Var, ObjRef, Myself)):
                return None
            ent = self.ix.term_value(t.base, env)
            ob = self.ix.object(ent) if isinstance(ent, str) else None
            if ob is None:
                continue                       # an undefined base writes nothing
            attrs = {x.name: x for x in self.ix.attributes_of(ob.type)}
            attr = self.cw.attr_name(t.attr, env)
            names = [attr] if attr is not None else list(attrs)
            for an in names:
                if an not in attrs:
                    continue
                x = self._constant(e.value, env)
                if x is None:
                    return None
                v = var(ent, an)
                if v not in writes:
                    order.append(v)
                if attrs[an].is_set:
                    if isinstance(e, Assign):
                        return None
                    ops = writes.setdefault(v, ("set", {}))[1]
                    ops[x] = isinstance(e, SetAdd)          # the last operation per element
                else:
                    writes[v] = ("atom", x if isinstance(e, Assign) else None)
        facts = []
        for v in order:
            kind, w = writes[v]
            facts.append(f"swrite({sym},{v}).")
            if kind == "atom":
                if w is not None:
                    facts.append(f"satom({sym},{v},{w}).")
            else:
                facts.append(f"sset({sym},{v}).")
                for x, isin in w.items():
                    facts.append(f"stouch({sym},{v},{x}).")
                    if isin:
                        facts.append(f"sin({sym},{v},{x}).")
        return facts

    def static_belief_effects(self, sym, effs, env, parts) -> Optional[list[str]]:
        """With belief management, the net writes of an action per agent (bwrite/batom facts,
        encodings/state.lp), when they are the same at every tick: atom attributes only,
        every leaf an assignment of a constant to a named target, outside any IF, under
        FORALL filters the translator decides (strict: reading only what is static and known
        to myself). A plain target (or one of myself's beliefs, as effects() has it) writes
        myself and every other participant, a belief target E(X).a writes X; the last write
        per agent and variable wins (S16). None: the general eff/eguard path. The
        clean-table's PickObject, ThrowObject and GiveObject are such actions: their effect
        leaves were 40 % of clean_table_7's atoms."""
        writes: dict[tuple, str] = {}
        order: list[tuple] = []
        others = [p for p in parts if p != self.me]

        def leaf(e, env) -> bool:
            if not isinstance(e, Assign):
                return False
            t = e.target
            if not isinstance(t.base, (Var, ObjRef, Myself)):
                return False
            ent = self.ix.term_value(t.base, env)
            ob = self.ix.object(ent) if isinstance(ent, str) else None
            if ob is None:
                return True                    # an undefined base writes nothing
            if not isinstance(t.attr, str) and not isinstance(env.get(t.attr.name), AttrName):
                return False                   # every attribute of E (T bound to NULL)
            an = self.cw.attr_name(t.attr, env)
            at = {x.name: x for x in self.ix.attributes_of(ob.type)}.get(an)
            if at is None:
                return True
            if at.is_set:
                return False
            x = self._constant(e.value, env)
            if x is None:
                return False
            if t.agent is None:
                targets = [self.me] + others
            else:
                if not isinstance(t.agent, (Var, ObjRef, Myself)):
                    return False
                ag = self.ix.term_value(t.agent, env)
                targets = [self.me] + others if ag == self.me else [ag]
            v = var(ent, an)
            for g in targets:
                if (g, v) not in writes:
                    order.append((g, v))
                writes[(g, v)] = x
            return True

        if not self._static_leaves(effs, env, leaf):
            return None
        facts = []
        for g, v in order:
            facts.append(f"bwrite({sym},{q(g)},{v}).")
            facts.append(f"batom({sym},{q(g)},{v},{writes[(g, v)]}).")
        return facts

    def _constant(self, vt, env) -> Optional[str]:
        """An effect's right-hand side as a constant term (a literal, a parameter, a name,
        myself), or None when it reads the state."""
        if isinstance(vt, (Lit, BeliefLit)):
            return self.values.val(vt.value)
        if isinstance(vt, (Var, ObjRef, Myself)):
            return self.values.val(self.ix.term_value(vt, env))
        return None

    def _static_leaves(self, effs, env, leaf, on_filter=None) -> bool:
        """Walk effects for static_belief_effects and static_copies: leaf(e, env) for each
        leaf that applies, FORALL filters decided here (strict; on_filter(filter, env) sees
        each one), False as soon as something is not static (an IF, an undecided filter, a
        leaf or filter refused)."""
        for e in effs:
            if isinstance(e, IfEff):
                return False
            if isinstance(e, ForallEff):
                for o in self.ix.objects_of(e.type):
                    e2 = dict(env)
                    e2[e.var] = o.name
                    passes = self.st.value(e.filter, e2, strict=True)
                    if passes is None or (on_filter is not None and not on_filter(e.filter, e2)):
                        return False
                    if passes and not self._static_leaves(e.body, e2, leaf, on_filter):
                        return False
            elif not leaf(e, env):
                return False
        return True

    def static_copies(self, sym, effs, env) -> Optional[tuple[list[str], tuple[str, ...]]]:
        """A communication action whose every effect copies myself's current belief of a
        named variable to a named agent (`E(B).T = E(A).T` with A myself, the co-presence
        FORALL under a filter the translator decides): scopy(G,X,V) facts, which
        encodings/state.lp applies from myself's state at the tick, instead of eff/eguard
        leaves resolved there (the 16-tape clean-table: most of etgt, later, copyafter,
        lastw). The variables copied and the filters' reads are the action's reads, as the
        leaves' would be (sread, for the schedule and the plan's links). None: the general
        path."""
        copies: list[tuple[str, str]] = []
        reads: set[str] = set()

        def leaf(e, env) -> bool:
            if not isinstance(e, Assign) or e.target.agent is None:
                return False
            t, v = e.target, e.value
            if not (isinstance(v, AttrRef) and v.base == t.base and v.attr == t.attr
                    and v.agent is not None and isinstance(t.base, (Var, ObjRef, Myself))
                    and isinstance(v.agent, (Var, ObjRef, Myself))
                    and isinstance(t.agent, (Var, ObjRef, Myself))):
                return False
            if self.ix.term_value(v.agent, env) != self.me:
                return False
            g = self.ix.term_value(t.agent, env)
            if g == self.me:
                return False
            ent = self.ix.term_value(t.base, env)
            ob = self.ix.object(ent) if isinstance(ent, str) else None
            if ob is None:
                return True
            an = self.cw.attr_name(t.attr, env)
            names = [x.name for x in self.ix.attributes_of(ob.type)]
            for n in ([an] if an is not None else names):
                if n in names:
                    copies.append((g, var(ent, n)))
                    reads.add(var(ent, n))
            return True

        def filter_reads(c, env) -> bool:
            found: set = set()
            self.rd.reads_of(c, env, {}, found)
            if any(not isinstance(en, str) or an is None for en, an in found):
                return False
            reads.update(var(en, an) for en, an in found)
            return True
        if not self._static_leaves(effs, env, leaf, filter_reads):
            return None
        facts = [f"scopy({sym},{q(g)},{v})." for g, v in dict.fromkeys(copies)]
        facts += [f"sread({sym},{v})." for v in sorted(reads)]
        return facts, tuple(sorted(reads))
