"""The notebook protocol of the athlete report: the template, its parameters, its result, its tidy-up.

The template :data:`TEMPLATE` (package data, so that an installed copy finds it) is a papermill
notebook with typed parameters (``papermill --help-notebook`` lists them):

* ``athlete_file`` -- the athlete file, relative to the kernel's working directory (papermill's:
  the caller's folder); ``""`` is the paper's dataset shipped with the package;
* ``params`` -- a parameter set's name or file; ``quick`` -- coarse search grids;
* ``result`` -- the report's numbers, :func:`rcmodel.studies.athlete.athlete_result`, when the
  caller computed them already (``rcmodel sweep`` does, outside the kernel); ``{}``: the notebook
  computes them.

The notebook shows the result with :func:`show` and hands it back with :func:`emit_result`, as an
output of MIME type :data:`RESULT_MIME`; :func:`result_from_notebook` takes it out again. The
notebook carries no copy of plotly.js (4.7 MB, once per report, was most of its weight): its
figures are Plotly JSON (JupyterLab, VS Code and Voila draw them) and a ``<div>`` with its
``Plotly.newPlot`` call, which the book page draws with the plotly.js that the site loads once,
and the HTML export (:mod:`rcmodel.report.export`) with the copy it inlines once.
:func:`postprocess` gives the executed notebook its title and makes it byte-identical from one
run to the next (:func:`normalise`).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from rcmodel.io import canonical
from rcmodel.report.markdown import markdown_html, report_markdown, report_title

#: The report template, shipped inside the package (package data).
TEMPLATE = Path(__file__).resolve().parent / "athlete_report.ipynb"
#: MIME type under which the report notebook hands its result back.
RESULT_MIME = "application/vnd.rcmodel.result+json"
#: Cell id of the parameters papermill injects (it draws a random one).
INJECTED_ID = "injected-parameters"
#: Keys of the notebook's papermill metadata that a rerun reproduces (no times, no durations).
_PAPERMILL_KEYS = ("default_parameters", "parameters", "environment_variables", "exception",
                   "input_path", "output_path", "version")


#: Significant digits of every number in the report's figures: the last bits of a float from
#: vectorised NumPy loops can differ from run to run (memory alignment), the figures must not.
FIGURE_DIGITS = 10
#: Name of the report's Plotly renderer (:func:`setup_report`).
RENDERER_NAME = "rcmodel_report"


def _round_floats(obj, digits: int):
    if isinstance(obj, float):
        return float(f"{obj:.{digits}g}")
    if isinstance(obj, dict):
        return {k: _round_floats(v, digits) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_round_floats(v, digits) for v in obj]
    return obj


def setup_report() -> None:
    """The book's renderer (:func:`rcmodel.figures.setup_notebook`), fed figures whose numbers are
    rounded to :data:`FIGURE_DIGITS` significant digits, so that reruns give the same bytes."""
    import copy

    import plotly.io as pio
    from plotly.io.base_renderers import MimetypeRenderer, PlotlyRenderer

    from rcmodel.figures.renderer import LeanHtmlRenderer, reset_figure_ids, setup_notebook

    reset_figure_ids()  # figure ids from 1 in every report, also in a reused kernel

    class RoundedRenderer(MimetypeRenderer):
        def __init__(self):
            self.parts = (PlotlyRenderer(), LeanHtmlRenderer())

        def to_mimebundle(self, fig_dict):
            plain = _round_floats(json.loads(pio.to_json(fig_dict, validate=False)), FIGURE_DIGITS)
            out = {}
            for part in self.parts:
                out.update(part.to_mimebundle(copy.deepcopy(plain)))
            return out

    setup_notebook()
    pio.renderers[RENDERER_NAME] = RoundedRenderer()
    pio.renderers.default = RENDERER_NAME


def show(result: dict, section: str) -> None:
    """Display one :func:`rcmodel.report.markdown.report_markdown` section, as Markdown and HTML.

    The book's notebook renderer reads Markdown outputs as CommonMark (no tables), so the HTML
    version is what the page shows; JupyterLab shows either.
    """
    from IPython.display import display

    md = report_markdown(result, section)
    display({"text/markdown": md, "text/html": markdown_html(md), "text/plain": md}, raw=True)


def emit_result(result: dict) -> None:
    """Display ``result`` as a :data:`RESULT_MIME` output (the report notebook's last cell)."""
    from IPython.display import display

    display({RESULT_MIME: canonical(result)}, raw=True)


def result_from_notebook(nb) -> dict | None:
    """The result a report notebook emitted with :func:`emit_result` (the last one), or ``None``."""
    found = None
    for cell in nb.cells:
        for out in cell.get("outputs", []) if cell.cell_type == "code" else []:
            data = out.get("data", {})
            if RESULT_MIME in data:
                found = data[RESULT_MIME]
    if isinstance(found, str):
        found = json.loads(found)
    return found


def _set_title(nb, name: str) -> None:
    import nbformat

    title = report_title(name)
    for cell in nb.cells:
        if cell.cell_type != "markdown":
            continue
        lines = cell.source.splitlines()
        for i, line in enumerate(lines):
            if re.match(r"^#\s", line):
                lines[i] = title
                cell.source = "\n".join(lines)
                break
        else:
            cell.source = title + "\n\n" + cell.source
        return
    nb.cells.insert(0, nbformat.v4.new_markdown_cell(title, id="title"))


def normalise(nb, *, template_name: str) -> None:
    """Make an executed notebook the same bytes at every run, with no machine path in it.

    papermill's metadata keeps only :data:`_PAPERMILL_KEYS` (the template by its file name, no
    output path); the cells lose their timings (``execution``, ``papermill``); the injected
    parameters get the cell id :data:`INJECTED_ID` and every cell without an id from the template
    ``cell-<n>``; the size of the results' ``result`` parameter is not echoed in the parameters.
    """
    pm = nb.metadata.get("papermill")
    if pm is not None:
        kept = {k: pm[k] for k in _PAPERMILL_KEYS if k in pm}
        kept["input_path"] = template_name
        kept["output_path"] = None
        if "result" in kept.get("parameters", {}):
            kept["parameters"] = {**kept["parameters"], "result": "(computed by the caller)"}
        nb.metadata["papermill"] = kept
    seen = set()
    for n, cell in enumerate(nb.cells):
        cell.metadata.pop("execution", None)
        cell.metadata.pop("papermill", None)
        if INJECTED_ID in cell.metadata.get("tags", []):
            cell["id"] = INJECTED_ID
        if not cell.get("id") or cell["id"] in seen:
            cell["id"] = f"cell-{n}"
        seen.add(cell["id"])


def postprocess(nb, name: str, *, template_name: str = TEMPLATE.name) -> None:
    """Title the executed report with the athlete's (escaped) name, hide the injected parameters,
    and :func:`normalise` it."""
    _set_title(nb, name)
    for cell in nb.cells:
        tags = cell.metadata.setdefault("tags", [])
        if "injected-parameters" in tags and "remove-input" not in tags:
            tags.append("remove-input")
    normalise(nb, template_name=template_name)


#: Tag prefix of the template's cells that belong to one race model (``model-paper``,
#: ``model-push``): :func:`select_models` drops the cells of a model the result does not hold.
MODEL_TAG = "model-"


def select_models(nb, models) -> None:
    """Keep the cells of ``models`` (and every cell with no model tag); drop the model tags.

    So a report of the paper's models alone is the template as it was before the push-recovery
    model's cells were added, byte for byte.
    """
    keep = []
    for cell in nb.cells:
        tags = cell.metadata.get("tags", [])
        mine = [t for t in tags if t.startswith(MODEL_TAG)]
        if mine and not any(t[len(MODEL_TAG):] in models for t in mine):
            continue
        if mine:
            cell.metadata["tags"] = [t for t in tags if not t.startswith(MODEL_TAG)]
        keep.append(cell)
    nb.cells = keep


def execute(template: Path, parameters: dict, *, cwd: Path, timeout_s: float,
            models=("paper", "push")):
    """Run the template in this process's warm kernel (:mod:`rcmodel.report.kernel`), in memory.

    The cells of the race ``models`` are kept (:func:`select_models`). The parameters (only those
    the template declares) are injected as papermill does, and the notebook gets papermill's
    metadata block (then :func:`normalise` keeps the reproducible part). Raises nbclient's errors
    on failure; nothing is written.
    """
    import nbformat
    import papermill as pm
    from papermill.parameterize import parameterize_notebook

    from rcmodel.report import kernel

    declared = set(pm.inspect_notebook(str(template)).keys())
    if "athlete_file" not in declared:
        raise ValueError(f"template {template.name}: no 'athlete_file' in its parameters cell")
    nb = nbformat.read(str(template), as_version=4)
    select_models(nb, models)
    for cell in nb.cells:
        cell.metadata.setdefault("tags", [])
    nb.metadata["papermill"] = {"default_parameters": {}, "environment_variables": {},
                                "exception": None, "input_path": template.name,
                                "output_path": None, "version": pm.__version__}
    nb = parameterize_notebook(nb, {k: v for k, v in parameters.items() if k in declared},
                               kernel_name=kernel.KERNEL_NAME, language="python")
    return kernel.run(nb, cwd=cwd, timeout_s=timeout_s)
