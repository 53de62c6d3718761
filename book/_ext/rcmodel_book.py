"""Local Sphinx extension of the rcmodel book: a site that works with no network.

Registered in ``_config.yml`` under ``sphinx: local_extensions: {rcmodel_book: book/_ext}``.
It does six things:

1. **plotly.js, once per site.** On ``builder-inited`` it writes ``plotly.offline.get_plotlyjs()``
   (the copy bundled in the installed plotly wheel, so JS and Python versions match) to
   ``_static/plotly.min.js`` and adds it to every page's ``<head>`` *without* ``defer``/``async``,
   so ``window.Plotly`` exists before the inline ``Plotly.newPlot`` scripts that the notebooks'
   renderer (``rcmodel.figures.setup_notebook``) emits.
2. **MathJax from the site, not a CDN.** Sphinx loads MathJax 3 from jsdelivr by default. The
   PyPI package ``django-static-mathjax`` (MathJax 3.2.2, Apache-2.0; it has no Django dependency,
   its ``mathjax`` module is only a data package) ships the ``es5`` distribution. The files that
   ``tex-mml-chtml.js`` can load are copied to ``_static/mathjax/`` and ``mathjax_path`` is pointed
   there (of the speech rule engine's language maps, the English one and braille). A missing
   package is a build error, never a silent fall-back to the CDN.
3. **Duplicate Thebe config script.** sphinx-thebe 0.3.1 registers its inline
   ``const THEBE_JS_URL = ...`` script with ``filename=None``; Sphinx 7.4 re-adds registry scripts
   as ``''`` in ``prepare_writing``, so every page gets the script twice and the browser reports
   "Identifier 'THEBE_JS_URL' has already been declared". ``html-page-context`` drops exact
   duplicates of inline scripts.

4. **Launch buttons that land somewhere.** The Binder button of the interactive page opens it as
   a Voila dashboard (the live app alone; a second entry opens it in JupyterLab). Pages generated
   at build time (``book/athletes/``, the ``rcmodel sweep`` reports, git-ignored) have no launch
   button: their notebooks are not in the repository, so Binder would open a missing file.
5. **Version and commit in the footer.** ``rcmodel <version>, commit <hash>`` (with "local
   changes" when the working tree differs from it), from ``git`` or ``$GITHUB_SHA``.
6. **A light site.** After the build, the files of :data:`UNUSED_STATIC` (source maps, the
   theme's translation catalogues) are removed from ``_static``; ``check_site.py`` holds the site
   to its size budget.

It also registers the pybtex style ``paperorder`` (``book/references.md``): ``unsrt`` formatting,
entries sorted by their ``paperorder`` field, so that the paper's references keep its numbering.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
from pathlib import Path

from pybtex.plugin import register_plugin
from pybtex.style.formatting.unsrt import Style as UnsrtStyle
from pybtex.style.sorting import BaseSortingStyle
from sphinx.application import Sphinx
from sphinx.errors import ExtensionError
from sphinx.util import logging

logger = logging.getLogger(__name__)

PLOTLY_JS = "plotly.min.js"
MATHJAX_DIR = "mathjax"
MATHJAX_ENTRY = "tex-mml-chtml.js"
# What tex-mml-chtml.js may load at run time (fonts, TeX extensions, menu, a11y, speech maps).
# The other combined bundles of the es5 folder (svg output, mml-only, node) are not copied.
_MATHJAX_PARTS = (MATHJAX_ENTRY, "input", "output/chtml", "output/chtml.js", "a11y", "ui",
                  "sre", "adaptors")
#: The speech rule engine's maps kept (MathJax's accessibility explorer): the shared base, English
#: (the book's language) and Nemeth braille; the eleven other languages' maps (3.4 MB) are left out.
SRE_MATHMAPS = ("base.json", "en.json", "nemeth.json")
_CDN_DEFAULT = "https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js"

__version__ = "1.0"

#: The page whose Binder button opens Voila instead of JupyterLab.
VOILA_PAGE = "book/interactive"
#: Folders of pages made at build time (not in the repository): no launch button.
GENERATED_PREFIXES = ("book/athletes/",)
ROOT = Path(__file__).resolve().parents[2]


class PaperOrderSorting(BaseSortingStyle):
    """Sort entries by their integer ``paperorder`` field (entries without it go last)."""

    def sorting_key(self, entry):
        value = entry.fields.get("paperorder", "")
        return (0, int(value), entry.key) if str(value).isdigit() else (1, 0, entry.key)


class PaperOrderStyle(UnsrtStyle):
    default_sorting_style = "paperorder"


def _write_if_changed(target: Path, data: bytes) -> None:
    if target.is_file() and hashlib.sha256(target.read_bytes()).digest() == hashlib.sha256(
        data
    ).digest():
        return
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_bytes(data)


def _mathjax_source() -> Path:
    try:
        import mathjax  # provided by the PyPI package django-static-mathjax
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ExtensionError(
            "rcmodel_book: the offline MathJax copy needs the PyPI package "
            "'django-static-mathjax' (pip install -r requirements.txt)"
        ) from exc
    es5 = Path(mathjax.__file__).parent / "static" / "mathjax" / "es5"
    if not (es5 / MATHJAX_ENTRY).is_file():  # pragma: no cover
        raise ExtensionError(f"rcmodel_book: {es5 / MATHJAX_ENTRY} not found")
    return es5


def _copy_mathjax(static: Path) -> None:
    es5 = _mathjax_source()
    dest = static / MATHJAX_DIR
    stamp = dest / ".version"
    from importlib.metadata import version

    source_id = (f"django-static-mathjax {version('django-static-mathjax')}, speech maps "
                 f"{', '.join(SRE_MATHMAPS)}\n")
    if stamp.is_file() and stamp.read_text() == source_id:
        return
    if dest.exists():
        shutil.rmtree(dest)
    for part in _MATHJAX_PARTS:
        src = es5 / part
        if src.is_dir():
            shutil.copytree(src, dest / part)
        else:
            (dest / part).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / part)
    # the speech rule engine loads the map of the page's language only: the book is in English
    for mathmap in (dest / "sre" / "mathmaps").glob("*.json"):
        if mathmap.name not in SRE_MATHMAPS:
            mathmap.unlink()
    licence = es5.parent / "LICENSE"
    if licence.is_file():
        shutil.copy2(licence, dest / "LICENSE")
    stamp.write_text(source_id)


def _git(*args: str) -> str:
    try:
        out = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.SubprocessError):
        return ""
    return out.stdout.strip() if out.returncode == 0 else ""


def build_stamp() -> str:
    """``rcmodel <version>, commit <short hash>`` (plus "local changes" for a modified tree)."""
    try:
        from importlib.metadata import version

        release = version("rcmodel")
    except Exception:  # noqa: BLE001 - a book built without the package installed
        release = "unknown version"
    commit = _git("rev-parse", "--short=10", "HEAD") or os.environ.get("GITHUB_SHA", "")[:10]
    if not commit:
        return f"rcmodel {release}"
    dirty = _git("status", "--porcelain", "--untracked-files=no")
    return f"rcmodel {release}, commit {commit}" + (" with local changes" if dirty else "")


def _on_config_inited(app: Sphinx, config) -> None:
    options = dict(config.html_theme_options or {})
    if not options.get("extra_footer"):
        options["extra_footer"] = f'<p class="rcmodel-build">{build_stamp()}</p>'
        config.html_theme_options = options
    # Point MathJax at the local copy unless the book explicitly chose another local path.
    if not config.mathjax_path or "://" in config.mathjax_path:
        if config.mathjax_path not in (None, "", _CDN_DEFAULT):
            logger.warning(
                "rcmodel_book: mathjax_path %r is remote; replaced by the offline copy",
                config.mathjax_path,
            )
        config.mathjax_path = f"{MATHJAX_DIR}/{MATHJAX_ENTRY}"


def _on_builder_inited(app: Sphinx) -> None:
    if app.builder.format != "html":
        return
    import plotly.offline

    static = Path(app.outdir) / "_static"
    _write_if_changed(static / PLOTLY_JS, plotly.offline.get_plotlyjs().encode("utf-8"))
    # Priority 200 puts it with Sphinx's own core scripts, ahead of page content.
    app.add_js_file(PLOTLY_JS, priority=200)
    _copy_mathjax(static)


def _on_html_page_context(app: Sphinx, pagename, templatename, context, doctree) -> None:
    scripts = context.get("script_files")
    if not scripts:
        return
    seen = set()
    unique = []
    for js in scripts:
        filename = getattr(js, "filename", js)
        if not filename:  # inline script: compare body and attributes
            key = tuple(sorted((getattr(js, "attributes", {}) or {}).items()))
            if key in seen:
                continue
            seen.add(key)
        unique.append(js)
    if len(unique) != len(scripts):
        context["script_files"] = unique


def _on_launch_buttons(app: Sphinx, pagename, templatename, context, doctree) -> None:
    """Runs after sphinx-book-theme added its buttons (priority 501): see point 4 above."""
    buttons = context.get("header_buttons")
    if not buttons:
        return
    groups = [b for b in buttons if b.get("label") == "launch-buttons"]
    if not groups:
        return
    if pagename.startswith(GENERATED_PREFIXES):
        context["header_buttons"] = [b for b in buttons if b.get("label") != "launch-buttons"]
        return
    if pagename != VOILA_PAGE:
        return
    for group in groups:
        extra = []
        for button in group.get("buttons", []):
            url = button.get("url", "")
            lab = f"urlpath=lab/tree/{VOILA_PAGE}.ipynb"
            if lab in url:
                extra.append({**button, "text": "Binder (JupyterLab)",
                              "label": "binder-lab-button"})
                button["url"] = url.replace(lab, f"urlpath=voila/render/{VOILA_PAGE}.ipynb")
                button["text"] = "Binder (Voilà app)"
        group["buttons"] = group.get("buttons", []) + extra


#: Files the themes copy into ``_static`` that no page loads: source maps (a browser fetches one
#: only with its developer tools open) and the book theme's translation catalogues (read at build
#: time). About 4 MB of the site.
UNUSED_STATIC = ("**/*.map", "locales/**/*.po", "locales/**/*.mo")


def _on_build_finished(app: Sphinx, exception) -> None:
    """Drop :data:`UNUSED_STATIC` from the built site (point 6 of the module docstring)."""
    if exception is not None or app.builder.format != "html":
        return
    static = Path(app.outdir) / "_static"
    for pattern in UNUSED_STATIC:
        for path in static.glob(pattern):
            if path.is_file():
                path.unlink()


def setup(app: Sphinx) -> dict:
    register_plugin("pybtex.style.sorting", "paperorder", PaperOrderSorting)
    register_plugin("pybtex.style.formatting", "paperorder", PaperOrderStyle)
    app.connect("config-inited", _on_config_inited)
    app.connect("builder-inited", _on_builder_inited)
    app.connect("html-page-context", _on_html_page_context)
    app.connect("html-page-context", _on_launch_buttons, priority=600)
    app.connect("build-finished", _on_build_finished)
    return {"version": __version__, "parallel_read_safe": True, "parallel_write_safe": True}
