"""What is computed from a program text and kept between processes, as lark's parser is: the
per-tick rewriting (ticks.py) and the table of statements (prune.py), as JSON files in this
user's private cache directory (private_dir.py: checked before each use, files written by one
rename). The key is the hash of the text and of the module that computes the result, so that
a change to either computes it anew. At most cache_files.KEEP files of a kind are kept, the
least recently used removed first."""

from __future__ import annotations

import hashlib
import json
from typing import Any, Callable, TypeVar

from ..cache import files as cache_files, private_dir

T = TypeVar("T")


def cached(kind: str, module_file: str, text: str, compute: Callable[[str], T],
           encode: Callable[[T], Any], decode: Callable[[Any], T]) -> T:
    """decode() of the file kept for (kind, text), else compute(text), written there. A file
    that does not decode is computed anew; without a usable private directory nothing is
    kept."""
    with open(module_file, "rb") as fh:
        key = hashlib.sha256(fh.read() + text.encode()).hexdigest()[:32]
    name = f"{kind}-{key}.json"
    directory = private_dir.opened()
    if directory is None:
        return compute(text)
    with directory:
        data = directory.read(name)
        if data is not None:
            try:
                result = decode(json.loads(data))
                cache_files.used(directory, name)
                return result
            except (ValueError, KeyError, TypeError, RecursionError):
                pass
        result = compute(text)
        if directory.write(name, json.dumps(encode(result)).encode()):
            cache_files.trim(directory, f"{kind}-*.json")
        return result
