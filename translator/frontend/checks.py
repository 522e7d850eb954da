"""Static checks of a scenario model, after parsing (HATP or HDDL) and before planning.

`check_domain(domain)` raises HatpError for the first thing that is wrong (undeclared names,
arity and type mismatches, effects on static attributes, belief forms without myself, orderings
that name missing subtasks or make a cycle, cost functions that do not exist, cost expressions
that read dynamic attributes (S24), communication types needed but not mapped), and returns the
warnings (unused methods, unreachable tasks, cost functions with no costs module).

The checks work on the model alone, so that both front ends get them; errors point at the
position of the model node concerned.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Optional, Union

from ..errors import HatpError, HatpWarning
from fractions import Fraction

from ..model import (AGENT, ATTRIBUTE, ENTITY, KNOWN, PRIMITIVE_TYPES, UNKNOWN, Action, And,
                    Assign, AttrRef, Attribute, BeliefLit, BinOp, Call, Compare, Domain,
                    EffortBalancing, ForallEff, IfEff, InitialValue, Lit, Member, Method, Myself,
                    Not, ObjRef, Or, Param, Pos, Quant, SetAdd, SetRemove, Size, StrVal, Subtask,
                    Term, UndesirableSequence, UndesirableState, Var, WastedTime)

COMM_KINDS = ("information", "contradiction", "question")

# Value categories for type checks: values of different categories never compare equal.
_NUMERIC = ("int", "number")


def check_domain(domain: Domain) -> list[HatpWarning]:
    """Raise HatpError for the first error found; return the warnings."""
    checker = _Checker(domain)
    try:
        checker.run()
    except RecursionError:
        raise HatpError(domain.pos, "the scenario is nested too deeply to check") from None
    return checker.warnings


def _pos(node: object, fallback: Pos) -> Pos:
    pos = getattr(node, "pos", None)
    return pos if isinstance(pos, Pos) and pos.line > 0 else fallback


def _category(type_name: Optional[str]) -> Optional[str]:
    """'string', 'bool', 'number', 'entity', or None (anything: NULL, unknown, not known)."""
    if type_name is None or type_name in ("NULL", "belief", ATTRIBUTE):
        return None
    if type_name in _NUMERIC:
        return "number"
    if type_name in ("string", "bool"):
        return type_name
    return "entity"


def _describe(type_name: Optional[str]) -> str:
    cat = _category(type_name)
    if cat == "entity":
        return f"an entity ({type_name})"
    return {"string": "a string", "bool": "a bool", "number": "a number"}.get(cat, "a value")


@dataclass
class _Env:
    """Variables in scope -> type (None: unknown type, e.g. a pattern variable)."""
    names: dict

    def bind(self, name: str, type_name: Optional[str]) -> "_Env":
        return _Env({**self.names, name: type_name})


class _Checker:
    """One pass over the model; `warnings` collects what is suspicious but allowed."""

    def __init__(self, domain: Domain):
        self.d = domain
        self.warnings: list[HatpWarning] = []
        self.entity_types = {t.name for t in domain.types} | {AGENT}
        self.objects = {o.name: o for o in domain.objects}
        self.tasks: dict[str, Union[Method, Action]] = {}

    def fail(self, node: object, message: str) -> HatpError:
        return HatpError(_pos(node, self.d.pos), message)

    def warn(self, node: object, message: str) -> None:
        self.warnings.append(HatpWarning(_pos(node, self.d.pos), message))

    def run(self) -> None:
        self.check_declarations()
        for iv in self.d.initial:
            self.check_initial(iv, world=False)
        self.check_tasks_declared()
        for m in self.d.methods:
            self.check_method(m)
        for a in self.d.actions:
            self.check_action(a)
        self.check_social_rules()
        self.check_problem()
        self.check_belief_management()
        self.check_comm_needed()
        self.check_cost_functions()
        self.collect_usage_warnings()

    # ------------------------------------------------------------------ declarations

    def check_declarations(self) -> None:
        seen_types: dict[str, object] = {}
        for t in self.d.types:
            if t.name in seen_types:
                raise self.fail(t, f"type {t.name} is declared twice")
            seen_types[t.name] = t
            if t.parent is not None:
                self.check_type(t.parent, t, entity_only=True)
        seen_attrs: set[tuple[str, str]] = set()
        for a in self.d.attributes:
            self.check_type(a.owner, a, entity_only=True, what="the owner of attribute " + a.name)
            self.check_type(a.value_type, a, value=True, what="the value type of " + a.name)
            if (a.owner, a.name) in seen_attrs:
                raise self.fail(a, f"attribute {a.name} of {a.owner} is declared twice")
            seen_attrs.add((a.owner, a.name))
        seen_objs: dict[str, object] = {}
        for o in self.d.objects:
            if o.name in seen_objs:
                raise self.fail(o, f"object {o.name} is declared twice "
                                   f"(first at {_pos(seen_objs[o.name], self.d.pos)})")
            seen_objs[o.name] = o
            self.check_type(o.type, o, entity_only=True, concrete=True, what="the type of " + o.name)
        if self.d.myself is not None:
            me = self.objects.get(self.d.myself)
            if me is None or me.type != AGENT:
                raise self.fail(me or self.d, f"myself ({self.d.myself}) must be a declared agent")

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

    def check_tasks_declared(self) -> None:
        tasks = sorted(list(self.d.methods) + list(self.d.actions),
                       key=lambda t: (_pos(t, self.d.pos).file, _pos(t, self.d.pos).line,
                                      _pos(t, self.d.pos).col))
        for task in tasks:
            if task.name in self.tasks:
                first = self.tasks[task.name]
                kind = "method" if isinstance(task, Method) else "action"
                raise self.fail(task, f"{kind} {task.name} is declared twice (first at "
                                      f"{_pos(first, self.d.pos)})")
            self.tasks[task.name] = task

    # ------------------------------------------------------------------ initial values

    def check_initial(self, iv: InitialValue, world: bool) -> None:
        obj = self.objects.get(iv.entity)
        if obj is None:
            raise self.fail(iv, f"undeclared object {iv.entity}")
        if iv.agent is not None:
            self.need_myself(iv, f"{iv.entity}({iv.agent})")
            agent = self.objects.get(iv.agent)
            if agent is None:
                raise self.fail(iv, f"undeclared object {iv.agent}")
            if agent.type != AGENT:
                raise self.fail(iv, f"{iv.agent} is a {agent.type}, expected an agent in "
                                    f"{iv.entity}({iv.agent})")
        if iv.value is KNOWN and iv.agent in (None, self.d.myself):
            raise self.fail(iv, "'known' is only for agents other than myself: myself either "
                                "knows the value or it is unknown")
        if iv.attr is None:
            if iv.value is not UNKNOWN:
                raise self.fail(iv, f"expected {iv.entity}({iv.agent}) = unknown")
            return
        attr = self.d.attribute(obj.type, iv.attr)
        if attr is None:
            raise self.fail(iv, f"undeclared attribute {iv.attr} of {obj.type} ({iv.entity})")
        if iv.op == "<<=" and not attr.is_set:
            raise self.fail(iv, f"{iv.entity}.{iv.attr} is not a set: expected '=' instead of '<<='")
        if iv.op == "=" and attr.is_set and iv.value not in (UNKNOWN, KNOWN):
            raise self.fail(iv, f"{iv.entity}.{iv.attr} is a set: expected '<<=' to add a value")
        if iv.value in (UNKNOWN, KNOWN):
            return
        self.check_value_type(iv.value, attr, iv)

    def check_value_type(self, value: object, attr: Attribute, node: object) -> None:
        """A runtime value (initial or world) against an attribute's value type."""
        vt = attr.value_type
        if value is None:
            return
        if isinstance(value, str):
            obj = self.objects.get(value)
            if obj is None:
                raise self.fail(node, f"undeclared object {value}")
            if _category(vt) != "entity" or not self.d.is_subtype(obj.type, vt):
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
        if _category(vt) != _category(actual) or (vt == "int" and actual == "number"):
            raise self.fail(node, f"type mismatch: {attr.name} holds {_describe(vt)}, got "
                                  f"{_describe(actual)}")

    def need_myself(self, node: object, form: str) -> None:
        if self.d.myself is None:
            raise self.fail(node, f"{form} needs belief management: expected an agent declared "
                                  f"'X = myself;' in the factdatabase")

    # ------------------------------------------------------------------ methods and actions

    def param_env(self, params: Iterable[Param], comm: bool = False) -> _Env:
        names: dict = {}
        for p in params:
            if p.name in names:
                raise self.fail(p, f"parameter {p.name} is declared twice")
            self.check_type(p.type, p, attribute_ok=comm, what="parameter " + p.name)
            names[p.name] = p.type
        return _Env(names)

    def check_method(self, m: Method) -> None:
        env = self.param_env(m.params)
        if m.goal is not None:
            self.check_cond(m.goal, env)
        for alt in m.alternatives:
            self.check_cond(alt.preconditions, env)
            inner = env
            for b in alt.bindings:
                self.check_type(b.type, b, entity_only=True, what="binding " + b.var)
                inner = inner.bind(b.var, b.type)
                self.check_cond(b.filter, inner)
                if b.order_fn is not None:
                    self.check_cost_term(b.order_fn, inner, "an order function")
            for st in alt.subtasks:
                self.check_call(st.task, st.args, inner, st)
            self.check_ordering(alt.subtasks, m.name)

    def check_action(self, a: Action) -> None:
        env = self.param_env(a.params, comm=a.is_comm)
        if a.is_comm:
            types = tuple(p.type for p in a.params)
            if (len(types) != 4 or types[0] != AGENT or types[1] != AGENT
                    or _category(types[2]) != "entity" or types[3] != ATTRIBUTE):
                raise self.fail(a, f"commAction {a.name}: expected the parameters "
                                   f"(Agent A, Agent B, Entity E, Attribute T)")
        self.check_cond(a.preconditions, env)
        for eff in a.effects:
            self.check_effect(eff, env)
        self.check_cost_term(a.cost, env, f"the cost of {a.name}")
        durations = a.duration if isinstance(a.duration, tuple) else (a.duration,)
        for d in durations:
            self.check_cost_term(d, env, f"the duration of {a.name}")

    def check_call(self, task: str, args: tuple, env: _Env, node: object, kind: str = "task") -> None:
        """A subtask, problem task or pattern step: the task exists, arity and types match."""
        target = self.tasks.get(task)
        if target is None or (kind == "action" and not isinstance(target, Action)):
            what = "action" if kind == "action" else "task (method or action)"
            raise self.fail(node, f"undeclared {what} {task}")
        if len(args) != len(target.params):
            raise self.fail(node, f"{task} takes {len(target.params)} argument(s), "
                                  f"got {len(args)}")
        for arg, param in zip(args, target.params):
            actual = self.term_type(arg, env)
            self.check_assignable(arg, actual, param.type, node,
                                  f"parameter {param.name} of {task}")

    def check_assignable(self, term: Term, actual: Optional[str], expected: str, node: object,
                         what: str) -> None:
        """`term` (of type `actual`) where a value of type `expected` is needed."""
        if expected == ATTRIBUTE or actual is None:
            return
        if isinstance(term, BeliefLit) or actual == "NULL":
            return
        cat_e, cat_a = _category(expected), _category(actual)
        if cat_e is None or cat_a is None:
            return
        where = _pos(term, _pos(node, self.d.pos))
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

    def check_ordering(self, subtasks: tuple[Subtask, ...], owner: str) -> None:
        by_id: dict[int, Subtask] = {}
        for st in subtasks:
            if st.id in by_id:
                raise self.fail(st, f"subtask id {st.id} is used twice in {owner}")
            by_id[st.id] = st
        for st in subtasks:
            for k in st.after:
                if k not in by_id:
                    raise self.fail(st, f"subtask {st.id} comes after {k}, but {owner} has no "
                                        f"subtask {k}")
        cycle = _find_cycle({st.id: st.after for st in subtasks})
        if cycle:
            path = " > ".join(str(i) for i in cycle)
            raise self.fail(by_id[cycle[0]], f"the subtask ordering of {owner} makes a cycle: {path}")

    # ------------------------------------------------------------------ conditions

    def check_cond(self, cond, env: _Env) -> None:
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

    def check_compare(self, cond: Compare, env: _Env) -> None:
        left = self.term_type(cond.left, env)
        right = self.term_type(cond.right, env)
        cl, cr = _category(left), _category(right)
        if cl is not None and cr is not None and cl != cr:
            raise self.fail(cond, f"type mismatch: cannot compare {_describe(left)} with "
                                  f"{_describe(right)}")

    # ------------------------------------------------------------------ terms

    def term_type(self, t: Term, env: _Env) -> Optional[str]:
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

    def ref_attr(self, ref: AttrRef, env: _Env) -> Optional[Attribute]:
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
        if _category(base_type) != "entity":
            raise self.fail(node, f"{_describe(base_type)} has no attributes: expected an "
                                  f"entity before .{name}")
        attr = self.d.attribute(base_type, name)
        if attr is None:
            raise self.fail(node, f"undeclared attribute {name} of {base_type}")
        return attr

    # ------------------------------------------------------------------ effects

    def check_effect(self, eff, env: _Env) -> None:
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

    def check_cost_term(self, t: Term, env: _Env, what: str) -> None:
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

    def check_cost_functions(self) -> None:
        calls = list(_all_calls(self.d))
        if not calls:
            return
        if self.d.costs_module is None:
            names = sorted({c.name for c in calls})
            self.warn(calls[0], f"cost function(s) {', '.join(names)} used but no --costs "
                                f"module is given: planning will fail when it needs them")
            return
        from ..costs import load_costs_module
        module = load_costs_module(self.d.costs_module)
        for c in calls:
            if not callable(getattr(module, c.name, None)):
                raise self.fail(c, f"cost function '{c.name}' is not defined in "
                                   f"{self.d.costs_module}")

    # ------------------------------------------------------------------ social rules, problem

    def check_social_rules(self) -> None:
        names: dict[str, object] = {}
        for rule in self.d.social_rules:
            if rule.name in names:
                raise self.fail(rule, f"two social rules are named {rule.name}: expected "
                                      f"different names")
            names[rule.name] = rule
            self.check_rule_numbers(rule)
            if isinstance(rule, UndesirableState):
                self.check_cond(rule.cond, _Env({}))
            elif isinstance(rule, UndesirableSequence):
                env = _Env({v.name: None for s in rule.pattern for v in s.args
                            if isinstance(v, Var)})
                for step in rule.pattern:
                    self.check_call(step.action, step.args, env, step, kind="action")
            elif isinstance(rule, (EffortBalancing, WastedTime)):
                for agent in rule.agents:
                    obj = self.objects.get(agent)
                    if obj is None or obj.type != AGENT:
                        raise self.fail(rule, f"{rule.name}: {agent} is not a declared agent")

    def check_rule_numbers(self, rule) -> None:
        """A penalty or weight is at most MAX_NUMBER with at most 6 decimals (what the ASP
        planner scales exactly), a priority at most MAX_NUMBER - 2 (the objective's question
        levels lie above the highest priority): docs/language.md, "Numbers and their range"."""
        from ..costs import MAX_NUMBER, show_number
        value = getattr(rule, "penalty", getattr(rule, "weight", None))
        what = "penalty" if hasattr(rule, "penalty") else "weight"
        if value is not None:
            if abs(value) > MAX_NUMBER:
                raise self.fail(rule, f"{rule.name}: the {what} {show_number(value)} is outside "
                                      f"the supported range 0 to {MAX_NUMBER}")
            if (Fraction(value) * 10 ** 6).denominator != 1:
                from .printer import number      # only for the message: solve never loads it
                raise self.fail(rule, f"{rule.name}: the {what} {number(value)} has more than 6 "
                                      f"decimals")
        if not 0 <= rule.priority <= MAX_NUMBER - 2:
            raise self.fail(rule, f"{rule.name}: the priority {show_number(rule.priority)} is "
                                  f"outside the supported range 0 to {MAX_NUMBER - 2}")

    def check_problem(self) -> None:
        p = self.d.problem
        if p is None:
            return
        for st in p.tasks:
            self.check_call(st.task, st.args, _Env({}), st)
        self.check_ordering(p.tasks, "the problem")
        given: dict[tuple[str, str], InitialValue] = {}
        for iv in p.world:
            self.check_initial(iv, world=True)
            if iv.op != "=":        # `<<=` adds to a set: any number of them
                continue
            first = given.setdefault((iv.entity, iv.attr), iv)
            if first is not iv and first.value != iv.value:
                # the world block gives the one true value of each variable: two values are
                # a mistake, and neither could be the answer to a question. (The values have
                # the attribute's type here, so == compares like with like.)
                from . import printer
                raise self.fail(iv, f"{iv.entity}.{iv.attr} is given a second value in the "
                                    f"world block: {printer.value(iv.value)} here, "
                                    f"{printer.value(first.value)} at "
                                    f"{_pos(first, self.d.pos)}")
        if p.goal is not None:
            self.check_cond(p.goal, _Env({}))

    # ------------------------------------------------------------------ belief management

    def check_belief_management(self) -> None:
        for entry in self.d.belief_management:
            kind, name = entry[0], entry[1]
            if kind not in COMM_KINDS:
                raise self.fail(entry, f"unknown communication type {kind}: expected "
                                       f"information, contradiction or question")
            action = self.d.action(name)
            if action is None:
                raise self.fail(entry, f"{kind} is mapped to {name}, which is not declared: "
                                       f"expected a commAction")
            if not action.is_comm:
                raise self.fail(entry, f"{kind} is mapped to {name}, which is not a commAction: "
                                       f"expected a commAction")

    def check_comm_needed(self) -> None:
        """Initial beliefs that already need a communication type that is not mapped."""
        if self.d.myself is None:
            return
        for kind, node, message in _needed_communications(self.d):
            if self.d.comm_action(kind) is None:
                article = "an" if kind[0] in "aeiou" else "a"
                raise self.fail(node, f"{message}: {article} '{kind}' communication action is needed; "
                                      f"expected '{kind} {{ Name; }}' in beliefManagement")

    # ------------------------------------------------------------------ warnings

    def collect_usage_warnings(self) -> None:
        used = {st.task for m in self.d.methods for alt in m.alternatives for st in alt.subtasks}
        roots = [st.task for st in self.d.problem.tasks] if self.d.problem else []
        unused = [m for m in self.d.methods if m.name not in used and m.name not in roots]
        for m in unused:
            self.warn(m, f"method {m.name} is never used as a subtask or a problem task")
        if self.d.problem is None:
            self.collect_endless_warnings(used)
            return
        reached = _reachable(self.d, roots)
        warned = {m.name for m in unused}
        for task in list(self.d.methods) + [a for a in self.d.actions if not a.is_comm]:
            if task.name not in reached and task.name not in warned:
                self.warn(task, f"task {task.name} is not reachable from the problem's tasks")
        self.collect_endless_warnings(reached)

    def collect_endless_warnings(self, relevant: set[str]) -> None:
        """Methods that can never finish: every alternative needs a task that never finishes
        (a recursion without a base case), and there is no goal to skip them by. Decided on
        names, preconditions and bindings ignored, so such a method has no finite
        decomposition for any arguments, and a problem task that uses one has no complete
        plan. The planners find that out by exhausting their bounds; the ASP planner grounds
        every tick up to its horizon cap first. Only the `relevant` methods are warned about:
        those the problem reaches (every used one without a problem block); a method never
        used is warned about as such already."""
        endless = _endless_methods(self.d)
        for m in self.d.methods:
            if m.name in endless and m.name in relevant:
                why = ("each of its alternatives needs a task that never finishes (a recursion "
                       "without a base case?)" if m.alternatives else "it has no alternative")
                self.warn(m, f"method {m.name} can never finish: {why}")
        for st in self.d.problem.tasks if self.d.problem else ():
            if st.task in endless:
                self.warn(st, f"problem task {st.id} ({st.task}) can never finish: no complete "
                              f"plan exists")


