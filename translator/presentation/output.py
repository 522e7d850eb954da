"""What the planner prints (docs/output.md): the human-readable table and the IPC 2020 HDDL plan.

`text(domain, result)`: the streams side by side (one column per agent, one row per begin
time), communication actions marked with their type, the causal links between agents, then
the objective line by line with every penalty explained, the report line and the stats line.

`hddl_plan(domain, result)`: the IPC 2020 plan format, so that IPC tools can read and verify
our plans:
    ==>
    1 (Pick HERAKLES BLACK_TAPE)
    root 6 7
    6 (Clean HERAKLES BLACK_TAPE) -> Clean_0 1 2 3
    <==
Method names are the HDDL names where the domain gives one (Compound.method_name), else
`<task>_<alternative index>`; a compound whose goal held is `<task>_goal` with no children.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from ..model import Domain, EffortBalancing, IntricateLinks, UndesirableSequence, UndesirableState, WastedTime
from ..plan import PlanResult, Primitive, Reason, value_to_json

RULE_KINDS = {UndesirableState: "undesirableState", UndesirableSequence: "undesirableSequence",
              EffortBalancing: "effortBalancing", WastedTime: "wastedTime", IntricateLinks: "intricateLinks"}


def num(x: Any) -> str:
    """Numbers as the user wrote them: 7, 2.5 (exact decimals, at most 3 places)."""
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, Fraction):
        if x.denominator == 1:
            return str(x.numerator)
        return f"{float(x):.3f}".rstrip("0").rstrip(".")
    if isinstance(x, float):
        return f"{x:.3f}".rstrip("0").rstrip(".") if x != int(x) else str(int(x))
    return str(x)


def objective_text(levels) -> str:
    """[[priority, value], ...], highest priority first: the objective as the text output
    and the progress lines (translator/progress.py) print it."""
    return "[" + ", ".join(f"[{p}, {num(v)}]" for p, v in levels) + "]"


def param(v: Any) -> str:
    j = value_to_json(v)
    if isinstance(j, list):
        return "{" + ", ".join(map(str, j)) + "}"
    if isinstance(j, bool):
        return "true" if j else "false"
    if isinstance(j, (int, float)):
        return num(v)
    return str(j)


def call(name: str, params) -> str:
    return f"{name}(" + ", ".join(param(p) for p in params) + ")"


def action_label(p: Primitive) -> str:
    """`[information] GiveInformationAbout(JIDO, HERAKLES, BLACK_TAPE, isIn)` or `Pick(A, O)`."""
    mark = f"[{p.communication}] " if p.communication else ""
    return mark + call(p.name, p.parameters)


def lane_agents(domain: Domain, result: PlanResult) -> list[str]:
    """The agents shown: declaration order, those with a stream or an action, else all."""
    used = set(result.streams) | {a for p in result.primitives for a in p.agents}
    agents = [a for a in domain.agents if a in used]
    agents += sorted(a for a in used if a not in agents)
    return agents or list(domain.agents)


# --------------------------------------------------------------------------- text

def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    widths = [len(h) for h in header]
    for r in rows:
        for i, c in enumerate(r):
            widths[i] = max(widths[i], len(c))
    def line(cells):
        return " | ".join(c.ljust(w) for c, w in zip(cells, widths)).rstrip()
    out = [line(header), "-+-".join("-" * w for w in widths)]
    out += [line(r) for r in rows]
    return out


def streams_table(domain: Domain, result: PlanResult) -> list[str]:
    """One column per agent, one row per begin time; a joint action is in every participant's
    column; a cell lists `id: action (begin-end)`, several when they begin together."""
    agents = lane_agents(domain, result)
    by_id = {p.id: p for p in result.primitives}
    members: dict[str, set] = {a: set(result.streams.get(a, [])) for a in agents}
    for p in result.primitives:
        for a in p.agents:
            if a in members:
                members[a].add(p.id)
    times = sorted({p.begin for p in result.primitives}, key=lambda t: Fraction(t))
    rows = []
    for t in times:
        row = [num(t)]
        for a in agents:
            cells = [f"{p.id}: {action_label(p)} ({num(p.begin)}-{num(p.end)})"
                     for p in result.primitives if p.begin == t and p.id in members[a]]
            row.append("; ".join(cells))
        rows.append(row)
        rows += reason_rows(agents, members, [p for p in result.primitives if p.begin == t])
    unassigned = [p for p in result.primitives if not any(p.id in members[a] for a in agents)]
    lines = _table(["time"] + agents, rows)
    for p in unassigned:
        lines.append(f"  (no agent) {p.id}: {action_label(p)} ({num(p.begin)}-{num(p.end)})")
    del by_id
    return lines


def reason_text(r: Reason) -> str:
    """A communication action's reason in one line (docs/output.md, "reason")."""
    var = f"{r.entity}.{r.attribute}"
    if r.case == "question":
        why = f"myself does not know {var}, {r.agent} knows it"
    elif r.case == "contradiction":
        why = f"{r.agent} believes {var} = {param(r.belief)}, myself {param(r.robot_value)}"
    elif r.whole_entity:
        why = f"{r.agent} knows nothing of {r.entity} (myself: {var} = {param(r.robot_value)})"
    else:
        why = f"{r.agent} does not know {var} (myself: {param(r.robot_value)})"
    by = call(r.action_name, r.action_parameters)
    return f"{r.case}: {why}; read by " + (f"{r.action}: {by}" if r.action is not None else by)


