"""The parsed model of a HATP file, kept between processes, as lark keeps its parser.

Importing lark, loading the parser and parsing take about 0.1 s of every command-line run,
more than the planning of the paper's scenarios: a robot that plans again, or a sweep over
one domain, parses the same text every time. So the model parse_hatp() makes of a text is
pickled into a cache directory, keyed by the text, its file name (every position names it)
and the sources of the modules that make and hold the model, so that a change to any of them
parses anew. Only a successful parse is kept; errors are always reported by the parser.

A pickle runs code when it is loaded, so the directory is one of this user's own that no one
else can write (created with mode 0700; anything else is not used, and the text is parsed).
`HATP_ASP_PARSE_CACHE=0` turns the cache off. At most cache_files.KEEP models are kept, the
least recently used removed first.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import stat
import tempfile
from pathlib import Path
from typing import Callable, Optional

from . import cache_files
from .model import Domain

_HERE = Path(__file__).resolve().parent
# what the pickled model depends on: the parser and its grammar, the model's classes
_SOURCES = ("parser.py", "grammar.lark", "model.py", "errors.py", "lark_import.py",
            "parse_cache.py", "cache_files.py")


def parsed(text: str, path: str, parse: Callable[[str, str], Domain]) -> Domain:
    """parse(text, path), or the model kept for the same text, file name and sources."""
    directory = _directory()
    if directory is None:
        return parse(text, path)
    digest = hashlib.sha256()
    for name in _SOURCES:
        digest.update((_HERE / name).read_bytes())
    digest.update(path.encode() + b"\0" + text.encode())
    file = directory / f"model-{digest.hexdigest()[:32]}.pickle"
    try:
        with open(file, "rb") as fh:
            domain = pickle.load(fh)
        if isinstance(domain, Domain):
            cache_files.used(file)
            return domain
    except Exception:          # missing, truncated, or from classes that changed: parse
        pass
    domain = parse(text, path)
    try:
        tmp = file.with_name(f"{file.name}.{os.getpid()}")
        with open(tmp, "wb") as fh:
            _Pickler(fh, protocol=pickle.HIGHEST_PROTOCOL).dump(domain)
        os.replace(tmp, file)
        cache_files.trim(directory, "model-*.pickle")
    except (OSError, pickle.PicklingError, RecursionError):
        pass
    return domain


class _Pickler(pickle.Pickler):
    """Names the parser took from the text are lark tokens (str subclasses): kept as plain
    strings, equal to them, so that loading the model does not import lark."""

    def reducer_override(self, obj):
        from .lark_import import Token
        if isinstance(obj, Token):
            return str, (str(obj),)
        return NotImplemented


def _directory() -> Optional[Path]:
    """This user's cache directory in the temporary directory, if it is safe to load from."""
    if os.environ.get("HATP_ASP_PARSE_CACHE", "1") == "0" or not hasattr(os, "getuid"):
        return None
    directory = Path(tempfile.gettempdir()) / f"hatp-asp-{os.getuid()}"
    try:
        directory.mkdir(mode=0o700, exist_ok=True)
        st = os.lstat(directory)
    except OSError:
        return None
    if not stat.S_ISDIR(st.st_mode) or st.st_uid != os.getuid() or st.st_mode & 0o022:
        return None            # not ours alone (or a link): never load a pickle from it
    return directory
