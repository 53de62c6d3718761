"""Batch reruns: one papermill report per athlete file, and parameter sweeps over athlete fields.

``rcmodel sweep FILE... --out DIR`` (contract in DESIGN.md) runs the report template
``rcmodel/report/athlete_report.ipynb`` once per athlete file and writes, per athlete,

* ``DIR/<slug>.ipynb`` -- the executed report (its first heading "Athlete report: <name>"),
* ``DIR/<slug>.json`` -- the machine-readable result of that run,

plus the squad summary ``DIR/summary.csv`` and ``DIR/index.md`` (the book's squad page).

How a run works
---------------
1. Every athlete file is read and validated in the parent process (:meth:`Setup.from_yaml` and the
   parameter set's overrides). A bad file is one line on stderr and the others go on.
2. papermill executes the template in a fresh ``python3`` kernel, in an explicit working directory
   (the caller's), with a per-cell execution timeout, and keeps the notebook **in memory** (no
   output path, so nothing is written while it runs). The notebook computes the result once, with
   :func:`athlete_result`, plots it, and hands it back as a display output of MIME type
   :data:`RESULT_MIME` (:func:`emit_result`, in a cell the book removes).
3. The sweep takes the result out of the executed notebook -- a notebook that "succeeds" without
   one is a failure, never a silent success -- serialises it canonically (:func:`result_json`:
   sorted keys, floats rounded to :data:`DIGITS` decimals, no timestamps, no absolute paths), sets
   the page title and hides the injected-parameters cell, and only then writes both files through
   temporary names in ``DIR`` renamed into place. A failed, timed-out or interrupted run (SIGINT,
   SIGTERM) therefore leaves no partial file and never replaces a previous good report.

Parameter sweeps
----------------
``--grid FIELD=START:STOP:STEP`` (inclusive; or ``FIELD=A,B,C``) varies athlete-file fields by
dotted name (``chair.pushrim_diameter_mm``; ``seat.shoulder_mm[1]`` picks one member of a pair).
Every generated value is validated through :meth:`Setup.replace` before anything runs, so a bad
grid is a one-line error. Each grid point is computed directly with :func:`athlete_result` (no
notebook per point); the sweep writes ``<slug>-grid.csv``, ``<slug>-grid.json``, a book page
``<slug>-grid.md`` and the figure :func:`grid_figure` as ``<slug>-grid-figure.json`` (Plotly JSON)
and ``<slug>-grid-figure.html`` (a lean ``<div>`` without plotly.js, which the book page embeds;
the book loads plotly.js once per site).

Parallel runs (``--jobs N``) are worker processes (``spawn``); each report also runs its own
kernel process.
"""

from __future__ import annotations

import csv
import io
import json
import math
import multiprocessing
import os
import re
import signal
import sys
import tempfile
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from rcmodel import __version__
from rcmodel.inputs.config import PARAMETERS_DIR, InputError, Params, Setup

#: The report template, shipped inside the package (package data), so that an installed copy finds it.
TEMPLATE = Path(__file__).resolve().parents[1] / "report" / "athlete_report.ipynb"
#: MIME type under which the report notebook hands its result back to the sweep.
RESULT_MIME = "application/vnd.rcmodel.result+json"
#: Decimals kept for every float of a result file (mm to 1 um, m/s to 1 um/s, s to 1 us).
DIGITS = 6
#: Kernel name used for every report (the template's kernelspec is ignored: papermill #638).
KERNEL_NAME = "python3"
#: Kernel options: ipykernel 7 logs a warning about unencrypted local TCP at every start, and
#: "KeyboardInterrupt caught in kernel" when jupyter_client interrupts it before shutting it down;
#: both would be stray stderr lines. Cell errors still reach the sweep through the notebook.
KERNEL_ARGUMENTS = ["--IPKernelApp.log_level=CRITICAL"]
#: Default per-cell execution timeout [s] (papermill has none by default).
DEFAULT_TIMEOUT_S = 600.0
#: Long-distance search: the paper's 20 mm then 2 mm grids and a continuous refinement; ``quick``
#: uses 50 mm then 10 mm and no refinement (tests, previews).
LONG_STEPS_MM = {False: (20.0, 2.0), True: (50.0, 10.0)}
#: Sprint pelvis search: the paper's grids and a refinement; ``quick``: 100 mm then 25 mm.
SPRINT_STEPS_MM = {False: (20.0, 2.0), True: (100.0, 25.0)}
#: Slugs that would collide with the sweep's own files.
_RESERVED = {"index", "summary"}
_MAX_GRID_POINTS = 2000


# ----------------------------------------------------------------------------------------------
# Results
# ----------------------------------------------------------------------------------------------


