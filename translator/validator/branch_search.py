"""The branch search that checks what a QUESTION or NO_PLAN result claims: every branch of
docs/semantics.md S13-S18, depth first, with no objective and no pruning.

It finds whether some branch is a complete plan (`plan`, its actions as text) and which
questions the branches end with (S10, S11: `questions`, each with the cheapest cost of asking
it, and `askers`, the tasks whose conditions ask it). The walk is bounded by `budget` nodes:
`exhausted` is True only when every branch was walked, and otherwise only what was found is
definitive. `linearizations` gives every order of sibling tasks that respects their `>`
orderings (S13, S14.3)."""

from __future__ import annotations

from typing import Optional

from ..model import KNOWN, Action, AttrName, Domain, Method
from ..options import PlanOptions
from .actions import execute, participants, required_communication
from .evaluate import Reads, eval_term, holds, unknown_reads
from .state import Model, State
from .values import BOT, show_call


class _Stop(Exception):
    pass


class BranchSearch:
    """An exhaustive depth-first walk of the branches of S13-S18 (no objective, no pruning),
    used to check what a QUESTION or NO_PLAN result claims: whether some branch is a complete
    plan, and which questions (S10, S11) the branches end with. `budget` bounds the nodes; when
    it runs out `exhausted` stays False and only what was found is definitive."""

    def __init__(self, domain: Domain, options: PlanOptions, budget: int = 50000, model=None):
        self.d = domain
        self.o = options
        self.m = model or Model(domain)
        self.budget = budget
        self.nodes = 0
        self.plan: Optional[list] = None         # the first complete plan found (labels)
        self.questions: dict = {}                # (Q, E, a) -> cost of the question action
        self.askers: dict = {}                   # (Q, E, a) -> {(task name, args)} asking it
        self.exhausted = False
        self.trace: list = []

    def run(self) -> "BranchSearch":
        prob = self.d.problem
        if prob is None:
            return self
        st = self.m.initial_state()
        specs = [(s, s.task, self._args(s.args, {}, st)) for s in prob.tasks]
        try:
            for lin in linearizations(specs):
                self.go(tuple((name, args, 1) for _, name, args in lin), st, 0)
            self.exhausted = True
        except _Stop:
            pass
        return self

    def _args(self, terms, env, st) -> tuple:
        out = []
        for t in terms:
            v = eval_term(self.m, t, env, st, Reads())
            out.append(None if v is BOT else v)
        return tuple(out)

    def ended(self, rd: Reads, st: State, action: Optional[Action] = None, args: tuple = (),
              task: Optional[tuple] = None) -> bool:
        """S10: True when the branch ends here (a question, recorded with the task (name,
        args) whose condition asks it, or no plan)."""
        m = self.m
        if m.me is None:
            return False
        unk = unknown_reads(m, st, rd)
        if not unk:
            return False
        if any(not any(st.get(x, *v) is KNOWN for x in m.others) for v in unk):
            return True
        v = unk[0]
        q = None
        if action is not None:
            q = next((p for p in participants(action, args)
                      if p != m.me and m.agent_key(p) is not None and st.get(p, *v) is KNOWN), None)
        if q is None:
            q = next(x for x in self.d.agents if x != m.me and st.get(x, *v) is KNOWN)
        name = self.d.comm_action("question")
        qa = self.d.action(name) if name else None
        if qa is None:
            return True
        qargs = (m.me, q, v[0], AttrName(v[1]))
        qenv = {p.name: a for p, a in zip(qa.params, qargs)}
        if holds(m, qa.preconditions, qenv, st, Reads()):
            cost = m.costs.cost(qa, qargs)
            key = (q, v[0], v[1])
            self.questions[key] = min(cost, self.questions.get(key, cost))
            if task is None and action is not None:
                task = (action.name, tuple(args))
            if task is not None:
                self.askers.setdefault(key, set()).add((task[0], tuple(task[1])))
        return True

    def tick(self) -> None:
        self.nodes += 1
        if self.nodes > self.budget:
            raise _Stop()

    def go(self, tasks: tuple, st: State, nsteps: int) -> None:
        self.tick()
        if not tasks:
            goal = self.d.problem.goal if self.d.problem else None
            if goal is None or holds(self.m, goal, {}, st, Reads()):
                self.plan = list(self.trace)
                raise _Stop()
            return
        (name, args, depth), rest = tasks[0], tasks[1:]
        meth = self.d.method(name)
        if meth is not None:
            self.compound(meth, args, depth, rest, st, nsteps)
            return
        a = self.d.action(name)
        if a is None or a.is_comm:
            return
        self.primitive(a, args, rest, st, nsteps)

    def compound(self, meth: Method, args, depth, rest, st, nsteps) -> None:
        if depth > self.o.depth_bound or len(args) != len(meth.params):
            return
        env = {p.name: v for p, v in zip(meth.params, args)}
        if meth.goal is not None:
            rd = Reads()
            g = holds(self.m, meth.goal, env, st, rd)
            if self.ended(rd, st, task=(meth.name, args)):
                return
            if g:
                self.go(rest, st, nsteps)
                return
        for alt in meth.alternatives:
            rd = Reads()
            ok = holds(self.m, alt.preconditions, env, st, rd)
            if self.ended(rd, st, task=(meth.name, args)) or not ok:
                continue
            for env2 in self.bindings(alt, env, st, 0, (meth.name, args)):
                specs = [(s, s.task, self._args(s.args, env2, st)) for s in alt.subtasks]
                for lin in linearizations(specs):
                    self.go(tuple((n, a, depth + 1) for _, n, a in lin) + rest, st, nsteps)

    def bindings(self, alt, env, st, i, task=None):
        if i == len(alt.bindings):
            yield env
            return
        b = alt.bindings[i]
        cands = [o.name for o in self.d.objects_of(b.type)]
        if b.mode == "selectordered" and b.order_fn is not None:
            keyed = [(self.m.costs.order_key(b.order_fn, {**env, b.var: o}), o) for o in cands]
            keyed.sort(key=lambda x: x[0], reverse=(b.order_dir == ">"))
            cands = [o for _, o in keyed]
        for o in cands:
            e2 = {**env, b.var: o}
            rd = Reads()
            ok = holds(self.m, b.filter, e2, st, rd)
            if self.ended(rd, st, task=task):
                if b.mode == "select":
                    continue
                return
            if ok:
                yield from self.bindings(alt, e2, st, i + 1, task)
                if b.mode != "select":
                    return

    def primitive(self, a: Action, args, rest, st, nsteps) -> None:
        env = {p.name: v for p, v in zip(a.params, args)}
        mark = len(self.trace)
        try:
            while True:
                rd = Reads()
                holds(self.m, a.preconditions, env, st, rd)
                if self.ended(rd, st, a, args):
                    return
                need = required_communication(self.m, st, a, args, rd)
                if need is None:
                    break
                kind, who, ent, attr, _ = need
                cname = self.d.comm_action(kind)
                ca = self.d.action(cname) if cname else None
                if ca is None or nsteps + 1 > self.o.max_steps:
                    return
                cargs = (self.m.me, who, ent, attr)
                if not holds(self.m, ca.preconditions, {p.name: v for p, v in zip(ca.params, cargs)}, st, Reads()):
                    return
                st = execute(self.m, st, ca, cargs).after
                nsteps += 1
                self.trace.append(f"[{kind}] " + show_call(cname, cargs))
            if not holds(self.m, a.preconditions, env, st, Reads()) or nsteps + 1 > self.o.max_steps:
                return
            ex = execute(self.m, st, a, args, asking=True)
            if ex.if_reads is not None:
                self.ended(ex.if_reads, st, a, args)
                return
            self.trace.append(show_call(a.name, args))
            self.go(rest, ex.after, nsteps + 1)
        finally:
            del self.trace[mark:]


def linearizations(specs: list):
    """Every order of the subtasks consistent with their `>` orderings (S13, S14.3)."""
    ids = {s[0].id for s in specs}

    def rec(done: set, left: list):
        if not left:
            yield []
            return
        for i, sp in enumerate(left):
            if all(k in done or k not in ids for k in sp[0].after):
                for tail in rec(done | {sp[0].id}, left[:i] + left[i + 1:]):
                    yield [sp] + tail

    yield from rec(set(), list(specs))
