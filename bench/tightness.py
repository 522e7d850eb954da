"""Positive loops of the ground program: is the program tight, and where is it not?

    python bench/tightness.py SCENARIO... [--horizon H] [--encodings DIR] [--show N]

A ground program is tight when its positive dependency graph (head <- positive body atom)
has no cycle. clasp then needs no unfounded-set check; a non-tight one pays for that check at
every propagation, over every atom of every loop (clasp's statistic `ufs_nodes`). This script
grounds the scenario as the ASP planner does, up to step(H+1) and horizon(H) (default: the
translator's fewest ticks), records the ground rules through a clingo Observer and prints
the strongly connected components of more than one atom: how many, their sizes, the
predicates in them, and the atoms of the largest. Exit 0: tight; 1: loops; 2: bad input.
--encodings grounds another encodings directory (a variant under study) with the same facts.

docs/architecture.md, "Positive loops", tells what the loops were and how they went.
"""

from __future__ import annotations

import argparse
import collections
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


class RuleRecorder:
    """clingo Observer: the positive dependency edges of the ground rules."""

    def __init__(self) -> None:
        self.deps: dict[int, set[int]] = collections.defaultdict(set)

    def rule(self, choice, head, body) -> None:
        for h in head:
            self.deps[h].update(l for l in body if l > 0)

    def weight_rule(self, choice, head, lower, body) -> None:
        for h in head:
            self.deps[h].update(l for l, _ in body if l > 0)


def loops(deps: dict[int, set[int]]) -> list[list[int]]:
    """The strongly connected components with more than one node (Tarjan, iterative)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    stack: list[int] = []
    on: set[int] = set()
    found: list[list[int]] = []
    counter = 0
    for root in list(deps):
        if root in index:
            continue
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on.add(root)
        work = [(root, iter(deps.get(root, ())))]
        while work:
            v, it = work[-1]
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(deps.get(w, ()))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    if len(comp) > 1:
                        found.append(comp)
    return found


def ground_loops(paths, horizon=None, encodings=None):
    """Ground the scenario as the ASP planner does (no per-tick names) up to step(h+1) and
    horizon(h); the horizon h and the loops, each a list of clingo symbols (None for an
    auxiliary atom). HatpError for bad input."""
    from translator.asp import solve as asp
    from translator.asp.solve import program
    from translator.frontend.load import load_scenario
    from translator.options import PlanOptions

    domain, _ = load_scenario(tuple(paths))
    enc_dir = program.ENC_DIR
    if encodings:
        program.ENC_DIR = os.path.abspath(encodings)
    try:
        session = asp.AspSession(domain, PlanOptions(first=True, tick_names=0))
    finally:
        program.ENC_DIR = enc_dir
    # the observer sees the ticks, not `base` (ground by the session already): base atoms
    # depend on no tick, so a loop through a tick never passes through them
    recorder = RuleRecorder()
    session.ctl.register_observer(recorder)
    h = horizon if horizon is not None else min(session.facts.min_ticks, session.facts.horizon)
    session._ground_to(h)
    names = {a.literal: a.symbol for a in session.ctl.symbolic_atoms}
    return h, [[names.get(a) for a in comp] for comp in loops(recorder.deps)]


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="+", help="a .hatp scenario, or an HDDL domain and problem")
    ap.add_argument("--horizon", type=int, default=None, help="ticks (default: the fewest)")
    ap.add_argument("--encodings", default=None, help="another encodings directory")
    ap.add_argument("--show", type=int, default=12, help="atoms of the largest loop shown")
    args = ap.parse_args(argv)
    from translator.errors import HatpError
    try:
        h, found = ground_loops(args.paths, args.horizon, args.encodings)
    except HatpError as e:
        print(e, file=sys.stderr)
        return 2
    print(f"horizon {h}: {len(found)} positive loops (non-trivial SCCs), "
          f"{sum(map(len, found))} atoms in them")
    if not found:
        print("the ground program is tight")
        return 0
    sizes = sorted(map(len, found), reverse=True)
    print("largest sizes:", sizes[:10])
    preds = collections.Counter(s.name if s is not None else "(auxiliary)" for comp in found for s in comp)
    print("atoms per predicate:", ", ".join(f"{n} {c}" for n, c in preds.most_common(20)))
    big = max(found, key=len)
    print("largest:", " ".join(str(s) if s is not None else "(auxiliary)" for s in big[:args.show]),
          "..." if len(big) > args.show else "")
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
