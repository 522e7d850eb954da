"""The program the ASP planner grounds: the encodings the manifest names, the facts' step
rules, the program's parts, and clasp's options.

The encodings are read from the manifest encodings/hatp.lp, in its order (docs/architecture.md,
"Caches and packaging"); `program_text` is what `hatp translate` prints; `live_parts` gives the
parts with only the statements that can fire for a domain's facts (prune.py); `clasp_arguments`
the solver's options for the planning flags.
"""

from __future__ import annotations

import importlib.resources
import re
from pathlib import Path
from typing import TYPE_CHECKING, Optional, Union

from ...errors import HatpError
from ...model import Domain, Pos
from ...options import PlanOptions
from ..translate import Facts, reify
from .. import disk_cache, prune
from ..ticks import SplitProgram, split_program

if TYPE_CHECKING:
    from importlib.resources.abc import Traversable

MANIFEST = "hatp.lp"      # names the encodings, in order, with #include lines
_INCLUDE = re.compile(r'#include\s+"([A-Za-z0-9_]+\.lp)"\s*\.\s*(%.*)?')
# a directory to read the encodings from instead of the package's (bench/tightness.py points
# it at another version of them); None: encodings_dir()
ENC_DIR: Optional[str] = None
_ENCODINGS_TEXT: dict = {}


def encodings_dir() -> Union[Path, Traversable]:
    """Where the encodings are: inside the installed package (the wheel holds encodings/*.lp
    as translator/encodings/, pyproject.toml), else in the source checkout the package lies
    in (`python3 cli.py`, `pip install -e .`), whose encodings/ is beside translator/. An
    installation without them gets the package's place, where reading them fails."""
    if ENC_DIR is not None:
        return Path(ENC_DIR)
    installed = importlib.resources.files("translator") / "encodings"
    if installed.is_dir():
        return installed
    checkout = Path(__file__).resolve().parents[3]
    if (checkout / "pyproject.toml").is_file() and (checkout / "encodings").is_dir():
        return checkout / "encodings"
    return installed


def encoding_names() -> list[tuple[str, Pos]]:
    """The encodings the manifest includes, in its order, each with the position of its
    #include line (where a missing file is reported). An unreadable manifest, a line
    that is neither a comment nor an #include of a file of the directory, or no include at
    all is an error: the planner never grounds a partial program."""
    where = encodings_dir()
    manifest = f"{where}/{MANIFEST}"
    text = _read(where / MANIFEST, Pos(manifest, 1, 1))
    names = []
    for n, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if not stripped or stripped.startswith("%"):
            continue
        m = _INCLUDE.fullmatch(stripped)
        if m is None:
            raise HatpError(Pos(manifest, n, line.find(stripped) + 1),
                            'the encodings manifest holds only comments and lines #include "NAME.lp".')
        names.append((m.group(1), Pos(manifest, n, line.find(stripped) + 1)))
    if not names:
        raise HatpError(Pos(manifest, 1, 1), "the encodings manifest includes no encoding")
    return names


def _read(resource, pos: Pos) -> str:
    try:
        return resource.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        raise HatpError(pos, f"cannot read the encoding {resource}: {reason} "
                             "(the installation is incomplete)") from None


def encodings_text() -> str:
    """The encodings the manifest names, concatenated in its order, each after a comment line
    naming it (prune.py reads the statements from this text; `hatp translate` prints it).
    Read once per process and directory."""
    where = encodings_dir()
    text = _ENCODINGS_TEXT.get(str(where))
    if text is None:
        text = "\n".join(f"% ---- encodings/{name}\n" + _read(where / name, pos)
                         for name, pos in encoding_names())
        _ENCODINGS_TEXT[str(where)] = text
    return text


_SPLIT_CACHE: dict = {}


def split_encodings(facts: Facts, encodings: Optional[str] = None) -> SplitProgram:
    """The encodings (by default as written; the session gives those it grounds, prune.py)
    and the facts' step rules with per-tick predicate names (ticks.py).
    Rewriting takes about 0.7 s, so the result is kept per process and in the temporary
    directory (as lark keeps its parser), keyed by the hash of the text and of ticks.py."""
    text = ("#program step(k).\n" + facts.step_rules + "\n"
            + (encodings_text() if encodings is None else encodings))
    sp = _SPLIT_CACHE.get(text)
    if sp is None:
        from .. import ticks
        sp = disk_cache.cached(
            "ticks", ticks.__file__, text, split_program,
            lambda sp: {"step": sp.step_template,
                        "split": [[n, a, i] for (n, a), i in sp.split.items()],
                        "low": sp.low, "high": sp.high},
            lambda d: SplitProgram(d["step"], {(n, a): i for n, a, i in d["split"]},
                                   d["low"], d["high"]))
        _SPLIT_CACHE[text] = sp
    # the facts define no tick predicate (tests/asp/test_ticks.py checks it on every scenario)
    return sp


# The first lines of `hatp translate`: how the planner solves the program it prints
MULTI_SHOT_NOTE = """\
% A multi-shot program (docs/architecture.md, "How the ASP planner finds and proves the
% optimum"): the planner grounds #program base, then step(k) for k = 1, 2, ... and horizon(h),
% and at each horizon h solves twice, with the external stop(h+1) (the best branch finished
% within h ticks) and with trunc(h+1) (a branch still running after h ticks: the optimality
% proof), deepening h until no such branch can cost less. clingo run on this text alone grounds
% base only; the encodings' manifest is encodings/hatp.lp.
"""


