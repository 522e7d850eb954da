"""The parsed model of a HATP file, and lark's compiled parser, kept between processes.

Importing lark, loading the parser and parsing take about 0.1 s of every command-line run,
more than the planning of the paper's scenarios: a robot that plans again, or a sweep over
one domain, parses the same text every time. So the model parse_hatp() makes of a text is
pickled into this user's private cache directory (private_dir.py), keyed by the text, its
file name (every position names it) and the sources of the modules that make and hold the
model, so that a change to any of them parses anew. Only a successful parse is kept; errors
are always reported by the parser. When a text is not kept, lark's parser is needed: building
it from the grammar takes about 0.16 s, loading it 0.02 s, so it is kept there too
(lark_parser), keyed by the grammar, the options and the versions of lark and Python.

A pickle runs code when it is loaded, so both are loaded only from that directory, which is
checked to be this user's alone before each use; when it is not, nothing is kept.
`HATP_ASP_PARSE_CACHE=0` turns both off. At most cache_files.KEEP files of each kind are kept,
the least recently used removed first.
"""

from __future__ import annotations

import hashlib
import io
import os
import pickle
import sys
from pathlib import Path
from typing import Any, Callable

from ..cache import files as cache_files, private_dir
from ..model import Domain

_HERE = Path(__file__).resolve().parent
# what the pickled model depends on: the parser and its grammar, the model's classes (paths
# relative to the translator package)
_SOURCES = ("frontend/parser.py", "frontend/hatp_builder.py", "frontend/grammar.lark", "model.py",
            "errors.py", "frontend/lark_import.py", "frontend/parse_cache.py", "cache/files.py")


def _enabled() -> bool:
    return os.environ.get("HATP_ASP_PARSE_CACHE", "1") != "0"


def parsed(text: str, path: str, parse: Callable[[str, str], Domain]) -> Domain:
    """parse(text, path), or the model kept for the same text, file name and sources."""
    directory = private_dir.opened() if _enabled() else None
    if directory is None:
        return parse(text, path)
    with directory:
        digest = hashlib.sha256()
        for name in _SOURCES:
            digest.update((_HERE.parent / name).read_bytes())
        digest.update(os.fsencode(path) + b"\0" + text.encode())
        name = f"model-{digest.hexdigest()[:32]}.pickle"
        data = directory.read(name)
        if data is not None:
            try:
                domain = pickle.loads(data)
                if isinstance(domain, Domain):
                    cache_files.used(directory, name)
                    return domain
            except Exception:      # truncated, or from classes that changed: parse
                pass
        domain = parse(text, path)
        try:
            buf = io.BytesIO()
            _Pickler(buf, protocol=pickle.HIGHEST_PROTOCOL).dump(domain)
        except (pickle.PicklingError, RecursionError):
            return domain
        if directory.write(name, buf.getvalue()):
            cache_files.trim(directory, "model-*.pickle")
        return domain


class _Pickler(pickle.Pickler):
    """Names the parser took from the text are lark tokens (str subclasses): kept as plain
    strings, equal to them, so that loading the model does not import lark."""

    def reducer_override(self, obj):
        from .lark_import import Token
        if isinstance(obj, Token):
            return str, (str(obj),)
        return NotImplemented


def lark_parser(grammar: str, **options: Any):
    """Lark(grammar, **options), or the parser kept for the same grammar, options and versions
    (lark's own `cache=True` would keep it at a fixed name directly in the temporary
    directory, and load whatever lies there)."""
    from .lark_import import Lark, lark
    key = hashlib.sha256("\0".join([grammar, repr(sorted(options.items())), lark.__version__,
                                    sys.version]).encode()).hexdigest()[:32]
    name = f"lark-{key}.pickle"
    directory = private_dir.opened() if _enabled() else None
    if directory is None:
        return Lark(grammar, **options)
    with directory:
        data = directory.read(name)
        if data is not None:
            try:
                parser = Lark.load(io.BytesIO(data))
                cache_files.used(directory, name)
                return parser
            except Exception:      # truncated, or another lark's: built anew
                pass
        parser = Lark(grammar, **options)
        buf = io.BytesIO()
        try:
            parser.save(buf)
        except Exception:
            return parser
        if directory.write(name, buf.getvalue()):
            cache_files.trim(directory, "lark-*.pickle")
        return parser
