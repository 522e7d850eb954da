"""The ground network: the ground tasks reachable from the problem's tasks, their
decompositions (every alternative and SELECT candidate), and the root tasks with their
orderings, as data. The grounding stage (grounding.py) builds it; every analysis after it
(divergence, bounds, costs, nesting, commutation, projection) reads it and none changes it.

Ground tasks are named by numbers (task/2 gives the term each stands for). A full
decomposition is a number P (a partial decomposition whose bindings are all made)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

from ...model import Domain


@dataclass(frozen=True)
class GroundTask:
    name: str
    args: tuple
    sym: str
    primitive: bool
    comm: Optional[str] = None        # communication type of a commAction mapped in beliefManagement


# orderings of siblings: subtask index -> the indexes it comes after; None: the written order
Orderings = Optional[dict[int, list[int]]]


@dataclass(frozen=True)
class Network:
    domain: Domain
    tasks: dict[str, GroundTask]                        # sym -> task
    task_terms: dict[str, str]                          # sym -> the term t(name, args...)
    plain_tasks: dict[tuple, str]                       # (name, object names) -> sym
    root_syms: tuple[str, ...]                          # the problem's tasks, in order
    root_after: dict[int, list[int]]                    # root index -> those it comes after
    dls: dict[int, tuple[int, int, tuple[str, ...]]]   # P -> (alternative, P, subtask syms)
    dec_task: dict[int, str]                            # P -> the task it decomposes
    full_decs: dict[int, tuple]                         # P -> (task, subtasks, total, conditions)
    task_children: dict[str, list[list[str]]]           # compound sym -> subtasks per decomposition
    dec_children: dict[str, list[tuple[tuple[str, ...], Orderings]]]   # ... with their orderings
    free_decs: dict[str, list[tuple[tuple[str, ...], Orderings]]]      # those whose conditions always hold
    costs: dict[str, Any] = field(default_factory=dict)          # action sym -> cost (S24)
    durations: dict[str, tuple] = field(default_factory=dict)   # action sym -> (lo, hi)
    sread_terms: dict[str, tuple[str, ...]] = field(default_factory=dict)  # sym -> static reads
    questions: int = 0                                  # question actions that can be inserted
    named_first: frozenset = frozenset()                # objects a class successor waits for
    pred: dict[str, str] = field(default_factory=dict)  # class member -> the one before it

    def ground_actions(self):
        """(sym, ground task, action, parameter environment) of every ground primitive."""
        for sym, gt in self.tasks.items():
            if gt.primitive:
                a = self.domain.action(gt.name)
                yield sym, gt, a, {p.name: v for p, v in zip(a.params, gt.args)}
