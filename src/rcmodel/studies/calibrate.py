"""Calibration against the paper's reported numbers, and the reproduction table.

The paper reports results but not the numbers behind them (no torques, no resistance values, no
masses). The ``literature`` parameter set fills every gap from the literature; the ``calibrated``
set fits a few named unknowns to named target numbers of the paper with
``scipy.optimize.least_squares`` (bounded, relative residuals) and records the targets, the fitted
values, the residuals and the command in ``data/parameters/calibrated.yaml``.

Unknowns are dotted names: athlete-file fields (``athlete.strength_scale``,
``environment.drag_area_m2``, ``environment.rolling_coefficient``, ...) become ``overrides`` of the
parameter set; ``velocity_scale`` is the parameter set's own factor on every joint speed inside the
velocity factor (equivalently, omega_max / velocity_scale).
"""

from __future__ import annotations

import dataclasses
import shlex
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from rcmodel import io, paper
from rcmodel.errors import InputError
from rcmodel.inputs.config import PARAMETERS_DIR, Params, Setup
from rcmodel.model import search
from rcmodel.model.body import kinematics
from rcmodel.model.paper import longdist, sprint
from rcmodel.studies.unknowns import get_value

#: The paper's results keyed like :func:`model_numbers` (values from :mod:`rcmodel.paper`).
PAPER = {k: v[0] for k, v in paper.RESULTS.items()}


def _mm_to_m(position_mm):
    return position_mm[0] / 1000, position_mm[1] / 1000


def _v_at_paper_optimum(setup, params):
    return float(longdist.max_speed(setup, params, *_mm_to_m(paper.LONG_FINE_SHOULDER_MM)).v_max_m_s)


def _sprint_summary(setup, params, pelvis_mm):
    """t_100m_s and v_max_m_s of the race at a pelvis [mm] (inf and NaN when there is none)."""
    res = sprint.simulate(setup, params, pelvis_mm[0] / 1000, pelvis_mm[1] / 1000)
    return {"t_100m_s": res.t_s, "v_max_m_s": res.v_max_m_s}


def _sprint_t_start(setup, params):
    return float(_sprint_summary(setup, params, paper.SPRINT_START_PELVIS_MM)["t_100m_s"])


def _sprint_t_optimum(setup, params):
    return float(sprint.optimise(setup, params).refined["t_100m_s"])


@dataclass(frozen=True)
class Target:
    """A number of the paper the model is asked to reproduce, within ``tolerance`` (relative)."""

    name: str
    paper: float
    unit: str
    compute: Callable
    description: str
    tolerance: float = 0.02


TARGETS = {
    "v_max_at_80_332": Target("v_max_at_80_332", paper.LONG_FINE_V_MAX_M_S, "m/s",
                              _v_at_paper_optimum,
                              "long-distance v_max at the paper's optimum shoulder "
                              f"{paper.text()['paper_long_fine_shoulder_mm']} mm"),
    "t_100m_at_100_50": Target("t_100m_at_100_50", paper.SPRINT_START_T_100M_S, "s",
                               _sprint_t_start, "sprint 100 m time at the paper's first pelvis "
                               f"{paper.text()['paper_sprint_start_pelvis_mm']} mm"),
    "t_100m_at_optimum": Target("t_100m_at_optimum", paper.SPRINT_OPT_T_100M_S, "s",
                                _sprint_t_optimum,
                                "sprint 100 m time at the model's own optimum pelvis", 0.03),
}

#: Unknowns that may be fitted, with their bounds. The bounds are deliberately wider than the
#: literature ranges (strength factor 0.6-1.2, C_dA 0.155-0.33 m^2, mu 0.005-0.012; literature.md
#: sec. 1, 3, 4) so that a fit that needs implausible values shows it instead of hiding it at a
#: literature bound; the book flags fitted values outside the literature ranges.
UNKNOWNS = {
    "athlete.strength_scale": (0.3, 3.0),
    "velocity_scale": (0.3, 3.0),
    "environment.drag_area_m2": (0.10, 0.60),
    "environment.rolling_coefficient": (0.002, 0.03),
}

DEFAULT_TARGETS = ("v_max_at_80_332", "t_100m_at_100_50", "t_100m_at_optimum")
DEFAULT_UNKNOWNS = ("athlete.strength_scale", "velocity_scale", "environment.drag_area_m2",
                    "environment.rolling_coefficient")


def with_values(params: Params, names, values) -> Params:
    """A parameter set with the unknowns ``names`` set to ``values``."""
    overrides = dict(params.overrides)
    vscale = params.velocity_scale
    for n, v in zip(names, values, strict=True):
        if n == "velocity_scale":
            vscale = float(v)
        else:
            overrides[n] = float(v)
    return dataclasses.replace(params, overrides=overrides, velocity_scale=vscale)