# --------------------------------------------------------------------------- helpers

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


def _find_cycle(after: dict[int, tuple[int, ...]]) -> list[int]:
    """A cycle in the 'comes after' graph as [a, b, ..., a], or [] (ids assumed to exist)."""
    state: dict[int, int] = {}
    stack: list[int] = []

    def visit(n: int) -> list[int]:
        state[n] = 1
        stack.append(n)
        for k in after.get(n, ()):
            if state.get(k) == 1:
                return stack[stack.index(k):] + [k]
            if k not in state:
                found = visit(k)
                if found:
                    return found
        stack.pop()
        state[n] = 2
        return []

    for n in after:
        if n not in state:
            found = visit(n)
            if found:
                return found
    return []


def _endless_methods(domain: Domain) -> set[str]:
    """The methods with no finite decomposition: the complement of the least fixpoint of
    "finishes" (an action; a method with a goal, which may be skipped; a method with an
    alternative all of whose subtasks finish, no subtasks included)."""
    finishes = {a.name for a in domain.actions}
    changed = True
    while changed:
        changed = False
        for m in domain.methods:
            if m.name in finishes:
                continue
            if m.goal is not None or any(all(st.task in finishes for st in alt.subtasks)
                                         for alt in m.alternatives):
                finishes.add(m.name)
                changed = True
    return {m.name for m in domain.methods} - finishes


