"""An athlete report as one HTML file that draws offline: no code, no warning, plotly.js inlined once.

Usage (one command; needs the book extras, ``pip install rcmodel[book]``, for nbconvert)::

    python -m rcmodel.report.export book/athletes/t54-sprinter.ipynb [-o t54-sprinter.html]

The report notebook (``rcmodel sweep`` writes it) carries no copy of plotly.js; its figures are
``<div>`` s with a ``Plotly.newPlot`` call (:class:`rcmodel.figures.renderer.LeanHtmlRenderer`).
The export is nbconvert's ``lab`` HTML template with the code cells left out (``--no-input``),
the cells tagged ``remove-cell`` dropped (the result hand-back, which has no HTML form), and the
template's three network scripts replaced: require.js (whose ``define`` would make plotly.js an AMD
module instead of ``window.Plotly``) by the installed plotly's own plotly.js, once, in the head;
MathJax and mermaid (the report has neither math nor diagrams) by nothing. So the file opens from a
disk with no network and draws every figure.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rcmodel.errors import InputError

#: The export template: nbconvert's lab page, its network scripts replaced (see the module doc).
TEMPLATE = """{%- extends 'index.html.j2' -%}
{%- block html_head_js_requirejs -%}
<script type="text/javascript">{{ resources.rcmodel_plotly_js }}</script>
{%- endblock html_head_js_requirejs -%}
{%- block html_head_js_mathjax -%}{%- endblock html_head_js_mathjax -%}
{%- block html_head_js_mermaidjs -%}{%- endblock html_head_js_mermaidjs -%}
"""
TEMPLATE_FILE = "rcmodel_report.html.j2"
REMOVE_TAGS = ("remove-cell",)


def export_html(notebook, out=None) -> Path:
    """Write ``notebook`` (a report ``.ipynb``) as HTML to ``out`` (default: beside it, ``.html``)."""
    import nbformat
    from jinja2 import DictLoader
    from nbconvert import HTMLExporter
    from nbconvert.preprocessors import TagRemovePreprocessor
    from plotly.offline import get_plotlyjs

    src = Path(notebook)
    if src.suffix != ".ipynb" or not src.is_file():
        raise InputError(f"notebook = {str(notebook)[:200]!r}: not an existing .ipynb file")
    target = Path(out) if out is not None else src.with_suffix(".html")
    nb = nbformat.read(str(src), as_version=4)
    exporter = HTMLExporter(template_name="lab", template_file=TEMPLATE_FILE,
                            extra_loaders=[DictLoader({TEMPLATE_FILE: TEMPLATE})],
                            exclude_input=True, exclude_input_prompt=True,
                            exclude_output_prompt=True)
    exporter.register_preprocessor(TagRemovePreprocessor(remove_cell_tags=set(REMOVE_TAGS),
                                                         enabled=True), enabled=True)
    body, _ = exporter.from_notebook_node(
        nb, resources={"rcmodel_plotly_js": get_plotlyjs(),
                       "metadata": {"name": src.stem}})
    target.write_text(body, encoding="utf-8")
    return target


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rcmodel.report.export",
                                     description="An athlete report as one offline HTML file.")
    parser.add_argument("notebook", help="the report notebook (.ipynb), e.g. book/athletes/x.ipynb")
    parser.add_argument("-o", "--out", help="the HTML file (default: the notebook's, .html)")
    args = parser.parse_args(argv)
    try:
        path = export_html(args.notebook, args.out)
    except InputError as exc:
        print(f"export: error: {exc}", file=sys.stderr)
        return 2
    print(f"export: {path} ({path.stat().st_size / 1e6:.1f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
