"""Graph and ordering helpers over plain data: a decomposition's (or the root tasks')
orderings as `after[j]` = the indexes j comes after, 0-based, and a task graph as
node -> successors. Pure functions; every stage that needs them imports them from here."""

from __future__ import annotations


def orderings(dec) -> tuple[dict[int, list[int]], bool, list[tuple[int, int]]]:
    """A decomposition's orderings (subtask index -> the indexes it comes after), whether
    they force the written order, and the pairs of subtasks under the same orderings
    (same_orderings); the same for every binding of its variables."""
    ids = [s.id for s in dec.subtasks]
    after = {j: [ids.index(a) for a in st.after if a in ids] for j, st in enumerate(dec.subtasks)}
    total = written_order_forced(after)
    return after, total, [] if total else same_orderings(after, len(ids))


def strongly_connected(graph: dict[str, set[str]]) -> dict[str, int]:
    """Node -> the number of its strongly connected component (Tarjan's, iterative). Not
    networkx's: importing it takes 0.15 s on this machine, in every process that plans."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    comp: dict[str, int] = {}
    on: set[str] = set()
    stack: list[str] = []
    counter = 0
    ncomp = 0
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(sorted(graph.get(root, ()))))]
        index[root] = low[root] = counter; counter += 1
        stack.append(root); on.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter; counter += 1
                    stack.append(w); on.add(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                    advanced = True
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                while True:
                    w = stack.pop(); on.discard(w)
                    comp[w] = ncomp
                    if w == v:
                        break
                ncomp += 1
    return comp


def same_orderings(after: dict[int, list[int]], n: int) -> list[tuple[int, int]]:
    """The pairs (j, j2), j < j2, 0-based, of n subtasks (or root tasks) under the same
    orderings: each comes after the same others and before the same others, and j does not
    come after j2."""
    aft = [set(after.get(j, ())) for j in range(n)]
    bef = [{i for i in range(n) if j in aft[i]} for j in range(n)]
    return [(j, j2) for j in range(n) for j2 in range(j + 1, n)
            if j2 not in aft[j] and aft[j] - {j2} == aft[j2] - {j} and bef[j] - {j2} == bef[j2] - {j}]


def interchangeable(after: dict[int, list[int]], tasks: list) -> list[tuple[int, int]]:
    """The pairs of same_orderings that are also the same ground task. Swapping such a pair in
    a linearization gives a linearization with the same plan, so the encoding keeps j before
    j2 (symmetry). Two equal tasks under different orderings are not interchangeable:
    keeping their written order would lose the linearizations where the later one, less
    constrained, goes first."""
    return [(j, j2) for j, j2 in same_orderings(after, len(tasks)) if tasks[j] == tasks[j2]]


def written_order_forced(after: dict[int, list[int]]) -> bool:
    """Whether the orderings of a decomposition's subtasks (after[j]: the subtasks j comes
    after, 0-based) admit only the written order: every subtask comes, directly or through
    others, after the one written before it. (Every HDDL method with ordered subtasks.)"""
    return all(j - 1 in predecessors(after, j) for j in range(1, len(after)))


def predecessors(after, j: int) -> set[int]:
    """Everything j comes after, directly or through others (after[j]: j's direct ones)."""
    seen, todo = set(), list(after.get(j, ()))
    while todo:
        i = todo.pop()
        if i not in seen:
            seen.add(i)
            todo.extend(after.get(i, ()))
    return seen


