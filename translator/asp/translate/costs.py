"""Cost and duration values and the scales that make them integers (S23, S24): the number
scale of values (number_scale), the units of costs, durations and the objective (Scale), the
facts of costs and durations, least costs and the costs paid in advance, and the check that
every number the ASP planner turns into arithmetic fits clingo's 32-bit integers
(check_ranges). Guarantees: every weight written is exact in its unit; a number that would
not fit is a positioned error, never a wrapped value."""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from fractions import Fraction
from math import lcm
from typing import Any, Optional

from ...costs import MAX_NUMBER, ground_name, number_phrase, show_number
from ...errors import HatpError
from ...model import (Domain, EffortBalancing, IntricateLinks, Lit, UndesirableSequence,
                      UndesirableState, WastedTime)
from ...options import PlanOptions
from .network import Network
from .values import decimals, num_text


def number_scale(domain: Domain, variants: tuple = ()) -> int:
    """10 ** the most decimals of a number value of the domain (S23); every value, so
    scaled, must fit clingo's 32-bit integers (num(N) terms): else a positioned error."""
    d = 0
    seen: list[tuple[Any, Any]] = []      # (number, position)
    where = [domain.pos]

    def visit(v):
        nonlocal d
        if isinstance(v, (int, Fraction)) and not isinstance(v, bool):
            seen.append((v, where[0]))
        if isinstance(v, Fraction) and not isinstance(v, bool):
            d = max(d, decimals(v))
    statements = []
    for dom in (domain,) + tuple(variants):
        world = dom.problem.world if dom.problem else ()
        statements += list(dom.initial) + list(world)   # world values answer questions (S12)
    for iv in statements:
        where[0] = iv.pos
        if isinstance(iv.value, frozenset):
            for x in iv.value:
                visit(x)
        else:
            visit(iv.value)

    def walk(x):
        if isinstance(x, Lit):
            where[0] = x.pos
            visit(x.value)
        elif isinstance(x, tuple):
            for y in x:
                walk(y)
        elif hasattr(x, "__dataclass_fields__"):
            for f in x.__dataclass_fields__:
                walk(getattr(x, f))
    walk(domain.methods)
    walk(tuple(a.preconditions for a in domain.actions))
    walk(tuple(a.effects for a in domain.actions))
    walk(domain.social_rules)
    walk(domain.problem.goal if domain.problem else None)
    ns = 10 ** d
    for v, pos in seen:
        if abs(v * ns) > MAX_NUMBER:
            scaled = (f" is {show_number(v * ns)} in the ASP planner's units (x {ns} for the "
                      f"values' {d} decimals), which is" if d else " is")
            raise HatpError(pos, f"{number_phrase(v)}{scaled} beyond clingo's "
                                 f"{MAX_NUMBER} (docs/language.md, \"Numbers and their range\")")
    return ns


@dataclass(frozen=True)
class Scale:
    """The integers' units: costs are in 1/unit_cost (rawcost/2), durations in 1/unit_time,
    the schedule's thresholds in quanta tq / unit_time, the objective's weights in 1/unit."""
    unit_cost: int
    unit_time: int
    tq: int
    unit: int

    # weights in the objective's unit
    def w(self, x) -> int:
        return _exact(Fraction(x) * self.unit)

    def wc(self, x) -> int:      # weight x cost: cost already carries unit_cost
        return _exact(Fraction(x) * self.unit / self.unit_cost)

    def wt(self, x) -> int:      # weight x time: time in quanta of tq / unit_time
        return _exact(Fraction(x) * self.unit * self.tq / self.unit_time)


@dataclass(frozen=True)
class Charges:
    """What the objective's charges add up to at most, for check_ranges."""
    prepay: bool = False
    rootcost: int = 0
    dextra_max: int = 0
    leastcost_max: int = 0


def _exact(x: Fraction) -> int:
    """A weight in the objective's unit, which makes it an integer (objective_unit)."""
    assert x.denominator == 1, x
    return int(x)