def canonical(obj: Any, digits: int = DIGITS) -> Any:
    """JSON-ready copy: floats rounded to ``digits`` decimals (-0.0 -> 0.0, NaN/inf -> None).

    Tuples and arrays become lists, NumPy scalars Python scalars, mapping keys text.
    """
    if isinstance(obj, dict):
        return {str(k): canonical(v, digits) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [canonical(v, digits) for v in obj]
    if isinstance(obj, np.ndarray):
        return canonical(obj.tolist(), digits)
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        if not math.isfinite(v):
            return None
        v = round(v, digits)
        return 0.0 if v == 0 else v
    return obj


def result_json(result: dict) -> str:
    """The canonical text of a result file: sorted keys, rounded floats, a final newline."""
    return json.dumps(canonical(result), sort_keys=True, indent=2, ensure_ascii=False) + "\n"


def _params_summary(params: Params) -> dict:
    out = params.to_dict()
    out.pop("provenance", None)
    out.pop("description", None)
    return out


def athlete_result(setup: Setup, params: Params, *, quick: bool = False) -> dict:
    """Everything one report shows, as a JSON-ready dict (computed once, by the report notebook).

    Parameters
    ----------
    setup, params : Setup, Params
        The athlete file (parameter-set overrides applied) and the parameter set.
    quick : bool
        Coarse search grids (:data:`LONG_STEPS_MM`), for tests and previews.

    Returns
    -------
    dict
        ``athlete`` (name, file name, source), ``setup`` (the validated athlete file), ``params``,
        ``options``; ``long`` -- the long-distance model at the seat's shoulder (``seat``), the
        coarse/fine/refined search (``optimum``) and the full result at the best shoulder
        (``best``); ``sprint`` -- the sprint model (see :func:`_sprint_result`), or ``None`` when
        the package has no sprint model. Floats rounded by :func:`canonical`.
    """
    from rcmodel.model import longdist

    steps = LONG_STEPS_MM[bool(quick)]
    sx, sy = (v / 1000.0 for v in setup.seat.shoulder_mm)
    seat = longdist.at_shoulder(setup, params, sx, sy)
    opt = longdist.optimise(setup, params, steps_mm=steps, refine=not quick)
    bx, by = (v / 1000.0 for v in opt.refined["shoulder_mm"])
    best = longdist.at_shoulder(setup, params, bx, by)
    result = {
        "athlete": {"name": setup.name, "source": setup.source,
                    "file": Path(setup.path).name if setup.path else None},
        "setup": _setup_dict(setup),
        "params": _params_summary(params),
        "options": {"quick": bool(quick), "long_steps_mm": list(steps), "refine": not quick,
                    "search_box_mm": {k: list(v) for k, v in longdist.SEARCH_BOX_MM.items()}},
        "long": {"seat": seat, "best": best,
                 "optimum": {"coarse": opt.coarse, "fine": opt.fine, "refined": opt.refined}},
        "sprint": _sprint_result(setup, params, quick=quick),
        "rcmodel_version": __version__,
    }
    return canonical(result)


def _setup_dict(setup: Setup) -> dict:
    d = setup.to_dict()
    table = d["athlete"].get("strength_table")
    if table and Path(table).is_absolute():  # no machine paths in result files
        d["athlete"]["strength_table"] = Path(table).name
    return d


def _sprint_result(setup: Setup, params: Params, *, quick: bool = False) -> dict | None:
    """The sprint part of :func:`athlete_result` (``None`` if the package has no sprint model).

    ``seat``: the 100 m race at the athlete file's ``seat.pelvis_mm``; ``optimum``: the
    coarse/fine/refined pelvis search (:func:`rcmodel.model.sprint.optimise`, box and ``at_edge``);
    ``best``: the race at the refined pelvis; ``wheelie``: the wheelie check of that race. A seat
    that gives no race has ``{"pelvis_mm", "error"}`` instead (one line, never NaN).
    """
    try:
        from rcmodel.model import sprint
    except ImportError:
        return None
    steps = SPRINT_STEPS_MM[bool(quick)]

    def race(pelvis_mm):
        try:
            return sprint.simulate(setup, params, pelvis_mm[0] / 1000.0, pelvis_mm[1] / 1000.0)
        except InputError as exc:
            return str(exc)

    def summary(r, pelvis_mm):
        if isinstance(r, str):
            return {"pelvis_mm": list(pelvis_mm), "error": _one_line(r)}
        return r.to_dict()

    seat_race = race(setup.seat.pelvis_mm)
    opt = sprint.optimise(setup, params, steps_mm=steps, refine=not quick)
    best_pelvis = opt.refined["pelvis_mm"]
    best_race = race(best_pelvis)
    return {
        "steps_mm": list(steps), "refine": not quick,
        "seat": summary(seat_race, setup.seat.pelvis_mm),
        "optimum": {"coarse": opt.coarse, "fine": opt.fine, "refined": opt.refined,
                    "box_mm": opt.box_mm, "at_edge": opt.at_edge},
        "best": summary(best_race, best_pelvis),
        "wheelie": _wheelie_result(setup, params, best_race),
    }


def _wheelie_result(setup: Setup, params: Params, race) -> dict | None:
    """:func:`rcmodel.model.wheelie.check_race` of a race (``None`` without a race or a wheelie model)."""
    try:
        from rcmodel.model import wheelie
    except ImportError:
        return None
    if isinstance(race, str):
        return None
    return wheelie.check_race(setup, race).to_dict()


def show(result: dict, section: str) -> None:
    """Display one :func:`report_markdown` section in a notebook, as Markdown and as HTML.

    The book's notebook renderer reads Markdown outputs as CommonMark (no tables), so the HTML
    version (rendered with markdown-it-py, which MyST already brings) is what the page shows;
    JupyterLab shows either.
    """
    from IPython.display import display

    md = report_markdown(result, section)
    display({"text/markdown": md, "text/html": markdown_html(md), "text/plain": md}, raw=True)


def markdown_html(md: str) -> str:
    """CommonMark plus tables, as HTML (``<pre>`` text when markdown-it-py is missing)."""
    try:
        from markdown_it import MarkdownIt
    except ImportError:  # pragma: no cover - markdown-it-py comes with the book's stack
        import html

        return f"<pre>{html.escape(md)}</pre>"
    return MarkdownIt("commonmark", {"html": False}).enable("table").render(md)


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


def _mm(pair) -> str:
    return "–" if not pair or pair[0] is None else f"({pair[0]:.1f}, {pair[1]:.1f})"


def _num(v, digits=3, unit="") -> str:
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        return f"{v:.{digits}f}{unit}"
    return _md_escape(v)


def _md_table(head: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def report_markdown(result: dict, section: str) -> str:
    """Markdown for one section of the report notebook, every number read from ``result``.

    ``section`` is ``run``, ``athlete``, ``long``, ``sprint`` or ``wheelie``.
    """
    if section == "run":
        o = result["options"]
        return _md_table(["athlete", "athlete file", "parameter set", "search grids", "rcmodel"], [[
            _md_escape(result["athlete"]["name"]), f"`{result['athlete']['file']}`",
            f"`{result['params']['name']}`",
            ("quick (coarse)" if o["quick"] else "the paper's"), result["rcmodel_version"]]])
    if section == "athlete":
        s = result["setup"]
        rows = []
        for sec in ("athlete", "chair", "limits", "seat", "environment"):
            for k, v in s[sec].items():
                if v is None:
                    continue
                text = (f"[{v[0]:g}, {v[1]:g}]" if isinstance(v, list)
                        else f"{v:g}" if isinstance(v, float) else _md_escape(v))
                rows.append([f"`{sec}.{k}`", text])
        src = _md_escape(result["athlete"]["source"] or "(no source given)")
        return f"**Source:** {src}\n\n" + _md_table(["field", "value"], rows)
    if section == "long":
        lg = result["long"]
        opt = lg["optimum"]
        steps = result["options"]["long_steps_mm"]
        rows = [
            ["the athlete file's seat", _mm(lg["seat"]["shoulder_mm"]),
             _num(lg["seat"]["v_max_m_s"]), _runs(lg["seat"]["contact_deg"])],
            [f"coarse grid ({steps[0]:g} mm)", _mm(opt["coarse"]["shoulder_mm"]),
             _num(opt["coarse"]["v_max_m_s"]), ""],
            [f"fine grid ({steps[1]:g} mm)", _mm(opt["fine"]["shoulder_mm"]),
             _num(opt["fine"]["v_max_m_s"]), ""],
            ["refined (best)" if result["options"]["refine"] else "best (no refinement)",
             _mm(lg["best"]["shoulder_mm"]), _num(lg["best"]["v_max_m_s"]),
             _runs(lg["best"]["contact_deg"])],
        ]
        return _md_table(["shoulder", "X, Y [mm]", "v_max [m/s]", "contact, alpha [deg]"], rows)
    sp = result.get("sprint")
    if section == "sprint":
        if not sp:
            return "_This version of rcmodel has no sprint model._"
        opt = sp["optimum"]
        steps = sp["steps_mm"]

        def race_row(label, r):
            if "error" in r:
                return [label, _mm(r["pelvis_mm"]), "–", "–", _md_escape(r["error"])]
            return [label, _mm(r["pelvis_mm"]), _num(r.get("t_100m_s")), _num(r.get("v_max_m_s")),
                    f"{r['beta_deg_range'][0]:g}–{r['beta_deg_range'][1]:g} deg"]

        rows = [
            race_row("the athlete file's seat", sp["seat"]),
            [f"coarse grid ({steps[0]:g} mm)", _mm(opt["coarse"]["pelvis_mm"]),
             _num(opt["coarse"].get("t_100m_s")), _num(opt["coarse"].get("v_max_m_s")), ""],
            [f"fine grid ({steps[1]:g} mm)", _mm(opt["fine"]["pelvis_mm"]),
             _num(opt["fine"].get("t_100m_s")), _num(opt["fine"].get("v_max_m_s")), ""],
            race_row("refined (best)" if sp["refine"] else "best (no refinement)", sp["best"]),
        ]
        text = _md_table(["pelvis", "X, Y [mm]", "100 m time [s]", "v_max [m/s]",
                          "torso angle"], rows)
        if opt.get("at_edge"):
            box = opt["box_mm"]
            text += (f"\n\nThe best pelvis lies on the edge of the search box (X {box['x'][0]:g} to "
                     f"{box['x'][1]:g} mm, Y {box['y'][0]:g} to {box['y'][1]:g} mm): the "
                     "unconstrained optimum is outside it.")
        return text
    if section == "wheelie":
        w = (sp or {}).get("wheelie")
        if not w:
            return "_This version of rcmodel has no wheelie check._"
        return _wheelie_markdown(w)
    raise ValueError(f"section = {section!r}: allowed run, athlete, long, sprint, wheelie")


def _runs(runs) -> str:
    return ", ".join(f"{a:g}–{b:g}" for a, b in runs) if runs else "none"


_WHEELIE_ROWS = (
    ("a_max_m_s2", "largest cycle-mean acceleration of the race [m/s²]", 2),
    ("cycle_of_max", "in push cycle", 0),
    ("a_critical_m_s2", "critical acceleration g d / h, above which the front wheel lifts [m/s²]", 2),
    ("margin_m_s2", "margin, critical minus largest [m/s²]", 2),
    ("front_load_static_N", "front-wheel load at rest [N]", 1),
    ("front_load_min_N", "front-wheel load at the largest acceleration [N]", 1),
    ("centre_of_mass_ahead_mm", "centre of mass ahead of the rear axle, d [mm]", 0),
    ("d_min_mm", "smallest d that keeps the front wheel down [mm]", 0),
)


def _wheelie_markdown(w: dict) -> str:
    verdict = ("**The front wheel lifts** during the race at the best pelvis." if w.get("lifts")
               else "The front wheel stays on the ground during the race at the best pelvis.")
    rows = [[label, _num(w.get(key), digits)] for key, label, digits in _WHEELIE_ROWS if key in w]
    return verdict + "\n\n" + _md_table(["quantity", "value"], rows)


def summary_row(result: dict) -> dict:
    """One line of the squad table (units in the column names) from a result dict."""
    long = result["long"]
    row = {
        "athlete": result["athlete"]["name"],
        "file": result["athlete"]["file"],
        "params": result["params"]["name"],
        "seat_shoulder_x_mm": long["seat"]["shoulder_mm"][0],
        "seat_shoulder_y_mm": long["seat"]["shoulder_mm"][1],
        "seat_v_max_m_s": long["seat"]["v_max_m_s"],
        "best_shoulder_x_mm": long["best"]["shoulder_mm"][0],
        "best_shoulder_y_mm": long["best"]["shoulder_mm"][1],
        "best_v_max_m_s": long["best"]["v_max_m_s"],
    }
    row.update(_sprint_columns(result.get("sprint")))
    return canonical(row)


def _sprint_columns(sprint: dict | None) -> dict:
    if not sprint:
        return {}
    seat, best = sprint.get("seat") or {}, sprint.get("best") or {}
    pelvis = best.get("pelvis_mm") or [None, None]
    wheelie = sprint.get("wheelie") or {}
    return {
        "seat_pelvis_x_mm": (seat.get("pelvis_mm") or [None, None])[0],
        "seat_pelvis_y_mm": (seat.get("pelvis_mm") or [None, None])[1],
        "seat_t_100m_s": seat.get("t_100m_s"),
        "best_pelvis_x_mm": pelvis[0], "best_pelvis_y_mm": pelvis[1],
        "best_t_100m_s": best.get("t_100m_s"), "best_sprint_v_max_m_s": best.get("v_max_m_s"),
        "best_pelvis_at_edge": (sprint.get("optimum") or {}).get("at_edge"),
        "wheelie_margin_m_s2": wheelie.get("margin_m_s2"),
        "wheelie_lifts": wheelie.get("lifts"),
    }


# ----------------------------------------------------------------------------------------------
# File names
# ----------------------------------------------------------------------------------------------


def slugify(name: str, *, max_length: int = 60) -> str:
    """An ASCII file-name stem for an athlete name: ``"José / T54 sprinter"`` -> ``jose-t54-sprinter``.

    Accents are dropped (NFKD), every run of other characters (spaces, slashes, dots...) becomes
    one ``-``; empty names give ``athlete``; names of the sweep's own files get ``-athlete``.
    """
    text = unicodedata.normalize("NFKD", str(name)).encode("ascii", "ignore").decode("ascii")
    text = re.sub(r"[^A-Za-z0-9]+", "-", text).strip("-").lower()[:max_length].strip("-")
    if not text:
        text = "athlete"
    if text in _RESERVED or text.endswith("-grid") or text.endswith("-grid-figure"):
        text += "-athlete"
    return text


def unique_slugs(names: list[str]) -> list[str]:
    """:func:`slugify` each name, adding ``-2``, ``-3``... to repeats (in order)."""
    seen: set[str] = set()
    out = []
    for name in names:
        base = slugify(name)
        slug, n = base, 1
        while slug in seen:
            n += 1
            slug = f"{base}-{n}"
        seen.add(slug)
        out.append(slug)
    return out


# ----------------------------------------------------------------------------------------------
# Grids
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Grid:
    """One ``--grid`` option: a field (dotted name, optional pair index) and its values."""

    spec: str
    field: str
    index: int | None
    values: tuple[float, ...]

    @property
    def label(self) -> str:
        return self.field if self.index is None else f"{self.field}[{self.index}]"


_GRID_RE = re.compile(r"^\s*([A-Za-z_][\w]*\.[A-Za-z_]\w*)(?:\[([01])\])?\s*=\s*(.+?)\s*$")


def _grid_number(text: str, spec: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"--grid {spec}: {text!r} is not a number") from None
    if not math.isfinite(v):
        raise InputError(f"--grid {spec}: {text!r} is not a finite number")
    return v


def parse_grid(spec: str) -> Grid:
    """Parse ``FIELD=START:STOP:STEP`` (inclusive) or ``FIELD=A,B,C``; one-line errors."""
    m = _GRID_RE.match(spec)
    if not m:
        raise InputError(f"--grid {spec}: expected FIELD=START:STOP:STEP or FIELD=A,B,C, "
                         "e.g. chair.pushrim_diameter_mm=330:410:20")
    name, index, rhs = m.group(1), m.group(2), m.group(3)
    if ":" in rhs:
        parts = rhs.split(":")
        if len(parts) != 3:
            raise InputError(f"--grid {spec}: a range is START:STOP:STEP (three numbers)")
        start, stop, step = (_grid_number(p, spec) for p in parts)
        if not step > 0:
            raise InputError(f"--grid {spec}: STEP = {step:g}: must be > 0")
        if stop < start:
            raise InputError(f"--grid {spec}: STOP = {stop:g} is below START = {start:g}")
        n = int(math.floor((stop - start) / step + 1e-9)) + 1
        if n > _MAX_GRID_POINTS:
            raise InputError(f"--grid {spec}: {n} values; allowed at most {_MAX_GRID_POINTS}")
        values = tuple(round(start + i * step, 9) for i in range(n))
    else:
        values = tuple(_grid_number(p, spec) for p in rhs.split(","))
        if len(set(values)) != len(values):
            raise InputError(f"--grid {spec}: repeated values")
    return Grid(spec=spec, field=name, index=None if index is None else int(index), values=values)


def _grid_changes(setup: Setup, grids: list[Grid], values: tuple[float, ...]) -> dict:
    changes: dict[str, Any] = {}
    for g, v in zip(grids, values, strict=True):
        if g.index is None:
            changes[g.field] = v
        else:
            section, _, name = g.field.partition(".")
            current = changes.get(g.field) or getattr(getattr(setup, section, None), name, None)
            if not isinstance(current, tuple | list) or len(current) != 2:
                raise InputError(f"--grid {g.spec}: field '{g.field}' is not a pair [a, b]; "
                                 "drop the [index]")
            pair = list(current)
            pair[g.index] = v
            changes[g.field] = tuple(pair)
    return changes


def grid_points(setup: Setup, grids: list[Grid]) -> list[tuple[dict, Setup]]:
    """Every combination of the grids' values, each validated through :meth:`Setup.replace`.

    Returns ``[(values, setup), ...]`` with ``values`` keyed by grid label. Raises
    :class:`InputError` (one line, naming the ``--grid`` option) at the first bad value.
    """
    labels = [g.label for g in grids]
    if len(set(labels)) != len(labels):
        raise InputError(f"--grid: field repeated ({', '.join(labels)})")
    total = math.prod(len(g.values) for g in grids)
    if total > _MAX_GRID_POINTS:
        raise InputError(f"--grid: {total} combinations; allowed at most {_MAX_GRID_POINTS}")
    out = []
    for combo in np.ndindex(*(len(g.values) for g in grids)):
        values = tuple(g.values[i] for g, i in zip(grids, combo, strict=True))
        try:
            changes = _grid_changes(setup, grids, values)
            point = setup.replace(**changes)
        except InputError as exc:
            bad = ", ".join(f"{lab}={v:g}" for lab, v in zip(labels, values, strict=True))
            raise InputError(f"--grid {' --grid '.join(g.spec for g in grids)} ({bad}): "
                             f"{exc}") from None
        out.append((dict(zip(labels, values, strict=True)), point))
    return out


def grid_figure(rows: list[dict], labels: list[str], *, title: str | None = None):
    """v_max (and the 100 m time, when present) against the first grid field.

    One line per combination of the other grid fields; solid: best shoulder, dotted: the seat's.
    ``rows`` are :func:`_grid_row` dicts.
    """
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    x_label, others = labels[0], labels[1:]
    has_sprint = any(r.get("best_t_100m_s") is not None for r in rows)
    cols = 2 if has_sprint else 1
    fig = make_subplots(rows=1, cols=cols, subplot_titles=(
        ("Long distance: maximal cruising speed", "Sprint: 100 m time") if has_sprint else None))
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in others), []).append(r)
    palette = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
               "#7f7f7f", "#bcbd22", "#17becf")
    for i, (key, members) in enumerate(groups.items()):
        members = sorted(members, key=lambda r: r[x_label])
        xs = [r[x_label] for r in members]
        name = ", ".join(f"{k} = {v:g}" for k, v in zip(others, key, strict=True)) or "athlete"
        colour = palette[i % len(palette)]
        fig.add_trace(go.Scatter(x=xs, y=[r["best_v_max_m_s"] for r in members], mode="lines+markers",
                                 name=f"{name}: best shoulder", legendgroup=name,
                                 line={"color": colour}), row=1, col=1)
        fig.add_trace(go.Scatter(x=xs, y=[r["seat_v_max_m_s"] for r in members], mode="lines+markers",
                                 name=f"{name}: seat shoulder", legendgroup=name,
                                 line={"color": colour, "dash": "dot"}), row=1, col=1)
        if has_sprint:
            fig.add_trace(go.Scatter(x=xs, y=[r.get("best_t_100m_s") for r in members],
                                     mode="lines+markers", name=f"{name}: best pelvis",
                                     legendgroup=name, showlegend=False,
                                     line={"color": colour}), row=1, col=2)
            fig.add_trace(go.Scatter(x=xs, y=[r.get("seat_t_100m_s") for r in members],
                                     mode="lines+markers", name=f"{name}: seat pelvis",
                                     legendgroup=name, showlegend=False,
                                     line={"color": colour, "dash": "dot"}), row=1, col=2)
    for c in range(1, cols + 1):
        fig.update_xaxes(title_text=x_label, row=1, col=c)
    fig.update_yaxes(title_text="v_max [m/s]", row=1, col=1)
    if has_sprint:
        fig.update_yaxes(title_text="100 m time [s]", row=1, col=2)
    fig.update_layout(title=title or f"Parameter sweep over {', '.join(labels)}",
                      template="plotly_white", height=520, legend={"orientation": "h", "y": -0.2},
                      margin={"l": 60, "r": 20, "t": 70, "b": 40})
    return fig


