"""The ASP planner: the program (program.py), the clingo session that grounds and solves it
(session.py), the horizon strategy (horizon.py) and the model read back as a plan (decode.py).

`solve(domain, options)` plans once; `AspSession(domain, options, variants)` keeps the ground
program for the rounds of the question/answer driver and for belief sweeps.
"""

from .program import (MULTI_SHOT_NOTE, encoding_names, encodings_dir, encodings_text,
                      program_text, split_encodings)
from .session import AspSession, solve

__all__ = ["AspSession", "MULTI_SHOT_NOTE", "encoding_names", "encodings_dir", "encodings_text",
           "program_text", "solve", "split_encodings"]
