"""Nested repeats: the compound tasks that can repeat on their own leftmost path, as
nestable(G,D) facts for encodings/nesting.lp (docs/semantics.md, "Nested repeats").
Guarantees: the cut they allow is sound where nests() writes them (see its docstring), and
fewer tasks followed means fewer cuts, never a wrong one."""

from __future__ import annotations

from fractions import Fraction

from ...options import PlanOptions
from .graphs import strongly_connected
from .network import Network

NEST_DEPTH = 4     # expansions from a task to a repeat of it on its leftmost path
NEST_WINDOW = 4    # entries at or above a repeat's height that encodings/nesting.lp follows


def nests(net: Network, options: PlanOptions, bm: bool, kept_rules) -> list[str]:
    """Facts for encodings/nesting.lp: the compound tasks that can repeat on their own
    leftmost path (nestable(G,D): within at most D expansions, with no action between).

    Why: a left recursion such as Transport's `get_to -> get_to, drive` with a free
    location lets a branch drive round a cycle (city_loc_0 -> 2 -> 0) inside one task, and
    the solver, which sees the waste only when the horizon runs out, spends its time on
    such branches. A task G done again, from the same state, inside G itself, ending in
    the state G ends in, adds nothing: giving the outer G the inner one's decomposition
    is a plan with fewer ticks and no more actions (docs/semantics.md, "Nested repeats").
    The cut keeps that plan and is sound only where no plan is better for doing more:
    without belief management (nothing else happens between the ticks, no question), no
    social rule (a sequence or a schedule could cost less with more actions) and no
    negative action cost.

    Only decompositions whose conditions hold in every state count as a way back to G:
    where a condition on the state picks the next task, the same pick again from the
    same state is rarely possible (Blocksworld's do_clear clears whatever is on the block:
    never), and following such tasks only cost atoms (21 % more at 60 ticks of
    Blocksworld p02, which then lost its first plan). Fewer tasks followed means fewer
    cuts, never a wrong one."""
    if bm or kept_rules or net.questions or any(Fraction(c) < 0 for c in net.costs.values()):
        return []
    if options.first:
        # a first plan needs no proof, and within a horizon with slack a repeat is a plan
        # too: the cut only adds conflicts where the outer task ends. One solve of
        # Transport pfile02 at 64 ticks found its plan in 1.2-1.6 s without the cut and
        # in 27-31 s with it (three seeds); optimal mode proves pfile02-04 with it.
        return []
    firsts: dict[str, set[str]] = {g: set() for g in net.dec_children}
    for g, decs in net.free_decs.items():
        out = firsts.setdefault(g, set())
        for subs, after in decs:
            if not subs:
                continue
            if after is None:
                cands = [subs[0]]
            else:
                cands = [s for j, s in enumerate(subs) if not after[j]]
            out.update(c for c in cands if c in net.dec_children)
    return [f"nestable({g},{d})." for g, d in repeats(firsts).items()]

def repeats(firsts: dict[str, set[str]]) -> dict[str, int]:
    """Compound task -> the most expansions (at most NEST_DEPTH) after which it can be
    on its own leftmost path again. Only tasks on a cycle of the leftmost-subtask graph
    can, so the search runs within its strongly connected components."""
    comp = strongly_connected(firsts)
    found: dict[str, int] = {}
    for g in firsts:
        c = comp[g]
        layer = {g}
        for d in range(1, NEST_DEPTH + 1):
            layer = {h for x in layer for h in firsts.get(x, ()) if comp[h] == c}
            if not layer:
                break
            if g in layer:
                found[g] = d
    return found