def _grid_row(values: dict, result: dict) -> dict:
    row = {"athlete": result["athlete"]["name"], **values}
    row.update({k: v for k, v in summary_row(result).items() if k not in ("athlete", "file")})
    return canonical(row)


# ----------------------------------------------------------------------------------------------
# Writing files
# ----------------------------------------------------------------------------------------------


def commit_files(files: dict[Path, str]) -> None:
    """Write every file through a temporary name in its folder, then rename them all into place.

    Nothing is renamed unless every temporary file was written; on any error or interruption the
    temporary files are removed and the previous files are untouched.
    """
    temps: list[tuple[str, Path]] = []
    try:
        for path, text in files.items():
            fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
            temps.append((tmp, path))
            with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
                fh.write(text)
            os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600 files
        for tmp, path in temps:
            os.replace(tmp, path)
    finally:
        for tmp, _ in temps:
            Path(tmp).unlink(missing_ok=True)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _table_csv(rows: list[dict], columns: list[str]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow({k: _cell(r.get(k)) for k in columns})
    return buf.getvalue()


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:g}" if abs(v) >= 1e-4 or v == 0 else repr(v)
    return str(v)


def _md_escape(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


# ----------------------------------------------------------------------------------------------
# Running one report
# ----------------------------------------------------------------------------------------------


@dataclass
class Job:
    """One athlete file of a sweep."""

    file: str                       # as given on the command line
    slug: str = ""
    name: str | None = None
    setup: Setup | None = None
    error: str | None = None        # one-line reason when the file is bad
    grid_values: dict = field(default_factory=dict)


@dataclass
class Outcome:
    index: int
    ok: bool
    message: str = ""
    result: dict | None = None


def _relpath(path: str | Path, cwd: str | Path) -> str:
    """``path`` relative to ``cwd`` when it lies inside it (no machine paths in the output)."""
    p = Path(path).resolve()
    try:
        return p.relative_to(Path(cwd).resolve()).as_posix()
    except ValueError:
        return str(p)


def _one_line(text: str) -> str:
    text = re.sub(r"\x1b\[[0-9;]*m", "", str(text))  # ANSI colours from tracebacks
    lines = [ln.strip() for ln in text.strip().splitlines() if ln.strip()]
    return lines[0] if lines else ""


def postprocess(nb, name: str, *, template_name: str = "athlete_report.ipynb") -> None:
    """Unique page title, hidden injected-parameters cell, no machine paths in the metadata."""
    import nbformat

    title = f"# Athlete report: {name}"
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
        break
    else:
        nb.cells.insert(0, nbformat.v4.new_markdown_cell(title))
    for cell in nb.cells:
        tags = cell.metadata.setdefault("tags", [])
        if "injected-parameters" in tags and "remove-input" not in tags:
            tags.append("remove-input")
    pm = nb.metadata.get("papermill", {})
    if pm:
        pm["input_path"] = template_name
        pm["output_path"] = None


def _quiet_environment() -> None:
    # The frozen-modules warning of debugpy (Python 3.11+) would be one extra stderr line per kernel.
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    import logging

    logging.getLogger("papermill").setLevel(logging.ERROR)


def run_report(job: Job, out_dir: Path, *, params_arg: str | None, quick: bool,
               timeout_s: float, template: Path, cwd: Path) -> dict:
    """Execute the template for one athlete and commit ``<slug>.ipynb`` and ``<slug>.json``.

    Returns the result dict; raises on failure (nothing written then).
    """
    import nbformat
    import papermill as pm

    _quiet_environment()
    declared = set(pm.inspect_notebook(str(template)).keys())
    if "athlete_file" not in declared:
        raise InputError(f"template {template.name}: no 'athlete_file' in its parameters cell")
    parameters = {"athlete_file": _relpath(job.file, cwd), "params": params_arg or "literature",
                  "quick": bool(quick)}
    if params_arg and Path(params_arg).exists() and not (
            PARAMETERS_DIR / f"{params_arg}.yaml").exists():
        parameters["params"] = _relpath(params_arg, cwd)
    parameters = {k: v for k, v in parameters.items() if k in declared}
    nb = pm.execute_notebook(
        str(template), None, parameters=parameters, kernel_name=KERNEL_NAME, cwd=str(cwd),
        execution_timeout=timeout_s, progress_bar=False, log_output=False,
        request_save_on_cell_execute=False, extra_arguments=KERNEL_ARGUMENTS,
    )
    result = result_from_notebook(nb)
    if not isinstance(result, dict) or "athlete" not in result:
        raise RuntimeError(f"the report ran but emitted no result ({RESULT_MIME} output missing)")
    postprocess(nb, job.name or result["athlete"]["name"], template_name=template.name)
    commit_files({
        out_dir / f"{job.slug}.ipynb": nbformat.writes(nb) + "\n",
        out_dir / f"{job.slug}.json": result_json(result),
    })
    return canonical(result)


def _failure_message(job: Job, exc: BaseException) -> str:
    from papermill.exceptions import PapermillExecutionError

    if isinstance(exc, PapermillExecutionError):
        why = _one_line(exc.evalue) or exc.ename
        return f"{job.file}: report failed in cell {exc.exec_count}: {exc.ename}: {why}"
    if isinstance(exc, InputError):
        return f"{job.file}: {_one_line(exc)}"
    kind = type(exc).__name__
    if "Timeout" in kind or isinstance(exc, TimeoutError):
        return f"{job.file}: report timed out ({kind}: {_one_line(exc)})"
    return f"{job.file}: report failed: {kind}: {_one_line(exc)}"


def _report_task(payload) -> Outcome:
    index, job, kw = payload
    try:
        result = run_report(job, **kw)
    except Exception as exc:  # one line per failure; the sweep goes on
        return Outcome(index, False, _failure_message(job, exc))
    return Outcome(index, True, result=result)


def _grid_task(payload) -> Outcome:
    index, job, kw = payload
    try:
        result = athlete_result(job.setup, kw["params"], quick=kw["quick"])
    except Exception as exc:
        bad = ", ".join(f"{k}={v:g}" for k, v in job.grid_values.items())
        return Outcome(index, False, f"{job.file} ({bad}): {type(exc).__name__}: {_one_line(exc)}")
    return Outcome(index, True, result=result)


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def _exit_worker(signum, frame):
    raise SystemExit(128 + signum)  # unwinds (temporary files removed), no traceback


def _init_worker() -> None:
    # The parent decides what happens on Ctrl-C; SIGTERM (pool.terminate) unwinds cleanly.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _exit_worker)
    _quiet_environment()


def _run_reporting(task, payloads, jobs, bar, prog) -> dict:
    """Run ``task`` over ``payloads`` (:func:`_run_tasks`), one stderr line per failure, and
    advance the progress bar; returns the outcomes by index."""
    out = {}
    for o in _run_tasks(task, payloads, jobs):
        out[o.index] = o
        if not o.ok:
            _say(bar, f"{prog}: error: {o.message}")
        bar.update()
    return out


def _run_tasks(task, payloads, jobs: int):
    """Yield Outcomes (in completion order) from ``task`` over ``payloads`` in ``jobs`` processes."""
    if jobs <= 1 or len(payloads) <= 1:
        for p in payloads:
            yield task(p)
        return
    ctx = multiprocessing.get_context("spawn")
    pool = ctx.Pool(min(jobs, len(payloads)), initializer=_init_worker)
    try:
        yield from pool.imap_unordered(task, payloads)
        pool.close()
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()


# ----------------------------------------------------------------------------------------------
# Sweeps
# ----------------------------------------------------------------------------------------------


@dataclass
class SweepReport:
    """What a sweep did: outcome per athlete (or grid point) and the files it wrote."""

    jobs: list[Job]
    outcomes: list[Outcome]
    written: list[Path]

    @property
    def failed(self) -> list[Outcome]:
        return [o for o in self.outcomes if not o.ok]

    @property
    def exit_status(self) -> int:
        return 1 if self.failed else 0


def _prepare_jobs(files: list[str], params: Params) -> list[Job]:
    jobs, seen = [], set()
    for f in files:
        key = str(Path(f).resolve())
        if key in seen:
            continue
        seen.add(key)
        job = Job(file=str(f))
        try:
            job.setup = params.apply(Setup.from_yaml(f))
            job.name = job.setup.name
        except InputError as exc:
            job.error = _one_line(exc)
            job.name = _name_of_bad_file(f)
        jobs.append(job)
    slugs = unique_slugs([j.name if j.name is not None else Path(j.file).stem for j in jobs])
    for j, s in zip(jobs, slugs, strict=True):
        j.slug = s
    return jobs


def _name_of_bad_file(path) -> str | None:
    """The ``name`` of an athlete file that failed validation, when it can still be read."""
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        return None
    name = data.get("name") if isinstance(data, dict) else None
    return name if isinstance(name, str) and name.strip() else None


def _progress(total: int, enabled: bool, desc: str):
    from tqdm import tqdm

    return tqdm(total=total, file=sys.stderr, disable=None if enabled else True, desc=desc,
                unit="run", dynamic_ncols=True, leave=False)


def _say(bar, line: str) -> None:
    from tqdm import tqdm

    tqdm.write(line, file=sys.stderr)


def run(files: list[str], out_dir: str | Path, *, jobs: int = 1, params: str | None = None,
        quick: bool = False, grids: list[str] | None = None, timeout_s: float = DEFAULT_TIMEOUT_S,
        template: str | Path | None = None, progress: bool = True,
        prog: str = "rcmodel sweep") -> SweepReport:
    """Run a sweep (see the module docstring); failures are printed as one line each on stderr.

    Raises :class:`InputError` for bad options (unknown parameter set, bad grid, bad template);
    a bad athlete file or a failing run does not raise: it is reported and the others go on.
    """
    p = Params.load(params)
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out}: not a folder")
    if jobs < 1:
        raise InputError(f"--jobs = {jobs}: allowed 1 or more")
    parsed = [parse_grid(g) for g in grids or []]
    tpl = Path(template) if template is not None else TEMPLATE
    if not parsed and not tpl.is_file():
        raise InputError(f"--template {tpl}: report template not found")
    all_jobs = _prepare_jobs(list(files), p)
    out.mkdir(parents=True, exist_ok=True)
    if parsed:
        return _run_grid(all_jobs, out, parsed, p, jobs=jobs, quick=quick, progress=progress,
                         prog=prog)
    return _run_reports(all_jobs, out, p, params_arg=params, jobs=jobs, quick=quick,
                        timeout_s=timeout_s, template=tpl, progress=progress, prog=prog)