def scale(net: Network, options: PlanOptions) -> Scale:
    """The units of the network's costs and durations, and the objective's unit."""
    dtime = max([0] + [decimals(x) for d in net.durations.values() for x in d])
    # costs are integers in units of 1/unit_cost (rawcost/2, for effortBalancing's sums)
    unit_cost = lcm(1, *(Fraction(c).denominator for c in net.costs.values()))
    unit_time = 10 ** dtime
    # the time quantum of the schedule's thresholds (schedule.lp): gcd of the durations
    scaled = [int(Fraction(hi) * unit_time) for (_, hi) in net.durations.values()]
    tq = max(1, math.gcd(*scaled)) if scaled else 1
    return Scale(unit_cost, unit_time, tq, objective_unit(net.domain, options, unit_cost, unit_time, tq))


def cost_facts(net: Network, sc: Scale) -> list[str]:
    """tdur/2 (in quanta), cost/2 (in the objective's unit) and rawcost/2 of every action."""
    out = [f"tdur({sym},{int(Fraction(hi) * sc.unit_time) // sc.tq})." for sym, (lo, hi) in net.durations.items()]
    out += [f"cost({sym},{int(Fraction(c) * sc.unit)}). rawcost({sym},{int(Fraction(c) * sc.unit_cost)})."
            for sym, c in net.costs.items()]
    return out


def objective_unit(domain: Domain, options: PlanOptions, unit_cost: int, unit_time: int, tq: int) -> int:
    """The objective's unit (S23): the least integer that makes every weight of the weak
    constraints an integer: a cost, a penalty and an intricateLinks weight, an
    effortBalancing weight times a cost in units of 1/unit_cost (wc), a wastedTime weight
    times a time quantum (wt). The least one keeps the scaled numbers far from clingo's
    32-bit bound (check_ranges): a product of the powers of ten of every decimal place
    in use reached 10^7 in the random domains with costs like 2.125."""
    unit = unit_cost
    quantum = Fraction(tq, unit_time)
    for r in domain.social_rules:
        if r.name in options.disabled_rules:
            continue
        if isinstance(r, (UndesirableState, UndesirableSequence)):
            unit = lcm(unit, Fraction(r.penalty).denominator)
        elif isinstance(r, IntricateLinks):
            unit = lcm(unit, Fraction(r.weight).denominator)
        elif isinstance(r, EffortBalancing):
            unit = lcm(unit, unit_cost * Fraction(r.weight).denominator)
        elif isinstance(r, WastedTime):
            unit = lcm(unit, (Fraction(r.weight) * quantum).denominator)
    return unit


def least_cost_facts(net: Network, least_cost: Optional[dict]) -> tuple[list[str], int]:
    """leastcost(G,C): every decomposition of ground task G holds actions costing at least
    C (Bounds.least_cost_of). For the proof solve (objective.lp, "the work left"): the list of
    a branch cut at the horizon still costs at least the sum. Not for --first, which has
    no proof of cost (the caller gives None then), nor with a negative cost. Returns the
    facts and the largest C."""
    out: list[str] = []
    most = 0
    val = least_cost
    for sym in net.tasks if val is not None else ():
        c = val.get(sym, 0)
        if 0 < c < float("inf"):
            most = max(most, int(c))
            out.append(f"leastcost({sym},{int(c)}).")
    return out, most


def prepaid_facts(net: Network, least_cost: Optional[dict], unit: int) -> tuple[list[str], int, int]:
    """prepay, rootcost/1, dextra/2 (not for --first or with a negative cost, as
    leastcost/2): the objective charges each entry of the task list its least cost when
    the entry is made, and a full decomposition P of G the least costs of its subtasks
    less G's (dextra(P,C), C >= 0 by the fixpoint), so an action taken from the list has
    been paid for already (objective.lp, "costs paid in advance"). Over a complete plan
    the charges add up to its actions' costs exactly; along a branch they are its cost so
    far plus the least cost of its list, which only grows, so clasp's optimization cuts a
    branch as soon as that bound (with the social penalties so far, where rules are kept)
    reaches the best plan's objective, as the procedural planner's branch and bound does.
    A question ends its branch with entries unpaid for: that changes only the lowest
    levels of a question branch, which break ties between questions of the same cost
    (any of which S11 allows); a complete plan is preferred at the level above, so a
    question's charges never decide between it and a plan. Where social rules are kept
    too: with them the unordered clean-table with 8 tapes is proven optimal in about half
    the time.
    docs/architecture.md, "Costs paid in advance". Returns the facts, rootcost and the
    largest dextra."""
    val = least_cost
    out: list[str] = []
    if val is None:
        return out, 0, 0
    inf = float("inf")

    def least(sym) -> int:
        c = val.get(sym, 0)
        return 0 if c == inf else int(c)

    for sym, gt in net.tasks.items():
        if gt.primitive and sym in net.costs:
            # an action's least cost is its cost: taken from the list, it adds nothing
            assert least(sym) == int(Fraction(net.costs[sym]) * unit), sym
    out.append("prepay.")
    roots = sum(least(r) for r in net.root_syms)
    if roots:
        out.append(f"rootcost({roots}).")
    dextra_max = 0
    for p, (task, subs, _total, _conds) in net.full_decs.items():
        # a decomposition with a subtask that never finishes is in no plan: clipped at 0
        extra = max(0, sum(least(s) for s in subs) - least(task))
        if extra:
            dextra_max = max(dextra_max, extra)
            out.append(f"dextra({p},{extra}).")
    return out, roots, dextra_max


