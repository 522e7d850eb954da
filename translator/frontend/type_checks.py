"""The typing of a scenario model's conditions, effects and terms against its declarations.

`TypeChecker(domain)` knows the declared types, objects and attributes; its checks raise a
HatpError at the model node concerned for the first thing that is wrong: an undeclared type,
object, variable or attribute, values of different categories compared or assigned (a string,
a bool, a number, an entity: values of different categories never compare equal), an object
not of the type needed or a variable of a type that is neither a subtype nor a supertype of
it, an effect on a static attribute or of the wrong kind for a set, a belief form without
myself, a cost, duration or order expression that reads a belief or a dynamic attribute (S24)
or holds a number outside the supported range.
checks.py's domain walk (`check_domain`) is built on it.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Optional

from ..errors import HatpError
from ..model import (AGENT, ATTRIBUTE, ENTITY, KNOWN, PRIMITIVE_TYPES, And, Assign, AttrRef,
                    Attribute, BeliefLit, BinOp, Call, Compare, Domain, ForallEff, IfEff, Lit,
                    Member, Myself, Not, ObjRef, Or, Pos, Quant, SetAdd, SetRemove, Size, StrVal,
                    Term, Var)

# Value categories for type checks: values of different categories never compare equal.
_NUMERIC = ("int", "number")


def pos(node: object, fallback: Pos) -> Pos:
    pos = getattr(node, "pos", None)
    return pos if isinstance(pos, Pos) and pos.line > 0 else fallback


def category(type_name: Optional[str]) -> Optional[str]:
    """'string', 'bool', 'number', 'entity', or None (anything: NULL, unknown, not known)."""
    if type_name is None or type_name in ("NULL", "belief", ATTRIBUTE):
        return None
    if type_name in _NUMERIC:
        return "number"
    if type_name in ("string", "bool"):
        return type_name
    return "entity"


def _describe(type_name: Optional[str]) -> str:
    cat = category(type_name)
    if cat == "entity":
        return f"an entity ({type_name})"
    return {"string": "a string", "bool": "a bool", "number": "a number"}.get(cat, "a value")


def _lit_type(value: object) -> Optional[str]:
    if value is None:
        return "NULL"
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "int"
    if isinstance(value, Fraction):
        return "number"
    if isinstance(value, StrVal):
        return "string"
    return None


@dataclass
class Env:
    """Variables in scope -> type (None: unknown type, e.g. a pattern variable)."""
    names: dict

    def bind(self, name: str, type_name: Optional[str]) -> "Env":
        return Env({**self.names, name: type_name})


class TypeChecker:
    """The declarations of one domain, and the checks of what is written against them."""

    def __init__(self, domain: Domain):
        self.d = domain
        self.entity_types = {t.name for t in domain.types} | {AGENT}
        self.objects = {o.name: o for o in domain.objects}

    def fail(self, node: object, message: str) -> HatpError:
        return HatpError(pos(node, self.d.pos), message)

    # ------------------------------------------------------------------ types and values

    def check_type(self, name: str, node: object, entity_only: bool = False, value: bool = False,
                   concrete: bool = False, attribute_ok: bool = False, what: str = "") -> None:
        """`name` must be a declared entity type (Agent included), or Entity unless `concrete`,
        or a primitive type for values and parameters, or Attribute where allowed."""
        ok = name in self.entity_types or (name == ENTITY and not concrete)
        ok = ok or (not entity_only and name in PRIMITIVE_TYPES)
        ok = ok or (attribute_ok and name == ATTRIBUTE)
        if ok:
            return
        where = f" ({what})" if what else ""
        if name == ATTRIBUTE:
            raise self.fail(node, f"type Attribute{where} is only for the 4th parameter of a "
                                  f"commAction")
        if name == ENTITY:
            raise self.fail(node, f"Entity{where} is every type at once: expected a declared "
                                  f"entity type or Agent")
        if name in PRIMITIVE_TYPES:
            raise self.fail(node, f"{name}{where} is a value type: expected an entity type")
        raise self.fail(node, f"undeclared type {name}{where}: expected a type declared "
                              f"with 'define entityType {name};'")

    def check_value_type(self, value: object, attr: Attribute, node: object) -> None:
        """A runtime value (initial or world) against an attribute's value type."""
        vt = attr.value_type
        if value is None:
            return
        if isinstance(value, str):
            obj = self.objects.get(value)
            if obj is None:
                raise self.fail(node, f"undeclared object {value}")
            if category(vt) != "entity" or not self.d.is_subtype(obj.type, vt):
                raise self.fail(node, f"type mismatch: {attr.name} holds {_describe(vt)}, "
                                      f"{value} is of type {obj.type}")
            return
        if isinstance(value, bool):
            actual = "bool"
        elif isinstance(value, int):
            actual = "int"
        elif isinstance(value, Fraction):
            actual = "number"
        elif isinstance(value, StrVal):
            actual = "string"
        else:
            return
        if category(vt) != category(actual) or (vt == "int" and actual == "number"):
            raise self.fail(node, f"type mismatch: {attr.name} holds {_describe(vt)}, got "
                                  f"{_describe(actual)}")

    def need_myself(self, node: object, form: str) -> None:
        if self.d.myself is None:
            raise self.fail(node, f"{form} needs belief management: expected an agent declared "
                                  f"'X = myself;' in the factdatabase")

    def check_assignable(self, term: Term, actual: Optional[str], expected: str, node: object,
                         what: str) -> None:
        """`term` (of type `actual`) where a value of type `expected` is needed."""
        if expected == ATTRIBUTE or actual is None:
            return
        if isinstance(term, BeliefLit) or actual == "NULL":
            return
        cat_e, cat_a = category(expected), category(actual)
        if cat_e is None or cat_a is None:
            return
        where = pos(term, pos(node, self.d.pos))
        if cat_e != cat_a:
            raise HatpError(where, f"type mismatch: {what} is {_describe(expected)}, got "
                                   f"{_describe(actual)}")
        if cat_e != "entity":
            return
        if isinstance(term, ObjRef) or isinstance(term, Myself):
            if not self.d.is_subtype(actual, expected):
                name = term.name if isinstance(term, ObjRef) else "myself"
                raise HatpError(where, f"type mismatch: {what} is {_describe(expected)}, "
                                       f"{name} is of type {actual}")
        elif not (self.d.is_subtype(actual, expected) or self.d.is_subtype(expected, actual)):
            raise HatpError(where, f"type mismatch: {what} is {_describe(expected)}, got "
                                   f"{_describe(actual)}")

    # ------------------------------------------------------------------ conditions

    def check_cond(self, cond, env: Env) -> None:
        if isinstance(cond, And):
            for c in cond.items:
                self.check_cond(c, env)
        elif isinstance(cond, Or):
            for c in cond.items:
                self.check_cond(c, env)
        elif isinstance(cond, Not):
            self.check_cond(cond.item, env)
        elif isinstance(cond, Quant):
            self.check_type(cond.type, cond, entity_only=True, what=f"{cond.kind.upper()} variable")
            inner = env.bind(cond.var, cond.type)
            self.check_cond(cond.filter, inner)
            self.check_cond(cond.body, inner)
        elif isinstance(cond, Compare):
            self.check_compare(cond, env)
        elif isinstance(cond, Member):
            attr = self.ref_attr(cond.set_ref, env)
            elem = self.term_type(cond.elem, env)
            if attr is not None:
                if not attr.is_set:
                    raise self.fail(cond.set_ref, f"{attr.name} is not a set: expected a set "
                                                  f"attribute after 'in'")
                self.check_assignable(cond.elem, elem, attr.value_type, cond,
                                      f"an element of {attr.name}")
        else:
            raise self.fail(cond, f"expected a condition, got {type(cond).__name__}")

    def check_compare(self, cond: Compare, env: Env) -> None:
        left = self.term_type(cond.left, env)
        right = self.term_type(cond.right, env)
        cl, cr = category(left), category(right)
        if cl is not None and cr is not None and cl != cr:
            raise self.fail(cond, f"type mismatch: cannot compare {_describe(left)} with "
                                  f"{_describe(right)}")

    # ------------------------------------------------------------------ terms

    def term_type(self, t: Term, env: Env) -> Optional[str]:
        """Check a term; return its type (a type name, 'NULL', 'belief', or None: unknown)."""
        if isinstance(t, Lit):
            return _lit_type(t.value)
        if isinstance(t, BeliefLit):
            return "belief"
        if isinstance(t, ObjRef):
            obj = self.objects.get(t.name)
            if obj is None:
                raise self.fail(t, f"undeclared object {t.name}")
            return obj.type
        if isinstance(t, Myself):
            self.need_myself(t, "myself")
            return AGENT
        if isinstance(t, Var):
            if t.name not in env.names:
                raise self.fail(t, f"unknown variable {t.name}")
            return env.names[t.name]
        if isinstance(t, AttrRef):
            attr = self.ref_attr(t, env)
            return None if attr is None else attr.value_type
        if isinstance(t, Size):
            attr = self.ref_attr(t.ref, env)
            if attr is not None and not attr.is_set:
                raise self.fail(t, f"{attr.name} is not a set: expected a set attribute in size(...)")
            return "int"
        if isinstance(t, BinOp):
            self.term_type(t.left, env)
            self.term_type(t.right, env)
            return "number"
        if isinstance(t, Call):
            for a in t.args:
                self.term_type(a, env)
            return "number"
        raise self.fail(t, f"expected a term, got {type(t).__name__}")

    def ref_attr(self, ref: AttrRef, env: Env) -> Optional[Attribute]:
        """The attribute an AttrRef reads (None when the type is not known statically)."""
        if not isinstance(ref, AttrRef):
            raise self.fail(ref, "expected an attribute (E.a or E(A).a)")
        base_type = self.term_type(ref.base, env)
        if isinstance(ref.base, AttrRef):
            inner = self.ref_attr(ref.base, env)
            if inner is not None and inner.is_set:
                raise self.fail(ref, f"{inner.name} is a set: a chain cannot go through it")
        if ref.agent is not None:
            self.need_myself(ref, "a belief E(A).a")
            agent_type = self.term_type(ref.agent, env)
            if agent_type is not None and agent_type not in (AGENT, ENTITY):
                raise self.fail(ref.agent, f"expected an agent in E(A).a, got {_describe(agent_type)}")
        if isinstance(ref.attr, Var):
            if ref.attr.name not in env.names:
                raise self.fail(ref.attr, f"unknown variable {ref.attr.name}")
            if env.names[ref.attr.name] != ATTRIBUTE:
                raise self.fail(ref.attr, f"{ref.attr.name} is not an Attribute parameter")
            return None
        return self.lookup_attr(base_type, ref.attr, ref)

    def lookup_attr(self, base_type: Optional[str], name: str, node: object) -> Optional[Attribute]:
        if base_type is None or base_type in ("NULL", "belief"):
            return None
        if base_type == ENTITY:
            found = [a for a in self.d.attributes if a.name == name]
            if not found:
                raise self.fail(node, f"undeclared attribute {name}: no entity type has it")
            same = all((a.static, a.is_set, a.value_type) == (found[0].static, found[0].is_set,
                                                             found[0].value_type) for a in found)
            return found[0] if same else None
        if category(base_type) != "entity":
            raise self.fail(node, f"{_describe(base_type)} has no attributes: expected an "
                                  f"entity before .{name}")
        attr = self.d.attribute(base_type, name)
        if attr is None:
            raise self.fail(node, f"undeclared attribute {name} of {base_type}")
        return attr

    # ------------------------------------------------------------------ effects

    def check_effect(self, eff, env: Env) -> None:
        if isinstance(eff, IfEff):
            self.check_cond(eff.cond, env)
            for e in eff.then + eff.otherwise:
                self.check_effect(e, env)
            return
        if isinstance(eff, ForallEff):
            self.check_type(eff.type, eff, entity_only=True, what="FORALL variable")
            inner = env.bind(eff.var, eff.type)
            self.check_cond(eff.filter, inner)
            for e in eff.body:
                self.check_effect(e, inner)
            return
        if not isinstance(eff, (Assign, SetAdd, SetRemove)):
            raise self.fail(eff, f"expected an effect, got {type(eff).__name__}")
        attr = self.ref_attr(eff.target, env)
        value_type = self.term_type(eff.value, env)
        plain = eff.target.agent is None or isinstance(eff.target.agent, Myself)
        if isinstance(eff.value, BeliefLit) and eff.value.value is KNOWN and plain:
            raise self.fail(eff.value, "'known' is only for agents other than myself: "
                                       "expected E(X).a = known with X another agent")
        if attr is None:
            return
        name = attr.name
        if attr.static:
            raise self.fail(eff, f"{name} is static: an effect cannot change it "
                                 f"(declare it 'dynamic')")
        if isinstance(eff, Assign):
            copy = isinstance(eff.value, (AttrRef, BeliefLit))
            if attr.is_set and not copy:
                raise self.fail(eff, f"{name} is a set: expected '<<=' or '=>>'")
            if not attr.is_set:
                self.check_assignable(eff.value, value_type, attr.value_type, eff,
                                      f"attribute {name}")
            return
        if not attr.is_set:
            op = "<<=" if isinstance(eff, SetAdd) else "=>>"
            raise self.fail(eff, f"{name} is not a set: expected '=' instead of '{op}'")
        self.check_assignable(eff.value, value_type, attr.value_type, eff, f"an element of {name}")

    # ------------------------------------------------------------------ costs (S24)

    def check_cost_term(self, t: Term, env: Env, what: str) -> None:
        """Literals, parameters, static attributes, arithmetic and calls; no dynamic reads.
        A number literal must lie in the range every planner supports (costs.MAX_NUMBER), so
        that `check` refuses it too, not only a planner that evaluates the expression."""
        if isinstance(t, (Lit, ObjRef, Myself)):
            self.term_type(t, env)
            if isinstance(t, Lit):
                from ..costs import MAX_NUMBER, number_phrase
                v = t.value
                if isinstance(v, (int, Fraction)) and not isinstance(v, bool) and abs(v) > MAX_NUMBER:
                    raise self.fail(t, f"{what}: {number_phrase(v)} is outside the "
                                       f"supported range -{MAX_NUMBER} to {MAX_NUMBER}")
        elif isinstance(t, Var):
            self.term_type(t, env)
        elif isinstance(t, AttrRef):
            if t.agent is not None:
                raise self.fail(t, f"{what} cannot read a belief E(A).a: expected static "
                                   f"attributes only")
            attr = self.ref_attr(t, env)
            if isinstance(t.base, AttrRef):
                self.check_cost_term(t.base, env, what)
            if attr is not None and not attr.static:
                raise self.fail(t, f"{what} reads the dynamic attribute {attr.name}: cost, "
                                   f"duration and order expressions may read only static "
                                   f"attributes (S24)")
        elif isinstance(t, BinOp):
            self.check_cost_term(t.left, env, what)
            self.check_cost_term(t.right, env, what)
        elif isinstance(t, Call):
            for a in t.args:
                self.check_cost_term(a, env, what)
        else:
            raise self.fail(t, f"{what}: expected a number, an attribute or a function call")