def _run_reports(all_jobs, out, p, *, params_arg, jobs, quick, timeout_s, template, progress,
                 prog) -> SweepReport:
    outcomes: dict[int, Outcome] = {}
    bar = _progress(len(all_jobs), progress, "athlete reports")
    try:
        for i, j in enumerate(all_jobs):
            if j.error is not None:
                outcomes[i] = Outcome(i, False, j.error)
                _say(bar, f"{prog}: error: {j.error}")
                bar.update()
        kw = {"out_dir": out, "params_arg": params_arg, "quick": quick, "timeout_s": timeout_s,
              "template": Path(template).resolve(), "cwd": Path.cwd()}
        payloads = [(i, j, kw) for i, j in enumerate(all_jobs) if j.error is None]
        outcomes.update(_run_reporting(_report_task, payloads, jobs, bar, prog))
    finally:
        bar.close()
    ordered = [outcomes[i] for i in range(len(all_jobs))]
    written = [out / f"{j.slug}.{ext}" for j, o in zip(all_jobs, ordered, strict=True) if o.ok
               for ext in ("ipynb", "json")]
    written += write_summary(all_jobs, ordered, out, p)
    return SweepReport(all_jobs, ordered, written)


SUMMARY_COLUMNS = ["athlete", "file", "report", "status", "params",
                   "seat_shoulder_x_mm", "seat_shoulder_y_mm", "seat_v_max_m_s",
                   "best_shoulder_x_mm", "best_shoulder_y_mm", "best_v_max_m_s"]