def charge_bound(net: Network, least_cost: Optional[dict], depth: int) -> int:
    """The most the least costs charged along one branch can add up to, in the
    objective's unit (check_ranges): the costs paid in advance (prepaid_facts), or the
    work left of a cut branch (objective.lp), both sums of least costs of entries of the
    task list. V(G) bounds what entering G charges, whatever G expands into: its least
    cost, or for a decomposition its charge max(least(G), the least costs of the
    subtasks) plus what each subtask's own expansion adds beyond its least cost; the
    depth bound ends the expansion as it ends the branch (S17). Actions taken from the
    list add nothing more; inserted communication actions are counted apart."""
    val = least_cost
    if val is None:
        return 0
    inf = float("inf")

    def least(sym) -> int:
        c = val.get(sym, 0)
        return 0 if c == inf else int(c)

    memo: dict[tuple[str, int], int] = {}

    def V(sym, dd):
        key = (sym, dd)
        if key not in memo:
            r = least(sym)
            if not net.tasks[sym].primitive and dd <= depth:
                for ch in net.task_children.get(sym, []):
                    r = max(r, max(least(sym), sum(least(c) for c in ch))
                            + sum(V(c, dd + 1) - least(c) for c in ch))
            memo[key] = r
        return memo[key]
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 20000))
    try:
        return sum(V(r, 1) for r in net.root_syms)
    finally:
        sys.setrecursionlimit(old)


# the longest schedule, in time quanta, that the thresholds of schedule.lp may be ground
# for (check_ranges): they are ground once per tick and quantum, so the program grows
# with the durations' length, not only with the plan's
SCHEDULE_LIMIT = 65536


