"""Static checks of a scenario model, after parsing (HATP or HDDL) and before planning.

`check_domain(domain)` raises HatpError for the first thing that is wrong (undeclared names,
arity and type mismatches, effects on static attributes, belief forms without myself, orderings
that name missing subtasks or make a cycle, cost functions that do not exist, cost expressions
that read dynamic attributes (S24), communication types needed but not mapped), and returns the
warnings (unused methods, unreachable tasks, cost functions with no costs module).

The checks work on the model alone, so that both front ends get them; errors point at the
position of the model node concerned. This module walks the domain (declarations, initial
values, methods, actions, social rules, the problem, belief management, the warnings); the
typing of what is written in them is translator/frontend/type_checks.py's, the initial beliefs
and the communications they need translator/frontend/beliefs.py's.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Iterable, Union

from ..errors import HatpError, HatpWarning
from .beliefs import COMM_KINDS, needed_communications
from .type_checks import Env, TypeChecker, category, pos
from ..model import (AGENT, ATTRIBUTE, KNOWN, UNKNOWN, Action, BinOp, Call, Domain,
                    EffortBalancing, InitialValue, Method, Param, Subtask, Term,
                    UndesirableSequence, UndesirableState, Var, WastedTime)


def check_domain(domain: Domain) -> list[HatpWarning]:
    """Raise HatpError for the first error found; return the warnings."""
    checker = _Checker(domain)
    try:
        checker.run()
    except RecursionError:
        raise HatpError(domain.pos, "the scenario is nested too deeply to check") from None
    return checker.warnings


class _Checker(TypeChecker):
    """One pass over the model; `warnings` collects what is suspicious but allowed."""

    def __init__(self, domain: Domain):
        super().__init__(domain)
        self.warnings: list[HatpWarning] = []
        self.tasks: dict[str, Union[Method, Action]] = {}

    def warn(self, node: object, message: str) -> None:
        self.warnings.append(HatpWarning(pos(node, self.d.pos), message))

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
                                   f"(first at {pos(seen_objs[o.name], self.d.pos)})")
            seen_objs[o.name] = o
            self.check_type(o.type, o, entity_only=True, concrete=True, what="the type of " + o.name)
        if self.d.myself is not None:
            me = self.objects.get(self.d.myself)
            if me is None or me.type != AGENT:
                raise self.fail(me or self.d, f"myself ({self.d.myself}) must be a declared agent")

    def check_tasks_declared(self) -> None:
        tasks = sorted(list(self.d.methods) + list(self.d.actions),
                       key=lambda t: (pos(t, self.d.pos).file, pos(t, self.d.pos).line,
                                      pos(t, self.d.pos).col))
        for task in tasks:
            if task.name in self.tasks:
                first = self.tasks[task.name]
                kind = "method" if isinstance(task, Method) else "action"
                raise self.fail(task, f"{kind} {task.name} is declared twice (first at "
                                      f"{pos(first, self.d.pos)})")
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

    # ------------------------------------------------------------------ methods and actions

    def param_env(self, params: Iterable[Param], comm: bool = False) -> Env:
        names: dict = {}
        for p in params:
            if p.name in names:
                raise self.fail(p, f"parameter {p.name} is declared twice")
            self.check_type(p.type, p, attribute_ok=comm, what="parameter " + p.name)
            names[p.name] = p.type
        return Env(names)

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
                    or category(types[2]) != "entity" or types[3] != ATTRIBUTE):
                raise self.fail(a, f"commAction {a.name}: expected the parameters "
                                   f"(Agent A, Agent B, Entity E, Attribute T)")
        self.check_cond(a.preconditions, env)
        for eff in a.effects:
            self.check_effect(eff, env)
        self.check_cost_term(a.cost, env, f"the cost of {a.name}")
        durations = a.duration if isinstance(a.duration, tuple) else (a.duration,)
        for d in durations:
            self.check_cost_term(d, env, f"the duration of {a.name}")

    def check_call(self, task: str, args: tuple, env: Env, node: object, kind: str = "task") -> None:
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
                self.check_cond(rule.cond, Env({}))
            elif isinstance(rule, UndesirableSequence):
                env = Env({v.name: None for s in rule.pattern for v in s.args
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
            self.check_call(st.task, st.args, Env({}), st)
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
                                    f"{pos(first, self.d.pos)}")
        if p.goal is not None:
            self.check_cond(p.goal, Env({}))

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
        for kind, node, message in needed_communications(self.d):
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
