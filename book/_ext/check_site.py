"""Post-build check of the rcmodel book's HTML (run after ``jupyter-book build``).

Usage::

    python book/_ext/check_site.py _build/html

Prints one line per problem and exits 1 if there is any, else prints a one-line summary and exits 0.
Checks:

* every page whose notebook (the executed copy in ``_build/jupyter_execute``, or the source copy in
  ``_build/html/_sources``) holds an ``application/vnd.plotly.v1+json`` output contains a
  ``plotly-graph-div``: ``mystnb.unknown_mime_type`` is suppressed in ``_config.yml``, so a figure
  that myst-nb skipped would otherwise vanish silently;
* every HTML page is at most 1.5 MB, every notebook offered for download (``_sources``) too, and
  the whole site at most 20 MB;
* no ``<script src="...">`` points off-site, except the hosts in ``SCRIPT_HOST_ALLOWLIST``;
* ``_static/plotly.min.js`` and the offline MathJax entry point exist;
* the rendered prose (code blocks left out) holds no raw MyST role (``{glue:text}`name```, a
  ``{doc}`` that was not parsed: a role inside a code span is printed as typed), no template
  leftover (:data:`TEMPLATE_WORDS`), no Plotly placeholder (``new text``) and no command option
  whose ``--`` became a dash (``–grid``);
* every Plotly figure a page draws (its inline ``Plotly.newPlot`` call) has no annotation without
  text (plotly.js draws those as "new text"), and a legend
  of at most :data:`MAX_LEGEND_ENTRIES` entries (a legend group that shows one entry counts once).

What needs a browser's layout (a plotting area squeezed by its labels, a table wider than the
content column) is checked by ``tests/test_site.py``.
"""

from __future__ import annotations

import json
import re
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import urlparse

PLOTLY_MIME = "application/vnd.plotly.v1+json"
MAX_PAGE_BYTES = 1_500_000
#: The whole site (what a reader downloads to read it offline) and each notebook it offers for
#: download (``_sources``: an athlete report carries no plotly.js, the site loads it once).
MAX_SITE_BYTES = 20_000_000
MAX_DOWNLOAD_BYTES = 1_500_000
#: Off-site hosts a ``<script src>`` may point to. Empty: the site is fully offline.
SCRIPT_HOST_ALLOWLIST: frozenset[str] = frozenset()
REQUIRED_STATIC = ("plotly.min.js", "mathjax/tex-mml-chtml.js")

#: Legend entries a reader can take in; more must be grouped (``legendgroup``, one entry each).
MAX_LEGEND_ENTRIES = 8
#: A MyST role printed as typed (it sat inside a code span, or its name is misspelt).
_RAW_ROLE = re.compile(r"\{(?:glue(?::\w+)?|doc|ref|numref|download|eq|cite(?::\w+)?|term|math|"
                       r"sub|abbr)\}")
#: Words a page shows only when a template or a glued phrase was left unfilled.
TEMPLATE_WORDS = ("TODO", "FIXME", "TBD", "{{", "}}", "is shown in the table", "new text",
                  "lorem ipsum")
_TEMPLATE_WORD = re.compile("|".join(rf"(?<![\w{{}}]){re.escape(w)}(?![\w{{}}])"
                                     for w in TEMPLATE_WORDS) + r"|\bnan\b")
#: An en- or em-dash glued to the word after it (" –grid"): a command option whose ``--`` the
#: typography turned into a dash, so the copied command fails.
_DASHED_OPTION = re.compile(r"(?<![\w–—-])[–—][a-z][\w-]*")
_SCRIPT_SRC = re.compile(r"<script\b[^>]*?\bsrc\s*=\s*[\"']([^\"']+)[\"']", re.IGNORECASE)


