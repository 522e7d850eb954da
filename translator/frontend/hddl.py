"""HDDL (the IPC 2020 HTN track language) domain + problem -> the typed model (model.py).

The total-order subset is supported (docs/hddl.md lists it, with the mapping to the model and
what is not supported). The text is read with a lark grammar for s-expressions (positions kept
on every atom and list); the reader then walks the s-expressions and builds the model.

Mapping of predicates to attributes (attributes belong to entity types):
  0-ary p          -> bool attribute p of the synthetic entity `__world` (type `__world`)
  1-ary p(x)       -> bool attribute p of x's type            x.p == true / x.p != true
  2-ary p(x, y)    -> set attribute p of x's type, of y's type y in x.p / y not in x.p
  k-ary p, k >= 3  -> synthetic objects of type `__tuple_p` with static attributes __a1..__ak
                      (and a dynamic bool `__holds` when p is changed by some effect)
A predicate no effect changes is static (Attribute.static). Synthetic names start with `__`,
which no HDDL name may (HDDL names start with a letter; `__` names are refused), so they cannot
clash. HDDL names are kept as written; look-ups are case-insensitive (PDDL is), the first
spelling is the one kept.

Entry point: parse_hddl(domain_text, domain_file, problem_text, problem_file) -> Domain.

The reading is in stages, each a module: the s-expressions (hddl_sexp.py), the declarations
(hddl_declarations.py, DeclarationReader), the formulas, actions and methods
(hddl_formulas.py, FormulaReader; small functions over formulas in hddl_walks.py), and here
the whole: the types in order, the attributes, the initial state with the synthetic tuple
objects, the problem's tasks and goal, the interchangeable objects (symmetry.py). HddlReader
is the three readers in one object, each stage adding methods to the one before it.
"""

from __future__ import annotations

import itertools
from typing import Optional

from .hddl_declarations import (HOLDS, TOTAL_COST, WORLD, Scope, err, head_text, tuple_attr,
                                tuple_type)
from .hddl_formulas import FormulaReader
from .hddl_sexp import Atom, SExp, SList, read_sexps
from .hddl_walks import as_and, cond_vars, flatten, number
from .persistence import persistent_preconditions
from .symmetry import with_classes
from ..model import (Attribute, Cond, Decomposition, Domain, EntityType, InitialValue, Method, Obj,
                    Pos, Problem, Subtask)

MAX_TUPLES = 200_000         # synthetic tuple objects of one dynamic k-ary predicate, at most


