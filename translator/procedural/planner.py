"""The procedural reference planner's search: HATP's `Tree_develop` (the paper's section 4.3.3),
explored over *every* branch (alternatives, binding candidates, linearizations of unordered
siblings) with branch and bound on the lexicographic objective, so that the plan returned is
the true optimum within the bounds (docs/semantics.md S10-S18). `solve(domain, options)`
plans once.

Readings chosen where docs/semantics.md leaves room (each is marked in the code):
  * S15: the consistency check runs before the preconditions are tested (as Tree_develop).
  * S17: a compound task deeper than max_depth fails before its goal is evaluated; only
    compound tasks count for the depth. A question is not limited by max_steps.
  * A reference to an attribute the entity's type does not have is an input error.
  * An inserted communication action is labelled with its Table 1 type; a commAction used as
    a task with the first type it is mapped to (None if unmapped).

The search explores one branch per distinct ground decomposition (two bindings or
alternatives giving the same ground subtasks in the same order give the same plans; the first
is kept, as a tie would be) and prunes with lower bounds that only grow along a branch: cost
so far plus the cost of the pending primitive tasks and a static minimum for the pending
compound tasks (bounds.py), undesirable states and sequences so far, intricate links so far,
wasted time so far (appending an action never moves an earlier one); effort balancing
counts 0. Where no branch can end with a question, a node whose search found no plan and cut
nothing by the bound is a dead end: the same state and task list (and named interchangeable
objects) with no more actions left is not searched again; where the objective is the
actions' cost alone, neither is one searched at a cost no higher (Planner.search,
docs/architecture.md). Once the reduction (linearize.py) has found commuting subtasks, a dead
end's state is the part of it the tasks left can read or write.
"""

from __future__ import annotations

import functools
import itertools
import sys
import time
from dataclasses import dataclass
from typing import Any, Iterator, Optional, Union

from ..costs import CostEvaluator
from ..errors import HatpError
from ..model import KNOWN, NOPOS, UNKNOWN, Action, And, AttrName, Domain, Method, Value
from ..options import PlanOptions
from ..plan import PlanResult, Reason
from ..presentation.output import num as show_number, objective_text
from ..progress import Progress
from .bounds import DomainBounds
from .effects import Executor
from .evaluation import NO_KNOWER, Asked, Evaluation, NoKnower, question_for
from .linearize import Linearizer, Stop
from .result import Best, BestQuestion, build_plan, build_question
from .scorer import Prefix, Scorer, Step
from .values import Number, same
from .world import State, World, initial_state

@dataclass(frozen=True)
class Pending:
    """A task of the task list."""
    uid: int
    parent: Optional[int]
    name: str
    args: tuple[Value, ...]
    depth: int
    pos: Any = NOPOS

    @functools.cached_property
    def key(self) -> tuple:
        """What the search below depends on (Planner.dead_key), made once."""
        return (self.name, self.args, self.depth)


# the dead ends remembered at most (Planner.search): 1 to 2 kB each (Satellite p04: 82 state
# variables, lists of about 60 tasks)
DEAD_ENDS_KEPT = 1_000_000
INF = float("inf")


