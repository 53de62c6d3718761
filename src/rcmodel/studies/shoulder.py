"""Where to put the shoulder: the long-distance optimum beside the paper's (the Fig. 3 page).

The map and the coarse-to-fine search are :func:`rcmodel.model.paper.longdist.speed_map` and
:func:`rcmodel.model.paper.longdist.optimise`; this module asks the page's questions of them: the
speed at the paper's positions (:func:`at_paper_positions`), a cut along X with the contact arc
(:func:`line_along_x`) and where the optimum goes under the variants of
:mod:`rcmodel.studies.variants` and a wider box (:func:`optimum_under_variants`). :func:`study`
runs them all for the page; :func:`texts`, :func:`comparison_table` (the paper's optimum beside
ours) and :func:`variant_table` give what the page quotes and shows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rcmodel import paper
from rcmodel.inputs.config import Params, Setup, load
from rcmodel.model.body import kinematics
from rcmodel.model.paper import longdist
from rcmodel.model.search import grid_mm
from rcmodel.studies import variants

#: The variants of :data:`rcmodel.studies.variants.VARIANTS` whose optimum the page shows.
OPTIMUM_VARIANTS = ("literature", "literal arctan", "push sign rule", "elbow cut 84 deg")
#: A wider search box [mm] than :data:`rcmodel.model.paper.longdist.SEARCH_BOX_MM`.
WIDE_BOX_MM = {"x": (-400.0, 200.0), "y": (100.0, 500.0)}


def _v(setup, params, position_mm) -> float:
    return float(longdist.max_speed(setup, params, position_mm[0] / 1000,
                                    position_mm[1] / 1000).v_max_m_s)


def at_paper_positions(setup: Setup, params: Params, speed_map) -> dict[str, str]:
    """Glue texts: v_max at the paper's fine and coarse optima, the change over the 2 mm between
    the fine optimum and the nearest coarse-grid point, and the range over the good region."""
    fine, coarse = paper.LONG_FINE_SHOULDER_MM, paper.LONG_COARSE_SHOULDER_MM
    step = paper.LONG_COARSE_STEP_MM
    # the coarse grid through the coarse best: its point nearest the fine optimum
    near = tuple(c + step * round((f - c) / step) for f, c in zip(fine, coarse, strict=True))
    v_fine, v_near = _v(setup, params, fine), _v(setup, params, near)
    (x0, x1), (y0, y1) = paper.GOOD_REGION_X_MM, paper.GOOD_REGION_Y_MM
    m = speed_map
    region = m.v_max_m_s[np.ix_((m.y_mm >= y0) & (m.y_mm <= y1), (m.x_mm >= x0) & (m.x_mm <= x1))]
    return {"v_at_paper_opt": f"{v_fine:.2f}", "v_at_paper_coarse": f"{_v(setup, params, coarse):.2f}",
            "near_coarse_point": f"({near[0]:g}, {near[1]:g})",
            "near_distance_mm": f"{np.hypot(*np.subtract(fine, near)):.0f}",
            "dv_2mm": f"{abs(v_fine - v_near):.3f}",
            "region_lo": f"{region.min():.2f}", "region_hi": f"{region.max():.2f}"}


def line_along_x(setup: Setup, params: Params, x_mm, y_mm: float) -> dict:
    """v_max along X at height ``y_mm`` for both inc forms, and the contact arc (atan2) [deg].

    Returns ``{"x_mm", "v_max_m_s": {"atan2": ..., "literal": ...}, "contact_arc_deg",
    "best_x_mm", "best_v_m_s", "full_arc_x_mm"}`` (the last: the most forward X whose hand holds
    the rim through the whole revolution, NaN if none).
    """
    x_mm = np.asarray(x_mm, float)
    v = {form: longdist.max_speed(setup, params.replace(inc_form=form), x_mm / 1000,
                                  y_mm / 1000).v_max_m_s for form in ("atan2", "literal")}
    arc = kinematics.for_setup(setup, x_mm / 1000, y_mm / 1000).reachable.sum(axis=-1)
    i = int(np.argmax(v["atan2"]))
    full = x_mm[arc == kinematics.ALPHA_DEG.size]
    return {"x_mm": x_mm, "v_max_m_s": v, "contact_arc_deg": arc, "best_x_mm": float(x_mm[i]),
            "best_v_m_s": float(v["atan2"][i]),
            "full_arc_x_mm": float(full.max()) if full.size else float("nan")}


def optimum_under_variants(setup: Setup, params: Params, names=OPTIMUM_VARIANTS, *,
                           wide_box_mm=WIDE_BOX_MM):
    """The refined long-distance optimum under each variant, and under the default in a wider box.

    Columns ``variant``, ``x_mm``, ``y_mm``, ``v_max_m_s`` (at the optimum) and
    ``v_max_at_paper_m_s`` (at the paper's optimal shoulder).
    """
    import pandas as pd

    runs = [(name, variants.variant_params(params, name), {}) for name in names]
    box = f"wider box X {wide_box_mm['x'][0]:g}...{wide_box_mm['x'][1]:g}, " \
          f"Y {wide_box_mm['y'][0]:g}...{wide_box_mm['y'][1]:g} mm"
    runs.append((box, params, {"x_mm": wide_box_mm["x"], "y_mm": wide_box_mm["y"]}))
    rows = []
    for name, p, box_kw in runs:
        s = p.apply(setup)
        o = longdist.optimise(s, p, **box_kw)
        x, y = o.refined["shoulder_mm"]
        rows.append({"variant": name, "x_mm": x, "y_mm": y, "v_max_m_s": o.refined["v_max_m_s"],
                     "v_max_at_paper_m_s": _v(s, p, paper.LONG_FINE_SHOULDER_MM)})
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------------------------
# The page: one study, its texts, its tables
# --------------------------------------------------------------------------------------------

#: Grid step [mm] of the page's maps (coarser than the search, which runs on the paper's grids).
MAP_STEP_MM = 5.0
#: The cut along X [mm]: beyond the box on both sides.
LINE_X_MM = (-250.0, 200.0, 2.0)
_VARIANT_COLUMNS = {"x_mm": "optimum X [mm]", "y_mm": "optimum Y [mm]",
                    "v_max_m_s": "v_max at optimum [m/s]"}


@dataclass(frozen=True)
class ShoulderStudy:
    """The Fig. 3 maps, the coarse-to-fine optimum, the cut along X and the variants' optima."""

    speed_map: longdist.SpeedMap
    optimum: object               # :class:`rcmodel.model.search.Optimum`
    box_mm: dict
    step_mm: float
    line: dict                    # :func:`line_along_x`
    variants: object              # :func:`optimum_under_variants`
    at_paper: dict                # :func:`at_paper_positions`

    @property
    def best_mm(self):
        return self.optimum.refined["shoulder_mm"]


def study(setup: Setup | None = None, params: Params | None = None,
          step_mm: float = MAP_STEP_MM) -> ShoulderStudy:
    """The page's map (``step_mm`` grid over the search box), optimum, cut and variants."""
    if setup is None or params is None:
        setup, params = load()
    box = longdist.SEARCH_BOX_MM
    smap = longdist.speed_map(setup, params, grid_mm(*box["x"], step_mm), grid_mm(*box["y"], step_mm))
    opt = longdist.optimise(setup, params)
    line = line_along_x(setup, params, grid_mm(*LINE_X_MM), opt.refined["shoulder_mm"][1])
    return ShoulderStudy(speed_map=smap, optimum=opt, box_mm=box, step_mm=step_mm, line=line,
                         variants=optimum_under_variants(setup, params),
                         at_paper=at_paper_positions(setup, params, smap))


def _stage(r) -> dict:
    x, y = r["shoulder_mm"]
    return {"x": f"{x:.0f}", "y": f"{y:.0f}", "v": f"{r['v_max_m_s']:.2f}"}


def texts(s: ShoulderStudy) -> dict[str, str]:
    """The glue strings of the energy-map page and its figure title."""
    out = {"map_step": f"{s.step_mm:g}", "map_speed": f"{s.speed_map.speed_m_s:g}",
           "box_x_lo": f"{s.box_mm['x'][0]:g}", **s.at_paper,
           "line_best_x": f"{s.line['best_x_mm']:.0f}", "line_best_v": f"{s.line['best_v_m_s']:.2f}",
           "full_arc_x": f"{s.line['full_arc_x_mm']:.0f}",
           "line_title": f"Cruising speed along X at Y = {s.best_mm[1]:.0f} mm (grey: the search box)"}
    for stage in ("coarse", "fine", "refined"):
        out.update({f"{stage}_{k}": v for k, v in _stage(getattr(s.optimum, stage)).items()})
    vt = s.variants.set_index("variant")
    for prefix, row in (("wide", vt.iloc[-1]), ("lit", vt.loc["literal arctan"])):
        out.update({f"{prefix}_{k}": v for k, v in _stage(
            {"shoulder_mm": (row["x_mm"], row["y_mm"]), "v_max_m_s": row["v_max_m_s"]}).items()})
    return out


def comparison_table(s: ShoulderStudy):
    """The paper's long-distance optimum (sec. 3.1) beside the model's, stage by stage."""
    import pandas as pd

    p, t = paper.text(), texts(s)

    def at(v, pos):
        return f"{v} m/s at {pos} mm"

    def ours(stage):
        return at(t[f"{stage}_v"], f"({t[f'{stage}_x']}, {t[f'{stage}_y']})")

    coarse = (p["paper_long_coarse_v_max_m_s"], p["paper_long_coarse_shoulder_mm"])
    fine = (p["paper_long_fine_v_max_m_s"], p["paper_long_fine_shoulder_mm"])
    region = f"X {p['paper_good_region_x_mm']}, Y {p['paper_good_region_y_mm']} mm"
    rows = [("20 mm grid", at(*coarse), ours("coarse")),
            ("2 mm grid", at(*fine), ours("fine")),
            ("continuous refinement", "—", ours("refined")),
            (f"at the paper's optimum {fine[1]} mm", f"{fine[0]} m/s", f"{t['v_at_paper_opt']} m/s"),
            (f"at the paper's coarse best {coarse[1]} mm", f"{coarse[0]} m/s",
             f"{t['v_at_paper_coarse']} m/s"),
            (f"over the paper's good region, {region}", "best region",
             f"{t['region_lo']}–{t['region_hi']} m/s")]
    return pd.DataFrame(rows, columns=["search stage", "paper (sec. 3.1)", "this model"])


def variant_table(s: ShoulderStudy):
    """The optimum under each variant, with the page's column names."""
    cols = {**_VARIANT_COLUMNS, "v_max_at_paper_m_s":
            f"v_max at {paper.text()['paper_long_fine_shoulder_mm']} mm [m/s]"}
    return s.variants.rename(columns=cols)