@dataclass(frozen=True)
class Calibration:
    params: Params
    fitted: dict
    residuals: dict
    targets: dict
    success: bool
    message: str


class _Within(Exception):
    """Raised inside the residual function when every target is within its stop tolerance."""

    def __init__(self, x):
        self.x = x


def fit(setup: Setup, params: Params, *, targets=DEFAULT_TARGETS, unknowns=DEFAULT_UNKNOWNS,
        specs: dict | None = None,
        command: str | None = None, progress: bool = False, stop_within: float | None = 0.8
        ) -> Calibration:
    """Fit ``unknowns`` so that the model hits ``targets`` (relative least squares, bounded).

    Starts from the literature values of the unknowns; residual i = model_i / paper_i - 1.
    With 4 unknowns and 3 targets the problem is underdetermined and the least-squares path
    drifts along a valley (lower drag traded for other parameters) long after the targets are
    met; ``stop_within`` ends the fit at the first evaluated point where every residual is within
    ``stop_within`` x the target's tolerance (``None``: run least squares to convergence).
    """
    from scipy.optimize import least_squares

    table = {**TARGETS, **(specs or {})}   # specs: Target objects replacing TARGETS by name
    for t in targets:
        if t not in table:
            raise InputError(f"--targets {t}: unknown target; allowed {', '.join(TARGETS)}")
    for u in unknowns:
        if u not in UNKNOWNS:
            raise InputError(f"--unknowns {u}: unknown; allowed {', '.join(UNKNOWNS)}")
    base = params
    x0 = np.array([get_value(base.apply(setup), base, u) for u in unknowns])
    lo = np.array([UNKNOWNS[u][0] for u in unknowns])
    hi = np.array([UNKNOWNS[u][1] for u in unknowns])
    x0 = np.clip(x0, lo, hi)

    def residuals(x):
        p = with_values(base, unknowns, x)
        s = p.apply(setup)
        r = np.array([table[t].compute(s, p) / table[t].paper - 1 for t in targets])
        if progress:
            print("calibrate: " + ", ".join(f"{u}={v:.5g}" for u, v in zip(unknowns, x, strict=True))
                  + " -> residuals " + ", ".join(f"{v:+.4f}" for v in r), file=sys.stderr)
        if stop_within is not None and all(
                abs(ri) <= stop_within * table[t].tolerance for ri, t in zip(r, targets, strict=True)):
            raise _Within(np.array(x, dtype=float))
        return r

    try:
        r = least_squares(residuals, x0, bounds=(lo, hi), x_scale=np.maximum(np.abs(x0), 1e-3),
                          diff_step=1e-3, xtol=1e-6, ftol=1e-8, max_nfev=60)
        x_best, success, message = r.x, bool(r.success), str(r.message)
    except _Within as stop:
        x_best, success = stop.x, True
        message = f"stopped: every target within {stop_within:g} x its tolerance"
    fitted = {u: float(v) for u, v in zip(unknowns, x_best, strict=True)}
    p = with_values(base, unknowns, x_best)
    s = p.apply(setup)
    values = {t: float(table[t].compute(s, p)) for t in targets}
    res = {t: values[t] / table[t].paper - 1 for t in targets}
    provenance = {
        "fitted_to": {t: {"paper": table[t].paper, "unit": table[t].unit,
                          "model": round(values[t], 6), "relative_residual": round(res[t], 6),
                          "what": table[t].description} for t in targets},
        "fitted": {u: round(v, 6) for u, v in fitted.items()},
        "starting_values": {u: round(float(v), 6) for u, v in zip(unknowns, x0, strict=True)},
        "bounds": {u: list(UNKNOWNS[u]) for u in unknowns},
        "method": ("scipy.optimize.least_squares (trf, bounded), relative residuals; "
                   + message),
        "tolerances": {t: table[t].tolerance for t in targets},
        "command": command or "rcmodel calibrate",
        "athlete": setup.name,
        "base_params": base.name,
    }
    out = dataclasses.replace(
        p, name="calibrated",
        description=(f"{base.name} set with {', '.join(unknowns)} fitted to the paper's "
                     f"{', '.join(targets)}"),
        overrides={k: round(v, 6) if isinstance(v, float) else v for k, v in p.overrides.items()},
        velocity_scale=round(p.velocity_scale, 6), provenance=provenance)
    return Calibration(params=out, fitted=fitted, residuals=res, targets=values,
                       success=success, message=message)


def write(cal: Calibration, path: Path = PARAMETERS_DIR / "calibrated.yaml") -> Path:
    """Write the calibrated parameter set atomically (YAML, with provenance)."""
    header = ("# Written by `rcmodel calibrate` (rcmodel.studies.calibrate.fit): do not edit by hand.\n"
              "# provenance holds the targets, the fitted values, the residuals and the command.\n")
    text = header + yaml.safe_dump(cal.params.to_dict(), sort_keys=False, allow_unicode=True)
    io.write_atomic(path, text)
    return Path(path)


