"""The HDDL reader's declarations: types, constants and objects, predicates, functions, tasks
and actions' signatures, from the domain file, and the objects from the problem file.

`DeclarationReader` holds what is declared, looked up case-insensitively (PDDL is) with the
first spelling kept; each declaration is checked as it is read (a name declared twice, an
unknown type, a cycle of supertypes, a reserved or `__` name, an unsupported section) and a
mistake is a HatpError at the s-expression concerned. It marks the predicates some action's
effect changes (the others are static). The formulas that use these declarations are
hddl_formulas.py's, the model built from them hddl.py's.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

from ..errors import HatpError
from .hddl_sexp import Atom, SExp, SList
from ..model import AGENT, ATTRIBUTE, ENTITY, PRIMITIVE_TYPES, Action, Obj, Param, Pos

ROOT_TYPE = "object"
WORLD = "__world"            # the synthetic type and object of 0-ary predicates and functions
HOLDS = "__holds"            # the dynamic bool of a tuple object
TOTAL_COST = "total-cost"


def tuple_type(pred: str) -> str:
    return f"__tuple_{pred}"


def tuple_attr(i: int) -> str:
    return f"__a{i}"


# --------------------------------------------------------------------------- declarations

@dataclass
class Pred:
    name: str
    types: list[str]
    pos: Pos
    static: bool = True
    # static types seen in the first and second argument position (widen the attribute)
    seen0: set = field(default_factory=set)
    seen1: set = field(default_factory=set)

    @property
    def arity(self) -> int:
        return len(self.types)


@dataclass
class _Func:
    name: str
    types: list[str]
    pos: Pos


@dataclass
class _Task:
    name: str
    params: list[Param]
    pos: Pos
    primitive: bool = False


def err(node, message: str) -> HatpError:
    return HatpError(node.pos, message)


def head_text(s: SList) -> str:
    """The name a list starts with, as written; '(' when it starts with a list, not a name."""
    if s.items and isinstance(s.items[0], Atom):
        return s.items[0].text
    return "(" if s.items else "()"


UNSUPPORTED_SECTIONS = {
    ":durative-action": "durative actions",
    ":derived": "derived predicates (axioms)",
    ":constraints": "state-trajectory constraints (:constraints)",
    ":process": "processes", ":event": "events",
    ":axiom": "derived predicates (axioms)",
}

RESERVED_TYPES = {ENTITY.lower(), AGENT.lower(), ATTRIBUTE.lower()} | set(PRIMITIVE_TYPES)


class Scope:
    """Variables in scope: lower-cased HDDL name -> (model variable name, type)."""

    def __init__(self, vars: Optional[dict] = None):
        self.vars: dict[str, tuple[str, str]] = dict(vars or {})

    def child(self) -> "Scope":
        return Scope(self.vars)


class DeclarationReader:
    """What the domain and problem files declare (the first pass of parse_hddl)."""

    def __init__(self) -> None:
        self.types: dict[str, str] = {}           # low -> name
        self.parent: dict[str, Optional[str]] = {ROOT_TYPE: None}
        self.type_pos: dict[str, Pos] = {}
        self.type_order: list[str] = [ROOT_TYPE]
        self.types[ROOT_TYPE] = ROOT_TYPE
        self.objects: dict[str, Obj] = {}          # low -> Obj
        self.object_order: list[str] = []
        self.preds: dict[str, Pred] = {}
        self.funcs: dict[str, _Func] = {}
        self.tasks: dict[str, _Task] = {}          # compound and primitive, low -> _Task
        self.task_order: list[str] = []
        self.uses_cost = False
        self.fresh_counter = 0
        self.domain_name: Optional[str] = None
        self.domain_file = "<domain>"
        self.lift = True
        self.compiled_actions: dict[str, Action] = {}
        self.composites: dict[str, tuple[str, tuple[str, ...]]] = {}   # tuple object -> (pred, components)
        self.methods_raw: list[SList] = []         # the domain's (:method ...) and (:action ...)
        self.actions_raw: list[SList] = []

    # ------------------------------------------------------------------ helpers

    def fresh(self, base: str) -> str:
        self.fresh_counter += 1
        return f"?__{base}{self.fresh_counter}"

    def type_name(self, atom: SExp) -> str:
        if isinstance(atom, SList):
            if atom.head() == "either":
                raise err(atom, "unsupported HDDL feature: `either` types")
            raise err(atom, "expected a type name")
        t = self.types.get(atom.low)
        if t is None:
            raise err(atom, f"unknown type {atom.text!r}")
        return t

    def ancestry(self, t: str) -> list[str]:
        out = []
        cur: Optional[str] = t
        while cur is not None and cur not in out:
            out.append(cur)
            cur = self.parent.get(cur)
        return out

    def is_sub(self, sub: str, sup: str) -> bool:
        return sup in self.ancestry(sub)

    def lca(self, a: str, b: str) -> str:
        anc = self.ancestry(a)
        for t in self.ancestry(b):
            if t in anc:
                return t
        return ROOT_TYPE

    def objects_of(self, t: str) -> list[Obj]:
        return [self.objects[o] for o in self.object_order if self.is_sub(self.objects[o].type, t)]

    def check_name(self, atom: SExp, what: str) -> Atom:
        if not isinstance(atom, Atom):
            raise err(atom, f"expected {what}, got a list")
        if atom.text.startswith("?"):
            raise err(atom, f"expected {what}, got the variable {atom.text!r}")
        if atom.text.startswith(":"):
            raise err(atom, f"expected {what}, got the keyword {atom.text!r}")
        if atom.text.startswith("__"):
            raise err(atom, f"names starting with '__' are reserved for synthetic names: {atom.text!r}")
        return atom

    def typed_list(self, lst: SExp, want_vars: bool, what: str) -> list[tuple[Atom, str]]:
        """`a b - T c - U d` -> [(a, T), (b, T), (c, U), (d, object)]."""
        if not isinstance(lst, SList):
            raise err(lst, f"expected a parenthesised list of {what}")
        out: list[tuple[Atom, str]] = []
        pending: list[Atom] = []
        items = lst.items
        i = 0
        while i < len(items):
            it = items[i]
            if isinstance(it, Atom) and it.text == "-":
                if i + 1 >= len(items):
                    raise err(it, "expected a type name after '-'")
                if not pending:
                    raise err(it, f"expected {what} before '- TYPE'")
                t = self.type_name(items[i + 1])
                out.extend((a, t) for a in pending)
                pending = []
                i += 2
                continue
            if not isinstance(it, Atom):
                raise err(it, f"expected {what}, got a list")
            if want_vars and not it.text.startswith("?"):
                raise err(it, f"expected a variable (?name), got {it.text!r}")
            if not want_vars:
                self.check_name(it, what)
            pending.append(it)
            i += 1
        out.extend((a, ROOT_TYPE) for a in pending)
        return out

    def params(self, lst: SExp) -> list[tuple[Atom, str]]:
        out = self.typed_list(lst, True, "parameters")
        seen = set()
        for a, _ in out:
            if a.low in seen:
                raise err(a, f"parameter {a.text} declared twice")
            seen.add(a.low)
        return out

    @staticmethod
    def keyed(items: list, start: int, allowed: dict[str, str], owner: str, node) -> dict[str, SExp]:
        """`:key value` pairs from items[start:]; the canonical key for each allowed synonym."""
        out: dict[str, SExp] = {}
        i = start
        while i < len(items):
            k = items[i]
            if not isinstance(k, Atom) or not k.text.startswith(":"):
                raise err(k, f"expected a keyword (:parameters, ...) in {owner}")
            if k.low not in allowed:
                if k.low == ":constraints":
                    raise err(k, f"unsupported HDDL feature: :constraints in {owner}")
                raise err(k, f"unknown keyword {k.text} in {owner}; expected one of "
                              + ", ".join(sorted(set(allowed))))
            if i + 1 >= len(items):
                raise err(k, f"expected a value after {k.text}")
            canon = allowed[k.low]
            if canon in out:
                raise err(k, f"{k.text} given twice in {owner}")
            out[canon] = items[i + 1]
            out[canon + "@key"] = k
            i += 2
        return out

    # ------------------------------------------------------------------ domain

    def read_domain(self, sexps: list[SExp], filename: str) -> list[SList]:
        self.domain_file = filename
        define = self._define(sexps, filename, "domain")
        hdr = define.items[1]
        self.domain_name = hdr.items[1].text
        methods: list[SList] = []
        actions: list[SList] = []
        sections = define.items[2:]
        # declarations first, in an order that resolves forward references
        by_kind: dict[str, list[SList]] = {}
        for sec in sections:
            if not isinstance(sec, SList) or not sec.items or not isinstance(sec.items[0], Atom) \
                    or not sec.items[0].text.startswith(":"):
                raise err(sec, "expected a domain section such as (:types ...), (:action ...)")
            k = sec.head()
            if k in UNSUPPORTED_SECTIONS:
                raise err(sec, f"unsupported HDDL feature: {UNSUPPORTED_SECTIONS[k]} ({sec.items[0].text})")
            if k not in (":requirements", ":types", ":constants", ":predicates", ":functions",
                         ":task", ":method", ":action"):
                raise err(sec, f"unknown domain section {sec.items[0].text}")
            by_kind.setdefault(k, []).append(sec)
        for sec in by_kind.get(":types", []):
            self._types(sec)
        for sec in by_kind.get(":constants", []):
            for a, t in self.typed_list(SList(sec.items[1:], sec.pos), False, "constant names"):
                self._add_object(a, t)
        for sec in by_kind.get(":predicates", []):
            self._predicates(sec)
        for sec in by_kind.get(":functions", []):
            self._functions(sec)
        for sec in sections:
            if sec.head() == ":task":
                self._task_decl(sec)
            elif sec.head() == ":action":
                self._action_decl(sec)
                actions.append(sec)
            elif sec.head() == ":method":
                methods.append(sec)
        self.methods_raw = methods
        self.actions_raw = actions
        return methods

    def _define(self, sexps: list[SExp], filename: str, kind: str) -> SList:
        what = f"(define ({kind} NAME) ...)"
        if not sexps:
            raise HatpError(Pos(filename, 1, 1), f"expected {what}, the file is empty")
        if len(sexps) > 1:
            raise err(sexps[1], f"expected the end of the file after {what}")
        d = sexps[0]
        if not isinstance(d, SList) or d.head() != "define":
            raise err(d, f"expected {what}")
        if len(d) < 2 or not isinstance(d.items[1], SList) or d.items[1].head() != kind \
                or len(d.items[1]) != 2 or not isinstance(d.items[1].items[1], Atom):
            raise err(d.items[1] if len(d) > 1 else d, f"expected ({kind} NAME) after define")
        return d

    def _types(self, sec: SList) -> None:
        items = sec.items[1:]
        # declare every name first (a supertype may be used before it is declared)
        for it in items:
            if isinstance(it, Atom) and it.text != "-":
                self.check_name(it, "a type name")
                self._declare_type(it)
            elif isinstance(it, SList):
                if it.head() == "either":
                    raise err(it, "unsupported HDDL feature: `either` types")
                raise err(it, "expected a type name, got a list")
        for a, t in self.typed_list(SList(items, sec.pos), False, "type names"):
            name = self.types[a.low]
            if name == ROOT_TYPE:
                if t != ROOT_TYPE:
                    raise err(a, "the type object is the root and has no supertype")
                continue
            if self.parent.get(name) not in (None, ROOT_TYPE) and self.parent[name] != t:
                raise err(a, f"type {a.text} given two supertypes")
            if t == name or name in self.ancestry(t):
                raise err(a, f"type {a.text} is its own supertype (cycle)")
            self.parent[name] = t

    def _declare_type(self, a: Atom) -> None:
        if a.low in RESERVED_TYPES:
            raise err(a, f"the type name {a.text!r} is reserved by HATP-ASP's model")
        if a.low not in self.types:
            self.types[a.low] = a.text
            self.parent[a.text] = ROOT_TYPE
            self.type_pos[a.text] = a.pos
            self.type_order.append(a.text)

    def _add_object(self, a: Atom, t: str) -> None:
        old = self.objects.get(a.low)
        if old is not None:
            if old.type != t:
                raise err(a, f"object {a.text} declared again with another type ({old.type}, {t})")
            return
        self.objects[a.low] = Obj(a.text, t, a.pos)
        self.object_order.append(a.low)

    def _predicates(self, sec: SList) -> None:
        for p in sec.items[1:]:
            if not isinstance(p, SList) or not p.items:
                raise err(p, "expected a predicate declaration (name ?x - type ...)")
            name = self.check_name(p.items[0], "a predicate name")
            if name.low in self.preds or name.low in self.funcs:
                raise err(name, f"predicate {name.text} declared twice")
            ps = self.typed_list(SList(p.items[1:], p.pos), True, "predicate parameters")
            self.preds[name.low] = Pred(name.text, [t for _, t in ps], name.pos)

    def _functions(self, sec: SList) -> None:
        items = sec.items[1:]
        i = 0
        while i < len(items):
            f = items[i]
            if isinstance(f, Atom) and f.text == "-":
                if i + 1 >= len(items) or not isinstance(items[i + 1], Atom) \
                        or items[i + 1].low not in ("number", "int", "integer"):
                    raise err(f, "unsupported HDDL feature: object fluents (functions must be numbers)")
                i += 2
                continue
            if not isinstance(f, SList) or not f.items:
                raise err(f, "expected a function declaration (name ?x - type ...)")
            name = self.check_name(f.items[0], "a function name")
            if name.low in self.preds or name.low in self.funcs:
                raise err(name, f"function {name.text} declared twice (or also a predicate)")
            ps = self.typed_list(SList(f.items[1:], f.pos), True, "function parameters")
            if name.low != TOTAL_COST and len(ps) > 1:
                raise err(name, f"unsupported HDDL feature: numeric function {name.text} with "
                                 f"{len(ps)} arguments (only 0- and 1-ary static functions in costs)")
            self.funcs[name.low] = _Func(name.text, [t for _, t in ps], name.pos)
            i += 1

    def _task_decl(self, sec: SList) -> None:
        if len(sec) < 2:
            raise err(sec, "expected (:task NAME :parameters (...))")
        name = self.check_name(sec.items[1], "a task name")
        kv = self.keyed(sec.items, 2, {":parameters": ":parameters"}, f"task {name.text}", sec)
        ps = self.params(kv[":parameters"]) if ":parameters" in kv else []
        self._add_task(name, [Param(a.text, t, a.pos) for a, t in ps], False)

    def _add_task(self, name: Atom, params: list[Param], primitive: bool) -> None:
        if name.low in self.tasks:
            old = self.tasks[name.low]
            raise err(name, f"{'action' if primitive else 'task'} {name.text} already declared "
                             f"(as {'an action' if old.primitive else 'a task'} at {old.pos})")
        self.tasks[name.low] = _Task(name.text, params, name.pos, primitive)
        self.task_order.append(name.low)

    ACTION_KEYS = {":parameters": ":parameters", ":precondition": ":precondition",
                   ":effect": ":effect", ":effects": ":effect"}

    def _action_decl(self, sec: SList) -> None:
        if len(sec) < 2:
            raise err(sec, "expected (:action NAME :parameters (...) ...)")
        name = self.check_name(sec.items[1], "an action name")
        kv = self.keyed(sec.items, 2, self.ACTION_KEYS, f"action {name.text}", sec)
        ps = self.params(kv[":parameters"]) if ":parameters" in kv else []
        self._add_task(name, [Param(a.text, t, a.pos) for a, t in ps], True)
        # which predicates effects change (static or not)
        if ":effect" in kv:
            self._mark_dynamic(kv[":effect"])

    def _mark_dynamic(self, e: SExp) -> None:
        if not isinstance(e, SList) or not e.items:
            return
        h = e.head()
        if h in ("and",):
            for x in e.items[1:]:
                self._mark_dynamic(x)
        elif h == "not":
            if len(e) > 1:
                self._mark_dynamic(e.items[1])
        elif h == "forall":
            if len(e) > 2:
                self._mark_dynamic(e.items[2])
        elif h == "when":
            if len(e) > 2:
                self._mark_dynamic(e.items[2])
        elif h in self.preds:
            self.preds[h].static = False
        elif h in ("increase", "decrease", "assign", "scale-up", "scale-down"):
            if len(e) > 1 and isinstance(e.items[1], SList) and e.items[1].head() in self.funcs \
                    and e.items[1].head() != TOTAL_COST:
                raise err(e, f"unsupported HDDL feature: numeric fluents changed by effects ({e.items[0].text})")

    # ------------------------------------------------------------------ problem

    def read_problem(self, sexps: list[SExp], filename: str) -> dict[str, SExp]:
        define = self._define(sexps, filename, "problem")
        out: dict[str, SExp] = {}
        for sec in define.items[2:]:
            if not isinstance(sec, SList) or not sec.items or not isinstance(sec.items[0], Atom) \
                    or not sec.items[0].text.startswith(":"):
                raise err(sec, "expected a problem section such as (:objects ...), (:init ...)")
            k = sec.head()
            if k == ":constraints":
                raise err(sec, "unsupported HDDL feature: state-trajectory constraints (:constraints)")
            if k not in (":domain", ":requirements", ":objects", ":htn", ":init", ":goal", ":metric"):
                raise err(sec, f"unknown problem section {sec.items[0].text}")
            if k in out:
                raise err(sec, f"section {sec.items[0].text} given twice")
            out[k] = sec
        if ":domain" in out:
            d = out[":domain"]
            if len(d) != 2 or not isinstance(d.items[1], Atom):
                raise err(d, "expected (:domain NAME)")
            if self.domain_name is not None and d.items[1].low != self.domain_name.lower():
                raise err(d.items[1], f"the problem is for domain {d.items[1].text!r}, "
                                       f"the domain file defines {self.domain_name!r}")
        if ":objects" in out:
            sec = out[":objects"]
            for a, t in self.typed_list(SList(sec.items[1:], sec.pos), False, "object names"):
                self._add_object(a, t)
        if ":metric" in out:
            m = out[":metric"]
            ok = (len(m) == 3 and isinstance(m.items[1], Atom) and m.items[1].low == "minimize"
                  and isinstance(m.items[2], SList) and m.items[2].head() == TOTAL_COST)
            if not ok:
                raise err(m, "unsupported HDDL feature: a :metric other than (minimize (total-cost))")
        return out
