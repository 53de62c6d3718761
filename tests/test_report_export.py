"""The report's HTML export (python -m rcmodel.report.export): no code, no warning, plotly.js once,
nothing fetched from the network, and its figures draw in a browser with no network."""

from __future__ import annotations

import logging
import warnings

import nbformat
import plotly.graph_objects as go
import plotly.io as pio
import pytest

from rcmodel.errors import InputError
from rcmodel.report import export
from rcmodel.report.notebook import RESULT_MIME

CODE_MARKER = "code_that_must_not_show = 1"


def _report(path):
    """A small report as the sweep writes it: text, a figure (Plotly JSON and its lean div), and
    the result hand-back cell tagged remove-cell."""
    fig = go.Figure(go.Scatter(x=[0, 1, 2], y=[1, 3, 2], name="model"))
    div = pio.to_html(fig, include_plotlyjs=False, full_html=False, div_id="fig-1")
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_markdown_cell("# Athlete report: test"),
        nbformat.v4.new_code_cell(CODE_MARKER, outputs=[nbformat.v4.new_output(
            "display_data", data={"application/vnd.plotly.v1+json": fig.to_plotly_json(),
                                  "text/html": div})]),
        nbformat.v4.new_code_cell("emit_result(result)", metadata={"tags": ["remove-cell"]},
                                  outputs=[nbformat.v4.new_output(
                                      "display_data", data={RESULT_MIME: {"v_max_m_s": 8.0}})]),
    ]
    nbformat.write(nb, path)
    return path


def test_export_is_clean_and_self_contained(tmp_path, caplog):
    from plotly.offline import get_plotlyjs

    src = _report(tmp_path / "athlete.ipynb")
    with warnings.catch_warnings(record=True) as caught, caplog.at_level(logging.WARNING):
        warnings.simplefilter("always")
        out = export.export_html(src)
    assert out == tmp_path / "athlete.html"
    html = out.read_text(encoding="utf-8")
    assert not [w for w in caught if "nbconvert" in str(w.filename) or "nbconvert" in str(w.message)]
    assert not [r for r in caplog.records if r.levelno >= logging.WARNING]
    assert CODE_MARKER not in html and "emit_result" not in html
    assert html.count(get_plotlyjs()[:300]) == 1  # plotly.js inlined exactly once
    page = html.replace(get_plotlyjs(), "")  # the page around plotly.js (which names MathJax itself)
    assert "<script src=" not in page and "require" not in page and "mathjax" not in page.lower()
    assert 'Plotly.newPlot' in html and "fig-1" in html


def test_export_refuses_what_is_not_a_notebook(tmp_path):
    with pytest.raises(InputError, match="notebook"):
        export.export_html(tmp_path / "missing.ipynb")
    assert export.main([str(tmp_path / "missing.ipynb")]) == 2


@pytest.mark.browser
def test_export_draws_with_no_network(tmp_path):
    from _browser import chromium

    out = export.export_html(_report(tmp_path / "athlete.ipynb"))
    with chromium() as browser:
        page = browser.new_page()
        offsite = []
        page.route("**/*", lambda route: (route.continue_() if route.request.url.startswith("file:")
                                          else (offsite.append(route.request.url), route.abort())))
        page.goto(out.as_uri())
        page.wait_for_selector(".plotly-graph-div .main-svg", timeout=15_000)
        assert page.locator(".plotly-graph-div .main-svg").count() >= 1
        assert offsite == []
