"""The streams picture (the paper's Figures 1, 2, 6, 10): one lane per agent on a time axis.

`render_file(domain, result, path)`: `.svg` writes a standalone SVG; `.html` writes a page with
the same SVG inline, the decomposition tree (foldable with <details>, no JavaScript needed) and
the objective.

In the SVG every primitive action is one box (`<g class="action" data-id=...>`) in its actor's
lane, as long as its scheduled duration (begin to end on the time axis); a joint action also
shows a dashed outline (`class="joint"`) in the other participants' lanes, labelled with the
action and the actor it comes from (`told by`, `asked by`, `with`). Communication actions
are coloured by type (information, contradiction, question); the legend shows the kinds the
plan has. Every causal link whose source and target actors differ is an arrow between lanes
(`<path class="link" data-from=... data-to=...>`). Hovering a box (its <title>) shows the
parameters with their names, cost, duration and times, and for a communication action its
`reason` as the planner gave it (plan.Reason, docs/output.md). The objective is spelled out
under the title.

Labels are never cut: the text is a monospaced font (LABEL_FONT), so its width is the number
of characters times CHAR_EM font sizes; a label is wrapped onto at most three lines (an action's
name at its camel-case humps, the parameters after commas) and shrunk down to MIN_FONT, and the
time scale grows until every box holds its label (at most MAX_SCALE pixels per time unit). A box
still too short for its parameters shows its name alone; one too short for its name (a
zero-length action) is drawn as wide as the name needs.

`render_contingent_file(domain, tree, path)`: a contingent plan (plan.Contingent) as an HTML
page: the question, then one lane set per branch under its answer, each foldable (<details>),
nested where a branch asks again.
"""

from __future__ import annotations

import os
import re
import stat
import tempfile
from fractions import Fraction
from typing import Any, Optional
from xml.sax.saxutils import escape, quoteattr

from ..errors import HatpError
from ..model import Domain, Pos
from .output import (action_label, call, lane_agents, num, objective_lines, param, reason_text,
                     report_line)
from ..plan import Contingent, PlanResult, Primitive

COMM_COLOURS = {"information": "#2ca02c", "contradiction": "#d62728", "question": "#9467bd"}
AGENT_COLOURS = ["#f2c14e", "#5b9bd5", "#ed7d31", "#70ad47", "#a5a5a5", "#4bacc6", "#c55a9e"]

LEFT = 170          # lane labels
TOP = 96            # title, objective and legend
LANE_H = 66
BOX_H = 42
AXIS_H = 34
RIGHT = 30

# Box labels: a monospaced font, every character CHAR_EM font sizes wide (DejaVu Sans Mono,
# Menlo and Liberation Mono advance 0.60; Consolas 0.55), with a margin.
LABEL_FONT = "DejaVu Sans Mono, Menlo, Liberation Mono, Consolas, monospace"
CHAR_EM = 0.62
LINE_EM = 1.2
FONT_SIZES = (11, 10, 9, 8)
MIN_FONT = FONT_SIZES[-1]
PAD = 3             # left and right padding inside a box
MAX_LINES = 3
MAX_SCALE = 400.0   # pixels per time unit at most, however long a label


def text_width(text: str, size: float) -> float:
    """The width of `text` in LABEL_FONT at `size` pixels (an upper bound)."""
    return len(text) * CHAR_EM * size


def _name_pieces(name: str) -> list[str]:
    """An action's name cut where it may wrap: before each camel-case hump and after `_`."""
    return [x for x in re.split(r"(?<=[a-z0-9])(?=[A-Z])|(?<=_)", name) if x]


def _param_pieces(params) -> list[str]:
    shown = [param(v) for v in params]
    return [v + ("," if i < len(shown) - 1 else "") for i, v in enumerate(shown)]


