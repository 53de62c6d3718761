"""Browser test of the static sliders on the built book page (no kernel, no network).

Needs the built book: ``make book-only`` (``make site-test`` builds it first), then
``.venv/bin/python -m pytest -m browser tests/test_static_sliders.py``. ``RCMODEL_SITE`` points
the test at another build folder (default ``_build/html``).

``_build/html`` is served on a free 127.0.0.1 port; on ``book/interactive.html`` every Plotly
figure with a ``layout.sliders`` is clicked near the right end of its slider rail, and the test
asserts that another precomputed trace is now plotted (visibility, data and title changed).
Screenshots of the first figure before and after go to ``_build/screenshots/``.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from _browser import CHROMIUM, CHROMIUM_ARGS, serve_directory

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
SITE = Path(os.environ.get("RCMODEL_SITE", ROOT / "_build" / "html"))
PAGE = "book/interactive.html"
SCREENSHOTS = ROOT / "_build" / "screenshots"
OFFSITE = re.compile(r"^(?!(https?|wss?)://127\.0\.0\.1[:/])(https?|wss?)://")

# state of the index-th slider figure: visible trace indices, title, data of the visible traces
_STATE_JS = """(i) => {
  const gd = Array.from(document.querySelectorAll('.plotly-graph-div'))
      .filter(g => g.layout && g.layout.sliders && g.layout.sliders.length)[i];
  const vis = gd.data.map((t, k) => (t.visible === false ? -1 : k)).filter(k => k >= 0);
  return {visible: vis, title: gd.layout.title.text || '',
          active: gd.layout.sliders[0].active,
          y: JSON.stringify(vis.map(k => gd.data[k].y))};
}"""


@pytest.fixture(scope="module")
def base_url():
    if not (SITE / PAGE).is_file():
        pytest.fail(f"{SITE / PAGE} does not exist: build the book first (make book-only)",
                    pytrace=False)
    with serve_directory(SITE) as url:
        yield url


@pytest.fixture(scope="module")
def page(base_url):
    sync_api = pytest.importorskip("playwright.sync_api")
    if not Path(CHROMIUM).is_file():
        pytest.fail(f"{CHROMIUM} not found (Debian package chromium)", pytrace=False)
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        pg = browser.new_page(viewport={"width": 1280, "height": 1000})
        pg.errors = []
        pg.on("pageerror", lambda exc: pg.errors.append(str(exc)))
        pg.offsite = []
        pg.on("request", lambda req: pg.offsite.append(req.url) if OFFSITE.match(req.url)
              else None)
        pg.goto(base_url + PAGE)
        pg.wait_for_function(
            "document.querySelectorAll('.plotly-graph-div').length > 0 && "
            "Array.from(document.querySelectorAll('.plotly-graph-div'))"
            ".every(g => g.querySelector('.main-svg'))", timeout=30_000)
        try:
            yield pg
        finally:
            browser.close()


def _n_slider_figures(page) -> int:
    return page.evaluate("""() => Array.from(document.querySelectorAll('.plotly-graph-div'))
        .filter(g => g.layout && g.layout.sliders && g.layout.sliders.length).length""")


def test_page_has_slider_figures(page):
    assert _n_slider_figures(page) >= 3        # shoulder height, pelvis X, pelvis Y
    assert not page.errors, page.errors
    assert not page.offsite, f"off-site requests: {page.offsite}"


def test_clicking_a_slider_step_changes_the_plotted_trace(page):
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    n = _n_slider_figures(page)
    for i in range(n):
        fig = page.locator(".plotly-graph-div").filter(has=page.locator(".slider-container")).nth(i)
        fig.scroll_into_view_if_needed()
        before = page.evaluate(_STATE_JS, i)
        if i == 0:
            fig.screenshot(path=str(SCREENSHOTS / "static_slider_before.png"))
        rail = fig.locator(".slider-rail-touch-rect").first
        box = rail.bounding_box()
        assert box is not None, f"slider figure {i}: no slider rail drawn"
        # pick the end of the rail away from the active step, so the click must move it
        go_left = before["active"] > 2
        x = box["width"] * (0.03 if go_left else 0.97)
        rail.click(position={"x": x, "y": box["height"] / 2})
        page.wait_for_function(f"() => ({_STATE_JS})({i}).title !== {before['title']!r}",
                               timeout=10_000)
        after = page.evaluate(_STATE_JS, i)
        if i == 0:
            fig.screenshot(path=str(SCREENSHOTS / "static_slider_after.png"))
        assert after["active"] != before["active"], f"slider figure {i}: step did not move"
        assert after["visible"] != before["visible"], f"slider figure {i}: same traces visible"
        assert after["y"] != before["y"], f"slider figure {i}: plotted data did not change"
        assert after["title"] != before["title"]
    assert not page.errors, page.errors


def test_static_page_says_how_to_launch_the_live_app(page):
    # the book build has no widget frontend: the app cell shows the launch note (and no widget)
    note = page.locator(".admonition", has_text="The live app needs a Python kernel")
    assert note.count() == 1
    links = note.first.locator("a").evaluate_all("els => els.map(a => a.href)")
    assert any("urlpath=voila/render/book/interactive.ipynb" in u for u in links), links
    assert page.locator(".jupyter-widgets, .widget-slider").count() == 0
