"""Hypothesis strategies: random small well-formed HATP scenarios built as model values.

`domains()` builds a Domain directly with the constructors of translator/model.py (no parser):
a few entity types and objects, one to three agents (myself sometimes), atom and set
attributes with entity, Agent, int, bool, string and number values (some static, used by
costs), 2..6 methods with 1..3 alternatives, goals, SELECT / SELECTONCE / SELECTORDERED,
subtasks with orderings (unordered siblings included), recursion (a method calling itself,
guarded by a goal or just bounded by --max-steps / --max-depth), IF, FORALL and set effects,
belief reads and writes, integer and decimal costs and durations (literals, static attributes,
functions of tests/strategy_costs.py), belief divergences of every kind of Table 1 and a world
block, and a problem with 1..3 root tasks (sometimes a goal). Sometimes large costs, penalties
and weights near clingo's 32-bit range (`_Gen.large_costs`, `large_weights`), kept where the
ASP planner accepts them (`fits_asp`).

`domains_with_rules()` adds random social rules of all five kinds (random weights, penalties
and priorities). `plan_options()` draws the small bounds the tests use (the exhaustive
procedural planner must finish in well under a second).

`belief_configurations()` draws belief configurations of the clean-the-table family of the
paper (bench/generate.py writes the scenario; tests/properties/test_beliefs_property.py uses them).

Every domain is well-formed per docs/language.md: every name is declared, arities and types agree
(a comparison relates values of one type, `<` only numbers, `in` an element of the set's
type), effects never write static attributes, `known` is never myself's value, `E(A)` forms
appear only when myself is declared, communication actions have the prototype
(Agent A, Agent B, Entity E, Attribute T).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from fractions import Fraction
from typing import Optional

from hypothesis import strategies as st

from translator.model import (AGENT, ATTRIBUTE, ENTITY, KNOWN, UNKNOWN, Action, And, Assign,
                              AttrRef, Attribute, BeliefLit, BinOp, Binding, Call, Compare,
                              Decomposition, Domain, EffortBalancing, EntityType, ForallEff,
                              IfEff, InitialValue, IntricateLinks, Lit, Member, Method, Myself,
                              Not, Obj, ObjRef, Or, Param, PatternStep, Problem, Quant, SetAdd,
                              SetRemove, Size, StrVal, Subtask, UndesirableSequence,
                              UndesirableState, Var, WastedTime)
from translator.options import PlanOptions

COSTS_MODULE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "strategy_costs.py")

TYPE_NAMES = ("Item", "Place", "Tool")
AGENT_NAMES = ("R", "H1", "H2")
STRINGS = ("robot", "human")


# --------------------------------------------------------------------------- the generator

class _Gen:
    """One random domain under construction; `draw` is hypothesis's draw."""

    def __init__(self, draw):
        self.draw = draw
        self.counter = 0

    # small helpers around draw -------------------------------------------------------
    def bool(self, p: float = 0.5) -> bool:
        # A weighted coin that shrinks towards False (features off).
        return self.draw(st.integers(0, 999)) >= 1000 - int(p * 1000)

    def pick(self, seq):
        seq = list(seq)
        return seq[self.draw(st.integers(0, len(seq) - 1))]

    def int(self, lo: int, hi: int) -> int:
        return self.draw(st.integers(lo, hi))

    def fresh(self, prefix: str) -> str:
        self.counter += 1
        return f"{prefix}{self.counter}"

    # the fact database ---------------------------------------------------------------
    def factdatabase(self) -> None:
        n_types = self.int(1, 2)
        self.types = [EntityType(TYPE_NAMES[i]) for i in range(n_types)]
        self.type_names = [t.name for t in self.types]
        n_agents = self.int(1, 3)
        self.agents = list(AGENT_NAMES[:n_agents])
        self.myself: Optional[str] = "R" if self.bool(0.8) else None
        self.humans = [a for a in self.agents if a != self.myself]
        objects: list[Obj] = [Obj(a, AGENT) for a in self.agents]
        for t in self.type_names:
            for k in range(self.int(1, 3)):
                objects.append(Obj(f"{t.upper()}{k}", t))
        self.objects = objects
        value_types = self.type_names + [AGENT, "int", "bool"]
        attrs: list[Attribute] = []
        for owner in [AGENT] + self.type_names:
            names = set()
            if owner == AGENT and self.bool(0.5):
                attrs.append(Attribute(AGENT, "kind", True, False, "string"))
                names.add("kind")
            if self.bool(0.4):
                attrs.append(Attribute(owner, "w", True, False, "int"))  # static, for costs
                names.add("w")
            for k in range(self.int(1, 3)):
                is_set = self.bool(0.35)
                vt = self.pick(value_types if not is_set else self.type_names + [AGENT, "int"])
                if not is_set and self.bool(0.05):
                    vt = self.pick([ENTITY, "number"])
                name = f"{'s' if is_set else 'a'}{k}{owner[0].lower()}"
                attrs.append(Attribute(owner, name, False, is_set, vt))
        self.attrs = attrs

    def objs_of(self, t: str) -> list[str]:
        if t == ENTITY:
            return [o.name for o in self.objects]
        return [o.name for o in self.objects if o.type == t]

    def attrs_of(self, t: str, *, dynamic: Optional[bool] = None,
                 is_set: Optional[bool] = None) -> list[Attribute]:
        if t not in self.type_names and t != AGENT:
            return []
        return [a for a in self.attrs if a.owner == t
                and (dynamic is None or a.static != dynamic)
                and (is_set is None or a.is_set == is_set)]

    def random_value(self, vt: str):
        if vt == "int":
            return self.int(0, 3)
        if vt == "number":
            x = Fraction(self.int(0, 12), 4)
            return int(x) if x.denominator == 1 else x
        if vt == "bool":
            return self.bool()
        if vt == "string":
            return StrVal(self.pick(STRINGS))
        return self.pick(self.objs_of(vt))

    def other_value(self, vt: str, v):
        """A value of type vt different from v (NULL included)."""
        if vt == "int":
            cands = [0, 1, 2, 3]
        elif vt == "number":
            cands = [0, Fraction(1, 2), 2]
        elif vt == "bool":
            cands = [True, False]
        elif vt == "string":
            cands = [StrVal(s) for s in STRINGS]
        else:
            cands = self.objs_of(vt)
        cands = [c for c in cands + [None] if c != v or type(c) is not type(v)]
        return self.pick(cands)

    # terms -------------------------------------------------------------------------
    def entity_bases(self, env: dict[str, str]) -> list[tuple[object, str]]:
        """(term, type) pairs that can be the base of an attribute reference."""
        out: list[tuple[object, str]] = []
        for name, t in env.items():
            if t in self.type_names or t == AGENT:
                out.append((Var(name), t))
        for o in self.objects:
            out.append((ObjRef(o.name), o.type))
        if self.myself is not None:
            out.append((Myself(), AGENT))
        return out

    def base(self, env, focus: Optional[str] = None, want=lambda t: True):
        """A base term (variable, object, myself, sometimes a chain) whose type satisfies want."""
        if focus is not None and want(env[focus]) and self.bool(0.85):
            return Var(focus), env[focus]
        cands = [(b, t) for b, t in self.entity_bases(env) if want(t)]
        vars_first = [(b, t) for b, t in cands if isinstance(b, Var)]
        if vars_first and self.bool(0.7):
            cands = vars_first
        if not cands:
            return None
        b, t = self.pick(cands)
        if self.bool(0.15):  # a chain through an entity-valued atom attribute
            links = [a for a in self.attrs_of(t, is_set=False)
                     if (a.value_type in self.type_names or a.value_type == AGENT)
                     and want(a.value_type)]
            if links:
                a = self.pick(links)
                return AttrRef(b, a.name), a.value_type
        return b, t

    def agent_term(self, env):
        cands = [Var(n) for n, t in env.items() if t == AGENT] + [ObjRef(a) for a in self.agents]
        if self.myself is not None:
            cands.append(Myself())
        return self.pick(cands)

    def value_term(self, env, vt: str, *, null: bool = True, reads: bool = True):
        """A term of value type vt: a literal, variable, object, NULL or an attribute read."""
        choices = []
        if vt in ("int", "number"):
            choices.append(lambda: Lit(self.random_value(vt)))
        elif vt == "bool":
            choices.append(lambda: Lit(self.bool()))
        elif vt == "string":
            choices.append(lambda: Lit(StrVal(self.pick(STRINGS))))
        else:
            vars_ = [n for n, t in env.items()
                     if t == vt or (vt == ENTITY and t not in ("int", "number", "bool", "string", ATTRIBUTE))]
            if vars_:
                choices.append(lambda: Var(self.pick(vars_)))
                choices.append(lambda: Var(self.pick(vars_)))
            choices.append(lambda: ObjRef(self.pick(self.objs_of(vt))))
            if vt == AGENT and self.myself is not None:
                choices.append(lambda: Myself())
        if null and self.bool(0.2):
            return Lit(None)
        if reads and self.bool(0.2):
            bases = [(b, t) for b, t in self.entity_bases(env)
                     if any(a.value_type == vt for a in self.attrs_of(t, is_set=False))]
            if bases:
                b, t = self.pick(bases)
                a = self.pick([a for a in self.attrs_of(t, is_set=False) if a.value_type == vt])
                return AttrRef(b, a.name)
        return self.pick(choices)()

    # conditions ----------------------------------------------------------------------
    def cond(self, env, depth: int = 0, focus: Optional[str] = None, beliefs: bool = True):
        kinds = ["cmp"] * 6 + ["member"] * 3 + ["size"]
        if beliefs and self.myself is not None and self.humans:
            kinds += ["belief"] * 2
        if depth < 1:
            kinds += ["or", "not", "quant", "quant"]
        kind = self.pick(kinds)
        if kind == "cmp":
            b = self.base(env, focus, lambda t: bool(self.attrs_of(t, is_set=False)))
            if b is None:
                return TRUE_
            base, t = b
            a = self.pick(self.attrs_of(t, is_set=False))
            ref = AttrRef(base, a.name)
            if a.value_type in ("int", "number"):
                op = self.pick(["==", "!=", "<", "<=", ">", ">="])
            else:
                op = "==" if self.bool(0.4) else "!="
            return Compare(op, ref, self.value_term(env, a.value_type))
        if kind in ("member", "size"):
            b = self.base(env, focus, lambda t: bool(self.attrs_of(t, is_set=True)))
            if b is None:
                return self.cond(env, depth, focus, beliefs) if kind == "size" else TRUE_
            base, t = b
            a = self.pick(self.attrs_of(t, is_set=True))
            ref = AttrRef(base, a.name)
            if kind == "size":
                return Compare(self.pick(["==", "!=", "<", "<=", ">", ">="]), Size(ref),
                               Lit(self.int(0, 2)))
            return Member(self.value_term(env, a.value_type, null=False, reads=False), ref,
                          negated=self.bool(0.5))
        if kind == "belief":
            b = self.base(env, focus, lambda t: bool(self.attrs_of(t)))
            if b is None or isinstance(b[0], AttrRef):
                return TRUE_
            base, t = b
            a = self.pick(self.attrs_of(t))
            ref = AttrRef(base, a.name, agent=self.agent_term(env))
            if self.bool(0.7) or a.is_set:
                return Compare(self.pick(["==", "!="]), ref, BeliefLit(self.pick([UNKNOWN, KNOWN])))
            return Compare(self.pick(["==", "!="]), ref, self.value_term(env, a.value_type, reads=False))
        if kind == "or":
            return Or(tuple(_and(self.cond(env, depth + 1, focus, beliefs))
                            for _ in range(self.int(2, 3))))
        if kind == "not":
            return Not(_and(self.cond(env, depth + 1, focus, beliefs)))
        # quantifier over a type, filter and body about the bound variable
        t = self.pick(self.type_names + [AGENT])
        v = self.fresh("Q")
        env2 = dict(env)
        env2[v] = t
        filt = _and(self.cond(env2, depth + 1, v, beliefs)) if self.bool(0.5) else And(())
        body = _and(self.cond(env2, depth + 1, v, beliefs))
        return Quant(self.pick(["forall", "exist"]), t, v, filt, body)

    def conds(self, env, lo: int, hi: int, focus=None, beliefs=True) -> And:
        n = lo if self.bool(0.4) else self.int(lo, hi)     # few conditions: more plans exist
        items = [self.cond(env, 0, focus, beliefs) for _ in range(n)]
        return And(tuple(c for c in items if c != TRUE_))

    # effects --------------------------------------------------------------------------
    def effect(self, env, depth: int = 0, focus: Optional[str] = None):
        kinds = ["assign"] * 5 + ["add"] * 2 + ["remove"]
        if self.myself is not None and self.humans:
            kinds += ["belief"]
        if depth < 1:
            kinds += ["if", "forall"]
        kind = self.pick(kinds)
        if kind in ("assign", "belief"):
            b = self.base(env, focus, lambda t: bool(self.attrs_of(t, dynamic=True, is_set=False)))
            if b is None:
                return None
            base, t = b
            a = self.pick(self.attrs_of(t, dynamic=True, is_set=False))
            if kind == "belief":
                if isinstance(base, AttrRef):
                    return None
                agent = self.agent_term(env)
                if self.bool(0.6):
                    value = AttrRef(base, a.name, agent=Myself())   # E(X).a = E(myself).a
                elif self.bool(0.3):
                    # forgetting (S16 copies unknown as it is): E(X).a = unknown, or another
                    # agent's belief E(X).a = E(Y).a; with X myself, a later read may ask
                    value = self.pick([BeliefLit(UNKNOWN),
                                       AttrRef(base, a.name, agent=self.agent_term(env))])
                else:
                    value = self.value_term(env, a.value_type, reads=False)
                return Assign(AttrRef(base, a.name, agent=agent), value)
            return Assign(AttrRef(base, a.name), self.value_term(env, a.value_type))
        if kind in ("add", "remove"):
            b = self.base(env, focus, lambda t: bool(self.attrs_of(t, dynamic=True, is_set=True)))
            if b is None:
                return None
            base, t = b
            a = self.pick(self.attrs_of(t, dynamic=True, is_set=True))
            val = self.value_term(env, a.value_type, null=False, reads=False)
            return (SetAdd if kind == "add" else SetRemove)(AttrRef(base, a.name), val)
        if kind == "if":
            then = self.effects(env, 1, 2, depth + 1, focus)
            other = self.effects(env, 0, 1, depth + 1, focus) if self.bool(0.5) else ()
            if not then:
                return None
            return IfEff(_and(self.cond(env, 1, focus)), then, other)
        t = self.pick(self.type_names + [AGENT])
        v = self.fresh("F")
        env2 = dict(env)
        env2[v] = t
        body = self.effects(env2, 1, 1, depth + 1, v)
        if not body:
            return None
        filt = _and(self.cond(env2, 1, v)) if self.bool(0.6) else And(())
        return ForallEff(t, v, filt, body)

    def effects(self, env, lo, hi, depth=0, focus=None) -> tuple:
        out = [self.effect(env, depth, focus) for _ in range(self.int(lo, hi))]
        return tuple(e for e in out if e is not None)

    # costs --------------------------------------------------------------------------
    def cost_term(self, params: list[Param]):
        kind = self.pick(["int", "int", "dec", "static", "fn", "fn_int"])
        if kind == "int":
            return Lit(self.int(0, 4))
        if kind == "dec":
            return Lit(self.pick([Fraction(1, 2), Fraction(5, 4), Fraction(3, 1000),
                                  Fraction(2125, 1000), Fraction(1, 10)]))
        if kind == "static":
            statics = [p for p in params
                       if any(a.name == "w" for a in self.attrs_of(p.type, dynamic=False))]
            if statics:
                p = self.pick(statics)
                return BinOp(self.pick(["+", "*"]), AttrRef(Var(p.name), "w"), Lit(self.pick([1, Fraction(1, 2)])))
            return Lit(self.int(1, 3))
        args = tuple(Var(p.name) for p in params if self.bool(0.6))
        return Call("cost_fn" if kind == "fn" else "int_cost", args)

    def duration(self, params: list[Param]):
        kind = self.pick(["lit", "lit", "pair", "fn"])
        if kind == "lit":
            return Lit(self.pick([1, 1, 2, 3, Fraction(1, 2)]))
        if kind == "pair":
            lo = self.int(0, 2)
            return (Lit(lo), Lit(lo + self.int(0, 2)))
        return Call("dur_fn", tuple(Var(p.name) for p in params[:2]))

    # actions and methods --------------------------------------------------------------
    def action(self, i: int) -> Action:
        params = [Param("A", AGENT)]
        if len(self.agents) > 1 and self.bool(0.35):
            params.append(Param("B", AGENT))
        for k in range(self.int(0, 2)):
            params.append(Param(f"X{k}", self.pick(self.type_names)))
        env = {p.name: p.type for p in params}
        focus = self.pick([p.name for p in params])
        pre = self.conds(env, 0, 2, focus=focus)
        eff = self.effects(env, 1, 3, focus=focus if self.bool(0.5) else None)
        return Action(f"act{i}", tuple(params), pre, eff, self.cost_term(params),
                      self.duration(params))

    def comm_actions(self) -> list[Action]:
        params = (Param("A", AGENT), Param("B", AGENT), Param("E", ENTITY), Param("T", ATTRIBUTE))
        env = {"A": AGENT, "B": AGENT}
        out = []
        for name in ("Inform", "Contradict", "Ask"):
            pre = And(())
            if self.bool(0.3):
                pre = And((Compare("!=", Var("A"), Var("B")),))
            elif self.bool(0.15):
                pre = self.conds(env, 1, 1, beliefs=False)
            eff: tuple = ()
            if self.bool(0.25):  # co-presence: every other agent hears it too
                eff = (ForallEff(AGENT, "Y", And((Compare("!=", Var("Y"), Var("A")),)),
                                 (Assign(AttrRef(Var("E"), Var("T"), agent=Var("Y")),
                                         AttrRef(Var("E"), Var("T"), agent=Var("A"))),)),)
            out.append(Action(name, params, pre, eff, self.cost_term([]),
                              self.duration([]), is_comm=True))
        return out

    def task_args(self, env, params: tuple[Param, ...]) -> tuple:
        args = []
        for p in params:
            vars_ = [n for n, t in env.items() if t == p.type]
            if vars_ and self.bool(0.75):
                args.append(Var(self.pick(vars_)))
            elif p.type == AGENT and self.myself is not None and self.bool(0.15):
                args.append(Myself())
            elif p.type == AGENT and self.humans and self.bool(0.5):
                args.append(ObjRef(self.pick(self.humans)))
            else:
                args.append(ObjRef(self.pick(self.objs_of(p.type))))
        return tuple(args)

    def orderings(self, n: int) -> list[tuple[int, ...]]:
        out: list[tuple[int, ...]] = [()]
        for k in range(2, n + 1):
            r = self.int(0, 3)
            if r == 0:
                out.append(())                    # unordered sibling
            elif r == 1 and k > 2:
                out.append(tuple(sorted({self.int(1, k - 1), self.int(1, k - 1)}, reverse=True)))
            else:
                out.append((k - 1,))
        return out

    def method(self, i: int, n_methods: int, actions: list[Action],
               methods_sig: list[tuple[str, tuple[Param, ...]]]) -> Method:
        name, params = methods_sig[i]
        env = {p.name: p.type for p in params}
        recursive = self.bool(0.3)
        goal = self.conds(env, 1, 1) if (self.bool(0.3) or (recursive and self.bool(0.8))) else None
        if goal is not None and not goal.items:
            goal = None
        alts = []
        lower = [(a.name, a.params) for a in actions] + methods_sig[i + 1:]
        n_alts = (self.int(1, 2) if self.bool(0.7) else 3) if self.budget > 4 else 1
        rec_alt = self.int(0, n_alts - 1) if recursive else -1
        for k in range(n_alts):
            pre = self.conds(env, 0, 1)
            benv = dict(env)
            bindings = []
            for _ in range(self.int(0, 1) if self.bool(0.6) else 0):
                t = self.pick(self.type_names + [AGENT])
                v = self.fresh("V")
                benv2 = dict(benv)
                benv2[v] = t
                filt = self.conds(benv2, 0, 1, focus=v)
                mode = self.pick(["select", "select", "selectonce", "selectordered"])
                order = Call("order_fn", (Var(v),)) if mode == "selectordered" else None
                bindings.append(Binding(v, mode, t, filt, order,
                                        self.pick(["<", ">"]) if order else "<"))
                benv = benv2
            n_sub = self.int(1, 2) if k == rec_alt else self.int(1, 3)
            # a budget of subtasks over the whole domain keeps the search small
            n_sub = max(1, min(n_sub, self.budget))
            self.budget -= n_sub
            subs = []
            order = self.orderings(n_sub + (1 if k == rec_alt else 0))
            chain = methods_sig[i + 1] if i + 1 < len(methods_sig) and self.bool(0.6) else None
            slot = self.int(0, n_sub - 1)
            for s in range(n_sub):
                # the next method in the chain sometimes, so that deep hierarchies are reached
                tname, tparams = chain if (chain is not None and s == slot) else self.pick(lower)
                subs.append(Subtask(s + 1, tname, self.task_args(benv, tparams), order[s]))
            if k == rec_alt:
                # the recursive call comes after the other subtasks (or unordered, sometimes)
                after = (n_sub,) if self.bool(0.8) else ()
                subs.append(Subtask(n_sub + 1, name, self.task_args(benv, params), after))
            alts.append(Decomposition(pre, tuple(bindings), tuple(subs)))
        return Method(name, params, goal, tuple(alts))

    # initial values, beliefs, world ---------------------------------------------------
    def initial(self) -> tuple[list[InitialValue], list[InitialValue]]:
        init: list[InitialValue] = []
        state: dict[tuple[str, str], object] = {}
        for o in self.objects:
            for a in self.attrs_of(o.type):
                undone = self.sweep_spec is not None and self.sweep_spec[:2] == (o.name, a.name)
                if a.is_set:
                    vals = {self.random_value(a.value_type) for _ in range(self.int(0, 2))}
                    if undone:   # the recursion of sweep() has something to do
                        vals.discard(self.sweep_spec[2])
                    for v in sorted(vals, key=str):
                        init.append(InitialValue(o.name, a.name, None, "<<=", v))
                    state[(o.name, a.name)] = frozenset(vals)
                elif a.static or undone or self.bool(0.7):
                    v = self.random_value(a.value_type)
                    if undone and v == self.sweep_spec[2]:
                        v = self.other_value(a.value_type, v)
                    init.append(InitialValue(o.name, a.name, None, "=", v))
                    state[(o.name, a.name)] = v
                else:
                    state[(o.name, a.name)] = None
        world: list[InitialValue] = []
        self.state = state
        if self.myself is None:
            return init, world
        dynamic = [(o, a) for o in self.objects for a in self.attrs_of(o.type, dynamic=True)]
        # aim at the variables action preconditions read: (type or object, attribute) pairs
        read = self.read_refs
        preferred = [(o, a) for o, a in dynamic
                     if (o.name, a.name) in read or (o.type, a.name) in read] or dynamic
        for _ in range((self.int(1, 4) if self.humans else self.int(0, 1)) if dynamic else 0):
            o, a = self.pick(preferred if self.bool(0.8) else dynamic)
            kind = self.pick(["different", "different", "unknown", "unknown", "known", "entity",
                              "nobody"] if self.humans else ["nobody"])
            h = self.pick(self.humans) if self.humans else None
            if kind == "different":
                v = state[(o.name, a.name)]
                if a.is_set:
                    init.append(InitialValue(o.name, a.name, h, "=", UNKNOWN))
                    w = self.random_value(a.value_type)
                    init.append(InitialValue(o.name, a.name, h, "<<=", w))
                else:
                    init.append(InitialValue(o.name, a.name, h, "=", self.other_value(a.value_type, v)))
            elif kind == "unknown":
                init.append(InitialValue(o.name, a.name, h, "=", UNKNOWN))
            elif kind == "entity":
                init.append(InitialValue(o.name, None, h, "=", UNKNOWN))
            else:  # myself does not know; h knows (or nobody knows)
                init.append(InitialValue(o.name, a.name, self.myself, "=", UNKNOWN))
                if kind == "known":
                    init.append(InitialValue(o.name, a.name, h, "=", KNOWN))
                    if len(self.humans) > 1 and self.bool(0.3):
                        other = self.pick([x for x in self.humans if x != h])
                        init.append(InitialValue(o.name, a.name, other, "=", KNOWN))
                if a.is_set:
                    vals = {self.random_value(a.value_type) for _ in range(self.int(1, 2))}
                    world += [InitialValue(o.name, a.name, None, "<<=", v) for v in sorted(vals, key=str)]
                else:
                    v = self.random_value(a.value_type)
                    # the same variable drawn twice: the world block gives it one value (the
                    # value is drawn all the same, so that what follows draws as before)
                    if not any(w.entity == o.name and w.attr == a.name for w in world):
                        world.append(InitialValue(o.name, a.name, None, "=", v))
        return init, world

    def belief_template(self, init: list, world: list):
        """A task some agent must do, whose action reads a variable a human believes
        differently (Table 1: unknown / another value / the whole entity unknown) or that
        myself does not know and a human knows. Appends the divergence to init (and world).
        Returns (action, method, (root task name, args)) or None."""
        cands = [(o, a) for o in self.objects if o.type != AGENT
                 for a in self.attrs_of(o.type, dynamic=True, is_set=False)]
        if not cands:
            return None
        o, a = self.pick(cands)
        c = self.state.get((o.name, a.name))
        h = self.pick(self.humans)
        kind = self.pick(["different", "unknown", "entity", "known"])
        if kind == "different":
            init.append(InitialValue(o.name, a.name, h, "=", self.other_value(a.value_type, c)))
        elif kind == "unknown":
            init.append(InitialValue(o.name, a.name, h, "=", UNKNOWN))
        elif kind == "entity":
            init.append(InitialValue(o.name, None, h, "=", UNKNOWN))
        else:
            init.append(InitialValue(o.name, a.name, self.myself, "=", UNKNOWN))
            init.append(InitialValue(o.name, a.name, h, "=", KNOWN))
            # the world block gives each variable one value (a second is an input error);
            # the value is drawn all the same, so that what follows draws as before
            v = c if c is not None else self.random_value(a.value_type)
            if not any(w.entity == o.name and w.attr == a.name for w in world):
                world.append(InitialValue(o.name, a.name, None, "=", v))
        term = Lit(c) if not isinstance(c, str) else ObjRef(c)
        params = (Param("A", AGENT), Param("X0", o.type))
        env = {"A": AGENT, "X0": o.type}
        pre = (Compare("==", AttrRef(Var("X0"), a.name), term),)
        use = Action(self.fresh("use"), params, And(pre), self.effects(env, 1, 2, focus="X0"),
                     Call("cost_fn", (Var("A"),)), self.duration(list(params)))
        v = self.fresh("W")
        if self.bool(0.6):      # the human who believes otherwise does it
            alt = Decomposition(And(()), (), (Subtask(1, use.name, (ObjRef(h), Var("P0"))),))
        else:                   # any human (the other one, if any, may believe as myself)
            alt = Decomposition(And(()), (Binding(v, self.pick(["select", "select", "selectonce"]),
                                                  AGENT, And((Compare("!=", Var(v), Myself()),))),),
                                (Subtask(1, use.name, (Var(v), Var("P0"))),))
        m = Method(self.fresh("delegate"), (Param("P0", o.type),), None, (alt,))
        return use, m, (m.name, (ObjRef(o.name),))

    # the whole domain -----------------------------------------------------------------
    def sweep(self, actions: list[Action]):
        """A state-bounded recursion (the clean-the-table shape): a goal over every object of
        a type, an alternative that selects one object not done yet, an action that does it,
        and the recursive call after it. Returns (fix action, method) or None."""
        cands = [(t, a) for t in self.type_names for a in self.attrs_of(t, dynamic=True)
                 if a.value_type not in ("number",)]
        if not cands:
            return None
        t, a = self.pick(cands)
        c = self.random_value(a.value_type)
        first = self.objs_of(t)[0]
        self.sweep_spec = (first, a.name, c)
        v = self.fresh("V")
        if a.is_set:
            done = lambda x: Member(Lit(c) if not isinstance(c, str) else ObjRef(c), AttrRef(x, a.name))
            fix_eff = SetAdd(AttrRef(Var("X0"), a.name), Lit(c) if not isinstance(c, str) else ObjRef(c))
            not_done = lambda x: Member(Lit(c) if not isinstance(c, str) else ObjRef(c), AttrRef(x, a.name), negated=True)
        else:
            term = Lit(c) if not isinstance(c, str) else ObjRef(c)
            done = lambda x: Compare("==", AttrRef(x, a.name), term)
            not_done = lambda x: Compare("!=", AttrRef(x, a.name), term)
            fix_eff = Assign(AttrRef(Var("X0"), a.name), term)
        params = [Param("A", AGENT), Param("X0", t)]
        env = {"A": AGENT, "X0": t}
        pre = list(self.conds(env, 0, 1, focus="X0").items)
        if self.bool(0.5):
            pre.append(not_done(Var("X0")))
        fix = Action(f"fix{len(actions)}", tuple(params), And(tuple(pre)),
                     (fix_eff,) + self.effects(env, 0, 1), self.cost_term(params),
                     self.duration(params))
        name = self.fresh("sweep")
        filt = self.conds({v: t}, 0, 1, focus=v, beliefs=False) if self.bool(0.3) else And(())
        goal = And((Quant("forall", t, v, filt, _and(done(Var(v)))),))
        w = self.fresh("V")
        who = self.fresh("W")
        mode = self.pick(["select", "selectonce", "selectordered"])
        bindings = (Binding(w, mode, t, And((not_done(Var(w)),)),
                            Call("order_fn", (Var(w),)) if mode == "selectordered" else None),
                    Binding(who, self.pick(["select", "select", "selectonce"]), AGENT,
                            self.conds({who: AGENT}, 0, 1, focus=who)))
        subs = (Subtask(1, fix.name, (Var(who), Var(w))), Subtask(2, name, (), (1,)))
        alts = [Decomposition(And(()), bindings, subs)]
        if self.bool(0.3):
            alts.append(Decomposition(self.conds({}, 0, 1), (), (Subtask(1, name, ()),)))
        return fix, Method(name, (), goal, tuple(alts))

    def domain(self) -> Domain:
        self.budget = 12
        self.factdatabase()
        n_actions = self.int(2, 4)
        actions = [self.action(i) for i in range(n_actions)]
        self.sweep_spec = None
        sweep = self.sweep(actions) if self.bool(0.4) else None
        if sweep is not None:
            actions.append(sweep[0])
        self.read_refs = set()
        for a in actions:
            ptypes = {p.name: p.type for p in a.params}
            for ref in _attr_refs(a.preconditions):
                if isinstance(ref.base, Var) and ref.base.name in ptypes:
                    self.read_refs.add((ptypes[ref.base.name], ref.attr))
                elif isinstance(ref.base, ObjRef):
                    self.read_refs.add((ref.base.name, ref.attr))
        n_methods = self.int(2, 6)
        sigs = []
        for i in range(n_methods):
            params = tuple(Param(f"P{k}", self.pick(self.type_names + [AGENT]))
                           for k in range(self.int(1, 2)))
            sigs.append((f"task{i}", params))
        at = self.int(0, n_methods) if sweep is not None else None
        if sweep is not None:
            sigs.insert(at, (sweep[1].name, ()))
        methods = [sweep[1] if (sweep is not None and i == at) else self.method(i, len(sigs), actions, sigs)
                   for i in range(len(sigs))]
        comm: list[Action] = []
        bm: tuple = ()
        if self.myself is not None:
            comm = self.comm_actions()
            kinds = [("information", "Inform"), ("contradiction", "Contradict"), ("question", "Ask")]
            bm = tuple(kinds)   # checks.py requires every needed type to be mapped
        init, world = self.initial()
        extra_roots = []
        if self.myself is not None and self.humans and self.bool(0.6):
            use = self.belief_template(init, world)
            if use is not None:
                actions.append(use[0])
                methods.append(use[1])
                extra_roots.append(use[2])
        roots = []
        n_roots = self.int(0, 1) if extra_roots else self.int(1, 3)
        order = self.orderings(n_roots)
        for r in range(n_roots):
            if sweep is not None and r == n_roots - 1 and self.bool(0.5):
                tname, tparams = sweep[1].name, ()
            elif self.bool(0.85):
                tname, tparams = sigs[0] if r == 0 else self.pick(sigs)
            else:
                a = self.pick(actions)
                tname, tparams = a.name, a.params
            roots.append(Subtask(r + 1, tname, self.task_args({}, tparams), order[r]))
        for tname, args in extra_roots:
            after = (len(roots),) if roots and self.bool(0.5) else ()
            roots.append(Subtask(len(roots) + 1, tname, args, after))
        goal = None
        if self.bool(0.2):
            goal = self.conds({}, 1, 1, beliefs=False)
            goal = goal if goal.items else None
        problem = Problem(tuple(roots), tuple(world), goal)
        return Domain(types=tuple(self.types), attributes=tuple(self.attrs),
                      objects=tuple(self.objects), myself=self.myself, initial=tuple(init),
                      methods=tuple(methods), actions=tuple(actions + comm),
                      belief_management=bm, problem=problem, costs_module=COSTS_MODULE,
                      source="<hypothesis>")

    # social rules ---------------------------------------------------------------------
    def weight(self) -> Fraction:
        return self.pick([Fraction(1), Fraction(2), Fraction(1, 2), Fraction(3, 4),
                          Fraction(5), Fraction(1, 1000), Fraction(0)])

    def rules(self, domain: Domain) -> tuple:
        out = []
        plain = [a for a in domain.actions if not a.is_comm]
        for k in range(self.int(0, 2)):
            cond = self.conds({}, 1, 2, beliefs=False)
            if cond.items:
                out.append(UndesirableState(f"state{k}", cond, self.weight(), self.int(1, 3)))
        for k in range(self.int(0, 2)):
            steps = []
            pvars: dict[str, str] = {}
            for _ in range(self.int(1, 2)):
                a = self.pick(plain + ([x for x in domain.actions if x.is_comm] if self.bool(0.1) else []))
                args = []
                for p in a.params:
                    r = self.int(0, 3)
                    if r == 0 and p.type != ATTRIBUTE:
                        args.append(ObjRef(self.pick(self.objs_of(p.type))))
                    else:
                        vname = f"Z{p.type}"   # one pattern variable per type: binds consistently
                        pvars[vname] = p.type
                        args.append(Var(vname))
                steps.append(PatternStep(a.name, tuple(args)))
            out.append(UndesirableSequence(f"seq{k}", tuple(steps), self.weight(), self.int(1, 3)))
        if len(self.agents) >= 2 and self.bool(0.6):
            n = self.int(2, len(self.agents))
            out.append(EffortBalancing(tuple(self.agents[:n]), self.weight(), self.int(1, 3)))
        if self.bool(0.6):
            who = tuple(a for a in self.agents if self.bool(0.6)) or (self.agents[0],)
            out.append(WastedTime(who, self.weight(), self.int(1, 3)))
        if self.bool(0.6):
            out.append(IntricateLinks(self.weight(), self.int(1, 3)))
        return tuple(out)


    # large values ---------------------------------------------------------------------
    # Edge values near clingo's 32-bit integers (docs/language.md, "Numbers and their
    # range"): sums over a plan that pass 2^24 .. 2^30, where a wrapped weight or a lost
    # digit of the scaling would change the optimum. Drawn last, so that the domains drawn
    # before are unchanged; kept only when the ASP planner accepts them at the largest bounds
    # of plan_options() (fits_asp): the differential tests compare both planners' answers.
    BIG_COSTS = (2 ** 20, 10 ** 6 + 1, 2 ** 24 - 1, 2 ** 26, Fraction(50000005, 1000))
    BIG_WEIGHTS = (Fraction(10 ** 5), Fraction(2 ** 16 + 1, 2), Fraction(2 ** 20), Fraction(12345678))

    def large_costs(self, d: Domain) -> Optional[Domain]:
        """Some actions' costs replaced by one large value, the others by small integers
        (decimals elsewhere would raise the objective's unit past the range); None: no
        large values drawn."""
        if not self.bool(0.15):
            return None
        big = self.pick(self.BIG_COSTS)
        acts = []
        for a in d.actions:
            acts.append(replace(a, cost=Lit(big) if not a.is_comm and self.bool(0.5)
                                else Lit(self.int(0, 4))))
        return replace(d, actions=tuple(acts))

    def large_weights(self, d: Domain) -> Optional[Domain]:
        """Some social rules' penalties or weights replaced by a large value."""
        if not d.social_rules or not self.bool(0.15):
            return None
        big = self.pick(self.BIG_WEIGHTS)
        rules = []
        for r in d.social_rules:
            if self.bool(0.5):
                r = replace(r, **{"penalty" if hasattr(r, "penalty") else "weight": big})
            rules.append(r)
        return replace(d, social_rules=tuple(rules))


