"""The HDDL reader's formulas: terms, conditions, effects, costs, actions, task networks and
methods, as the model's (translator/model.py), in the mapping of predicates to attributes that
hddl.py's docstring gives.

`FormulaReader` reads them against the declarations (hddl_declarations.py); a mistake is a
HatpError at the s-expression concerned. A method's parameters the task does not give are bound
like SELECT, its preconditions split among the bindings' filters (the earliest binding that
names all their variables), and the checkable preconditions of its actions copied into them
(`lifted`, a pure pruning: no plan is lost, docs/hddl.md).
"""

from __future__ import annotations

from typing import Optional

from .hddl_declarations import (HOLDS, TOTAL_COST, WORLD, DeclarationReader, Pred, Scope, err,
                                head_text, tuple_attr, tuple_type)
from .hddl_sexp import Atom, SExp, SList
from .hddl_walks import (as_and, attrs_read, binding_order, check_acyclic, cond_vars, conjuncts,
                         flatten, mentions, name_taken, number)
from .persistence import MethodInfo
from ..model import (TRUE, Action, And, Assign, AttrRef, Binding, Compare, Cond, Decomposition,
                    Effect, ForallEff, IfEff, Lit, Member, Not, Obj, ObjRef, Or, Pos, Quant, SetAdd,
                    SetRemove, Subtask, Term, Var)


