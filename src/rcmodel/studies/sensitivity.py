"""Sensitivity: one-at-a-time +-20 % on every parameter, and a Monte-Carlo band on the sprint.

Outputs are the long-distance v_max at the seat's shoulder and the sprint 100 m time at the
seat's pelvis (the paper's (80, 332) and (100, 50) mm for the paper's dataset). A +-20 % value
outside an athlete-file field's allowed range (e.g. a 840 mm wheel, above the 700 mm of the rules)
is clipped to the range and flagged.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from rcmodel.inputs.config import Params, Setup
from rcmodel.model.paper import longdist
from rcmodel.studies.unknowns import get_value, value_range

#: Parameters varied one at a time (dotted athlete-file fields, or ``velocity_scale``).
PARAMETERS = (
    "athlete.strength_scale", "velocity_scale", "athlete.body_mass_kg", "athlete.height_m",
    "chair.mass_kg", "environment.drag_area_m2", "environment.rolling_coefficient",
    "athlete.arm_length_mm", "athlete.forearm_length_mm", "athlete.torso_length_mm",
    "chair.pushrim_diameter_mm", "chair.wheel_diameter_mm",
)

#: Literature spreads for the Monte-Carlo band (literature.md): name -> (low, high) uniform,
#: or ("normal", mean, sd).
SPREADS = {
    "environment.rolling_coefficient": (0.005, 0.012),      # sec. 3 proposal range
    "environment.drag_area_m2": (0.155, 0.33),              # sec. 4b wind tunnel range
    "athlete.strength_scale": (0.6, 1.2),                   # proposal: strength factor sweep
    "athlete.body_mass_kg": ("normal", 60.3, 4.6),          # Chinese elite racers, sec. 5c
    "chair.mass_kg": (8.0, 10.0),                           # sec. 6 (unverified)
}


def _with(setup, params, name, value):
    if name == "velocity_scale":
        return setup, dataclasses.replace(params, velocity_scale=float(value))
    return setup.replace(**{name: float(value)}), params


def outputs(setup: Setup, params: Params, *, sprint_model=True) -> dict:
    """v_max at the seat's shoulder [m/s] and t_100m at the seat's pelvis [s]."""
    sx, sy = (v / 1000 for v in setup.seat.shoulder_mm)
    out = {"v_max_m_s": float(longdist.max_speed(setup, params, sx, sy).v_max_m_s)}
    if sprint_model:
        from rcmodel.model.paper import sprint

        px, py = (v / 1000 for v in setup.seat.pelvis_mm)
        out["t_100m_s"] = sprint.simulate(setup, params, px, py).t_s   # inf: no race
    return out


def one_at_a_time(setup: Setup | None = None, params: Params | None = None, *, step=0.2,
                  names=PARAMETERS, sprint_model=True):
    """Table of outputs at -step and +step on each parameter (tornado-chart data)."""
    import pandas as pd

    setup = setup if setup is not None else Setup.from_yaml()
    params = params if params is not None else Params.load()
    setup = params.apply(setup)
    base = outputs(setup, params, sprint_model=sprint_model)
    rows = []
    for name in names:
        v0 = get_value(setup, params, name)
        lo, hi = value_range(name)
        row = {"parameter": name, "value": v0}
        for sign, tag in ((-1, "low"), (+1, "high")):
            v = float(np.clip(v0 * (1 + sign * step), lo, hi))
            s, p = _with(setup, params, name, v)
            res = outputs(s, p, sprint_model=sprint_model)
            row[f"{tag}_value"] = v
            row[f"{tag}_clipped"] = not np.isclose(v, v0 * (1 + sign * step))
            for k, val in res.items():
                row[f"{k}_{tag}"] = val
        rows.append(row)
    df = pd.DataFrame(rows)
    for k, val in base.items():
        df[f"{k}_base"] = val
    return df


def monte_carlo_speed_curves(setup: Setup | None = None, params: Params | None = None, *, n=60,
                             seed=1, time_grid_s=None):
    """Speed against time for ``n`` draws of :data:`SPREADS`; returns (time_s, curves (n, t))."""
    from rcmodel.model.paper import sprint

    setup = setup if setup is not None else Setup.from_yaml()
    params = params if params is not None else Params.load()
    setup = params.apply(setup)
    rng = np.random.default_rng(seed)
    px, py = (v / 1000 for v in setup.seat.pelvis_mm)
    t_grid = np.linspace(0, 30, 121) if time_grid_s is None else np.asarray(time_grid_s)
    curves = []
    for _ in range(n):
        changes = {}
        for name, spec in SPREADS.items():
            if spec[0] == "normal":
                value = rng.normal(spec[1], spec[2])
            else:
                value = rng.uniform(spec[0], spec[1])
            lo, hi = value_range(name)
            changes[name] = float(np.clip(value, lo, hi))
        res = sprint.simulate(setup.replace(**changes), params, px, py)
        if not res.ok:                # no race for this draw: no curve
            curves.append(np.full(t_grid.shape, np.nan))
            continue
        curves.append(np.interp(t_grid, res.table["t_s"], res.table["v_m_s"], right=np.nan))
    return t_grid, np.array(curves)


def effects(oat, output: str):
    """Largest change of ``output`` [its unit] for -step or +step, per parameter (a Series)."""
    base = oat[f"{output}_base"]
    eff = np.maximum(abs(oat[f"{output}_low"] - base), abs(oat[f"{output}_high"] - base))
    return eff.set_axis(oat["parameter"])


def summary_text(oat) -> dict[str, str]:
    """Glue texts of the tornado charts: the parameter with the largest effect on each output,
    that effect, and the rank of ``velocity_scale`` among the v_max effects."""
    out = {"n_params": f"{len(oat)}"}
    for key, output in (("v", "v_max_m_s"), ("t", "t_100m_s")):
        eff = effects(oat, output)
        out[f"top_{key}"] = str(eff.idxmax())
        out[f"top_{key}_eff"] = f"{eff.max():.2f}"
    eff_v = effects(oat, "v_max_m_s")
    out["vs_rank"] = f"{int((eff_v > eff_v['velocity_scale']).sum()) + 1}"
    return out
