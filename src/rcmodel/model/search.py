"""Position search shared by the two models: the paper's coarse-to-fine grid, then scipy.

The paper searches a 20 mm grid, then a 2 mm grid around the coarse best (sec. 3.1); we add a
continuous refinement (Nelder-Mead, kept inside the box) because a grid optimum is only as good as
its step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def grid_mm(lo, hi, step):
    """Grid points lo, lo + step, ... <= hi [mm] (inclusive, robust to rounding)."""
    if step <= 0 or hi < lo:
        raise ValueError(f"grid {lo}..{hi} step {step}: needs step > 0 and lo <= hi")
    n = int(np.floor((hi - lo) / step + 1e-9)) + 1
    return lo + step * np.arange(n)


@dataclass(frozen=True)
class SearchResult:
    """Best points [mm] and objective values of the three stages."""

    coarse: tuple[float, float, float]
    fine: tuple[float, float, float]
    refined: tuple[float, float, float]


def _best(values, xs, ys, maximise):
    v = np.where(np.isfinite(values), values, -np.inf if maximise else np.inf)
    j = int(np.argmax(v) if maximise else np.argmin(v))
    iy, ix = np.unravel_index(j, v.shape)
    return float(xs[ix]), float(ys[iy]), float(values[iy, ix])


def coarse_to_fine(objective, x_mm, y_mm, steps_mm=(20.0, 2.0), *, maximise=True,
                   refine=True) -> SearchResult:
    """Optimise ``objective(X_mm, Y_mm) -> array`` (vectorised over a grid) inside a box.

    Parameters
    ----------
    objective : callable
        Takes two broadcast arrays of positions [mm] (rows = y, columns = x) and returns the
        objective at each.
    x_mm, y_mm : (float, float)
        The search box [mm].
    steps_mm : (float, float)
        Coarse step, then fine step over +-1 coarse step around the coarse best.
    maximise : bool
        Maximise (v_max) or minimise (t_100m).
    refine : bool
        Nelder-Mead from the fine best; its result replaces the fine best only if it is better.
    """
    from scipy.optimize import minimize

    s0, s1 = steps_mm
    xs, ys = grid_mm(*x_mm, s0), grid_mm(*y_mm, s0)
    yy, xx = np.meshgrid(ys, xs, indexing="ij")
    coarse = _best(np.asarray(objective(xx, yy), float), xs, ys, maximise)
    fx = grid_mm(max(x_mm[0], coarse[0] - s0), min(x_mm[1], coarse[0] + s0), s1)
    fy = grid_mm(max(y_mm[0], coarse[1] - s0), min(y_mm[1], coarse[1] + s0), s1)
    yy, xx = np.meshgrid(fy, fx, indexing="ij")
    fine = _best(np.asarray(objective(xx, yy), float), fx, fy, maximise)
    refined = fine
    if refine:
        sign = -1.0 if maximise else 1.0

        def f(p):
            x, y = np.clip(p[0], *x_mm), np.clip(p[1], *y_mm)
            val = float(np.asarray(objective(np.array([[x]]), np.array([[y]])), float)[0, 0])
            return sign * val if np.isfinite(val) else np.inf

        r = minimize(f, [fine[0], fine[1]], method="Nelder-Mead",
                     options={"xatol": 0.01, "fatol": 1e-10, "maxiter": 400,
                              "initial_simplex": [[fine[0], fine[1]], [fine[0] + s1, fine[1]],
                                                  [fine[0], fine[1] + s1]]})
        value = sign * float(r.fun)
        if np.isfinite(value) and (value > fine[2] if maximise else value < fine[2]):
            refined = (float(np.clip(r.x[0], *x_mm)), float(np.clip(r.x[1], *y_mm)), value)
    return SearchResult(coarse=coarse, fine=fine, refined=refined)
