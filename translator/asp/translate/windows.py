"""The ticks at which each ground task can be the front of the task list (window/3), its
fewest ticks and actions (fewest/2, fewacts/2), and the last tick at which each variable can
be read (rdend/2), from the bounds of bounds.py. Guarantees: sound bounds of the depth-first
order, so that the grounder leaves out only what no branch reaches."""

from __future__ import annotations

from ...model import AttrName
from .bounds import Bounds
from .domain_index import DomainIndex
from .graphs import predecessors
from .network import Network
from .reads import Reads
from .values import var


def windows(bounds: Bounds, net: Network, root_after, dec_children, max_steps: int) -> tuple[list[str], dict[str, int]]:
    """window(G,E,L): G can be the front of the task list only at ticks E..L. E adds the
    fewest ticks of everything that must come before G, L the most of everything that may;
    both are sound bounds of the depth-first order, so the grounder need not consider G
    outside its window (ordered tasks then occupy bands of ticks, not every tick). Also
    fewest/2 and fewacts/2. root_after and dec_children: the orderings as the reduction
    (commute.py) leaves them. Returns the facts and each task's last tick."""
    out: list[str] = []
    M = bounds.fewest_ticks()
    A = bounds.fewest_actions()
    maxs = bounds.maxsize
    H = bounds.h
    early: dict[str, int] = {}
    late: dict[str, int] = {}
    work = []

    # past the horizon (a capped one): every position at tick H+1 stays representable, so
    # that a branch still running after the cap is seen by trunc(H+1), not cut as overdue
    beyond = H + 1 + (0 if bounds.exact else bounds.list_bound())

    def offer(sym, e, l):
        changed = False
        if e < early.get(sym, 10 ** 9):
            early[sym] = e
            changed = True
        l = min(l, H + 1) if l <= H + 1 else beyond
        if l > late.get(sym, -1):
            late[sym] = l
            changed = True
        if changed:
            work.append(sym)

    def sibling_offsets(syms, after):
        """(fewest ticks that must precede, most ticks that may precede) per sibling;
        after None: the written order is forced (prefix sums)."""
        n = len(syms)
        if after is None:
            out, e, l = [], 0, 0
            for sym in syms:
                out.append((e, l))
                e += M(sym)
                l += maxs(sym)
            return out
        succ = {i: set() for i in range(n)}
        for i, js in after.items():
            for j in js:
                succ[j].add(i)          # j before i
        def closure(i, rel):
            return predecessors(rel, i)
        pred = {i: set(after.get(i, ())) for i in range(n)}
        out = []
        for i in range(n):
            before = closure(i, pred)
            later = closure(i, succ)
            e = sum(M(syms[j]) for j in before)
            l = sum(maxs(syms[j]) for j in range(n) if j != i and j not in later)
            out.append((e, l))
        return out

    for i, (e, l) in enumerate(sibling_offsets(net.root_syms, root_after)):
        offer(net.root_syms[i], 1 + e, 1 + l)
    while work:
        sym = work.pop()
        gt = net.tasks[sym]
        if gt.primitive:
            continue
        e0, l0 = early[sym], late[sym]
        for (syms, after) in dec_children.get(sym, []):
            for i, (e, l) in enumerate(sibling_offsets(syms, after)):
                offer(syms[i], e0 + 1 + e, l0 + 1 + l)
    last: dict[str, int] = {}
    for sym, gt in net.tasks.items():
        if sym in early:
            l = late[sym] + (bounds.comm_bound.get(sym, 0) if gt.primitive else 0)
            last[sym] = min(l, beyond)
            out.append(f"window({sym},{early[sym]},{min(l, beyond)}).")
            # the fewest ticks and actions G takes (decomposition.lp: the work left)
            out.append(f"fewest({sym},{min(M(sym), H + 2)}).")
            out.append(f"fewacts({sym},{min(A(sym), max_steps + 1)}).")
    return out, last


def read_ends(net: Network, rd: Reads, index: DomainIndex, last: dict[str, int]) -> list[str]:
    """rdend(V,L): no action reads variable V (in anyone's beliefs) after tick L, for the
    last writers of schedule.lp, which are kept only as long as a read can follow.
    - A list action occurs within its window (`last`: its latest tick).
    - A communication action that is not a list entry about entity E occurs at the tick
      of a list action that reads an attribute of E (beliefs.lp), so all it reads counts
      up to the latest such tick. A question counts up to the latest tick of all.
    - A read whose entity the translator cannot name (a chain E.a.b on a dynamic a, a
      quantified variable) counts for every entity of the type it can have; one whose
      attribute it cannot name, for every attribute.
    The 16-tape clean-table: lw/2 was 23 % of the atoms, because a tape's variables were
    carried on to the horizon long after their last reader."""
    out: list[str] = []
    bound: dict[tuple, int] = {}     # (entity or ("*", type or None), attribute or None)

    def note(keys, lt):
        for key in keys:
            if lt > bound.get(key, 0):
                bound[key] = lt

    later = []
    for sym, gt, a, env in net.ground_actions():
        reads: set = set()
        rd.reads_of((a.preconditions, a.effects), env, {}, reads)
        if a.is_comm:
            pe, pt = a.params[2], a.params[3]
            t = env.get(pt.name)
            reads.add((env.get(pe.name), t.name if isinstance(t, AttrName) else None))
        if sym in last:
            note(reads, last[sym])
        else:
            later.append((reads, None if gt.comm == "question" or not a.is_comm
                          else index.object(env.get(a.params[2].name))))
    top = max(last.values(), default=0)
    of_entity: dict[str, int] = {}
    for o in net.domain.objects:
        of_entity[o.name] = max([lt for (e, _), lt in bound.items() if rd.may_name(e, o.name)], default=0)
    for reads, about in later:
        note(reads, top if about is None else of_entity.get(about.name, 0))
    for o in net.domain.objects:
        for at in index.attributes_of(o.type):
            lt = max([v for (e, an), v in bound.items()
                      if an in (None, at.name) and rd.may_name(e, o.name)], default=0)
            if lt:
                out.append(f"rdend({var(o.name, at.name)},{lt}).")
    return out