def fits_asp(domain: Domain) -> bool:
    """Whether the ASP planner accepts the domain's numbers at the largest bounds of
    plan_options() (its range check grows with max_steps and with the horizon, which grows
    with max_steps; max_depth is fixed)."""
    from translator.asp.translate import reify
    from translator.errors import HatpError
    try:
        reify(domain, PlanOptions(max_steps=10, max_depth=6))
    except HatpError as err:
        if "clingo" in err.message or "ASP planner" in err.message:
            return False
        raise
    return True


TRUE_ = And(())


def _and(*conds) -> And:
    """A block of conditions without empty members (the parser gives the same value)."""
    return And(tuple(c for c in conds if c != TRUE_))


def _attr_refs(node) -> list[AttrRef]:
    """The attribute references of a condition (every level of chains)."""
    out: list[AttrRef] = []
    stack = [node]
    while stack:
        n = stack.pop()
        if isinstance(n, AttrRef):
            out.append(n)
            stack.append(n.base)
        elif isinstance(n, Compare):
            stack += [n.left, n.right]
        elif isinstance(n, Member):
            stack += [n.elem, n.set_ref]
        elif isinstance(n, Size):
            stack.append(n.ref)
        elif isinstance(n, (And, Or)):
            stack += list(n.items)
        elif isinstance(n, Not):
            stack.append(n.item)
        elif isinstance(n, Quant):
            stack += [n.filter, n.body]
    return out


