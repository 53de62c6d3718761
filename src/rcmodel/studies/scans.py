"""Small scans the book pages show: one athlete-file field varied, the model rerun at each value.

Each scan returns a ``pandas.DataFrame`` with the unit in every column name, ready for a page's
table; the pages only format and plot them.
"""

from __future__ import annotations

import numpy as np

from rcmodel import paper
from rcmodel.inputs.config import Params, Setup
from rcmodel.model.body import kinematics
from rcmodel.model.paper import longdist


def _m(position_mm):
    return position_mm[0] / 1000.0, position_mm[1] / 1000.0


def elbow_cut_scan(setup: Setup, params: Params, cuts_deg, *,
                   shoulder_mm=paper.LONG_FINE_SHOULDER_MM, beta_deg: float | None = None):
    """Contact window and v_max at one shoulder as the lowest interior elbow angle rises.

    For each ``cut`` the athlete file's ``limits.elbow_deg`` becomes ``[cut, stated maximum]``;
    the window comes from the Annex kinematics at ``beta_deg`` (default ``seat.torso_deg``), the
    speed from :func:`rcmodel.model.paper.longdist.max_speed`. The paper's contact window
    (:data:`rcmodel.paper.CONTACT_DEG`) is what an unstated cut near 84 deg reproduces.

    Returns columns ``elbow_min_deg``, ``contact_start_deg``, ``contact_end_deg`` (first and last
    reachable alpha), ``contact_window`` (every run as text), ``contact_arc_deg`` and
    ``v_max_m_s``.
    """
    import pandas as pd

    x, y = _m(shoulder_mm)
    beta = np.deg2rad(setup.seat.torso_deg if beta_deg is None else beta_deg)
    rows = []
    for cut in cuts_deg:
        s = setup.replace(**{"limits.elbow_deg": [float(cut), setup.limits.elbow_deg[1]]})
        k = kinematics.for_setup(s, x, y, beta_rad=beta, inc_form=params.inc_form)
        runs = kinematics.contact_runs(kinematics.ALPHA_DEG, k.reachable)
        rows.append({
            "elbow_min_deg": float(cut),
            "contact_start_deg": runs[0][0] if runs else np.nan,
            "contact_end_deg": runs[-1][1] if runs else np.nan,
            "contact_window": ", ".join(f"{a:.0f}-{b:.0f}" for a, b in runs),
            "contact_arc_deg": int(k.reachable.sum()),
            "v_max_m_s": float(longdist.max_speed(s, params, x, y).v_max_m_s),
        })
    return pd.DataFrame(rows)


def torso_angle_scan(setup: Setup, betas_deg, *, shoulder_mm=paper.LONG_FINE_SHOULDER_MM,
                     inc_form: str = "atan2"):
    """Contact window at one shoulder for each torso angle (columns ``beta_deg``, ``contact_*``)."""
    import pandas as pd

    x, y = _m(shoulder_mm)
    rows = []
    for b in betas_deg:
        k = kinematics.for_setup(setup, x, y, beta_rad=np.deg2rad(b), inc_form=inc_form)
        runs = kinematics.contact_runs(kinematics.ALPHA_DEG, k.reachable)
        rows.append({"beta_deg": float(b),
                     "contact_start_deg": runs[0][0] if runs else np.nan,
                     "contact_end_deg": runs[-1][1] if runs else np.nan,
                     "contact_arc_deg": int(k.reachable.sum())})
    return pd.DataFrame(rows)


def v_max_along_x(setup: Setup, params: Params, x_mm, y_mm: float) -> np.ndarray:
    """v_max [m/s] at shoulders (each ``x_mm``, ``y_mm``) [mm] (a cut through the Fig. 3 map)."""
    x_mm = np.asarray(x_mm, float)
    return longdist.max_speed(setup, params, x_mm / 1000, np.full(x_mm.shape, y_mm / 1000)).v_max_m_s


