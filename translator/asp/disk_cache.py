"""What is computed from a program text and kept between processes in the temporary
directory, as lark keeps its parser: the per-tick rewriting (ticks.py) and the table of
statements (prune.py). The key is the hash of the text and of the module that computes the
result, so that a change to either computes it anew. At most cache_files.KEEP files of a kind
are kept, the least recently used removed first."""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from typing import Any, Callable, TypeVar

from .. import cache_files

T = TypeVar("T")


def cached(kind: str, module_file: str, text: str, compute: Callable[[str], T],
           encode: Callable[[T], Any], decode: Callable[[Any], T]) -> T:
    """decode() of the file kept for (kind, text), else compute(text), written there (one
    atomic replace, so that processes side by side never read half a file). A file that
    does not decode is computed anew; a directory that cannot be written is not needed."""
    with open(module_file, "rb") as fh:
        key = hashlib.sha256(fh.read() + text.encode()).hexdigest()[:32]
    path = os.path.join(tempfile.gettempdir(), f"hatp-asp-{kind}-{key}.json")
    try:
        with open(path) as fh:
            result = decode(json.load(fh))
        cache_files.used(path)
        return result
    except (OSError, ValueError, KeyError, TypeError):
        pass
    result = compute(text)
    try:
        tmp = f"{path}.{os.getpid()}"
        with open(tmp, "w") as fh:
            json.dump(encode(result), fh)
        os.replace(tmp, path)
        cache_files.trim(tempfile.gettempdir(), f"hatp-asp-{kind}-*.json")
    except OSError:
        pass
    return result
