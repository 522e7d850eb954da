"""Mutation check of the ASP encodings: a core rule dropped must make some encoding unit test
fail (the tests see the rule). Run by hand for the report with
    python -m pytest -q tests/asp/test_asp_mutation.py -s
which prints, per mutation, the encoding tests that fail."""

from __future__ import annotations

import pytest

import translator.asp.solve.program as S
import test_asp_encoding as T

MUTATIONS = {
    # inertia of atom and set values (state.lp)
    "inertia": ["believes(Ag,V,X,k+1) :- believes(Ag,V,X,k), not written(k,Ag,V).",
                "bmember(Ag,V,X,k+1)  :- bmember(Ag,V,X,k), not written(k,Ag,V)."],
    # the information type of Table 1 (beliefs.lp)
    "information": ["incons(k,P,V,information)   :- cread(k,P,V), believes(P,V,unknown,k)."],
    # the goal skip (decomposition.lp)
    "goal-skip": ["skip(k)   :- frontc(k,G), goal(G,R), passed(R,k)."],
}


def _tests():
    return [getattr(T, n) for n in dir(T) if n.startswith("test_")]


@pytest.mark.parametrize("name", sorted(MUTATIONS))
def test_mutation_is_killed(name, monkeypatch):
    original = S.encodings_text()
    mutated = original
    for rule in MUTATIONS[name]:
        assert rule in mutated, rule
        mutated = mutated.replace(rule, "% dropped: " + rule)
    monkeypatch.setattr(S, "encodings_text", lambda: mutated)
    failed = []
    for fn in _tests():
        try:
            fn()
        except Exception:
            failed.append(fn.__name__)
    print(f"\nmutation {name}: {len(failed)} failing: {', '.join(failed)}")
    assert failed
