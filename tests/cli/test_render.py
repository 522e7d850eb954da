"""The streams picture: well-formed SVG, one lane per agent, one box per primitive task (as long
as its duration), one arrow per cross-agent causal link; the HTML page with a foldable tree."""

from __future__ import annotations

import dataclasses
import glob
import os
import xml.etree.ElementTree as ET
from html.parser import HTMLParser

import pytest

from plan_fixtures import make_domain, ok_result, question_domain, question_result
from translator.plan import PlanResult
from translator.presentation.render import render_file, svg

NS = "{http://www.w3.org/2000/svg}"
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def by_class(root, cls):
    return [e for e in root.iter() if cls in (e.get("class") or "").split()]


def check_picture(domain, result, path):
    """The invariants of every picture; returns the parsed SVG root."""
    render_file(domain, result, str(path))
    root = ET.parse(str(path)).getroot()
    assert root.tag == NS + "svg"
    lanes = by_class(root, "lane")
    agents_with_actions = {a for p in result.primitives for a in p.agents}
    assert {l.get("data-agent") for l in lanes} >= agents_with_actions
    assert len(lanes) == len({l.get("data-agent") for l in lanes})
    actions = by_class(root, "action")
    assert sorted(int(a.get("data-id")) for a in actions) == sorted(p.id for p in result.primitives)
    actor = {p.id: p.agents[0] if p.agents else None for p in result.primitives}
    cross = {(l.source, l.target) for l in result.links if actor[l.source] != actor[l.target]}
    links = by_class(root, "link")
    assert {(int(l.get("data-from")), int(l.get("data-to"))) for l in links} == cross
    assert len(links) == len(cross)
    return root


def test_svg_lanes_boxes_links(tmp_path):
    d, r = make_domain(), ok_result()
    root = check_picture(d, r, tmp_path / "plan.svg")
    assert [l.get("data-agent") for l in by_class(root, "lane")] == ["JIDO", "HERAKLES"]
    assert len(by_class(root, "link")) == 1                  # only 1 -> 2 crosses agents
    boxes = {int(g.get("data-id")): g for g in by_class(root, "action")}
    w = {i: float(g.find(NS + "rect").get("width")) for i, g in boxes.items()}
    x = {i: float(g.find(NS + "rect").get("x")) for i, g in boxes.items()}
    # box length proportional to the duration: GiveInfo 2, Pick 1, Throw 2
    assert w[1] == pytest.approx(2 * w[2]) and w[3] == pytest.approx(w[1])
    # Pick(JIDO) (4) and Pick(HERAKLES) (2) both begin at 2, right where the information ends
    assert x[4] == pytest.approx(x[2]) == pytest.approx(x[1] + w[1])
    # boxes sit in their actor's lane
    lane_y = {l.get("data-agent"): float(l.find(NS + "rect").get("y")) for l in by_class(root, "lane")}
    for i, agent in [(1, "JIDO"), (2, "HERAKLES"), (4, "JIDO")]:
        y = float(boxes[i].find(NS + "rect").get("y"))
        assert lane_y[agent] <= y < lane_y[agent] + 64
    # the joint information action has a dashed outline in HERAKLES's lane
    assert [(j.get("data-of"), j.get("data-agent")) for j in by_class(root, "joint")] == [("1", "HERAKLES")]


def test_communication_colours_and_legend(tmp_path):
    d, r = make_domain(), ok_result()
    r.primitives[0].name, r.primitives[0].communication = "Force", "contradiction"
    root = check_picture(d, r, tmp_path / "c.svg")
    fills = {g.get("data-communication"): g.find(NS + "rect").get("fill") for g in by_class(root, "action")}
    qroot = check_picture(question_domain(), question_result(), tmp_path / "q.svg")
    qfill = by_class(qroot, "action")[0].find(NS + "rect").get("fill")
    info = by_class(check_picture(d, ok_result(), tmp_path / "i.svg"), "action")[0].find(NS + "rect").get("fill")
    assert len({info, fills["contradiction"], qfill}) == 3
    assert fills["contradiction"] not in {fills[None]}
    # the legend shows the kinds of action present only
    legend = {i.get("data-label") for i in by_class(root, "legend-item") if i.get("data-kind") == "comm"}
    assert legend == {"contradiction"}
    qlegend = {i.get("data-label") for i in by_class(qroot, "legend-item") if i.get("data-kind") == "comm"}
    assert qlegend == {"question"}
    # the causal-link sample only where an arrow is drawn
    assert [i for i in by_class(root, "legend-item") if i.get("data-kind") == "link"]
    assert not [i for i in by_class(qroot, "legend-item") if i.get("data-kind") == "link"]


