"""The best model read back as a PlanResult (the ASP planner's decoding).

The answer set is the plan. The planner's model gives the events of each tick (which
decomposition and linearization, which action, the question), each action's reads and writes,
and the social rules' penalty terms (show.lp); its cost vector is the objective. The plan's
schedule is read from a second, small program: the chosen model's events, reads and writes as
facts with the rules of encodings/schedule.lp, ground once on that one plan, whose atoms are the
causal links (causal/3), each action's begin and end (begins/2, ends/2, in the translator's
time quantum) and the streams (part/2). Python only names things: it replays the task list to
number the tree nodes canonically (plan.py) and turns the atoms into the plan's fields
(docs/architecture.md, "Decoding"). The validator (translator/validator/) recomputes every
plan independently.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Optional

import clingo

from ...model import AttrName, Domain
from ...plan import Compound, Link, PlanResult, Primitive, Question
from .. import reasons
from ..translate import Facts
from . import program


def var_name(v: clingo.Symbol, agent: Optional[str] = None) -> str:
    """A state variable v(E,A) as the plan names it: E.A, or E(agent).A for an agent's belief."""
    e, a = v.arguments[0].string, v.arguments[1].string
    return f"{e}.{a}" if agent is None else f"{e}({agent}).{a}"


def _num(x: Fraction):
    x = Fraction(x)
    return int(x) if x.denominator == 1 else x


# --------------------------------------------------------------------------- the shown atoms

# the shown atoms that are the facts of the plan's schedule program
EVENTS = ("occurs", "stepread", "stepbread", "written")


@dataclass
class Shown:
    """The shown atoms of a model, by what they say."""
    occurs: dict[int, str] = field(default_factory=dict)        # tick -> action
    choose: dict[int, int] = field(default_factory=dict)        # tick -> decomposition
    skip: set[int] = field(default_factory=set)                 # ticks of goal skips
    rlin: dict[int, int] = field(default_factory=dict)          # position -> root index
    lin: dict[int, dict[int, int]] = field(default_factory=dict)  # tick -> position -> subtask
    ask: Optional[int] = None                                   # the question's tick
    qaction: Optional[str] = None
    qagent: Optional[str] = None
    qv: Optional[clingo.Symbol] = None
    events: list[clingo.Symbol] = field(default_factory=list)   # EVENTS atoms
    terms: set[tuple] = field(default_factory=set)              # penalty terms (N, W, Pri, T)


def dispatch(symbols) -> Shown:
    """The one place where the shown atoms of a model are told apart (show.lp names them)."""
    shown = Shown()
    for s in symbols:
        n, a = s.name, s.arguments
        if n in EVENTS:
            shown.events.append(s)
            if n == "occurs":
                shown.occurs[a[0].number] = str(a[1])
        elif n == "choose":
            shown.choose[a[0].number] = a[1].number
        elif n == "skip":
            shown.skip.add(a[0].number)
        elif n == "rlin":
            shown.rlin[a[1].number] = a[0].number
        elif n == "lin":
            shown.lin.setdefault(a[0].number, {})[a[2].number] = a[1].number
        elif n == "ask":
            shown.ask = a[0].number
        elif n == "qaction":
            shown.qaction = str(a[1])
        elif n == "qagent":
            shown.qagent = a[1].string
        elif n == "qv":
            shown.qv = a[1]
        elif n in ("penalty", "hpenalty"):
            shown.terms.add(_term(s))
    return shown


def _term(s: clingo.Symbol) -> tuple:
    """penalty(N,W,Pri,T,k) or hpenalty(N,W,Pri,T,h) as the weak constraint's tuple
    (N, W, Pri, T): a term counts once whatever tick or horizon derived it (penalties.lp)."""
    n, w, pri, t = s.arguments[:4]
    return (n.string, w.number, pri.number, str(t))


# --------------------------------------------------------------------------- decoding

