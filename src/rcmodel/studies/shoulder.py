"""Where to put the shoulder: the long-distance optimum beside the paper's (the Fig. 3 page).

The map and the coarse-to-fine search are :func:`rcmodel.model.paper.longdist.speed_map` and
:func:`rcmodel.model.paper.longdist.optimise`; this module asks the page's questions of them: the
speed at the paper's positions (:func:`at_paper_positions`), a cut along X with the contact arc
(:func:`line_along_x`) and where the optimum goes under the variants of
:mod:`rcmodel.studies.variants` and a wider box (:func:`optimum_under_variants`).
"""

from __future__ import annotations

import numpy as np

from rcmodel import paper
from rcmodel.inputs.config import Params, Setup
from rcmodel.model.body import kinematics
from rcmodel.model.paper import longdist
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
