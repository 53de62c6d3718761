"""Seat maps and the best shoulder of the push-recovery model (:mod:`rcmodel.model.push.cruise`).

The same search as the paper model's (:func:`rcmodel.model.search.coarse_to_fine`: a 20 mm grid,
a 2 mm grid around its best, Nelder-Mead), inside the same box
(:data:`rcmodel.model.search.SHOULDER_BOX_MM`), on the cruising cycle's mean speed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rcmodel.chunks import map_chunks
from rcmodel.model import search
from rcmodel.model.body import kinematics
from rcmodel.model.push import cruise, stroke

#: Map columns besides the positions (fields of :class:`rcmodel.model.push.cruise.Cruise`).
MAP_FIELDS = ("v_mean_m_s", "push_frequency_hz", "relative_push_time", "contact_arc_deg",
              "catch_deg", "release_deg", "speed_min_m_s", "speed_max_m_s",
              "peak_shoulder_speed_deg_s", "peak_elbow_speed_deg_s", "force_effectiveness",
              "work_per_push_J")


def cruise_positions(setup, params, shoulder_x_m, shoulder_y_m, *, chunk=48, workers=None):
    """:class:`rcmodel.model.push.cruise.Cruise` fields at many positions, as a dict of arrays
    (positions' shape), computed in chunks on threads; 0 with reason ``seat`` where the seat
    constraint forbids the position (:func:`allowed`).

    The positions are taken in the order of their reach window's length, so that a chunk's
    arrays (padded to its longest window) carry little padding.
    """
    xs, ys = np.broadcast_arrays(np.asarray(shoulder_x_m, float), np.asarray(shoulder_y_m, float))
    shape = xs.shape
    order = np.argsort(window_nodes(setup, params, xs, ys), kind="stable")
    fx, fy = xs.reshape(-1)[order], ys.reshape(-1)[order]
    model = stroke.arm_torque_model(setup, params)

    def block(sl):
        t = stroke.terms(setup, params, fx[sl], fy[sl], torque_model=model)
        r = cruise.solve_terms(t)
        out = {k: np.asarray(getattr(r, k)).reshape(-1) for k in MAP_FIELDS}
        out["reason"] = np.asarray(r.reason).reshape(-1)
        bad = ~allowed(setup, params, fy[sl])
        for k in MAP_FIELDS:
            out[k] = np.where(bad, 0.0, out[k])
        out["reason"] = np.where(bad, "seat", out["reason"])
        return out

    parts = [p for p in map_chunks(block, fx.size, chunk, workers) if p["reason"].size]
    out = {}
    for k in (*MAP_FIELDS, "reason"):
        flat = np.concatenate([p[k] for p in parts]) if parts else np.zeros(0)
        out[k] = np.empty_like(flat)
        out[k][order] = flat
        out[k] = out[k].reshape(shape)
    return out


def window_nodes(setup, params, shoulder_x_m, shoulder_y_m):
    """Length of each position's reach window in 1 deg nodes (``PushTerms.n_nodes``, flat),
    from the kinematics at the nodes only (cheap: maps sort their positions by it)."""
    xs, ys = np.broadcast_arrays(np.asarray(shoulder_x_m, float), np.asarray(shoulder_y_m, float))
    kin = kinematics.for_setup(setup, xs.reshape(-1), ys.reshape(-1), inc_form=params.inc_form,
                               alpha_rad=stroke.FINE_ALPHA_RAD[::2],
                               shoulder_x=getattr(params, "shoulder_x", "forward"))
    return stroke.longest_window(kin.reachable)[1].astype(int)


def allowed(setup, params, shoulder_y_m):
    """Where the seat constraint (``params.seat_constraint``) lets the shoulder be.

    ``wheel_top``: Y_shoulder >= R_wheel, the shoulder no lower than the top of the rear wheel.
    An ASSUMPTION with its own switch (default ``none``): in the kneeling racing posture the trunk
    rests on the thighs, which sit on a seat cage near axle height, so a shoulder below the wheel
    top leaves no room for thighs and trunk; no measured seat or shoulder height was found. The
    evidence for it is in :mod:`rcmodel.studies.seat`.
    """
    y = np.asarray(shoulder_y_m, float)
    if getattr(params, "seat_constraint", "none") == "wheel_top":
        return y >= setup.chair.wheel_radius_m - 1e-12
    return np.ones(y.shape, bool)


@dataclass(frozen=True)
class CruiseMap:
    """Push-model results over a regular shoulder grid (x along columns, y along rows)."""

    x_mm: np.ndarray
    y_mm: np.ndarray
    values: dict   # MAP_FIELDS and "reason", each (ny, nx)

    @property
    def v_mean_m_s(self):
        return self.values["v_mean_m_s"]

    def best(self):
        """(x_mm, y_mm, v_mean_m_s) of the grid's best position."""
        j = int(np.argmax(self.v_mean_m_s))
        iy, ix = np.unravel_index(j, self.v_mean_m_s.shape)
        return float(self.x_mm[ix]), float(self.y_mm[iy]), float(self.v_mean_m_s[iy, ix])

    def to_frame(self):
        import pandas as pd

        yy, xx = np.meshgrid(self.y_mm, self.x_mm, indexing="ij")
        cols = {"x_mm": xx.ravel(), "y_mm": yy.ravel()}
        cols.update({k: np.asarray(v).ravel() for k, v in self.values.items()})
        return pd.DataFrame(cols)


def cruise_map(setup, params, x_mm, y_mm) -> CruiseMap:
    """The cruising cycle over the grid ``x_mm`` x ``y_mm`` [mm]."""
    x_mm, y_mm = np.asarray(x_mm, float), np.asarray(y_mm, float)
    yy, xx = np.meshgrid(y_mm, x_mm, indexing="ij")
    return CruiseMap(x_mm=x_mm, y_mm=y_mm,
                     values=cruise_positions(setup, params, xx / 1000, yy / 1000))


def at_edge(point_mm, box_mm=search.SHOULDER_BOX_MM, tol_mm=1e-6) -> bool:
    """True when a point lies on the edge of the search box."""
    x, y = point_mm
    return bool(min(abs(x - box_mm["x"][0]), abs(x - box_mm["x"][1]),
                    abs(y - box_mm["y"][0]), abs(y - box_mm["y"][1])) <= tol_mm)


def optimise(setup, params, *, x_mm=search.SHOULDER_BOX_MM["x"], y_mm=search.SHOULDER_BOX_MM["y"],
             steps_mm=(20.0, 2.0), refine=True) -> search.Optimum:
    """Best shoulder for the push-recovery model's mean speed: a :class:`search.Optimum` (stages
    ``{shoulder_mm, v_mean_m_s}``; ``active_constraints``: ``box`` on the search box's edge,
    ``wheel_top`` on the seat constraint).

    With ``params.seat_constraint`` on, the grids cover the admissible part of the box only.
    """
    def objective(xx_mm, yy_mm):
        return cruise_positions(setup, params, xx_mm / 1000, yy_mm / 1000)["v_mean_m_s"]

    # the search runs over the admissible part of the box (the box itself never moves)
    y_lo = y_mm[0]
    if getattr(params, "seat_constraint", "none") == "wheel_top":
        y_lo = max(y_lo, setup.chair.wheel_radius_m * 1000)
    r = search.coarse_to_fine(objective, x_mm, (y_lo, y_mm[1]), steps_mm, maximise=True,
                              refine=refine)
    box = {"x": tuple(x_mm), "y": tuple(y_mm)}

    def pack(p):
        return {"shoulder_mm": [p[0], p[1]], "v_mean_m_s": p[2]}

    best = r.refined
    edge = at_edge(best[:2], box)
    on_seat = bool(y_lo > y_mm[0] and abs(best[1] - y_lo) < 1e-6)
    active = (("box",) if edge else ()) + (("wheel_top",) if on_seat else ())
    return search.Optimum(coarse=pack(r.coarse), fine=pack(r.fine), refined=pack(r.refined),
                          box_mm={"x": list(x_mm), "y": list(y_mm)}, at_edge=edge,
                          active_constraints=active)
