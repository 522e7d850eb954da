"""The project's one error type: a message with a source position.

Every bad input ends as a HatpError; the CLI prints it as `FILE:LINE:COL: error: MESSAGE` and
exits with code 2. Nothing else escapes to the user as a traceback.
"""

from __future__ import annotations

from .model import Pos


class HatpError(Exception):
    """An error in the user's input, at a position."""

    def __init__(self, pos: Pos, message: str):
        super().__init__(f"{pos}: error: {message}")
        self.pos = pos
        self.message = message

    def __str__(self) -> str:
        return f"{self.pos}: error: {self.message}"


class HatpWarning:
    """A warning (not an error): printed as `FILE:LINE:COL: warning: MESSAGE`."""

    def __init__(self, pos: Pos, message: str):
        self.pos = pos
        self.message = message

    def __str__(self) -> str:
        return f"{self.pos}: warning: {self.message}"
