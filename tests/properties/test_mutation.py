"""Mutated scenario files load or fail with a positioned HatpError, never another exception.

The valid sources are every `scenarios/*.hatp` plus the samples of conftest.py (so the test
works without scenarios). A mutation deletes, duplicates, swaps or inserts tokens (the tokens
of lark's own lexer, so mutations work on real token boundaries) or truncates the text.
Examples: 50 under the default hypothesis profile, 2000 under HYPOTHESIS_PROFILE=long.
tests/properties/test_fuzz_inputs.py applies the same mutations to HDDL files, and mutates plan files.
"""

from __future__ import annotations

from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import SAMPLES
from translator.frontend.checks import check_domain
from translator.errors import HatpError
from translator.frontend.parser import _LARK, parse_hatp

from mutations import KINDS, SOURCES, apply_mutation, mutated_sources, token_spans, token_spans_safe  # noqa: E402,F401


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