_SPRINT_SUMMARY_COLUMNS = ["seat_pelvis_x_mm", "seat_pelvis_y_mm", "seat_t_100m_s",
                           "best_pelvis_x_mm", "best_pelvis_y_mm", "best_t_100m_s",
                           "best_sprint_v_max_m_s", "best_pelvis_at_edge", "wheelie_margin_m_s2",
                           "wheelie_lifts"]


def write_summary(jobs: list[Job], outcomes: list[Outcome], out: Path, params: Params) -> list[Path]:
    """``summary.csv`` and ``index.md`` (the squad page) for one sweep; returns their paths.

    A failed athlete with a previous good report in ``out`` keeps its row (from that report's
    result file), marked ``failed: previous report kept``.
    """
    rows, failures = [], []
    for j, o in zip(jobs, outcomes, strict=True):
        result, status = o.result, "ok"
        if not o.ok:
            failures.append(o.message)
            old = out / f"{j.slug}.json"
            if j.name is not None and old.is_file() and (out / f"{j.slug}.ipynb").is_file():
                try:
                    result = json.loads(old.read_text(encoding="utf-8"))
                    status = "failed: previous report kept"
                except (OSError, ValueError):
                    result = None
            if result is None:
                rows.append({"athlete": j.name or "", "file": Path(j.file).name, "report": "",
                             "status": "failed", "params": params.name})
                continue
        row = summary_row(result)
        row.update({"report": f"{j.slug}.ipynb", "status": status, "file": Path(j.file).name})
        rows.append(row)
    columns = SUMMARY_COLUMNS + [c for c in _SPRINT_SUMMARY_COLUMNS if any(c in r for r in rows)]
    grids = sorted(p.name for p in out.glob("*-grid.md"))
    files = {out / "summary.csv": _table_csv(rows, columns),
             out / "index.md": _index_md(rows, failures, params, grids)}
    commit_files(files)
    return list(files)


