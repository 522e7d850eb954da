"""Per-tick predicate names for grounding the encodings tick by tick.

Why: clingo instantiates the rules of `#program step(k)` anew for every k, and the index of
each body literal is built over the whole domain of its predicate. A fluent that carries its
tick as an argument (`holds(V,X,k)`) has a domain that grows with every tick, so grounding
tick k scans the atoms of every earlier tick: on Childsnack p04 a tick that derives nothing
costs 0.04 s at the start and 0.33 s after 60 ticks. Grounding blocks of ticks with the tick
as a variable avoids the rebuilt indexes but makes the whole block one recursive component,
which is worse (docs/architecture.md).

So the encodings stay as they are written (one `#program step(k)`), and this module rewrites
them for grounding only: a predicate whose every occurrence in `step(k)` has the tick at the
same argument (`k`, `k+1`, `k-1`) gets one name per tick with that argument dropped
(`holds(V,X,k+1)` becomes `holds__t6(V,X)` at k = 5), so that each tick's literals index only
that tick's atoms. The rewriting is a bijection on atoms; where an atom is needed under its
written name (a `#show`, a read of the driver, a rule outside `step(k)` that takes the tick
as a variable), a mirror rule `p(X,k) :- p__tk(X).` derives it. Externals keep their names.
`cli.py translate` prints the program as written; this is how it is ground.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from clingo import ast
from clingo.symbol import SymbolType

# atoms the driver reads by name (solve.py) besides the shown ones
DRIVER_READS = {("alive", 1)}

_PLACEHOLDER = re.compile(r"__k(p\d+|m\d+)?\b")


@dataclass
class SplitProgram:
    """`step_text(t)`: the rules of step(k) for tick t with per-tick names (a part with
    parameter k, to be bound to t). The driver grounds base, horizon(h) and the ticks
    before some tick t0 as written, and the ticks from t0 on with per-tick names:
    `bridge(t0)` copies the atoms that the ticks before t0 defined under the written names
    (ticks t0 + the lowest offset to t0 - 1 + the highest head offset) to the per-tick ones."""
    step_template: str
    split: dict = field(default_factory=dict)      # (name, arity) -> tick argument index
    low: int = -1                                  # lowest tick offset in step(k)
    high: int = 1                                  # highest tick offset of a head

    def bridge(self, t0: int) -> str:
        rules = []
        for (name, n), pos in sorted(self.split.items()):
            xs = [f"X{i}" for i in range(n) if i != pos]
            inner = f"({','.join(xs)})" if xs else ""
            for t in range(max(1, t0 + self.low), t0 + self.high):
                args = list(xs)
                args.insert(pos, str(t))
                rules.append(f"{name}__t{t}{inner} :- {name}({','.join(args)}).")
        return "\n".join(rules) + "\n"

    def step_text(self, t: int) -> str:
        def name(m):
            off = m.group(1)
            c = 0 if off is None else (int(off[1:]) if off[0] == "p" else -int(off[1:]))
            return f"__t{t + c}"
        return _PLACEHOLDER.sub(name, self.step_template)


def _is_k(term) -> bool:
    return (term.ast_type == ast.ASTType.SymbolicTerm and term.symbol.type == SymbolType.Function
            and term.symbol.name == "k" and not term.symbol.arguments)


def tick_offset(term):
    """c when the term is k + c (k, k+1, k-1, ...), else None."""
    if _is_k(term):
        return 0
    if (term.ast_type == ast.ASTType.BinaryOperation and _is_k(term.left)
            and term.right.ast_type == ast.ASTType.SymbolicTerm
            and term.right.symbol.type == SymbolType.Number
            and term.operator_type in (ast.BinaryOperator.Plus, ast.BinaryOperator.Minus)):
        c = term.right.symbol.number
        return c if term.operator_type == ast.BinaryOperator.Plus else -c
    return None


def const_tick(term):
    if term.ast_type == ast.ASTType.SymbolicTerm and term.symbol.type == SymbolType.Number:
        return term.symbol.number
    return None


def _atoms(node, out, head=False):
    """Every predicate atom under node, as (function, in a head)."""
    if isinstance(node, ast.AST):
        t = node.ast_type
        if t == ast.ASTType.SymbolicAtom:
            if node.symbol.ast_type == ast.ASTType.Function:
                out.append((node.symbol, head))
            return
        if t == ast.ASTType.Rule:
            _atoms(node.head, out, True)
            _atoms(node.body, out)
            return
        if t in (ast.ASTType.SymbolicTerm, ast.ASTType.Variable, ast.ASTType.BinaryOperation):
            return
        for key in node.child_keys:
            _atoms(getattr(node, key), out, head)
    elif node is not None and not isinstance(node, (str, int)):
        for x in node:
            _atoms(x, out, head)


def _suffix(c: int) -> str:
    return "__k" if c == 0 else (f"__kp{c}" if c > 0 else f"__km{-c}")


class _Rename(ast.Transformer):
    """The atoms of a step(k) statement under their per-tick names (placeholders __k,
    __kp1, __km1 for the offsets, which step_text fills in)."""
    def __init__(self, split):
        self.split = split

    def visit_SymbolicAtom(self, node):
        f = node.symbol
        if f.ast_type != ast.ASTType.Function:
            return node
        pos = self.split.get((f.name, len(f.arguments)))
        if pos is None:
            return node
        rest = [a for i, a in enumerate(f.arguments) if i != pos]     # terms hold no atoms
        name = f.name + _suffix(tick_offset(f.arguments[pos]))
        return node.update(symbol=f.update(name=name, arguments=rest))

    def visit_External(self, node):     # externals keep their names; their conditions not
        return node.update(body=[self(b) for b in node.body])


def split_program(text: str) -> SplitProgram:
    """The step(k) part of `text` (parts base, step(k), horizon(h)) with per-tick names."""
    stmts = []
    part = ["base"]

    def collect(s):
        if s.ast_type == ast.ASTType.Program:
            part[0] = s.name
            return
        found = []
        _atoms(s.atom if s.ast_type == ast.ASTType.External else s, found)
        stmts.append((part[0], s, [(f.name, len(f.arguments), f.arguments, h) for f, h in found]))
    ast.parse_string(text, collect)

    # the tick argument of each predicate: the same k-expression position in every
    # occurrence in step(k). Never split: externals (the driver assigns them by name), and
    # what a rule outside step(k) defines with a variable tick
    cand: dict = {}
    fixed = set()
    shown = set()
    other_heads = []
    for p, s, atoms in stmts:
        if s.ast_type == ast.ASTType.ShowSignature:
            shown.add((s.name, s.arity))
        if s.ast_type == ast.ASTType.External:
            fixed.update((n, a) for n, a, _, _ in atoms)
            continue
        for name, n, args, head in atoms:
            sig = (name, n)
            if p != "step":
                if head:
                    other_heads.append((sig, args))
                continue
            pos = {i for i, a in enumerate(args) if tick_offset(a) is not None}
            cand[sig] = pos if sig not in cand else cand[sig] & pos
    split = {sig: min(pos) for sig, pos in cand.items() if pos and sig not in fixed}
    for sig, args in other_heads:
        if sig in split and const_tick(args[split[sig]]) is None:
            del split[sig]

    # where an atom is defined: the offsets of its heads in step(k). A mirror is derived
    # there, so that each mirrored atom is defined in one ground step only (clingo forbids
    # redefining an atom after a solve)
    offsets: dict = {}
    for p, s, atoms in stmts:
        for name, n, args, head in atoms:
            if p == "step" and head and (name, n) in split:
                offsets.setdefault((name, n), set()).add(tick_offset(args[split[(name, n)]]))

    # mirrored: what is shown or read by the driver, and what a rule outside step(k) reads
    # (the driver grounds base and horizon(h) as written)
    need_mirror = {sig for sig in shown | DRIVER_READS if sig in split}
    need_mirror |= {(name, n) for p, _, atoms in stmts if p != "step"
                    for name, n, _, head in atoms if not head and (name, n) in split}
    out = []
    for p, s, atoms in stmts:
        if p == "step":
            split_here = any((name, n) in split for name, n, _, _ in atoms)
            out.append(str(_Rename(split)(s)) if split_here else str(s))

    # mirrors: the written name of each atom of a predicate that is read under it
    for sig in sorted(need_mirror):
        name, n = sig
        pos = split[sig]
        xs = [f"X{i}" for i in range(n) if i != pos]
        inner = f"({','.join(xs)})" if xs else ""
        for c in sorted(offsets.get(sig, ())):
            args = list(xs)
            args.insert(pos, "k" if c == 0 else f"k{c:+d}")
            out.append(f"{name}({','.join(args)}) :- {name}{_suffix(c)}{inner}.")
    low = min([tick_offset(args[split[(name, n)]]) for p, _, atoms in stmts if p == "step"
               for name, n, args, _ in atoms if (name, n) in split] + [0])
    high = max([c for cs in offsets.values() for c in cs] + [0])
    return SplitProgram(step_template="\n".join(out) + "\n", split=split, low=low, high=high)
