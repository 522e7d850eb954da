"""Loading a scenario: read the files, tell HATP from HDDL by content, apply `--costs` and
`--task`, run the static checks (architecture.md: `load_scenario`)."""

from __future__ import annotations

import dataclasses
import os
import re
import stat
from typing import Optional

from .checks import check_domain
from ..errors import HatpError, HatpWarning
from ..model import Domain, Pos, Problem
from .parse_cache import parsed

TASK_FILE = "<--task>"

# Whitespace and comments of either language before the first real text (HDDL comments are
# `;` to the end of the line; HATP has `//` and `/* */`).
_LEADING = re.compile(r"(?:\s+|;[^\n]*|//[^\n]*|/\*.*?\*/)*", re.S)
_HDDL_START = re.compile(r"\(\s*define\b", re.I)


def load_scenario(paths: tuple[str, ...], costs: Optional[str] = None,
                  task: Optional[str] = None) -> tuple[Domain, list[HatpWarning]]:
    """The checked model of a scenario and its warnings; HatpError for any bad input."""
    paths = tuple(paths)
    if not paths:
        raise HatpError(Pos("<command line>", 1, 1), "expected a scenario file")
    texts = [read_source(p) for p in paths]
    if is_hddl(texts[0]):
        domain = _load_hddl(paths, texts)
    else:
        if len(paths) != 1:
            raise HatpError(Pos(paths[1], 1, 1), f"a HATP scenario is one file, got "
                                                 f"{len(paths)} files")
        # the model kept from an earlier run of the same text (parse_cache.py), else parsed:
        # lark and the grammar are imported only then (and never for HDDL)
        domain = parsed(texts[0], paths[0], _parse_hatp)
    if costs is not None:
        if not os.path.isfile(costs):
            raise HatpError(Pos(costs, 1, 1), "costs module not found: expected a Python file")
        domain = dataclasses.replace(domain, costs_module=costs)
    if task is not None:
        domain = with_task(domain, task)
    return domain, check_domain(domain)


def _parse_hatp(text: str, path: str) -> Domain:
    from .parser import parse_hatp
    return parse_hatp(text, path)


# The largest input file read (docs/language.md, "Limits"): the largest IPC 2020 file is
# 0.4 MB; a bound keeps `check /dev/zero` or a mistaken multi-gigabyte argument from filling
# the memory.
MAX_INPUT_BYTES = 16 * 1024 * 1024


def read_source(path: str) -> str:
    """The text of a scenario file; a missing, unreadable, non-regular, too large or non-UTF-8
    file is an error at FILE:1:1."""
    data = read_input_bytes(path)
    try:
        return data.decode("utf-8-sig")                # a byte-order mark is not text
    except UnicodeDecodeError as err:
        raise HatpError(Pos(path, 1, 1), f"not a UTF-8 text file ({err.reason})") from None


def read_input_bytes(path: str, limit: int = MAX_INPUT_BYTES) -> bytes:
    """The bytes of an input file, refused before being read whole when it is not a regular
    file (a directory, a FIFO, a device such as /dev/zero) or holds more than `limit` bytes.
    Opened without blocking, so that a FIFO with no writer is refused, not waited on."""
    where = Pos(path, 1, 1)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise HatpError(where, "file not found") from None
    except IsADirectoryError:
        raise HatpError(where, "is a directory, expected a file") from None
    except OSError as err:
        raise HatpError(where, f"cannot read the file: {err.strerror}") from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise HatpError(where, "is a directory, expected a file")
        if not stat.S_ISREG(st.st_mode):
            raise HatpError(where, "not a regular file (a device, FIFO or socket): expected a file")
        if st.st_size > limit:
            raise HatpError(where, f"the file is too large ({st.st_size} bytes): at most "
                                   f"{limit} bytes are read")
        os.set_blocking(fd, True)
        chunks, total = [], 0
        while True:                                     # the file may grow while it is read
            chunk = os.read(fd, min(1 << 20, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
            if total > limit:
                raise HatpError(where, f"the file is too large: at most {limit} bytes are read")
        return b"".join(chunks)
    except OSError as err:
        raise HatpError(where, f"cannot read the file: {err.strerror}") from None
    finally:
        os.close(fd)


def is_hddl(text: str) -> bool:
    """HDDL files start with `(define` after comments and whitespace."""
    return bool(_HDDL_START.match(text, _LEADING.match(text).end()))


def _load_hddl(paths: tuple[str, ...], texts: list[str]) -> Domain:
    if len(paths) != 2:
        where = paths[2] if len(paths) > 2 else paths[0]
        raise HatpError(Pos(where, 1, 1), f"HDDL needs two files (domain and problem), got "
                                          f"{len(paths)}")
    from .hddl import parse_hddl  # another module; imported only when HDDL is used
    return parse_hddl(texts[0], paths[0], texts[1], paths[1])


def with_task(domain: Domain, task: str) -> Domain:
    """Replace the problem's tasks by the one `--task` call, keeping the world block."""
    from .parser import parse_task_call
    subtask = parse_task_call(task, TASK_FILE, domain)
    problem = domain.problem or Problem((), (), None, subtask.pos)
    return dataclasses.replace(domain, problem=dataclasses.replace(problem, tasks=(subtask,)))
