"""What the procedural search knows before it starts (docs/architecture.md, "How the procedural
planner prunes"): lower bounds on the actions (capped at max_steps + 1) and on the cost each
compound task needs (least fixpoints from below), whether an effect may copy a belief into
myself's state, and whether a branch can end with a question at all.

The bounds that do not depend on the initial values are kept for the last few domains
(`_STATIC_BOUNDS`), each entry serving only the very objects it was computed from (compared
by identity), so a warm caller (the planning service, a belief sweep) plans a new initial
state without walking the domain again and another domain never meets another's bounds."""

from __future__ import annotations

import dataclasses
import itertools
from typing import Any, Callable, Optional

from ..errors import HatpError
from ..model import UNKNOWN, Action, AttrRef, BeliefLit
from ..options import PlanOptions
from .values import Number
from .world import World, initial_state

# DomainBounds.static_bounds: (the objects they were computed from, the bounds), a few domains
_STATIC_BOUNDS: dict = {}


class DomainBounds:
    """The bounds of one planner run: `static_bounds()` and `questions_possible()`. `cost`: the
    planner's cost of a ground action (Planner.cost)."""

    def __init__(self, w: World, options: PlanOptions, cost: Callable[[Action, tuple], Number]):
        self.w = w
        self.options = options
        self.cost = cost

    def _min_actions(self) -> dict[str, int]:
        """A lower bound on the number of actions each compound task needs (0 with a goal),
        the least fixpoint computed from below, capped at max_steps + 1."""
        cap = self.options.max_steps + 1
        ms = {m: 0 for m in self.w.methods}

        def of(name: str) -> int:
            if name in self.w.methods:
                return ms[name]
            return 1 if name in self.w.actions else 0
        for _ in range(cap + 1):
            changed = False
            for m in self.w.methods.values():
                if m.goal is not None:
                    v = 0
                else:
                    v = min((sum(of(s.task) for s in alt.subtasks) for alt in m.alternatives),
                            default=cap)
                v = min(v, cap)
                if v != ms[m.name]:
                    ms[m.name], changed = v, True
            if not changed:
                break
        return ms

    def _min_action_cost(self, action: Action) -> Number:
        """The least cost of the action over every grounding of its parameters by objects
        of their types (or NULL); 0 when that cannot be enumerated (a primitive-typed
        parameter, too many groundings). A grounding whose cost cannot be evaluated is left
        out: reaching it is an error anyway."""
        choices = []
        for p in action.params:
            if p.type in ("string", "bool", "int", "number", "Attribute"):
                return 0
            choices.append(self.w.objects_of(p.type) + (None,))
        size = 1
        for c in choices:
            size *= len(c)
        if size > 2000:
            return 0
        best: Optional[Number] = None
        for args in itertools.product(*choices):
            try:
                c = self.cost(action, tuple(args))
            except HatpError:
                continue
            best = c if best is None or c < best else best
        return 0 if best is None else best

    def _min_costs(self) -> dict[str, Number]:
        """A lower bound on the cost of the actions each compound task needs, computed like
        `_min_actions` (0 with a goal; least fixpoint from below)."""
        action_min = {a.name: self._min_action_cost(a) for a in self.w.domain.actions
                      if not a.is_comm}
        mc: dict[str, Number] = {m: 0 for m in self.w.methods}

        def of(name: str) -> Number:
            return mc[name] if name in self.w.methods else action_min.get(name, 0)
        for _ in range(self.options.max_steps + 2):
            changed = False
            for m in self.w.methods.values():
                if m.goal is not None or not m.alternatives:
                    continue
                v = min(sum((of(s.task) for s in alt.subtasks), 0) for alt in m.alternatives)
                if v != mc[m.name]:
                    mc[m.name], changed = v, True
            if not changed:
                break
        return mc

    def static_bounds(self) -> tuple[dict[str, int], dict[str, Number], bool]:
        """`_min_actions()`, `_min_costs()` and `_may_copy_unknown()`: what depends on the
        domain's methods, actions, objects and cost functions and not on its initial values.
        A warm caller (the planning service, a belief sweep) plans one domain under many
        initial states, and these walks are about a third of a small plan's time, so they
        are kept for the last few domains. An entry holds the very objects it was computed
        from and serves only those (compared by identity): another domain never meets
        another's bounds."""
        d = self.w.domain
        sources = (d.methods, d.actions, d.objects, d.types, d.problem)
        key = tuple(id(x) for x in sources) + (d.costs_module, self.options.max_steps)
        entry = _STATIC_BOUNDS.get(key)
        if entry is not None and all(a is b for a, b in zip(entry[0], sources)):
            return entry[1]
        bounds = (self._min_actions(), self._min_costs(), self._may_copy_unknown())
        if len(_STATIC_BOUNDS) >= 8:
            _STATIC_BOUNDS.pop(next(iter(_STATIC_BOUNDS)))
        _STATIC_BOUNDS[key] = (sources, bounds)
        return bounds

    def questions_possible(self, copies_unknown: bool) -> bool:
        """Can a branch end with a question at all? (Only then must branches that cannot
        complete within max_steps still be explored.) `copies_unknown`:
        `_may_copy_unknown()`."""
        w = self.w
        if w.myself is None or w.domain.comm_action("question") is None:
            return False
        state = initial_state(w)
        if any(v == UNKNOWN for v in state.maps[w.myself].values()):
            return True
        return copies_unknown

    def _may_copy_unknown(self) -> bool:
        """Whether an effect, or a communication action used as a task, may copy a belief
        (perhaps unknown) into myself's state."""
        w = self.w
        found = False

        def visit(x: Any) -> None:
            nonlocal found
            if found:
                return
            if isinstance(x, BeliefLit) or (isinstance(x, AttrRef) and x.agent is not None):
                found = True
            elif dataclasses.is_dataclass(x) and not isinstance(x, type):
                for f in dataclasses.fields(x):
                    visit(getattr(x, f.name))
            elif isinstance(x, tuple):
                for y in x:
                    visit(y)
        for a in w.domain.actions:
            visit(a.effects)
        # a communication action used as a task may write myself's state (E(B).T = E(A).T)
        comm = {a.name for a in w.domain.actions if a.is_comm}
        tasks = [s.task for m in w.domain.methods for alt in m.alternatives for s in alt.subtasks]
        tasks += [s.task for s in (w.domain.problem.tasks if w.domain.problem else ())]
        return found or any(t in comm for t in tasks)

