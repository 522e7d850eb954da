"""The ground task network beneath a ground task, for the independence analysis (commute.py):
what each ground task (a task name with argument values) does itself, without its
descendants (`Direct`): the variables its conditions read, the reads and writes of the actions
it is (S15, S16, S19, with the communication actions the consistency check may insert), and
its ground children over every alternative and every SELECT candidate.

An alternative or candidate whose condition is false on every branch (`_static_false`: only
myself's values of static attributes, known and unchangeable) is left out. A network that
cannot be analysed (a subtask argument that is not a variable, object, `myself` or literal,
an unknown task, more ground children than CHILDREN_LIMIT for one subtask) gives None; past
GROUND_LIMIT ground tasks `direct` raises Opaque and sets `exhausted` (then the analysis
expands nothing more)."""

from __future__ import annotations

import itertools
from typing import Optional

from ..model import UNKNOWN, Assign, AttrName, AttrRef, ForallEff, IfEff, SetAdd, SetRemove, Var
from .abstract import TOP, AbstractEvaluator, Direct, Opaque

# The ground tasks the analysis expands at most; beyond, nothing commutes (a conservative no).
GROUND_LIMIT = 20_000
# The ground children one subtask may give at most (the product of its binding candidates).
CHILDREN_LIMIT = 2_000


class GroundNetwork:
    """The direct parts of the ground tasks of one planner run, memoised per ground task and
    per ground action. `members`: the interchangeable objects under symmetry breaking (a
    binding that may name one is marked, Direct.names_members)."""

    def __init__(self, w, members: frozenset, abstract: AbstractEvaluator):
        self.w = w
        self.members = members
        self.abstract = abstract
        self._direct: dict[tuple, Optional[Direct]] = {}
        self._actions: dict[tuple, tuple] = {}
        self._init = None
        self._stable: Optional[bool] = None
        self.expanded = 0
        self.exhausted = False      # GROUND_LIMIT reached: nothing commutes from then on

    def direct(self, task: tuple) -> Optional[Direct]:
        if task in self._direct:
            return self._direct[task]
        self.expanded += 1
        if self.expanded > GROUND_LIMIT:
            self.exhausted = True
            raise Opaque()
        try:
            d: Optional[Direct] = self._expand(task)
        except Opaque:
            d = None
        self._direct[task] = d
        return d

    def _expand(self, task: tuple) -> Direct:
        name, args = task
        w = self.w
        if name in w.methods:
            return self._compound(w.methods[name], args)
        if name in w.actions:
            return self._primitive(w.actions[name], args)
        raise Opaque()

    def _compound(self, m, args: tuple) -> Direct:
        if len(args) != len(m.params):
            raise Opaque()
        env = {p.name: frozenset((v,)) for p, v in zip(m.params, args)}
        reads: set = set()
        children: set = set()
        names = False
        if m.goal is not None:
            self.abstract.cond(m.goal, env, reads)
        for alt in m.alternatives:
            if self._static_false(alt.preconditions, env):
                continue
            self.abstract.cond(alt.preconditions, env, reads)
            env2 = dict(env)
            for b in alt.bindings:
                candidates = frozenset(o for o in self.w.objects_of(b.type)
                                       if not self._static_false(b.filter, {**env2, b.var:
                                                                            frozenset((o,))}))
                if candidates & self.members:
                    names = True
                env2[b.var] = candidates
                self.abstract.cond(b.filter, env2, reads)
            for s in alt.subtasks:
                choices = []
                for t in s.args:
                    vals = self.abstract.simple_term(t, env2)
                    choices.append(sorted(vals, key=repr))
                size = 1
                for c in choices:
                    size *= len(c)
                if size > CHILDREN_LIMIT:
                    raise Opaque()
                for combo in itertools.product(*choices):
                    children.add((s.task, tuple(combo)))
        return Direct(reads, set(), set(), set(), children, names)

    def _primitive(self, action, args: tuple) -> Direct:
        w = self.w
        if len(args) != len(action.params):
            raise Opaque()
        d = Direct(set(), set(), set(), set(), set())
        pre_reads = self.action(action, args, d)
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
                        self.action(ca, cargs, d)
        return d

    def action(self, action, args: tuple, d: Direct) -> set:
        """Add one ground action's reads, writes, agents (S16, S19) to d; its precondition
        reads are returned (the variables S15 checks). Memoised per ground action (one
        communication action is inserted for many)."""
        key = (action.name, args)
        hit = self._actions.get(key)
        if hit is None:
            one = Direct(set(), set(), set(), set(), set())
            pre = self._action_once(action, args, one)
            hit = self._actions[key] = (one, pre)
        one, pre = hit
        d.reads |= one.reads
        d.writes |= one.writes
        d.acts |= one.acts
        d.agents |= one.agents
        return pre

    def _action_once(self, action, args: tuple, d: Direct) -> set:
        w = self.w
        from .effects import implicit_comm_effect
        env = {p.name: frozenset((v,)) for p, v in zip(action.params, args)}
        participants = w.participants(action, args)
        d.acts.add((action.name, args))
        d.agents.update(participants)
        pre: set = set()
        self.abstract.cond(action.preconditions, env, pre)
        d.reads |= pre
        if w.myself is not None and not action.is_comm:
            for agent, e, a in list(pre):
                if agent is None:
                    d.reads.update((p, e, a) for p in participants if p != w.myself)
        effects = tuple(action.effects)
        if action.is_comm:
            effects = (implicit_comm_effect(action),) + effects
        others = tuple(dict.fromkeys(p for p in participants if p != w.myself))
        self.abstract.effects(effects, env, d, others)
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
            self.abstract.cond(cond, env, reads)
        except Opaque:
            return False
        w = self.w
        if not reads or not self._statics_stable():
            return False
        init = self.initial()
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

    def initial(self):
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