def _wrap(groups: list[tuple[list[str], str]], cap: int) -> Optional[list[str]]:
    """Lines of at most `cap` characters; each group (pieces, joiner) starts a new line, its
    pieces joined by the joiner; None if a piece alone is longer than `cap`."""
    lines: list[str] = []
    for pieces, joiner in groups:
        cur = ""
        for piece in pieces:
            if len(piece) > cap:
                return None
            cand = cur + (joiner if cur else "") + piece
            if len(cand) <= cap:
                cur = cand
            else:
                lines.append(cur)
                cur = piece
        if cur:
            lines.append(cur)
    return lines


def fit(groups: list[tuple[list[str], str]], width: float, height: float = BOX_H
        ) -> Optional[tuple[int, list[str]]]:
    """(font size, lines) of the largest font at which the label fits width x height, wrapped
    onto at most MAX_LINES lines; None if it does not fit at MIN_FONT."""
    for size in FONT_SIZES:
        rows = min(MAX_LINES, int((height - 4) // (size * LINE_EM)))
        cap = int((width - 2 * PAD - 0.1) // (CHAR_EM * size))     # 0.1: the width as written
        if cap < 1 or rows < 1:
            continue
        lines = _wrap(groups, cap)
        if lines is not None and len(lines) <= rows:
            return size, lines
    return None


def min_width(groups: list[tuple[list[str], str]]) -> float:
    """The narrowest box that holds the label at MIN_FONT."""
    w = max((text_width(p, MIN_FONT) for g, _ in groups for p in g), default=0.0) + 2 * PAD + 1
    while fit(groups, w) is None:
        w += CHAR_EM * MIN_FONT
    return w


def action_groups(p: Primitive, with_params: bool = True) -> list[tuple[list[str], str]]:
    groups = [(_name_pieces(p.name), "")]
    if with_params and p.parameters:
        groups.append((_param_pieces(p.parameters), " "))
    return groups


def joint_groups(p: Primitive) -> list[tuple[list[str], str]]:
    """The receiving side of a joint action: the action and whom it comes from."""
    role = {"information": "told by", "contradiction": "told by", "question": "asked by"}.get(
        p.communication or "", "with")
    actor = p.agents[0] if p.agents else "?"
    return [(_name_pieces(p.name), ""), (role.split() + [actor], " ")]


def choose_scale(result: PlanResult, span: float) -> float:
    """The smallest scale from the default up at which every box holds its whole label and
    the receiving sides theirs; else the one at which every name fits; at most MAX_SCALE."""
    scale = max(24.0, min(110.0, 900.0 / span))
    timed = [p for p in result.primitives if _f(p.end) > _f(p.begin)]

    def all_fit(sc: float, whole: bool) -> bool:
        for p in timed:
            w = (_f(p.end) - _f(p.begin)) * sc
            if fit(action_groups(p, whole), w) is None:
                return False
            if whole and len(p.agents) > 1 and fit(joint_groups(p), w) is None:
                return False
        return True

    for whole in (True, False):
        sc = scale
        while sc <= MAX_SCALE:
            if all_fit(sc, whole):
                return sc
            sc *= 1.15
    return MAX_SCALE


def objective_words(domain: Domain, result: PlanResult) -> str:
    """The objective in words: what is minimised, most important first."""
    if result.report == "NO_PLAN" or not result.objective:
        return ""
    rules = {r.name: r for r in domain.social_rules}
    parts = []
    for prio, value in result.objective:
        terms = [f"the actions' cost {num(result.cost)}"] if prio == 1 else []
        for name, v in result.penalties.items():
            r = rules.get(name)
            if (r.priority if r is not None else 1) == prio:
                terms.append(f"the penalty {name} {num(v)}")
        what = " plus ".join(terms) if terms else "nothing"
        parts.append(f"priority {prio}: {num(value)} ({what})")
    if result.report == "QUESTION":
        return f"Objective: the question's cost, {num(result.cost)}."
    if len(parts) == 1 and not result.penalties:
        return f"Objective: the sum of the actions' costs, {num(result.cost)}, minimised."
    lead = "Objective, minimised in this order: " if len(parts) > 1 else "Objective, minimised: "
    return lead + "; then ".join(parts) + "."


def _f(x: Any) -> float:
    return float(Fraction(x)) if not isinstance(x, float) else x


def _fmt(x: float) -> str:
    return f"{x:.1f}".rstrip("0").rstrip(".")


def _attrs(**kw) -> str:
    return "".join(f" {k.rstrip('_').replace('_', '-')}={quoteattr(str(v))}" for k, v in kw.items()
                   if v is not None)


def agent_colours(domain: Domain, agents: list[str]) -> dict[str, str]:
    """myself in the paper's yellow, the others blue, then the rest of the palette."""
    out = {}
    rest = iter(AGENT_COLOURS[1:] + AGENT_COLOURS)
    for a in agents:
        out[a] = AGENT_COLOURS[0] if a == domain.myself else next(rest)
    if domain.myself is None and agents:
        out[agents[0]] = AGENT_COLOURS[0]
    return out


def tooltip(domain: Domain, result: PlanResult, p: Primitive) -> str:
    """What hovering an action shows; for a communication action, its reason from the result."""
    lines = [f"step {p.step}: {action_label(p)}"]
    act = domain.action(p.name)
    if act is not None and len(act.params) == len(p.parameters):
        lines.append("parameters: " + ", ".join(f"{q.name} = {param(v)}" for q, v in zip(act.params, p.parameters)))
    lines.append(f"agents: {', '.join(p.agents)}")
    dur = num(p.duration[0]) if p.duration[0] == p.duration[1] else f"[{num(p.duration[0])}, {num(p.duration[1])}]"
    lines.append(f"cost {num(p.cost)}, duration {dur}, time {num(p.begin)}-{num(p.end)}")
    if p.reason is not None:
        lines.append(f"why {reason_text(p.reason)}")
    ins = [l for l in result.links if l.target == p.id]
    for l in ins:
        lines.append(f"after {l.source} (causal: {', '.join(l.variables)})")
    return "\n".join(lines)


def _label(x: float, y: float, size: int, lines: list[str], colour: str, cls: str) -> str:
    """A box's label: one <text> of LABEL_FONT, one <tspan> a line."""
    spans = "".join(f'<tspan x="{_fmt(x)}" dy="{_fmt(size * LINE_EM) if i else 0}">{escape(l)}</tspan>'
                    for i, l in enumerate(lines))
    return (f'<text class="{cls}" x="{_fmt(x)}" y="{_fmt(y)}" font-family="{LABEL_FONT}" '
            f'font-size="{size}" fill="{colour}">{spans}</text>')


def _box_label(groups_options, x0: float, y: float, w: float, colour: str, cls: str) -> str:
    """The first of the label variants that fits the box, vertically centred."""
    for groups in groups_options:
        got = fit(groups, w)
        if got is not None:
            size, lines = got
            top = y + (BOX_H - size * LINE_EM * len(lines)) / 2 + size * 0.9
            return _label(x0 + PAD, top, size, lines, colour, cls)
    return ""


def svg(domain: Domain, result: PlanResult, standalone: bool = True) -> str:
    agents = lane_agents(domain, result)
    colours = agent_colours(domain, agents)
    lane_of = {a: i for i, a in enumerate(agents)}
    span = max([_f(result.makespan)] + [_f(p.end) for p in result.primitives] + [1.0])
    scale = choose_scale(result, span)
    # a box too short for its name (zero-length) is drawn as wide as the name needs
    box_w = {p.id: max((_f(p.end) - _f(p.begin)) * scale, min_width(action_groups(p, False)))
             for p in result.primitives}
    width = LEFT + max([span * scale] + [_f(p.begin) * scale + box_w[p.id] for p in result.primitives]) + RIGHT
    title = f"{domain.source}: {result.report}"
    if result.report != "NO_PLAN":
        title += f", {len(result.primitives)} actions, makespan {num(result.makespan)}"
    words = objective_words(domain, result)
    present = {p.communication for p in result.primitives}
    items = [(k, c, "comm") for k, c in COMM_COLOURS.items() if k in present] + \
        [(a, colours[a], "agent") for a in agents]
    actor_of = {p.id: (p.agents[0] if p.agents else None) for p in result.primitives}
    cross_links = any(actor_of.get(l.source) != actor_of.get(l.target) for l in result.links)
    # wide enough for the title, the objective and the legend (sans-serif, at most 0.62 em a
    # character): the picture's edge would cut them
    legend_w = 10 + sum(36 + 7.2 * len(label) for label, _, _ in items) + (200 if cross_links else 0)
    width = max(width, 20 + len(title) * 0.62 * 14, 20 + len(words) * 0.62 * 12, legend_w)
    height = TOP + LANE_H * max(len(agents), 1) + AXIS_H + 10

    def x_of(t: Any) -> float:
        return LEFT + _f(t) * scale

    def lane_y(a: Optional[str]) -> float:
        return TOP + LANE_H * lane_of.get(a, 0)

    out: list[str] = []
    ns = ' xmlns="http://www.w3.org/2000/svg"'
    out.append(f'<svg{ns}{_attrs(width=_fmt(width), height=_fmt(height), viewBox=f"0 0 {_fmt(width)} {_fmt(height)}", class_="streams", font_family="sans-serif", font_size="11")}>')
    out.append('<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" '
               'markerHeight="7" orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="#333"/></marker></defs>')
    out.append('<style>.action:hover rect{stroke:#000;stroke-width:2.5} .link{fill:none;stroke:#333;'
               'stroke-width:1.4;marker-end:url(#arrow)} .link:hover{stroke:#c00;stroke-width:2.5}</style>')
    out.append(f'<text x="10" y="20" font-size="14" font-weight="bold" class="title">{escape(title)}</text>')
    if words:
        out.append(f'<text x="10" y="40" font-size="12" class="objective">{escape(words)}</text>')
    # legend: the kinds of action the plan has
    out.append('<g class="legend">')
    lx = 10
    for label, colour, kind in items:
        lx = round(lx)
        shape = (f'<rect x="{lx}" y="54" width="16" height="12" rx="6" fill="{colour}"/>' if kind == "comm"
                 else f'<rect x="{lx}" y="54" width="16" height="12" fill="{colour}" stroke="#555"/>')
        out.append(f'<g class="legend-item"{_attrs(data_kind=kind, data_label=label)}>{shape}'
                   f'<text x="{lx + 20}" y="64">{escape(label)}</text></g>')
        lx += 36 + 7.2 * len(label)
    if cross_links:
        out.append(f'<g class="legend-item" data-kind="link"><path d="M {lx} 60 L {lx + 26} 60" class="link-sample" '
                   f'stroke="#333" stroke-width="1.4" marker-end="url(#arrow)"/><text x="{lx + 32}" y="64">'
                   'causal link between agents</text></g>')
    out.append('</g>')
    # lanes
    for a in agents:
        y = lane_y(a)
        out.append(f'<g class="lane"{_attrs(data_agent=a)}>'
                   f'<rect x="0" y="{_fmt(y)}" width="{_fmt(width)}" height="{LANE_H}" '
                   f'fill="{"#f7f7f7" if lane_of[a] % 2 == 0 else "#ffffff"}" stroke="#ddd"/>'
                   f'<text x="10" y="{_fmt(y + LANE_H / 2 + 4)}" font-size="12" font-weight="bold">'
                   f'{escape(a)}{" (myself)" if a == domain.myself else ""}</text></g>')
    # time axis
    axis_y = TOP + LANE_H * max(len(agents), 1)
    step = next(s for s in (1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 10 ** 9) if span / s <= 20)
    out.append(f'<g class="axis"><line x1="{LEFT}" y1="{_fmt(axis_y)}" x2="{_fmt(x_of(span))}" '
               f'y2="{_fmt(axis_y)}" stroke="#333"/>')
    t = 0.0
    while t <= span + 1e-9:
        x = x_of(t)
        out.append(f'<line x1="{_fmt(x)}" y1="{TOP}" x2="{_fmt(x)}" y2="{_fmt(axis_y + 5)}" stroke="#ccc" '
                   f'stroke-dasharray="2,3"/><text x="{_fmt(x)}" y="{_fmt(axis_y + 18)}" '
                   f'text-anchor="middle">{_fmt(t)}</text>')
        t += step
    out.append(f'<text x="{_fmt(x_of(span))}" y="{_fmt(axis_y + 31)}" text-anchor="end" fill="#555">time</text></g>')
    if result.report == "NO_PLAN":
        out.append(f'<text x="{LEFT + 10}" y="{TOP + 24}" font-size="14" fill="#a00">no plan within the bounds</text>')
    # actions
    pos: dict[int, tuple[float, float, float]] = {}     # id -> (x0, x1, lane centre y)
    for p in result.primitives:
        actor = p.agents[0] if p.agents else None
        x0 = x_of(p.begin)
        w = box_w[p.id]
        y = lane_y(actor) + (LANE_H - BOX_H) / 2
        pos[p.id] = (x0, x0 + w, y + BOX_H / 2)
        fill = COMM_COLOURS.get(p.communication or "", colours.get(actor, "#ccc"))
        rx = 12 if p.communication else 3
        tip = tooltip(domain, result, p)
        txt_colour = "#fff" if p.communication else "#000"
        out.append(f'<g class="action"{_attrs(data_id=p.id, data_step=p.step, data_agent=actor, data_name=p.name, data_begin=num(p.begin), data_end=num(p.end), data_communication=p.communication)}>'
                   f'<title>{escape(tip)}</title>'
                   f'<rect x="{_fmt(x0)}" y="{_fmt(y)}" width="{_fmt(w)}" height="{BOX_H}" rx="{rx}" '
                   f'fill="{fill}" stroke="#333"/>'
                   + _box_label((action_groups(p), action_groups(p, False)), x0, y, w, txt_colour, "label")
                   + '</g>')
        for other in p.agents[1:]:
            if other == actor or other not in lane_of:
                continue
            oy = lane_y(other) + (LANE_H - BOX_H) / 2
            out.append(f'<g class="joint"{_attrs(data_of=p.id, data_agent=other)}><title>{escape(tip)}</title>'
                       f'<line x1="{_fmt(x0 + w / 2)}" y1="{_fmt(min(y, oy) + BOX_H)}" x2="{_fmt(x0 + w / 2)}" '
                       f'y2="{_fmt(max(y, oy))}" stroke="{fill}" stroke-width="2" stroke-dasharray="3,2"/>'
                       f'<rect x="{_fmt(x0)}" y="{_fmt(oy)}" width="{_fmt(w)}" height="{BOX_H}" rx="{rx}" '
                       f'fill="{fill}" fill-opacity="0.25" stroke="{fill}" stroke-dasharray="4,2"/>'
                       + _box_label((joint_groups(p), action_groups(p, False)), x0, oy, w, "#000", "joint-label")
                       + '</g>')
    # causal links between agents
    for l in result.links:
        if actor_of.get(l.source) == actor_of.get(l.target) or l.source not in pos or l.target not in pos:
            continue
        sx, sy = pos[l.source][1], pos[l.source][2]
        tx, ty = pos[l.target][0], pos[l.target][2]
        dy = BOX_H / 2 if ty > sy else -BOX_H / 2
        sy2, ty2 = sy + dy * 0.6, ty - dy
        mid = (sx + tx) / 2
        d = f"M {_fmt(sx - 3)} {_fmt(sy2)} C {_fmt(mid + 20)} {_fmt(sy2)}, {_fmt(mid - 20)} {_fmt(ty2)}, {_fmt(tx + 4)} {_fmt(ty2)}"
        out.append(f'<path class="link"{_attrs(data_from=l.source, data_to=l.target, d=d)}>'
                   f'<title>{escape(f"causal link {l.source} -> {l.target}: " + ", ".join(l.variables))}</title></path>')
    out.append("</svg>")
    body = "\n".join(out)
    if standalone:
        return '<?xml version="1.0" encoding="UTF-8"?>\n' + body + "\n"
    return body


def tree_html(domain: Domain, result: PlanResult) -> str:
    """The decomposition tree as nested <details> (open), primitives as leaves."""
    prims = {p.id: p for p in result.primitives}
    comps = {c.id: c for c in result.compounds}

    def node(i: int, depth: int) -> str:
        if i in prims:
            p = prims[i]
            cls = "prim comm-" + p.communication if p.communication else "prim"
            return (f'<li class="{cls}" title={quoteattr(tooltip(domain, result, p))}>'
                    f'<span class="step">{p.step}</span> {escape(action_label(p))} '
                    f'<span class="time">[{num(p.begin)}-{num(p.end)}]</span></li>')
        if i not in comps:
            return f"<li>? {i}</li>"
        c = comps[i]
        if c.method is None:
            how = "goal already holds: nothing to do"
        else:
            how = c.method_name or f"alternative {c.method}"
        kids = "".join(node(k, depth + 1) for k in c.children)
        return (f'<li class="compound"><details open><summary>{escape(call(c.name, c.parameters))} '
                f'<span class="method">— {escape(how)}</span></summary><ul>{kids}</ul></details></li>')

    return '<ul class="tree">' + "".join(node(r, 1) for r in result.root) + "</ul>"


CSS = """
body { font-family: sans-serif; margin: 18px; color: #222; }
h1 { font-size: 18px; } h2 { font-size: 15px; margin-top: 22px; }
.tree, .tree ul { list-style: none; padding-left: 18px; }
.tree li { margin: 2px 0; }
.tree summary { cursor: pointer; font-weight: bold; }
.tree .method { font-weight: normal; color: #666; }
.tree .prim:hover { background: #ffd; }
.tree .step { display: inline-block; min-width: 20px; color: #888; }
.tree .time { color: #888; }
.comm-information { color: #2ca02c; } .comm-contradiction { color: #d62728; } .comm-question { color: #9467bd; }
pre { background: #f6f6f6; padding: 8px; }
"""


def html(domain: Domain, result: PlanResult) -> str:
    parts = ['<!DOCTYPE html>', '<html lang="en"><head><meta charset="utf-8"/>',
             f'<title>{escape(domain.source)}: plan</title><style>{CSS}</style></head><body>',
             f'<h1>{escape(domain.source)}</h1>',
             f'<p class="report">{escape(report_line(result))}</p>',
             '<h2>Streams</h2>', '<div class="streams">', svg(domain, result, standalone=False), '</div>',
             '<p class="hint">Hover an action for its parameters and, for a communication action, why it '
             'was inserted.</p>']
    if result.root:
        parts += ['<h2>Decomposition tree</h2>', tree_html(domain, result)]
    if result.report != "NO_PLAN":
        parts += ['<h2>Objective</h2>', f'<pre class="objective">{escape(chr(10).join(objective_lines(domain, result)))}</pre>']
    parts.append('</body></html>')
    return "\n".join(parts) + "\n"


def _answer_text(v) -> str:
    return param(v)


def _objective_short(result: PlanResult) -> str:
    return "[" + ", ".join(f"[{p}, {num(v)}]" for p, v in result.objective) + "]"


def contingent_html_part(domain: Domain, tree: Contingent, depth: int = 0) -> str:
    """One question of a contingent plan and its branches, each a foldable <details> holding
    the branch's lane set (or, where it asks again, the nested question)."""
    q = tree.question
    ask = q.primitives[0] if q.primitives else None
    head = f"question: {action_label(ask)}" if ask is not None else "question"
    why = f" ({reason_text(ask.reason)})" if ask is not None and ask.reason is not None else ""
    parts = [f'<div class="question" data-depth="{depth}"><p class="ask">{escape(head + why)}</p>',
             '<div class="streams">', svg(domain, q, standalone=False), '</div>']
    for b in tree.branches:
        answer = _answer_text(b.answer)
        if isinstance(b.result, Contingent):
            summary = f"answer {answer}: asks again"
            inner = contingent_html_part(domain, b.result, depth + 1)
        else:
            r = b.result
            summary = f"answer {answer}: {r.report}"
            if r.report == "OK":
                summary += f", {len(r.primitives)} actions, objective {_objective_short(r)}"
            inner = ('<div class="streams">' + svg(domain, r, standalone=False) + '</div>'
                     if r.report != "NO_PLAN" else '<p class="no-plan">no plan for this answer</p>')
        parts.append(f'<details class="branch" open{_attrs(data_answer=answer, data_depth=depth)}>'
                     f'<summary>{escape(summary)}</summary>{inner}</details>')
    parts.append('</div>')
    return "\n".join(parts)


def contingent_html(domain: Domain, tree: Contingent) -> str:
    parts = ['<!DOCTYPE html>', '<html lang="en"><head><meta charset="utf-8"/>',
             f'<title>{escape(domain.source)}: contingent plan</title><style>{CSS}'
             '.branch { margin-left: 18px; border-left: 3px solid #ddd; padding-left: 8px; }'
             '.branch > summary { cursor: pointer; font-weight: bold; }</style></head><body>',
             f'<h1>{escape(domain.source)}: a plan for every answer</h1>',
             contingent_html_part(domain, tree),
             '<p class="hint">Hover an action for its parameters and, for a communication action, why it '
             'is there. Each answer folds.</p>',
             '</body></html>']
    return "\n".join(parts) + "\n"


def render_contingent_file(domain: Domain, tree: Contingent, path: str) -> None:
    """Write the contingent plan `tree` to `path`, an HTML page (one lane set per branch,
    foldable); any other extension is a HatpError at `path`."""
    check_output(path)
    if not path.lower().endswith((".html", ".htm")):
        raise HatpError(Pos(path, 1, 1), "a contingent plan is drawn as an HTML page: the output "
                                         "must end with .html")
    write_atomically(path, contingent_html(domain, tree))


def render_file(domain: Domain, result: PlanResult, path: str) -> None:
    """Write `path`: .svg a standalone SVG, .html a page with the SVG and the tree."""
    check_output(path)
    content = svg(domain, result) if path.lower().endswith(".svg") else html(domain, result)
    write_atomically(path, content)


def check_output(path: str) -> None:
    """HatpError at `path` unless a picture can be written there: the name ends with .svg or
    .html, its folder exists, and the name is no directory, device or other non-regular file.
    Called before planning too, so that a long solve is not wasted on a bad name."""
    lower = path.lower()
    if not (lower.endswith(".svg") or lower.endswith(".html") or lower.endswith(".htm")):
        raise HatpError(Pos(path, 1, 1), "the output must end with .svg or .html")
    folder = os.path.dirname(path) or "."
    if not os.path.isdir(folder):
        raise HatpError(Pos(path, 1, 1), f"cannot write the file: no folder {folder}")
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return
    except OSError as err:
        raise HatpError(Pos(path, 1, 1), f"cannot write the file: {err.strerror}") from None
    if not stat.S_ISREG(st.st_mode):
        raise HatpError(Pos(path, 1, 1), "cannot write the file: it exists and is not a regular file")


def write_atomically(path: str, content: str) -> None:
    """Write `content` to `path` whole or not at all: into a new temporary file in the same
    folder (created exclusively, so no planted file or link is followed), flushed to the disk,
    then renamed over `path`. On any failure (a read-only place, a full disk) the temporary
    file is removed, `path` is left as it was, and the error is a HatpError at `path`."""
    folder = os.path.dirname(path) or "."
    data = content.encode("utf-8")
    tmp = None
    try:
        # the name's first 200 characters: a temporary name stays within the 255 allowed
        fd, tmp = tempfile.mkstemp(dir=folder, prefix="." + os.path.basename(path)[:200] + ".",
                                   suffix=".tmp")
        try:
            umask = os.umask(0)
            os.umask(umask)
            os.fchmod(fd, 0o666 & ~umask)   # the mode `open` gives a new file
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view):]
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
        tmp = None
    except OSError as err:
        raise HatpError(Pos(path, 1, 1), f"cannot write the file: {err.strerror or err}") from None
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
