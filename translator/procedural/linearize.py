"""The orders of a task list the procedural search follows (docs/semantics.md S13, S14.3, and
"Commuting subtasks"): every order consistent with `>`, orders giving the same sequence of
ground tasks being one branch.

With the partial-order reduction (options.reduction) only the linearizations with no adjacent
pair of commuting subtasks out of the order written are followed (commute.py decides which
ground tasks commute): each class of orders equal up to such swaps keeps its lexicographically
least member, and every member of a class gives the same plans up to the order of independent
actions, so the optimum is kept (a subtask that may ask a question goes before the ones it
commutes with otherwise: that order keeps every outcome of the other). `Linearizer.reducing`
tells the search once two subtasks have been found to commute."""

from __future__ import annotations

import time
from typing import Iterator, Optional

from ..model import Subtask
from ..options import PlanOptions
from .evaluation import Evaluation
from .values import BOTTOM
from .world import State, World


class Stop(Exception):
    """Ends the search: the time limit is reached, or `first` found a plan."""


class Linearizer:
    """The linearizations of one planner run, with the independence analysis (made on the
    first decomposition with unordered subtasks) and its memo per list of ground subtasks.
    `rules`: the active social rules; `questions_possible`, `members`: the planner's
    (Planner.questions_possible, the interchangeable objects); `deadline`: the time limit's
    end (time.monotonic), or None."""

    def __init__(self, w: World, options: PlanOptions, rules: tuple, questions_possible: bool,
                 members: frozenset, deadline: Optional[float]):
        self.w = w
        self.options = options
        self.rules = rules
        self.questions_possible = questions_possible
        self.members = members
        self.deadline = deadline
        self.timed_out = False
        # the independence analysis; `reducing` once two subtasks commute (then dead ends
        # are keyed on what the tasks left touch)
        self.commute = None
        self.reducing = False
        self._commuting: dict = {}

    def linearize(self, subtasks: tuple[Subtask, ...], env: dict, state: State
                  ) -> Iterator[list[tuple[Subtask, tuple]]]:
        """Every order of the subtasks consistent with `>` (S13, S14.3); orders giving the same
        sequence of ground tasks are one branch (they give the same plans)."""
        ev = Evaluation(self.w, state)
        ground = []
        for s in subtasks:
            args = tuple(None if v is BOTTOM else v for v in (ev.term(a, env) for a in s.args))
            ground.append((s, args))
        ids = {s.id for s in subtasks}
        preds = {s.id: frozenset(k for k in s.after if k in ids) for s in subtasks}
        seen: set = set()
        if self.options.reduction and len(ground) > 1:
            free = self.commuting(ground, preds)
            if free is not None:
                yield from self.reduced(ground, preds, free, seen)
                return

        def rec(done: frozenset, order: list) -> Iterator[list]:
            if len(order) == len(ground):
                key = tuple((s.task, args) for s, args in order)
                if key not in seen:
                    seen.add(key)
                    yield list(order)
                return
            for s, args in ground:
                if s.id not in done and preds[s.id] <= done:
                    order.append((s, args))
                    yield from rec(done | {s.id}, order)
                    order.pop()
        yield from rec(frozenset(), [])

    def commuting(self, ground: list, preds: dict) -> Optional[tuple]:
        """The commuting pairs of a decomposition's subtasks (docs/semantics.md, "Commuting
        subtasks"), by position: for each position, the positions it commutes with, and the
        rank of each position in the order the representatives keep (`reduced`); None when
        no two commute. Subtasks that a `>` ordering relates, directly or
        transitively, never commute; a totally ordered list asks the analysis nothing.
        Memoised per list of ground subtasks and orderings."""
        n = len(ground)
        if all(ground[i - 1][0].id in preds[ground[i][0].id] for i in range(1, n)):
            return None                 # a chain in the order written: one linearization
        pos = {s.id: i for i, (s, _) in enumerate(ground)}
        key = (tuple((s.task, args) for s, args in ground),
               tuple(frozenset(pos[k] for k in preds[s.id]) for s, _ in ground))
        cache = self._commuting
        if key in cache:
            return cache[key]
        before = [set(p) for p in key[1]]           # transitive closure of the orderings
        changed = True
        while changed:
            changed = False
            for i in range(n):
                extra = set().union(*(before[k] for k in before[i])) - before[i]
                if extra:
                    before[i] |= extra
                    changed = True
        pairs = [(i, j) for i in range(n) for j in range(i + 1, n)
                 if i not in before[j] and j not in before[i]]
        out: Optional[tuple] = None
        if pairs:
            if self.commute is None:
                from .commute import CommuteAnalysis
                self.commute = CommuteAnalysis(self.w, self.rules, self.questions_possible,
                                               self.members)
            free = [set() for _ in range(n)]
            first: set = set()
            for i, j in pairs:
                rel = self.commute.relation(key[0][i], key[0][j])
                if rel is not None:
                    free[i].add(j)
                    free[j].add(i)
                    if rel == key[0][i]:
                        first.add(i)
                    elif rel == key[0][j]:
                        first.add(j)
            if any(free):
                # the order the representatives keep: a subtask that may ask a question before
                # one that commutes with it and cannot, else the order written
                rank = tuple((0 if i in first else 1, i) for i in range(n))
                out = (tuple(frozenset(f) for f in free), rank)
                self.reducing = True
        cache[key] = out
        return out

    def reduced(self, ground: list, preds: dict, relation: tuple, seen: set
                ) -> Iterator[list[tuple[Subtask, tuple]]]:
        """The linearizations with no adjacent commuting pair out of order (the
        representatives of docs/semantics.md; the order is `rank`: written order, but a
        subtask that may ask a question comes before one that commutes with it and cannot).
        Each class of orders equal up to swapping adjacent commuting subtasks keeps at least
        its least member; a swap that puts the asking subtask first loses no outcome (a
        question is then asked at least as early, every complete branch is kept), so from
        any order such swaps lead to a representative with every outcome it had.
        Only prefixes that some such linearization extends are followed (`viable`, memoised
        on the subtasks placed and the last one): no search starts on an order that cannot
        be completed."""
        n = len(ground)
        full = (1 << n) - 1
        pos = {s.id: i for i, (s, _) in enumerate(ground)}
        need = [sum(1 << pos[k] for k in preds[s.id]) for s, _ in ground]
        memo: dict = {}

        free, rank = relation

        def allowed(last: Optional[int], i: int) -> bool:
            return last is None or not (rank[i] < rank[last] and i in free[last])

        def possible(done: int, last: Optional[int]) -> bool:
            """A quick necessary test: after the last subtask placed, every subtask left can
            be reached through subtasks that may follow one another; at the start, every one
            but a first can follow some other."""
            left = [i for i in range(n) if not done >> i & 1]
            if last is None:
                orphans = sum(1 for z in left if not any(w != z and allowed(w, z) for w in left))
                return orphans <= 1
            reached = {last}
            todo = [last]
            while todo:
                u = todo.pop()
                for v in left:
                    if v not in reached and allowed(u, v):
                        reached.add(v)
                        todo.append(v)
            return len(reached) == len(left) + 1

        deadline = self.deadline

        def viable(done: int, last: Optional[int]) -> bool:
            if done == full:
                return True
            key = (done, last)
            hit = memo.get(key)
            if hit is None:
                if deadline is not None and time.monotonic() > deadline:
                    self.timed_out = True
                    raise Stop()
                hit = possible(done, last) and any(
                    not done >> i & 1 and not need[i] & ~done and allowed(last, i)
                    and viable(done | 1 << i, i) for i in range(n))
                memo[key] = hit
            return hit

        def rec(done: int, last: Optional[int], order: list) -> Iterator[list]:
            if done == full:
                key = tuple((s.task, args) for s, args in order)
                if key not in seen:
                    seen.add(key)
                    yield list(order)
                return
            for i in range(n):
                if (not done >> i & 1 and not need[i] & ~done and allowed(last, i)
                        and viable(done | 1 << i, i)):
                    order.append(ground[i])
                    yield from rec(done | 1 << i, i, order)
                    order.pop()
        yield from rec(0, None, [])