class _ProseText(HTMLParser):
    """The text a reader sees in a page's article, without scripts, styles and code blocks."""

    SKIP = {"script", "style", "pre", "svg", "math"}

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.parts: list[str] = []
        self._skip = 0
        self._in_article = 0

    VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
            "track", "wbr"}

    def handle_starttag(self, tag, attrs):
        if tag in self.VOID:
            return
        cls = dict(attrs).get("class") or ""
        if self._in_article:
            self._in_article += 1
        elif tag == "article" or "bd-article" in cls.split():
            self._in_article = 1
        if self._skip or tag in self.SKIP or {"highlight", "math"} & set(cls.split()):
            self._skip += 1

    def handle_endtag(self, tag):
        if self._skip:
            self._skip -= 1
        if self._in_article:
            self._in_article -= 1

    def handle_startendtag(self, tag, attrs):
        pass

    def handle_data(self, data):
        if self._in_article and not self._skip:
            self.parts.append(data)


def prose_text(html: str) -> str:
    """The article's visible prose (see :class:`_ProseText`), whitespace runs as one space."""
    parser = _ProseText()
    parser.feed(html)
    return " ".join(" ".join(parser.parts).split())


def text_problems(rel: str, html: str) -> list[str]:
    """Raw MyST roles and template leftovers in a page's prose, each with its context."""
    text = prose_text(html)
    out = []
    for pattern, what in ((_RAW_ROLE, "raw MyST role"), (_TEMPLATE_WORD, "template leftover"),
                          (_DASHED_OPTION, "a command's -- printed as a dash")):
        for m in pattern.finditer(text):
            context = text[max(0, m.start() - 50): m.end() + 50]
            out.append(f"{rel}: {what} {m.group(0)!r} in the text: ...{context}...")
    return out


def _legend_entries(fig: dict) -> int:
    """Entries the figure's legend lists: each trace shown in it (``showlegend`` not false, a
    name), so a legend group counts once only when its other traces are hidden from the legend
    (one entry that toggles them all, as plotly.js does for a ``legendgroup``)."""
    layout = fig.get("layout") or {}
    if layout.get("showlegend") is False:
        return 0
    shown = [t for t in fig.get("data") or [] if t.get("showlegend", True) is not False
             and t.get("visible", True) is not False  # a slider's hidden steps: not listed
             and t.get("name") not in (None, "")
             and not (t.get("type") in ("heatmap", "contour", "surface", "histogram2d")
                      and t.get("showlegend") is None)]
    if len(shown) < 2 and layout.get("showlegend") is not True:
        return 0  # plotly.js shows no legend for a single trace
    return len(shown)


def figure_problems(where: str, fig: dict) -> list[str]:
    """Annotations without text (drawn as "new text") and over-long legends of one figure."""
    layout = fig.get("layout") or {}
    title = ((layout.get("title") or {}).get("text") or "")[:50]
    name = f"{where}, figure {title!r}" if title else f"{where}, a figure"
    out = []
    blank = [a for a in layout.get("annotations") or [] if not str(a.get("text") or "").strip()]
    if blank:
        out.append(f"{name}: {len(blank)} annotation(s) without text (plotly.js draws 'new text';"
                   " give `text=`, or use add_vline/add_hline without annotation arguments)")
    n = _legend_entries(fig)
    if n > MAX_LEGEND_ENTRIES:
        out.append(f"{name}: {n} legend entries (at most {MAX_LEGEND_ENTRIES}: group related "
                   "traces under one entry: one legendgroup, showlegend only on its first trace)")
    return out


_NEW_PLOT = re.compile(r"Plotly\.newPlot\(\s*")
_COMMA = re.compile(r"\s*,\s*")


def page_figures(html: str):
    """The figures a page draws: the data and layout of each inline ``Plotly.newPlot(id, data,
    layout, config)`` call (what plotly's ``to_html`` writes, as JSON)."""
    decoder = json.JSONDecoder()
    for m in _NEW_PLOT.finditer(html):
        pos, args = m.end(), []
        try:
            for i in range(3):
                value, pos = decoder.raw_decode(html, pos)
                args.append(value)
                if i < 2:
                    pos = _COMMA.match(html, pos).end()
        except (ValueError, AttributeError):
            continue
        if isinstance(args[1], list) and isinstance(args[2], dict):
            yield {"data": args[1], "layout": args[2]}


