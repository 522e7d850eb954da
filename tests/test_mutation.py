"""Mutated scenario files load or fail with a positioned HatpError, never another exception.

The valid sources are every `scenarios/*.hatp` plus the samples of conftest.py (so the test
works without scenarios). A mutation deletes, duplicates, swaps or inserts tokens (the tokens
of lark's own lexer, so mutations work on real token boundaries) or truncates the text.
Examples: 50 under the default hypothesis profile, 2000 under HYPOTHESIS_PROFILE=long.
tests/test_fuzz_inputs.py applies the same mutations to HDDL files, and mutates plan files.
"""

from __future__ import annotations

from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import SAMPLES
from translator.frontend.checks import check_domain
from translator.errors import HatpError
from translator.frontend.parser import _LARK, parse_hatp

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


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


def load(name: str, text: str):
    domain = parse_hatp(text, name)
    return domain, check_domain(domain)


def test_every_source_is_valid():
    for name, text in SOURCES:
        domain, _ = load(name, text)
        assert domain.methods or domain.actions, name


def test_mutations_change_the_text():
    name, text = SOURCES[0]
    spans = token_spans(text)
    assert len(spans) > 50
    for kind in KINDS:
        assert any(apply_mutation(text, spans, kind, i, 31) != text for i in range(10)), kind
    names = [k for k, s in enumerate(spans) if s[2] == "NAME"]
    renamed = apply_mutation(text, spans, "rename", names[0], 5)
    assert renamed != text
    assert [s[2] for s in token_spans(renamed)] == [s[2] for s in spans]   # syntax kept


@given(mutated_sources())
def test_mutated_sources_load_or_fail_with_a_position(source):
    name, text = source
    try:
        load(name, text)
    except HatpError as err:
        assert err.pos.file == name
        lines = text.split("\n")
        assert 1 <= err.pos.line <= len(lines), str(err)
        assert 1 <= err.pos.col <= len(lines[err.pos.line - 1]) + 1, str(err)
        assert err.message and "Traceback" not in err.message


@settings(max_examples=max(10, settings.default.max_examples // 5))
@given(st.sampled_from(SOURCES), st.integers(0, 10 ** 6))
def test_sources_cut_inside_their_last_block_fail_at_a_position(source, cut):
    """A file cut inside its last block (after the block's first token, before its closing
    '}') can never be complete."""
    name, text = source
    last_block = _LARK.parse(text, start="start").children[-1]
    start, end = last_block.meta.start_pos, text.rindex("}", 0, last_block.meta.end_pos)
    truncated = text[: start + 1 + cut % (end - start)]
    try:
        load(name, truncated)
    except HatpError as err:
        assert err.pos.line >= 1 and err.pos.col >= 1
    else:
        raise AssertionError("a truncated file loaded")


FETCH_DOMAIN = parse_hatp(SAMPLES["fetch.hatp"], "fetch.hatp")


@given(st.lists(st.tuples(st.sampled_from(KINDS), st.integers(0, 100), st.integers(0, 100)),
                min_size=1, max_size=3),
       st.sampled_from(["Fetch(ROBOT, CUP)", "GotoLocation(myself, KITCHEN);", "CheckScan(ROBOT,TABLE,CUP)"]))
def test_mutated_task_options_load_or_fail_inside_the_task_text(mutations, task):
    """`--task` text: success, or an error at `<--task>:1:COL` within the text (or a check
    error about the task, which points at the task too)."""
    from translator.frontend.load import TASK_FILE, with_task
    for kind, i, j in mutations:
        task = apply_mutation(task, token_spans_safe(task), kind, i, j)
    try:
        check_domain(with_task(FETCH_DOMAIN, task))
    except HatpError as err:
        assert err.pos.file == TASK_FILE, str(err)
        assert err.pos.line == 1 and 1 <= err.pos.col <= len(task) + 1, str(err)