def command_line(argv=None) -> str:
    """The command that made a calibration, for its provenance (no machine paths)."""
    args = sys.argv[1:] if argv is None else argv
    return "rcmodel " + " ".join(shlex.quote(a) for a in args)


# --------------------------------------------------------------------------------------------
# Reproduction table
# --------------------------------------------------------------------------------------------

def good_region(speed_map, fraction=0.99):
    """Bounding box [mm] of the positions within ``fraction`` of the map's best v_max.

    The paper's "optimal position between X 0-90 mm and Y 300-400 mm" gives no criterion; 1 %
    below the best is ours (documented in the book).
    """
    v = speed_map.v_max_m_s
    mask = v >= fraction * v.max()
    yy, xx = np.meshgrid(speed_map.y_mm, speed_map.x_mm, indexing="ij")
    return (float(xx[mask].min()), float(xx[mask].max()), float(yy[mask].min()),
            float(yy[mask].max()))


def model_numbers(setup: Setup, params: Params, *, sprint_model=True,
                  long_steps_mm=search.PAPER_GRIDS.long_steps_mm,
                  sprint_steps_mm=search.PAPER_GRIDS.sprint_steps_mm,
                  map_step_mm=search.PAPER_GRIDS.map_step_mm) -> dict:
    """Every number of the paper's results, computed by the model under one parameter set.

    The searches use the paper's 20 mm then 2 mm grids by default; the good region comes from a
    ``map_step_mm`` map of the long-distance search box.
    """
    s = params.apply(setup)
    out = {}
    opt = longdist.optimise(s, params, steps_mm=long_steps_mm)
    out["long_coarse_v_max_m_s"] = opt.coarse["v_max_m_s"]
    out["long_coarse_x_mm"], out["long_coarse_y_mm"] = opt.coarse["shoulder_mm"]
    out["long_fine_v_max_m_s"] = opt.fine["v_max_m_s"]
    out["long_fine_x_mm"], out["long_fine_y_mm"] = opt.fine["shoulder_mm"]
    out["long_v_max_at_paper_optimum_m_s"] = _v_at_paper_optimum(s, params)
    box = longdist.SEARCH_BOX_MM
    m = longdist.speed_map(s, params, search.grid_mm(*box["x"], map_step_mm),
                           search.grid_mm(*box["y"], map_step_mm))
    box = good_region(m)
    out["good_region_x_min_mm"], out["good_region_x_max_mm"] = box[0], box[1]
    out["good_region_y_min_mm"], out["good_region_y_max_mm"] = box[2], box[3]
    k = kinematics.for_setup(s, *_mm_to_m(paper.LONG_FINE_SHOULDER_MM), inc_form=params.inc_form,
                             shoulder_x=params.shoulder_x)
    out["contact_start_deg"], out["contact_end_deg"] = kinematics.contact_window_deg(
        k.reachable, params.alpha_label)
    if sprint_model:
        start = _sprint_summary(s, params, paper.SPRINT_START_PELVIS_MM)
        out["sprint_start_t_100m_s"] = float(start["t_100m_s"])
        out["sprint_start_v_max_m_s"] = float(start["v_max_m_s"])
        sopt = sprint.optimise(s, params, steps_mm=sprint_steps_mm)
        out["sprint_opt_t_100m_s"] = float(sopt.refined["t_100m_s"])
        best = _sprint_summary(s, params, sopt.refined["pelvis_mm"])
        out["sprint_opt_v_max_m_s"] = float(best["v_max_m_s"])
        out["sprint_opt_x_mm"], out["sprint_opt_y_mm"] = (float(v) for v in
                                                          sopt.refined["pelvis_mm"])
        at = _sprint_summary(s, params, paper.SPRINT_OPT_PELVIS_MM)
        out["sprint_t_100m_at_paper_optimum_s"] = float(at["t_100m_s"])
    return out