# --------------------------------------------------------------------------- strategies

@st.composite
def domains(draw) -> Domain:
    """A random small well-formed scenario (see the module docstring)."""
    g = _Gen(draw)
    d = g.domain()
    big = g.large_costs(d)
    return big if big is not None and fits_asp(big) else d


@st.composite
def domains_with_rules(draw) -> Domain:
    """A random scenario with random social rules of the five kinds."""
    g = _Gen(draw)
    d = g.domain()
    d = replace(d, social_rules=g.rules(d))
    big = g.large_costs(d) or g.large_weights(d)
    return big if big is not None and fits_asp(big) else d


def plan_options() -> st.SearchStrategy[PlanOptions]:
    """The small bounds under which the exhaustive procedural planner stays fast."""
    return st.builds(PlanOptions, max_steps=st.integers(6, 10), max_depth=st.just(6))


# --------------------------------------------------------------------------- describing

def describe(domain: Domain) -> str:
    """A domain as HATP text, for failure reports (see to_hatp below)."""
    return to_hatp(domain)


def static_features(domain: Domain) -> dict[str, bool]:
    """What a domain contains, independently of planning (for the distribution report)."""
    def walk(x):
        if isinstance(x, (list, tuple)):
            for y in x:
                yield from walk(y)
        elif hasattr(x, "__dataclass_fields__"):
            yield x
            for f in x.__dataclass_fields__:
                yield from walk(getattr(x, f))
    nodes = list(walk((domain.methods, domain.actions)))
    recursive = any(s.task == m.name for m in domain.methods for alt in m.alternatives
                    for s in alt.subtasks)
    return {
        "myself": domain.myself is not None,
        "agents>=2": len(domain.agents) >= 2,
        "recursive method": recursive,
        "goal": any(m.goal is not None for m in domain.methods),
        "select": any(isinstance(n, Binding) and n.mode == "select" for n in nodes),
        "selectonce": any(isinstance(n, Binding) and n.mode == "selectonce" for n in nodes),
        "selectordered": any(isinstance(n, Binding) and n.mode == "selectordered" for n in nodes),
        "unordered siblings": any(len(alt.subtasks) > 1 and any(not s.after for s in alt.subtasks[1:])
                                  for m in domain.methods for alt in m.alternatives),
        "IF effect": any(isinstance(n, IfEff) for n in nodes),
        "FORALL effect": any(isinstance(n, ForallEff) for n in nodes),
        "set effect": any(isinstance(n, (SetAdd, SetRemove)) for n in nodes),
        "belief divergence": any(iv.agent is not None for iv in domain.initial),
        "myself unknown": any(iv.agent == domain.myself and iv.value is UNKNOWN
                              for iv in domain.initial if domain.myself),
        "decimal cost": any(isinstance(a.cost, Lit) and isinstance(a.cost.value, Fraction)
                            or isinstance(a.cost, Call) for a in domain.actions),
        "problem goal": domain.problem is not None and domain.problem.goal is not None,
        "rules": bool(domain.social_rules),
    }


