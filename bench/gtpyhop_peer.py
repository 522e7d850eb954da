"""The clean-the-table family written for GTPyhop: a peer for time to the first plan.

    python bench/gtpyhop_peer.py bench/instances/clean_table_n8_a3_s1.hatp

The domain mirrors the one bench/generate.py writes (PutInto with its two alternatives,
PickObject, ThrowObject, GiveObject), over myself's view of the initial state read from the
same .hatp file. GTPyhop has no belief management, no communication actions, no costs and no
social rules, so this measures only how fast a backtracking HTN planner finds a first plan; it
is not an optimality comparison. It uses GTPyhop's backtracking strategy
(`set_recursive_planning("iterative_dfs_backtracking")`): the default strategy commits to the
first applicable method and does not backtrack.
"""

from __future__ import annotations

import contextlib
import io
import json
import subprocess
import sys
import time
from pathlib import Path
from typing import Optional

ROOT = Path(__file__).resolve().parent.parent


def initial_state(domain) -> dict:
    """Myself's initial values: atoms by (entity, attr), sets as Python sets."""
    atoms: dict[tuple[str, str], object] = {}
    sets: dict[tuple[str, str], set] = {}
    for iv in domain.initial:
        if iv.attr is None or iv.agent not in (None, domain.myself):
            continue
        if iv.op == "<<=":
            sets.setdefault((iv.entity, iv.attr), set()).add(iv.value)
        else:
            atoms[(iv.entity, iv.attr)] = iv.value
    return {"atoms": atoms, "sets": sets}


def build_and_plan(domain) -> tuple[Optional[list], float]:
    """Declare the GTPyhop domain for this instance, plan, and time find_plan alone."""
    with contextlib.redirect_stdout(io.StringIO()):
        import gtpyhop
        gtpyhop.Domain(f"clean_table_{id(domain)}")
    agents = list(domain.agents)
    tapes = [o.name for o in domain.objects_of("GameArtifact")]
    init = initial_state(domain)

    def reach(state, who, thing):
        return who in state.reach.get(thing, set())

    def pick_object(state, a, o):
        if state.hand[a] is not None:
            return False
        container = state.is_in.get(o)
        if not (reach(state, a, o) or (container is not None and reach(state, a, container))):
            return False
        if not (a in state.visible.get(o, set()) or state.behind.get(o) is not None
                or container is not None):
            return False
        state.hand[a] = o
        state.is_in[o] = state.is_on[o] = state.behind[o] = None
        return state

    def throw_object(state, a, o, c):
        if state.hand[a] != o or not reach(state, a, c):
            return False
        state.hand[a] = None
        state.is_in[o] = c
        return state

    def give_object(state, a, o, b):
        if state.hand[a] != o or state.hand[b] is not None:
            return False
        state.hand[a], state.hand[b] = None, o
        return state

    gtpyhop.declare_actions(pick_object, throw_object, give_object)

    # SELECT over agents becomes one GTPyhop method per candidate: backtracking tries them all.
    def direct(i):
        def m(state, o, c):
            a = agents[i]
            if reach(state, a, c):
                return [("pick_object", a, o), ("throw_object", a, o, c)]
            return False
        m.__name__ = f"put_into_direct_{i}"
        return m

    def via(i, j):
        def m(state, o, c):
            a, b = agents[i], agents[j]
            if a != b and not reach(state, a, c) and reach(state, b, c):
                return [("pick_object", a, o), ("give_object", a, o, b), ("throw_object", b, o, c)]
            return False
        m.__name__ = f"put_into_via_{i}_{j}"
        return m

    methods = [direct(i) for i in range(len(agents))]
    methods += [via(i, j) for i in range(len(agents)) for j in range(len(agents))]
    gtpyhop.declare_task_methods("put_into", *methods)

    state = gtpyhop.State("initial")
    state.hand = {a: init["atoms"].get((a, "hasInRightHand")) for a in agents}
    state.is_in = {t: init["atoms"].get((t, "isIn")) for t in tapes}
    state.is_on = {t: init["atoms"].get((t, "isOn")) for t in tapes}
    state.behind = {t: init["atoms"].get((t, "isBehind")) for t in tapes}
    state.visible = {t: set(init["sets"].get((t, "isVisibleBy"), ())) for t in tapes}
    state.reach = {e: set(v) for (e, a), v in init["sets"].items() if a == "isReachableBy"}
    todo = [("put_into", *(arg.name for arg in st.args)) for st in _linear(domain.problem.tasks)]

    with contextlib.redirect_stdout(io.StringIO()):
        gtpyhop.set_recursive_planning("iterative_dfs_backtracking")
        gtpyhop.set_verbose_level(0)
    started = time.perf_counter()
    plan = gtpyhop.find_plan(state, todo)
    return (plan or None), time.perf_counter() - started


def _linear(tasks):
    """The root tasks in an order consistent with their `>` constraints."""
    done: list = []
    pending = list(tasks)
    while pending:
        ready = next(t for t in pending if all(a in {d.id for d in done} for a in t.after))
        done.append(ready)
        pending.remove(ready)
    return done


def time_first_plan(path: Path, timeout: float) -> Optional[float]:
    """Seconds GTPyhop's find_plan took, measured in a child process; None on timeout/failure."""
    try:
        out = subprocess.run([sys.executable, __file__, str(path), "--json"], capture_output=True,
                             text=True, timeout=timeout, cwd=ROOT)
    except subprocess.TimeoutExpired:
        return None
    try:
        data = json.loads(out.stdout.strip().splitlines()[-1])
    except (json.JSONDecodeError, IndexError):
        return None
    return data["find_plan_s"] if data["plan"] else None


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(ROOT))
    from translator.frontend.load import load_scenario
    domain, _ = load_scenario((argv[0],))
    plan, seconds = build_and_plan(domain)
    if "--json" in argv:
        print(json.dumps({"plan": plan, "find_plan_s": seconds}))
    else:
        print(f"{len(plan or [])} actions in {seconds:.4f} s")
        for step in plan or []:
            print("  ", step)
    return 0 if plan else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
