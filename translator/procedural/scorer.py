"""The plan built so far on a branch and its objective (docs/semantics.md S19-S22): `Step` (one
action with what it reads and writes), `Prefix` (the steps, their schedule, causal links and the
social rules' values so far) and `Scorer`, which appends a step and scores the lexicographic
objective incrementally.

Appending an action never moves an earlier one or changes its links, so each field of a
Prefix is computed once, when its action is appended, and every partial value is a lower bound
of the complete plan's (undesirable states and sequences, intricate links and wasted time only
grow); effort balancing counts 0 until the plan is complete (`Scorer.final`)."""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Optional

from ..errors import HatpError
from ..model import (NOPOS, Action, EffortBalancing, IntricateLinks, Lit, Myself, ObjRef,
                    UndesirableSequence, UndesirableState, Value, Var, WastedTime)
from ..options import PlanOptions
from ..plan import Reason
from .evaluation import Evaluation
from .values import Number, num, same
from .world import State, World

@dataclass(frozen=True)
class Step:
    """One action of the sequential plan, with what it reads and writes (S19)."""
    uid: int
    parent: Optional[int]                  # uid of the compound it belongs to (None: a root)
    action: Action
    args: tuple[Value, ...]
    participants: tuple[str, ...]          # parameter order, duplicates kept (first: actor)
    comm: Optional[str]                    # "information" | "contradiction" | "question" | None
    cost: Number
    duration: tuple[Number, Number]
    reads: frozenset
    writes: frozenset
    reason: Optional[Reason] = None        # an inserted communication action: why (uid unset)

    @property
    def actor(self) -> Optional[str]:
        return self.participants[0] if self.participants else None

    @property
    def agents(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(self.participants))




@dataclass(frozen=True)
class Prefix:
    """The plan built so far on a branch, with its schedule and partial objective.

    Appending an action never changes the schedule or the links of earlier ones, so each field
    is computed once, when its action is appended.
    """
    steps: tuple[Step, ...] = ()
    times: tuple[tuple[Number, Number], ...] = ()          # (begin, end) per step (S21)
    links: tuple[tuple[int, int, frozenset], ...] = ()     # causal links (i, j, variables)
    last_writer: dict = field(default_factory=dict)        # variable -> index of its last writer
    events: tuple = ()              # tree events in processing order: ("C", ...) or ("S", index)
    cost: Number = 0
    partials: tuple = ()            # per active social rule: its value so far (a lower bound)
    agent_time: dict = field(default_factory=dict)         # agent -> (first begin, last end, sum)


