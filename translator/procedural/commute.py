"""Which sibling subtasks commute: the procedural planner's independence analysis.

docs/semantics.md ("Commuting subtasks") defines it; this module is the procedural planner's
own implementation of that definition, over the model alone (nothing is shared with the ASP
planner's reduction, so that a disagreement between the planners still finds a bug).

For a ground task t (a task name with argument values) the analysis collects, over the ground
task network beneath t (every alternative, every SELECT candidate, every action):
  R(t)   every state or belief variable read: conditions of methods (goals, preconditions,
         SELECT filters), action preconditions, effect guards, FORALL filters and right-hand
         sides, the beliefs the consistency check (S15) reads for the participants, and what
         the communication actions it may insert read;
  W(t)   every variable written by those actions (S16, S19: a plain target writes myself's
         value and each participant's belief; FORALL bodies for every object, both IF
         branches), the communication actions included;
  acts   the ground actions (name, arguments), the inserted communication actions included;
  agents the participants of those actions;
and, apart (CommuteAnalysis.asks), whether t may end a branch with a question (it reads a
variable myself may not know while a question can be asked).
Variables are (None, E, a) for myself's state and (X, E, a) for X's belief, as in S19.

Everything is an over-approximation of what any state can make the planner do: a value read
from the state may be any object of the attribute's type (so a chain `A.holding.isAt` reads
`isAt` of every such object), a FORALL ranges over every object whatever its filter, a
binding over every candidate. So a "commute" answer holds for every state in which the two
tasks can meet; a conservative "no" is always sound. Tasks whose network cannot be analysed
(a subtask argument that is not a variable, object, `myself` or literal, an unknown task, a
ground network larger than GROUND_LIMIT) commute with nothing.

Two ground tasks a and b commute when (docs/semantics.md):
  W(a) ∩ (R(b) ∪ W(b)) = ∅ and W(b) ∩ R(a) = ∅, neither may ask a question, and no active
  social rule can see their order: an undesirableState whose condition reads nothing in
  W(a) ∪ W(b); an undesirableSequence none of whose steps any action of a or b can match;
  while a wastedTime rule is on, no agent takes part in actions of both; effortBalancing and
  intricateLinks never see the order of commuting tasks. With interchangeable objects
  (Domain.interchangeable) a task whose bindings can name a class member commutes with
  nothing: which members are already named depends on the order (Planner.bind).
The caller (Planner.linearize) also requires that no `>` ordering relates the two.

One step beyond that definition (CommuteAnalysis.relation): when exactly one of the two may
ask, and the sets above stay apart with what its question reads (whom S10 asks, the question
action's preconditions), the order with the asking task first loses nothing. Every branch
of the other order, b then a, is a branch of a then b with the same plan up to the order of
independent actions, or, where a asks, the same question (same variable, agent and cost),
asked earlier: so it also needs no completion of b, and no step of b under max_steps. Only
the orders with the asking task first need be searched; two tasks that may both ask are
searched in both orders (which question comes first is the answer).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any, Optional

from ..model import (AGENT, ENTITY, KNOWN, UNKNOWN, And, Assign, AttrName, AttrRef, BeliefLit,
                    BinOp, Call, Compare, EffortBalancing, ForallEff, IfEff, IntricateLinks,
                    Lit, Member, Myself, Not, ObjRef, Or, Quant, SetAdd, SetRemove, Size,
                    UndesirableSequence, UndesirableState, Var, WastedTime)

# The ground tasks the analysis expands at most; beyond, nothing commutes (a conservative no).
GROUND_LIMIT = 20_000
# The ground children one subtask may give at most (the product of its binding candidates).
CHILDREN_LIMIT = 2_000


class _Top:
    """Any value (a number, a string, ...): the analysis does not follow it."""
    __repr__ = lambda self: "TOP"


TOP = _Top()


class _Opaque(Exception):
    """The network cannot be analysed: the task commutes with nothing."""


@dataclass
class _Direct:
    """What one ground task does itself, without its descendants."""
    reads: set
    writes: set
    acts: set                       # ground actions (name, args)
    agents: set
    children: set                   # ground tasks (name, args)
    names_members: bool = False     # a binding may name an interchangeable object


@dataclass(frozen=True)
class Summary:
    """R, W, actions and agents of a ground task's whole network."""
    reads: frozenset
    writes: frozenset
    acts: frozenset
    agents: frozenset
    names_members: bool