def _fmt(v, digits=2) -> str:
    if v is None or v == "":
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def _index_md(rows: list[dict], failures: list[str], params: Params, grids: list[str]) -> str:
    has_sprint = any("best_t_100m_s" in r for r in rows)
    lines = [
        "# Squad summary",
        "",
        "One report per athlete file, generated by `rcmodel sweep` (for the book: `make sweep`, "
        f"over `data/athletes/*.yaml`) with the parameter set `{params.name}`. Every number below "
        "is read from that run's result file (`<athlete>.json`, next to its report); the whole "
        "table is also in {download}`summary.csv`.",
        "",
        "Long distance: v_max is the highest steady speed, at the athlete file's seat shoulder "
        "and at the best shoulder of the coarse-to-fine search.",
        "",
    ]
    if has_sprint:
        lines += [
            "Sprint: the 100 m time from rest at the athlete file's seat pelvis and at the best "
            "pelvis; the wheelie margin is the critical acceleration g d / h minus the race's "
            "largest cycle-mean acceleration at the best pelvis (negative: the front wheel lifts).",
            "",
        ]
    head = ["Athlete", "v_max, seat shoulder [m/s]", "best shoulder X, Y [mm]",
            "v_max, best shoulder [m/s]"]
    if has_sprint:
        head += ["100 m, seat pelvis [s]", "best pelvis X, Y [mm]", "100 m, best pelvis [s]",
                 "wheelie margin [m/s²]"]
    head.append("status")
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        name = _md_escape(r.get("athlete") or r.get("file") or "")
        link = f"[{name}]({r['report']})" if r.get("report") else name
        cells = [link, _fmt(r.get("seat_v_max_m_s")),
                 (f"{r['best_shoulder_x_mm']:.0f}, {r['best_shoulder_y_mm']:.0f}"
                  if r.get("best_shoulder_x_mm") is not None else "–"),
                 _fmt(r.get("best_v_max_m_s"))]
        if has_sprint:
            cells += [_fmt(r.get("seat_t_100m_s")),
                      (f"{r['best_pelvis_x_mm']:.0f}, {r['best_pelvis_y_mm']:.0f}"
                       if r.get("best_pelvis_x_mm") is not None else "–"),
                      _fmt(r.get("best_t_100m_s")), _fmt(r.get("wheelie_margin_m_s2"))]
        cells.append(_md_escape(r.get("status", "")))
        lines.append("| " + " | ".join(cells) + " |")
    if failures:
        lines += ["", "## Failed runs", "", "The sweep reported these errors (one line each):", ""]
        lines += [f"* `{_md_escape(f).replace('`', '')}`" for f in failures]
    if grids:
        lines += ["", "## Parameter sweeps", ""]
        lines += [f"* [{g[:-len('-grid.md')]}]({g})" for g in grids]
    return "\n".join(lines) + "\n"


