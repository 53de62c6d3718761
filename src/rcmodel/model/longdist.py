"""Long-distance model: the highest speed a fixed shoulder can hold (paper sec. 2.1 and 3.1, Fig. 3).

For a shoulder position, v_max is the speed at which one push cycle supplies exactly what resistance
takes, W(v) = E_n(v). W falls with v (every velocity factor falls) and E_n = e0 + e2 v^2 rises, so
the root is unique when W(0) > E_n(0).

Two solvers:

``exact`` (default)
    safeguarded Newton on g(v) = W(v) - E_n(v), vectorised over positions: the bracket
    [0, v_hi], v_hi = sqrt((W(0) - e0) / e2) (E_n(v_hi) = W(0) >= W(v_hi)), shrinks every step and a
    Newton step that leaves it is replaced by bisection. W and dW/dv come out of one pass over the
    precomputed terms (:func:`rcmodel.model.cycle.work_and_slope`); converged positions drop out.
``incremental``
    the paper's algorithm: start at rest and raise v by ``step_m_s`` while W(v) > E_n(v); the
    answer is the first speed where W <= E_n, so the root lies within one step below it.

A position where the hand cannot hold the rim gives 0 m/s with reason ``no_reach``; one where the
isometric push cannot beat rolling resistance gives 0 m/s with reason ``too_weak``. Never NaN.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rcmodel.chunks import map_chunks
from rcmodel.model import cycle, kinematics, search, strength
from rcmodel.model.resistance import energy_needed_coefficients
from rcmodel.model.search import grid_mm  # noqa: F401  (re-exported: longdist.grid_mm)

REASONS = {"": "ok", "no_reach": "the hand cannot hold the rim at any alpha",
           "too_weak": "the isometric push cannot overcome rolling resistance"}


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


def solve_terms(t: cycle.CycleTerms, e0: float, e2: float, *, tol_m_s=1e-9, max_iter=100):
    """Exact v_max for precomputed terms (all positions of ``t``); returns (v, reason)."""
    shape = t.shape
    if not t.model.separable:
        return _solve_generic(t, e0, e2, tol_m_s=tol_m_s)
    flat = t.take(slice(None))
    amp, spv, vb, vc = flat.amp, flat.speed_per_v, flat.vf_b, flat.vf_c
    w0 = amp.sum(axis=(-1, -2), dtype=float)
    reason = _reasons(t, w0.reshape(shape), e0)
    v = np.zeros(w0.shape)
    ok = (reason.reshape(-1) == "")
    if e2 <= 0:
        # no speed-dependent loss: W alone decides; W = e0 somewhere below the fastest zero of f
        wmax = strength.omega_max(vb, vc)
        with np.errstate(divide="ignore", invalid="ignore"):
            hi_all = np.where(amp > 0, wmax / np.maximum(spv, 1e-30), 0).max(axis=(-1, -2))
    else:
        hi_all = np.sqrt(np.maximum(w0 - e0, 0) / e2)
    # float32 terms cannot resolve W below ~1e-6 relative: do not ask for more than that
    tol_m_s = max(tol_m_s, 50 * float(np.finfo(amp.dtype).eps) * float(hi_all.max(initial=1)))
    pos = np.flatnonzero(ok)
    rows = flat if pos.size == ok.size else flat.take(pos)
    hi = hi_all[pos].astype(float)
    # a cheap first guess from every 6th alpha step (weights x 6), then Newton on all 360 steps
    guess = _newton(_Subsampled(rows, 6), np.zeros(pos.size), hi, 0.5 * hi, e0, e2,
                    tol_m_s=1e-3, max_iter=max_iter)
    v[pos] = _newton(rows, np.zeros(pos.size), hi, guess, e0, e2, tol_m_s=tol_m_s,
                     max_iter=max_iter)
    return v.reshape(shape), reason


class _Subsampled:
    """Every ``k``-th alpha step of separable terms, weighted by ``k`` (a first guess for Newton)."""

    def __init__(self, rows: cycle.CycleTerms, k: int):
        bs, cs, slope = rows.solver_coefficients()
        self.amp = np.ascontiguousarray(rows.amp[:, ::k]) * k
        self._coef = (np.ascontiguousarray(bs[:, ::k]), np.ascontiguousarray(cs[:, ::k]),
                      np.ascontiguousarray(slope[:, ::k]) * k)

    def solver_coefficients(self):
        return self._coef

    def take(self, mask):
        out = object.__new__(_Subsampled)
        out.amp = self.amp[mask]
        out._coef = tuple(a[mask] for a in self._coef)
        return out


def _newton(rows, lo, hi, x, e0, e2, *, tol_m_s, max_iter):
    """Safeguarded Newton on W(v) - E_n(v) = 0 for each row, inside the brackets [lo, hi].

    A step that leaves the bracket is replaced by bisection; the bracket shrinks with every
    evaluation; rows that have converged are dropped once they are the majority.
    """
    out = np.array(x, dtype=float)
    pos = np.arange(out.size)
    x = out.copy()
    lo, hi = lo.astype(float), hi.astype(float)
    live = np.ones(pos.size, bool)
    for _ in range(max_iter):
        if not live.any():
            break
        w, dw = cycle.work_and_slope(rows, x)
        g = w - (e0 + e2 * x * x)
        dg = dw - 2 * e2 * x
        lo = np.where(live & (g > 0), x, lo)
        hi = np.where(live & (g <= 0), x, hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_new = x - g / dg
        bad = ~((x_new > lo) & (x_new < hi))
        x_new = np.where(bad, 0.5 * (lo + hi), x_new)
        done = live & ((np.abs(x_new - x) <= tol_m_s) | (hi - lo <= tol_m_s))
        out[pos[done]] = x_new[done]
        live &= ~done
        x = np.where(live, x_new, x)
        if 0 < live.sum() < 0.5 * live.size:   # drop converged rows once they are the majority
            rows, pos, lo, hi, x = rows.take(live), pos[live], lo[live], hi[live], x[live]
            live = np.ones(pos.size, bool)
    out[pos[live]] = x[live]
    return out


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


def max_speed(setup, params, shoulder_x_m, shoulder_y_m, *, method="exact", step_m_s=0.01,
              dtype=np.float64, chunk=512, workers=None) -> SpeedResult:
    """v_max [m/s] at shoulder position(s) [m] (broadcast, any shape), with reason codes.

    Parameters
    ----------
    setup, params : Setup, Params
        Athlete file and parameter set (:func:`rcmodel.inputs.config.load`).
    shoulder_x_m, shoulder_y_m : array_like
        Shoulder centre relative to the rear-wheel centre [m].
    method : {"exact", "incremental"}
        See the module docstring; ``step_m_s`` is the incremental method's speed step.
    dtype : numpy dtype
        ``np.float32`` for large maps (v within ~1e-4 m/s of float64).
    chunk, workers : int
        Positions per block and threads (NumPy releases the GIL); defaults use every core.
    """
    xs, ys = np.broadcast_arrays(np.asarray(shoulder_x_m, float), np.asarray(shoulder_y_m, float))
    shape = xs.shape
    xs, ys = xs.reshape(-1), ys.reshape(-1)
    e0, e2 = energy_needed_coefficients(setup)
    model = strength.for_setup(setup, params)

    def block(sl):
        t = cycle.terms(setup, params, xs[sl], ys[sl], dtype=dtype, torque_model=model)
        if method == "exact":
            return solve_terms(t, e0, e2)
        if method == "incremental":
            return _incremental(t, e0, e2, step_m_s)
        raise ValueError(f"method = {method!r}: allowed 'exact' or 'incremental'")

    parts = map_chunks(block, xs.size, chunk, workers)
    v = np.concatenate([p[0].reshape(-1) for p in parts]).reshape(shape)
    reason = np.concatenate([p[1].reshape(-1) for p in parts]).reshape(shape)
    return SpeedResult(v_max_m_s=v, reason=reason)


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

    def to_frame(self):
        import pandas as pd

        yy, xx = np.meshgrid(self.y_mm, self.x_mm, indexing="ij")
        return pd.DataFrame({"x_mm": xx.ravel(), "y_mm": yy.ravel(),
                             "v_max_m_s": self.v_max_m_s.ravel(),
                             "energy_J": self.energy_J.ravel(), "reason": self.reason.ravel()})


def speed_map(setup, params, x_mm, y_mm, *, speed_m_s=None, dtype=np.float64) -> SpeedMap:
    """v_max over the grid ``x_mm`` x ``y_mm`` [mm], and the cycle energy W at ``speed_m_s``.

    ``speed_m_s`` defaults to 8.88 m/s, the paper's optimal cruising speed (sec. 3.1), so the energy
    map shows what each position delivers at the speed the paper found.
    """
    x_mm, y_mm = np.asarray(x_mm, float), np.asarray(y_mm, float)
    yy, xx = np.meshgrid(y_mm, x_mm, indexing="ij")
    res = max_speed(setup, params, xx / 1000, yy / 1000, dtype=dtype)
    speed = 8.88 if speed_m_s is None else float(speed_m_s)
    energy = energy_map(setup, params, xx / 1000, yy / 1000, speed, dtype=dtype)
    return SpeedMap(x_mm=x_mm, y_mm=y_mm, v_max_m_s=res.v_max_m_s, energy_J=energy,
                    reason=res.reason, speed_m_s=speed)


def energy_map(setup, params, shoulder_x_m, shoulder_y_m, speed_m_s, *, dtype=np.float64,
               chunk=1024):
    """W(speed) at each shoulder position [J] (the paper's Fig. 3 quantity)."""
    xs, ys = np.broadcast_arrays(np.asarray(shoulder_x_m, float), np.asarray(shoulder_y_m, float))
    model = strength.for_setup(setup, params)
    flat_x, flat_y = xs.reshape(-1), ys.reshape(-1)
    out = np.empty(flat_x.size)
    for i in range(0, flat_x.size, chunk):
        t = cycle.terms(setup, params, flat_x[i:i + chunk], flat_y[i:i + chunk], dtype=dtype,
                        torque_model=model)
        out[i:i + chunk] = cycle.work(t, speed_m_s)
    return out.reshape(xs.shape)


@dataclass(frozen=True)
class Optimum:
    """Best shoulder of each search stage: ``{"shoulder_mm": [x, y], "v_max_m_s": v}``."""

    coarse: dict
    fine: dict
    refined: dict


#: Search box of :func:`optimise` [mm]: the benchmark map's box, which holds the paper's optimum,
#: coarse best and good region.
SEARCH_BOX_MM = {"x": (-100.0, 200.0), "y": (200.0, 500.0)}


def optimise(setup, params, *, x_mm=SEARCH_BOX_MM["x"], y_mm=SEARCH_BOX_MM["y"],
             steps_mm=(20.0, 2.0), refine=True) -> Optimum:
    """The paper's coarse-to-fine search of the shoulder, then a continuous refinement.

    See :func:`rcmodel.model.search.coarse_to_fine`.
    """
    def objective(xx_mm, yy_mm):
        return max_speed(setup, params, xx_mm / 1000, yy_mm / 1000).v_max_m_s

    r = search.coarse_to_fine(objective, x_mm, y_mm, steps_mm, maximise=True, refine=refine)

    def pack(p):
        return {"shoulder_mm": [p[0], p[1]], "v_max_m_s": p[2]}

    return Optimum(coarse=pack(r.coarse), fine=pack(r.fine), refined=pack(r.refined))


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