def decode(domain: Domain, facts: Facts, symbols, cost: dict, plan_facts: "program.PlanFacts") -> PlanResult:
    """The plan of a model: its shown `symbols` and its cost vector `cost` (priority ->
    cost, clasp's). plan_facts: the domain's facts the schedule program reads
    (program.schedule_facts, kept by the session once it has a model)."""
    shown = dispatch(symbols)

    def prim(sym: str, pid: int, step: int) -> Primitive:
        gt = facts.tasks[sym]
        act = domain.action(gt.name)
        agents = []
        for i in act.participant_indexes:
            if gt.args[i] not in agents:
                agents.append(gt.args[i])
        lo, hi = facts.durations[sym]
        return Primitive(id=pid, name=gt.name, parameters=tuple(gt.args), agents=tuple(agents),
                         communication=gt.comm, cost=facts.costs[sym], duration=(lo, hi), step=step)

    if shown.ask is not None:
        # a question ends the branch (S11): the plan is the question action alone, at time 0,
        # and the objective the question's level (objective.lp: level top holds its cost)
        p = prim(shown.qaction, 1, 1)
        p.communication = "question"
        p.begin, p.end = 0, p.duration[1]
        gt = facts.tasks[shown.qaction]
        ent, attr = gt.args[2], gt.args[3]
        res = PlanResult(report="QUESTION", planner="asp",
                         objective=[(1, _num(Fraction(cost.get(facts.top, 0), facts.unit)))],
                         cost=p.cost, primitives=[p], root=[1], makespan=p.end,
                         streams={ag: ([1] if ag in p.agents else []) for ag in domain.agents},
                         question=Question(agent=shown.qagent, entity=ent,
                                           attribute=attr.name if isinstance(attr, AttrName) else attr))
        reasons.attach(facts, symbols, res, {1: shown.ask})
        return res

    # replay the task list: entries (task sym, parent node or None)
    roots: list[dict] = []
    lst = [(facts.roots[shown.rlin[i] - 1], None) for i in sorted(shown.rlin)]
    prims: list[tuple[int, dict]] = []
    k = 1
    while lst:
        sym, parent = lst[0]
        siblings = parent["children"] if parent is not None else roots
        gt = facts.tasks[sym]
        if k in shown.skip:
            node = {"kind": "c", "sym": sym, "method": None, "children": []}
            siblings.append(node)
            lst.pop(0)
        elif k in shown.choose:
            alt, dec, subs = facts.dls[shown.choose[k]]
            order = shown.lin.get(k, {})
            ch = [subs[order[i] - 1] for i in sorted(order)]
            node = {"kind": "c", "sym": sym, "method": alt, "children": []}
            siblings.append(node)
            lst = [(c, node) for c in ch] + lst[1:]
        elif k in shown.occurs:
            asym = shown.occurs[k]
            node = {"kind": "p", "sym": asym, "tick": k, "children": []}
            siblings.append(node)
            prims.append((k, node))
            if asym == sym and gt.primitive:
                lst.pop(0)
        else:
            raise RuntimeError(f"the model has no event at tick {k} for {sym}")
        k += 1
        if k > facts.horizon + 2:
            raise RuntimeError("the model runs past the horizon")
    primitives = []
    tick_of = {}
    for i, (tk, node) in enumerate(prims, 1):
        node["id"] = i
        tick_of[i] = tk
        primitives.append(prim(node["sym"], i, i))
    compounds: list[Compound] = []
    nid = len(primitives)

    def num(node):
        nonlocal nid
        if node["kind"] == "c":
            nid += 1
            node["id"] = nid
            compounds.append(None)
            idx = len(compounds) - 1
            for c in node["children"]:
                num(c)
            gt = facts.tasks[node["sym"]]
            compounds[idx] = Compound(id=node["id"], name=gt.name, parameters=tuple(gt.args),
                                      method=node["method"], children=[c["id"] for c in node["children"]],
                                      method_name=_method_name(domain, gt.name, node["method"]))
    for r in roots:
        num(r)
    result = PlanResult(report="OK", planner="asp", primitives=primitives, compounds=compounds,
                        root=[r["id"] for r in roots])
    result.cost = _num(sum((Fraction(p.cost) for p in primitives), Fraction(0)))
    sched = schedule_model(shown, plan_facts, max(tick_of.values(), default=0))
    read_schedule(domain, facts, result, tick_of, sched)
    read_objective(facts, result, cost, shown.terms)
    reasons.attach(facts, symbols, result, tick_of)
    return result


def _method_name(domain, name, alt):
    if alt is None:
        return None
    m = domain.method(name)
    if m is None or alt >= len(m.alternatives):
        return None
    return m.alternatives[alt].name




# --------------------------------------------------------------------------- the plan's schedule

@dataclass
class ScheduleAtoms:
    """The atoms of the plan's schedule program (schedule.lp), by tick of the planner's model."""
    causal: dict[tuple[int, int], list] = field(default_factory=dict)   # (I, k) -> keys X
    begin: dict[int, int] = field(default_factory=dict)    # k -> B of begins(k,B), in quanta
    end: dict[int, int] = field(default_factory=dict)      # k -> E of ends(k,E), in quanta
    lasts: dict[int, int] = field(default_factory=dict)    # k -> the duration in quanta
    part: dict[int, set] = field(default_factory=dict)     # k -> its participants


# what decode reads of the plan's schedule program (its facts are many: the domain's actions)
SCHEDULE_SHOWN = "#show causal/3. #show begins/2. #show ends/2. #show lasts/2. #show part/2.\n"


