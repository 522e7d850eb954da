"""Progress lines on stderr while a planner runs, so that a long search is not silent.

A search that takes minutes (the unordered clean-table with 7 tapes: 2-3 minutes in either
planner) printed nothing until its plan. Each planner now tells its events as they happen
(the ASP planner: each horizon, each better model, each proof; the procedural planner: each
better plan), and, while nothing happens, a line every `every` seconds (less often as the
run goes on) saying that it is still searching. Lines start only once the run has lasted
`after` seconds (the CLI: 1 s when stderr is a terminal, 0 s with --progress), so a quick
run stays quiet, and everything before then is summed up in the first line's time stamp.
The planners write numbers and objectives as the text output does (translator/presentation/output.py).

`always` lines are printed whatever the setting: --time-limit reports every improved plan
on stderr as it is found, as the ASP planner does.
"""

from __future__ import annotations

import sys
import time
from typing import Optional, TextIO

EVERY = 5.0        # seconds without a line before a "still searching" one


class Progress:
    """The progress lines of one planner call. A plain class, not a dataclass: it is made
    in every process that plans, and a dataclass costs about 1.3 ms to create at import
    (the whole process of clean_table_7 takes 0.25-0.45 s)."""

    def __init__(self, prefix: str, after: Optional[float], every: Optional[float] = None,
                 stream: Optional[TextIO] = None, start: Optional[float] = None):
        self.prefix = prefix                  # "asp" or "procedural"
        self.after = after                    # seconds before the first line; None: no lines
        self.every = EVERY if every is None else every
        self.stream = sys.stderr if stream is None else stream
        self.start = time.perf_counter() if start is None else start
        self.last = self.start

    @property
    def on(self) -> bool:
        return self.after is not None

    def say(self, text: str, always: bool = False) -> None:
        """One line, `PREFIX: TEXT at T s`, if lines are due (or `always`)."""
        now = time.perf_counter()
        if always or (self.after is not None and now - self.start >= self.after):
            print(f"{self.prefix}: {text} at {now - self.start:.3f} s", file=self.stream,
                  flush=True)
            self.last = now

    def quiet_for_long(self) -> bool:
        """Whether a "still searching" line is due: lines are on, the run has lasted
        `after`, and nothing was printed for `every` seconds, or longer as the run goes on
        (a twentieth of the run so far, at most a minute): a 15-minute search prints
        about 20 such lines, not 180."""
        if self.after is None:
            return False
        now = time.perf_counter()
        run = now - self.start
        quiet = min(60.0, max(self.every, run / 20)) if self.every else 0.0
        return run >= self.after and now - self.last >= quiet