def test_tooltip_says_why_a_communication_was_inserted(tmp_path):
    root = check_picture(make_domain(), ok_result(), tmp_path / "p.svg")
    g = next(g for g in by_class(root, "action") if g.get("data-id") == "1")
    tip = g.find(NS + "title").text
    assert "parameters: A = JIDO, B = HERAKLES, E = BLACK_TAPE, T = isIn" in tip
    assert ("why information: HERAKLES does not know BLACK_TAPE.isIn (myself: BLUE_TRASHBIN); "
            "read by 2: Pick(HERAKLES, BLACK_TAPE)") in tip


def test_tooltip_is_the_results_reason_not_recomputed(tmp_path):
    """The hover text is the reason the planner gave (here one no replay would give)."""
    import dataclasses
    r = ok_result()
    r.primitives[0].reason = dataclasses.replace(r.primitives[0].reason, robot_value="PINK_TRASHBIN")
    root = check_picture(make_domain(), r, tmp_path / "p.svg")
    tip = next(g for g in by_class(root, "action") if g.get("data-id") == "1").find(NS + "title").text
    assert "(myself: PINK_TRASHBIN)" in tip
    r.primitives[0].reason = None
    root = check_picture(make_domain(), r, tmp_path / "n.svg")
    tip = next(g for g in by_class(root, "action") if g.get("data-id") == "1").find(NS + "title").text
    assert "why" not in tip


def test_tooltip_contradiction_reason(tmp_path):
    from translator.model import InitialValue
    d = make_domain(initial_extra=(InitialValue("BLACK_TAPE", "isIn", "HERAKLES", "=", "PINK_TRASHBIN"),),
                    hide_black=False)
    r = ok_result()
    r.primitives[0].name, r.primitives[0].communication = "Force", "contradiction"
    r.primitives[0].reason = dataclasses.replace(r.primitives[0].reason, case="contradiction",
                                                 belief="PINK_TRASHBIN")
    root = check_picture(d, r, tmp_path / "p.svg")
    tip = by_class(root, "action")[0].find(NS + "title").text
    assert "HERAKLES believes BLACK_TAPE.isIn = PINK_TRASHBIN, myself BLUE_TRASHBIN" in tip