# --------------------------------------------------------------------------- clean the table

BELIEF_KINDS = ("same", "different", "unknown", "known", "entity")


@dataclass(frozen=True)
class BeliefConfiguration:
    """One belief configuration of the clean-the-table family (bench/generate.py).

    tapes, agents, seed: the scenario (bench.generate.clean_table). beliefs maps
    (agent, entity, attribute) to one of BELIEF_KINDS, for each relevant variable of each
    human; "known" means myself does not know the value and that agent does; "entity" means
    the whole entity is unknown to the agent. world_seed draws the true values (the world
    block) of the variables myself does not know.
    """
    tapes: int
    agents: int
    seed: int
    beliefs: tuple[tuple[tuple[str, str, str], str], ...]
    world_seed: int = 0

    def hatp(self) -> str:
        from bench.generate import clean_table
        return clean_table(self.tapes, self.agents, self.seed,
                           beliefs=dict(self.beliefs), world_seed=self.world_seed)


@st.composite
def belief_configurations(draw, max_tapes: int = 3) -> BeliefConfiguration:
    """A random configuration: each relevant variable of each human drawn from BELIEF_KINDS."""
    from bench.generate import clean_table_variables
    tapes = draw(st.integers(2, max_tapes))
    agents = draw(st.sampled_from([2, 3]))
    seed = draw(st.integers(0, 3))
    beliefs = []
    for key in clean_table_variables(tapes, agents, seed):
        kind = draw(st.sampled_from(BELIEF_KINDS))
        if kind != "same":
            beliefs.append((key, kind))
    return BeliefConfiguration(tapes, agents, seed, tuple(beliefs), draw(st.integers(0, 10**6)))


