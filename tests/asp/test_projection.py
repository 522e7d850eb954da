"""translator/asp/translate/projection.py: the task network projected onto one state variable, the
fewest ticks it gives each task from each value, and the decompositions preferred from them
(hpref/hprefm facts, tried first by encodings/heuristic.lp)."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from translator.asp.translate import projection, translate
from translator.frontend.load import load_scenario
from translator.options import PlanOptions
from translator.procedural import solve as procedural_plan

from conftest import IPC, ipc_files

TRANSPORT = IPC / "Transport"


def reifier(paths, costs=None, **opts):
    domain, _ = load_scenario([str(p) for p in paths], costs=costs)
    return domain, translate(domain, PlanOptions(**opts))


def stages(t):
    """What a projection reads, from a translation's stages."""
    return t.network, t.static, t.bounds.fewest_ticks()


def road_distances(problem_text: str) -> dict[tuple[str, str], int]:
    """Shortest numbers of drives, by breadth-first search over the problem's road facts."""
    road: dict[str, set[str]] = {}
    for a, b in re.findall(r"\(road (\S+) (\S+)\)", problem_text):
        road.setdefault(a, set()).add(b)
        road.setdefault(b, set())
    dist = {}
    for start in road:
        seen, frontier = {start: 0}, [start]
        for x in frontier:
            for y in road[x]:
                if y not in seen:
                    seen[y] = seen[x] + 1
                    frontier.append(y)
        dist.update({(start, y): d for y, d in seen.items()})
    return dist


@pytest.mark.parametrize("problem", ["pfile01", "pfile05"])
def test_get_to_takes_two_ticks_a_drive_from_wherever_the_truck_is(problem):
    """get_to(v, l) from location x: an expansion and an action per drive of a shortest way
    (the left recursion expands once per drive), two ticks where the truck is already at l
    (i_am_there and its noop); no run from where no road leads to l."""
    text = (TRANSPORT / f"{problem}.hddl").read_text()
    dist = road_distances(text)
    _, r = reifier([TRANSPORT / "domain.hddl", TRANSPORT / f"{problem}.hddl"])
    tables = projection.fewest_ticks_from(*stages(r), ("truck_0", "at"))
    assert tables is not None
    get_tos = [(s, gt) for s, gt in r.network.tasks.items() if gt.name == "get_to"]
    assert get_tos
    locations = {a for a, _ in dist}
    for sym, gt in get_tos:
        goal = gt.args[1]
        for x in locations:
            runs = tables[sym].get(frozenset({x}))
            if (x, goal) not in dist:
                assert runs is None
                continue
            assert runs == {frozenset({goal}): 2 * max(1, dist[(x, goal)])}, (x, goal)


def test_the_preferred_ways_of_get_to_are_shortest():
    text = (TRANSPORT / "pfile05.hddl").read_text()
    dist = road_distances(text)
    _, r = reifier([TRANSPORT / "domain.hddl", TRANSPORT / "pfile05.hddl"])
    prefs = projection.preferences(*stages(r))
    seen = set()
    for p, var, x in prefs:
        g, subs, _, _ = r.network.full_decs[p]
        gt = r.network.tasks[g]
        if gt.name != "get_to":
            continue
        assert var == ("truck_0", "at")
        goal, first = gt.args[1], r.network.tasks[subs[0]]
        if first.name == "noop":
            assert x == goal
        elif first.name == "drive":
            assert first.args[1] == x and first.args[2] == goal
        else:       # get_to(v, l2), drive(v, l2, goal): l2 one drive nearer the goal
            l2 = first.args[1]
            assert dist[(x, l2)] == dist[(x, goal)] - 1
        seen.add((goal, x))
    # every start from which the ways possible differ in length has a preferred way:
    # i_am_there (2 ticks), a drive from x (2), or get_to(l2) and a drive from l2
    locations = {a for a, _ in dist}
    goals = {gt.args[1] for gt in r.network.tasks.values() if gt.name == "get_to"}
    roads = set(re.findall(r"\(road (\S+) (\S+)\)", text))
    expected = set()
    for goal in goals:
        for x in locations:
            ways = [2] * ((x == goal) + ((x, goal) in roads))
            ways += [2 + 2 * max(1, dist[(x, l2)]) for l2, l in roads if l == goal and (x, l2) in dist]
            if len(ways) > 1 and min(ways) < max(ways):
                expected.add((goal, x))
    assert expected and seen == expected
    # and the facts carry them to the heuristic, as set members of truck_0.at
    facts = r.lines
    assert sum(1 for f in facts if f.startswith("hprefm(")) == len(prefs)


