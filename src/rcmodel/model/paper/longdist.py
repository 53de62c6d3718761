"""Long-distance model: the highest speed a fixed shoulder can hold (paper sec. 2.1 and 3.1, Fig. 3).

For a shoulder position, v_max is the speed at which one push cycle supplies exactly what resistance
takes, W(v) = E_n(v). W falls with v (every velocity factor falls) and E_n = e0 + e2 v^2 rises, so
the root is unique when W(0) > E_n(0).

Two solvers:

``exact`` (default)
    safeguarded Newton on g(v) = W(v) - E_n(v), vectorised over positions, on the lean solver
    terms of :mod:`rcmodel.model.paper.speedroot` (float32 for maps); bisection on the full cycle terms
    for the non-separable (table, held) torque models.
``incremental``
    the paper's algorithm: start at rest and raise v by ``step_m_s`` while W(v) > E_n(v); the
    answer is the first speed where W <= E_n, so the root lies within one step below it.

``params.energy_per = "push_arc"`` charges the resistance only over the push arc (the travel while
the hand holds the rim, n of the 360 steps): W(v) = E_n(v) n / 360, solved as (360 / n) W = E_n.

A position where the hand cannot hold the rim gives 0 m/s with reason ``no_reach``; one where the
isometric push cannot beat rolling resistance gives 0 m/s with reason ``too_weak``. Never NaN.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rcmodel import errors, paper
from rcmodel.chunks import map_chunks
from rcmodel.model import search
from rcmodel.model.body import kinematics, strength
from rcmodel.model.body.resistance import energy_needed_coefficients
from rcmodel.model.paper import cycle, speedroot

#: Reason codes of :class:`SpeedResult` (those of :data:`rcmodel.errors.REASONS` that apply here).
REASONS = {k: errors.REASONS[k] for k in ("", "no_reach", "too_weak")}


@dataclass(frozen=True)
class SpeedResult:
    """v_max [m/s] and a reason code per position ('' when a speed was found)."""

    v_max_m_s: np.ndarray
    reason: np.ndarray

    def message(self, index=()) -> str:
        return REASONS[str(self.reason[index])]


def _reasons(t: cycle.CycleTerms, w0, e0):
    reach_any = t.reach.any(axis=-1)
    reason = np.full(reach_any.shape, "", dtype="<U8")
    reason[~(w0 > e0)] = "too_weak"
    reason[~reach_any] = "no_reach"
    return reason


def _solve_generic(t, e0, e2, *, tol_m_s):
    """Bisection for non-separable (table) torque models, vectorised over positions."""
    shape = t.shape
    w0 = cycle.work(t, np.zeros(shape))
    reason = _reasons(t, w0, e0)
    ok = reason == ""
    lo = np.zeros(shape)
    if e2 > 0:
        hi = np.sqrt(np.maximum(w0 - e0, 0) / e2)
    else:
        hi = np.full(shape, 100.0)
    while np.any((hi - lo)[ok] > tol_m_s):
        mid = 0.5 * (lo + hi)
        g = cycle.work(t, mid) - (e0 + e2 * mid * mid)
        lo = np.where(g > 0, mid, lo)
        hi = np.where(g > 0, hi, mid)
    return np.where(ok, 0.5 * (lo + hi), 0.0), reason


#: Positions per block of :func:`max_speed`: small inputs (searches, lines) in blocks of 256, so
#: that both threads get work; maps in blocks of 1024, which spend less of their time in the
#: solver's per-block Python steps (the 2 mm map: about 0.40 s instead of 0.55 s, a new process
#: on 2 cores, benchmarks/bench_longdist.py).
SMALL_CHUNK, MAP_CHUNK = 256, 1024


def max_speed(setup, params, shoulder_x_m, shoulder_y_m, *, method="exact", step_m_s=0.01,
              dtype=None, chunk=None, workers=None) -> SpeedResult:
    """v_max [m/s] at shoulder position(s) [m] (broadcast, any shape), with reason codes.

    Parameters
    ----------
    setup, params : Setup, Params
        Athlete file and parameter set (:func:`rcmodel.inputs.config.load`).
    shoulder_x_m, shoulder_y_m : array_like
        Shoulder centre relative to the rear-wheel centre [m].
    method : {"exact", "incremental"}
        See the module docstring; ``step_m_s`` is the incremental method's speed step.
    dtype : numpy dtype or None
        Precision of the terms; None: float32 from :data:`rcmodel.model.paper.speedroot.FLOAT32_FROM`
        positions on (v within 1e-5 m/s of float64), float64 below.
    chunk, workers : int
        Positions per block and threads (NumPy releases the GIL); defaults use every core, and
        blocks of :data:`SMALL_CHUNK` positions, :data:`MAP_CHUNK` from
        :data:`rcmodel.model.paper.speedroot.FLOAT32_FROM` positions on.
    """
    v, reason, _ = _solve(setup, params, shoulder_x_m, shoulder_y_m, method=method,
                          step_m_s=step_m_s, dtype=dtype, chunk=chunk, workers=workers)
    return SpeedResult(v_max_m_s=v, reason=reason)


def _solve(setup, params, shoulder_x_m, shoulder_y_m, *, method="exact", step_m_s=0.01,
           dtype=None, chunk=None, workers=None, speed_m_s=None):
    """(v_max, reason, W at ``speed_m_s`` or None), each of the broadcast shape, from one set of
    terms per block of positions."""
    if method not in ("exact", "incremental"):
        raise ValueError(f"method = {method!r}: allowed 'exact' or 'incremental'")
    xs, ys = np.broadcast_arrays(np.asarray(shoulder_x_m, float), np.asarray(shoulder_y_m, float))
    shape = xs.shape
    xs, ys = xs.reshape(-1), ys.reshape(-1)
    if dtype is None:
        dtype = np.float32 if xs.size >= speedroot.FLOAT32_FROM else np.float64
    if chunk is None:
        chunk = MAP_CHUNK if xs.size >= speedroot.FLOAT32_FROM else SMALL_CHUNK
    e0, e2 = energy_needed_coefficients(setup)
    model = strength.for_setup(setup, params)

    def block(sl):
        if method == "exact" and model.separable:
            r = speedroot.rows(setup, params, xs[sl], ys[sl], model=model, dtype=dtype)
            v, reason = speedroot.solve(r, e0, e2)
            return v, reason, None if speed_m_s is None else speedroot.work(r, speed_m_s)
        t = cycle.terms(setup, params, xs[sl], ys[sl], dtype=dtype, torque_model=model)
        energy = None if speed_m_s is None else cycle.work(t, speed_m_s)
        if params.energy_per == "push_arc":
            # E_n per push arc: W = E_n n/360 <=> (360/n) W = E_n, n the contact steps
            n = t.reach.sum(axis=-1)
            t = cycle.scale_work(t, np.where(n > 0, kinematics.ALPHA_DEG.size / np.maximum(n, 1), 0))
        if method == "exact":
            return (*_solve_generic(t, e0, e2, tol_m_s=1e-9), energy)
        return (*_incremental(t, e0, e2, step_m_s), energy)

    parts = map_chunks(block, xs.size, chunk, workers)

    def joined(i):
        if parts[0][i] is None:
            return None
        return np.concatenate([p[i].reshape(-1) for p in parts]).reshape(shape)

    return joined(0), joined(1), joined(2)


def _incremental(t, e0, e2, step_m_s):
    """The paper's loop, vectorised over positions: raise v while W(v) > E_n(v)."""
    shape = t.shape
    w0 = cycle.work(t, np.zeros(shape))
    reason = _reasons(t, w0, e0)
    v = np.zeros(shape)
    active = reason == ""
    n = 0
    while active.any():
        n += 1
        v = np.where(active, n * step_m_s, v)
        sel = np.flatnonzero(active.reshape(-1))
        sub_v = v.reshape(-1)[sel]
        w = cycle.work(t.take(sel), sub_v)
        still = w > e0 + e2 * sub_v * sub_v
        flat = active.reshape(-1).copy()
        flat[sel] = still
        active = flat.reshape(shape)
    return np.where(reason == "", v, 0.0), reason


