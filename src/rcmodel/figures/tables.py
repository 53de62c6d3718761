"""Tables as the book's pages show them: one helper, one style, every page.

:func:`show` turns a DataFrame into the HTML table a reader sees:

* **units in the headers**: a column named with its unit suffix (``v_mean_m_s``, ``x_mm``,
  ``push_frequency_hz``, the package's naming rule) is headed ``v_mean [m/s]``; a header that
  already says its unit (``"v_max [m/s]"``) is kept; underscores become spaces;
* **booleans as words**: ``True``/``False`` (also as text) print as ``yes``/``no``; a missing value
  as ``–``;
* **sensible precision**: a number is rounded to what its unit means (millimetres and degrees
  whole, speeds and times to 0.01, energies to 0.1; without a unit three significant digits),
  unless ``digits`` says otherwise for a column; text (already formatted by a study) is kept;
* **wide tables**: split a table wider than the page's column (``tests/test_site.py`` fails on
  one); where a reader is better served by one wide table, ``scroll=True`` puts it in a box that
  scrolls sideways (``.rcmodel-scroll``), the one exception the site test allows.

Figure-layer code only: it formats what a study computed, it computes nothing.
"""

from __future__ import annotations

import html
import math
import numbers
import re

#: Unit suffix -> (header unit, decimals). Longest suffixes first (``_m_s2`` before ``_m_s``).
UNITS: tuple[tuple[str, str, int], ...] = (
    ("_m_s2", "m/s²", 2), ("_m_s", "m/s", 2), ("_mm", "mm", 0), ("_deg", "°", 0),
    ("_hz", "Hz", 2), ("_ms", "ms", 0), ("_s", "s", 2), ("_J", "J", 1), ("_N", "N", 0),
    ("_W", "W", 0), ("_kg", "kg", 1), ("_m2", "m²", 3), ("_m", "m", 2), ("_pct", "%", 1),
)
#: Decimals of units written out in a header that :data:`UNITS` spells otherwise.
_WRITTEN = {"deg": 0, "m/s^2": 2, "-": None, "%": 1}
#: Significant digits of a number whose column has no unit.
PLAIN_DIGITS = 3
MISSING = "–"
#: Text a study already formatted as a number ("8.60", "+2.7%", "-200 mm"): right-aligned too.
_NUMBER_TEXT = re.compile(r"^[+\-−]?\d[\d.,]*(e[+\-]?\d+)?\s?(%|mm|deg|°|m/s|s|Hz|J)?$")
_STYLE = ("<style>.rcmodel-table{max-width:100%;margin:0.5em 0 1em}.rcmodel-scroll{overflow-x:auto}"
          ".rcmodel-table table{border-collapse:collapse;font-size:0.9em;width:auto}"
          ".rcmodel-table th,.rcmodel-table td{padding:0.3em 0.7em;border-bottom:1px solid "
          "#ddd;vertical-align:top}.rcmodel-table th{font-weight:600;text-align:left;"
          "border-bottom:2px solid #999}.rcmodel-table td.num{text-align:right;"
          "font-variant-numeric:tabular-nums;white-space:nowrap}"
          ".rcmodel-table caption{caption-side:top;text-align:left;font-style:italic}"
          ".rcmodel-table td.name{min-width:10em}</style>")


def header(name) -> tuple[str, int | None]:
    """``(header text, decimals)`` of a column: its unit from the suffix, if it has one."""
    text = str(name)
    if text.endswith("]") and "[" in text:  # "v_max [m/s]": the unit is written out already
        unit = text[text.rindex("[") + 1:-1]
        return text, next((d for _, u, d in UNITS if u == unit), _WRITTEN.get(unit))
    for suffix, unit, decimals in UNITS:
        if text.endswith(suffix) and len(text) > len(suffix):
            return f"{text[: -len(suffix)].replace('_', ' ')} [{unit}]", decimals
    return text.replace("_", " "), None


def cell(value, decimals: int | None = None, sig: int = PLAIN_DIGITS) -> tuple[str, bool]:
    """``(text, is a number)`` of one value (see the module docstring for the rules)."""
    if value is None or (isinstance(value, float) and math.isnan(value)) or (
            isinstance(value, str) and value.strip().lower() in ("nan", "none", "<na>")):
        return MISSING, False  # also a study's own "nan" text: a missing value, shown as one
    if isinstance(value, bool) or str(value) in ("True", "False"):
        return ("yes" if value in (True, "True") else "no"), False
    if hasattr(value, "item") and not isinstance(value, str):
        value = value.item()  # a NumPy scalar
    if isinstance(value, numbers.Integral):
        return str(value), True
    if isinstance(value, numbers.Real):
        if not math.isfinite(value):
            return str(value), True
        if decimals is not None:
            return f"{value:.{decimals}f}", True
        return f"{value:.{sig}g}", True
    if isinstance(value, (list, tuple)):
        parts = [cell(v, decimals, sig)[0] for v in value]
        return "(" + ", ".join(parts) + ")", False
    text = str(value)
    return text, bool(_NUMBER_TEXT.match(text))


class Table:
    """An HTML table for a notebook output (``text/html``; ``text/plain`` for other front ends)."""

    def __init__(self, html_text: str, plain: str):
        self.html, self.plain = html_text, plain

    def _repr_html_(self) -> str:
        return self.html

    def __repr__(self) -> str:
        return self.plain


def show(df, *, digits: dict | None = None, caption: str | None = None, index: bool = False,
         rename: dict | None = None, scroll: bool = False, sig: int = PLAIN_DIGITS) -> Table:
    """``df`` as the book prints a table (see the module docstring).

    ``digits`` maps a column to its decimals (overriding its unit's); ``rename`` maps a column to
    the header to print (then no unit is guessed from it, unless the new name has a suffix);
    ``index`` keeps the index as the first column; ``scroll`` lets a table wider than the page
    scroll sideways in its box (otherwise split it); ``sig`` is the significant digits of a
    number without a unit (model coefficients: 4).
    """
    digits, rename = digits or {}, rename or {}
    if index:
        df = df.rename_axis(df.index.name or "").reset_index()
    heads, rules = [], []
    for col in df.columns:
        text, decimals = header(rename.get(col, col))
        heads.append(text)
        rules.append(digits.get(col, decimals))
    rows = []
    for values in df.itertuples(index=False, name=None):
        rows.append([cell(v, d, sig) for v, d in zip(values, rules, strict=True)])
    box = "rcmodel-table rcmodel-scroll" if scroll else "rcmodel-table"
    parts = [_STYLE, f'<div class="{box}"><table>']
    if caption:
        parts.append(f"<caption>{html.escape(caption)}</caption>")
    parts.append("<thead><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in heads)
                 + "</tr></thead><tbody>")
    # a first column of long text (what each row is) keeps a readable width beside many numbers
    named = bool(rows) and not any(r[0][1] for r in rows) and max(len(r[0][0]) for r in rows) > 24

    def td(k, text, num):
        cls = "num" if num else ("name" if k == 0 and named else "")
        return f'<td class="{cls}">{html.escape(text)}</td>' if cls else f"<td>{html.escape(text)}</td>"

    for row in rows:
        parts.append("<tr>" + "".join(td(k, t, num) for k, (t, num) in enumerate(row)) + "</tr>")
    parts.append("</tbody></table></div>")
    widths = [max([len(h)] + [len(r[i][0]) for r in rows]) for i, h in enumerate(heads)]
    plain = "\n".join("  ".join(t.ljust(w) for t, w in zip(line, widths, strict=True))
                      for line in [heads] + [[t for t, _ in r] for r in rows])
    return Table("".join(parts), plain)
