"""Browser test of the live app: Voilà serves book/interactive.ipynb, a keyboard moves a slider.

Run with ``.venv/bin/python -m pytest -m browser tests/test_voila.py``. Voilà is started on a free
127.0.0.1 port as a subprocess (and always terminated); Debian's ``/usr/bin/chromium`` is driven
through Playwright (no browser is downloaded). The only request off 127.0.0.1 allowed is Voilà's
Font Awesome CSS from a CDN, which the app does not need (it fails offline, harmlessly).

The test waits for both app figures to be drawn with traces (the app's figures used to race: see
"Figures" in rcmodel.apps.widgets), focuses the first slider's handle (arm length), presses
ArrowRight three times (3 x 5 mm) and asserts that the readout shows the v_max the model computes
for that arm length and that both drawn figures changed; then it switches to sprint mode and
waits for the model's 100 m time and the speed curve (with no leftover axis or band of the
energy figure). Screenshots
``voila_before.png``, ``voila_after.png`` and ``voila_sprint.png`` go to ``_build/screenshots/``.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pytest

from _browser import chromium, expected_readout, free_port, server

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "book" / "interactive.ipynb"
SCREENSHOTS = ROOT / "_build" / "screenshots"
VOILA = Path(sys.executable).with_name("voila")
OFFSITE = re.compile(r"^(?!(https?|wss?)://127\.0\.0\.1[:/])(https?|wss?)://")
START_TIMEOUT_S = 90
#: Voilà's page template links Font Awesome's CSS from this CDN (the only off-site request).
FONT_AWESOME = "cdn.jsdelivr.net/npm/@fortawesome/"
#: Page errors that do not fail the test (none).
TOLERATED_ERRORS: set[str] = set()
UPDATE_TIMEOUT_MS = 30_000

# each plotly div's data as a JSON string, to compare before/after figure by figure
_FIGURE_DATA_JS = """() => Array.from(document.querySelectorAll('.js-plotly-plot'))
    .map(g => JSON.stringify((g.data || []).map(t => [t.name, t.x, t.y])))"""


@pytest.fixture(scope="module")
def voila_url():
    if not VOILA.is_file():
        pytest.fail(f"{VOILA} not found: install the stack (make install)", pytrace=False)
    port = free_port()
    cmd = [VOILA, NOTEBOOK.relative_to(ROOT), f"--port={port}", "--no-browser",
           "--Voila.ip=127.0.0.1"]
    with server(cmd, name="voila", url=f"http://127.0.0.1:{port}/", probe="voila/static/favicon.ico",
                log=ROOT / "_build" / "voila-test.log", cwd=ROOT, timeout_s=START_TIMEOUT_S) as url:
        yield url


@pytest.fixture(scope="module")
def browser():
    with chromium() as b:
        yield b


_READOUT_HAS_JS = "t => document.querySelector('.rcmodel-readout').innerText.includes(t)"


def _wait(page, js, arg, what, errors=()):
    """wait_for_function, failing with the readout text and a screenshot instead of a bare timeout."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    try:
        page.wait_for_function(js, arg=arg, timeout=UPDATE_TIMEOUT_MS)
    except PlaywrightTimeout:
        shot = SCREENSHOTS / "voila_failure.png"
        page.screenshot(path=str(shot), full_page=True)
        readout = page.inner_text(".rcmodel-readout")
        pytest.fail(f"no {what} after {UPDATE_TIMEOUT_MS / 1000:g} s; readout: {readout!r}; "
                    f"screenshot {shot.relative_to(ROOT)}; page errors: {list(errors)}", pytrace=False)


def _expected_sprint_readout(arm_length_mm: float) -> str:
    from rcmodel.inputs import config
    from rcmodel.model.paper import sprint

    setup, params = config.load()
    s = setup.replace(**{"athlete.arm_length_mm": arm_length_mm})
    x, y = (c / 1000 for c in s.seat.pelvis_mm)
    return f"t_100m = {sprint.simulate(s, params, x, y).summary['t_100m_s']:.2f} s"


# the second figure is the sprint speed curve, with no leftover of the energy figure
_SPRINT_FIGURE_JS = """() => { const g = document.querySelectorAll('.js-plotly-plot')[1];
    return g && g.layout && !('yaxis3' in g.layout) && (g.layout.shapes || []).length === 0
        && (g.data || []).length > 0
        && (g.layout.title.text || '').toLowerCase().includes('sprint'); }"""


def test_keyboard_slider_updates_readout_and_figure(voila_url, browser):
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page = browser.new_page(viewport={"width": 1500, "height": 1200})
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    offsite: list[str] = []
    # Requests are watched, not intercepted (page.route() would slow every request down; the
    # machine is offline anyway).
    page.on("request", lambda req: offsite.append(req.url) if OFFSITE.match(req.url) else None)
    try:
        page.goto(voila_url, timeout=START_TIMEOUT_S * 1000)
        page.wait_for_selector(".rcmodel-readout", timeout=START_TIMEOUT_S * 1000)
        # both app figures drawn with their traces (not just empty axes)
        page.wait_for_function(
            "Array.from(document.querySelectorAll('.rcmodel-app .js-plotly-plot'))"
            ".filter(g => (g.data || []).length > 0).length >= 2",
            timeout=START_TIMEOUT_S * 1000)
        page.wait_for_timeout(500)
        assert "This static page has none" not in page.inner_text("body")   # a live kernel
        before_text = page.inner_text(".rcmodel-readout")
        before_data = page.evaluate(_FIGURE_DATA_JS)
        assert expected_readout(250) in before_text
        page.screenshot(path=str(SCREENSHOTS / "voila_before.png"), full_page=True)

        handle = page.locator(".noUi-handle").first      # the first slider: arm length
        handle.focus()
        for _ in range(3):
            page.keyboard.press("ArrowRight")
        expected = expected_readout(265)
        _wait(page, _READOUT_HAS_JS, expected, f"readout with {expected!r}", errors)
        _wait(page, f"b => ({_FIGURE_DATA_JS})().slice(0, 2).every((d, i) => d !== b[i])",
              before_data, "both figures redrawn", errors)
        page.wait_for_timeout(500)
        after_text = page.inner_text(".rcmodel-readout")
        after_data = page.evaluate(_FIGURE_DATA_JS)
        page.screenshot(path=str(SCREENSHOTS / "voila_after.png"), full_page=True)

        # sprint mode: the readout shows the race time, the right figure becomes the speed curve
        # and loses the energy figure's third axis and grey bands
        page.get_by_text("Sprint (100 m)").click()
        t_expected = _expected_sprint_readout(265)
        _wait(page, _READOUT_HAS_JS, t_expected, f"readout with {t_expected!r}", errors)
        _wait(page, _SPRINT_FIGURE_JS, None, "sprint speed curve drawn", errors)
        page.wait_for_timeout(500)
        page.screenshot(path=str(SCREENSHOTS / "voila_sprint.png"), full_page=True)
    finally:
        page.close()
    assert after_text != before_text and expected in after_text
    assert len(after_data) >= 2 and all(a != b for a, b in zip(after_data[:2], before_data[:2], strict=True))
    figs = [json.loads(d) for d in after_data]
    assert len(figs) >= 2 and all(len(f) > 0 for f in figs[:2])
    errors = [e for e in errors if e not in TOLERATED_ERRORS]
    assert not errors, "browser errors:\n" + "\n".join(errors)
    assert all(FONT_AWESOME in u for u in offsite), f"unexpected off-site requests: {offsite}"