# --------------------------------------------------------------------------- HATP text

def _num(x) -> str:
    """An exact decimal (at most a few places) as HATP text."""
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    x = Fraction(x)
    if x.denominator == 1:
        return str(x.numerator)
    sign = "-" if x < 0 else ""
    x = abs(x)
    whole, rest = divmod(x.numerator, x.denominator)
    digits = ""
    while rest and len(digits) < 12:
        rest *= 10
        d, rest = divmod(rest, x.denominator)
        digits += str(d)
    return f"{sign}{whole}.{digits}"


def _val(v) -> str:
    if v is None:
        return "NULL"
    if v is UNKNOWN or v is KNOWN:
        return str(v)
    if isinstance(v, StrVal):
        return f'"{v.text}"'
    if isinstance(v, (bool, int, Fraction)):
        return _num(v)
    return str(v)


def _term(t) -> str:
    if isinstance(t, Lit):
        return _val(t.value)
    if isinstance(t, BeliefLit):
        return str(t.value)
    if isinstance(t, ObjRef):
        return t.name
    if isinstance(t, Myself):
        return "myself"
    if isinstance(t, Var):
        return t.name
    if isinstance(t, AttrRef):
        attr = t.attr if isinstance(t.attr, str) else t.attr.name
        agent = "" if t.agent is None else f"({_term(t.agent)})"
        return f"{_term(t.base)}{agent}.{attr}"
    if isinstance(t, Size):
        return f"size({_term(t.ref)})"
    if isinstance(t, BinOp):
        return f"({_term(t.left)} {t.op} {_term(t.right)})"
    if isinstance(t, Call):
        return f"{t.name}({', '.join(_term(a) for a in t.args)})"
    raise TypeError(t)