def energy_vs_speed(setup: Setup, params: Params, speeds_m_s, *,
                    shoulder_mm=paper.LONG_FINE_SHOULDER_MM, sign_rules=("concentric", "push")):
    """W(v) for each sign rule, E_n(v), and each rule's v_max at one shoulder (the root W = E_n).

    Returns ``{"speed_m_s", "energy_needed_J", "energy_J": {rule: W(v)}, "v_max_m_s": {rule: v},
    "energy_at_v_max_J": {rule: E_n(v_max)}}``.
    """
    from rcmodel.model.body import resistance
    from rcmodel.model.paper import cycle

    x, y = _m(shoulder_mm)
    speeds = np.asarray(speeds_m_s, float)
    out = {"speed_m_s": speeds, "energy_needed_J": resistance.energy_needed(setup, speeds),
           "energy_J": {}, "v_max_m_s": {}, "energy_at_v_max_J": {}}
    for rule in sign_rules:
        p = params.replace(sign_rule=rule)
        out["energy_J"][rule] = np.asarray(cycle.work(cycle.terms(setup, p, x, y), speeds), float)
        v = float(longdist.max_speed(setup, p, x, y).v_max_m_s)
        out["v_max_m_s"][rule] = v
        out["energy_at_v_max_J"][rule] = float(resistance.energy_needed(setup, v))
    return out


def sign_rule_table(setup: Setup, params: Params, *, shoulder_mm=paper.LONG_FINE_SHOULDER_MM,
                    speeds_m_s=(5.0, paper.LONG_FINE_V_MAX_M_S), sign_rules=("concentric", "push")):
    """Per sign rule: W at each of ``speeds_m_s``, E_n at the last, v_max, the shoulder's share
    of W at v_max and the number of 1 deg steps doing work there."""
    import pandas as pd

    from rcmodel.model.paper import cycle

    x, y = _m(shoulder_mm)
    rows = []
    for rule in sign_rules:
        p = params.replace(sign_rule=rule)
        v_max = float(longdist.max_speed(setup, p, x, y).v_max_m_s)
        at = [cycle.evaluate(setup, p, x, y, v) for v in speeds_m_s]
        work = cycle.joint_work(cycle.terms(setup, p, x, y), v_max).sum(axis=0)
        row = {"sign rule": rule}
        row.update({f"W at {v:g} m/s [J]": r.energy_J for v, r in zip(speeds_m_s, at, strict=True)})
        row[f"E_n at {speeds_m_s[-1]:g} m/s [J]"] = at[-1].energy_needed_J
        row["v_max [m/s]"] = v_max
        row["shoulder share of W at v_max"] = work[0] / work.sum()
        row["steps doing work"] = int((cycle.evaluate(setup, p, x, y, v_max).step_energy_J > 0).sum())
        rows.append(row)
    return pd.DataFrame(rows)


#: Joint angles [rad] and joint speeds [rad/s] of :func:`strength_curves`.
STRENGTH_Q_RAD = np.deg2rad(np.arange(-40.0, 181.0, 2.0))
STRENGTH_W_RAD_S = np.linspace(0.0, 20.0, 101)


def strength_curves(setup: Setup, *, q_rad=STRENGTH_Q_RAD, w_rad_s=STRENGTH_W_RAD_S,
                    extra_shapes=("hill", "linear")) -> dict:
    """The Anderson torque model of the athlete over joint angle and joint speed.

    Returns ``{"q_rad", "w_rad_s", "torque_Nm": {actuator: T_iso g(q)}, "factor": {actuator:
    f(omega)}, "extra": {label: f(omega)}}``; ``extra`` holds the shoulder flexion velocity factor
    of the separable model for each shape of ``extra_shapes``.
    """
    from rcmodel.model.body import strength

    a = setup.athlete
    model = strength.anderson(a.body_mass_kg, a.height_m, a.strength_scale)
    names = [f"{j} {d}" for j, d in strength.ACTUATORS]
    out = {"q_rad": q_rad, "w_rad_s": w_rad_s,
           "torque_Nm": {n: model.angle_torque(i, q_rad) for i, n in enumerate(names)},
           "factor": {n: strength.rational_velocity_factor(w_rad_s, model.vf_b[i], model.vf_c[i])
                      for i, n in enumerate(names)},
           "extra": {}}
    for shape in extra_shapes:
        sep = strength.separable(a.body_mass_kg, a.height_m, velocity_factor=shape)
        out["extra"][f"shoulder flexion, {shape} (separable model)"] = \
            strength.rational_velocity_factor(w_rad_s, sep.vf_b[0], sep.vf_c[0])
    return out