def _run_grid(all_jobs, out, grids, p, *, jobs, quick, progress, prog) -> SweepReport:
    labels = [g.label for g in grids]
    points: list[tuple[int, Job]] = []  # (athlete index, job per point)
    outcomes_by_athlete: dict[int, list[Outcome]] = {}
    errors: list[Outcome] = []
    for ai, j in enumerate(all_jobs):
        if j.error is not None:
            errors.append(Outcome(ai, False, j.error))
            continue
        for values, point in grid_points(j.setup, grids):
            points.append((ai, Job(file=j.file, slug=j.slug, name=j.name, setup=point,
                                   grid_values=values)))
    bar = _progress(len(points) + len(errors), progress, "grid points")
    results: dict[int, Outcome] = {}
    try:
        for o in errors:
            _say(bar, f"{prog}: error: {o.message}")
            bar.update()
        payloads = [(k, pj, {"params": p, "quick": quick}) for k, (_, pj) in enumerate(points)]
        results.update(_run_reporting(_grid_task, payloads, jobs, bar, prog))
    finally:
        bar.close()
    written: list[Path] = []
    for k, (ai, _) in enumerate(points):
        outcomes_by_athlete.setdefault(ai, []).append(results[k])
    for ai, outs in outcomes_by_athlete.items():
        j = all_jobs[ai]
        if not all(o.ok for o in outs):
            continue  # a partial grid is never written over a previous complete one
        rows = [_grid_row(points_vals, o.result) for points_vals, o in
                zip((pj.grid_values for a, pj in points if a == ai), outs, strict=True)]
        written += write_grid(j, rows, labels, out, p, quick=quick,
                              specs=[g.spec for g in grids])
    ordered = errors + [results[k] for k in range(len(points))]
    return SweepReport(all_jobs, ordered, written)