class Scorer:
    """Social rules and the lexicographic objective (S22), computed incrementally."""

    def __init__(self, w: World, options: PlanOptions):
        self.w = w
        self.rules = tuple(r for r in w.domain.social_rules
                           if r.name not in options.disabled_rules)
        self.priorities = tuple(sorted({1} | {r.priority for r in self.rules}, reverse=True))
        self.pidx = {p: i for i, p in enumerate(self.priorities)}
        comm_names = {a.name for a in w.domain.actions if a.is_comm}
        # S22: communication actions are skipped unless some pattern step names one
        self.seq_all = {id(r): any(s.action in comm_names for s in r.pattern)
                        for r in self.rules if isinstance(r, UndesirableSequence)}

    def empty(self) -> Prefix:
        return Prefix(partials=tuple(0 for _ in self.rules))

    def compound(self, prefix: Prefix, event: tuple) -> Prefix:
        return dataclasses.replace(prefix, events=prefix.events + (event,))

    def append(self, prefix: Prefix, step: Step, after: State) -> Prefix:
        j = len(prefix.steps)
        link_vars: dict[int, set] = {}
        for v in step.reads:
            i = prefix.last_writer.get(v)
            if i is not None:
                link_vars.setdefault(i, set()).add(v)
        mine = set(step.participants)
        begin: Number = 0
        for i, s in enumerate(prefix.steps):
            if (i in link_vars or mine & set(s.participants)
                    or step.writes & (s.reads | s.writes)):
                begin = max(begin, prefix.times[i][1])
        end = begin + step.duration[1]
        new_links = tuple((i, j, frozenset(vs)) for i, vs in sorted(link_vars.items()))
        last_writer = dict(prefix.last_writer)
        for v in step.writes:
            last_writer[v] = j
        agent_time = dict(prefix.agent_time)
        for a in step.agents:
            if a in agent_time:
                first, _, total = agent_time[a]
                agent_time[a] = (first, end, total + step.duration[1])
            else:
                agent_time[a] = (begin, end, step.duration[1])
        steps = prefix.steps + (step,)
        partials = tuple(self._partial(r, old, steps, new_links, agent_time, after)
                         for r, old in zip(self.rules, prefix.partials))
        return Prefix(steps=steps, times=prefix.times + ((begin, end),),
                      links=prefix.links + new_links, last_writer=last_writer,
                      events=prefix.events + (("S", j),), cost=prefix.cost + step.cost,
                      partials=partials, agent_time=agent_time)

    def _partial(self, rule, old, steps, new_links, agent_time, after: State) -> Number:
        """The rule's value over the prefix `steps` (the newest step last); never decreases
        when an action is appended, except effort balancing, which counts 0 here."""
        if isinstance(rule, UndesirableState):
            holds = Evaluation(self.w, after).cond(rule.cond, {})
            return old + (rule.penalty if holds else 0)
        if isinstance(rule, UndesirableSequence):
            return old + rule.penalty * self._matches_ending(rule, steps)
        if isinstance(rule, IntricateLinks):
            n = sum(1 for i, j, _ in new_links if steps[i].actor != steps[j].actor)
            return old + rule.weight * n
        if isinstance(rule, WastedTime):
            return rule.weight * sum(_idle(agent_time, a) for a in rule.agents)
        return 0            # effortBalancing: can shrink, so it bounds nothing

    def _matches_ending(self, rule: UndesirableSequence, steps: tuple[Step, ...]) -> int:
        """1 if the pattern matches the last actions ending with the newest step, else 0."""
        last = steps[-1]
        if last.action.is_comm and not self.seq_all[id(rule)]:
            return 0
        seq = steps if self.seq_all[id(rule)] else [s for s in steps if not s.action.is_comm]
        k = len(rule.pattern)
        if k == 0 or len(seq) < k:
            return 0
        return 1 if self._match(rule, seq[len(seq) - k:]) else 0

    def _match(self, rule: UndesirableSequence, window) -> bool:
        binding: dict[str, Value] = {}
        for pstep, s in zip(rule.pattern, window):
            if pstep.action != s.action.name or len(pstep.args) != len(s.args):
                return False
            for term, value in zip(pstep.args, s.args):
                if isinstance(term, Var):
                    if term.name in binding:
                        if not same(binding[term.name], value):
                            return False
                    else:
                        binding[term.name] = value
                elif isinstance(term, ObjRef):
                    if value != term.name:
                        return False
                elif isinstance(term, Lit):
                    if not same(term.value, value):
                        return False
                elif isinstance(term, Myself):
                    if value != self.w.myself:
                        return False
                else:
                    raise HatpError(getattr(term, "pos", NOPOS),
                                    "a pattern argument must be a variable or a constant")
        return True

    def bound(self, prefix: Prefix, pending_cost: Number) -> tuple:
        vec = [0] * len(self.priorities)
        vec[self.pidx[1]] += prefix.cost + pending_cost
        for r, v in zip(self.rules, prefix.partials):
            vec[self.pidx[r.priority]] += v
        return tuple(vec)

    def final(self, prefix: Prefix) -> tuple[tuple, dict[str, Number]]:
        vec = [0] * len(self.priorities)
        vec[self.pidx[1]] += prefix.cost
        penalties: dict[str, Number] = {}
        for r, v in zip(self.rules, prefix.partials):
            if isinstance(r, EffortBalancing):
                effort = {a: 0 for a in r.agents}
                for s in prefix.steps:
                    if s.actor in effort:
                        effort[s.actor] += s.cost
                agents = list(dict.fromkeys(r.agents))
                v = r.weight * sum(abs(effort[a] - effort[b])
                                   for a, b in itertools.combinations(agents, 2))
            vec[self.pidx[r.priority]] += v
            penalties[r.name] = num(Fraction(penalties.get(r.name, 0)) + v)
        return tuple(num(Fraction(x)) for x in vec), penalties


def _idle(agent_time: dict, agent: str) -> Number:
    if agent not in agent_time:
        return 0
    first, last, total = agent_time[agent]
    return last - first - total

