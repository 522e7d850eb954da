"""Condition and term nodes, hash-consed: every condition tree of the domain written as
cand/cor/cnot/cimp/ccmp/cmem and tconst/tattr/tbel/tsize/tundef facts with edge/2, equal
ground sub-trees of one stage sharing one node, so that each is evaluated once per tick
(encodings/conditions.lp). A condition static evaluation decides is one childless node
(its truth). Guarantees: a node's number is fixed by the order of the calls, and a node is
shared only within its stage (in_stage; the reason is below)."""

from __future__ import annotations

import contextlib
from typing import Any, Optional

from ...errors import HatpError
from ...model import (NOPOS, And, AttrName, AttrRef, BeliefLit, Compare, Lit, Member, Myself,
                      Not, ObjRef, Or, Quant, Size, Var)
from .domain_index import DomainIndex
from .static import StaticEvaluator
from .values import Values, q, var


class ConditionWriter:
    """Writes the nodes' facts into `out` (the facts in the making, shared with the stages
    that reify alongside: nodes are numbered in the order trees are asked for)."""

    def __init__(self, values: Values, static: StaticEvaluator, index: DomainIndex, me: str,
                 out: list[str]):
        self.values = values
        self.ix = index
        self.me = me
        self.out = out
        self.reified_value = static.reified
        self.nodes: dict[Any, int] = {}           # (stage, key) -> node
        self.node_keys: dict[int, Any] = {}       # node -> key (without its stage)
        self.stage: Any = 0                       # of the conditions being reified (node())
        self.const_raw: dict[int, Any] = {}       # constant node -> its model value
        self.sreads_memo: dict[int, Optional[frozenset]] = {}
        self.next_id = 1

    # ------------------------------------------------------------------ nodes (hash-consed)
    # Nodes are shared between condition trees of one stage only (in_stage), with belief
    # management too. A tick evaluates its conditions in stages: a
    # front task's goal, the preconditions of its alternatives or of the action (stage 0), of
    # an inserted communication action ("comm", belief management); the filters of its i-th
    # binding (stage i), reached when a context of the stage before it passed; an executed
    # action's effects ("e"). A node shared by two stages made the ground program non-tight: the
    # passing of a context of one stage opens a branch whose context of a later stage needs the
    # shared node, and that need supports the node's value, which the first context's truth
    # rests on (reach -> qctx -> ctx -> need -> tval -> ctrue -> passed -> pass -> reach,
    # docs/architecture.md "Positive loops"), so clasp checked unfounded sets over those atoms
    # at every propagation. Nodes of one stage never support a context of the same or an earlier
    # stage, so the program is tight (tests/asp/test_bench_tightness.py).
    def node(self, key, facts) -> int:
        skey = (self.stage, key)
        n = self.nodes.get(skey)
        if n is None:
            n = self.next_id
            self.next_id += 1
            self.nodes[skey] = n
            self.node_keys[n] = key
            for f in facts(n):
                self.out.append(f)
        return n

    def const(self, v) -> int:
        s = self.values.val(v)
        n = self.node(("c", s), lambda n: [f"tconst({n},{s})."])
        self.const_raw[n] = v
        return n

    def static_reads(self, n: int) -> Optional[frozenset]:
        """The variables node n reads (S8: every branch, no short-circuit) when they are the
        same at every tick: every attribute read has a constant base and no agent. None when
        some read depends on the state (a chain E.a.b, a belief E(X).a)."""
        if n in self.sreads_memo:
            return self.sreads_memo[n]
        key = self.node_keys[n]
        kind = key[0]
        if kind in ("c", "undef"):
            r = frozenset()
        elif kind == "a":
            base, a = key[1], key[2]
            if self.node_keys[base][0] != "c":
                r = None
            else:
                ob = self.ix.object(self.const_raw[base]) if isinstance(self.const_raw[base], str) else None
                has = ob is not None and any(x.name == a for x in self.ix.attributes_of(ob.type))
                r = frozenset([var(ob.name, a)]) if has else frozenset()
        elif kind == "b":
            r = None
        else:
            kids = {"size": key[1:2], "and": key[1], "or": key[1], "not": key[1:2],
                    "cmp": key[2:4], "mem": key[1:3], "imp": key[1:3]}[kind]
            r = frozenset()
            for k in kids:
                kr = self.static_reads(k)
                if kr is None:
                    r = None
                    break
                r |= kr
        self.sreads_memo[n] = r
        return r

    def term(self, t, env) -> int:
        if isinstance(t, Lit):
            return self.const(t.value)
        if isinstance(t, BeliefLit):
            return self.const(t.value)
        if isinstance(t, ObjRef):
            return self.const(t.name)
        if isinstance(t, Myself):
            return self.const(self.me)
        if isinstance(t, Var):
            if t.name not in env:
                raise HatpError(t.pos, f"unbound variable {t.name}")
            return self.const(env[t.name])
        if isinstance(t, AttrRef):
            b = self.term(t.base, env)
            a = self.attr_name(t.attr, env)
            if a is None:   # attribute variable bound to NULL in a condition: undefined
                return self.node(("undef",), lambda n: [f"tundef({n})."])
            if t.agent is None:
                return self.node(("a", b, a), lambda n: [f"tattr({n},{b},{q(a)}).", f"edge({n},{b})."])
            g = self.term(t.agent, env)
            return self.node(("b", b, g, a), lambda n: [f"tbel({n},{b},{g},{q(a)}).", f"edge({n},{b}).",
                                                         f"edge({n},{g})."])
        if isinstance(t, Size):
            s = self.term(t.ref, env)
            return self.node(("size", s), lambda n: [f"tsize({n},{s}).", f"edge({n},{s})."])
        raise HatpError(getattr(t, "pos", NOPOS), f"this term cannot be used in a condition: {t!r}")

    def attr_name(self, a, env) -> Optional[str]:
        if isinstance(a, str):
            return a
        v = env.get(a.name)
        if isinstance(v, AttrName):
            return v.name
        if v is None:
            return None
        raise HatpError(a.pos, f"{a.name} is not an attribute")

    @contextlib.contextmanager
    def in_stage(self, stage):
        """Reify with the nodes of `stage` (node()). With belief management as well: there
        the communication actions' preconditions are a stage of their own
        ("comm", grounding.Grounder.action()), so the program is tight there too (docs/architecture.md,
        "Positive loops")."""
        old = self.stage
        self.stage = stage
        try:
            yield
        finally:
            self.stage = old

    def cond(self, c, env) -> int:
        # a condition (or part) decided in every state is one node without children: no tree
        # to evaluate at every tick (Rover's can_traverse, an EXIST over the tuples of a static
        # predicate, was a tree of 30 nodes per navigate precondition)
        v = self.reified_value(c, env)
        if v is not None:
            return self.truth(v)
        # ... and its decided parts are left out of the undecided rest: true conjuncts, false
        # disjuncts, the objects of a FORALL or EXIST whose part is decided
        if isinstance(c, And):
            kids = tuple(self.cond(x, env) for x in c.items if self.reified_value(x, env) is not True)
            if len(kids) == 1:
                return kids[0]
            return self.node(("and", kids), lambda n: [f"cand({n})."] + [f"edge({n},{k})." for k in kids])
        if isinstance(c, Or):
            kids = tuple(self.cond(x, env) for x in c.items if self.reified_value(x, env) is not False)
            return self.node(("or", kids), lambda n: [f"cor({n})."] + [f"edge({n},{k})." for k in kids])
        if isinstance(c, Not):
            k = self.cond(c.item, env)
            return self.node(("not", k), lambda n: [f"cnot({n},{k}).", f"edge({n},{k})."])
        if isinstance(c, Compare):
            l = self.term(c.left, env)
            r = self.term(c.right, env)
            op = {"==": "eq", "!=": "ne", "<": "lt", "<=": "le", ">": "gt", ">=": "ge"}[c.op]
            return self.node(("cmp", op, l, r), lambda n: [f"ccmp({n},{op},{l},{r}).", f"edge({n},{l}).",
                                                           f"edge({n},{r})."])
        if isinstance(c, Member):
            x = self.term(c.elem, env)
            s = self.term(c.set_ref, env)
            pol = "neg" if c.negated else "pos"
            return self.node(("mem", x, s, pol), lambda n: [f"cmem({n},{x},{s},{pol}).", f"edge({n},{x}).",
                                                            f"edge({n},{s})."])
        if isinstance(c, Quant):
            parts = []
            for o in self.ix.objects_of(c.type):
                e2 = dict(env)
                e2[c.var] = o.name
                fv, bv = self.reified_value(c.filter, e2), self.reified_value(c.body, e2)
                if fv is not None and bv is not None and \
                        ((not fv) or bv if c.kind == "forall" else not (fv and bv)):
                    continue        # this object's part is true (FORALL) or false (EXIST)
                if fv is True:      # its part is its body
                    parts.append(self.cond(c.body, e2))
                    continue
                if c.kind != "forall" and bv is True:      # its part is its filter
                    parts.append(self.cond(c.filter, e2))
                    continue
                f = self.cond(c.filter, e2)
                b = self.cond(c.body, e2)
                if c.kind == "forall":
                    parts.append(self.node(("imp", f, b), lambda n, f=f, b=b: [f"cimp({n},{f},{b}).",
                                                                              f"edge({n},{f}).", f"edge({n},{b})."]))
                else:
                    parts.append(self.node(("and", (f, b)), lambda n, f=f, b=b: [f"cand({n}).", f"edge({n},{f}).",
                                                                                f"edge({n},{b})."]))
            kids = tuple(parts)
            kind = "and" if c.kind == "forall" else "or"
            return self.node((kind, kids), lambda n: [f"c{kind}({n})."] + [f"edge({n},{k})." for k in kids])
        raise HatpError(getattr(c, "pos", NOPOS), f"unsupported condition {c!r}")

    def truth(self, v: bool) -> int:
        """The node of a condition decided by static evaluation (StaticEvaluator.value): an empty AND (true) or OR (false)."""
        if v:
            return self.node(("and", ()), lambda n: [f"cand({n})."])
        return self.node(("or", ()), lambda n: [f"cor({n})."])