def write_grid(job: Job, rows: list[dict], labels: list[str], out: Path, params: Params, *,
               quick: bool = False, specs: list[str] | None = None) -> list[Path]:
    """The grid's table (CSV, JSON, a book page) and figure (Plotly JSON and an HTML div)."""
    import plotly.io as pio

    stem = f"{job.slug}-grid"
    fig = grid_figure(rows, labels, title=f"{job.name}: parameter sweep over {', '.join(labels)}")
    html = pio.to_html(fig, include_plotlyjs=False, include_mathjax=False, full_html=False,
                       default_width="100%", default_height=520, div_id=f"{stem}-figure",
                       validate=False)
    columns = list(rows[0].keys()) if rows else []
    doc = {"athlete": job.name, "file": Path(job.file).name, "grid": labels,
           "params": params.name, "quick": bool(quick), "rows": rows,
           "rcmodel_version": __version__}
    files = {
        out / f"{stem}.csv": _table_csv(rows, columns),
        out / f"{stem}.json": result_json(doc),
        out / f"{stem}-figure.json": json.dumps(json.loads(fig.to_json()), sort_keys=True) + "\n",
        out / f"{stem}-figure.html": html + "\n",
        out / f"{stem}.md": _grid_md(job, rows, columns, labels, params, stem,
                                     specs or [f"{lab}=..." for lab in labels], quick),
    }
    commit_files(files)
    return list(files)


def _grid_md(job, rows, columns, labels, params, stem, specs, quick) -> str:
    """The grid's book page: the command, the figure (embedded HTML div) and a compact table.

    The table shows the grid fields and the result columns that vary (plus the two headline
    results); every column is in the CSV.
    """
    keep = [c for c in columns if c in labels or c in ("best_v_max_m_s", "best_t_100m_s") or (
        c not in ("athlete", "params") and len({json.dumps(r.get(c)) for r in rows}) > 1)]
    command = " ".join([f"rcmodel sweep {Path(job.file).name}"] + [f"--grid {s}" for s in specs]
                       + (["--quick"] if quick else []))
    lines = [
        f"# Parameter sweep: {job.name}",
        "",
        f"`{command}` with the parameter set `{params.name}`: {len(rows)} grid points, each "
        "validated as an athlete file and computed by the package. Solid lines: the best "
        "position of each search; dotted: the athlete file's seat. The table shows the columns "
        f"that change; all of them are in {{download}}`{stem}.csv`.",
        "",
        "```{raw} html",
        f":file: {stem}-figure.html",
        "```",
        "",
        "| " + " | ".join(keep) + " |",
        "|" + "---|" * len(keep),
    ]
    for r in rows:
        lines.append("| " + " | ".join(_md_escape(_cell(r.get(c))) for c in keep) + " |")
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------------------------
# Command line (``rcmodel sweep``; the parser lives in cli.py)
# ----------------------------------------------------------------------------------------------


def main(args) -> int:
    """Entry point of ``rcmodel sweep``: 0 all good, 1 some run failed, 130 interrupted."""
    previous = None
    if hasattr(signal, "SIGTERM"):
        try:
            previous = signal.signal(signal.SIGTERM, _raise_interrupt)
        except ValueError:  # not the main thread
            previous = None
    try:
        report = run(args.files, args.out, jobs=args.jobs, params=args.params, quick=args.quick,
                     grids=args.grid, timeout_s=args.timeout, template=args.template,
                     progress=not args.no_progress)
    except KeyboardInterrupt:
        print("rcmodel sweep: interrupted; no report was left half-written or replaced",
              file=sys.stderr)
        return 130
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    ok = sum(o.ok for o in report.outcomes)
    print(f"rcmodel sweep: {ok} of {len(report.outcomes)} runs succeeded; files in {args.out}")
    return report.exit_status