@dataclass(frozen=True)
class SpeedMap:
    """v_max and W(v) over a regular shoulder grid (x along columns, y along rows)."""

    x_mm: np.ndarray
    y_mm: np.ndarray
    v_max_m_s: np.ndarray   # (ny, nx)
    energy_J: np.ndarray    # (ny, nx) W at ``speed_m_s``
    reason: np.ndarray
    speed_m_s: float

    def best(self):
        """(x_mm, y_mm, v_max_m_s) of the grid's best position (first one on ties)."""
        j = int(np.argmax(self.v_max_m_s))
        iy, ix = np.unravel_index(j, self.v_max_m_s.shape)
        return float(self.x_mm[ix]), float(self.y_mm[iy]), float(self.v_max_m_s[iy, ix])

    def to_csv(self, digits=6) -> str:
        """x_mm, y_mm, v_max_m_s, energy_J as CSV text, rounded to ``digits`` (the command line's
        table; the same text as ``to_frame()`` through pandas, without importing pandas)."""
        yy, xx = np.meshgrid(self.y_mm, self.x_mm, indexing="ij")
        cols = [np.round(np.asarray(a, float).ravel(), digits).tolist()
                for a in (xx, yy, self.v_max_m_s, self.energy_J)]
        lines = ["x_mm,y_mm,v_max_m_s,energy_J"]
        lines += [f"{a!r},{b!r},{c!r},{d!r}" for a, b, c, d in zip(*cols, strict=True)]
        return "\n".join(lines) + "\n"

    def to_frame(self):
        import pandas as pd

        yy, xx = np.meshgrid(self.y_mm, self.x_mm, indexing="ij")
        return pd.DataFrame({"x_mm": xx.ravel(), "y_mm": yy.ravel(),
                             "v_max_m_s": self.v_max_m_s.ravel(),
                             "energy_J": self.energy_J.ravel(), "reason": self.reason.ravel()})


