"""book/_ext/check_site.py on small pages: each defect class it exists for is caught, and the
fixed form passes (the same checks run on the whole built site in ``make book``)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import plotly.graph_objects as go
import plotly.io as pio
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def cs():
    spec = importlib.util.spec_from_file_location("check_site", ROOT / "book" / "_ext" / "check_site.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _page(body: str) -> str:
    return (f"<html><body><nav>{{glue:text}} in the navigation is not prose</nav>"
            f"<article class='bd-article'>{body}</article></body></html>")


def test_raw_roles_and_template_words_are_caught(cs):
    # a glue role inside a code span is printed as typed (the reproduction page's leak)
    leak = _page("<p>The command <code>{glue:text}</code>comb_command`` made the record</p>")
    assert any("raw MyST role" in p for p in cs.text_problems("r.html", leak))
    assert any("template leftover" in p for p in cs.text_problems(
        "r.html", _page("<p>The calibrated set <strong>is shown in the table</strong>.</p>")))
    assert any("template leftover" in p for p in cs.text_problems(
        "r.html", _page("<p>v = nan m/s</p>")))
    dashed = _page("<p>rcmodel sweep paper.yaml –grid chair.mass_kg=9,10</p>")
    assert any("dash" in p for p in cs.text_problems("g.html", dashed))


def test_code_blocks_math_and_ranges_are_not_prose(cs):
    ok = _page("<div class='highlight'><pre>glue(f'{name}', x)  # {glue:text}`x`</pre></div>"
               "<div class='math notranslate'>\\[ \\sum_{j \\in \\{s, e\\}} \\]</div>"
               "<p>α = 70–260°, the push–recovery model, 8.88 m/s<br>at <img src='x.png'>(80, 280) mm"
               "</p><p>TODOS and Nancy are words</p>")
    assert cs.text_problems("ok.html", ok) == []


def _inline(fig: go.Figure) -> str:
    return pio.to_html(fig, include_plotlyjs=False, full_html=False)


def test_annotation_without_text_is_caught(cs):
    bad = go.Figure(go.Scatter(x=[0, 1], y=[0, 1]))
    bad.add_vline(x=0.5, annotation_text=None, annotation_position="top right")
    figures = list(cs.page_figures(_inline(bad)))
    assert len(figures) == 1
    assert any("without text" in p for p in cs.figure_problems("p.html", figures[0]))
    good = go.Figure(go.Scatter(x=[0, 1], y=[0, 1]))
    good.add_vline(x=0.5)
    assert cs.figure_problems("p.html", next(cs.page_figures(_inline(good)))) == []


def test_long_legends_fail_unless_grouped_under_one_entry(cs):
    many = go.Figure([go.Scatter(x=[i], y=[i], name=f"record {i}") for i in range(9)])
    problems = cs.figure_problems("s.html", json.loads(many.to_json()))
    assert any("9 legend entries" in p for p in problems)
    grouped = go.Figure([go.Scatter(x=[i], y=[i], name=f"record {i}", legendgroup="races",
                                    showlegend=i == 0) for i in range(9)])
    assert cs.figure_problems("s.html", json.loads(grouped.to_json())) == []
    # a legendgroup that still lists every trace is no shorter for the reader
    listed = go.Figure([go.Scatter(x=[i], y=[i], name=f"record {i}", legendgroup="races")
                        for i in range(9)])
    assert cs.figure_problems("s.html", json.loads(listed.to_json()))


def test_site_and_download_budgets(cs, tmp_path):
    site = tmp_path / "html"
    (site / "_static").mkdir(parents=True)
    (site / "_static" / "plotly.min.js").write_text("x")
    (site / "_static" / "mathjax").mkdir()
    (site / "_static" / "mathjax" / "tex-mml-chtml.js").write_text("x")
    (site / "index.html").write_text(_page("<p>ok</p>"))
    assert cs.check(site) == []
    (site / "_sources").mkdir()
    (site / "_sources" / "report.ipynb").write_bytes(b"{}" + b" " * cs.MAX_DOWNLOAD_BYTES)
    problems = cs.check(site)
    assert any("report.ipynb" in p and "download" in p for p in problems)
    (site / "_static" / "big.bin").write_bytes(b"\0" * cs.MAX_SITE_BYTES)
    assert any("budget; largest: _static/big.bin" in p for p in cs.check(site))