class FormulaReader(DeclarationReader):
    """The formulas of the domain and problem files, read against their declarations."""

    # ------------------------------------------------------------------ terms

    def term(self, a: SExp, scope: Scope) -> tuple[Term, str]:
        """A term and its static type."""
        if isinstance(a, SList):
            if a.head() in self.funcs:
                raise err(a, "unsupported HDDL feature: numeric fluents in conditions or arguments")
            raise err(a, "expected a variable or an object name, got a list")
        if a.text.startswith("?"):
            v = scope.vars.get(a.low)
            if v is None:
                raise err(a, f"unknown variable {a.text}")
            return Var(v[0], a.pos), v[1]
        o = self.objects.get(a.low)
        if o is None:
            raise err(a, f"unknown object {a.text!r} (not a constant or a problem object)")
        return ObjRef(o.name, a.pos), o.type

    # ------------------------------------------------------------------ conditions

    def cond(self, f: SExp, scope: Scope) -> Cond:
        if isinstance(f, Atom):
            raise err(f, f"expected a condition (a list), got {f.text!r}")
        if not f.items:
            return TRUE
        h = f.head()
        if h is None:
            raise err(f, "expected a condition: (and ...), (not ...), (PREDICATE args) ...")
        if h == "and":
            return And(tuple(self.cond(x, scope) for x in f.items[1:]), f.pos)
        if h == "or":
            return Or(tuple(as_and(self.cond(x, scope)) for x in f.items[1:]), f.pos)
        if h == "not":
            if len(f) != 2:
                raise err(f, "expected (not CONDITION)")
            inner = f.items[1]
            if isinstance(inner, SList) and inner.head() == "=":
                c = self.cond(inner, scope)
                return Compare("!=", c.left, c.right, f.pos)
            if isinstance(inner, SList) and inner.head() in self.preds:
                return self.atom_cond(inner, scope, negated=True)
            return Not(as_and(self.cond(inner, scope)), f.pos)
        if h == "imply":
            if len(f) != 3:
                raise err(f, "expected (imply CONDITION CONDITION)")
            a = self.cond(f.items[1], scope)
            b = self.cond(f.items[2], scope)
            return Or((And((Not(as_and(a), f.pos),)), as_and(b)), f.pos)
        if h in ("forall", "exists"):
            if len(f) != 3:
                raise err(f, f"expected ({h} (?x - type ...) CONDITION)")
            inner = scope.child()
            vs = self.quant_vars(f.items[1], inner)
            body = self.cond(f.items[2], inner)
            kind = "forall" if h == "forall" else "exist"
            out: Cond = body
            for name, t, pos in reversed(vs):
                out = Quant(kind, t, name, TRUE, as_and(out), pos)
            return out
        if h == "=":
            if len(f) != 3:
                raise err(f, "expected (= TERM TERM)")
            l, _ = self.term(f.items[1], scope)
            r, _ = self.term(f.items[2], scope)
            return Compare("==", l, r, f.pos)
        if h in ("<", "<=", ">", ">="):
            raise err(f, "unsupported HDDL feature: numeric fluents in conditions")
        if h in self.preds:
            return self.atom_cond(f, scope, negated=False)
        if h in self.funcs:
            raise err(f, "unsupported HDDL feature: numeric fluents in conditions")
        if h in ("when",):
            raise err(f, "`when` is an effect, not a condition")
        raise err(f.items[0], f"unknown predicate {head_text(f)!r}")

    def quant_vars(self, lst: SExp, scope: Scope) -> list[tuple[str, str, Pos]]:
        out = []
        for a, t in self.params(lst):
            name = a.text if a.low not in scope.vars and not name_taken(a.text, scope) else self.fresh(a.text[1:])
            scope.vars[a.low] = (name, t)
            out.append((name, t, a.pos))
        return out

    def atom_args(self, f: SList, scope: Scope) -> tuple[Pred, list[tuple[Term, str]]]:
        p = self.preds[f.head()]
        args = [self.term(a, scope) for a in f.items[1:]]
        if len(args) != p.arity:
            raise err(f, f"predicate {p.name} takes {p.arity} argument{'s' if p.arity != 1 else ''}, "
                          f"given {len(args)}")
        if p.arity >= 1:
            p.seen0.add(args[0][1])
        if p.arity >= 2:
            p.seen1.add(args[1][1])
        return p, args

    def atom_cond(self, f: SList, scope: Scope, negated: bool) -> Cond:
        p, args = self.atom_args(f, scope)
        pos = f.pos
        if p.arity == 0:
            return Compare("!=" if negated else "==", AttrRef(ObjRef(WORLD), p.name, pos=pos), Lit(True), pos)
        if p.arity == 1:
            return Compare("!=" if negated else "==", AttrRef(args[0][0], p.name, pos=pos), Lit(True), pos)
        if p.arity == 2:
            return Member(args[1][0], AttrRef(args[0][0], p.name, pos=pos), negated, pos)
        t = self.fresh("t")
        filt = And(tuple(Compare("==", AttrRef(Var(t), tuple_attr(i + 1)), a, pos)
                         for i, (a, _) in enumerate(args)))
        body = TRUE if p.static else And((Compare("==", AttrRef(Var(t), HOLDS), Lit(True), pos),))
        q = Quant("exist", tuple_type(p.name), t, filt, body, pos)
        return Not(And((q,)), pos) if negated else q

    # ------------------------------------------------------------------ effects

    def effect(self, e: SExp, scope: Scope, top: bool, cost: list) -> tuple[list[Effect], list[Effect]]:
        """(deletes, adds): deletes are applied first, so that an add wins (PDDL semantics)."""
        if isinstance(e, Atom):
            raise err(e, f"expected an effect (a list), got {e.text!r}")
        if not e.items:
            return [], []
        h = e.head()
        if h == "and":
            dels: list[Effect] = []
            adds: list[Effect] = []
            for x in e.items[1:]:
                d, a = self.effect(x, scope, top, cost)
                dels += d
                adds += a
            return dels, adds
        if h == "not":
            if len(e) != 2 or not isinstance(e.items[1], SList) or e.items[1].head() not in self.preds:
                raise err(e, "expected (not (PREDICATE args)) in an effect")
            return [self.atom_effect(e.items[1], scope, False)], []
        if h in self.preds:
            return [], [self.atom_effect(e, scope, True)]
        if h == "forall":
            if len(e) != 3:
                raise err(e, "expected (forall (?x - type ...) EFFECT)")
            inner = scope.child()
            vs = self.quant_vars(e.items[1], inner)
            d, a = self.effect(e.items[2], inner, False, cost)
            for name, t, pos in reversed(vs):
                d = [ForallEff(t, name, TRUE, tuple(d), pos)] if d else []
                a = [ForallEff(t, name, TRUE, tuple(a), pos)] if a else []
            return d, a
        if h == "when":
            if len(e) != 3:
                raise err(e, "expected (when CONDITION EFFECT)")
            c = as_and(self.cond(e.items[1], scope))
            d, a = self.effect(e.items[2], scope, False, cost)
            return ([IfEff(c, tuple(d), (), e.pos)] if d else []), ([IfEff(c, tuple(a), (), e.pos)] if a else [])
        if h == "increase":
            if len(e) == 3 and isinstance(e.items[1], SList) and e.items[1].head() == TOTAL_COST:
                if not top:
                    raise err(e, "unsupported HDDL feature: action costs inside forall/when")
                cost.append(self.cost_term(e.items[2], scope))
                return [], []
            raise err(e, "unsupported HDDL feature: numeric fluents (only (increase (total-cost) ...))")
        if h in ("decrease", "assign", "scale-up", "scale-down"):
            raise err(e, f"unsupported HDDL feature: numeric effects ({e.items[0].text})")
        if h == "=":
            raise err(e, "expected an effect, got an equality")
        raise err(e.items[0], f"unknown predicate {head_text(e)!r}")

    def cost_term(self, x: SExp, scope: Scope) -> Term:
        if isinstance(x, Atom):
            n = number(x.text)
            if n is None:
                raise err(x, f"expected a number or (FUNCTION args) as a cost, got {x.text!r}")
            return Lit(n, x.pos)
        h = x.head()
        if h in self.funcs and h != TOTAL_COST:
            fn = self.funcs[h]
            args = [self.term(a, scope) for a in x.items[1:]]
            if len(args) != len(fn.types):
                raise err(x, f"function {fn.name} takes {len(fn.types)} arguments, given {len(args)}")
            if not args:
                return AttrRef(ObjRef(WORLD), fn.name, pos=x.pos)
            return AttrRef(args[0][0], fn.name, pos=x.pos)
        raise err(x, "unsupported HDDL feature: cost expressions other than a number or a static function")

    def atom_effect(self, f: SList, scope: Scope, add: bool) -> Effect:
        p, args = self.atom_args(f, scope)
        pos = f.pos
        if p.arity == 0:
            return Assign(AttrRef(ObjRef(WORLD), p.name, pos=pos), Lit(add), pos)
        if p.arity == 1:
            return Assign(AttrRef(args[0][0], p.name, pos=pos), Lit(add), pos)
        if p.arity == 2:
            cls = SetAdd if add else SetRemove
            return cls(AttrRef(args[0][0], p.name, pos=pos), args[1][0], pos)
        t = self.fresh("t")
        filt = And(tuple(Compare("==", AttrRef(Var(t), tuple_attr(i + 1)), a, pos)
                         for i, (a, _) in enumerate(args)))
        return ForallEff(tuple_type(p.name), t, filt,
                         (Assign(AttrRef(Var(t), HOLDS), Lit(add), pos),), pos)

    # ------------------------------------------------------------------ actions

    def action(self, sec: SList) -> Action:
        name = sec.items[1]
        task = self.tasks[name.low]
        kv = self.keyed(sec.items, 2, self.ACTION_KEYS, f"action {name.text}", sec)
        scope = Scope({p.name.lower(): (p.name, p.type) for p in task.params})
        pre = as_and(self.cond(kv[":precondition"], scope)) if ":precondition" in kv else TRUE
        cost: list[Term] = []
        if ":effect" in kv:
            d, a = self.effect(kv[":effect"], scope, True, cost)
        else:
            d, a = [], []
        if len(cost) > 1:
            raise err(sec, f"action {name.text} increases total-cost twice")
        c = cost[0] if cost else Lit(0 if self.uses_cost else 1)
        return Action(task.name, tuple(task.params), flatten(pre), tuple(d + a), c, Lit(1), False, task.pos)

    # ------------------------------------------------------------------ task networks

    TN_KEYS = {":ordered-subtasks": ":ordered", ":ordered-tasks": ":ordered",
               ":subtasks": ":subtasks", ":tasks": ":subtasks", ":ordering": ":ordering"}

    def task_network(self, kv: dict, scope: Scope, owner: str, node) -> tuple[list[Subtask], list[tuple[SExp, str, str]]]:
        """Subtasks (ids 1..k, with `after`) and, for each argument, (node, static type, callee type)."""
        if ":ordered" in kv and ":subtasks" in kv:
            raise err(kv[":subtasks@key"], f"both ordered and unordered subtasks in {owner}")
        ordered = ":ordered" in kv
        tn = kv.get(":ordered", kv.get(":subtasks"))
        if ordered and ":ordering" in kv:
            raise err(kv[":ordering@key"], f":ordering with :ordered-subtasks in {owner}")
        entries: list[tuple[Optional[Atom], SList]] = []
        if tn is not None:
            if not isinstance(tn, SList):
                raise err(tn, "expected a list of subtasks (and (TASK args) ...)")
            if tn.head() == "and":
                items = tn.items[1:]
            elif not tn.items:
                items = []
            else:
                items = [tn]
            for it in items:
                if not isinstance(it, SList) or not it.items:
                    raise err(it, "expected a subtask (TASK args) or (LABEL (TASK args))")
                if len(it) == 2 and isinstance(it.items[1], SList) and isinstance(it.items[0], Atom):
                    entries.append((it.items[0], it.items[1]))
                else:
                    entries.append((None, it))
        labels: dict[str, int] = {}
        subtasks: list[Subtask] = []
        checks: list = []
        afters: list[list[int]] = []
        for i, (label, call) in enumerate(entries, start=1):
            if label is not None:
                if label.low in labels:
                    raise err(label, f"subtask label {label.text} used twice")
                labels[label.low] = i
            if not isinstance(call.items[0], Atom):
                raise err(call, "expected a task name")
            t = self.tasks.get(call.items[0].low)
            if t is None:
                raise err(call.items[0], f"unknown task {call.items[0].text!r}")
            args = []
            for j, a in enumerate(call.items[1:]):
                term, ty = self.term(a, scope)
                args.append(term)
                if j < len(t.params):
                    checks.append((a, term, ty, t.params[j].type))
            if len(args) != len(t.params):
                raise err(call, f"task {t.name} takes {len(t.params)} argument"
                                 f"{'s' if len(t.params) != 1 else ''}, given {len(args)}")
            subtasks.append(Subtask(i, t.name, tuple(args), (), call.pos))
            afters.append([i - 1] if ordered and i > 1 else [])
        if ":ordering" in kv:
            o = kv[":ordering"]
            if not isinstance(o, SList):
                raise err(o, "expected (and (< LABEL LABEL) ...)")
            cons = o.items[1:] if o.head() == "and" else ([o] if o.items else [])
            for c in cons:
                if not isinstance(c, SList) or len(c) != 3 or c.head() not in ("<", ">") \
                        or not all(isinstance(x, Atom) for x in c.items[1:]):
                    raise err(c, "expected an ordering constraint (< LABEL LABEL)")
                ids = []
                for x in c.items[1:]:
                    if x.low not in labels:
                        raise err(x, f"unknown subtask label {x.text}")
                    ids.append(labels[x.low])
                before, after = (ids[0], ids[1]) if c.head() == "<" else (ids[1], ids[0])
                if before not in afters[after - 1]:
                    afters[after - 1].append(before)
            check_acyclic(afters, o)
        subtasks = [Subtask(s.id, s.task, s.args, tuple(afters[k]), s.pos) for k, s in enumerate(subtasks)]
        return subtasks, checks

    # ------------------------------------------------------------------ methods

    METHOD_KEYS = {":parameters": ":parameters", ":task": ":task", ":precondition": ":precondition",
                   ":constraints": ":constraints", **TN_KEYS}

    def method(self, sec: SList, extra: tuple = ()) -> tuple[str, Decomposition, MethodInfo]:
        """The method's decomposition, and what persistence.py needs of it. `extra`: the
        persistent preconditions of its subtasks (a second pass), checked like its own."""
        if len(sec) < 2:
            raise err(sec, "expected (:method NAME :parameters (...) :task (...) ...)")
        mname = self.check_name(sec.items[1], "a method name")
        owner = f"method {mname.text}"
        kv = self.keyed(sec.items, 2, self.METHOD_KEYS, owner, sec)
        if ":task" not in kv:
            raise err(sec, f"expected :task in {owner}")
        tcall = kv[":task"]
        if not isinstance(tcall, SList) or not tcall.items or not isinstance(tcall.items[0], Atom):
            raise err(tcall, "expected (TASK args) after :task")
        task = self.tasks.get(tcall.items[0].low)
        if task is None:
            raise err(tcall.items[0], f"unknown task {tcall.items[0].text!r}")
        if task.primitive:
            raise err(tcall.items[0], f"{task.name} is an action; a method decomposes a compound task")
        targs = tcall.items[1:]
        if len(targs) != len(task.params):
            raise err(tcall, f"task {task.name} takes {len(task.params)} arguments, given {len(targs)}")
        mparams = self.params(kv[":parameters"]) if ":parameters" in kv else []
        declared = {a.low: (a, t) for a, t in mparams}
        pnames = [p.name for p in task.params]
        taken = {n.lower() for n in pnames}
        scope = Scope()
        pre_items: list[Cond] = []          # over the task's parameters only
        # the task's arguments: variables become the task's parameters, the rest equalities
        for i, a in enumerate(targs):
            pv = Var(pnames[i], a.pos if isinstance(a, Atom) else tcall.pos)
            ptype = task.params[i].type
            if isinstance(a, Atom) and a.text.startswith("?"):
                if a.low not in declared:
                    raise err(a, f"unknown variable {a.text} (not in the parameters of {owner})")
                if a.low in scope.vars:
                    pre_items.append(Compare("==", Var(scope.vars[a.low][0]), pv, a.pos))
                    continue
                mtype = declared[a.low][1]
                scope.vars[a.low] = (pnames[i], mtype)
                if not self.is_sub(ptype, mtype):
                    pre_items.append(self.type_test(pv, mtype, ptype, a.pos))
            else:
                term, ty = self.term(a, scope)
                pre_items.append(Compare("==", pv, term, a.pos))
        # the other parameters are bound like SELECT
        free: list[tuple[str, str, Atom]] = []
        for a, t in mparams:
            if a.low in scope.vars:
                continue
            name = a.text
            if name.lower() in taken:
                k = 1
                while f"{a.text}__{k}".lower() in taken or f"{a.text}__{k}".lower() in declared:
                    k += 1
                name = f"{a.text}__{k}"
            taken.add(name.lower())
            scope.vars[a.low] = (name, t)
            free.append((name, t, a))
        free_names = {n for n, _, _ in free}
        btype = {n: t for n, t, _ in free}
        # preconditions, split into conjuncts, each with the free variables it mentions
        conj: list[tuple[Cond, set[str]]] = []
        if ":precondition" in kv:
            for part in conjuncts(kv[":precondition"]):
                c = self.cond(part, scope)
                fv = mentions(part, scope) & free_names
                conj.append((c, fv))
        # variable constraints: (= ?a ?b), (not (= ?a ?b)), (sortof ?v - type)
        sorts: list[tuple[Atom, Term, str, str]] = []
        if ":constraints" in kv:
            for part in conjuncts(kv[":constraints"]):
                if isinstance(part, SList) and part.head() == "sortof":
                    if len(part) != 4 or not isinstance(part.items[1], Atom) \
                            or not isinstance(part.items[2], Atom) or part.items[2].text != "-":
                        raise err(part, "expected (sortof ?VAR - TYPE)")
                    term, ty = self.term(part.items[1], scope)
                    sorts.append((part.items[1], term, ty, self.type_name(part.items[3])))
                    continue
                eq = part.items[1] if isinstance(part, SList) and part.head() == "not" and len(part) == 2 else part
                if not (isinstance(eq, SList) and eq.head() == "="):
                    raise err(part, "unsupported HDDL feature: method :constraints other than "
                                     "(= ...), (not (= ...)) and (sortof ?v - type)")
                c = self.cond(part, scope)
                conj.append((c, mentions(part, scope) & free_names))
        # the subtasks, and the typing of their arguments
        subtasks, checks = self.task_network(kv, scope, owner, sec)
        checks = checks + [(node, term, ty, want) for node, term, ty, want in sorts]
        impossible = False
        for node, term, ty, want in checks:
            if self.is_sub(ty, want):
                continue
            if not self.is_sub(want, ty):
                impossible = True      # disjoint types: this method never applies
                continue
            if isinstance(term, Var) and term.name in free_names:
                if self.is_sub(want, btype[term.name]):
                    btype[term.name] = want
            elif isinstance(term, Var):
                conj.append((self.type_test(term, want, ty, node.pos), set()))
            else:  # a constant of a supertype: known statically
                o = self.object(term.name)
                if o is None or not self.is_sub(o.type, want):
                    impossible = True
        if impossible:
            pre_items.append(Or(()))
        at_start = tuple(pre_items) + tuple(c for c, fv in conj if not fv)
        if self.lift and not impossible:
            for c in list(self.lifted(subtasks)) + list(extra):
                if all(c != x for x, _ in conj):
                    conj.append((c, cond_vars(c) & free_names))
        order = binding_order([n for n, _, _ in free], conj)
        filters: dict[str, list[Cond]] = {n: [] for n in order}
        for c, fv in conj:
            if not fv:
                pre_items.append(c)
            else:
                last = max(fv, key=order.index)
                filters[last].append(c)
        # a variable nothing reads only needs some object of its type: no branching on it
        used = {v for _, fv in conj for v in fv}
        for st in subtasks:
            used |= {a.name for a in st.args if isinstance(a, Var)}
        bindings = tuple(Binding(n, "select" if n in used else "selectonce", btype[n],
                                 flatten(And(tuple(filters[n]))),
                                 pos=next(a.pos for m, _, a in free if m == n)) for n in order)
        dec = Decomposition(flatten(And(tuple(pre_items))), bindings, tuple(subtasks), mname.text, sec.pos)
        types = {pnames[i]: task.params[i].type for i in range(len(pnames))}
        types.update(btype)
        info = MethodInfo(task.name, tuple(subtasks), at_start, types, frozenset(free_names), impossible)
        return task.name, dec, info

    def lifted(self, subtasks: list[Subtask]) -> list[Cond]:
        """Preconditions of the method's actions that can be checked when the method is chosen
        (a pure pruning: no plan is lost, docs/hddl.md): the static parts of every primitive
        subtask's preconditions, and all of the first subtask's if it is primitive and comes
        first in every linearization (decomposition is contiguous, S14, and nothing runs between
        choosing a method and its first action without belief management, S3)."""
        minimal = [s.id for s in subtasks if not s.after]
        first = minimal[0] if len(minimal) == 1 else None
        static = self.static_names()
        out: list[Cond] = []
        for s in subtasks:
            a = self.compiled_actions.get(s.task)
            if a is None:
                continue
            mapping = {p.name: arg for p, arg in zip(a.params, s.args)}
            for c in a.preconditions.items:
                if s.id == first or attrs_read(c) <= static:
                    out.append(self.subst(c, mapping))
        return out

    def static_names(self) -> set[str]:
        names = {p.name for p in self.preds.values() if p.static}
        names |= {f.name for f in self.funcs.values()}
        k = max((p.arity for p in self.preds.values()), default=0)
        names |= {tuple_attr(i + 1) for i in range(k)}
        return names

    def subst(self, x, mapping: dict):
        """A copy of a condition or term with variables replaced (bound variables renamed)."""
        if isinstance(x, Var):
            return mapping.get(x.name, x)
        if isinstance(x, (Lit, ObjRef)):
            return x
        if isinstance(x, AttrRef):
            return AttrRef(self.subst(x.base, mapping), x.attr, None, x.pos)
        if isinstance(x, Compare):
            return Compare(x.op, self.subst(x.left, mapping), self.subst(x.right, mapping), x.pos)
        if isinstance(x, Member):
            return Member(self.subst(x.elem, mapping), self.subst(x.set_ref, mapping), x.negated, x.pos)
        if isinstance(x, And):
            return And(tuple(self.subst(c, mapping) for c in x.items), x.pos)
        if isinstance(x, Or):
            return Or(tuple(self.subst(c, mapping) for c in x.items), x.pos)
        if isinstance(x, Not):
            return Not(self.subst(x.item, mapping), x.pos)
        if isinstance(x, Quant):
            v = self.fresh(x.var.lstrip("?_").rstrip("0123456789") or "v")
            inner = dict(mapping)
            inner[x.var] = Var(v)
            return Quant(x.kind, x.type, v, self.subst(x.filter, inner), self.subst(x.body, inner), x.pos)
        raise TypeError(f"cannot substitute in {x!r}")  # pragma: no cover

    def object(self, name: str) -> Optional[Obj]:
        return self.objects.get(name.lower())

    def type_test(self, term: Term, want: str, have: str, pos: Pos) -> Cond:
        """The object `term` (statically of type `have`) is of type `want`."""
        if not self.is_sub(want, have) and not self.is_sub(have, want):
            return Or(())
        t = self.fresh("is")
        return Quant("exist", want, t, And((Compare("==", Var(t), term, pos),)), TRUE, pos)