OPAQUE = None      # the summary of a task that cannot be analysed
BOTH = "both"      # CommuteAnalysis.relation: the two tasks commute


class CommuteAnalysis:
    """The analysis for one planner run: lazy, memoised per ground task and per pair."""

    def __init__(self, w, rules: tuple, questions: bool, members: frozenset):
        """`w`: the planner's World; `rules`: the active social rules; `questions`: whether a
        branch can end with a question at all (Planner.questions_possible); `members`: the
        interchangeable objects under symmetry breaking (empty when it is off)."""
        self.w = w
        self.rules = rules
        self.questions = questions
        self.members = members
        self._direct: dict[tuple, Optional[_Direct]] = {}
        self._summary: dict[tuple, Optional[Summary]] = {}
        self._pair: dict[tuple, bool] = {}
        self._maybe_unknown: Optional[frozenset] = None
        self._state_reads: dict[int, frozenset] = {}
        self._init = None
        self._asks: dict[tuple, bool] = {}
        self._question_reads: dict[tuple, frozenset] = {}
        self._actions: dict[tuple, tuple] = {}
        self._types: dict[tuple, Any] = {}
        self._stable: Optional[bool] = None
        self.expanded = 0
        self.exhausted = False      # GROUND_LIMIT reached: nothing commutes from then on
        self.wasted_time = any(isinstance(r, WastedTime) for r in rules)

    # ----------------------------------------------------------------- the pair test

    def commute(self, a: tuple, b: tuple) -> bool:
        """Do the ground tasks a and b (name, args) commute (neither may ask)?"""
        return self.relation(a, b) is BOTH

    def relation(self, a: tuple, b: tuple):
        """BOTH when a and b commute; a (or b) when they would but that one may end a
        branch with a question: then putting it first loses no outcome (every branch of
        the other order is one of this order, and the question comes earlier); None
        otherwise. Symmetric, memoised."""
        key = (a, b) if repr(a) <= repr(b) else (b, a)
        if key not in self._pair:
            self._pair[key] = self._relation(*key)
        return self._pair[key]

    def _relation(self, a: tuple, b: tuple):
        sa, sb = self.summary(a), self.summary(b)
        if sa is OPAQUE or sb is OPAQUE:
            return None
        if sa.names_members or sb.names_members:
            return None
        if not self._apart(sa.reads, sa.writes, sb.reads, sb.writes):
            return None
        if self.wasted_time and sa.agents & sb.agents:
            return None
        qa, qb = self.asks(a), self.asks(b)
        if qa and qb:
            return None                 # which question comes first changes the answer
        if qa and not self._apart(sa.reads | self.question_reads(a), sa.writes,
                                  sb.reads, sb.writes):
            return None
        if qb and not self._apart(sa.reads, sa.writes,
                                  sb.reads | self.question_reads(b), sb.writes):
            return None
        written = sa.writes | sb.writes
        for r in self.rules:
            if isinstance(r, UndesirableState):
                if self.state_rule_reads(r) & written:
                    return None
            elif isinstance(r, UndesirableSequence):
                if any(_may_match(step, act) for step in r.pattern
                       for act in itertools.chain(sa.acts, sb.acts)):
                    return None
            elif isinstance(r, (EffortBalancing, IntricateLinks, WastedTime)):
                continue                    # sums over the plan; links and schedule unchanged
            else:
                return None                 # a rule this analysis does not know
        return a if qa else b if qb else BOTH

    @staticmethod
    def _apart(ra, wa, rb, wb) -> bool:
        """W(a) ∩ (R(b) ∪ W(b)) = ∅ and W(b) ∩ R(a) = ∅."""
        return not (wa & (rb | wb) or wb & ra)

    def question_reads(self, task: tuple) -> frozenset:
        """What a question the task may ask reads beyond the task's own reads: whether the
        other agents know the variable (S10 chooses whom to ask) and the question action's
        preconditions (S11 evaluates them in the state reached)."""
        hit = self._question_reads.get(task)
        if hit is None:
            w = self.w
            out: set = set()
            name = w.domain.comm_action("question")
            qa = w.actions.get(name) if name is not None else None
            unknown = self.maybe_unknown()
            for x, e, a in self.summary(task).reads:
                if x is None and (e, a) in unknown:
                    for other in w.others:
                        out.add((other, e, a))
                        if qa is not None and qa.is_comm and len(qa.params) >= 4:
                            scratch = _Direct(set(), set(), set(), set(), set())
                            self._action(qa, (w.myself, other, e, AttrName(a)), scratch)
                            out |= scratch.reads
            hit = self._question_reads[task] = frozenset(out)
        return hit

    def condition_reads(self, cond) -> frozenset:
        """Every variable a condition without free variables (the problem's goal) may read;
        a condition that cannot be analysed reads every variable."""
        reads: set = set()
        try:
            self._cond(cond, {}, reads)
        except _Opaque:
            w = self.w
            reads = {(None if k == w.self_key else k, e, a)
                     for k, m in self._initial().maps.items() for e, a in m}
        return frozenset(reads)

    def state_rule_reads(self, rule: UndesirableState) -> frozenset:
        hit = self._state_reads.get(id(rule))
        if hit is None:
            hit = self._state_reads[id(rule)] = self.condition_reads(rule.cond)
        return hit

    # ----------------------------------------------------------------- summaries

    def summary(self, task: tuple) -> Optional[Summary]:
        """The union of the direct parts of every ground task reachable from `task`."""
        if task in self._summary:
            return self._summary[task]
        result: Optional[Summary] = OPAQUE
        if not self.exhausted:
            try:
                result = self._summarise(task)
            except _Opaque:
                result = OPAQUE
        self._summary[task] = result
        return result

    def _summarise(self, task: tuple) -> Summary:
        reads: set = set()
        writes: set = set()
        acts: set = set()
        agents: set = set()
        names_members = False
        seen = {task}
        todo = [task]
        while todo:
            t = todo.pop()
            d = self.direct(t)
            if d is None:
                raise _Opaque()
            reads |= d.reads
            writes |= d.writes
            acts |= d.acts
            agents |= d.agents
            names_members = names_members or d.names_members
            for c in d.children:
                if c not in seen:
                    seen.add(c)
                    todo.append(c)
        return Summary(frozenset(reads), frozenset(writes), frozenset(acts), frozenset(agents),
                       names_members)

    def asks(self, task: tuple) -> bool:
        """May the task end a branch with a question? It reads a variable of myself's
        state that may be unknown to myself (maybe_unknown), and a question can be asked at
        all. Made only for tasks that pass the other tests (it needs the problem's network)."""
        hit = self._asks.get(task)
        if hit is None:
            s = self.summary(task)
            hit = s is OPAQUE or self.questions and any(
                v[0] is None and (v[1], v[2]) in self.maybe_unknown() for v in s.reads)
            self._asks[task] = hit
        return hit

    def direct(self, task: tuple) -> Optional[_Direct]:
        if task in self._direct:
            return self._direct[task]
        self.expanded += 1
        if self.expanded > GROUND_LIMIT:
            self.exhausted = True
            raise _Opaque()
        try:
            d: Optional[_Direct] = self._expand(task)
        except _Opaque:
            d = None
        self._direct[task] = d
        return d

    def _expand(self, task: tuple) -> _Direct:
        name, args = task
        w = self.w
        if name in w.methods:
            return self._compound(w.methods[name], args)
        if name in w.actions:
            return self._primitive(w.actions[name], args)
        raise _Opaque()

    def _compound(self, m, args: tuple) -> _Direct:
        if len(args) != len(m.params):
            raise _Opaque()
        env = {p.name: frozenset((v,)) for p, v in zip(m.params, args)}
        reads: set = set()
        children: set = set()
        names = False
        if m.goal is not None:
            self._cond(m.goal, env, reads)
        for alt in m.alternatives:
            if self._static_false(alt.preconditions, env):
                continue
            self._cond(alt.preconditions, env, reads)
            env2 = dict(env)
            for b in alt.bindings:
                candidates = frozenset(o for o in self.w.objects_of(b.type)
                                       if not self._static_false(b.filter, {**env2, b.var:
                                                                            frozenset((o,))}))
                if candidates & self.members:
                    names = True
                env2[b.var] = candidates
                self._cond(b.filter, env2, reads)
            for s in alt.subtasks:
                choices = []
                for t in s.args:
                    vals = self._simple_term(t, env2)
                    choices.append(sorted(vals, key=repr))
                size = 1
                for c in choices:
                    size *= len(c)
                if size > CHILDREN_LIMIT:
                    raise _Opaque()
                for combo in itertools.product(*choices):
                    children.add((s.task, tuple(combo)))
        return _Direct(reads, set(), set(), set(), children, names)

    def _plain_values(self, t, env) -> Optional[frozenset]:
        """The values of a variable, object, literal or `myself`; None for another term."""
        tt = type(t)
        if tt is Var:
            if t.name not in env:
                raise _Opaque()
            return env[t.name]
        if tt is ObjRef:
            return frozenset((t.name,))
        if tt is Lit or tt is BeliefLit:
            return frozenset((t.value,))
        if tt is Myself:
            return frozenset((self.w.myself,))
        return None

    def _simple_term(self, t, env) -> frozenset:
        """The values a subtask argument may take (Planner.linearize evaluates them)."""
        values = self._plain_values(t, env)
        if values is None:
            raise _Opaque()         # a state-dependent argument: not followed
        return values

    def _primitive(self, action, args: tuple) -> _Direct:
        w = self.w
        if len(args) != len(action.params):
            raise _Opaque()
        d = _Direct(set(), set(), set(), set(), set())
        pre_reads = self._action(action, args, d)
        if w.myself is not None and not action.is_comm:
            participants = [p for p in w.participants(action, args) if p != w.myself]
            mine = [(e, a) for agent, e, a in pre_reads if agent is None]
            for p in dict.fromkeys(participants):
                for e, a in mine:
                    # S15 reads p's belief of every attribute of e (is all of e unknown?)
                    d.reads.update((p, e, x) for x in w.attrs[e])
                    for kind, attr in (("information", a), ("information", None),
                                       ("contradiction", a)):
                        comm = w.domain.comm_action(kind)
                        ca = w.actions.get(comm) if comm is not None else None
                        if ca is None or not ca.is_comm or len(ca.params) < 4:
                            continue
                        cargs = (w.myself, p, e, None if attr is None else AttrName(attr))
                        self._action(ca, cargs, d)
        return d

    def _action(self, action, args: tuple, d: _Direct) -> set:
        """Add one ground action's reads, writes, agents (S16, S19) to d; its precondition
        reads are returned (the variables S15 checks). Memoised per ground action (one
        communication action is inserted for many)."""
        key = (action.name, args)
        hit = self._actions.get(key)
        if hit is None:
            one = _Direct(set(), set(), set(), set(), set())
            pre = self._action_once(action, args, one)
            hit = self._actions[key] = (one, pre)
        one, pre = hit
        d.reads |= one.reads
        d.writes |= one.writes
        d.acts |= one.acts
        d.agents |= one.agents
        return pre

    def _action_once(self, action, args: tuple, d: _Direct) -> set:
        w = self.w
        from .effects import implicit_comm_effect
        env = {p.name: frozenset((v,)) for p, v in zip(action.params, args)}
        participants = w.participants(action, args)
        d.acts.add((action.name, args))
        d.agents.update(participants)
        pre: set = set()
        self._cond(action.preconditions, env, pre)
        d.reads |= pre
        if w.myself is not None and not action.is_comm:
            for agent, e, a in list(pre):
                if agent is None:
                    d.reads.update((p, e, a) for p in participants if p != w.myself)
        effects = tuple(action.effects)
        if action.is_comm:
            effects = (implicit_comm_effect(action),) + effects
        others = tuple(dict.fromkeys(p for p in participants if p != w.myself))
        self._effects(effects, env, d, others)
        return pre

    # ----------------------------------------------------------------- static conditions

    def _static_false(self, cond, env) -> bool:
        """Is the condition false on every branch? Only decided when every variable in scope
        has one value, it reads only myself's values of static attributes, none of them is
        unknown to myself, and myself's static values cannot change (`_statics_stable`): then
        its truth is its truth in the initial state."""
        if any(len(v) != 1 for v in env.values() if v is not TOP) or \
                any(v is TOP for v in env.values()):
            return False
        reads: set = set()
        try:
            self._cond(cond, env, reads)
        except _Opaque:
            return False
        w = self.w
        if not reads or not self._statics_stable():
            return False
        init = self._initial()
        for agent, e, a in reads:
            attr = w.domain.attribute(w.obj_type[e], a)
            if agent is not None or attr is None or not attr.static:
                return False
            if init.get(w.self_key, e, a) is UNKNOWN:
                return False
        from .evaluation import Evaluation
        concrete = {k: next(iter(v)) for k, v in env.items()}
        try:
            return not Evaluation(w, init).cond(cond, concrete)
        except Exception:
            return False

    def _initial(self):
        if self._init is None:
            from .world import initial_state
            self._init = initial_state(self.w)
        return self._init

    def _statics_stable(self) -> bool:
        """Can no action change myself's value of a static attribute? Effects cannot name a
        static attribute (translator/frontend/checks.py); only an Attribute variable can reach one,
        so: no communication action is used as a task (the planner inserts them with myself
        as the first agent and another as the second), and every effect whose target's
        attribute is a variable is `E(X).T = E(A).T` in a communication action whose first
        parameter is A (a copy of myself's own value when it reaches myself)."""
        if self._stable is None:
            w = self.w
            comm = {a.name for a in w.domain.actions if a.is_comm}
            used = [s.task for m in w.domain.methods for alt in m.alternatives
                    for s in alt.subtasks]
            used += [s.task for s in (w.domain.problem.tasks if w.domain.problem else ())]
            stable = not any(t in comm for t in used)

            def ok(effs, action) -> bool:
                for eff in effs:
                    if isinstance(eff, (Assign, SetAdd, SetRemove)):
                        if isinstance(eff.target.attr, Var):
                            v = eff.value
                            first = action.params[0].name if action.params else None
                            if not (action.is_comm and isinstance(eff, Assign)
                                    and type(v) is AttrRef and v.attr == eff.target.attr
                                    and v.base == eff.target.base
                                    and v.agent == Var(first)):
                                return False
                    elif isinstance(eff, IfEff):
                        if not (ok(eff.then, action) and ok(eff.otherwise, action)):
                            return False
                    elif isinstance(eff, ForallEff):
                        if not ok(eff.body, action):
                            return False
                return True
            self._stable = stable and all(ok(a.effects, a) for a in w.domain.actions)
        return self._stable

    # ----------------------------------------------------------------- abstract evaluation

    def _effects(self, effects, env, d: _Direct, others: tuple) -> None:
        for eff in effects:
            if isinstance(eff, (Assign, SetAdd, SetRemove)):
                self._write(eff, env, d, others)
            elif isinstance(eff, IfEff):
                self._cond(eff.cond, env, d.reads)
                self._effects(eff.then, env, d, others)
                self._effects(eff.otherwise, env, d, others)
            elif isinstance(eff, ForallEff):
                env2 = {**env, eff.var: frozenset(self.w.objects_of(eff.type))}
                self._cond(eff.filter, env2, d.reads)
                self._effects(eff.body, env2, d, others)
            else:
                raise _Opaque()

    def _write(self, eff, env, d: _Direct, others: tuple) -> None:
        w = self.w
        target: AttrRef = eff.target
        bases = self._term(target.base, env, d.reads)
        agents = self._agents(target, env, d.reads)
        attrs = self._attrs(target.attr, env, d.reads)
        self._term(eff.value, self._each_attribute(target, bases, env), d.reads)
        for e in self._entities(bases):
            names = w.attrs[e] if attrs is TOP or None in attrs else \
                [a for a in attrs if isinstance(a, str)]
            for a in names:
                if (e, a) not in w.attr_index:
                    continue
                for x in agents:
                    if x is None:                   # myself's state and the participants'
                        d.writes.add((None, e, a))
                        if w.myself is not None:
                            d.writes.update((p, e, a) for p in others)
                    else:
                        d.writes.add((x, e, a))

    def _each_attribute(self, target: AttrRef, bases, env) -> dict:
        """The environment for a write's right-hand side: an Attribute variable in the target
        may also name each attribute of the entity (bound to NULL, the effect applies once per
        attribute with the variable bound to it, S16)."""
        if not isinstance(target.attr, Var) or target.attr.name not in env:
            return env
        names = {AttrName(a) for e in self._entities(bases) for a in self.w.attrs[e]}
        return {**env, target.attr.name: env[target.attr.name] | names}

    def _entities(self, vals) -> tuple:
        w = self.w
        if vals is TOP:
            return tuple(w.obj_type)
        return tuple(v for v in vals if isinstance(v, str) and v in w.obj_type)

    def _agents(self, ref: AttrRef, env, reads: set) -> tuple:
        """The agent keys a reference may address: None for myself's state, else an agent."""
        w = self.w
        if ref.agent is None:
            return (None,)
        vals = self._term(ref.agent, env, reads)
        if w.myself is None:
            return (None,)                                   # S3: one shared state
        cands = w.agents if vals is TOP else tuple(v for v in vals if v in w.agent_set)
        return tuple(dict.fromkeys(None if x == w.myself else x for x in cands))

    def _attrs(self, attr, env, reads: set):
        """Attribute names a reference may address: a tuple (None: every attribute, for an
        Attribute variable bound to NULL) or TOP."""
        if isinstance(attr, str):
            return (attr,)
        vals = self._term(attr, env, reads)
        if vals is TOP:
            return TOP
        out = []
        for v in vals:
            if isinstance(v, AttrName):
                out.append(v.name)
            elif v is None:
                out.append(None)
        return tuple(out)

    def _term(self, t, env, reads: set):
        """The values a term may take (a frozenset, or TOP), adding what it may read."""
        tt = type(t)
        if tt is AttrRef:
            return self._ref(t, env, reads)
        values = self._plain_values(t, env)
        if values is not None:
            return values
        if tt is Size:
            self._ref(t.ref, env, reads)
            return TOP
        if tt is BinOp:
            self._term(t.left, env, reads)
            self._term(t.right, env, reads)
            return TOP
        if tt is Call:
            return TOP
        raise _Opaque()

    def _ref(self, ref: AttrRef, env, reads: set):
        w = self.w
        bases = self._term(ref.base, env, reads)
        agents = self._agents(ref, env, reads)
        attrs = self._attrs(ref.attr, env, reads)
        values: set = set()
        top = False
        for e in self._entities(bases):
            names = w.attrs[e] if attrs is TOP else [a for a in attrs if isinstance(a, str)]
            for a in names:
                if (e, a) not in w.attr_index:
                    continue
                for x in agents:
                    reads.add((x, e, a))
                vt = self._value_type(e, a)
                if vt is TOP:
                    top = True
                else:
                    values |= vt
        return TOP if top else frozenset(values)

    def _value_type(self, e: str, a: str):
        """The values (e, a) may hold: objects of its type, NULL, unknown, known; TOP for a
        primitive type."""
        hit = self._types.get((e, a))
        if hit is None:
            w = self.w
            attr = w.domain.attribute(w.obj_type[e], a)
            if attr is None or attr.value_type in ("string", "bool", "int", "number"):
                hit = TOP
            else:
                vt = attr.value_type
                objs = w.objects_of(vt) if vt != ENTITY else tuple(w.obj_type)
                hit = frozenset(objs) | {None, UNKNOWN, KNOWN}
            self._types[(e, a)] = hit
        return hit

    def _cond(self, c, env, reads: set) -> None:
        tc = type(c)
        if tc is And:
            for i in c.items:
                self._cond(i, env, reads)
        elif tc is Compare:
            self._term(c.left, env, reads)
            self._term(c.right, env, reads)
        elif tc is Or:
            for i in c.items:
                self._cond(i, env, reads)
        elif tc is Not:
            self._cond(c.item, env, reads)
        elif tc is Member:
            self._term(c.elem, env, reads)
            self._term(c.set_ref, env, reads)
        elif tc is Quant:
            env2 = {**env, c.var: frozenset(self.w.objects_of(c.type))}
            self._cond(c.filter, env2, reads)
            self._cond(c.body, env2, reads)
        else:
            raise _Opaque()

    # ----------------------------------------------------------------- questions

    def maybe_unknown(self) -> frozenset:
        """Myself's state variables (E, a) that may be UNKNOWN to myself on some branch:
        unknown initially, or written by an action of the problem's ground network with a
        value that may be unknown (`unknown` itself, another agent's belief, or a variable
        of this set), to a fixpoint. A network that cannot be analysed: every variable."""
        if self._maybe_unknown is not None:
            return self._maybe_unknown
        from .world import initial_state
        w = self.w
        state = initial_state(w)
        unknown = {v for v, x in state.maps[w.self_key].items() if x is UNKNOWN}
        copies = self._copies()
        if copies is None:
            unknown = set(state.maps[w.self_key])
        else:
            changed = True
            while changed:
                changed = False
                for target, sources, lit in copies:
                    if target in unknown:
                        continue
                    if lit or any(s[0] is not None or (s[1], s[2]) in unknown for s in sources):
                        unknown.add(target)
                        changed = True
        self._maybe_unknown = frozenset(unknown)
        return self._maybe_unknown

    def _copies(self) -> Optional[list]:
        """Every write of myself's state by an action of the problem's network, as (target
        (E, a), the variables its value may be copied from, whether it may be `unknown`
        itself); None when the network cannot be analysed."""
        w = self.w
        problem = w.domain.problem
        roots = []
        for s in (problem.tasks if problem is not None else ()):
            try:
                vals = [sorted(self._simple_term(t, {}), key=repr) for t in s.args]
            except _Opaque:
                return None
            roots.extend((s.task, tuple(c)) for c in itertools.product(*vals))
        seen = set(roots)
        todo = list(roots)
        actions = set()
        while todo:
            t = todo.pop()
            try:
                d = self.direct(t)
            except _Opaque:
                return None
            if d is None:
                return None
            actions |= d.acts
            for c in d.children:
                if c not in seen:
                    seen.add(c)
                    todo.append(c)
        out: list = []
        for name, args in actions:
            action = w.actions[name]
            self._copies_of(action, args, out)
        return out

    def _copies_of(self, action, args, out: list) -> None:
        from .effects import implicit_comm_effect
        env = {p.name: frozenset((v,)) for p, v in zip(action.params, args)}
        effects = tuple(action.effects)
        if action.is_comm:
            effects = (implicit_comm_effect(action),) + effects

        def walk(effs, env) -> None:
            for eff in effs:
                if isinstance(eff, (Assign, SetAdd, SetRemove)):
                    scratch: set = set()
                    agents = self._agents(eff.target, env, scratch)
                    if None not in agents:
                        continue                # only another agent's belief is written
                    bases = self._term(eff.target.base, env, scratch)
                    attrs = self._attrs(eff.target.attr, env, scratch)
                    sources: set = set()
                    lit = False
                    if type(eff.value) is AttrRef:
                        self._ref(eff.value, self._each_attribute(eff.target, bases, env),
                                  sources)
                        # only the last link is copied; its base's reads are in `sources`
                        # too, which only makes the test more cautious
                    elif type(eff.value) is BeliefLit:
                        lit = eff.value.value is UNKNOWN
                    elif type(eff.value) is Var:
                        lit = any(v is UNKNOWN for v in env.get(eff.value.name, ()))
                    for e in self._entities(bases):
                        names = self.w.attrs[e] if attrs is TOP or None in attrs else \
                            [a for a in attrs if isinstance(a, str)]
                        for a in names:
                            if (e, a) in self.w.attr_index:
                                out.append(((e, a), frozenset(sources), lit))
                elif isinstance(eff, IfEff):
                    walk(eff.then, env)
                    walk(eff.otherwise, env)
                elif isinstance(eff, ForallEff):
                    walk(eff.body, {**env, eff.var: frozenset(self.w.objects_of(eff.type))})
        walk(effects, env)


def _may_match(step, act: tuple) -> bool:
    """Can the ground action `act` match this step of a sequence pattern (S22: same name and
    arity, constants equal; pattern variables can bind to anything)?"""
    name, args = act
    if step.action != name or len(step.args) != len(args):
        return False
    for term, value in zip(step.args, args):
        if isinstance(term, ObjRef) and value != term.name:
            return False            # other constants (literals, myself) are taken to match
    return True
