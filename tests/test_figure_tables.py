"""rcmodel.figures.tables.show: the one table style of the book's pages."""

from __future__ import annotations

import numpy as np
import pandas as pd

from rcmodel.figures import tables
from rcmodel.report import markdown


def test_units_in_headers_words_for_booleans_precision_by_unit():
    df = pd.DataFrame({"x_mm": [80.0, -100.0], "v_mean_m_s": [8.8812, 7.5], "at_edge": [True, False],
                       "push_frequency_hz": [1.234, np.nan], "ratio": [0.123456, 12345.6],
                       "v_max [m/s]": [8.9, 9.0], "label": ["a", "True"]})
    t = tables.show(df)
    html = t._repr_html_()
    for head in ("x [mm]", "v mean [m/s]", "at edge", "push frequency [Hz]", "ratio", "v_max [m/s]"):
        assert f"<th>{head}</th>" in html
    cells = [line.split() for line in repr(t).splitlines()[1:]]
    assert "80" in cells[0] and "-100" in cells[1]          # mm as integers, never 80.000
    assert "8.88" in cells[0] and "yes" in cells[0] and "no" in cells[1]
    assert "–" in cells[1]                                  # a missing value
    assert "nan" not in repr(tables.show(pd.DataFrame({"v [m/s]": ["nan", "8.61"]})))
    assert "0.123" in cells[0] and "1.23e+04" in cells[1]   # three significant digits
    assert "True" not in repr(t) and "False" not in repr(t)
    assert 'class="rcmodel-table"' in html
    assert 'class="rcmodel-table rcmodel-scroll"' in tables.show(df, scroll=True).html


def test_text_is_escaped_and_kept():
    t = tables.show(pd.DataFrame({"name": ["<b>x</b>"], "contact window [deg]": ["70–346"]}))
    assert "&lt;b&gt;x&lt;/b&gt;" in t.html and "70–346" in t.html


def test_wide_markdown_tables_are_split_with_the_first_column_repeated():
    head = ["Athlete"] + [f"c{i}" for i in range(12)]
    text = markdown.md_tables(head, [["Ann"] + [str(i) for i in range(12)]])
    parts = text.split("\n\n")
    assert len(parts) == 3
    for part in parts:
        first = part.splitlines()[0]
        assert first.startswith("| Athlete |") and first.count("|") - 1 <= markdown.MAX_TABLE_COLUMNS
    assert markdown.md_tables(head[:4], [["Ann", "1", "2", "3"]]) == markdown.md_table(
        head[:4], [["Ann", "1", "2", "3"]])


def test_titles_start_below_the_modebar_and_long_ones_wrap():
    from rcmodel.figures import renderer

    title = "Sprint from the optimal pelvis (500, 183) mm against the published races of 2021 and 2024"
    out = renderer.clear_of_the_modebar({"title": {"text": title}, "height": 600, "margin": {"t": 40}})
    t = out["title"]
    assert t["yref"] == "container" and t["yanchor"] == "top" and t["xanchor"] == "left"
    assert abs((1 - t["y"]) * 600 - renderer.MODEBAR_PX) < 1e-9  # its top edge under the strip
    assert "<br>" in t["text"] and max(len(s) for s in t["text"].split("<br>")) <= renderer.TITLE_CHARS
    assert out["margin"]["t"] >= renderer.MODEBAR_PX + 2 * 22  # two lines fit above the plot
    assert renderer.clear_of_the_modebar({"height": 300}) == {"height": 300}  # no title: unchanged


def test_a_grid_page_repeats_its_grid_fields_in_each_part():
    keep = ["chair.pushrim_diameter_mm", "athlete.body_mass_kg"] + [f"c{i}" for i in range(8)]
    page = markdown.grid_md("A", [{}], keep, [[str(i) for i in range(10)]], "literature", "a-grid",
                            "rcmodel sweep a.yaml --grid chair.pushrim_diameter_mm=330:410:20")
    assert "`rcmodel sweep a.yaml --grid chair.pushrim_diameter_mm=330:410:20`" in page  # a code span
    heads = [line for line in page.splitlines() if line.startswith("| chair")]
    assert len(heads) == 2
    assert all(h.startswith("| chair.pushrim diameter mm | athlete.body mass kg |") for h in heads)
    assert all(h.count("|") - 1 <= markdown.GRID_TABLE_COLUMNS + 2 for h in heads)
