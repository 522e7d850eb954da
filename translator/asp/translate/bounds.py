"""Bounds of the depth-first progression, from the ground network alone: the horizon (the
most ticks any branch takes), the fewest ticks and fewest actions of each ground task, the
least cost of each (for the cost floor, leastcost/2 and the costs paid in advance), the
longest task list, and whether the depth bound can matter. Guarantees: each is a sound
bound (an upper bound where it says "most", a lower one where it says "fewest" or
"least"), so that the facts built on them cut no plan."""

from __future__ import annotations

import sys
from fractions import Fraction
from typing import Optional

from ...options import PlanOptions
from .network import Network


class Bounds:
    """The bounds of one ground network under the options (module docstring). comm_bound:
    the communication actions that can come before each action (divergence.comm_bounds)."""

    def __init__(self, net: Network, options: PlanOptions, comm_bound: dict[str, int]):
        self.net = net
        self.o = options
        self.comm_bound = comm_bound
        self._fewest: Optional[dict[str, int]] = None             # fewest_ticks, once computed
        self._fewacts: Optional[dict[str, int]] = None            # fewest_actions, once computed
        self._least_cost: dict[int, Optional[dict]] = {}          # unit -> least_cost_of(unit)
        self._size = None                                         # the sizes' function (_horizon)
        self.h, self.exact = self._horizon()

    def maxsize(self, sym: str) -> int:
        """The most ticks ground task sym takes (at depth 1), as the horizon counts them."""
        return self._size(sym, 1)

    def _horizon(self) -> tuple[int, bool]:
        """The most ticks any branch takes (exact sizes of the task graph, indexed by depth
        so that recursion is finite), capped at 4 * max_steps + 64; and whether it is below
        the cap (else the horizon cuts branches: no proof)."""
        depth = self.o.depth_bound
        memo: dict[tuple[str, int], int] = {}
        cap = 4 * self.o.max_steps + 64
        NEG = -1

        def B(sym, dd):
            key = (sym, dd)
            if key in memo:
                return memo[key]
            gt = self.net.tasks[sym]
            if gt.primitive:
                r = 1 + self.comm_bound.get(sym, 0)
            elif dd > depth:
                r = 1
            else:
                # exact, not capped: dd grows along every path, so there is no cycle, and the
                # windows' late ends (sums of these) must not be cut short by the cap
                best = 1
                for ch in self.net.task_children.get(sym, []):
                    s = 1 + sum(B(c, dd + 1) for c in ch)
                    best = max(best, s)
                r = best
            memo[key] = r
            return r
        old = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old, 20000))
        self._size = B
        try:
            total = sum(B(s, 1) for s in self.net.root_syms)
        finally:
            sys.setrecursionlimit(old)
        return max(1, min(total, cap)), total < cap

    def _least(self, node: int, goal_skip: int, prim=None, INF=10 ** 6) -> dict[str, int]:
        """sym -> the least total over its decompositions, a primitive task counting 1, a
        compound `node` plus its children, a goal skip `goal_skip` (10**6: none finishes). The
        least fixpoint over the task graph, because in a cycle a value read while the cycle is
        being explored is not yet final (A -> [B] | [], B -> [A, act]: B takes 3 ticks, not
        "A's unknown value + 2"); the bounds built on it must be sound lower bounds."""
        val: dict[str, int] = {}
        parents: dict[str, set[str]] = {}
        for sym, gt in self.net.tasks.items():
            val[sym] = (1 if prim is None else prim(sym)) if gt.primitive else INF
            for ch in self.net.task_children.get(sym, []):
                for c in ch:
                    parents.setdefault(c, set()).add(sym)
        work = [s for s, gt in self.net.tasks.items() if not gt.primitive]
        while work:
            sym = work.pop()
            gt = self.net.tasks[sym]
            opts = [goal_skip] if self.net.domain.method(gt.name).goal is not None else []
            opts += [min(INF, node + sum(val.get(c, INF) for c in ch)) for ch in self.net.task_children.get(sym, [])]
            r = min(opts, default=INF)
            if r < val[sym]:
                val[sym] = r
                work.extend(parents.get(sym, ()))
        return val

    def fewest_ticks(self):
        """sym -> the fewest ticks a ground task takes in the depth-first order. Shared by the
        first horizon and the windows."""
        if self._fewest is None:
            self._fewest = self._least(node=1, goal_skip=1)
        return self._fewest.__getitem__

    def fewest_actions(self):
        """sym -> the fewest actions (S17's steps) a ground task's decomposition holds."""
        if self._fewacts is None:
            self._fewacts = self._least(node=0, goal_skip=0)
        return self._fewacts.__getitem__

    def least_cost_of(self, unit: int) -> Optional[dict]:
        """sym -> the least cost, in the objective's unit, that the actions of any of its
        decompositions add up to (preconditions ignored; communication actions only add;
        inf: none finishes). None where a cost is negative. Shared by the cost floor and
        leastcost/2, once all costs are known."""
        if unit not in self._least_cost:
            w = {sym: int(Fraction(c) * unit) for sym, c in self.net.costs.items()}
            self._least_cost[unit] = (None if any(v < 0 for v in w.values()) else
                                      self._least(node=0, goal_skip=0, prim=lambda sym: w.get(sym, 0),
                                                  INF=float("inf")))
        return self._least_cost[unit]

    def cost_floor(self, least_cost: Optional[dict], kept_rules) -> Optional[int]:
        """A lower bound on the objective of every plan, in the objective's unit: the least
        cost each root task's decompositions can hold. A complete plan that costs this much
        is optimal without a proof (solve.py stops there). None where the objective is more
        than the actions' costs (a social rule kept) or a cost is negative."""
        val = None if kept_rules else least_cost
        if val is None:
            return None
        total = sum(val[r] for r in self.net.root_syms)
        return None if total == float("inf") else int(total)

    def min_ticks(self) -> int:
        """The fewest ticks any complete branch takes (the first horizon tried)."""
        M = self.fewest_ticks()
        return max(1, min(self.h, sum(M(s) for s in self.net.root_syms)))

    def max_tree_depth(self) -> int:
        """The deepest compound task of any tree (10**6 if the task graph has a cycle)."""
        memo: dict[str, int] = {}
        onstack: set[str] = set()

        def D(sym):
            if sym in memo:
                return memo[sym]
            if sym in onstack:
                raise RecursionError
            gt = self.net.tasks[sym]
            if gt.primitive:
                return 0
            onstack.add(sym)
            r = 1 + max((D(c) for ch in self.net.task_children.get(sym, []) for c in ch), default=0)
            onstack.discard(sym)
            memo[sym] = r
            return r
        try:
            return max((D(s) for s in self.net.root_syms), default=0)
        except RecursionError:
            return 10 ** 6

    def depth_bound_redundant(self) -> bool:
        """Whether every branch that decomposes a compound task deeper than the depth bound is
        cut anyway by the actions bound (decomposition.lp: with no question action, a branch
        whose steps so far plus the fewest actions of its list exceed max_steps). Reaching a
        task at depth d means, at every level above it, executing the siblings before the
        chosen child and keeping those after it: at least the fewest actions of them all (and
        of the other root tasks). When no path to depth max_depth + 1 weighs at most
        max_steps, no depth needs to be ground (ldep/3), which was a third of the ground program
        of recursive domains (Blocksworld, Transport)."""
        if self.net.questions:
            return False
        fa = self.fewest_actions()
        cap = self.o.max_steps
        roots = list(self.net.root_syms)
        total_roots = sum(fa(r) for r in roots)
        level: dict[str, int] = {}
        for r in roots:
            if not self.net.tasks[r].primitive:
                w = total_roots - fa(r)
                if w <= cap and w < level.get(r, cap + 1):
                    level[r] = w
        for _ in range(self.o.depth_bound):       # level d holds the compound tasks at depth d+1
            nxt: dict[str, int] = {}
            for sym, w in level.items():
                for ch in self.net.task_children.get(sym, []):
                    tot = sum(fa(c) for c in ch)
                    for c in ch:
                        if self.net.tasks[c].primitive:
                            continue
                        w2 = w + tot - fa(c)
                        if w2 <= cap and w2 < nxt.get(c, cap + 1):
                            nxt[c] = w2
            if not nxt:
                return True
            level = nxt
        return False

    def list_bound(self) -> int:
        # the task list is at most the roots plus, per level of depth, the widest decomposition
        widest = max((len(ch) for v in self.net.task_children.values() for ch in v), default=1)
        roots = max(len(self.net.root_syms), 1)
        return roots + max(widest - 1, 0) * min(self.o.depth_bound, self.h)