def reason_rows(agents: list[str], members: dict, prims: list[Primitive]) -> list[list[str]]:
    """The rows under a row of the streams table: each communication action's reason, in its
    actor's column (docs/output.md, text)."""
    rows = []
    for p in prims:
        if p.reason is None:
            continue
        col = next((i for i, a in enumerate(agents) if p.id in members[a]), None)
        if col is None:
            continue
        row = [""] * (len(agents) + 1)
        row[col + 1] = f"  why {p.id}: {reason_text(p.reason)}"
        rows.append(row)
    return rows


def objective_lines(domain: Domain, result: PlanResult, options=None) -> list[str]:
    """The objective per priority, the cost and every penalty with how it was obtained."""
    rules = {r.name: r for r in domain.social_rules}
    out = ["objective: " + objective_text(result.objective)
           + "  (lexicographic, highest priority first)"]
    for prio, value in result.objective:
        terms = [f"cost {num(result.cost)}"] if prio == 1 else []
        for name, v in result.penalties.items():
            r = rules.get(name)
            if (r.priority if r is not None else 1) == prio:
                terms.append(f"{name} {num(v)}")
        out.append(f"  priority {prio}: {num(value)} = " + (" + ".join(terms) if terms else "0"))
    n_comm = sum(1 for p in result.primitives if p.communication)
    comm_cost = sum((p.cost for p in result.primitives if p.communication), 0)
    out.append(f"cost: {num(result.cost)} = sum of the {len(result.primitives)} action costs"
               + (f" ({n_comm} communication action(s): {num(comm_cost)})" if n_comm else ""))
    if result.penalties:
        # The explanations replay the plan with the validator: only when there is a penalty
        # to explain (the validator's replay modules are large to import).
        from ..options import PlanOptions
        from ..validator.objective import objective_explanation
        explained = {name: text for name, _, _, text
                     in objective_explanation(domain, result, options or PlanOptions())}
        out.append("penalties:")
        for name, v in result.penalties.items():
            r = rules.get(name)
            kind = RULE_KINDS.get(type(r), "rule") if r is not None else "rule not in the domain"
            prio = r.priority if r is not None else "?"
            how = explained.get(name, "")
            if how.startswith(kind + ": "):
                how = how[len(kind) + 2:]
            out.append(f"  {name} ({kind}, priority {prio}): {num(v)}" + (f" = {how}" if how else ""))
    elif result.report == "OK":
        out.append("penalties: none")
    return out


def report_line(result: PlanResult) -> str:
    if result.report == "OK":
        return "report: OK" + ("" if result.optimal else " (best found, optimality not proven)")
    if result.report == "QUESTION":
        q = result.question
        act = action_label(result.primitives[0]) if result.primitives else "?"
        who = q.agent if q else "?"
        what = f"{q.entity}.{q.attribute}" if q else "?"
        return (f"report: QUESTION: ask {who} about {what} with {act}; "
                "answer it and plan again (`run`)")
    if result.optimal:
        return "report: NO_PLAN: no plan within the bounds"
    # stopped by --time-limit, or a branch still ran at the horizon's cap: not a proof
    return "report: NO_PLAN: none found before the search stopped (not a proof that none exists)"


def stats_line(result: PlanResult) -> str:
    items = [f"planner {result.planner}"]
    for k, v in result.stats.items():
        items.append(f"{k} {num(v) if isinstance(v, (int, float, Fraction)) else v}")
    return "stats: " + ", ".join(items)


