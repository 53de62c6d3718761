"""Plotly renderer that makes figures show in the static Jupyter Book with no network.

Contract for every notebook of the book
---------------------------------------
The first code cell of each figure notebook is::

    from rcmodel.figures import setup_notebook
    setup_notebook()

After that, displaying a ``go.Figure`` (``fig`` as the last expression, or ``fig.show()``) stores
two representations in the cell output:

* ``application/vnd.plotly.v1+json``: the figure as JSON. JupyterLab, Binder, VS Code and Voila
  render this one; nbval compares it deterministically.
* ``text/html``: a lean ``<div class="plotly-graph-div">`` plus the ``Plotly.newPlot`` call, with
  **no** copy of plotly.js and **no** MathJax ``<script>`` from a CDN. Its title is placed by
  :func:`clear_of_the_modebar` (below the toolbar's strip, left-aligned, wrapped when long) and its
  toolbar has four tools (:data:`MODEBAR_CONFIG`). myst-nb has no renderer for
  the plotly MIME type (it skips it with ``mystnb.unknown_mime_type``), so the book page uses this
  HTML. plotly.js itself is written once per site to ``_static/plotly.min.js`` by the local Sphinx
  extension ``book/_ext/rcmodel_book.py``, from the installed plotly package, so the JS and Python
  versions always match.

Why: since plotly 6.1 the default renderer inside a kernel is ``plotly_mimetype`` only, which
myst-nb drops silently; the ``notebook`` renderer instead inlines ~4.8 MB of plotly.js per page and
a MathJax CDN tag per figure. ``book/_ext/check_site.py`` checks after every build that each page
whose notebook holds a plotly output really contains a ``plotly-graph-div``.

Keep LaTeX out of Plotly labels: the figures do not load MathJax.
"""

from __future__ import annotations

import hashlib
import itertools
import json

import plotly.io as pio
from plotly.io.base_renderers import HtmlRenderer

#: Name under which the lean HTML renderer is registered in ``plotly.io.renderers``.
RENDERER_NAME = "rcmodel"
#: The default renderer that :func:`setup_notebook` selects.
DEFAULT_RENDERER = f"plotly_mimetype+{RENDERER_NAME}"

_counter = itertools.count(1)


def reset_figure_ids() -> None:
    """Number figures from 1 again (every report, also in a reused kernel: the same bytes)."""
    global _counter
    _counter = itertools.count(1)


#: The figures' toolbar (plotly.js draws it over the top right corner on hover): the four tools a
#: reader of a static page uses, not eleven, so that it stays clear of a figure's title.
MODEBAR_CONFIG = {"displaylogo": False,
                  "modeBarButtonsToRemove": ["lasso2d", "select2d", "zoomIn2d", "zoomOut2d",
                                             "autoScale2d", "toggleSpikelines",
                                             "hoverClosestCartesian", "hoverCompareCartesian"]}


#: Height of the modebar's strip at the top of a figure [px]: a title starts below it.
MODEBAR_PX = 40
#: Characters of a title line before it is wrapped: at 17 px type, a line that ends before the
#: modebar (about 120 px wide) of a figure in the ~750 px content column.
TITLE_CHARS = 62
_TITLE_LINE_PX = 22


def _wrap(text: str, width: int = TITLE_CHARS) -> str:
    """A long title on two lines at a space (a title with a ``<br>`` is left as it is)."""
    if "<br" in text or len(text) <= width:
        return text
    cut = text.rfind(" ", 0, width)
    return text if cut <= 0 else text[:cut] + "<br>" + text[cut + 1:]


def clear_of_the_modebar(layout: dict) -> dict:
    """Place a figure's title where a reader can read it: below the modebar's strip (plotly.js
    draws the toolbar over the top of the figure on hover), left-aligned, wrapped when long, with
    a top margin that holds it. Figures keep their other layout; one without a title is unchanged.
    """
    title = layout.get("title")
    if isinstance(title, str):
        title = {"text": title}
    if not isinstance(title, dict) or not str(title.get("text") or "").strip():
        return layout
    text = _wrap(str(title["text"]))
    lines = text.count("<br") + 1
    height = float(layout.get("height") or 525)
    # from the figure's left edge (not the plot's: long axis labels would push it off the right)
    title = {**title, "text": text, "x": 0.02, "xref": "container", "xanchor": "left",
             "y": 1 - MODEBAR_PX / height, "yref": "container", "yanchor": "top"}
    # subplot titles sit just above the plots, inside the top margin: room for them too
    above = any(a.get("yref") == "paper" and float(a.get("y") or 0) >= 0.98
                and a.get("yanchor") == "bottom" for a in layout.get("annotations") or [])
    margin = dict(layout.get("margin") or {})
    margin["t"] = max(float(margin.get("t", 100)),
                      MODEBAR_PX + _TITLE_LINE_PX * (lines + above) + 14)
    return {**layout, "title": title, "margin": margin}


class LeanHtmlRenderer(HtmlRenderer):
    """``text/html`` renderer: the figure div and its ``Plotly.newPlot`` call, nothing else.

    The div id is derived from the figure content and a per-kernel counter instead of a random
    UUID, so that re-executing a notebook gives the same output (friendlier to nbval and diffs).
    """

    def __init__(self, config=None, auto_play=False, animation_opts=None):
        super().__init__(
            connected=False,
            full_html=False,
            global_init=False,
            config=MODEBAR_CONFIG if config is None else config,
            auto_play=auto_play,
            animation_opts=animation_opts,
            include_plotlyjs=False,
        )

    def to_mimebundle(self, fig_dict):
        fig_dict = {**fig_dict, "layout": clear_of_the_modebar(dict(fig_dict.get("layout") or {}))}
        digest = hashlib.sha1(
            json.dumps(fig_dict, sort_keys=True, default=str).encode()
        ).hexdigest()[:10]
        html = pio.to_html(
            fig_dict,
            config=self.config,
            auto_play=self.auto_play,
            include_plotlyjs=False,
            include_mathjax=False,
            full_html=False,
            animation_opts=self.animation_opts,
            default_width="100%",
            default_height=525,
            validate=False,
            div_id=f"rcmodel-fig-{next(_counter)}-{digest}",
        )
        return {"text/html": html}


def setup_notebook() -> None:
    """Register the lean HTML renderer and make ``plotly_mimetype+rcmodel`` the default.

    Call it once, in the first code cell of a book notebook; it returns ``None`` so that the cell
    shows no output. Safe to call repeatedly.
    """
    if RENDERER_NAME not in pio.renderers:
        pio.renderers[RENDERER_NAME] = LeanHtmlRenderer()
    pio.renderers.default = DEFAULT_RENDERER


def glue(name: str, variable, display: bool = True) -> None:
    """Store ``variable`` under ``name`` for the book's ``{glue}`` roles (``myst_nb.glue``).

    The book build has myst-nb and uses it as it is. Where it is not installed (the lean Binder
    environment, a plain copy of the package) the page still runs: the value is displayed when
    ``display`` is true and otherwise dropped, since only the book reads glued values.
    """
    try:
        from myst_nb import glue as myst_glue
    except ImportError:
        if display:
            from IPython.display import display as show

            show(variable)
        return
    myst_glue(name, variable, display=display)