def _cond(c) -> str:
    if isinstance(c, Compare):
        return f"{_term(c.left)} {c.op} {_term(c.right)};"
    if isinstance(c, Member):
        return f"{_term(c.elem)} {'not in' if c.negated else 'in'} {_term(c.set_ref)};"
    if isinstance(c, And):
        return " ".join(_cond(x) for x in c.items)
    if isinstance(c, Or):
        return "OR " + " ".join(_block(b) for b in c.items) + ";"
    if isinstance(c, Not):
        return f"NOT {_block(c.item)};"
    if isinstance(c, Quant):
        kw = "FORALL" if c.kind == "forall" else "EXIST"
        return f"{kw}({c.type} {c.var}, {_block(c.filter)}, {_block(c.body)});"
    raise TypeError(c)


def _block(c: And) -> str:
    inner = _cond(c)
    return "{ " + inner + " }" if inner else "{ }"


def _eff(e) -> str:
    if isinstance(e, Assign):
        return f"{_term(e.target)} = {_term(e.value)};"
    if isinstance(e, SetAdd):
        return f"{_term(e.target)} <<= {_term(e.value)};"
    if isinstance(e, SetRemove):
        return f"{_term(e.target)} =>> {_term(e.value)};"
    if isinstance(e, IfEff):
        s = f"IF {_block(e.cond)} {_effs(e.then)}"
        return s + (f" ELSE {_effs(e.otherwise)};" if e.otherwise else ";")
    if isinstance(e, ForallEff):
        return f"FORALL({e.type} {e.var}, {_block(e.filter)}, {_effs(e.body)});"
    raise TypeError(e)