#: Row order and labels of the reproduction table: key, label, unit, paper key.
_SHOULDER = paper.text()["paper_long_fine_shoulder_mm"]
_START = paper.text()["paper_sprint_start_pelvis_mm"]
ROWS = [
    ("long_coarse_v_max_m_s", "long-distance: coarse (20 mm) best v_max", "m/s"),
    ("long_coarse_x_mm", "long-distance: coarse best shoulder X", "mm"),
    ("long_coarse_y_mm", "long-distance: coarse best shoulder Y", "mm"),
    ("long_fine_v_max_m_s", "long-distance: fine (2 mm) best v_max", "m/s"),
    ("long_fine_x_mm", "long-distance: optimal shoulder X", "mm"),
    ("long_fine_y_mm", "long-distance: optimal shoulder Y", "mm"),
    ("long_v_max_at_paper_optimum_m_s", f"long-distance: v_max at the paper's shoulder {_SHOULDER}",
     "m/s"),
    ("good_region_x_min_mm", "good region: X from", "mm"),
    ("good_region_x_max_mm", "good region: X to", "mm"),
    ("good_region_y_min_mm", "good region: Y from", "mm"),
    ("good_region_y_max_mm", "good region: Y to", "mm"),
    ("contact_start_deg", f"contact at {_SHOULDER}: from alpha", "deg"),
    ("contact_end_deg", f"contact at {_SHOULDER}: to alpha", "deg"),
    ("sprint_start_t_100m_s", f"sprint: 100 m time at pelvis {_START}", "s"),
    ("sprint_start_v_max_m_s", f"sprint: v_max at pelvis {_START}", "m/s"),
    ("sprint_opt_t_100m_s", "sprint: 100 m time at the optimum pelvis", "s"),
    ("sprint_opt_v_max_m_s", "sprint: v_max at the optimum pelvis", "m/s"),
    ("sprint_opt_x_mm", "sprint: optimal pelvis X", "mm"),
    ("sprint_opt_y_mm", "sprint: optimal pelvis Y", "mm"),
    ("sprint_t_100m_at_paper_optimum_s",
     f"sprint: 100 m time at the paper's pelvis {paper.text()['paper_sprint_opt_pelvis_mm']}", "s"),
]

def reproduction_table(setup: Setup | None = None, param_sets=("literature", "calibrated"), *,
                       sprint_model=True):
    """The paper's numbers beside the model's under each parameter set, with relative errors.

    Returns a DataFrame with columns quantity, unit, paper, and per set ``<set>`` and
    ``<set>_rel_error`` (model / paper - 1; empty where the paper value is 0).
    """
    import pandas as pd

    setup = setup if setup is not None else Setup.from_yaml()
    table = pd.DataFrame({"key": [r[0] for r in ROWS], "quantity": [r[1] for r in ROWS],
                          "unit": [r[2] for r in ROWS]})
    table["paper"] = [PAPER[k] for k in table["key"]]
    for name in param_sets:
        try:
            params = Params.load(name)
        except InputError:
            continue
        nums = model_numbers(setup, params, sprint_model=sprint_model)
        table[name] = [nums.get(k, np.nan) for k in table["key"]]
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = table[name] / table["paper"] - 1
        table[f"{name}_rel_error"] = np.where(table["paper"] != 0, rel, np.nan)
    return table


# --------------------------------------------------------------------------------------------
# Checks of the paper's internal consistency (the book's discrepancy section)
# --------------------------------------------------------------------------------------------

def largest_rise_within(speed_map, radius_mm=20.0) -> float:
    """Largest v_max gain [m/s] between two grid points at most ``radius_mm`` apart.

    The paper's coarse 20 mm grid gave 8.33 m/s at (100, 350) mm, and the 2 mm grid 8.88 m/s at
    (80, 332) mm, 27 mm away: a 0.55 m/s rise. On a smooth landscape the rise within one coarse
    step bounds what refining the grid can add.
    """
    v = speed_map.v_max_m_s
    dx = float(np.diff(speed_map.x_mm[:2])[0]) if speed_map.x_mm.size > 1 else radius_mm
    dy = float(np.diff(speed_map.y_mm[:2])[0]) if speed_map.y_mm.size > 1 else radius_mm
    best = 0.0
    nx, ny = int(radius_mm // dx), int(radius_mm // dy)
    for i in range(-ny, ny + 1):
        for j in range(-nx, nx + 1):
            if (i * dy) ** 2 + (j * dx) ** 2 > radius_mm ** 2 or (i == 0 and j == 0):
                continue
            a = v[max(i, 0):v.shape[0] + min(i, 0), max(j, 0):v.shape[1] + min(j, 0)]
            b = v[max(-i, 0):v.shape[0] + min(-i, 0), max(-j, 0):v.shape[1] + min(-j, 0)]
            best = max(best, float(np.max(a - b)))
    return best


def shoulder_height_range_mm(setup, pelvis_mm) -> tuple[float, float]:
    """Shoulder height above the axle [mm] over the torso range, for a pelvis position (Annex)."""
    lo, hi = np.deg2rad(setup.limits.torso_deg)
    _, y = kinematics.shoulder_from_pelvis(pelvis_mm[0] / 1000, pelvis_mm[1] / 1000,
                                           np.array([lo, hi]), setup.athlete.torso_length_m)
    return float(y.min() * 1000), float(y.max() * 1000)
