"""The files of the caches kept between processes (parse_cache.py's models, asp/disk_cache.py's
rewritings and tables) are bounded: every distinct text adds one, and a sweep over generated
domains would otherwise leave thousands in the temporary directory (1,213 models, 9 MB, after
a few sessions of this project's tests). The least recently used go first: a hit refreshes
its file's time."""

from __future__ import annotations

import os
from pathlib import Path

KEEP = 256      # files of one kind; a miss that writes the 257th removes the oldest


def used(path) -> None:
    """A cache hit: the file is the most recently used of its kind."""
    try:
        os.utime(path)
    except OSError:
        pass


def trim(directory, pattern: str) -> None:
    """Remove the least recently used files matching pattern in directory beyond KEEP."""
    keep = KEEP
    try:
        files = []
        for p in Path(directory).glob(pattern):
            try:
                files.append((p.stat().st_mtime, p))
            except OSError:
                pass                # removed by another process meanwhile
        files.sort()
        for _, p in files[:max(0, len(files) - keep)]:
            try:
                p.unlink()
            except OSError:
                pass
    except OSError:
        pass
