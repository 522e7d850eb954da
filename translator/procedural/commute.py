"""Which sibling subtasks commute: the procedural planner's independence analysis. This module
holds the pair test, the summaries of whole networks and the questions; the ground network
is expanded by expansion.py, terms and effects evaluated abstractly by abstract.py.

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
ground network larger than expansion.GROUND_LIMIT) commute with nothing.

Two ground tasks a and b commute when (docs/semantics.md):
  W(a) ∩ (R(b) ∪ W(b)) = ∅ and W(b) ∩ R(a) = ∅, neither may ask a question, and no active
  social rule can see their order: an undesirableState whose condition reads nothing in
  W(a) ∪ W(b); an undesirableSequence none of whose steps any action of a or b can match;
  while a wastedTime rule is on, no agent takes part in actions of both; effortBalancing and
  intricateLinks never see the order of commuting tasks. With interchangeable objects
  (Domain.interchangeable) a task whose bindings can name a class member commutes with
  nothing: which members are already named depends on the order (Planner.bind).
The caller (Linearizer.linearize) also requires that no `>` ordering relates the two.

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
from typing import Optional

from ..model import (UNKNOWN, Assign, AttrName, AttrRef, BeliefLit, EffortBalancing, ForallEff,
                    IfEff, IntricateLinks, ObjRef, SetAdd, SetRemove, UndesirableSequence,
                    UndesirableState, Var, WastedTime)
from .abstract import TOP, AbstractEvaluator, Direct, Opaque
from .expansion import GroundNetwork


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
        self.abstract = AbstractEvaluator(w)
        self.network = GroundNetwork(w, members, self.abstract)
        self._summary: dict[tuple, Optional[Summary]] = {}
        self._pair: dict[tuple, bool] = {}
        self._maybe_unknown: Optional[frozenset] = None
        self._state_reads: dict[int, frozenset] = {}
        self._asks: dict[tuple, bool] = {}
        self._question_reads: dict[tuple, frozenset] = {}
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
                            scratch = Direct(set(), set(), set(), set(), set())
                            self.network.action(qa, (w.myself, other, e, AttrName(a)), scratch)
                            out |= scratch.reads
            hit = self._question_reads[task] = frozenset(out)
        return hit

    def condition_reads(self, cond) -> frozenset:
        """Every variable a condition without free variables (the problem's goal) may read;
        a condition that cannot be analysed reads every variable."""
        reads: set = set()
        try:
            self.abstract.cond(cond, {}, reads)
        except Opaque:
            w = self.w
            reads = {(None if k == w.self_key else k, e, a)
                     for k, m in self.network.initial().maps.items() for e, a in m}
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
        if not self.network.exhausted:
            try:
                result = self._summarise(task)
            except Opaque:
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
            d = self.network.direct(t)
            if d is None:
                raise Opaque()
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
                vals = [sorted(self.abstract.simple_term(t, {}), key=repr) for t in s.args]
            except Opaque:
                return None
            roots.extend((s.task, tuple(c)) for c in itertools.product(*vals))
        seen = set(roots)
        todo = list(roots)
        actions = set()
        while todo:
            t = todo.pop()
            try:
                d = self.network.direct(t)
            except Opaque:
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
                    agents = self.abstract.agents(eff.target, env, scratch)
                    if None not in agents:
                        continue                # only another agent's belief is written
                    bases = self.abstract.term(eff.target.base, env, scratch)
                    attrs = self.abstract.attrs(eff.target.attr, env, scratch)
                    sources: set = set()
                    lit = False
                    if type(eff.value) is AttrRef:
                        self.abstract.ref(eff.value, self.abstract.each_attribute(eff.target, bases, env),
                                  sources)
                        # only the last link is copied; its base's reads are in `sources`
                        # too, which only makes the test more cautious
                    elif type(eff.value) is BeliefLit:
                        lit = eff.value.value is UNKNOWN
                    elif type(eff.value) is Var:
                        lit = any(v is UNKNOWN for v in env.get(eff.value.name, ()))
                    for e in self.abstract.entities(bases):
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