def speed_map(setup, params, x_mm, y_mm, *, speed_m_s=None, dtype=None) -> SpeedMap:
    """v_max over the grid ``x_mm`` x ``y_mm`` [mm], and the cycle energy W at ``speed_m_s``.

    ``speed_m_s`` defaults to the paper's optimal cruising speed (sec. 3.1), so the energy
    map shows what each position delivers at the speed the paper found. Both come from one set
    of terms per block of positions (``dtype``: see :func:`max_speed`).
    """
    x_mm, y_mm = np.asarray(x_mm, float), np.asarray(y_mm, float)
    yy, xx = np.meshgrid(y_mm, x_mm, indexing="ij")
    speed = paper.LONG_FINE_V_MAX_M_S if speed_m_s is None else float(speed_m_s)
    v, reason, energy = _solve(setup, params, xx / 1000, yy / 1000, dtype=dtype, speed_m_s=speed)
    return SpeedMap(x_mm=x_mm, y_mm=y_mm, v_max_m_s=v, energy_J=energy, reason=reason,
                    speed_m_s=speed)


#: Search box of :func:`optimise` [mm]: the benchmark map's box, which holds the paper's optimum,
#: coarse best and good region.
SEARCH_BOX_MM = search.SHOULDER_BOX_MM


def optimise(setup, params, *, x_mm=SEARCH_BOX_MM["x"], y_mm=SEARCH_BOX_MM["y"],
             steps_mm=(20.0, 2.0), refine=True) -> search.Optimum:
    """The paper's coarse-to-fine search of the shoulder, then a continuous refinement.

    See :func:`rcmodel.model.search.coarse_to_fine`.
    """
    def objective(xx_mm, yy_mm):
        return max_speed(setup, params, xx_mm / 1000, yy_mm / 1000).v_max_m_s

    r = search.coarse_to_fine(objective, x_mm, y_mm, steps_mm, maximise=True, refine=refine)

    def pack(p):
        return {"shoulder_mm": [p[0], p[1]], "v_max_m_s": p[2]}

    return search.optimum(r, pack, x_mm, y_mm, key="shoulder_mm")


def at_shoulder(setup, params, shoulder_x_m, shoulder_y_m) -> dict:
    """JSON-ready result at one shoulder: v_max, W there, and the contact window."""
    res = max_speed(setup, params, shoulder_x_m, shoulder_y_m)
    v = float(res.v_max_m_s)
    r = cycle.evaluate(setup, params, shoulder_x_m, shoulder_y_m, v)
    return {
        "shoulder_mm": [round(shoulder_x_m * 1000, 6), round(shoulder_y_m * 1000, 6)],
        "v_max_m_s": v,
        "energy_J": r.energy_J,
        "energy_needed_J": r.energy_needed_J,
        "contact_deg": kinematics.contact_runs(kinematics.ALPHA_DEG, r.reachable),
        "reason": str(res.reason),
    }
