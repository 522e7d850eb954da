"""Which statements of the encodings can ever fire for a domain, decided before grounding.

Why: every ground() call prepares anew each statement of the parts it instantiates, whether
or not the statement can derive anything. For the paper's scenarios that preparation was
most of the grounding time: a call of `step(k)` that derives nothing cost 30-45 ms, for 300
statements, and a domain without question actions still paid for their rules.

A statement whose positive body names a predicate that no fact and no live statement can
derive never fires, and dropping it leaves every answer set as it was. So, once `base` is
ground (the translator's facts and the encodings' base rules), the predicates with atoms
are known; a fixpoint over the other parts' statements (a statement is live when every
predicate of its positive body is possible; a live statement makes its head predicates
possible) gives the live statements, and only those are given to clingo for `step(k)` and
`horizon(h)`. Predicates are compared by name and arity only, which is coarse but sound:
a body literal is counted only where it is a plain positive atom (an aggregate, a
conditional literal or a comparison never makes a statement dead), and a head gives the
predicates of its atoms (of a choice's or a disjunction's elements; classical negation
counted as the atom), whatever their conditions.

Reading the encodings' statements with clingo.ast costs about 50 ms (the attribute access
of each node goes through the C library), so the table of statements is kept in the
temporary directory, keyed by the hash of the text and of this module, as lark keeps its
parser and ticks.py its rewriting. `cli.py translate` prints the program as written.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Optional

from clingo import ast
from clingo.symbol import SymbolType

from . import disk_cache

Signature = tuple[str, int]

# statements with a body that a dead predicate in it makes void
_BODIED = ("Rule", "Minimize", "Heuristic", "ShowTerm", "External", "Edge", "ProjectAtom")


@dataclass(frozen=True)
class Statement:
    """One statement of the encodings: the part it belongs to, its text, the predicates its
    positive body needs, and the predicates its head can give."""
    part: str
    params: tuple[str, ...]
    text: str
    needs: tuple[Signature, ...]
    gives: tuple[Signature, ...]


def _functions(node, out: list) -> None:
    """The signature of every predicate atom under node."""
    if isinstance(node, ast.AST):
        if node.ast_type == ast.ASTType.SymbolicAtom:
            _terms(node.symbol, out)
            return
        for key in node.child_keys:
            _functions(getattr(node, key), out)
    elif isinstance(node, (list, tuple, ast.ASTSequence)):
        for x in node:
            _functions(x, out)


def _head_gives(head, out: list) -> None:
    """The predicates a head can derive: its atom, or the atoms of its elements (not their
    conditions, which are read)."""
    t = head.ast_type
    if t == ast.ASTType.Literal:
        _functions(head.atom, out)
    elif t in (ast.ASTType.Aggregate, ast.ASTType.Disjunction):
        for e in head.elements:
            _functions(e.literal, out)
    elif t == ast.ASTType.HeadAggregate:
        for e in head.elements:
            _functions(e.condition.literal, out)


def _terms(term, out: list) -> None:
    t = term.ast_type
    if t == ast.ASTType.Function:
        out.append((term.name, len(term.arguments)))
    elif t == ast.ASTType.Pool:
        for x in term.arguments:
            _terms(x, out)
    elif t == ast.ASTType.UnaryOperation:       # classical negation: -p(X) gives p as well
        _terms(term.argument, out)
    elif t == ast.ASTType.SymbolicTerm and term.symbol.type == SymbolType.Function:
        out.append((term.symbol.name, len(term.symbol.arguments)))


def _needs(body) -> list:
    """The predicates of the plain positive atoms of a body (what must be possible)."""
    out = []
    for lit in body:
        if (lit.ast_type == ast.ASTType.Literal and lit.sign == ast.Sign.NoSign
                and lit.atom.ast_type == ast.ASTType.SymbolicAtom
                and lit.atom.symbol.ast_type == ast.ASTType.Function):
            out.append((lit.atom.symbol.name, len(lit.atom.symbol.arguments)))
    return out


def read_statements(text: str) -> list[Statement]:
    """The statements of a program text, in order, each with its part."""
    stmts: list[Statement] = []
    part = ["base", ()]

    def collect(s):
        kind = str(s.ast_type).split(".")[-1]
        if kind == "Program":
            part[0], part[1] = s.name, tuple(p.name for p in s.parameters)
            return
        if kind == "Comment":
            return
        needs: list = []
        gives: list = []
        if kind in _BODIED:
            needs = _needs(s.body)
        if kind == "Rule":
            _head_gives(s.head, gives)
        elif kind == "External":
            _functions(s.atom, gives)
        stmts.append(Statement(part[0], part[1], str(s), tuple(dict.fromkeys(needs)),
                               tuple(dict.fromkeys(gives))))
    ast.parse_string(text, collect)
    return stmts


_CACHE: dict = {}


def statements(text: str) -> list[Statement]:
    """read_statements(text), kept per process and in the temporary directory."""
    table = _CACHE.get(text)
    if table is None:
        table = disk_cache.cached(
            "rules", __file__, text, read_statements,
            lambda table: [[s.part, s.params, s.text, s.needs, s.gives] for s in table],
            lambda rows: [Statement(p, tuple(ps), t, tuple(map(tuple, n)), tuple(map(tuple, g)))
                          for p, ps, t, n, g in rows])
        _CACHE[text] = table
    return table


def live(table: Iterable[Statement], possible: set[Signature],
         keep_parts: tuple[str, ...] = ("base",)) -> list[Statement]:
    """The statements that can fire: those of keep_parts (ground already: `possible` holds
    what they derived), and the others whose positive body needs only possible predicates,
    to the fixpoint in which the live statements' heads are possible too."""
    table = list(table)
    possible = set(possible)
    alive = {i for i, s in enumerate(table) if s.part in keep_parts}
    changed = True
    while changed:
        changed = False
        for i, s in enumerate(table):
            if i not in alive and all(n in possible for n in s.needs):
                alive.add(i)
                if not possible.issuperset(s.gives):
                    possible.update(s.gives)
                    changed = True
    return [s for i, s in enumerate(table) if i in alive]


def by_part(table: Iterable[Statement], parts: Optional[tuple[str, ...]] = None) -> dict:
    """(part, params) -> the text of its statements, in order (parts=None: every part)."""
    texts: dict = {}
    for s in table:
        if parts is None or s.part in parts:
            texts.setdefault((s.part, s.params), []).append(s.text)
    return {k: "\n".join(v) + "\n" for k, v in texts.items()}


def program(table: Iterable[Statement]) -> str:
    """The statements as one program text, with a `#program` before each part's run."""
    out = []
    cur = None
    for s in table:
        if (s.part, s.params) != cur:
            cur = (s.part, s.params)
            out.append(f"#program {s.part}({','.join(s.params)})." if s.params
                       else f"#program {s.part}.")
        out.append(s.text)
    return "\n".join(out) + "\n"
