"""Planning options shared by the CLI, the driver and both planners (OUTPUT.md flags)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional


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
    progress: Optional[float] = None    # seconds after which progress lines go to stderr
                                        # (translator/progress.py); None: none
    tick_names: Optional[int] = None    # ASP: the first tick ground with per-tick predicate
                                        # names (asp/ticks.py); 0: none; None: decided
                                        # while grounding (solve.py, _tick_names_from)

    @property
    def depth_bound(self) -> int:
        return self.max_depth if self.max_depth is not None else self.max_steps