def _reachable(domain: Domain, roots: list[str]) -> set[str]:
    seen: set[str] = set()
    todo = list(roots)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        m = domain.method(name)
        if m is not None:
            todo += [st.task for alt in m.alternatives for st in alt.subtasks]
    return seen


def _all_calls(domain: Domain) -> Iterable[Call]:
    """Every Call in costs, durations and SELECTORDERED order functions."""
    for a in domain.actions:
        terms = [a.cost] + (list(a.duration) if isinstance(a.duration, tuple) else [a.duration])
        for t in terms:
            yield from _calls_in(t)
    for m in domain.methods:
        for alt in m.alternatives:
            for b in alt.bindings:
                if b.order_fn is not None:
                    yield from _calls_in(b.order_fn)


def _calls_in(t: Term) -> Iterable[Call]:
    if isinstance(t, Call):
        yield t
        for a in t.args:
            yield from _calls_in(a)
    elif isinstance(t, BinOp):
        yield from _calls_in(t.left)
        yield from _calls_in(t.right)


def initial_beliefs(domain: Domain) -> tuple[dict, dict]:
    """Apply Domain.initial in file order (S2): ({agent: {(E, a): value}}, {(agent, E, a): last
    InitialValue}). Unassigned variables are absent (NULL, or the empty set)."""
    agents = domain.agents
    state: dict[str, dict] = {a: {} for a in agents}
    last: dict[tuple, InitialValue] = {}
    for iv in domain.initial:
        obj = domain.object(iv.entity)
        if obj is None:
            continue
        attrs = ([a.name for a in domain.attributes_of(obj.type)] if iv.attr is None
                 else [iv.attr])
        targets = agents if iv.agent is None else (iv.agent,)
        for agent in targets:
            values = state.setdefault(agent, {})
            for attr in attrs:
                key = (iv.entity, attr)
                if iv.op == "<<=":
                    old = values.get(key, frozenset())
                    old = frozenset() if not isinstance(old, frozenset) else old
                    values[key] = old | {iv.value}
                else:
                    values[key] = iv.value
                last[(agent, iv.entity, attr)] = iv
    return state, last