class Planner:
    """One search of a domain's problem: `Planner(domain, options).run()`."""

    def __init__(self, domain: Domain, options: PlanOptions):
        self.w = World(domain)
        self.options = options
        self.costs = CostEvaluator(domain)
        self.exe = Executor(self.w)
        self.scorer = Scorer(self.w, options)
        self.best: Optional[Best] = None
        self.best_question: Optional[BestQuestion] = None
        self.nodes = 0
        self.timed_out = False
        self._uid = itertools.count(1)
        self._cost_cache: dict = {}
        self._dur_cache: dict = {}
        self.deadline = (time.monotonic() + options.time_limit
                         if options.time_limit is not None else None)
        # each better plan on stderr (always with --time-limit: the anytime mode's report),
        # and a line now and then while none comes (translator/progress.py)
        self.progress = Progress("procedural", options.progress)
        bounds = DomainBounds(self.w, options, self.cost)
        self.min_actions, self.min_cost, copies_unknown = bounds.static_bounds()
        self.questions_possible = bounds.questions_possible(copies_unknown)
        # interchangeable objects (Domain.interchangeable): each class member -> the one
        # before it; a binding may give a subtask a member only once that one is named
        self.before = domain.predecessors() if options.symmetry else {}
        self.members = frozenset(self.before) | frozenset(self.before.values())
        # dead ends: (state, task list, objects named) -> (actions left, cost so far) of a
        # search of the node that found nothing better than the best plan (search()). Only
        # where a branch's future depends on nothing else: without questions
        self.dead: Optional[dict] = None if self.questions_possible else {}
        self.additive = not self.scorer.rules     # the objective: the actions' cost alone
        self.state_sizes: dict[str, int] = {}     # variables per agent key (run(), State.key)
        self.dead_hits = 0
        self.completions = 0      # complete() calls
        self.bound_cuts = 0       # branches cut by the objective's bound (pruned())
        # the orders of task lists, with the partial-order reduction (options.reduction):
        # `orders.reducing` once two subtasks commute (then dead ends are keyed on what the
        # tasks left touch)
        self.orders = Linearizer(self.w, options, self.scorer.rules, self.questions_possible,
                                 self.members, self.deadline)
        self._relevant: dict = {}

    # ----------------------------------------------------------------- helpers

    def cost(self, action: Action, args: tuple) -> Number:
        key = (action.name, args)
        if key not in self._cost_cache:
            self._cost_cache[key] = self.costs.cost(action, args)
        return self._cost_cache[key]

    def duration(self, action: Action, args: tuple) -> tuple[Number, Number]:
        key = (action.name, args)
        if key not in self._dur_cache:
            self._dur_cache[key] = self.costs.duration(action, args)
        return self._dur_cache[key]

    def ask(self, cond: And, env: dict, state: State, participants: tuple[str, ...] = ()
            ) -> Union[bool, Asked, NoKnower]:
        """Evaluate a condition myself evaluates (S10 applies): its truth, or the question."""
        ev = Evaluation(self.w, state)
        holds = ev.cond(cond, env)
        q = question_for(self.w, state, ev.reads, participants)
        return holds if q is None else q

    def holds(self, cond: Optional[And], env: dict, state: State) -> bool:
        """Evaluate a condition that never asks (S10: social rules, communication actions,
        the problem goal)."""
        return cond is None or Evaluation(self.w, state).cond(cond, env)


    def _objective_text(self, objective: tuple) -> str:
        return objective_text(zip(self.scorer.priorities, objective))

    def _best_text(self) -> str:
        if self.best is not None:
            return f"best plan objective {self._objective_text(self.best.objective)}"
        if self.best_question is not None:
            return f"best a question of cost {show_number(self.best_question.cost)}"
        return "no plan yet"

    def new_uid(self) -> int:
        return next(self._uid)

    def tick(self) -> None:
        self.nodes += 1
        if not self.nodes & 1023 and self.progress.quiet_for_long():
            self.progress.say(f"still searching: {self.nodes} nodes, {self._best_text()}")
        if self.deadline is not None and time.monotonic() > self.deadline:
            self.timed_out = True
            raise Stop()

    # ----------------------------------------------------------------- the driver

    def run(self) -> PlanResult:
        t0 = time.monotonic()
        w = self.w
        problem = w.domain.problem
        tasks = problem.tasks if problem is not None else ()
        state = initial_state(w)
        self.state_sizes = {a: len(m) for a, m in state.maps.items()}
        old_limit = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old_limit, 20000))
        stopped = False
        try:
            for order in self.orders.linearize(tasks, {}, state):                      # S13
                roots = tuple(Pending(self.new_uid(), None, s.task, args, 1, s.pos)
                              for s, args in order)
                self.search(roots, state, self.scorer.empty())
        except Stop:
            stopped = True
        finally:
            sys.setrecursionlimit(old_limit)
        optimal = not stopped
        stats = {"solve_s": round(time.monotonic() - t0, 6), "nodes": self.nodes,
                 "dead_ends_kept": len(self.dead or ()), "dead_ends_reused": self.dead_hits}
        if self.best is not None:
            return build_plan(self, self.best, optimal, stats)
        if self.best_question is not None:
            return build_question(self, self.best_question, optimal, stats)
        return PlanResult(report="NO_PLAN", planner="procedural", optimal=optimal, stats=stats)

    # ----------------------------------------------------------------- one node

    def search(self, tasks: tuple[Pending, ...], state: State, prefix: Prefix) -> None:
        self.tick()
        if self.pruned(tasks, prefix):
            return
        if self.dead is None or not tasks:
            self.expand(tasks, state, prefix)
            return
        # A dead end: what follows a node depends only on the state, the task list (with
        # each task's depth, S17), the actions left under max_steps and, with interchangeable
        # objects, which of them are named. A node whose search found no plan (none
        # completed, none cut by the bound, so it was exhausted) has none with as many actions
        # left or fewer: it is not searched again. Where the objective is the actions' cost
        # alone, a node searched at cost c also bounds what follows it: every completion
        # was found or cut against a best plan no better than the best B now, so it costs at
        # least B - c; reached again at a cost c' >= c, nothing after it beats B. Skipping
        # such a subtree changes neither the first plan found nor the optimum (complete()
        # keeps the first of equal plans), only the nodes visited.
        # (the key is made only when there is something to look up or to keep: with social
        # rules nearly every node cuts by the bound, and then none is ever kept)
        left = self.options.max_steps - len(prefix.steps)
        key = None
        if self.dead:
            key = self.dead_key(tasks, state, prefix)
            seen = self.dead.get(key)
            if seen is not None and seen[0] >= left and prefix.cost >= seen[1]:
                self.dead_hits += 1
                return
        marks = (self.completions, self.bound_cuts)
        self.expand(tasks, state, prefix)
        if (self.completions, self.bound_cuts) == marks:
            entry = (left, -INF)
        elif self.additive:
            entry = (left, prefix.cost)
        else:
            return
        if key is None:
            key = self.dead_key(tasks, state, prefix)
        seen = self.dead.get(key)
        if seen is None and len(self.dead) < DEAD_ENDS_KEPT or \
                seen is not None and entry[0] >= seen[0] and entry[1] <= seen[1]:
            self.dead[key] = entry

    def dead_key(self, tasks: tuple[Pending, ...], state: State, prefix: Prefix) -> tuple:
        """What the search below a node depends on (search()). Once the reduction has
        found subtasks that commute, the state is projected onto the variables the tasks left (and the
        problem's goal) may read or write (commute.py, Summary): the other variables
        change nothing below the node, so tasks that commute are not searched again for each
        way the tasks before them were done."""
        names = tuple(t.key for t in tasks)
        relevant = self.relevant(names) if self.orders.reducing else None
        if relevant is None:
            key = (state.key(self.state_sizes), names)
        else:
            maps = state.maps
            key = (tuple(maps[k][ea] for k, ea in relevant), names)
        if self.before:
            key += (self.named(tasks[0], tasks[1:], prefix) & self.members,)
        return key

    def relevant(self, names: tuple) -> Optional[tuple]:
        """The state variables (agent key, (E, a)) the tasks `names` (Pending.key) and the
        problem's goal may read or write, in a fixed order; None when one of the tasks
        cannot be analysed. Memoised per task list."""
        cache = self._relevant
        if names in cache:
            return cache[names]
        out: Optional[tuple] = None
        variables: set = set()
        goal = self.w.domain.problem.goal if self.w.domain.problem else None
        for name, args, _ in names:
            s = self.orders.commute.summary((name, args))
            if s is None:
                break
            variables |= s.reads | s.writes
        else:
            if goal is not None:
                variables |= self.orders.commute.condition_reads(goal)
            key = self.w.self_key
            out = tuple(sorted(((key if x is None else x), (e, a)) for x, e, a in variables))
        cache[names] = out
        return out

    def expand(self, tasks: tuple[Pending, ...], state: State, prefix: Prefix) -> None:
        """One node: the goal at the end, or the front task's decomposition or execution."""
        if not tasks:                                                          # S18
            goal = self.w.domain.problem.goal if self.w.domain.problem else None
            if self.holds(goal, {}, state):
                self.complete(prefix)
            return
        t, rest = tasks[0], tasks[1:]
        if t.name in self.w.methods:
            self.decompose(t, rest, state, prefix)
        elif t.name in self.w.actions:
            self.primitive(t, rest, state, prefix)
        else:
            raise HatpError(t.pos, f"unknown task '{t.name}'")

    def pruned(self, tasks: tuple[Pending, ...], prefix: Prefix) -> bool:
        """Branch and bound, with bounds that are valid for every completion of the branch."""
        if self.best is None and self.questions_possible:
            return False        # a branch that cannot complete may still end with a question
        need = sum(self.min_actions.get(t.name, 1) if t.name in self.w.methods else 1
                   for t in tasks)
        if len(prefix.steps) + need > self.options.max_steps:                    # S17
            return True
        if self.best is None:
            return False
        if self.scorer.bound(prefix, self.pending_cost(tasks)) >= self.best.objective:
            self.bound_cuts += 1
            return True
        return False

    def pending_cost(self, tasks: tuple[Pending, ...]) -> Number:
        """A lower bound on the cost of the tasks still in the list: each primitive task will
        be an action (costs are functions of the arguments, S24; one that cannot be evaluated
        counts 0 here, since the action may never be reached), each compound task at least
        its `min_cost`."""
        total: Number = 0
        for t in tasks:
            action = self.w.actions.get(t.name)
            if action is not None and len(t.args) == len(action.params):
                try:
                    total += self.cost(action, t.args)
                except HatpError:
                    pass
            elif t.name in self.min_cost:
                total += self.min_cost[t.name]
        return total

    def complete(self, prefix: Prefix) -> None:
        self.completions += 1
        objective, penalties = self.scorer.final(prefix)
        if self.best is None or objective < self.best.objective:
            self.best = Best(objective, penalties, prefix)
            self.progress.say(f"better plan, objective {self._objective_text(objective)} "
                              f"after {self.nodes} nodes",
                              always=self.options.time_limit is not None)
        if self.options.first:
            raise Stop()

    def offer_question(self, state: State, asked: Asked, task: tuple) -> None:
        """S11: the question plan, if the question action is mapped and applicable. task: the
        (name, args) of the task whose condition reads the variable, for the reason."""
        w = self.w
        name = w.domain.comm_action("question")
        if name is None:
            return
        action = self.comm_action_named(name, "question")
        args = (w.myself, asked.agent, asked.entity, AttrName(asked.attr))
        env = {p.name: v for p, v in zip(action.params, args)}
        if not self.holds(action.preconditions, env, state):
            return
        cost = self.cost(action, args)
        if self.best_question is None or cost < self.best_question.cost:
            self.best_question = BestQuestion(cost, action, args, asked, task)
            if self.best is None:
                self.progress.say(f"better question, cost {show_number(cost)} after {self.nodes} "
                                  f"nodes", always=self.options.time_limit is not None)

    def comm_action_named(self, name: str, kind: str) -> Action:
        action = self.w.actions.get(name)
        if action is None or not action.is_comm or len(action.params) < 4:
            raise HatpError(self.w.domain.pos,
                            f"beliefManagement {kind}: '{name}' is not a communication action "
                            "with parameters (Agent, Agent, Entity, Attribute)")
        return action

    # ----------------------------------------------------------------- compound tasks (S14)

    def decompose(self, t: Pending, rest: tuple, state: State, prefix: Prefix) -> None:
        m: Method = self.w.methods[t.name]
        if len(t.args) != len(m.params):
            raise HatpError(t.pos, f"'{t.name}' takes {len(m.params)} arguments, "
                                   f"got {len(t.args)}")
        if t.depth > self.options.depth_bound:                                   # S17
            return
        env = {p.name: v for p, v in zip(m.params, t.args)}
        if m.goal is not None:
            r = self.ask(m.goal, env, state)
            if isinstance(r, Asked):
                self.offer_question(state, r, (t.name, t.args))
                return
            if r is NO_KNOWER:
                return
            if r:
                event = ("C", t.uid, t.parent, t.name, t.args, None, None)
                self.search(rest, state, self.scorer.compound(prefix, event))
                return
        # Two branches giving the same ground subtasks in the same order are the same branch
        # but for the alternative's index: the first found is kept (a later one could only tie),
        # e.g. with a SELECT whose variable the subtasks do not use.
        seen: set = set()
        for i, alt in enumerate(m.alternatives):
            r = self.ask(alt.preconditions, env, state)
            if isinstance(r, Asked):
                self.offer_question(state, r, (t.name, t.args))
                continue
            if r is not True:
                continue
            event = ("C", t.uid, t.parent, t.name, t.args, i, alt.name)
            after = self.scorer.compound(prefix, event)
            named = self.named(t, rest, prefix) if self.before and alt.bindings else None
            for env2 in self.bind(alt.bindings, env, state, named, alt.subtask_vars,
                                   (t.name, t.args)):
                for order in self.orders.linearize(alt.subtasks, env2, state):
                    key = tuple((s.task, args) for s, args in order)
                    if key in seen:
                        continue
                    seen.add(key)
                    children = tuple(Pending(self.new_uid(), t.uid, s.task, args, t.depth + 1,
                                             s.pos)
                                     for s, args in order)
                    self.search(children + rest, state, after)

    def named(self, t: Pending, rest: tuple, prefix: Prefix) -> frozenset:
        """The objects named by a task put on the list so far on this branch: the tasks
        still on it and those done (compound events and steps)."""
        out = set(t.args)
        for p in rest:
            out.update(p.args)
        for e in prefix.events:
            out.update(e[4] if e[0] == "C" else prefix.steps[e[1]].args)
        return frozenset(a for a in out if isinstance(a, str))

    def bind(self, bindings: tuple, env: dict, state: State, named: Optional[frozenset] = None,
             svars: frozenset = frozenset(), task: tuple = ()) -> Iterator[dict]:
        """S14.2: every way of binding the variables, in order. With `named` (interchangeable
        objects): a SELECT giving a subtask a class member whose predecessor is not yet named
        is no branch; a member it gives is named for the later bindings."""
        if not bindings:
            yield env
            return
        b, rest = bindings[0], bindings[1:]
        candidates = self.w.objects_of(b.type)
        if b.mode == "select":
            gives = named is not None and b.var in svars
            for o in candidates:
                if gives and o in self.before and self.before[o] not in named:
                    continue
                env2 = {**env, b.var: o}
                r = self.ask(b.filter, env2, state)
                if isinstance(r, Asked):
                    self.offer_question(state, r, task)  # ends only this candidate's branch
                elif r is True:
                    yield from self.bind(rest, env2, state, named | {o} if gives else named, svars,
                                         task)
            return
        if b.mode == "selectordered":
            if b.order_fn is None:
                raise HatpError(b.pos, "SELECTORDERED needs an order function")
            keys = {o: self.costs.order_key(b.order_fn, {**env, b.var: o}) for o in candidates}
            candidates = tuple(sorted(candidates, key=lambda o: keys[o],
                                      reverse=(b.order_dir == ">")))   # stable for ties
        elif b.mode != "selectonce":
            raise HatpError(b.pos, f"unknown binding mode '{b.mode}'")
        for o in candidates:
            env2 = {**env, b.var: o}
            r = self.ask(b.filter, env2, state)
            if isinstance(r, Asked):
                self.offer_question(state, r, task)     # ends the branch
                return
            if r is NO_KNOWER:
                return
            if r:
                yield from self.bind(rest, env2, state, named, svars, task)
                return

    # ----------------------------------------------------------------- primitive tasks (S15)

    def primitive(self, t: Pending, rest: tuple, state: State, prefix: Prefix) -> None:
        w = self.w
        action: Action = w.actions[t.name]
        if len(t.args) != len(action.params):
            raise HatpError(t.pos, f"'{t.name}' takes {len(action.params)} arguments, "
                                   f"got {len(t.args)}")
        env = {p.name: v for p, v in zip(action.params, t.args)}
        participants = w.participants(action, t.args)
        belief = w.myself is not None and not action.is_comm
        while True:
            pre = Evaluation(w, state)               # the preconditions, once per state
            holds = pre.cond(action.preconditions, env)
            if belief:
                q = question_for(w, state, pre.reads, participants)              # S15.1
                if isinstance(q, Asked):
                    self.offer_question(state, q, (t.name, t.args))
                    return
                if q is NO_KNOWER:
                    return
                need = self.inconsistency(pre.reads, state, participants)        # S15.2
                if need is not None:
                    step_state = self.communicate(need, t, state, prefix)
                    if step_state is None:
                        return
                    state, prefix = step_state
                    self.tick()
                    if self.pruned((t,) + rest, prefix):
                        return
                    continue
            if not holds:                                                        # S15.3
                return
            r = self.exe.run(action, t.args, state, asking=belief, pre=pre)
            if isinstance(r, Asked):
                self.offer_question(state, r, (t.name, t.args))
                return
            if r is NO_KNOWER:
                return
            if len(prefix.steps) + 1 > self.options.max_steps:                   # S17
                return
            new_state, reads, writes = r
            step = Step(t.uid, t.parent, action, t.args, participants,
                        self.kind_of(action), self.cost(action, t.args),
                        self.duration(action, t.args), reads, writes)
            self.search(rest, new_state, self.scorer.append(prefix, step, new_state))
            return

    def kind_of(self, action: Action) -> Optional[str]:
        if not action.is_comm:
            return None
        return next((k for k, n in self.w.domain.belief_management if n == action.name), None)

    def inconsistency(self, reads: set, state: State, participants: tuple[str, ...]
                      ) -> Optional[tuple]:
        """S15.2: the first participant and variable (of those the preconditions read) whose
        belief differs from myself's: (kind, P, E, attribute or None for the whole entity,
        the attribute read)."""
        w = self.w
        variables = sorted(reads, key=w.state_var_key)
        for p in participants:
            if p == w.myself:
                continue
            for e, a in variables:
                theirs = state.get(p, e, a)
                if theirs == KNOWN:
                    continue
                if theirs == UNKNOWN:
                    whole = all(state.get(p, e, x) == UNKNOWN for x in w.attrs[e])
                    return ("information", p, e, None if whole else a, a)
                if not same(theirs, state.get(w.myself, e, a)):
                    return ("contradiction", p, e, a, a)
        return None

    def communicate(self, need: tuple, t: Pending, state: State, prefix: Prefix
                    ) -> Optional[tuple[State, Prefix]]:
        """Insert and execute one communication action before t (S15.2, S16)."""
        w = self.w
        kind, p, e, a, read = need
        name = w.domain.comm_action(kind)
        if name is None:
            return None                       # S15: the type is not mapped: no plan
        action = self.comm_action_named(name, kind)
        args = (w.myself, p, e, None if a is None else AttrName(a))
        env = {q.name: v for q, v in zip(action.params, args)}
        if not self.holds(action.preconditions, env, state):
            return None
        if len(prefix.steps) + 1 > self.options.max_steps:                       # S17
            return None
        new_state, reads, writes = self.exe.run(action, args, state, asking=False)
        step = Step(self.new_uid(), t.parent, action, args, w.participants(action, args),
                    kind, self.cost(action, args), self.duration(action, args), reads, writes,
                    self.reason_for(need, t, state))
        return new_state, self.scorer.append(prefix, step, new_state)

    def reason_for(self, need: tuple, t: Pending, state: State) -> Reason:
        """Why the communication action `need` (inconsistency()) goes before t, in the state
        before it (docs/output.md, "reason"); its action id is set when the plan is built."""
        kind, p, e, a, read = need
        me = self.w.myself
        return Reason(case=kind, action=None, action_name=t.name, action_parameters=tuple(t.args),
                      agent=p, entity=e, attribute=read, robot_value=state.get(me, e, read),
                      belief=UNKNOWN if kind == "information" else state.get(p, e, read),
                      whole_entity=a is None)


def solve(domain: Domain, options: Optional[PlanOptions] = None) -> PlanResult:
    """Plan for the domain's problem: the optimal plan, a question, or NO_PLAN."""
    return Planner(domain, options or PlanOptions()).run()
