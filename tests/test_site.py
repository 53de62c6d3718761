"""Browser test of the built book: every page loads cleanly, offline, and its figures draw.

Run with ``make site-test`` (builds the book first) or, on an existing build,
``.venv/bin/python -m pytest -m browser tests/test_site.py``.

Debian's ``/usr/bin/chromium`` is driven through Playwright's sync API (no browser is downloaded;
``playwright install`` is never needed). ``_build/html`` is served on 127.0.0.1 at a free port and
each HTML page (except ``_static``, ``_sources``, ``genindex``, ``search``) is opened. For each
page the test asserts:

* no uncaught exception (``pageerror``) and no console message of type ``error``;
* every ``.plotly-graph-div`` contains a ``.main-svg`` (the figure was drawn by plotly.js);
* every Sphinx math element was typeset by the site's own MathJax (``mjx-container``);
* no request goes to a host other than 127.0.0.1, except ``REQUEST_HOST_ALLOWLIST``;
* every Plotly subplot has a plotting area at least ``MIN_PLOT_PX`` wide and tall (read from
  plotly.js's own layout, ``_fullLayout``: labels that take the whole width leave a 2 px plot),
  no figure draws the text "new text" (an annotation without text), and no figure title or axis
  title overlaps another title, runs out of its figure or sits under the modebar;
* no table is wider than the article column (split it; only a deliberate scroll box of
  ``rcmodel.figures.tables.show(scroll=True)`` may hold a wider one);
* the prose passes :func:`check_site.text_problems` (no raw MyST role, no template leftover).

A full-page screenshot of each page is written to ``_build/screenshots/`` for humans to look at.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
from pathlib import Path
from urllib.parse import urlparse

import pytest

from _browser import CHROMIUM, CHROMIUM_ARGS, serve_directory

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / "_build" / "html"
SCREENSHOTS = ROOT / "_build" / "screenshots"
#: Hosts other than 127.0.0.1 that a page may request. Empty on purpose: plotly.js and MathJax
#: are served from the site's own ``_static`` (see book/_ext/rcmodel_book.py), and the theme's
#: fonts and icons are vendored by pydata-sphinx-theme. Add a host here only with a reason.
REQUEST_HOST_ALLOWLIST: frozenset[str] = frozenset()
#: Smallest plotting area a reader can read a curve in, each way [px].
MIN_PLOT_PX = 40
SKIP_PARTS = {"_static", "_sources"}
SKIP_PAGES = {"genindex.html", "search.html"}
NO_SITE = "<no _build/html>"
_NO_SITE_MESSAGE = (
    f"{SITE.relative_to(ROOT)}/index.html does not exist: build the book first with `make book` "
    "(`make site-test` builds it, then runs this test)"
)


def _check_site():
    spec = importlib.util.spec_from_file_location("check_site", ROOT / "book" / "_ext" / "check_site.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


#: Per figure: subplots narrower or shorter than the minimum, "new text" placeholders, titles that
#: overlap each other or leave the figure (bounding boxes of the drawn SVG text).
_FIGURE_LAYOUT_JS = """(minPx) => [...document.querySelectorAll('.plotly-graph-div')].map(gd => {
  const fl = gd._fullLayout || {};
  const title = (fl.title && fl.title.text) || gd.id;
  const small = [];
  for (const [k, ax] of Object.entries(fl)) {
    if (!/^[xy]axis\\d*$/.test(k) || !ax || ax.visible === false || ax.overlaying) continue;
    if (typeof ax._length === 'number' && ax._length < minPx)
      small.push(`${k} ${Math.round(ax._length)} px`);
  }
  const texts = [...gd.querySelectorAll('text')].map(t => t.textContent.trim());
  const placeholders = texts.filter(t => t === 'new text').length;
  const box = gd.getBoundingClientRect();
  const titles = [...gd.querySelectorAll('.g-gtitle text, .g-xtitle text, .g-x2title text,'
    + ' .g-x3title text, .g-ytitle text, .g-y2title text, .g-y3title text')]
    .filter(t => t.textContent.trim())
    .map(t => ({text: t.textContent.trim().slice(0, 40), r: t.getBoundingClientRect()}));
  const overlaps = [], outside = [];
  for (const t of titles) {
    if (t.r.left < box.left - 1 || t.r.right > box.right + 1 || t.r.top < box.top - 1)
      outside.push(t.text);
  }
  for (let i = 0; i < titles.length; i++) for (let j = i + 1; j < titles.length; j++) {
    const a = titles[i].r, b = titles[j].r;
    const w = Math.min(a.right, b.right) - Math.max(a.left, b.left);
    const h = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
    if (w > 2 && h > 2) overlaps.push(`${titles[i].text} / ${titles[j].text}`);
  }
  // the modebar (drawn on hover, laid out always) must not cover the figure's title
  const bar = gd.querySelector('.modebar');
  const under = [];
  if (bar) {
    const m = bar.getBoundingClientRect();
    for (const t of gd.querySelectorAll('.g-gtitle text')) {
      const r = t.getBoundingClientRect();
      if (Math.min(r.right, m.right) - Math.max(r.left, m.left) > 2
          && Math.min(r.bottom, m.bottom) - Math.max(r.top, m.top) > 2)
        under.push(t.textContent.trim().slice(0, 40));
    }
  }
  return {title: String(title).slice(0, 60), small, placeholders, overlaps, outside, under};
})"""

#: Tables wider than the article column. The theme puts every table in a box that scrolls, so a
#: wide one shows only its first columns: it must be split, unless it is in the box of
#: rcmodel.figures.tables.show(scroll=True) (``.rcmodel-scroll``), a deliberate scroll.
_WIDE_TABLES_JS = """() => {
  const article = document.querySelector('article.bd-article') || document.querySelector('main');
  if (!article) return [];
  const limit = article.getBoundingClientRect().width;
  const scrolls = el => {
    const box = el.closest('.rcmodel-scroll');
    return !!box && getComputedStyle(box).overflowX === 'auto'
      && box.getBoundingClientRect().width <= limit + 1;
  };
  return [...article.querySelectorAll('table')]
    .filter(t => t.getBoundingClientRect().width > limit + 1 && !scrolls(t))
    .map(t => `${Math.round(t.getBoundingClientRect().width)} px > ${Math.round(limit)} px: `
      + (t.querySelector('tr') || t).textContent.trim().replace(/\\s+/g, ' ').slice(0, 60));
}"""


def _pages() -> list[str]:
    if not (SITE / "index.html").is_file():
        return [NO_SITE]
    pages = []
    for path in sorted(SITE.rglob("*.html")):
        rel = path.relative_to(SITE)
        if SKIP_PARTS.intersection(rel.parts) or rel.as_posix() in SKIP_PAGES:
            continue
        pages.append(rel.as_posix())
    return pages


@pytest.fixture(scope="module")
def site() -> Path:
    if not (SITE / "index.html").is_file():
        pytest.fail(_NO_SITE_MESSAGE, pytrace=False)
    return SITE


@pytest.fixture(scope="module")
def base_url(site):
    with serve_directory(site) as url:
        yield url


@pytest.fixture(scope="module")
def browser_context(site, tmp_path_factory):
    if not (Path(CHROMIUM).is_file() and os.access(CHROMIUM, os.X_OK)):
        pytest.fail(f"{CHROMIUM} not found: apt-get install chromium", pytrace=False)
    from playwright.sync_api import sync_playwright

    profile = tmp_path_factory.mktemp("chromium-profile")  # a fresh user-data dir
    with sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            str(profile),
            executable_path=CHROMIUM,
            args=CHROMIUM_ARGS,
            headless=True,
            viewport={"width": 1280, "height": 900},
        )
        try:
            yield context
        finally:
            context.close()
    shutil.rmtree(profile, ignore_errors=True)


def _is_local(url: str) -> bool:
    parsed = urlparse(url)
    if parsed.scheme in ("data", "blob", "about", "chrome-error"):
        return True
    return parsed.hostname == "127.0.0.1" or parsed.hostname in REQUEST_HOST_ALLOWLIST


@pytest.mark.parametrize("page_path", _pages())
def test_page_loads_offline_and_draws(page_path, request):
    if page_path == NO_SITE:
        pytest.fail(_NO_SITE_MESSAGE, pytrace=False)
    base_url = request.getfixturevalue("base_url")
    browser_context = request.getfixturevalue("browser_context")
    errors: list[str] = []
    offsite: list[str] = []

    def on_route(route):
        if _is_local(route.request.url):
            route.continue_()
        else:
            offsite.append(route.request.url)
            route.abort()

    page = browser_context.new_page()
    page.route("**/*", on_route)
    page.on("pageerror", lambda exc: errors.append(f"pageerror: {exc}"))
    page.on(
        "console",
        lambda msg: errors.append(f"console.{msg.type}: {msg.text}") if msg.type == "error" else None,
    )
    try:
        page.goto(base_url + page_path, wait_until="networkidle")
        # Let MathJax finish its first typeset pass when the page loads it.
        page.evaluate(
            "async () => { const s = window.MathJax && window.MathJax.startup;"
            " if (s && s.promise) { await s.promise; } }"
        )
        n_figures = page.locator(".plotly-graph-div").count()
        if n_figures:
            page.wait_for_function(
                "() => [...document.querySelectorAll('.plotly-graph-div')]"
                ".every(d => d.querySelector('.main-svg'))",
                timeout=15_000,
            )
        undrawn = page.evaluate(
            "() => [...document.querySelectorAll('.plotly-graph-div')]"
            ".filter(d => !d.querySelector('.main-svg')).map(d => d.id)"
        )
        untypeset = page.evaluate(
            "() => [...document.querySelectorAll('.math')]"
            ".filter(m => !m.querySelector('mjx-container')).map(m => m.textContent.slice(0, 60))"
        )
        figures = page.evaluate(_FIGURE_LAYOUT_JS, MIN_PLOT_PX)
        wide_tables = page.evaluate(_WIDE_TABLES_JS)
        html = page.content()
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        shot = SCREENSHOTS / (page_path.removesuffix(".html").replace("/", "__") + ".png")
        page.screenshot(path=str(shot), full_page=True)
    finally:
        page.close()

    problems = [f"browser error: {e}" for e in errors]
    problems += [f"request off 127.0.0.1 (not in REQUEST_HOST_ALLOWLIST): {u}" for u in offsite]
    problems += [f"plotly figure without .main-svg: #{i}" for i in undrawn]
    problems += [f"math not typeset by MathJax: {t!r}" for t in untypeset]
    for f in figures:
        problems += [f"figure {f['title']!r}: plotting area under {MIN_PLOT_PX} px: {s}"
                     for s in f["small"]]
        if f["placeholders"]:
            problems.append(f"figure {f['title']!r}: {f['placeholders']} 'new text' placeholder(s)")
        problems += [f"figure {f['title']!r}: titles overlap: {o}" for o in f["overlaps"]]
        problems += [f"figure {f['title']!r}: title outside the figure: {o!r}" for o in f["outside"]]
        problems += [f"figure {f['title']!r}: title under the modebar: {o!r}" for o in f["under"]]
    problems += [f"table wider than the content column (split it): {t}" for t in wide_tables]
    problems += _check_site().text_problems(page_path, html)
    assert not problems, f"{page_path} (screenshot {shot.relative_to(ROOT)}):\n" + "\n".join(
        problems
    )
