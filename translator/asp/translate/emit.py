"""The last emitter: the program's constants (#const) and the result of the translation
(Facts: the facts text, the step rules, the scales and bounds solve.py grounds with, and the
tables it reads a model back with). Guarantees: the constants are those the stages computed;
Facts holds nothing a later stage would change."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

from .network import GroundTask
from .values import NOMYSELF


@dataclass
class Facts:
    text: str
    ns: int                            # number scale of values (S23)
    unit: int                          # objective unit: weights are value * unit
    unit_cost: int                     # scale of costs
    unit_time: int                     # scale of durations
    horizon: int                       # ticks
    horizon_exact: bool = True         # the horizon bounds every branch (else a cap)
    tasks: dict[str, GroundTask] = field(default_factory=dict)      # sym -> task
    dls: dict[int, tuple[int, int, tuple[str, ...]]] = field(default_factory=dict)  # P -> (alt, P, subtask syms)
    dec_task: dict[int, str] = field(default_factory=dict)
    roots: tuple = ()
    step_rules: str = ""
    min_ticks: int = 1
    cost_floor: Optional[int] = None   # no plan costs less (None: no such bound)
    costs: dict[str, Any] = field(default_factory=dict)
    durations: dict[str, tuple] = field(default_factory=dict)
    # sym -> the variables its preconditions read, when static (sread facts): the decoder adds
    # them to the step's reads, so that stepread/2 need not be ground for them (show.lp)
    static_reads: dict[str, tuple[str, ...]] = field(default_factory=dict)
    answerable: dict[tuple[str, str], str] = field(default_factory=dict)   # (E,a) -> var symbol
    ansvals: dict[tuple[str, str], dict[str, Any]] = field(default_factory=dict)  # (E,a) -> {value sym: value}
    myself: str = NOMYSELF
    rules: list = field(default_factory=list)      # social rules kept (not disabled)
    top: int = 2                       # top/1: questions at levels top and top + 1 (objective.lp)
    variant_externals: list = field(default_factory=list)   # per variant: the init atoms it sets


def constants(horizon: int, maxlist: int, max_steps: int, nestwin: int, depth_bound: int,
              usedepth: bool, nvars: int, ns: int) -> list[str]:
    """The #const lines (and usedepth/0) the encodings read."""
    out = [f"#const horizon={horizon}.", f"#const maxlist={maxlist}.", f"#const maxsteps={max_steps}.",
           f"#const nestwin={nestwin}.", f"#const maxdepth={depth_bound}."]
    if usedepth:
        out.append("usedepth.")
    out += [f"#const nvars={nvars}.", f"#const ns={ns}."]
    return out