def check_ranges(net: Network, options: PlanOptions, h: int, sc: Scale, top: int, kept_rules,
                 charges: Charges, least_cost: Optional[dict]) -> None:
    """Every number the ASP planner turns into arithmetic fits clingo's 32-bit signed
    integers (gringo's terms and clasp's weights and sums wrap beyond), and the schedule's
    thresholds stay within SCHEDULE_LIMIT quanta; else a positioned error before grounding
    (docs/language.md, "Numbers and their range").

    Each level of the objective is bounded by the most its weak constraints can add up to
    in any assignment, the truncated branches of the optimality proof included: a branch
    holds at most M = --max-steps actions (decomposition.lp, S17), one decomposition is
    chosen per tick, and T = horizon + 2 ticks are ever ground (solve.py). The bound of a
    level is the sum, over what it holds, of (most occurrences) x (largest weight):
    actions M x the largest cost; costs paid in advance rootcost + T x the largest dextra;
    the work left of a cut branch maxlist x the largest leastcost; an undesirable state or
    sequence M x its penalty; effortBalancing, per pair of agents, M x weight x the largest
    cost; wastedTime, per agent, weight x 3 x S (the stream's first begin, its last end
    and its durations are each at most S = min(M, T) x the longest duration); intricateLinks
    M (M - 1) / 2 x its weight; a question's cost T x the largest cost, its mark T."""
    M = options.max_steps
    T = h + 2
    unit = sc.unit
    if not net.costs:
        return
    cu = {sym: Fraction(c) * unit for sym, c in net.costs.items()}
    cmax_sym = max(cu, key=cu.get)
    cmax = int(cu[cmax_sym])
    gt = net.tasks[cmax_sym]
    action = net.domain.action(gt.name)
    cost_pos = action.cost.pos
    # the messages are made only for an error (they load the printer)
    def cost_what() -> str:
        return f"the cost of {ground_name(gt.name, gt.args)} ({num_text(net.costs[cmax_sym])})"
    scale = f" (x {unit}: the objective's unit, for the decimals of the costs, durations, penalties and weights)" if unit > 1 else ""
    if cmax > MAX_NUMBER:
        raise HatpError(cost_pos, f"{cost_what()} is {show_number(cmax)} in the ASP planner's "
                                  f"units{scale}, beyond clingo's {MAX_NUMBER}")
    # the schedule's longest stream in quanta (only with a rule that needs the schedule)
    tq_max_sym = max(net.durations, key=lambda s: Fraction(net.durations[s][1]))
    tq_max = int(Fraction(net.durations[tq_max_sym][1]) * sc.unit_time) // sc.tq
    span = min(M, T) * tq_max
    if any(isinstance(r, (WastedTime, IntricateLinks)) for r in kept_rules):
        if span > SCHEDULE_LIMIT:
            dgt = net.tasks[tq_max_sym]
            da = net.domain.action(dgt.name)
            dpos = da.duration[1].pos if isinstance(da.duration, tuple) else da.duration.pos
            unit_text = (f" time quanta of {num_text(Fraction(sc.tq, sc.unit_time))}"
                         if Fraction(sc.tq, sc.unit_time) != 1 else "")
            raise HatpError(dpos, f"the duration of {ground_name(dgt.name, dgt.args)} "
                                  f"({num_text(net.durations[tq_max_sym][1])}) makes a schedule of up "
                                  f"to {span}{unit_text or ' time units'} ({min(M, T)} actions "
                                  f"x {tq_max}), beyond the {SCHEDULE_LIMIT} the ASP "
                                  f"planner's wastedTime and intricateLinks rules can ground "
                                  f"(docs/language.md, \"Numbers and their range\"); lower the "
                                  f"durations or --max-steps, or use --planner procedural")
    # contributions per priority level: (amount, position, what), `what` making the text
    levels: dict[int, list] = {}

    def add(level, amount, pos, what):
        levels.setdefault(level, []).append((int(amount), pos, what))

    def actions() -> str:
        return f"{cost_what()}, {M} action{'s' if M != 1 else ''} at most (--max-steps)"
    add(1, M * cmax, cost_pos, actions)
    if charges.prepay or charges.leastcost_max:
        add(1, charge_bound(net, least_cost, options.depth_bound), cost_pos, actions)
    qcosts = [cu[sym] for sym, t in net.tasks.items() if t.comm == "question" and sym in cu]
    if net.questions and qcosts:
        add(top, T * max(qcosts), cost_pos, actions)
        add(top + 1, T, cost_pos, actions)
    for r in kept_rules:
        rpos = r.pos
        if isinstance(r, (UndesirableState, UndesirableSequence)):
            w = sc.w(r.penalty)
            add(r.priority, M * w, rpos,
                lambda r=r: f"the penalty of {r.name} ({num_text(r.penalty)})")
        elif isinstance(r, EffortBalancing):
            pairs = len(r.agents) * (len(r.agents) - 1) // 2
            raw = int(Fraction(net.costs[cmax_sym]) * sc.unit_cost)
            add(r.priority, pairs * M * sc.wc(r.weight) * raw, rpos,
                lambda r=r: f"the weight of {r.name} ({num_text(r.weight)}) with {cost_what()}")
        elif isinstance(r, WastedTime):
            add(r.priority, len(r.agents) * sc.wt(r.weight) * 3 * span, rpos,
                lambda r=r: f"the weight of {r.name} ({num_text(r.weight)}) with schedules "
                            f"of up to {span} time quanta")
        elif isinstance(r, IntricateLinks):
            add(r.priority, M * (M - 1) // 2 * sc.w(r.weight), rpos,
                lambda r=r: f"the weight of {r.name} ({num_text(r.weight)}) with up to "
                            f"{M * (M - 1) // 2} links")
    for level, parts in sorted(levels.items()):
        total = sum(a for a, _, _ in parts)
        if total > MAX_NUMBER:
            amount, pos, what = max(parts, key=lambda x: x[0])
            raise HatpError(pos, f"{what()}: the ASP planner's objective at priority {level} "
                                 f"could reach {show_number(total)}{scale}, beyond clingo's "
                                 f"{MAX_NUMBER} (docs/language.md, \"Numbers and their range\"); "
                                 f"lower the numbers or --max-steps, or use --planner procedural")
