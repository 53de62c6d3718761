"""Browser test of the notebook as a Binder user meets it: JupyterLab, Run All, a slider moved.

Run with ``.venv/bin/python -m pytest -m browser tests/test_lab.py``. JupyterLab is started on a
free 127.0.0.1 port with a throw-away settings folder (no autosave, no windowing, no news) on a
copy of ``book/interactive.ipynb`` in a temporary folder, so the repository's notebook is never
written. Debian's ``/usr/bin/chromium`` is driven through Playwright.

What it checks, in one page load:

1. Run All on a fresh kernel (the static sliders are computed into an empty figure cache), then
   Restart & Run All (they are loaded from it): after each, every Plotly figure on the page
   (the app's two figures and the static sliders) has at least one trace, and every slider's
   value is readable (the element at the centre of each readout is the readout itself, not a
   figure drawn over it).
2. Three ArrowRight presses on the first slider (arm length, 3 x 5 mm) give the readout the
   v_max the model computes, and both app figures are redrawn.

The failure this guards: Run All used to leave the workspace figure as empty axes (see
"Figures" in :mod:`rcmodel.apps.widgets`).
"""

from __future__ import annotations

import json
import os
import shutil
import sys
from pathlib import Path

import pytest

from _browser import chromium, expected_readout, free_port, server

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "book" / "interactive.ipynb"
SCREENSHOTS = ROOT / "_build" / "screenshots"
LAB = Path(sys.executable).with_name("jupyter-lab")
START_TIMEOUT_S = 90
RUN_TIMEOUT_MS = 90_000
UPDATE_TIMEOUT_MS = 30_000

#: JupyterLab settings for a reproducible page: no autosave (the copy is never written), every
#: cell in the DOM (no virtual scrolling), no news or update checks (no network).
SETTINGS = {
    "@jupyterlab/docmanager-extension/plugin.jupyterlab-settings": {"autosave": False},
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {
        "fetchNews": "false", "checkForUpdates": False},
}

# ---- page-side helpers (the app object is exposed with --LabApp.expose_app_in_browser) --------
_NOTEBOOK_JS = "window.jupyterapp && window.jupyterapp.shell.currentWidget"
_KERNEL_IDLE_JS = f"""() => {{ const nb = {_NOTEBOOK_JS};
    const k = nb && nb.sessionContext && nb.sessionContext.session
        && nb.sessionContext.session.kernel;
    return !!k && k.status === 'idle'; }}"""
# every code cell executed (an execution count) and the kernel idle again
_ALL_RUN_JS = f"""() => {{ const nb = {_NOTEBOOK_JS};
    if (!nb || !nb.content) return false;
    const k = nb.sessionContext.session && nb.sessionContext.session.kernel;
    const cells = nb.content.widgets.filter(c => c.model.type === 'code');
    return !!k && k.status === 'idle' && cells.length > 0
        && cells.every(c => c.model.executionCount !== null); }}"""
_FIGURES_JS = """() => Array.from(document.querySelectorAll('.jp-Notebook .js-plotly-plot'))
    .map(g => ({traces: (g.data || []).length, app: !!g.closest('.rcmodel-app'),
                data: JSON.stringify((g.data || []).map(t => [t.name, t.x, t.y]))}))"""
# for every visible slider readout: is the element at its centre the readout (or inside it)?
_READOUTS_JS = """() => Array.from(document.querySelectorAll('.rcmodel-app .widget-readout'))
    .filter(r => r.offsetParent !== null)
    .map(r => { r.scrollIntoView({block: 'center'}); const b = r.getBoundingClientRect();
        const hit = document.elementFromPoint(b.x + b.width / 2, b.y + b.height / 2);
        return {text: r.innerText, width: b.width, visible: !!hit && r.contains(hit)}; })"""
_READOUT_HAS_JS = "t => document.querySelector('.rcmodel-readout').innerText.includes(t)"


@pytest.fixture(scope="module")
def lab_url(tmp_path_factory):
    if not LAB.is_file():
        pytest.fail(f"{LAB} not found: install the stack (make install)", pytrace=False)
    home = tmp_path_factory.mktemp("lab")
    work = home / "work"
    work.mkdir()
    shutil.copy(NOTEBOOK, work / NOTEBOOK.name)
    settings = home / "settings"
    for name, value in SETTINGS.items():
        path = settings / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(value), encoding="utf-8")
    port = free_port()
    cmd = [LAB, "--no-browser", f"--port={port}", "--ServerApp.ip=127.0.0.1",
           "--IdentityProvider.token=", "--ServerApp.password=", "--ServerApp.allow_root=True",
           "--LabApp.expose_app_in_browser=True", f"--LabApp.user_settings_dir={settings}",
           f"--LabApp.workspaces_dir={home / 'workspaces'}", f"--ServerApp.root_dir={work}",
           "--LabApp.extension_manager=readonly"]
    env = {k: v for k, v in os.environ.items() if k != "RCMODEL_LIVE"}
    env.update(JUPYTER_CONFIG_DIR=str(home / "config"), JUPYTER_RUNTIME_DIR=str(home / "runtime"),
               RCMODEL_CACHE_DIR=str(home / "figure-cache"))
    with server(cmd, name="jupyter-lab", url=f"http://127.0.0.1:{port}/", probe="api/status",
                log=ROOT / "_build" / "lab-test.log", cwd=work, env=env,
                timeout_s=START_TIMEOUT_S) as url:
        yield url