def _effs(effs) -> str:
    return "{ " + " ".join(_eff(e) for e in effs) + " }" if effs else "{ }"


def _init(iv: InitialValue) -> str:
    who = "" if iv.agent is None else f"({iv.agent})"
    if iv.attr is None:
        return f"{iv.entity}{who} = {_val(iv.value)};"
    if isinstance(iv.value, frozenset):   # only the driver writes these; print as a comment
        return f"// {iv.entity}{who}.{iv.attr} = {{{', '.join(sorted(map(_val, iv.value)))}}};"
    return f"{iv.entity}{who}.{iv.attr} {iv.op} {_val(iv.value)};"


def _subtask(s: Subtask) -> str:
    after = (" > " + ", ".join(map(str, s.after))) if s.after else ""
    return f"{s.id}: {s.task}({', '.join(_term(a) for a in s.args)}){after};"


def to_hatp(domain: Domain) -> str:
    """The domain as HATP text (docs/language.md), for failure reports and parser round trips.
    A problem goal (HDDL only) has no HATP syntax: it is printed as a comment."""
    out = ["factdatabase {"]
    if domain.types:
        out.append("  define entityType " + ", ".join(t.name for t in domain.types) + ";")
    for owner in [AGENT] + [t.name for t in domain.types]:
        attrs = [a for a in domain.attributes if a.owner == owner]
        if attrs:
            out.append(f"  define entityAttributes {owner} {{")
            for a in attrs:
                out.append(f"    {'static' if a.static else 'dynamic'} {'set' if a.is_set else 'atom'} "
                           f"{a.value_type} {a.name};")
            out.append("  }")
    for o in domain.objects:
        out.append(f"  {o.name} = {'myself' if o.name == domain.myself else 'new ' + o.type};")
    out += ["  " + _init(iv) for iv in domain.initial]
    out.append("}")
    out.append("HTN {")
    for m in domain.methods:
        out.append(f"  method {m.name}({', '.join(p.type + ' ' + p.name for p in m.params)}) {{")
        if m.goal is not None:
            out.append(f"    goal {_block(m.goal)};")
        for alt in m.alternatives:
            out.append("    {")
            if alt.preconditions.items:
                out.append(f"      preconditions {_block(alt.preconditions)};")
            out.append("      subtasks {")
            for b in alt.bindings:
                if b.mode == "selectordered":
                    out.append(f"        {b.var} = SELECTORDERED({b.type}, {_block(b.filter)}, "
                               f"{_term(b.order_fn)}, {b.order_dir});")
                else:
                    out.append(f"        {b.var} = {b.mode.upper()}({b.type}, {_block(b.filter)});")
            out += ["        " + _subtask(s) for s in alt.subtasks]
            out.append("      };")
            out.append("    }")
        out.append("  }")
    for a in domain.actions:
        kw = "commAction" if a.is_comm else "action"
        out.append(f"  {kw} {a.name}({', '.join(p.type + ' ' + p.name for p in a.params)}) {{")
        out.append(f"    preconditions {_block(a.preconditions)};")
        out.append(f"    effects {_effs(a.effects)};")
        out.append(f"    cost {{ {_term(a.cost)} }};")
        d = a.duration
        out.append(f"    duration {{ {_term(d[0]) + ', ' + _term(d[1]) if isinstance(d, tuple) else _term(d)} }};")
        out.append("  }")
    if domain.belief_management:
        out.append("  beliefManagement {")
        out += [f"    {k} {{ {v}; }};" for k, v in domain.belief_management]
        out.append("  }")
    out.append("}")
    if domain.social_rules:
        out.append("socialrules {")
        for r in domain.social_rules:
            pr = f" priority {r.priority}"
            if isinstance(r, UndesirableState):
                out.append(f"  undesirableState {r.name} {_block(r.cond)} penalty {_num(r.penalty)}{pr};")
            elif isinstance(r, UndesirableSequence):
                steps = " ".join(f"{s.action}({', '.join(_term(x) for x in s.args)});" for s in r.pattern)
                out.append(f"  undesirableSequence {r.name} {{ {steps} }} penalty {_num(r.penalty)}{pr};")
            elif isinstance(r, IntricateLinks):
                out.append(f"  intricateLinks {{ weight {_num(r.weight)}; priority {r.priority}; }}")
            else:
                kw = "effortBalancing" if isinstance(r, EffortBalancing) else "wastedTime"
                out.append(f"  {kw} {{ agents {', '.join(r.agents)}; weight {_num(r.weight)}; "
                           f"priority {r.priority}; }}")
        out.append("}")
    if domain.problem is not None:
        p = domain.problem
        out.append("problem {")
        out.append("  tasks { " + " ".join(_subtask(s) for s in p.tasks) + " };")
        if p.world:
            out.append("  world { " + " ".join(_init(iv) for iv in p.world) + " };")
        if p.goal is not None:
            out.append(f"  // goal (HDDL only, no HATP syntax): {_block(p.goal)}")
        out.append("}")
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------- commuting siblings

class _CommutingGen(_Gen):
    """_Gen with mostly unordered siblings (the partial-order reduction's ground, S25)."""

    def orderings(self, n: int) -> list[tuple[int, ...]]:
        return [()] + [() if self.bool(0.75) else (k - 1,) for k in range(2, n + 1)]


@st.composite
def commuting_domains(draw) -> Domain:
    """A random scenario of domains() with more unordered siblings, plus independent items:
    root tasks of one method over one object parameter, once per object of its type, with
    no ordering (the items may or may not touch disjoint variables: the analysis decides);
    divergences as domains() draws them; social rules of the five kinds half of the time."""
    g = _CommutingGen(draw)
    d = g.domain()
    roots = list(d.problem.tasks)
    single = [m for m in d.methods if len(m.params) == 1 and m.params[0].type != AGENT]
    if single and len(roots) < 4 and g.bool(0.7):
        m = g.pick(single)
        for o in g.objs_of(m.params[0].type)[:4 - len(roots)]:
            roots.append(Subtask(len(roots) + 1, m.name, (ObjRef(o),), ()))
        d = replace(d, problem=replace(d.problem, tasks=tuple(roots)))
    if g.bool(0.5):
        d = replace(d, social_rules=g.rules(d))
    return d
