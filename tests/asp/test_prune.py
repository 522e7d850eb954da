"""Statements that cannot fire are left out before grounding (translator/asp/prune.py): the
fixpoint over predicates, which statements a domain keeps, and that the plans and their
costs are those of the encodings as written."""

from __future__ import annotations

import os

import pytest

import translator.asp.prune as P
from translator.asp import disk_cache
import translator.asp.solve as S
from translator.frontend.load import load_scenario
from translator.options import PlanOptions

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

PROGRAM = """
#program base.
fact(1).
#program step(k).
c(k) :- b(k).
b(k) :- a(k).
a(k) :- fact(X), k > X.
dead(k) :- nothing(k).
also_dead(k) :- dead(k), a(k).
:- dead(k).
neg(k) :- a(k), not nothing(k).
agg(k) :- a(k), #count { X: nothing(X) } = 0.
#external ext(k).
from_ext(k) :- ext(k).
#program horizon(h).
late(h) :- c(h).
"""


def _kept(program, possible):
    return {s.text for s in P.live(P.read_statements(program), possible) if s.part != "base"}


def test_the_fixpoint_keeps_what_can_fire_in_any_order_of_statements():
    kept = _kept(PROGRAM, {("fact", 1)})       # what the ground base part holds
    # c needs b, written before the rule for b, which needs a: all three are kept
    assert {"c(k) :- b(k).", "b(k) :- a(k).", "late(h) :- c(h)."} <= kept
    # what needs a predicate nothing derives goes, with what needs what it would derive
    assert not any(t.startswith(("dead(", "also_dead(", "#false :- dead(")) for t in kept)
    # negation, aggregates and externals never make a statement dead
    assert {"neg(k) :- a(k); not nothing(k).", "from_ext(k) :- ext(k).", "#external ext(k). [false]"} <= kept
    assert any(t.startswith("agg(k)") for t in kept)
    # without the fact, the chain from a goes
    assert not any(t.startswith(("c(", "b(", "late(")) for t in _kept(PROGRAM, set()))
    assert "from_ext(k) :- ext(k)." in _kept(PROGRAM, set())


def test_the_statement_table_is_kept_and_read_back_the_same(tmp_path, monkeypatch):
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    tmp_path = tmp_path / f"hatp-asp-{os.getuid()}"     # the private cache directory
    P._CACHE.clear()
    first = P.statements(PROGRAM)
    assert len(list(tmp_path.glob("rules-*.json"))) == 1
    P._CACHE.clear()
    assert P.statements(PROGRAM) == first
    # a file that does not decode (another version's, half written) is computed anew
    (path,) = tmp_path.glob("rules-*.json")
    path.write_text('[["step"]]')
    P._CACHE.clear()
    assert P.statements(PROGRAM) == first


def test_the_kept_files_of_a_kind_are_bounded(tmp_path, monkeypatch):
    from translator.cache import files as cache_files
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    tmp_path = tmp_path / f"hatp-asp-{os.getuid()}"     # the private cache directory
    monkeypatch.setattr(cache_files, "KEEP", 2)
    computed = []

    def run(text):
        return disk_cache.cached("test", __file__, text, lambda t: computed.append(t) or t,
                                 lambda r: r, lambda r: r)
    for t, text in enumerate(["one", "two"], 1):
        run(text)
        (path,) = [p for p in tmp_path.glob("test-*.json") if os.stat(p).st_mtime > 1000]
        os.utime(path, (t * 100, t * 100))
    run("one")                          # a hit: "one" is now the most recently used
    run("three")                        # written; "two", the least recently used, removed
    assert len(list(tmp_path.glob("test-*.json"))) == 2
    computed.clear()
    run("one")
    run("three")
    run("two")
    assert computed == ["two"]
    assert len(list(tmp_path.glob("*.json"))) == 2


def _session(name, **kw):
    domain, _ = load_scenario([os.path.join(ROOT, "scenarios", name)])
    return S.AspSession(domain, PlanOptions(**kw))


def test_a_domain_without_question_actions_grounds_no_question_rules():
    without = {s.text for s in _session("clean_table_7.hatp").statements if s.part != "base"}
    with_q = {s.text for s in _session("question_in_select.hatp").statements}
    ask = "qaction(k,G) :- qagent(k,Q); qv(k,V); qact(Q,V,G)."
    assert ask not in without and ask in with_q
    table = [s for s in P.statements(S.encodings_text()) if s.part != "base"]
    assert ask in {s.text for s in table}
    assert len(without) < 0.6 * len(table)


@pytest.mark.parametrize("name", ["clean_table_7.hatp", "question_in_select.hatp",
                                  "effort_balancing.hatp", "figure3.hatp", "handover.hatp",
                                  "copresence.hatp", "wasted_time.hatp", "recursion.hatp"])
def test_plans_and_the_ground_program_are_those_of_the_encodings_as_written(name, monkeypatch):
    pruned = _session(name).solve()
    monkeypatch.setattr(P, "live", lambda table, possible, keep_parts=("base",): list(table))
    whole = _session(name).solve()
    assert (pruned.report, pruned.optimal, pruned.objective) == (whole.report, whole.optimal,
                                                                  whole.objective)
    # the same program, up to what the grounder simplifies once it knows a predicate has
    # no rule (`not hasunk(R,k)` goes where nothing derives hasunk/2): never more rules
    assert pruned.stats["rules"] <= whole.stats["rules"]
    assert pruned.stats["horizons"] == whole.stats["horizons"]