class HddlReader(FormulaReader):
    """The model Domain of the files read (declarations, then formulas, then this whole)."""

    def sorted_types(self) -> list[str]:
        """Declaration order, except that a supertype comes before its subtypes."""
        out: list[str] = []

        def add(t: str) -> None:
            if t in out:
                return
            p = self.parent.get(t)
            if p is not None:
                add(p)
            out.append(t)

        for t in self.type_order:
            add(t)
        return out

    # ------------------------------------------------------------------ the whole

    def build(self, problem: dict[str, SExp], problem_file: str) -> Domain:
        actions = [self.action(sec) for sec in self.actions_raw]
        self.compiled_actions = {a.name: a for a in actions}
        alts: dict[str, list[Decomposition]] = {}
        drafts = [self.method(sec) for sec in self.methods_raw]
        extra: list[list[Cond]] = [[] for _ in drafts]
        if self.lift:
            extra = persistent_preconditions(
                [info for _, _, info in drafts], self.compiled_actions,
                lambda name: [p.name for p in self.tasks[name.lower()].params], self.is_sub,
                lambda name: (o.type if (o := self.object(name)) is not None else None),
                self.subst, cond_vars)
        for sec, (tname, dec, _), more in zip(self.methods_raw, drafts, extra):
            if more:          # read again, with its subtasks' persistent preconditions
                tname, dec, _ = self.method(sec, tuple(more))
            alts.setdefault(tname, []).append(dec)
        methods = []
        for low in self.task_order:
            t = self.tasks[low]
            if not t.primitive:
                methods.append(Method(t.name, tuple(t.params), None, tuple(alts.get(t.name, ())), t.pos))
        # the problem: root tasks, initial state, goal
        tasks: list[Subtask] = []
        ppos = Pos(problem_file, 1, 1)
        if ":htn" in problem:
            htn = problem[":htn"]
            kv = self.keyed(htn.items, 1, {":parameters": ":parameters", **self.TN_KEYS}, "the problem's :htn", htn)
            if ":parameters" in kv and kv[":parameters"].items:
                raise err(kv[":parameters"], "unsupported HDDL feature: parameters of the initial task network")
            scope = Scope()
            tasks, checks = self.task_network(kv, scope, "the problem's :htn", htn)
            for node, term, ty, want in checks:
                if not self.is_sub(ty, want):
                    raise err(node, f"object {term.name} is of type {ty}, the task wants {want}")
            ppos = htn.pos
        goal = None
        if ":goal" in problem:
            g = problem[":goal"]
            if len(g) != 2:
                raise err(g, "expected (:goal CONDITION)")
            goal = flatten(as_and(self.cond(g.items[1], Scope())))
        initial, tuple_objs = self.init(problem.get(":init"))
        attributes = self.attributes()
        types = [EntityType(t, self.parent.get(t), self.type_pos.get(t, Pos(self.domain_file, 1, 1)))
                 for t in self.sorted_types()]
        objects = [self.objects[o] for o in self.object_order]
        need_world = any(p.arity == 0 for p in self.preds.values()) or \
            any(not f.types and f.name.lower() != TOTAL_COST for f in self.funcs.values())
        if need_world:
            types.append(EntityType(WORLD, None))
            objects.append(Obj(WORLD, WORLD))
        for p in self.preds.values():
            if p.arity >= 3:
                types.append(EntityType(tuple_type(p.name), None, p.pos))
        objects += tuple_objs
        domain = Domain(types=tuple(types), attributes=tuple(attributes), objects=tuple(objects),
                        myself=None, initial=tuple(initial), methods=tuple(methods),
                        actions=tuple(actions), problem=Problem(tuple(tasks), (), goal, ppos),
                        source=self.domain_file, pos=Pos(self.domain_file, 1, 1))
        return with_classes(domain, self.composites)

    def attributes(self) -> list[Attribute]:
        out = []
        for p in self.preds.values():
            if p.arity == 0:
                out.append(Attribute(WORLD, p.name, p.static, False, "bool", p.pos))
            elif p.arity == 1:
                owner = p.types[0]
                for t in p.seen0:
                    owner = self.lca(owner, t)
                out.append(Attribute(owner, p.name, p.static, False, "bool", p.pos))
            elif p.arity == 2:
                owner, vt = p.types
                for t in p.seen0:
                    owner = self.lca(owner, t)
                for t in p.seen1:
                    vt = self.lca(vt, t)
                out.append(Attribute(owner, p.name, p.static, True, vt, p.pos))
            else:
                tt = tuple_type(p.name)
                for i, t in enumerate(p.types):
                    out.append(Attribute(tt, tuple_attr(i + 1), True, False, t, p.pos))
                if not p.static:
                    out.append(Attribute(tt, HOLDS, False, False, "bool", p.pos))
        for f in self.funcs.values():
            if f.name.lower() == TOTAL_COST:
                continue
            owner = f.types[0] if f.types else WORLD
            out.append(Attribute(owner, f.name, True, False, "number", f.pos))
        return out

    def init(self, sec: Optional[SList]) -> tuple[list[InitialValue], list[Obj]]:
        values: list[InitialValue] = []
        true_tuples: dict[str, list[tuple[tuple[str, ...], Pos]]] = {}
        if sec is not None:
            for f in sec.items[1:]:
                if not isinstance(f, SList) or not f.items:
                    raise err(f, "expected a ground atom (PREDICATE objects) in :init")
                h = f.head()
                if h == "not":
                    continue            # closed world: false is the default
                if h == "=":
                    v = self.init_number(f)
                    if v is not None:
                        values.append(v)
                    continue
                if h not in self.preds:
                    if h in self.funcs:
                        raise err(f, "expected (= (FUNCTION args) NUMBER) for a function value")
                    raise err(f.items[0], f"unknown predicate {head_text(f)!r}")
                p, args = self.atom_args(f, Scope())
                names = tuple(a.name for a, _ in args)
                if p.arity == 0:
                    values.append(InitialValue(WORLD, p.name, None, "=", True, f.pos))
                elif p.arity == 1:
                    values.append(InitialValue(names[0], p.name, None, "=", True, f.pos))
                elif p.arity == 2:
                    values.append(InitialValue(names[0], p.name, None, "<<=", names[1], f.pos))
                else:
                    true_tuples.setdefault(p.name, []).append((names, f.pos))
        objs: list[Obj] = []
        for p in self.preds.values():
            if p.arity < 3:
                continue
            tt = tuple_type(p.name)
            trues = true_tuples.get(p.name, [])
            if p.static:
                combos = []
                seen = set()
                for names, pos in trues:
                    if names not in seen:
                        seen.add(names)
                        combos.append((names, pos))
            else:
                domains = [[o.name for o in self.objects_of(t)] for t in p.types]
                size = 1
                for dom in domains:
                    size *= len(dom)
                if size > MAX_TUPLES:
                    raise err(p, f"predicate {p.name} has {size} possible tuples (more than "
                                  f"{MAX_TUPLES}): too many synthetic tuple objects")
                combos = [(c, p.pos) for c in itertools.product(*domains)]
                have = {c for c, _ in combos}
                combos += [(n, pos) for n, pos in trues if n not in have]
            trueset = {n for n, _ in trues}
            for names, pos in combos:
                oname = f"__{p.name}({','.join(names)})"
                objs.append(Obj(oname, tt, pos))
                self.composites[oname] = (p.name, tuple(names))
                for i, n in enumerate(names):
                    values.append(InitialValue(oname, tuple_attr(i + 1), None, "=", n, pos))
                if not p.static and names in trueset:
                    values.append(InitialValue(oname, HOLDS, None, "=", True, pos))
        return values, objs

    def init_number(self, f: SList) -> Optional[InitialValue]:
        if len(f) != 3 or not isinstance(f.items[1], SList) or not isinstance(f.items[2], Atom):
            raise err(f, "expected (= (FUNCTION objects) NUMBER)")
        fx = f.items[1]
        h = fx.head()
        if h not in self.funcs:
            raise err(fx, f"unknown function {head_text(fx)!r}")
        fn = self.funcs[h]
        n = number(f.items[2].text)
        if n is None:
            raise err(f.items[2], f"expected a number, got {f.items[2].text!r}")
        args = [self.term(a, Scope()) for a in fx.items[1:]]
        if len(args) != len(fn.types):
            raise err(fx, f"function {fn.name} takes {len(fn.types)} arguments, given {len(args)}")
        if h == TOTAL_COST:
            return None                 # (= (total-cost) 0): the plan's cost starts at 0
        entity = args[0][0].name if args else WORLD
        return InitialValue(entity, fn.name, None, "=", n, f.pos)

# --------------------------------------------------------------------------- entry point

def parse_hddl(domain_text: str, domain_file: str, problem_text: Optional[str],
               problem_file: Optional[str], *, lift: bool = True) -> Domain:
    """An HDDL domain and problem as one model Domain (Domain.problem from the problem file).

    lift: copy the checkable preconditions of a method's actions into the method's
    preconditions and binding filters (HddlReader.lifted; prunes, loses no plan)."""
    r = HddlReader()
    r.lift = lift
    r.read_domain(read_sexps(domain_text, domain_file), domain_file)
    r.uses_cost = TOTAL_COST in r.funcs
    problem: dict[str, SExp] = {}
    pfile = problem_file or "<no problem>"
    if problem_text is not None:
        problem = r.read_problem(read_sexps(problem_text, pfile), pfile)
    return r.build(problem, pfile)