def program_text(domain: Domain, options: PlanOptions) -> str:
    """Facts and encodings, as one clingo program. The session grounds `base`, then `step(k)`
    for k = 1, 2, ... up to the horizon h + 1 and `horizon(h)`, solving with the externals
    stop(h+1) (a finished branch) and trunc(h+1) (the optimality proof), deepening h."""
    facts = reify(domain, options)
    return (MULTI_SHOT_NOTE + "% ---- facts (translator/asp/translate/)\n#program base.\n" + facts.text
            + "#program step(k).\n" + facts.step_rules + "\n" + encodings_text()
            + f"\n% horizon bound of the translator: {facts.horizon} ticks\n")



# --------------------------------------------------------------------------- parts and options

def clasp_arguments(options: PlanOptions) -> list[str]:
    """clasp's options for the planning flags (docs/architecture.md, "clasp's options").
    --heuristic=Domain with encodings/heuristic.lp decides for a decomposition and the written
    order of its subtasks first, as the depth-first planner does. --no-init-moms: clasp
    otherwise gives every variable an initial score from its binary implications (MOMS);
    without that initialisation the 16-tape clean-table's search takes half the time and
    Rover p04's preparation at 102 ticks a fifth less, the IPC coverage unchanged."""
    args = ["--opt-mode=opt", "--heuristic=Domain", "--no-init-moms", "-W", "none"]
    if options.threads and options.threads > 1:
        args += ["-t", str(options.threads)]
    args += ["--models=1"] if options.first else ["--models=0"]
    return args


def base_parts(table: list) -> dict:
    """(part, params) -> text of the encodings' `base` statements (ground with the facts)."""
    return prune.by_part(table, ("base",))


# the part of schedule.lp that only the plan's schedule program grounds (decode.py)
PLAN_PART = "plan"


def live_statements(table: list, possible: set, step_rules: str) -> list:
    """The planner's statements that can fire once `base` is ground with atoms of the
    predicates `possible` (prune.py); the facts' step rules give their heads' predicates too.
    Not those of the plan's part (PLAN_PART), which only the plan's schedule program grounds:
    the per-tick rewriting (ticks.py) would mirror every step atom such a part reads."""
    extra = prune.read_statements("#program step(k).\n" + step_rules)
    possible = set(possible)
    possible.update(g for s in extra for g in s.gives)
    return prune.live([s for s in table if s.part != PLAN_PART], possible)


def later_parts(statements: list) -> dict:
    """(part, params) -> text of the live statements of the parts after `base` (step(k),
    horizon(h)), added to the Control before the first ground() call of those parts."""
    return prune.by_part([s for s in statements if s.part != "base"])


# --------------------------------------------------------------------------- the plan's schedule

SCHEDULE = "schedule.lp"    # the rules of the plan's schedule program (decode.py)
_SCHEDULE_INPUTS: dict = {}


def schedule_text() -> str:
    """encodings/schedule.lp as the encodings text holds it: the rules of causal links,
    precedence, times, streams and the schedule's penalties, ground in the planner's program
    where a rule needs them and, once per plan, in the plan's schedule program."""
    text = encodings_text()
    mark = f"% ---- encodings/{SCHEDULE}\n"
    start = text.find(mark)
    if start < 0:
        # the manifest is checked (encoding_names); a manifest without the schedule has none
        return ""
    end = text.find("\n% ---- encodings/", start + len(mark))
    return text[start + len(mark):] if end < 0 else text[start + len(mark):end + 1]


def schedule_inputs() -> tuple[tuple[str, int], ...]:
    """The predicates schedule.lp reads and does not derive: the facts of the domain (and of
    the plan: occurs/2, stepread/2, ...) its rules need."""
    text = schedule_text()
    got = _SCHEDULE_INPUTS.get(text)
    if got is None:
        table = prune.statements(text)
        gives = {g for s in table for g in s.gives}
        got = tuple(sorted({n for s in table for n in s.needs} - gives))
        _SCHEDULE_INPUTS[text] = got
    return got


def schedule_facts(symbolic_atoms) -> "PlanFacts":
    """The facts of a ground `base` that the schedule program reads (schedule_inputs): taken
    once the planner's base is ground, so that decoding a plan never touches the planner's
    Control (a time-limited round decodes while its planning thread may still be in a clingo
    call)."""
    import clingo
    facts = PlanFacts()
    for name, arity in schedule_inputs():
        for atom in symbolic_atoms.by_signature(name, arity):
            if atom.is_fact:
                first = atom.symbol.arguments[0] if atom.symbol.arguments else None
                if first is not None and first.type == clingo.SymbolType.Number:
                    facts.by_task.setdefault(first.number, []).append(f"{atom.symbol}.")
                else:
                    facts.other.append(f"{atom.symbol}.")
    return facts


class PlanFacts:
    """The schedule program's domain facts, those about a ground task apart by its number.
    A fact whose first argument is a number is about the ground task of that number (the
    translator numbers tasks, and no other input of schedule.lp starts with a number): the
    program of one plan needs those of the plan's tasks only, and reading (parsing) the
    others was most of its time (246 of 252 lines on clean_table_6_1, for a plan of 5
    actions)."""

    def __init__(self) -> None:
        self.by_task: dict[int, list[str]] = {}
        self.other: list[str] = []

    def text(self, tasks) -> str:
        """The facts the plan of these ground tasks (numbers) needs, as program text."""
        lines = list(self.other)
        for g in sorted(set(tasks)):
            lines += self.by_task.get(g, ())
        return "\n".join(lines)
