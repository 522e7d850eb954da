"""The files of the caches kept between processes (parse_cache.py's models and lark's parser,
asp/disk_cache.py's rewritings and tables) are bounded: every distinct text adds one, and a
sweep over generated domains would otherwise leave thousands in the cache directory (1,213
models, 9 MB, after a few sessions of this project's tests). The least recently used go
first: a hit refreshes its file's time. Files are named and reached through the open private
directory (private_dir.py), never by a path that could lead elsewhere."""

from __future__ import annotations

import fnmatch
import os
import time

from .private_dir import PrivateDir

KEEP = 256      # files of one kind; a miss that writes the 257th removes the oldest
STALE = 3600    # seconds after which a temporary file (private_dir.py) is a dead writer's


def used(directory: PrivateDir, name: str) -> None:
    """A cache hit: the file is the most recently used of its kind."""
    try:
        os.utime(name, dir_fd=directory.fd, follow_symlinks=False)
    except OSError:
        pass


def trim(directory: PrivateDir, pattern: str) -> None:
    """Remove the least recently used files matching pattern in directory beyond KEEP, and
    the temporary files of writers that ended before renaming theirs."""
    try:
        listed = os.listdir(directory.fd)
    except OSError:
        return
    files, doomed = [], []
    for name in listed:
        kept = fnmatch.fnmatchcase(name, pattern)
        temporary = name.startswith(".") and name.endswith(".tmp")
        if not (kept or temporary):
            continue
        try:
            mtime = os.stat(name, dir_fd=directory.fd, follow_symlinks=False).st_mtime
        except OSError:
            continue            # removed by another process meanwhile
        if kept:
            files.append((mtime, name))
        elif mtime < time.time() - STALE:
            doomed.append(name)
    files.sort()
    for name in [n for _, n in files[:max(0, len(files) - KEEP)]] + doomed:
        try:
            os.unlink(name, dir_fd=directory.fd)
        except OSError:
            pass
