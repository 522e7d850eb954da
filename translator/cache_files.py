"""The files of the caches kept between processes (parse_cache.py's models and lark's parser,
asp/disk_cache.py's rewritings and tables) are bounded: every distinct text adds one, and a
sweep over generated domains would otherwise leave thousands in the cache directory (1,213
models, 9 MB, after a few sessions of this project's tests). The least recently used go
first: a hit refreshes its file's time. Files are named and reached through the open private
directory (private_dir.py), never by a path that could lead elsewhere."""

from __future__ import annotations

import fnmatch
import os

from .private_dir import PrivateDir

KEEP = 256      # files of one kind; a miss that writes the 257th removes the oldest


def used(directory: PrivateDir, name: str) -> None:
    """A cache hit: the file is the most recently used of its kind."""
    try:
        os.utime(name, dir_fd=directory.fd, follow_symlinks=False)
    except OSError:
        pass


def trim(directory: PrivateDir, pattern: str) -> None:
    """Remove the least recently used files matching pattern in directory beyond KEEP."""
    try:
        names = [n for n in os.listdir(directory.fd) if fnmatch.fnmatchcase(n, pattern)]
    except OSError:
        return
    files = []
    for name in names:
        try:
            files.append((os.stat(name, dir_fd=directory.fd, follow_symlinks=False).st_mtime, name))
        except OSError:
            pass                # removed by another process meanwhile
    files.sort()
    for _, name in files[:max(0, len(files) - KEEP)]:
        try:
            os.unlink(name, dir_fd=directory.fd)
        except OSError:
            pass