def _needed_communications(domain: Domain):
    """(kind, node, message) for each initial belief of another agent that needs a
    communication (Table 1 of the paper), in agent then variable order."""
    state, last = initial_beliefs(domain)
    me = domain.myself
    mine = state.get(me, {})
    for agent in domain.agents:
        if agent == me:
            continue
        theirs = state.get(agent, {})
        for key in sorted(set(mine) | set(theirs), key=lambda k: (k[0], k[1])):
            mv, av = mine.get(key), theirs.get(key)
            node = last.get((agent, *key)) or last.get((me, *key)) or domain
            var = f"{key[0]}.{key[1]}"
            if av is UNKNOWN and mv is not UNKNOWN:
                yield "information", node, f"{agent} does not know {var}"
            elif mv is UNKNOWN and av is KNOWN:
                yield "question", node, f"myself does not know {var} and {agent} knows it"
            elif mv not in (UNKNOWN, KNOWN) and av not in (UNKNOWN, KNOWN) and mv != av:
                yield "contradiction", node, f"{agent} believes {var} = {_show(av)} (myself: {_show(mv)})"


def _show(v: object) -> str:
    if v is None:
        return "NULL"
    if v is True:
        return "true"
    if v is False:
        return "false"
    if isinstance(v, frozenset):
        return "{" + ", ".join(sorted(_show(x) for x in v)) + "}"
    return str(v)