def _has_plotly_output(notebook: Path) -> bool:
    try:
        nb = json.loads(notebook.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    for cell in nb.get("cells", []):
        for output in cell.get("outputs", []) or []:
            if PLOTLY_MIME in (output.get("data") or {}):
                return True
    return False


def _executed_notebooks(html_dir: Path) -> dict[str, list[Path]]:
    """Map page name (relative path without suffix) -> notebook files to look into.

    myst-nb writes the executed notebooks to ``_build/jupyter_execute``; ``_sources`` holds the
    notebooks as committed (with stored outputs for pages excluded from execution).
    """
    found: dict[str, list[Path]] = {}
    for root in (html_dir.parent / "jupyter_execute", html_dir / "_sources"):
        if root.is_dir():
            for nb in root.rglob("*.ipynb"):
                name = nb.relative_to(root).with_suffix("").as_posix()
                found.setdefault(name, []).append(nb)
    return found


def check(html_dir: Path) -> list[str]:
    problems: list[str] = []
    if not html_dir.is_dir():
        return [f"{html_dir}: no such directory (build the book first: make book)"]

    static = html_dir / "_static"
    for name in REQUIRED_STATIC:
        if not (static / name).is_file():
            problems.append(f"{static / name}: missing (the rcmodel_book extension did not run?)")

    files = [p for p in html_dir.rglob("*") if p.is_file()]
    total = sum(p.stat().st_size for p in files)
    if total > MAX_SITE_BYTES:
        biggest = sorted(files, key=lambda p: p.stat().st_size, reverse=True)[:3]
        problems.append(f"{html_dir}: {total / 1e6:.1f} MB, above the {MAX_SITE_BYTES / 1e6:g} MB "
                        "budget; largest: " + ", ".join(
                            f"{p.relative_to(html_dir)} ({p.stat().st_size / 1e6:.1f} MB)" for p in biggest))
    for nb in sorted((html_dir / "_sources").rglob("*.ipynb")) if (html_dir / "_sources").is_dir() else []:
        if nb.stat().st_size > MAX_DOWNLOAD_BYTES:
            problems.append(f"{nb.relative_to(html_dir)}: {nb.stat().st_size / 1e6:.2f} MB, above the "
                            f"{MAX_DOWNLOAD_BYTES / 1e6} MB budget of a download (plotly.js inside?)")

    pages = sorted(p for p in html_dir.rglob("*.html") if "_static" not in p.parts
                   and "_sources" not in p.parts)
    for page in pages:
        rel = page.relative_to(html_dir).as_posix()
        size = page.stat().st_size
        if size > MAX_PAGE_BYTES:
            problems.append(f"{rel}: {size / 1e6:.2f} MB, above the {MAX_PAGE_BYTES / 1e6} MB budget")
        text = page.read_text(encoding="utf-8", errors="replace")
        for src in _SCRIPT_SRC.findall(text):
            url = urlparse(src if not src.startswith("//") else "https:" + src)
            if url.scheme in ("http", "https") and url.hostname not in SCRIPT_HOST_ALLOWLIST:
                problems.append(f"{rel}: off-site <script src=\"{src}\">")
        problems += text_problems(rel, text)
        for fig in page_figures(text):
            problems += figure_problems(rel, fig)

    for name, notebooks in sorted(_executed_notebooks(html_dir).items()):
        notebook = next((nb for nb in notebooks if _has_plotly_output(nb)), None)
        if notebook is None:
            continue
        page = html_dir / f"{name}.html"
        if not page.is_file():
            continue  # a stale executed copy of a notebook no longer in _toc.yml
        if "plotly-graph-div" not in page.read_text(encoding="utf-8", errors="replace"):
            problems.append(
                f"{name}.html: no plotly-graph-div although its notebook has a plotly output "
                "(call rcmodel.figures.setup_notebook() in the first cell)"
            )
    if not pages:
        problems.append(f"{html_dir}: no HTML page found")
    return problems


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python book/_ext/check_site.py _build/html", file=sys.stderr)
        return 2
    html_dir = Path(argv[0])
    problems = check(html_dir)
    for line in problems:
        print(line)
    if problems:
        return 1
    n = sum(1 for p in html_dir.rglob("*.html") if "_static" not in p.parts)
    print(f"check_site: {n} pages OK ({html_dir})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