def text(domain: Domain, result: PlanResult) -> str:
    lines: list[str] = []
    for r in result.rounds:
        q = r.get("question")
        extra = ""
        if q:
            answered = (f"answer {r['answer']}" if "answer" in r
                        else "asked again, not answered")
            extra = f", asked {q['agent']} about {q['entity']}.{q['attribute']}, {answered}"
        lines.append(f"round {r.get('round')}: {r.get('report')}{extra} ({r.get('time_s')} s)")
    if result.report == "NO_PLAN":
        lines.append(report_line(result))
        lines.append(stats_line(result))
        return "\n".join(lines)
    n_comm = sum(1 for p in result.primitives if p.communication)
    lines.append(f"plan: {len(result.primitives)} action(s), {n_comm} communication, "
                 f"makespan {num(result.makespan)}")
    lines.append("")
    lines += streams_table(domain, result)
    lines.append("")
    actor = {p.id: (p.agents[0] if p.agents else None) for p in result.primitives}
    cross = [l for l in result.links if actor.get(l.source) != actor.get(l.target)]
    if result.links:
        lines.append(f"causal links: {len(result.links)}, {len(cross)} between agents")
        for l in cross:
            lines.append(f"  {l.source} -> {l.target}  ({actor.get(l.source)} -> {actor.get(l.target)}: "
                         + ", ".join(l.variables) + ")")
        lines.append("")
    lines += objective_lines(domain, result)
    lines.append(report_line(result))
    lines.append(stats_line(result))
    return "\n".join(lines)


# --------------------------------------------------------------------------- HDDL (IPC 2020)

def _hddl_args(params) -> str:
    return "".join(" " + param(p) for p in params)


def hddl_plan(domain: Domain, result: PlanResult) -> str:
    out = ["==>"]
    for p in result.primitives:
        out.append(f"{p.id} ({p.name}{_hddl_args(p.parameters)})")
    out.append("root" + "".join(f" {i}" for i in result.root))
    for c in result.compounds:
        if c.method is None:
            method = f"{c.name}_goal"
        elif c.method_name:
            method = c.method_name
        else:
            method = f"{c.name}_{c.method}"
        out.append(f"{c.id} ({c.name}{_hddl_args(c.parameters)}) -> {method}"
                   + "".join(f" {i}" for i in c.children))
    out.append("<==")
    return "\n".join(out)


# --------------------------------------------------------------------------- contingent trees

def _answer_text(entity: str, attribute: str, value: Any) -> str:
    return f"{entity}.{attribute} = {param(value)}"


def _leaf_text(way, result: PlanResult) -> str:
    where = ", ".join(_answer_text(*t) for t in way)
    what = objective_text(result.objective) if result.report == "OK" else result.report
    return f"{what} ({where})"


def contingent_text(domain: Domain, tree, indent: str = "") -> str:
    """A contingent tree (translator/contingent.py, docs/output.md): its summary line, the
    shared prefix as a table, the question, then each branch under its answer, indented: the
    plan as `text` prints it, or the subtree."""
    from ..contingent import leaves, questions
    from ..plan import Contingent
    q = tree.question
    ask = q.primitives[0]
    lines = [f"contingent plan: {questions(tree)} question(s), {len(list(leaves(tree)))} "
             f"leaves; worst {_leaf_text(*tree.worst)}, best {_leaf_text(*tree.best)}"]
    if tree.prefix:
        lines.append("shared prefix (every branch begins with it; it can start before the question):")
        lines += _table(["step", "action"], [[str(i + 1), call(n, ps)]
                                             for i, (n, ps) in enumerate(tree.prefix)])
    else:
        lines.append("shared prefix: none (the question comes first)")
    lines.append(f"question: {call(ask.name, ask.parameters)}: ask {q.question.agent} about "
                 f"{q.question.entity}.{q.question.attribute} (cost {num(ask.cost)})")
    for b in tree.branches:
        head = f"answer {_answer_text(q.question.entity, q.question.attribute, b.answer)}: "
        if isinstance(b.result, Contingent):
            lines.append(head + "asks again")
            body = contingent_text(domain, b.result)
        else:
            r = b.result
            if r.report == "OK":
                after = [str(p.id) for p in r.primitives if p.step > len(tree.prefix)]
                lines.append(head + f"OK, objective {objective_text(r.objective)}; after the "
                             f"question: {', '.join(after) if after else 'nothing'}")
            elif r.report == "QUESTION":
                why = {"max_questions": "not planned further: --max-questions reached",
                       "asked_again": "not planned further: a variable answered above is asked "
                                      "again (S12)"}.get(b.stopped or "", "")
                lines.append(head + f"QUESTION to {r.question.agent} about "
                             f"{r.question.entity}.{r.question.attribute}, {why}")
            else:
                lines.append(head + "NO_PLAN")
            body = text(domain, r)
        lines += ["    " + l if l else "" for l in body.split("\n")]
    return "\n".join(indent + l if l else l for l in lines)
