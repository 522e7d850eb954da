"""Mutations of scenario texts on lark's token boundaries (delete, duplicate, swap, insert,
replace, rename, truncate), shared by tests/properties/test_mutation.py,
tests/frontend/test_roundtrip.py and tests/properties/test_fuzz_inputs.py."""

from __future__ import annotations

from pathlib import Path

from hypothesis import strategies as st

from conftest import SAMPLES
from translator.frontend.parser import _LARK

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def valid_sources() -> list[tuple[str, str]]:
    files = sorted(SCENARIOS.glob("*.hatp")) if SCENARIOS.is_dir() else []
    return list(SAMPLES.items()) + [(str(p), p.read_text()) for p in files]


SOURCES = valid_sources()


KINDS = ["delete", "duplicate", "swap", "insert", "replace", "rename", "truncate"]


def token_spans(text: str) -> list[tuple[int, int, str]]:
    """(start, end, terminal name) of the tokens of `text`, comments and spaces left out."""
    return [(t.start_pos, t.end_pos, t.type) for t in _LARK.lex(text)]


def token_spans_safe(text: str) -> list[tuple[int, int, str]]:
    """Token spans of a possibly broken text: the prefix the lexer can read."""
    spans = []
    try:
        for tok in _LARK.lex(text):
            spans.append((tok.start_pos, tok.end_pos, tok.type))
    except Exception:  # a mutation may leave an unterminated string or comment
        pass
    return spans


def apply_mutation(text: str, spans: list[tuple[int, int, str]], kind: str, i: int, j: int) -> str:
    """One mutation; i, j pick tokens (modulo the number of tokens) or a cut point.

    delete / duplicate / swap / insert (token j before token i) / replace (token i by token j)
    / rename (token i by a token of the same kind: keeps the syntax, exercises the checks) /
    truncate (cut after the first token: files start with long comments)."""
    if not spans:
        return text[: i % (len(text) + 1)]
    if kind == "truncate":
        first = spans[0][0]
        return text[: first + i % (len(text) - first + 1)]
    a = spans[i % len(spans)]
    b = spans[j % len(spans)]
    if kind == "rename":
        same = [s for s in spans if s[2] == a[2]]
        b = same[j % len(same)]
    tok_a, tok_b = text[a[0]:a[1]], text[b[0]:b[1]]
    if kind == "delete":
        return text[:a[0]] + text[a[1]:]
    if kind == "duplicate":
        return text[:a[1]] + " " + tok_a + text[a[1]:]
    if kind == "insert":
        return text[:a[0]] + tok_b + " " + text[a[0]:]
    if kind in ("replace", "rename"):
        return text[:a[0]] + tok_b + text[a[1]:]
    first, second = sorted((a, b))
    if first == second:
        return text
    t1, t2 = text[first[0]:first[1]], text[second[0]:second[1]]
    return text[:first[0]] + t2 + text[first[1]:second[0]] + t1 + text[second[1]:]


@st.composite
def mutated_sources(draw) -> tuple[str, str]:
    """(file name, text) of a valid source after 1 to 3 mutations."""
    name, text = draw(st.sampled_from(SOURCES))
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(KINDS + ["rename"] * 3))  # renames reach the checks
        i = draw(st.integers(0, 10 ** 6))
        j = draw(st.integers(0, 10 ** 6))
        text = apply_mutation(text, token_spans_safe(text), kind, i, j)
    return name, text