def plan_ticks(result) -> int:
    """Ticks of a plan without belief management: an action, an expansion or a goal skip each."""
    return len(result.primitives) + len(result.compounds)


ROOT = Path(__file__).resolve().parents[2]
FETCH = [ROOT / "scenarios" / "fetch_deliver.hatp"], ROOT / "scenarios" / "fetch_deliver_costs.py"


@pytest.mark.parametrize("domain_dir,problem", [
    ("Transport", "pfile01"), ("Transport", "pfile02"), ("Rover-GTOHP", "p01"),
    ("Satellite-GTOHP", "p01"), ("Robot", "pfile_01_001"), ("Blocksworld-GTOHP", "p01"),
    ("HATP", "fetch_deliver")])
def test_projected_ticks_never_exceed_a_plans_ticks(domain_dir, problem):
    """The projection is a relaxation: from the initial value, the fewest projected ticks of
    the root tasks, in the plan's order, are at most the ticks of a real plan. (HATP: a domain
    without `myself` whose variables are atoms, JIDO.holding and the like.)"""
    if domain_dir == "HATP":
        domain, r = reifier(*FETCH)
    else:
        domain, r = reifier(ipc_files(domain_dir, problem))
    result = procedural_plan(domain, PlanOptions(first=True))
    assert result.report == "OK"
    ticks = plan_ticks(result)
    by_id = {c.id: c for c in result.compounds}
    roots = [r.network.plain_tasks[(by_id[i].name, tuple(by_id[i].parameters))] for i in result.root]
    fewest = r.bounds.fewest_ticks()
    checked = 0
    for var in projection.read_variables(*stages(r)):
        tables = projection.fewest_ticks_from(*stages(r), var)
        if tables is None:
            continue
        start = _initial(domain, var, var[1] in r.static.ix.set_attrs)
        runs = {start: 0}
        for sym in roots:
            table = tables.get(sym)
            if table is None:
                runs = {x: c + fewest(sym) for x, c in runs.items()}
                continue
            nxt: dict = {}
            for x, c in runs.items():
                for y, t in table.get(x, {}).items():
                    nxt[y] = min(nxt.get(y, c + t), c + t)
            runs = nxt
        assert runs, var            # the real plan is one of the projected runs
        assert min(runs.values()) <= ticks, var
        checked += 1
    assert checked


def _initial(domain, var, is_set):
    v = frozenset() if is_set else None
    for iv in domain.initial:
        if iv.entity == var[0] and iv.attr == var[1]:
            v = v | {iv.value} if is_set else iv.value
    return v


def test_the_solver_tries_the_preferred_ways_first():
    """Transport pfile05 at 100 ticks (its plans need at least 69): with the preferences,
    the first descent drives the shortest ways and finds a plan within 100 conflicts.
    Without them it took thousands of conflicts and no plan in 30 s (the truck went round
    the cycle city_loc_0 <-> 2 and the self-loop road until the horizon ran out)."""
    from translator.asp.solve import AspSession
    domain, _ = load_scenario([str(TRANSPORT / "domain.hddl"), str(TRANSPORT / "pfile05.hddl")])
    s = AspSession(domain, PlanOptions(first=True))
    assert "hprefm(" in s.facts.text
    s._ground_to(100)
    s._set_mode(100, "complete")
    conf = s.ctl.configuration.solve
    conf.models, conf.solve_limit = "1", "100"
    assert s.ctl.solve().satisfiable is True


def test_an_atom_variable_gets_hpref_facts_and_the_heuristic_reads_them():
    """fetch_deliver has no `myself`: HERAKLES.holding is an atom variable, so its
    preferences are hpref facts, and the heuristic statement that reads them with holds/3 is
    among the statements ground for it (prune.py keeps only those that can fire)."""
    from translator.asp.solve import AspSession
    domain, _ = load_scenario([str(p) for p in FETCH[0]], costs=str(FETCH[1]))
    s = AspSession(domain, PlanOptions())
    prefs = [line for line in s.facts.text.splitlines() if line.startswith("hpref(")]
    assert prefs and all('"holding"' in line for line in prefs)
    kept = [st.text for st in s.statements if "hpref(" in st.text]
    assert len(kept) == 1 and "holds(" in kept[0]
