"""The one directory the caches keep their files in (parse_cache.py's models and lark's parser,
asp/disk_cache.py's rewritings and tables): `hatp-asp-<uid>` in `$TMPDIR` (or `/tmp` when
TMPDIR is unset or empty), created with mode 0700.

A cached pickle runs code when it is loaded and a cached table decides what the planner
grounds, so a file another user could plant or replace must never be read, and a link another
user could plant must never be followed. Before each use the directory is checked with
`lstat` (a directory, not a link, owned by this user, neither group- nor other-writable),
opened with O_NOFOLLOW, and the open directory checked again to be the one examined: from
then on every file is reached through that descriptor, so a directory renamed or replaced
meanwhile is not used. A directory that fails a check is not used at all: the caches are
off for that run, and the planner computes everything itself. So are they when the
temporary directory is missing or cannot be written. Nothing falls back to another
directory (tempfile's fallback ends in the working directory).

Files are read with O_NOFOLLOW and only if they are regular files of this user; they are
written whole into a new file of the directory (O_CREAT|O_EXCL|O_NOFOLLOW, mode 0600), then
renamed over the old name, so that processes side by side never read half a file.
"""

from __future__ import annotations

import os
import secrets
import stat
from typing import Optional

_READ_LIMIT = 64 << 20          # no cache file is this large; a larger one is not ours


class PrivateDir:
    """The checked directory, open: files are reached through its descriptor only."""

    def __init__(self, fd: int, path: str):
        self.fd = fd
        self.path = path

    def read(self, name: str) -> Optional[bytes]:
        """The bytes of file `name`, if it is a regular file of this user (never a link)."""
        try:
            fd = os.open(name, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC,
                         dir_fd=self.fd)
        except OSError:
            return None
        try:
            st = os.fstat(fd)
            if not stat.S_ISREG(st.st_mode) or st.st_uid != os.getuid() or st.st_size > _READ_LIMIT:
                return None
            with os.fdopen(fd, "rb", closefd=False) as fh:
                return fh.read(_READ_LIMIT + 1)
        except OSError:
            return None
        finally:
            os.close(fd)

    def write(self, name: str, data: bytes) -> bool:
        """Replace file `name` by `data` in one rename; False if it could not be written."""
        tmp = f".{name}.{os.getpid()}.{secrets.token_hex(6)}.tmp"
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC,
                         0o600, dir_fd=self.fd)
        except OSError:
            return False
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
            os.replace(tmp, name, src_dir_fd=self.fd, dst_dir_fd=self.fd)
            return True
        except OSError:
            try:
                os.unlink(tmp, dir_fd=self.fd)
            except OSError:
                pass
            return False

    def close(self) -> None:
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1

    def __enter__(self) -> "PrivateDir":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def base() -> str:
    """The temporary directory the private directory lies in."""
    return os.environ.get("TMPDIR") or "/tmp"


def path() -> str:
    return os.path.join(base(), f"hatp-asp-{os.getuid()}")


def _safe(st: os.stat_result) -> bool:
    return (stat.S_ISDIR(st.st_mode) and st.st_uid == os.getuid()
            and not st.st_mode & (stat.S_IWGRP | stat.S_IWOTH))


def opened() -> Optional[PrivateDir]:
    """The private directory, created if missing and checked, open; None if it cannot be
    made or is not this user's alone (the caller then keeps nothing)."""
    if not hasattr(os, "getuid") or os.open not in os.supports_dir_fd:
        return None
    where = path()
    try:
        try:
            st = os.lstat(where)
        except FileNotFoundError:
            os.mkdir(where, 0o700)
            st = os.lstat(where)
        if not _safe(st):
            return None
        fd = os.open(where, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC)
    except (OSError, ValueError):       # missing or read-only TMPDIR, a NUL in it, ...
        return None
    try:
        now = os.fstat(fd)
    except OSError:
        os.close(fd)
        return None
    if (now.st_dev, now.st_ino) != (st.st_dev, st.st_ino) or not _safe(now):
        os.close(fd)
        return None
    return PrivateDir(fd, where)