@pytest.fixture(scope="module")
def browser():
    with chromium() as b:
        yield b


def _wait(page, js, arg, what, errors, timeout_ms=UPDATE_TIMEOUT_MS):
    """wait_for_function, failing with what the page shows instead of a bare timeout."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    try:
        page.wait_for_function(js, arg=arg, timeout=timeout_ms)
    except PlaywrightTimeout:
        shot = SCREENSHOTS / "lab_failure.png"
        page.screenshot(path=str(shot), full_page=True)
        figs = [{k: v for k, v in f.items() if k != "data"} for f in page.evaluate(_FIGURES_JS)]
        pytest.fail(f"no {what} after {timeout_ms / 1000:g} s; figures {figs}; screenshot "
                    f"{shot.relative_to(ROOT)}; page errors: {list(errors)}", pytrace=False)


def _check_after_run(page, errors, label):
    """Every figure has traces, both app figures are there, every slider value is readable."""
    n_static = sum(1 for c in json.loads(NOTEBOOK.read_text(encoding="utf-8"))["cells"]
                   if c["cell_type"] == "code" and "_slider(" in "".join(c["source"]))
    # plotly draws asynchronously after the outputs arrive: wait for the expected count
    _wait(page, f"() => ({_FIGURES_JS})().filter(f => f.traces > 0).length >= {2 + n_static}",
          None, f"{2 + n_static} figures with traces after {label}", errors)
    figs = page.evaluate(_FIGURES_JS)
    assert sum(f["app"] for f in figs) == 2, figs
    assert all(f["traces"] > 0 for f in figs), [f["traces"] for f in figs]
    # a live kernel: the static page's "no kernel" note is not shown (it is the book's output)
    assert "This static page has none" not in page.inner_text(".jp-Notebook")
    readouts = page.evaluate(_READOUTS_JS)
    assert len(readouts) >= 10, readouts
    hidden = [r for r in readouts if not (r["visible"] and r["text"].strip() and r["width"] > 20)]
    assert not hidden, f"slider values hidden after {label}: {hidden}"
    page.screenshot(path=str(SCREENSHOTS / f"lab_{label.replace(' ', '_').lower()}.png"),
                    full_page=True)


def test_run_all_draws_every_figure_and_sliders_redraw(lab_url, browser):
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page = browser.new_page(viewport={"width": 1500, "height": 1100})
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    try:
        page.goto(lab_url + "lab/tree/" + NOTEBOOK.name, timeout=START_TIMEOUT_S * 1000)
        _wait(page, _KERNEL_IDLE_JS, None, "idle kernel", errors, START_TIMEOUT_S * 1000)
        page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
        _wait(page, _ALL_RUN_JS, None, "Run All finished", errors, RUN_TIMEOUT_MS)
        _check_after_run(page, errors, "Run All")

        page.evaluate(f"() => {_NOTEBOOK_JS}.sessionContext.session.kernel.restart()")
        _wait(page, _KERNEL_IDLE_JS, None, "restarted kernel", errors, START_TIMEOUT_S * 1000)
        page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
        _wait(page, _ALL_RUN_JS, None, "Restart & Run All finished", errors, RUN_TIMEOUT_MS)
        _check_after_run(page, errors, "Restart and Run All")

        before = [f["data"] for f in page.evaluate(_FIGURES_JS) if f["app"]]
        handle = page.locator(".rcmodel-app .noUi-handle").first      # arm length
        handle.scroll_into_view_if_needed()
        handle.focus()
        for _ in range(3):
            page.keyboard.press("ArrowRight")
        expected = expected_readout(265)
        _wait(page, _READOUT_HAS_JS, expected, f"readout with {expected!r}", errors)
        _wait(page, f"""b => {{ const a = ({_FIGURES_JS})().filter(f => f.app).map(f => f.data);
                return a.length === 2 && a.every((d, i) => d !== b[i]); }}""",
              before, "both app figures redrawn", errors)
        page.screenshot(path=str(SCREENSHOTS / "lab_after_slider.png"), full_page=True)
    finally:
        page.close()
    bad = [e for e in errors if "anywidget" in e or "plotly" in e.lower()]
    assert not bad, "browser errors:\n" + "\n".join(bad)
