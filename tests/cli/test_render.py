"""The streams picture: well-formed SVG, one lane per agent, one box per primitive task (as long
as its duration), one arrow per cross-agent causal link; the HTML page with a foldable tree."""

from __future__ import annotations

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
    legend = {i.get("data-label") for i in by_class(root, "legend-item")}
    assert {"information", "contradiction", "question"} <= legend


def test_tooltip_says_why_a_communication_was_inserted(tmp_path):
    root = check_picture(make_domain(), ok_result(), tmp_path / "p.svg")
    g = next(g for g in by_class(root, "action") if g.get("data-id") == "1")
    tip = g.find(NS + "title").text
    assert "parameters: A = JIDO, B = HERAKLES, E = BLACK_TAPE, T = isIn" in tip
    assert "why (information): HERAKLES does not know BLACK_TAPE.isIn" in tip
    assert "inserted before step 2 Pick(HERAKLES, BLACK_TAPE)" in tip


def test_tooltip_contradiction_reason(tmp_path):
    from translator.model import InitialValue
    d = make_domain(initial_extra=(InitialValue("BLACK_TAPE", "isIn", "HERAKLES", "=", "PINK_TRASHBIN"),),
                    hide_black=False)
    r = ok_result()
    r.primitives[0].name, r.primitives[0].communication = "Force", "contradiction"
    root = check_picture(d, r, tmp_path / "p.svg")
    tip = by_class(root, "action")[0].find(NS + "title").text
    assert "HERAKLES believes BLACK_TAPE.isIn = PINK_TRASHBIN, JIDO: BLUE_TRASHBIN" in tip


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
    from translator.procedural.search import solve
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
