"""The best model read back as a PlanResult (the ASP planner's decoding).

Decoding is bookkeeping, not planning: the model gives the events of each tick (which
decomposition and linearization, which action, the question); Python replays the task list to
name the tree nodes canonically (plan.py), and derives causal links, precedence and the
schedule (S19-S21) from the reads and writes the model reports for each action.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any, Optional

import clingo

from ...model import AGENT, KNOWN, UNKNOWN, AttrName, Domain, StrVal, EffortBalancing, WastedTime, IntricateLinks, UndesirableState, UndesirableSequence
from ...plan import Compound, Link, PlanResult, Primitive, Question
from ..facts import Facts

# --------------------------------------------------------------------------- values back

def sym_value(s: clingo.Symbol, ns: int) -> Any:
    if s.type == clingo.SymbolType.String:
        return s.string
    if s.type == clingo.SymbolType.Number:
        return s.number
    if s.name == "null":
        return None
    if s.name == "unknown":
        return UNKNOWN
    if s.name == "known":
        return KNOWN
    if s.name == "true":
        return True
    if s.name == "false":
        return False
    if s.name == "num":
        v = Fraction(s.arguments[0].number, ns)
        return int(v) if v.denominator == 1 else v
    if s.name == "s":
        return StrVal(s.arguments[0].string)
    if s.name == "attr":
        return AttrName(s.arguments[0].string)
    return str(s)


def var_name(v: clingo.Symbol, agent: Optional[str] = None) -> str:
    e, a = v.arguments[0].string, v.arguments[1].string
    return f"{e}.{a}" if agent is None else f"{e}({agent}).{a}"


def _num(x: Fraction):
    x = Fraction(x)
    return int(x) if x.denominator == 1 else x


# --------------------------------------------------------------------------- decoding

def decode(domain: Domain, facts: Facts, symbols) -> PlanResult:
    occurs: dict[int, str] = {}
    choose: dict[int, int] = {}
    skip: set[int] = set()
    rlin: dict[int, int] = {}
    lin: dict[int, dict[int, int]] = {}
    ask = None
    qaction = None
    qagent = None
    qv = None
    uhits: list[tuple[str, int]] = []
    seqs: list[tuple[str, int]] = []
    reads: dict[int, set] = {}
    writes: dict[int, set] = {}
    me = facts.myself
    for s in symbols:
        n, a = s.name, s.arguments
        if n == "occurs":
            occurs[a[0].number] = str(a[1])
            static = facts.static_reads.get(str(a[1]))
            if static:
                reads.setdefault(a[0].number, set()).update(
                    (None, clingo.parse_term(v)) for v in static)
        elif n == "choose":
            choose[a[0].number] = a[1].number
        elif n == "skip":
            skip.add(a[0].number)
        elif n == "rlin":
            rlin[a[1].number] = a[0].number
        elif n == "lin":
            lin.setdefault(a[0].number, {})[a[2].number] = a[1].number
        elif n == "ask":
            ask = a[0].number
        elif n == "qaction":
            qaction = str(a[1])
        elif n == "qagent":
            qagent = a[1].string
        elif n == "qv":
            qv = a[1]
        elif n == "uhit":
            uhits.append((a[0].string, a[1].number))
        elif n == "seqmatch":
            seqs.append((a[0].string, a[1].number))
        elif n == "stepread":
            reads.setdefault(a[0].number, set()).add((None, a[1]))
        elif n == "stepbread":
            reads.setdefault(a[0].number, set()).add((a[1].string, a[2]))
        elif n == "written":
            ag = a[1].string
            writes.setdefault(a[0].number, set()).add((None if ag == me else ag, a[2]))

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

    if ask is not None:
        p = prim(qaction, 1, 1)
        p.communication = "question"
        p.begin, p.end = 0, p.duration[1]
        gt = facts.tasks[qaction]
        ent, attr = gt.args[2], gt.args[3]
        res = PlanResult(report="QUESTION", planner="asp", objective=[(1, p.cost)], cost=p.cost,
                         primitives=[p], root=[1], makespan=p.end,
                         streams={ag: ([1] if ag in p.agents else []) for ag in domain.agents},
                         question=Question(agent=qagent, entity=ent,
                                           attribute=attr.name if isinstance(attr, AttrName) else attr))
        return res

    # replay the task list: entries (task sym, parent node or None)
    nodes: list[dict] = []
    roots: list[dict] = []
    lst = [(facts.roots[rlin[i] - 1], None) for i in sorted(rlin)]
    prims: list[tuple[int, dict]] = []
    k = 1
    while lst:
        sym, parent = lst[0]
        siblings = parent["children"] if parent is not None else roots
        gt = facts.tasks[sym]
        if k in skip:
            node = {"kind": "c", "sym": sym, "method": None, "children": []}
            siblings.append(node)
            lst.pop(0)
        elif k in choose:
            alt, dec, subs = facts.dls[choose[k]]
            order = lin.get(k, {})
            ch = [subs[order[i] - 1] for i in sorted(order)]
            node = {"kind": "c", "sym": sym, "method": alt, "children": []}
            siblings.append(node)
            lst = [(c, node) for c in ch] + lst[1:]
        elif k in occurs:
            asym = occurs[k]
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
    schedule(domain, facts, result, {i: reads.get(tick_of[i], set()) for i in tick_of},
             {i: writes.get(tick_of[i], set()) for i in tick_of})
    objective(domain, facts, result, uhits, seqs)
    return result


def _method_name(domain, name, alt):
    if alt is None:
        return None
    m = domain.method(name)
    if m is None or alt >= len(m.alternatives):
        return None
    return m.alternatives[alt].name


def _vkey(domain, facts, agent, v):
    return var_name(v, agent)


def schedule(domain: Domain, facts: Facts, result: PlanResult, reads, writes) -> None:
    """S19-S21: causal links, precedence, begin/end, makespan, streams."""
    prims = result.primitives
    last_writer: dict[tuple, int] = {}
    links: list[Link] = []
    ends: dict[int, Any] = {}
    order = {}
    for o_i, o in enumerate(domain.objects):
        order[o.name] = o_i
    agent_idx = {a: i for i, a in enumerate(domain.agents)}

    def vsort(item):
        ag, v = item
        e, a = v.arguments[0].string, v.arguments[1].string
        ob = domain.object(e)
        ai = [x.name for x in domain.attributes_of(ob.type)].index(a) if ob else 0
        return (order.get(e, 0), ai, -1 if ag is None else agent_idx.get(ag, 0))

    for p in prims:
        j = p.id
        rd = {(ag, str(v)): (ag, v) for ag, v in reads[j]}
        wr = {(ag, str(v)): (ag, v) for ag, v in writes[j]}
        causal: dict[int, list] = {}
        for key, item in rd.items():
            i = last_writer.get(key)
            if i is not None:
                causal.setdefault(i, []).append(item)
        preds = set(causal)
        for q_ in prims[: j - 1]:
            i = q_.id
            if set(q_.agents) & set(p.agents):
                preds.add(i)
            else:
                rdi = {(ag, str(v)) for ag, v in reads[i]}
                wri = {(ag, str(v)) for ag, v in writes[i]}
                if any(k in rdi or k in wri for k in wr):
                    preds.add(i)
        for i in sorted(causal):
            items = sorted(causal[i], key=vsort)
            links.append(Link(source=i, target=j, kind="causal",
                              variables=[var_name(v, ag) for ag, v in items]))
        begin = max((ends[i] for i in preds), default=0)
        p.begin = begin
        p.end = _num(Fraction(begin) + Fraction(p.duration[1]))
        ends[j] = p.end
        for key in wr:
            last_writer[key] = j
    result.links = links
    result.makespan = max(ends.values(), default=0)
    result.streams = {a: [p.id for p in prims if a in p.agents] for a in domain.agents}


def objective(domain: Domain, facts: Facts, result: PlanResult, uhits, seqs) -> None:
    """S22 in the original units, from the plan (and the rule matches the model reports)."""
    prims = result.primitives
    result.cost = _num(sum((Fraction(p.cost) for p in prims), Fraction(0)))
    levels: dict[int, Fraction] = {1: Fraction(result.cost)}
    pens: dict[str, Fraction] = {}
    for r in facts.rules:
        levels.setdefault(r.priority, Fraction(0))
        if isinstance(r, UndesirableState):
            v = Fraction(r.penalty) * sum(1 for n, _ in uhits if n == r.name)
        elif isinstance(r, UndesirableSequence):
            v = Fraction(r.penalty) * sum(1 for n, _ in seqs if n == r.name)
        elif isinstance(r, EffortBalancing):
            eff = {a: Fraction(0) for a in r.agents}
            for p in prims:
                if p.agents and p.agents[0] in eff:
                    eff[p.agents[0]] += Fraction(p.cost)
            ags = list(r.agents)
            v = Fraction(r.weight) * sum(abs(eff[ags[i]] - eff[ags[j]]) for i in range(len(ags))
                                         for j in range(i + 1, len(ags)))
        elif isinstance(r, WastedTime):
            v = Fraction(0)
            for a in r.agents:
                st = [p for p in prims if a in p.agents]
                if st:
                    v += Fraction(max(p.end for p in st)) - Fraction(min(p.begin for p in st)) \
                        - sum(Fraction(p.duration[1]) for p in st)
            v *= Fraction(r.weight)
        elif isinstance(r, IntricateLinks):
            actor = {p.id: (p.agents[0] if p.agents else None) for p in prims}
            v = Fraction(r.weight) * sum(1 for l in result.links if actor[l.source] != actor[l.target])
        else:
            continue
        pens[r.name] = pens.get(r.name, Fraction(0)) + v
        levels[r.priority] += v
    result.penalties = {k: _num(v) for k, v in pens.items()}
    result.objective = [(p, _num(levels[p])) for p in sorted(levels, reverse=True)]
