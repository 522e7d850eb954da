"""Planning options shared by the CLI, the driver and both planners (the flags of docs/output.md).

The bounds below are what both planners can represent; cli.py declares its options with them
and PlanOptions refuses values outside them, so no bound reaches a planner wrapped or ignored.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional

# --max-steps and --max-depth. clingo's integers are 32-bit: the ASP program compares
# maxsteps with a #sum over the task list of each entry's fewest actions, each capped at
# maxsteps + 1, and ticks go up to 4 * maxsteps + 64. With 10,000, that sum stays below 2**31
# for any list shorter than 200,000 entries, far beyond what can be ground.
MAX_STEPS = 10_000
# --threads. clasp takes up to 64 threads, each with a configuration of its portfolio; the
# 15th of them searches with lookahead, which the planner's domain heuristic
# (--heuristic=Domain, asp/solve/program.py) refuses ("Heuristic requires lookback strategy!"), so
# 14 is the most the planner can run.
MAX_THREADS = 14


@dataclass(frozen=True)
class PlanOptions:
    max_steps: int = 64                 # S17: sequential actions, communication included
    max_depth: Optional[int] = None     # S17: decomposition depth; None means max_steps
    time_limit: Optional[float] = None  # seconds; best plan so far with optimal=False
    threads: int = 1                    # clingo's parallel solving
    first: bool = False                 # the first plan, no optimality proof
    disabled_rules: frozenset[str] = field(default_factory=frozenset)  # --no-rule NAME
    symmetry: bool = True               # keep one plan of each renaming of interchangeable
                                        # objects (Domain.interchangeable; --no-symmetry)
    reduction: bool = True              # partial-order reduction of commuting subtasks (docs/semantics.md); --no-reduction
    progress: Optional[float] = None    # seconds after which progress lines go to stderr
                                        # (translator/progress.py); None: none
    tick_names: Optional[int] = None    # ASP: the first tick ground with per-tick predicate
                                        # names (asp/ticks.py); 0: none; None: decided
                                        # while grounding (solve.py, _tick_names_from)

    def __post_init__(self) -> None:
        """Bounds the planners cannot represent are a caller's mistake. A bound of 0 is
        representable (only a plan of no action fits it), so it is allowed here; the CLI
        refuses it as a mistyped option, and click checks the CLI's options before this."""
        if not 0 <= self.max_steps <= MAX_STEPS:
            raise ValueError(f"max_steps must be 0 to {MAX_STEPS}, got {self.max_steps}")
        if self.max_depth is not None and not 0 <= self.max_depth <= MAX_STEPS:
            raise ValueError(f"max_depth must be 0 to {MAX_STEPS}, got {self.max_depth}")
        if self.time_limit is not None and not (math.isfinite(self.time_limit)
                                                and self.time_limit > 0):
            raise ValueError(f"time_limit must be a finite number of seconds > 0, got "
                             f"{self.time_limit}")
        if not 1 <= self.threads <= MAX_THREADS:
            raise ValueError(f"threads must be 1 to {MAX_THREADS}, got {self.threads}")

    @property
    def depth_bound(self) -> int:
        return self.max_depth if self.max_depth is not None else self.max_steps
