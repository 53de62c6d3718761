"""Grids of model runs behind the book's kernel-free sliders (:mod:`rcmodel.figures.interactive`).

Each ``*_grid`` function runs the model once per slider position while the page is executed; the
figure builders then only draw the stored curves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rcmodel import paper
from rcmodel.model.body import kinematics, resistance
from rcmodel.model.paper import cycle, longdist, sprint

#: The paper's optimal cruising speed (sec. 3.1), the default speed of the energy curves [m/s].
PAPER_SPEED_M_S = paper.LONG_FINE_V_MAX_M_S


@dataclass(frozen=True)
class ShoulderHeightGrid:
    """Cumulative cycle energy over alpha at a fixed shoulder X for a series of heights Y."""

    x_mm: float
    y_mm: np.ndarray             # (m,)
    speed_m_s: float
    alpha_deg: np.ndarray        # (n,)
    cumulative_J: np.ndarray     # (m, n)
    energy_J: np.ndarray         # (m,) W at speed_m_s
    energy_needed_J: float       # E_n at speed_m_s
    v_max_m_s: np.ndarray        # (m,)
    reason: np.ndarray           # (m,)
    contact_deg: list            # m lists of [start, end] runs


#: Default shoulder heights of :func:`shoulder_height_grid`: 250 to 450 mm in 10 mm steps.
SHOULDER_Y_MM = tuple(range(250, 451, 10))
#: Default pelvis X of :func:`pelvis_grid`: 0 to 500 mm in 25 mm steps (at Y = 50 mm).
PELVIS_X_MM = tuple(range(0, 501, 25))


def shoulder_height_grid(setup, params, *, x_mm=paper.LONG_FINE_SHOULDER_MM[0],
                         y_mm=SHOULDER_Y_MM, speed_m_s=PAPER_SPEED_M_S) -> ShoulderHeightGrid:
    """Run the long-distance model at shoulder (``x_mm``, each of ``y_mm``) [mm].

    The curves are W accumulated over alpha at ``speed_m_s`` (default the paper's v_max, as in
    its Fig. 4); ``v_max_m_s`` is each height's own cruising speed.
    """
    y_mm = np.asarray(y_mm, float)
    xs = np.full(y_mm.shape, float(x_mm)) / 1000.0
    ys = y_mm / 1000.0
    t = cycle.terms(setup, params, xs, ys)
    step = cycle.step_energy(t, float(speed_m_s))
    cum = cycle.cumulative_energy(step)
    res = longdist.max_speed(setup, params, xs, ys)
    runs = [kinematics.contact_runs(kinematics.ALPHA_DEG, t.reach[i]) for i in range(y_mm.size)]
    return ShoulderHeightGrid(
        x_mm=float(x_mm), y_mm=y_mm, speed_m_s=float(speed_m_s),
        alpha_deg=kinematics.ALPHA_DEG.copy(), cumulative_J=cum, energy_J=cum[:, -1],
        energy_needed_J=float(resistance.energy_needed(setup, float(speed_m_s))),
        v_max_m_s=res.v_max_m_s, reason=res.reason, contact_deg=runs)


@dataclass(frozen=True)
class PelvisGrid:
    """Sprint races (speed against time) over a series of pelvis positions."""

    pelvis_mm: np.ndarray        # (m, 2)
    distance_m: float
    t_s: list                    # m arrays: speed-profile breakpoints [s] (empty: no race)
    v_m_s: list                  # m arrays [m/s]
    t_race_s: np.ndarray         # (m,) race time, inf where no race
    v_max_m_s: np.ndarray        # (m,) NaN where no race
    message: list                # m strings ('' when the race ran)
    torso_rule: str


def pelvis_grid(setup, params, *, x_mm=PELVIS_X_MM, y_mm=paper.SPRINT_START_PELVIS_MM[1],
                distance_m=paper.RACE_DISTANCE_M, torso_rule=None) -> PelvisGrid:
    """Run :func:`rcmodel.model.paper.sprint.simulate` at pelvis (each x_mm, each y_mm) [mm] (broadcast)."""
    xs, ys = np.broadcast_arrays(np.asarray(x_mm, float).ravel(), np.asarray(y_mm, float).ravel())
    ts, vs, tr, vm, msg = [], [], [], [], []
    rule = torso_rule or params.torso_rule
    for x, y in zip(xs, ys, strict=True):
        res = sprint.simulate(setup, params, x / 1000.0, y / 1000.0, distance_m, torso_rule=rule)
        if not res.ok:
            ts.append(np.empty(0))
            vs.append(np.empty(0))
            tr.append(np.inf)
            vm.append(np.nan)
            msg.append(res.message)
            continue
        trace = res.trace()
        ts.append(trace["t_s"].to_numpy(float))
        vs.append(trace["v_m_s"].to_numpy(float))
        tr.append(float(res.summary["t_s"]))
        vm.append(float(res.summary["v_max_m_s"]))
        msg.append("")
    return PelvisGrid(pelvis_mm=np.column_stack([xs, ys]), distance_m=float(distance_m), t_s=ts,
                      v_m_s=vs, t_race_s=np.asarray(tr), v_max_m_s=np.asarray(vm), message=msg,
                      torso_rule=rule)
