"""HDDL text -> s-expressions: atoms and parenthesised lists, each with its position.

`read_sexps(text, filename)` gives a file's top-level s-expressions, or a positioned HatpError
for a ')' with no '(' open, a '(' never closed, or parentheses nested more than MAX_NESTING
levels deep. The tokens come from a lark grammar's lexer; `read_sexps_lalr` reads the same
through lark's full LALR parser (slower; the tests check that the two agree). The s-expressions
are all the HDDL front end (hddl.py and the hddl_*.py modules) reads.
"""

from __future__ import annotations

from typing import Optional, Union

from ..errors import HatpError
from .lark_import import Lark, Token, Transformer, UnexpectedEOF, UnexpectedInput, UnexpectedToken
from ..model import Pos

_GRAMMAR = r"""
start: _sexp*
_sexp: list | ATOM
list: LPAR _sexp* RPAR
LPAR: "("
RPAR: ")"
ATOM: /[^\s();]+/
_SKIP: /(\s|;[^\n]*)+/
%ignore _SKIP
"""


class Atom:
    """A symbol or number, with its position; `low` is the lower-cased text (for look-ups)."""
    __slots__ = ("text", "low", "pos")

    def __init__(self, text: str, pos: Pos):
        self.text = text
        self.low = text.lower()
        self.pos = pos

    def __repr__(self) -> str:
        return self.text


class SList:
    """A parenthesised list, with the position of its `(`."""
    __slots__ = ("items", "pos")

    def __init__(self, items: list, pos: Pos):
        self.items = items
        self.pos = pos

    def __len__(self) -> int:
        return len(self.items)

    def __getitem__(self, i):
        return self.items[i]

    def __repr__(self) -> str:
        return "(" + " ".join(map(repr, self.items)) + ")"

    def head(self) -> Optional[str]:
        """The lower-cased first atom, or None."""
        if self.items and isinstance(self.items[0], Atom):
            return self.items[0].low
        return None


SExp = Union[Atom, SList]


class _Build(Transformer):
    def __init__(self, filename: str):
        super().__init__()
        self.filename = filename

    def start(self, items):
        return items

    def list(self, items):
        lpar = items[0]
        return SList(items[1:-1], Pos(self.filename, lpar.line, lpar.column))

    def ATOM(self, tok: Token):
        return Atom(str(tok), Pos(self.filename, tok.line, tok.column))


_parser_cache: dict[str, Lark] = {}


def _lark() -> Lark:
    p = _parser_cache.get("p")
    if p is None:
        p = Lark(_GRAMMAR, parser="lalr", lexer="basic")
        _parser_cache["p"] = p
    return p


# The deepest parentheses may nest (docs/hddl.md, "Limits"). The reader below is iterative, but
# what reads its lists (the HDDL reader, the checks, both planners, the validator) recurses;
# refusing deeper text here, once, keeps every later walk within Python's recursion limit.
# The IPC 2020 files nest at most 5 levels; the whole pipeline is tested at this depth
# (tests/cli/test_no_traceback.py).
MAX_NESTING = 64


def read_sexps(text: str, filename: str) -> list[SExp]:
    """The top-level s-expressions of a file; a syntax error is a positioned HatpError.

    The tokens (with their positions) come from the lark grammar's lexer; matching the
    parentheses of that token stream is done here, which is about three times faster than
    lark's LALR parser on the large IPC problems and gives better messages (the unclosed '(').
    `read_sexps_lalr` is the same through the full grammar (the tests check they agree)."""
    stack: list[tuple[Token, list]] = []
    top: list = []
    cur = top
    for tok in _lark().lex(text):
        ty = tok.type
        if ty == "ATOM":
            cur.append(Atom(str(tok), Pos(filename, tok.line, tok.column)))
        elif ty == "LPAR":
            if len(stack) >= MAX_NESTING:
                raise HatpError(Pos(filename, tok.line, tok.column),
                                f"parentheses nested more than {MAX_NESTING} levels deep: "
                                f"expected a flatter expression")
            stack.append((tok, cur))
            cur = []
        else:  # RPAR
            if not stack:
                raise HatpError(Pos(filename, tok.line, tok.column),
                                "unexpected ')': no '(' is open here")
            lpar, outer = stack.pop()
            outer.append(SList(cur, Pos(filename, lpar.line, lpar.column)))
            cur = outer
    if stack:
        lpar = stack[0][0]
        raise HatpError(Pos(filename, lpar.line, lpar.column),
                        "expected ')' to close this '(' before the end of the file")
    return top


def read_sexps_lalr(text: str, filename: str) -> list[SExp]:
    """read_sexps through lark's LALR parser and a transformer (slower; same result)."""
    try:
        tree = _lark().parse(text)
    except UnexpectedEOF:
        raise HatpError(_unclosed(text, filename),
                        "expected ')' to close this '(' before the end of the file")
    except UnexpectedToken as e:
        if e.token.type == "$END":
            raise HatpError(_unclosed(text, filename),
                            "expected ')' to close this '(' before the end of the file")
        raise HatpError(Pos(filename, e.line, e.column),
                        f"unexpected {str(e.token)!r}: no '(' is open here")
    except UnexpectedInput as e:  # pragma: no cover - the grammar has no other failure
        raise HatpError(Pos(filename, getattr(e, "line", 1), getattr(e, "column", 1)),
                        "syntax error")
    return _Build(filename).transform(tree)


def _unclosed(text: str, filename: str) -> Pos:
    """The position of the first '(' that is never closed (using lark's lexer)."""
    stack: list[Token] = []
    for tok in _lark().lex(text):
        if tok.type == "LPAR":
            stack.append(tok)
        elif tok.type == "RPAR" and stack:
            stack.pop()
    if stack:
        return Pos(filename, stack[0].line, stack[0].column)
    lines = text.split("\n")
    return Pos(filename, len(lines), len(lines[-1]) + 1)
