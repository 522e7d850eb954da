"""The picture in a real browser: every scenario rendered as HTML and opened in headless
Chromium (playwright with the system's Chromium). Every action box is visible, no label is
wider or taller than its box (the text's getBBox inside the box's rect), the title, objective
and legend lie inside the picture, and hovering a
communication action shows its reason (the <title> of the element under the pointer).

Runs where playwright (the `test` extra) and a Chromium executable are present; skips with the
reason otherwise (.ci/run installs Debian's chromium where it can)."""

from __future__ import annotations

import glob
import os
import shutil

import pytest

from translator.frontend import load as frontend
from translator.presentation.output import reason_text
from translator.presentation.render import render_file

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENARIOS = sorted(glob.glob(os.path.join(ROOT, "scenarios", "*.hatp")))


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        found = shutil.which(name)
        if found:
            return found
    return None


def _skip_reason() -> str | None:
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "playwright is not installed (pip install -e '.[test]')"
    if _chromium() is None:
        return "no Chromium executable on PATH (apt-get install chromium)"
    return None


pytestmark = pytest.mark.skipif(_skip_reason() is not None, reason=_skip_reason() or "")


@pytest.fixture(scope="module")
def page():
    from playwright.sync_api import sync_playwright
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=_chromium(), headless=True,
                                     args=["--no-sandbox", "--disable-gpu"])
        try:
            pg = browser.new_page(viewport={"width": 1400, "height": 900})
            pg.set_default_timeout(10000)
            yield pg
        finally:
            browser.close()


# per box: its rect, the bounding box of each text inside it, visibility
_MEASURE = """() => {
  const out = [];
  for (const g of document.querySelectorAll('g.action, g.joint')) {
    const rect = g.querySelector('rect');
    const r = rect.getBBox();
    const cr = rect.getBoundingClientRect();
    const texts = [...g.querySelectorAll('text')].map(t => {
      const b = t.getBBox();
      return {x: b.x, y: b.y, w: b.width, h: b.height, text: t.textContent};
    });
    const style = getComputedStyle(g);
    out.push({kind: g.classList.contains('action') ? 'action' : 'joint',
              id: g.dataset.id || g.dataset.of, comm: g.dataset.communication || null,
              x: r.x, y: r.y, w: r.width, h: r.height,
              shown: cr.width > 0 && cr.height > 0 && style.visibility !== 'hidden'
                     && style.display !== 'none',
              texts});
  }
  return out;
}"""

# the title of the action box under the point (the element the pointer hovers)
_HOVERED = """([x, y]) => {
  const el = document.elementFromPoint(x, y);
  const g = el && el.closest('g.action');
  if (!g) return null;
  return {id: g.dataset.id, title: g.querySelector('title').textContent,
          hovered: g.matches(':hover')};
}"""


def _solve(path):
    from translator.procedural import solve
    costs = path[:-5] + "_costs.py"
    domain, _ = frontend.load_scenario((path,), costs=costs if os.path.exists(costs) else None)
    return domain, solve(domain)


@pytest.mark.parametrize("path", SCENARIOS, ids=os.path.basename)
def test_scenario_in_chromium(path, page, tmp_path):
    domain, result = _solve(path)
    out = tmp_path / "plan.html"
    render_file(domain, result, str(out))
    page.goto(out.as_uri())
    boxes = page.evaluate(_MEASURE)
    assert len([b for b in boxes if b["kind"] == "action"]) == len(result.primitives)
    problems = []
    for b in boxes:
        if b["kind"] == "action" and not b["shown"]:
            problems.append(f"box {b['id']} not visible")
        for t in b["texts"]:
            inside = (t["x"] >= b["x"] - 0.5 and t["x"] + t["w"] <= b["x"] + b["w"] + 0.5 and
                      t["y"] >= b["y"] - 0.5 and t["y"] + t["h"] <= b["y"] + b["h"] + 0.5)
            if not inside or "…" in t["text"]:
                problems.append(f"{b['kind']} {b['id']}: label {t['text']!r} "
                                f"({t['x']:.1f}+{t['w']:.1f}, {t['y']:.1f}+{t['h']:.1f}) outside its "
                                f"box ({b['x']:.1f}+{b['w']:.1f}, {b['y']:.1f}+{b['h']:.1f})")
    assert problems == []
    # the title, the objective in words and the legend lie inside the picture
    cut = page.evaluate("""() => {
      const svg = document.querySelector('svg.streams');
      const w = svg.viewBox.baseVal.width;
      return [...svg.querySelectorAll('text.title, text.objective, g.legend')]
        .map(e => e.getBBox()).filter(b => b.x + b.width > w + 0.5).map(b => b.x + b.width);
    }""")
    assert cut == []
    # hover every communication action: the pointer is on its box, whose title is its reason
    by_id = {str(p.id): p for p in result.primitives}
    for p in result.primitives:
        if not p.communication or p.reason is None:
            continue
        box = page.locator(f'g.action[data-id="{p.id}"] rect')
        box.scroll_into_view_if_needed()
        bb = box.bounding_box()
        centre = [bb["x"] + bb["width"] / 2, bb["y"] + bb["height"] / 2]
        page.mouse.move(*centre)
        got = page.evaluate(_HOVERED, centre)
        assert got is not None and got["id"] == str(p.id) and got["hovered"]
        assert "why " + reason_text(by_id[got["id"]].reason) in got["title"]


def test_every_communication_is_hovered():
    """The scenarios hold communication actions of every kind, so the hovering above is not
    vacuous."""
    kinds = set()
    for path in SCENARIOS:
        _, result = _solve(path)
        kinds |= {p.communication for p in result.primitives if p.reason is not None}
    assert kinds == {"information", "contradiction", "question"}
