"""HDDL (the IPC 2020 HTN track language) domain + problem -> the typed model (model.py).

The total-order subset is supported (docs/hddl.md lists it, with the mapping to the model and
what is not supported). The text is read with a lark grammar for s-expressions (positions kept
on every atom and list); this module then walks the s-expressions and builds the model.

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
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Optional, Union

from ..errors import HatpError
from .lark_import import (Lark, Token, Transformer, UnexpectedEOF, UnexpectedInput,
                          UnexpectedToken)
from .persistence import MethodInfo, persistent_preconditions
from .symmetry import with_classes
from ..model import (AGENT, ATTRIBUTE, ENTITY, PRIMITIVE_TYPES, TRUE, Action, And, Assign,
                    AttrRef, Attribute, Binding, Compare, Cond, Decomposition, Domain, Effect,
                    EntityType, ForallEff, IfEff, InitialValue, Lit, Member, Method, Not, Obj,
                    ObjRef, Or, Param, Pos, Problem, Quant, SetAdd, SetRemove, Subtask, Term,
                    Var)

ROOT_TYPE = "object"
WORLD = "__world"            # the synthetic type and object of 0-ary predicates and functions
HOLDS = "__holds"            # the dynamic bool of a tuple object
TOTAL_COST = "total-cost"
MAX_TUPLES = 200_000         # synthetic tuple objects of one dynamic k-ary predicate, at most


def tuple_type(pred: str) -> str:
    return f"__tuple_{pred}"


def tuple_attr(i: int) -> str:
    return f"__a{i}"


# --------------------------------------------------------------------------- s-expressions

_GRAMMAR = r"""
start: _sexp*
_sexp: list | ATOM
list: LPAR _sexp* RPAR
LPAR: "("
RPAR: ")"
ATOM: /[^\s();]+/
_SKIP: /(\s|;[^\n]*)+/
%ignore _SKIP
"""


class Atom:
    """A symbol or number, with its position; `low` is the lower-cased text (for look-ups)."""
    __slots__ = ("text", "low", "pos")

    def __init__(self, text: str, pos: Pos):
        self.text = text
        self.low = text.lower()
        self.pos = pos

    def __repr__(self) -> str:
        return self.text


class SList:
    """A parenthesised list, with the position of its `(`."""
    __slots__ = ("items", "pos")

    def __init__(self, items: list, pos: Pos):
        self.items = items
        self.pos = pos

    def __len__(self) -> int:
        return len(self.items)

    def __getitem__(self, i):
        return self.items[i]

    def __repr__(self) -> str:
        return "(" + " ".join(map(repr, self.items)) + ")"

    def head(self) -> Optional[str]:
        """The lower-cased first atom, or None."""
        if self.items and isinstance(self.items[0], Atom):
            return self.items[0].low
        return None


SExp = Union[Atom, SList]


class _Build(Transformer):
    def __init__(self, filename: str):
        super().__init__()
        self.filename = filename

    def start(self, items):
        return items

    def list(self, items):
        lpar = items[0]
        return SList(items[1:-1], Pos(self.filename, lpar.line, lpar.column))

    def ATOM(self, tok: Token):
        return Atom(str(tok), Pos(self.filename, tok.line, tok.column))


_parser_cache: dict[str, Lark] = {}


def _lark() -> Lark:
    p = _parser_cache.get("p")
    if p is None:
        p = Lark(_GRAMMAR, parser="lalr", lexer="basic")
        _parser_cache["p"] = p
    return p


# The deepest parentheses may nest (docs/hddl.md, "Limits"). The reader below is iterative, but
# what reads its lists (this module, the checks, both planners, the validator) recurses;
# refusing deeper text here, once, keeps every later walk within Python's recursion limit.
# The IPC 2020 files nest at most 5 levels; the whole pipeline is tested at this depth
# (tests/cli/test_no_traceback.py).
MAX_NESTING = 64


def read_sexps(text: str, filename: str) -> list[SExp]:
    """The top-level s-expressions of a file; a syntax error is a positioned HatpError.

    The tokens (with their positions) come from the lark grammar's lexer; matching the
    parentheses of that token stream is done here, which is about three times faster than
    lark's LALR parser on the large IPC problems and gives better messages (the unclosed '(').
    `read_sexps_lalr` is the same through the full grammar (the tests check they agree)."""
    stack: list[tuple[Token, list]] = []
    top: list = []
    cur = top
    for tok in _lark().lex(text):
        ty = tok.type
        if ty == "ATOM":
            cur.append(Atom(str(tok), Pos(filename, tok.line, tok.column)))
        elif ty == "LPAR":
            if len(stack) >= MAX_NESTING:
                raise HatpError(Pos(filename, tok.line, tok.column),
                                f"parentheses nested more than {MAX_NESTING} levels deep: "
                                f"expected a flatter expression")
            stack.append((tok, cur))
            cur = []
        else:  # RPAR
            if not stack:
                raise HatpError(Pos(filename, tok.line, tok.column),
                                "unexpected ')': no '(' is open here")
            lpar, outer = stack.pop()
            outer.append(SList(cur, Pos(filename, lpar.line, lpar.column)))
            cur = outer
    if stack:
        lpar = stack[0][0]
        raise HatpError(Pos(filename, lpar.line, lpar.column),
                        "expected ')' to close this '(' before the end of the file")
    return top


def read_sexps_lalr(text: str, filename: str) -> list[SExp]:
    """read_sexps through lark's LALR parser and a transformer (slower; same result)."""
    try:
        tree = _lark().parse(text)
    except UnexpectedEOF:
        raise HatpError(_unclosed(text, filename),
                        "expected ')' to close this '(' before the end of the file")
    except UnexpectedToken as e:
        if e.token.type == "$END":
            raise HatpError(_unclosed(text, filename),
                            "expected ')' to close this '(' before the end of the file")
        raise HatpError(Pos(filename, e.line, e.column),
                        f"unexpected {str(e.token)!r}: no '(' is open here")
    except UnexpectedInput as e:  # pragma: no cover - the grammar has no other failure
        raise HatpError(Pos(filename, getattr(e, "line", 1), getattr(e, "column", 1)),
                        "syntax error")
    return _Build(filename).transform(tree)


def _unclosed(text: str, filename: str) -> Pos:
    """The position of the first '(' that is never closed (using lark's lexer)."""
    stack: list[Token] = []
    for tok in _lark().lex(text):
        if tok.type == "LPAR":
            stack.append(tok)
        elif tok.type == "RPAR" and stack:
            stack.pop()
    if stack:
        return Pos(filename, stack[0].line, stack[0].column)
    lines = text.split("\n")
    return Pos(filename, len(lines), len(lines[-1]) + 1)


# --------------------------------------------------------------------------- declarations

@dataclass
class _Pred:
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


def _err(node, message: str) -> HatpError:
    return HatpError(node.pos, message)


def _head_text(s: SList) -> str:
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


class _Scope:
    """Variables in scope: lower-cased HDDL name -> (model variable name, type)."""

    def __init__(self, vars: Optional[dict] = None):
        self.vars: dict[str, tuple[str, str]] = dict(vars or {})

    def child(self) -> "_Scope":
        return _Scope(self.vars)


class HddlReader:
    def __init__(self) -> None:
        self.types: dict[str, str] = {}           # low -> name
        self.parent: dict[str, Optional[str]] = {ROOT_TYPE: None}
        self.type_pos: dict[str, Pos] = {}
        self.type_order: list[str] = [ROOT_TYPE]
        self.types[ROOT_TYPE] = ROOT_TYPE
        self.objects: dict[str, Obj] = {}          # low -> Obj
        self.object_order: list[str] = []
        self.preds: dict[str, _Pred] = {}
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

    # ------------------------------------------------------------------ helpers

    def fresh(self, base: str) -> str:
        self.fresh_counter += 1
        return f"?__{base}{self.fresh_counter}"

    def type_name(self, atom: SExp) -> str:
        if isinstance(atom, SList):
            if atom.head() == "either":
                raise _err(atom, "unsupported HDDL feature: `either` types")
            raise _err(atom, "expected a type name")
        t = self.types.get(atom.low)
        if t is None:
            raise _err(atom, f"unknown type {atom.text!r}")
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
            raise _err(atom, f"expected {what}, got a list")
        if atom.text.startswith("?"):
            raise _err(atom, f"expected {what}, got the variable {atom.text!r}")
        if atom.text.startswith(":"):
            raise _err(atom, f"expected {what}, got the keyword {atom.text!r}")
        if atom.text.startswith("__"):
            raise _err(atom, f"names starting with '__' are reserved for synthetic names: {atom.text!r}")
        return atom

    def typed_list(self, lst: SExp, want_vars: bool, what: str) -> list[tuple[Atom, str]]:
        """`a b - T c - U d` -> [(a, T), (b, T), (c, U), (d, object)]."""
        if not isinstance(lst, SList):
            raise _err(lst, f"expected a parenthesised list of {what}")
        out: list[tuple[Atom, str]] = []
        pending: list[Atom] = []
        items = lst.items
        i = 0
        while i < len(items):
            it = items[i]
            if isinstance(it, Atom) and it.text == "-":
                if i + 1 >= len(items):
                    raise _err(it, "expected a type name after '-'")
                if not pending:
                    raise _err(it, f"expected {what} before '- TYPE'")
                t = self.type_name(items[i + 1])
                out.extend((a, t) for a in pending)
                pending = []
                i += 2
                continue
            if not isinstance(it, Atom):
                raise _err(it, f"expected {what}, got a list")
            if want_vars and not it.text.startswith("?"):
                raise _err(it, f"expected a variable (?name), got {it.text!r}")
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
                raise _err(a, f"parameter {a.text} declared twice")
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
                raise _err(k, f"expected a keyword (:parameters, ...) in {owner}")
            if k.low not in allowed:
                if k.low == ":constraints":
                    raise _err(k, f"unsupported HDDL feature: :constraints in {owner}")
                raise _err(k, f"unknown keyword {k.text} in {owner}; expected one of "
                              + ", ".join(sorted(set(allowed))))
            if i + 1 >= len(items):
                raise _err(k, f"expected a value after {k.text}")
            canon = allowed[k.low]
            if canon in out:
                raise _err(k, f"{k.text} given twice in {owner}")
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
                raise _err(sec, "expected a domain section such as (:types ...), (:action ...)")
            k = sec.head()
            if k in UNSUPPORTED_SECTIONS:
                raise _err(sec, f"unsupported HDDL feature: {UNSUPPORTED_SECTIONS[k]} ({sec.items[0].text})")
            if k not in (":requirements", ":types", ":constants", ":predicates", ":functions",
                         ":task", ":method", ":action"):
                raise _err(sec, f"unknown domain section {sec.items[0].text}")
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
        self._methods_raw = methods
        self._actions_raw = actions
        return methods

    def _define(self, sexps: list[SExp], filename: str, kind: str) -> SList:
        what = f"(define ({kind} NAME) ...)"
        if not sexps:
            raise HatpError(Pos(filename, 1, 1), f"expected {what}, the file is empty")
        if len(sexps) > 1:
            raise _err(sexps[1], f"expected the end of the file after {what}")
        d = sexps[0]
        if not isinstance(d, SList) or d.head() != "define":
            raise _err(d, f"expected {what}")
        if len(d) < 2 or not isinstance(d.items[1], SList) or d.items[1].head() != kind \
                or len(d.items[1]) != 2 or not isinstance(d.items[1].items[1], Atom):
            raise _err(d.items[1] if len(d) > 1 else d, f"expected ({kind} NAME) after define")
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
                    raise _err(it, "unsupported HDDL feature: `either` types")
                raise _err(it, "expected a type name, got a list")
        for a, t in self.typed_list(SList(items, sec.pos), False, "type names"):
            name = self.types[a.low]
            if name == ROOT_TYPE:
                if t != ROOT_TYPE:
                    raise _err(a, "the type object is the root and has no supertype")
                continue
            if self.parent.get(name) not in (None, ROOT_TYPE) and self.parent[name] != t:
                raise _err(a, f"type {a.text} given two supertypes")
            if t == name or name in self.ancestry(t):
                raise _err(a, f"type {a.text} is its own supertype (cycle)")
            self.parent[name] = t

    def _declare_type(self, a: Atom) -> None:
        if a.low in RESERVED_TYPES:
            raise _err(a, f"the type name {a.text!r} is reserved by HATP-ASP's model")
        if a.low not in self.types:
            self.types[a.low] = a.text
            self.parent[a.text] = ROOT_TYPE
            self.type_pos[a.text] = a.pos
            self.type_order.append(a.text)

    def _add_object(self, a: Atom, t: str) -> None:
        old = self.objects.get(a.low)
        if old is not None:
            if old.type != t:
                raise _err(a, f"object {a.text} declared again with another type ({old.type}, {t})")
            return
        self.objects[a.low] = Obj(a.text, t, a.pos)
        self.object_order.append(a.low)

    def _predicates(self, sec: SList) -> None:
        for p in sec.items[1:]:
            if not isinstance(p, SList) or not p.items:
                raise _err(p, "expected a predicate declaration (name ?x - type ...)")
            name = self.check_name(p.items[0], "a predicate name")
            if name.low in self.preds or name.low in self.funcs:
                raise _err(name, f"predicate {name.text} declared twice")
            ps = self.typed_list(SList(p.items[1:], p.pos), True, "predicate parameters")
            self.preds[name.low] = _Pred(name.text, [t for _, t in ps], name.pos)

    def _functions(self, sec: SList) -> None:
        items = sec.items[1:]
        i = 0
        while i < len(items):
            f = items[i]
            if isinstance(f, Atom) and f.text == "-":
                if i + 1 >= len(items) or not isinstance(items[i + 1], Atom) \
                        or items[i + 1].low not in ("number", "int", "integer"):
                    raise _err(f, "unsupported HDDL feature: object fluents (functions must be numbers)")
                i += 2
                continue
            if not isinstance(f, SList) or not f.items:
                raise _err(f, "expected a function declaration (name ?x - type ...)")
            name = self.check_name(f.items[0], "a function name")
            if name.low in self.preds or name.low in self.funcs:
                raise _err(name, f"function {name.text} declared twice (or also a predicate)")
            ps = self.typed_list(SList(f.items[1:], f.pos), True, "function parameters")
            if name.low != TOTAL_COST and len(ps) > 1:
                raise _err(name, f"unsupported HDDL feature: numeric function {name.text} with "
                                 f"{len(ps)} arguments (only 0- and 1-ary static functions in costs)")
            self.funcs[name.low] = _Func(name.text, [t for _, t in ps], name.pos)
            i += 1

    def _task_decl(self, sec: SList) -> None:
        if len(sec) < 2:
            raise _err(sec, "expected (:task NAME :parameters (...))")
        name = self.check_name(sec.items[1], "a task name")
        kv = self.keyed(sec.items, 2, {":parameters": ":parameters"}, f"task {name.text}", sec)
        ps = self.params(kv[":parameters"]) if ":parameters" in kv else []
        self._add_task(name, [Param(a.text, t, a.pos) for a, t in ps], False)

    def _add_task(self, name: Atom, params: list[Param], primitive: bool) -> None:
        if name.low in self.tasks:
            old = self.tasks[name.low]
            raise _err(name, f"{'action' if primitive else 'task'} {name.text} already declared "
                             f"(as {'an action' if old.primitive else 'a task'} at {old.pos})")
        self.tasks[name.low] = _Task(name.text, params, name.pos, primitive)
        self.task_order.append(name.low)

    ACTION_KEYS = {":parameters": ":parameters", ":precondition": ":precondition",
                   ":effect": ":effect", ":effects": ":effect"}

    def _action_decl(self, sec: SList) -> None:
        if len(sec) < 2:
            raise _err(sec, "expected (:action NAME :parameters (...) ...)")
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
                raise _err(e, f"unsupported HDDL feature: numeric fluents changed by effects ({e.items[0].text})")

    # ------------------------------------------------------------------ problem

    def read_problem(self, sexps: list[SExp], filename: str) -> dict[str, SExp]:
        define = self._define(sexps, filename, "problem")
        out: dict[str, SExp] = {}
        for sec in define.items[2:]:
            if not isinstance(sec, SList) or not sec.items or not isinstance(sec.items[0], Atom) \
                    or not sec.items[0].text.startswith(":"):
                raise _err(sec, "expected a problem section such as (:objects ...), (:init ...)")
            k = sec.head()
            if k == ":constraints":
                raise _err(sec, "unsupported HDDL feature: state-trajectory constraints (:constraints)")
            if k not in (":domain", ":requirements", ":objects", ":htn", ":init", ":goal", ":metric"):
                raise _err(sec, f"unknown problem section {sec.items[0].text}")
            if k in out:
                raise _err(sec, f"section {sec.items[0].text} given twice")
            out[k] = sec
        if ":domain" in out:
            d = out[":domain"]
            if len(d) != 2 or not isinstance(d.items[1], Atom):
                raise _err(d, "expected (:domain NAME)")
            if self.domain_name is not None and d.items[1].low != self.domain_name.lower():
                raise _err(d.items[1], f"the problem is for domain {d.items[1].text!r}, "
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
                raise _err(m, "unsupported HDDL feature: a :metric other than (minimize (total-cost))")
        return out

    # ------------------------------------------------------------------ terms

    def term(self, a: SExp, scope: _Scope) -> tuple[Term, str]:
        """A term and its static type."""
        if isinstance(a, SList):
            if a.head() in self.funcs:
                raise _err(a, "unsupported HDDL feature: numeric fluents in conditions or arguments")
            raise _err(a, "expected a variable or an object name, got a list")
        if a.text.startswith("?"):
            v = scope.vars.get(a.low)
            if v is None:
                raise _err(a, f"unknown variable {a.text}")
            return Var(v[0], a.pos), v[1]
        o = self.objects.get(a.low)
        if o is None:
            raise _err(a, f"unknown object {a.text!r} (not a constant or a problem object)")
        return ObjRef(o.name, a.pos), o.type

    # ------------------------------------------------------------------ conditions

    def cond(self, f: SExp, scope: _Scope) -> Cond:
        if isinstance(f, Atom):
            raise _err(f, f"expected a condition (a list), got {f.text!r}")
        if not f.items:
            return TRUE
        h = f.head()
        if h is None:
            raise _err(f, "expected a condition: (and ...), (not ...), (PREDICATE args) ...")
        if h == "and":
            return And(tuple(self.cond(x, scope) for x in f.items[1:]), f.pos)
        if h == "or":
            return Or(tuple(_as_and(self.cond(x, scope)) for x in f.items[1:]), f.pos)
        if h == "not":
            if len(f) != 2:
                raise _err(f, "expected (not CONDITION)")
            inner = f.items[1]
            if isinstance(inner, SList) and inner.head() == "=":
                c = self.cond(inner, scope)
                return Compare("!=", c.left, c.right, f.pos)
            if isinstance(inner, SList) and inner.head() in self.preds:
                return self.atom_cond(inner, scope, negated=True)
            return Not(_as_and(self.cond(inner, scope)), f.pos)
        if h == "imply":
            if len(f) != 3:
                raise _err(f, "expected (imply CONDITION CONDITION)")
            a = self.cond(f.items[1], scope)
            b = self.cond(f.items[2], scope)
            return Or((And((Not(_as_and(a), f.pos),)), _as_and(b)), f.pos)
        if h in ("forall", "exists"):
            if len(f) != 3:
                raise _err(f, f"expected ({h} (?x - type ...) CONDITION)")
            inner = scope.child()
            vs = self.quant_vars(f.items[1], inner)
            body = self.cond(f.items[2], inner)
            kind = "forall" if h == "forall" else "exist"
            out: Cond = body
            for name, t, pos in reversed(vs):
                out = Quant(kind, t, name, TRUE, _as_and(out), pos)
            return out
        if h == "=":
            if len(f) != 3:
                raise _err(f, "expected (= TERM TERM)")
            l, _ = self.term(f.items[1], scope)
            r, _ = self.term(f.items[2], scope)
            return Compare("==", l, r, f.pos)
        if h in ("<", "<=", ">", ">="):
            raise _err(f, "unsupported HDDL feature: numeric fluents in conditions")
        if h in self.preds:
            return self.atom_cond(f, scope, negated=False)
        if h in self.funcs:
            raise _err(f, "unsupported HDDL feature: numeric fluents in conditions")
        if h in ("when",):
            raise _err(f, "`when` is an effect, not a condition")
        raise _err(f.items[0], f"unknown predicate {_head_text(f)!r}")

    def quant_vars(self, lst: SExp, scope: _Scope) -> list[tuple[str, str, Pos]]:
        out = []
        for a, t in self.params(lst):
            name = a.text if a.low not in scope.vars and not _name_taken(a.text, scope) else self.fresh(a.text[1:])
            scope.vars[a.low] = (name, t)
            out.append((name, t, a.pos))
        return out

    def atom_args(self, f: SList, scope: _Scope) -> tuple[_Pred, list[tuple[Term, str]]]:
        p = self.preds[f.head()]
        args = [self.term(a, scope) for a in f.items[1:]]
        if len(args) != p.arity:
            raise _err(f, f"predicate {p.name} takes {p.arity} argument{'s' if p.arity != 1 else ''}, "
                          f"given {len(args)}")
        if p.arity >= 1:
            p.seen0.add(args[0][1])
        if p.arity >= 2:
            p.seen1.add(args[1][1])
        return p, args

    def atom_cond(self, f: SList, scope: _Scope, negated: bool) -> Cond:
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

    def effect(self, e: SExp, scope: _Scope, top: bool, cost: list) -> tuple[list[Effect], list[Effect]]:
        """(deletes, adds): deletes are applied first, so that an add wins (PDDL semantics)."""
        if isinstance(e, Atom):
            raise _err(e, f"expected an effect (a list), got {e.text!r}")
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
                raise _err(e, "expected (not (PREDICATE args)) in an effect")
            return [self.atom_effect(e.items[1], scope, False)], []
        if h in self.preds:
            return [], [self.atom_effect(e, scope, True)]
        if h == "forall":
            if len(e) != 3:
                raise _err(e, "expected (forall (?x - type ...) EFFECT)")
            inner = scope.child()
            vs = self.quant_vars(e.items[1], inner)
            d, a = self.effect(e.items[2], inner, False, cost)
            for name, t, pos in reversed(vs):
                d = [ForallEff(t, name, TRUE, tuple(d), pos)] if d else []
                a = [ForallEff(t, name, TRUE, tuple(a), pos)] if a else []
            return d, a
        if h == "when":
            if len(e) != 3:
                raise _err(e, "expected (when CONDITION EFFECT)")
            c = _as_and(self.cond(e.items[1], scope))
            d, a = self.effect(e.items[2], scope, False, cost)
            return ([IfEff(c, tuple(d), (), e.pos)] if d else []), ([IfEff(c, tuple(a), (), e.pos)] if a else [])
        if h == "increase":
            if len(e) == 3 and isinstance(e.items[1], SList) and e.items[1].head() == TOTAL_COST:
                if not top:
                    raise _err(e, "unsupported HDDL feature: action costs inside forall/when")
                cost.append(self.cost_term(e.items[2], scope))
                return [], []
            raise _err(e, "unsupported HDDL feature: numeric fluents (only (increase (total-cost) ...))")
        if h in ("decrease", "assign", "scale-up", "scale-down"):
            raise _err(e, f"unsupported HDDL feature: numeric effects ({e.items[0].text})")
        if h == "=":
            raise _err(e, "expected an effect, got an equality")
        raise _err(e.items[0], f"unknown predicate {_head_text(e)!r}")

    def cost_term(self, x: SExp, scope: _Scope) -> Term:
        if isinstance(x, Atom):
            n = _number(x.text)
            if n is None:
                raise _err(x, f"expected a number or (FUNCTION args) as a cost, got {x.text!r}")
            return Lit(n, x.pos)
        h = x.head()
        if h in self.funcs and h != TOTAL_COST:
            fn = self.funcs[h]
            args = [self.term(a, scope) for a in x.items[1:]]
            if len(args) != len(fn.types):
                raise _err(x, f"function {fn.name} takes {len(fn.types)} arguments, given {len(args)}")
            if not args:
                return AttrRef(ObjRef(WORLD), fn.name, pos=x.pos)
            return AttrRef(args[0][0], fn.name, pos=x.pos)
        raise _err(x, "unsupported HDDL feature: cost expressions other than a number or a static function")

    def atom_effect(self, f: SList, scope: _Scope, add: bool) -> Effect:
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
        scope = _Scope({p.name.lower(): (p.name, p.type) for p in task.params})
        pre = _as_and(self.cond(kv[":precondition"], scope)) if ":precondition" in kv else TRUE
        cost: list[Term] = []
        if ":effect" in kv:
            d, a = self.effect(kv[":effect"], scope, True, cost)
        else:
            d, a = [], []
        if len(cost) > 1:
            raise _err(sec, f"action {name.text} increases total-cost twice")
        c = cost[0] if cost else Lit(0 if self.uses_cost else 1)
        return Action(task.name, tuple(task.params), _flatten(pre), tuple(d + a), c, Lit(1), False, task.pos)

    # ------------------------------------------------------------------ task networks

    TN_KEYS = {":ordered-subtasks": ":ordered", ":ordered-tasks": ":ordered",
               ":subtasks": ":subtasks", ":tasks": ":subtasks", ":ordering": ":ordering"}

    def task_network(self, kv: dict, scope: _Scope, owner: str, node) -> tuple[list[Subtask], list[tuple[SExp, str, str]]]:
        """Subtasks (ids 1..k, with `after`) and, for each argument, (node, static type, callee type)."""
        if ":ordered" in kv and ":subtasks" in kv:
            raise _err(kv[":subtasks@key"], f"both ordered and unordered subtasks in {owner}")
        ordered = ":ordered" in kv
        tn = kv.get(":ordered", kv.get(":subtasks"))
        if ordered and ":ordering" in kv:
            raise _err(kv[":ordering@key"], f":ordering with :ordered-subtasks in {owner}")
        entries: list[tuple[Optional[Atom], SList]] = []
        if tn is not None:
            if not isinstance(tn, SList):
                raise _err(tn, "expected a list of subtasks (and (TASK args) ...)")
            if tn.head() == "and":
                items = tn.items[1:]
            elif not tn.items:
                items = []
            else:
                items = [tn]
            for it in items:
                if not isinstance(it, SList) or not it.items:
                    raise _err(it, "expected a subtask (TASK args) or (LABEL (TASK args))")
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
                    raise _err(label, f"subtask label {label.text} used twice")
                labels[label.low] = i
            if not isinstance(call.items[0], Atom):
                raise _err(call, "expected a task name")
            t = self.tasks.get(call.items[0].low)
            if t is None:
                raise _err(call.items[0], f"unknown task {call.items[0].text!r}")
            args = []
            for j, a in enumerate(call.items[1:]):
                term, ty = self.term(a, scope)
                args.append(term)
                if j < len(t.params):
                    checks.append((a, term, ty, t.params[j].type))
            if len(args) != len(t.params):
                raise _err(call, f"task {t.name} takes {len(t.params)} argument"
                                 f"{'s' if len(t.params) != 1 else ''}, given {len(args)}")
            subtasks.append(Subtask(i, t.name, tuple(args), (), call.pos))
            afters.append([i - 1] if ordered and i > 1 else [])
        if ":ordering" in kv:
            o = kv[":ordering"]
            if not isinstance(o, SList):
                raise _err(o, "expected (and (< LABEL LABEL) ...)")
            cons = o.items[1:] if o.head() == "and" else ([o] if o.items else [])
            for c in cons:
                if not isinstance(c, SList) or len(c) != 3 or c.head() not in ("<", ">") \
                        or not all(isinstance(x, Atom) for x in c.items[1:]):
                    raise _err(c, "expected an ordering constraint (< LABEL LABEL)")
                ids = []
                for x in c.items[1:]:
                    if x.low not in labels:
                        raise _err(x, f"unknown subtask label {x.text}")
                    ids.append(labels[x.low])
                before, after = (ids[0], ids[1]) if c.head() == "<" else (ids[1], ids[0])
                if before not in afters[after - 1]:
                    afters[after - 1].append(before)
            _check_acyclic(afters, o)
        subtasks = [Subtask(s.id, s.task, s.args, tuple(afters[k]), s.pos) for k, s in enumerate(subtasks)]
        return subtasks, checks

    # ------------------------------------------------------------------ methods

    METHOD_KEYS = {":parameters": ":parameters", ":task": ":task", ":precondition": ":precondition",
                   ":constraints": ":constraints", **TN_KEYS}

    def method(self, sec: SList, extra: tuple = ()) -> tuple[str, Decomposition, MethodInfo]:
        """The method's decomposition, and what persistence.py needs of it. `extra`: the
        persistent preconditions of its subtasks (a second pass), checked like its own."""
        if len(sec) < 2:
            raise _err(sec, "expected (:method NAME :parameters (...) :task (...) ...)")
        mname = self.check_name(sec.items[1], "a method name")
        owner = f"method {mname.text}"
        kv = self.keyed(sec.items, 2, self.METHOD_KEYS, owner, sec)
        if ":task" not in kv:
            raise _err(sec, f"expected :task in {owner}")
        tcall = kv[":task"]
        if not isinstance(tcall, SList) or not tcall.items or not isinstance(tcall.items[0], Atom):
            raise _err(tcall, "expected (TASK args) after :task")
        task = self.tasks.get(tcall.items[0].low)
        if task is None:
            raise _err(tcall.items[0], f"unknown task {tcall.items[0].text!r}")
        if task.primitive:
            raise _err(tcall.items[0], f"{task.name} is an action; a method decomposes a compound task")
        targs = tcall.items[1:]
        if len(targs) != len(task.params):
            raise _err(tcall, f"task {task.name} takes {len(task.params)} arguments, given {len(targs)}")
        mparams = self.params(kv[":parameters"]) if ":parameters" in kv else []
        declared = {a.low: (a, t) for a, t in mparams}
        pnames = [p.name for p in task.params]
        taken = {n.lower() for n in pnames}
        scope = _Scope()
        pre_items: list[Cond] = []          # over the task's parameters only
        # the task's arguments: variables become the task's parameters, the rest equalities
        for i, a in enumerate(targs):
            pv = Var(pnames[i], a.pos if isinstance(a, Atom) else tcall.pos)
            ptype = task.params[i].type
            if isinstance(a, Atom) and a.text.startswith("?"):
                if a.low not in declared:
                    raise _err(a, f"unknown variable {a.text} (not in the parameters of {owner})")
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
            for part in _conjuncts(kv[":precondition"]):
                c = self.cond(part, scope)
                fv = _mentions(part, scope) & free_names
                conj.append((c, fv))
        # variable constraints: (= ?a ?b), (not (= ?a ?b)), (sortof ?v - type)
        sorts: list[tuple[Atom, Term, str, str]] = []
        if ":constraints" in kv:
            for part in _conjuncts(kv[":constraints"]):
                if isinstance(part, SList) and part.head() == "sortof":
                    if len(part) != 4 or not isinstance(part.items[1], Atom) \
                            or not isinstance(part.items[2], Atom) or part.items[2].text != "-":
                        raise _err(part, "expected (sortof ?VAR - TYPE)")
                    term, ty = self.term(part.items[1], scope)
                    sorts.append((part.items[1], term, ty, self.type_name(part.items[3])))
                    continue
                eq = part.items[1] if isinstance(part, SList) and part.head() == "not" and len(part) == 2 else part
                if not (isinstance(eq, SList) and eq.head() == "="):
                    raise _err(part, "unsupported HDDL feature: method :constraints other than "
                                     "(= ...), (not (= ...)) and (sortof ?v - type)")
                c = self.cond(part, scope)
                conj.append((c, _mentions(part, scope) & free_names))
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
                    conj.append((c, _cond_vars(c) & free_names))
        order = _binding_order([n for n, _, _ in free], conj)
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
                                 _flatten(And(tuple(filters[n]))),
                                 pos=next(a.pos for m, _, a in free if m == n)) for n in order)
        dec = Decomposition(_flatten(And(tuple(pre_items))), bindings, tuple(subtasks), mname.text, sec.pos)
        types = {pnames[i]: task.params[i].type for i in range(len(pnames))}
        types.update(btype)
        info = MethodInfo(task.name, tuple(subtasks), at_start, types, frozenset(free_names), impossible)
        return task.name, dec, info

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
                if s.id == first or _attrs_read(c) <= static:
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

    # ------------------------------------------------------------------ the whole

    def build(self, problem: dict[str, SExp], problem_file: str) -> Domain:
        actions = [self.action(sec) for sec in self._actions_raw]
        self.compiled_actions = {a.name: a for a in actions}
        alts: dict[str, list[Decomposition]] = {}
        drafts = [self.method(sec) for sec in self._methods_raw]
        extra: list[list[Cond]] = [[] for _ in drafts]
        if self.lift:
            extra = persistent_preconditions(
                [info for _, _, info in drafts], self.compiled_actions,
                lambda name: [p.name for p in self.tasks[name.lower()].params], self.is_sub,
                lambda name: (o.type if (o := self.object(name)) is not None else None),
                self.subst, _cond_vars)
        for sec, (tname, dec, _), more in zip(self._methods_raw, drafts, extra):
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
                raise _err(kv[":parameters"], "unsupported HDDL feature: parameters of the initial task network")
            scope = _Scope()
            tasks, checks = self.task_network(kv, scope, "the problem's :htn", htn)
            for node, term, ty, want in checks:
                if not self.is_sub(ty, want):
                    raise _err(node, f"object {term.name} is of type {ty}, the task wants {want}")
            ppos = htn.pos
        goal = None
        if ":goal" in problem:
            g = problem[":goal"]
            if len(g) != 2:
                raise _err(g, "expected (:goal CONDITION)")
            goal = _flatten(_as_and(self.cond(g.items[1], _Scope())))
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
                    raise _err(f, "expected a ground atom (PREDICATE objects) in :init")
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
                        raise _err(f, "expected (= (FUNCTION args) NUMBER) for a function value")
                    raise _err(f.items[0], f"unknown predicate {_head_text(f)!r}")
                p, args = self.atom_args(f, _Scope())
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
                    raise _err(p, f"predicate {p.name} has {size} possible tuples (more than "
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
            raise _err(f, "expected (= (FUNCTION objects) NUMBER)")
        fx = f.items[1]
        h = fx.head()
        if h not in self.funcs:
            raise _err(fx, f"unknown function {_head_text(fx)!r}")
        fn = self.funcs[h]
        n = _number(f.items[2].text)
        if n is None:
            raise _err(f.items[2], f"expected a number, got {f.items[2].text!r}")
        args = [self.term(a, _Scope()) for a in fx.items[1:]]
        if len(args) != len(fn.types):
            raise _err(fx, f"function {fn.name} takes {len(fn.types)} arguments, given {len(args)}")
        if h == TOTAL_COST:
            return None                 # (= (total-cost) 0): the plan's cost starts at 0
        entity = args[0][0].name if args else WORLD
        return InitialValue(entity, fn.name, None, "=", n, f.pos)


# --------------------------------------------------------------------------- small helpers

def _as_and(c: Cond) -> And:
    return c if isinstance(c, And) else And((c,))


def _flatten(a: And) -> And:
    items: list[Cond] = []
    for c in a.items:
        if isinstance(c, And):
            items.extend(_flatten(c).items)
        else:
            items.append(c)
    return And(tuple(items), a.pos)


def _number(text: str) -> Optional[Union[int, Fraction]]:
    try:
        if "." in text or "e" in text.lower():
            f = Fraction(text)
            return int(f) if f.denominator == 1 else f
        return int(text)
    except (ValueError, ZeroDivisionError):
        return None


def _conjuncts(f: SExp) -> list[SExp]:
    if isinstance(f, SList) and f.head() == "and":
        out = []
        for x in f.items[1:]:
            out.extend(_conjuncts(x))
        return out
    if isinstance(f, SList) and not f.items:
        return []
    return [f]


def _mentions(f: SExp, scope: _Scope) -> set[str]:
    """The model names of the scope's variables a formula mentions (quantified ones excluded)."""
    out: set[str] = set()

    def walk(x: SExp, bound: frozenset) -> None:
        if isinstance(x, Atom):
            if x.low.startswith("?") and x.low not in bound and x.low in scope.vars:
                out.add(scope.vars[x.low][0])
            return
        if x.head() in ("forall", "exists") and len(x) == 3 and isinstance(x.items[1], SList):
            names = {a.low for a in x.items[1].items if isinstance(a, Atom) and a.low.startswith("?")}
            walk(x.items[2], bound | names)
            return
        for y in x.items:
            walk(y, bound)

    walk(f, frozenset())
    return out


def _attrs_read(x) -> set[str]:
    """The attribute names a condition (or term) reads."""
    out: set[str] = set()

    def walk(y) -> None:
        if isinstance(y, AttrRef):
            if isinstance(y.attr, str):
                out.add(y.attr)
            walk(y.base)
        elif isinstance(y, Compare):
            walk(y.left)
            walk(y.right)
        elif isinstance(y, Member):
            walk(y.elem)
            walk(y.set_ref)
        elif isinstance(y, (And, Or)):
            for c in y.items:
                walk(c)
        elif isinstance(y, Not):
            walk(y.item)
        elif isinstance(y, Quant):
            walk(y.filter)
            walk(y.body)

    walk(x)
    return out


def _cond_vars(x) -> set[str]:
    """The free variable names of a condition (or term)."""
    out: set[str] = set()

    def walk(y, bound: frozenset) -> None:
        if isinstance(y, Var):
            if y.name not in bound:
                out.add(y.name)
        elif isinstance(y, AttrRef):
            walk(y.base, bound)
        elif isinstance(y, Compare):
            walk(y.left, bound)
            walk(y.right, bound)
        elif isinstance(y, Member):
            walk(y.elem, bound)
            walk(y.set_ref, bound)
        elif isinstance(y, (And, Or)):
            for c in y.items:
                walk(c, bound)
        elif isinstance(y, Not):
            walk(y.item, bound)
        elif isinstance(y, Quant):
            walk(y.filter, bound | {y.var})
            walk(y.body, bound | {y.var})

    walk(x, frozenset())
    return out


def _name_taken(name: str, scope: _Scope) -> bool:
    return any(v[0] == name for v in scope.vars.values())


def _binding_order(free: list[str], conj: list[tuple[Cond, set[str]]]) -> list[str]:
    """Bind first the variable that lets the most precondition parts be checked (greedy)."""
    order: list[str] = []
    remaining = list(free)
    first_seen = {}
    for k, (_, fv) in enumerate(conj):
        for v in fv:
            first_seen.setdefault(v, k)
    while remaining:
        done = set(order)

        def key(v: str):
            completes = sum(1 for _, fv in conj if v in fv and fv <= done | {v})
            return (-completes, first_seen.get(v, len(conj)), free.index(v))

        best = min(remaining, key=key)
        order.append(best)
        remaining.remove(best)
    return order


def _check_acyclic(afters: list[list[int]], node) -> None:
    state = [0] * len(afters)

    def visit(i: int) -> None:
        if state[i] == 1:
            raise _err(node, "the ordering constraints form a cycle")
        if state[i] == 2:
            return
        state[i] = 1
        for j in afters[i]:
            visit(j - 1)
        state[i] = 2

    for i in range(len(afters)):
        visit(i)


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