def schedule_model(shown: Shown, plan_facts: "program.PlanFacts", last: int) -> ScheduleAtoms:
    """Ground schedule.lp once on the plan: the domain's facts it reads, the model's events,
    reads and writes (EVENTS) as facts, `sched`, `needlinks` (the links of every plan),
    `oneplan` (the times of part plan(k), not the search's thresholds), and the last tick at
    which each variable can be read, the plan's last tick + 1 (the translator's rdend/2
    bounds every branch's; this is the one plan's). Ticks 1..last, the horizon `last`. No
    choice is left: the program has one model. The penalty terms it may derive are the
    planner's model's already (a wastedTime or intricateLinks rule grounds schedule.lp there),
    and are not read from here."""
    got = ScheduleAtoms()
    if last == 0:
        return got
    written = {str(s.arguments[2]) for s in shown.events if s.name == "written"}
    tasks = [s.arguments[1].number for s in shown.events if s.name == "occurs"]
    text = "\n".join([plan_facts.text(tasks), "sched.", "needlinks.", "oneplan."]
                     + [f"{s}." for s in shown.events]
                     + [f"rdend({v},{last + 1})." for v in sorted(written)])
    ctl = clingo.Control(["-W", "none"], logger=lambda code, msg: None)
    ctl.add("base", [], text + "\n" + SCHEDULE_SHOWN + program.schedule_text())
    ticks = [clingo.Number(k) for k in range(1, last + 1)]
    ctl.ground([("base", [])] + [("step", [k]) for k in ticks] + [("horizon", [clingo.Number(last)])]
               + [(program.PLAN_PART, [k]) for k in ticks])
    ctl.assign_external(clingo.Function("hz", [clingo.Number(last)]), True)
    with ctl.solve(yield_=True) as handle:
        model = next(iter(handle))
        symbols = model.symbols(shown=True)
    for s in symbols:
        n, a = s.name, s.arguments
        if n == "causal":
            got.causal.setdefault((a[0].number, a[1].number), []).append(a[2])
        elif n == "begins":
            got.begin[a[0].number] = a[1].number
        elif n == "ends":
            got.end[a[0].number] = a[1].number
        elif n == "lasts":
            got.lasts[a[0].number] = a[1].number
        elif n == "part":
            got.part.setdefault(a[0].number, set()).add(a[1].string)
    return got


def read_schedule(domain: Domain, facts: Facts, result: PlanResult, tick_of: dict,
                  sched: ScheduleAtoms) -> None:
    """S19-S21 from the schedule program's atoms: the causal links with their variables,
    each action's begin and end, the makespan, the streams."""
    id_of = {k: i for i, k in tick_of.items()}
    # the time quantum: an action of D > 0 quanta lasts its longest duration hi = D quanta
    # (asp/translate/costs.py: tdur/2); with no such action every time is 0
    quantum = Fraction(0)
    for k, d in sched.lasts.items():
        if d > 0:
            quantum = Fraction(result.primitives[id_of[k] - 1].duration[1]) / d
            break
    for p in result.primitives:
        k = tick_of[p.id]
        if k not in sched.begin or k not in sched.end:
            raise RuntimeError(f"the plan's schedule program gives no time to the action at tick {k}")
        p.begin = _num(sched.begin[k] * quantum)
        p.end = _num(sched.end[k] * quantum)
    order = {o.name: i for i, o in enumerate(domain.objects)}
    agent_idx = {a: i for i, a in enumerate(domain.agents)}

    def item(x: clingo.Symbol) -> tuple:
        """A key of schedule.lp, s(V) or b(Ag,V), as (agent or None, V)."""
        return (None, x.arguments[0]) if x.name == "s" else (x.arguments[0].string, x.arguments[1])

    def vsort(it):
        ag, v = it
        e, a = v.arguments[0].string, v.arguments[1].string
        ob = domain.object(e)
        ai = [x.name for x in domain.attributes_of(ob.type)].index(a) if ob else 0
        return (order.get(e, 0), ai, -1 if ag is None else agent_idx.get(ag, 0))

    links = []
    for (i, k) in sorted(sched.causal, key=lambda ik: (ik[1], ik[0])):
        items = sorted((item(x) for x in sched.causal[(i, k)]), key=vsort)
        links.append(Link(source=id_of[i], target=id_of[k], kind="causal",
                          variables=[var_name(v, ag) for ag, v in items]))
    result.links = links
    result.makespan = max((p.end for p in result.primitives), default=0)
    result.streams = {a: [p.id for p in result.primitives if a in sched.part.get(tick_of[p.id], ())]
                      for a in domain.agents}


def read_objective(facts: Facts, result: PlanResult, cost: dict, terms: set) -> None:
    """The objective is clasp's cost vector in the user's units (the priorities of the actions'
    costs and of the rules kept; objective.lp's levels top and top+1 mark questions), and
    each rule's penalty the sum of its terms' weights (penalties.lp), both divided by the
    objective unit (S23)."""
    unit = facts.unit
    levels = sorted({1} | {r.priority for r in facts.rules}, reverse=True)
    result.objective = [(p, _num(Fraction(cost.get(p, 0), unit))) for p in levels]
    pens: dict[str, int] = {r.name: 0 for r in facts.rules}
    for name, w, _pri, _t in terms:
        if name in pens:
            pens[name] += w
    result.penalties = {name: _num(Fraction(v, unit)) for name, v in pens.items()}