class _Count(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags = {}
        self.titles = []

    def handle_starttag(self, tag, attrs):
        self.tags[tag] = self.tags.get(tag, 0) + 1
        for k, v in attrs:
            if k == "title" and tag == "li":
                self.titles.append(v)


def test_html_page_has_svg_and_foldable_tree(tmp_path):
    path = tmp_path / "plan.html"
    render_file(make_domain(), ok_result(), str(path))
    page = path.read_text()
    c = _Count()
    c.feed(page)
    assert c.tags.get("svg") == 1
    assert c.tags.get("details") == 3 and c.tags.get("summary") == 3      # three compound tasks
    assert len(c.titles) == 5                                             # one leaf per primitive
    assert any("HERAKLES does not know BLACK_TAPE.isIn" in t for t in c.titles)
    assert "Objective, minimised in this order: priority 2: 3" in page
    assert "Handle(JIDO)" in page and "alternative 0" in page
    # the inline SVG is well-formed XML too
    start, end = page.index("<svg"), page.index("</svg>") + len("</svg>")
    ET.fromstring(page[start:end])


def test_no_plan_and_bad_extension(tmp_path):
    root = check_picture(make_domain(), PlanResult(report="NO_PLAN", planner="asp"), tmp_path / "n.svg")
    assert by_class(root, "action") == []
    from translator.errors import HatpError
    with pytest.raises(HatpError):
        render_file(make_domain(), ok_result(), str(tmp_path / "plan.png"))


SCENARIOS = sorted(glob.glob(os.path.join(ROOT, "scenarios", "*.hatp")))


@pytest.mark.parametrize("path", SCENARIOS, ids=os.path.basename)
def test_every_scenario_renders(path, tmp_path):
    from translator.frontend import load as frontend
    from translator.procedural import solve
    costs = path[:-5] + "_costs.py"
    domain, _ = frontend.load_scenario((path,), costs=costs if os.path.exists(costs) else None)
    result = solve(domain)
    check_picture(domain, result, tmp_path / "plan.svg")
    render_file(domain, result, str(tmp_path / "plan.html"))
    assert "<details" in (tmp_path / "plan.html").read_text() or not result.compounds


def test_cli_render_writes_both_formats(tmp_path):
    from click.testing import CliRunner
    import sys
    sys.path.insert(0, ROOT)
    from cli import main
    scenario = os.path.join(ROOT, "scenarios", "clean_table_6_1.hatp")
    for name in ("p.svg", "p.html"):
        out = tmp_path / name
        res = CliRunner().invoke(main, ["render", scenario, "-o", str(out), "--planner", "procedural"])
        assert res.exit_code == 0, res.output
        assert out.exists() and "<svg" in out.read_text()
    root = ET.parse(str(tmp_path / "p.svg")).getroot()
    assert len(by_class(root, "action")) == 5 and len(by_class(root, "lane")) == 2


# --------------------------------------------------------------------------- labels

def _solved(path, planner="procedural"):
    from translator.frontend import load as frontend
    from translator.procedural import solve
    costs = path[:-5] + "_costs.py"
    domain, _ = frontend.load_scenario((path,), costs=costs if os.path.exists(costs) else None)
    if planner == "asp":
        from translator.asp.solve import solve as asp_solve
        from translator.options import PlanOptions
        return domain, asp_solve(domain, PlanOptions())
    return domain, solve(domain)


def label_problems(root) -> list[str]:
    """Every box label checked against its box with the renderer's per-character width of the
    monospaced font: inside the box, never cut (no ellipsis)."""
    from translator.presentation.render import CHAR_EM, PAD
    out = []
    for g in by_class(root, "action") + by_class(root, "joint"):
        rect = g.find(NS + "rect")
        w, h = float(rect.get("width")), float(rect.get("height"))
        for t in g.findall(NS + "text"):
            size = float(t.get("font-size"))
            lines = [sp.text or "" for sp in t.findall(NS + "tspan")]
            assert "monospace" in t.get("font-family")
            for line in lines:
                if "…" in line:
                    out.append(f"{g.get('data-id') or g.get('data-of')}: cut {line!r}")
                if len(line) * CHAR_EM * size > w - 2 * PAD + 1e-6:
                    out.append(f"{g.get('data-id') or g.get('data-of')}: {line!r} wider than {w}")
            if len(lines) * size * 1.2 > h:
                out.append(f"{g.get('data-id') or g.get('data-of')}: {len(lines)} lines taller than {h}")
    return out


@pytest.mark.parametrize("path", SCENARIOS, ids=os.path.basename)
def test_labels_fit_their_boxes(path, tmp_path):
    domain, result = _solved(path)
    root = check_picture(domain, result, tmp_path / "plan.svg")
    assert label_problems(root) == []
    # every action box is labelled with at least its name, wrapped at its humps
    for g in by_class(root, "action"):
        text = "".join(sp.text for sp in g.find(NS + "text").findall(NS + "tspan"))
        assert text.startswith(g.get("data-name")), text


def test_long_names_wrap_instead_of_being_cut(tmp_path):
    from translator.presentation.render import fit
    groups = [(["Give", "Information", "About"], ""), (["JIDO_ROBOT,", "HERAKLES_HUMAN"], " ")]
    # wide enough at 10 px for the name on one line and the parameters on two
    assert fit(groups, 160) == (10, ["GiveInformationAbout", "JIDO_ROBOT,", "HERAKLES_HUMAN"])
    # narrower: the name alone wraps at its humps
    assert fit(groups, 70) is None
    assert fit(groups[:1], 70) == (9, ["Give", "Information", "About"])
    assert fit(groups, 10) is None           # far too narrow: no label rather than a cut one
    domain, result = _solved(os.path.join(ROOT, "scenarios", "clean_table_7.hatp"))
    page = tmp_path / "p.svg"
    render_file(domain, result, str(page))
    assert "…" not in page.read_text()


def test_receiving_side_of_a_joint_action_is_labelled(tmp_path):
    domain, result = _solved(os.path.join(ROOT, "scenarios", "clean_table_7.hatp"))
    root = check_picture(domain, result, tmp_path / "p.svg")
    joint = {j.get("data-of"): " ".join(sp.text for sp in j.find(NS + "text").findall(NS + "tspan"))
             for j in by_class(root, "joint")}
    comm = [p for p in result.primitives if p.communication]
    assert comm
    for p in comm:
        assert "told by JIDO_ROBOT" in joint[str(p.id)]
    give = next(p for p in result.primitives if p.name == "GiveObject")
    assert "with JIDO_ROBOT" in joint[str(give.id)]


def test_objective_in_words(tmp_path):
    domain, result = _solved(os.path.join(ROOT, "scenarios", "clean_table_7.hatp"))
    root = check_picture(domain, result, tmp_path / "p.svg")
    words = by_class(root, "objective")[0].text
    assert words == f"Objective: the sum of the actions' costs, {result.cost}, minimised."


@pytest.mark.parametrize("planner", ["asp", "procedural"])
def test_scenario_hover_text_is_the_planners_reason(planner, tmp_path):
    from translator.presentation.output import reason_text
    domain, result = _solved(os.path.join(ROOT, "scenarios", "clean_table_7.hatp"), planner)
    root = check_picture(domain, result, tmp_path / "p.svg")
    tips = {g.get("data-id"): g.find(NS + "title").text for g in by_class(root, "action")}
    comm = [p for p in result.primitives if p.communication]
    assert len(comm) == 2
    for p in comm:
        assert "why " + reason_text(p.reason) in tips[str(p.id)]


# --------------------------------------------------------------------------- contingent

def contingent_6_2():
    """The 6.2 scenario's plan for every answer, built from solved results: the question, then
    the scenario answered with each value the attribute may take."""
    from translator.driver import answer_choices, with_answer
    from translator.plan import Branch, Contingent
    from translator.procedural import solve
    domain, q = _solved(os.path.join(ROOT, "scenarios", "clean_table_6_2.hatp"))
    assert q.report == "QUESTION"
    branches = []
    for text, value in answer_choices(domain, q.question.entity, q.question.attribute).items():
        answered = with_answer(domain, q.question.entity, q.question.attribute, value, q.question.agent)
        branches.append(Branch(value, solve(answered)))
    return domain, Contingent(q, branches)


def test_contingent_tree_one_lane_set_per_branch(tmp_path):
    from translator.presentation.render import render_contingent_file
    domain, tree = contingent_6_2()
    path = tmp_path / "tree.html"
    render_contingent_file(domain, tree, str(path))
    page = path.read_text()
    c = _Count()
    c.feed(page)
    drawn = [b for b in tree.branches if b.result.report != "NO_PLAN"]
    assert len(drawn) >= 2
    assert c.tags.get("svg") == 1 + len(drawn)           # the question's, then one per branch
    assert page.count('<details class="branch"') == len(tree.branches)
    for b in tree.branches:
        assert f'data-answer="{b.answer if b.answer is not None else "NULL"}"' in page
    # each SVG is well-formed and its labels fit
    for chunk in page.split("<svg")[1:]:
        root = ET.fromstring("<svg" + chunk[:chunk.index("</svg>") + len("</svg>")])
        assert label_problems(root) == []
    from translator.errors import HatpError
    with pytest.raises(HatpError, match="HTML"):
        render_contingent_file(domain, tree, str(tmp_path / "tree.svg"))


def test_contingent_tree_nests(tmp_path):
    from translator.plan import Branch, Contingent
    from translator.presentation.render import render_contingent_file
    domain, tree = contingent_6_2()
    nested = Contingent(tree.question, [Branch(tree.branches[0].answer, tree)] + tree.branches[1:])
    path = tmp_path / "nested.html"
    render_contingent_file(domain, nested, str(path))
    page = path.read_text()
    assert 'data-depth="1"' in page and "asks again" in page
    assert page.count('<details class="branch"') == 2 * len(tree.branches)   # 1 + inner + the rest


def test_render_contingent_command_draws_the_tree_of_solve_contingent(tmp_path):
    """`hatp render --contingent` draws the tree solve --contingent gives: one branch section
    per answer, with the answers of the JSON tree; an .svg output is a usage error."""
    import json
    import subprocess
    import sys
    scenario = os.path.join(ROOT, "scenarios", "clean_table_6_2.hatp")
    tree = json.loads(subprocess.run([sys.executable, os.path.join(ROOT, "cli.py"), "solve", scenario,
                                      "--contingent", "--format", "json"],
                                     capture_output=True, text=True, cwd=ROOT, check=True).stdout)
    out = tmp_path / "tree.html"
    done = subprocess.run([sys.executable, os.path.join(ROOT, "cli.py"), "render", scenario,
                           "--contingent", "-o", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    page = out.read_text()
    assert page.count('<details class="branch"') == len(tree["branches"]) >= 2
    for branch in tree["branches"]:
        assert f'data-answer="{branch["answer"]}"' in page
    bad = subprocess.run([sys.executable, os.path.join(ROOT, "cli.py"), "render", scenario,
                          "--contingent", "-o", str(tmp_path / "tree.svg")],
                         capture_output=True, text=True, cwd=ROOT)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr and ".html" in bad.stderr
