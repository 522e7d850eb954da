"""The encodings name every variable of a positive body literal: gringo projects an anonymous
variable (`_`) out of such a literal with an auxiliary rule per ground atom, and in the
incremental program those are ground again at every tick (docs/architecture.md, "Named
variables"). Rover p04 to 100 ticks: grounding 19.6-20.0 s with `_`, 13.6-15.7 s without,
1.28 M ground atoms to 0.74 M. `_` stays where it costs nothing: in negative literals, in
aggregates and in weak constraints."""

from __future__ import annotations

import pathlib

import clingo
from clingo import ast

ENCODINGS = pathlib.Path(__file__).resolve().parents[2] / "encodings"


def anonymous_in_positive_bodies(text: str) -> list[str]:
    found: list[str] = []

    def has_anonymous(node) -> bool:
        hit = []

        class Visit(ast.Transformer):
            def visit_Variable(self, v):
                if v.name == "_":
                    hit.append(v)
                return v
        Visit()(node)
        return bool(hit)

    def on(stm):
        if stm.ast_type != ast.ASTType.Rule:
            return
        for lit in stm.body:
            if lit.ast_type == ast.ASTType.Literal and lit.sign == ast.Sign.NoSign \
                    and lit.atom.ast_type == ast.ASTType.SymbolicAtom and has_anonymous(lit.atom):
                found.append(f"{stm.location.begin.line}: {stm}")
    ast.parse_string(text, on)
    return found


def test_no_anonymous_variable_in_a_positive_body_literal():
    for path in sorted(ENCODINGS.glob("*.lp")):
        if path.name == "hatp.lp":      # the manifest: comments and #include lines only
            continue
        assert anonymous_in_positive_bodies(path.read_text()) == [], path.name


def test_the_check_sees_one():
    assert anonymous_in_positive_bodies("#program step(k).\nfront(k,G) :- lfront(k,_,G).\n")
    assert not anonymous_in_positive_bodies("front(k,G) :- lfront(k,N,G), not gone(_).\n")
