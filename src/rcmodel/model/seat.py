"""The seat a builder sets: hip X and Y relative to the rear axle, with the trunk angle the athlete takes.

Shared by both model families (it imports neither): the caller passes an ``objective(beta_deg, hip_x_mm,
hip_y_mm) -> values`` for one trunk angle and many hips (the family's speed or race time, with the
posture's drag area at that angle), and :func:`search` finds the best seat inside the region the rules
and the chair allow (:func:`rcmodel.model.body.posture.seat_bounds`), with the trunk angle between the
trunk lying on the thighs (:func:`rcmodel.model.body.posture.trunk_min_deg`) and upright.

Search: a map over the whole region (hip grid ``steps_mm[0]``; per hip, trunk angles at fixed offsets
above the hip's lowest trunk angle, the bound itself included), then a finer grid (``steps_mm[1]``,
1 deg) around the map's best, moved while its best lies on its own edge. The answer names its active
constraints (:data:`CONSTRAINTS`); ``box`` would mean a search edge that is no physical bound, and is
never silent. The tolerance region is the map's set of seats within 1 % and 0.5 % of the best (per
hip, the best trunk angle of the map), given per axis as the projection of that set, its edges
interpolated linearly between map points.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rcmodel.model.body import posture

#: Constraint names an answer may list (posture module docstring); ``reach``: a neighbouring seat
#: where the hand cannot hold the rim (or the push cannot beat rolling resistance); ``box``: an edge
#: of the search that is no physical bound.
CONSTRAINTS = ("trunk_on_thighs", "knee_clearance", "trunk_clearance", "head_up", "trunk_upright",
               "seat_height_rule", "cage", "axle_range", "reach", "box")
#: Trunk-angle offsets of the map above the lowest trunk angle at each hip height [deg].
MAP_OFFSETS_DEG = (0.0, 2.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 50.0, 60.0, 75.0, 90.0, 120.0,
                   150.0)
#: Tolerance levels of :attr:`SeatOptimum.within_mm`.
LEVELS = {"within_1pct_mm": 0.01, "within_0p5pct_mm": 0.005}


@dataclass(frozen=True)
class SeatOptimum:
    """The best seat: the hip [mm], the trunk angle [deg], the shoulder [mm], the objective value,
    its active constraints and the tolerance region; the map behind it (per hip, best over the trunk).

    ``held_by`` names, per coordinate (``x``, ``y``, ``trunk``), what holds it: a constraint name or
    ``interior`` (the objective's own optimum along that coordinate).
    """

    seat_mm: tuple[float, float]
    trunk_deg: float
    shoulder_mm: tuple[float, float]
    value: float
    maximise: bool
    active_constraints: tuple[str, ...]
    held_by: dict
    within_mm: dict
    bounds: dict
    map_x_mm: np.ndarray = field(repr=False)
    map_y_mm: np.ndarray = field(repr=False)
    map_values: np.ndarray = field(repr=False)
    map_trunk_deg: np.ndarray = field(repr=False)
    evaluations: int = 0


def _grid(lo, hi, step):
    n = max(2, int(np.ceil((hi - lo) / step - 1e-9)) + 1)
    return np.linspace(lo, hi, n)


class _Evaluator:
    """Calls the objective once per distinct trunk angle; remembers every point."""

    def __init__(self, objective, maximise):
        self.objective, self.maximise, self.calls, self.seen = objective, maximise, 0, {}

    def score(self, v):
        v = np.asarray(v, float)
        bad = ~np.isfinite(v) | ((v <= 0) if self.maximise else np.zeros(v.shape, bool))
        return np.where(bad, -np.inf if self.maximise else np.inf, v)

    def __call__(self, x_mm, y_mm, beta_deg):
        x_mm, y_mm, beta_deg = (np.asarray(a, float).ravel() for a in
                                np.broadcast_arrays(x_mm, y_mm, beta_deg))
        out = np.empty(x_mm.size)
        keys = np.round(beta_deg, 6)
        for b in np.unique(keys):
            sel = keys == b
            out[sel] = self.score(self.objective(float(b), x_mm[sel], y_mm[sel]))
            self.calls += int(sel.sum())
        for x, y, b, v in zip(x_mm, y_mm, keys, out, strict=True):
            self.seen[(round(float(x), 6), round(float(y), 6), float(b))] = float(v)
        return out


def _better(a, b, maximise):
    return a > b if maximise else a < b


def search(setup, objective, *, maximise: bool, steps_mm=(10.0, 2.0),
           offsets_deg=MAP_OFFSETS_DEG, fine_span=3, max_moves=15) -> SeatOptimum:
    """Best seat for ``objective`` (module docstring); ``maximise`` for speeds, not for times."""
    body = posture.body(setup)
    bounds = posture.seat_bounds(setup, body)
    (x_lo, x_hi), (y_lo, y_hi) = (np.array(bounds.x_m) * 1000, np.array(bounds.y_m) * 1000)
    top = bounds.trunk_max_deg
    ev = _Evaluator(objective, maximise)

    def beta_min(y_mm):
        return posture.trunk_min_deg(setup, body, np.asarray(y_mm, float) / 1000)

    # the map: every hip, trunk angles at offsets above its lowest angle
    xs, ys = _grid(x_lo, x_hi, steps_mm[0]), _grid(y_lo, y_hi, steps_mm[0])
    offs = np.array([o for o in offsets_deg if o >= 0])
    yy, xx, oo = np.meshgrid(ys, xs, offs, indexing="ij")
    bm = beta_min(yy)
    keep = np.isfinite(bm) & (bm <= top + 1e-9)   # a hip whose trunk cannot rise above upright: none
    bb = np.where(keep, np.minimum(bm + oo, top), np.nan)
    vals = np.full(bb.shape, -np.inf if maximise else np.inf)
    vals[keep] = ev(xx[keep], yy[keep], bb[keep])
    pick = np.argmax(vals, axis=-1) if maximise else np.argmin(vals, axis=-1)
    map_vals = np.take_along_axis(vals, pick[..., None], -1)[..., 0]
    map_beta = np.take_along_axis(bb, pick[..., None], -1)[..., 0]
    j = np.unravel_index(int(np.argmax(map_vals) if maximise else np.argmin(map_vals)), map_vals.shape)
    best = (float(xs[j[1]]), float(ys[j[0]]), float(map_beta[j]), float(map_vals[j]))

    # finer grid around the best, moved while its best sits on its own (non-physical) edge
    s1 = steps_mm[1]
    for _ in range(max_moves):
        fx = np.clip(best[0] + s1 * np.arange(-fine_span, fine_span + 1), x_lo, x_hi)
        fy = np.clip(best[1] + s1 * np.arange(-fine_span, fine_span + 1), y_lo, y_hi)
        off = best[2] - float(beta_min(best[1]))
        fo = np.maximum(off + np.arange(-fine_span, fine_span + 1), 0.0)
        fo = np.unique(np.append(fo, 0.0) if off < fine_span else fo)
        gy, gx, go = np.meshgrid(np.unique(fy), np.unique(fx), fo, indexing="ij")
        gm = beta_min(gy)
        ok = np.isfinite(gm) & (gm <= top + 1e-9)
        gb = np.where(ok, np.minimum(gm + go, top), np.nan)
        v = np.full(gb.shape, -np.inf if maximise else np.inf)
        v[ok] = ev(gx[ok], gy[ok], gb[ok])
        k = int(np.argmax(v) if maximise else np.argmin(v))
        cand = (float(gx.flat[k]), float(gy.flat[k]), float(gb.flat[k]), float(v.flat[k]))
        moved = _better(cand[3], best[3], maximise)
        if moved:
            best = cand
        on_edge = _fine_edge(best, fx, fy, fo, beta_min, x_lo, x_hi, y_lo, y_hi, top)
        if not (moved and on_edge):
            break
    edge = _fine_edge(best, fx, fy, fo, beta_min, x_lo, x_hi, y_lo, y_hi, top)
    held = _held_by(best, bounds, beta_min, top, (x_lo, x_hi, y_lo, y_hi), tol=1e-6)
    if held["trunk"] == "trunk_min":
        held["trunk"] = posture.trunk_bound_name(setup, body, best[1] / 1000)
    active = [n for n in held.values() if n != "interior"]
    if "trunk_on_thighs" in active:
        active.append("knee_clearance")
    if _next_to_infeasible(ev, best, s1, beta_min, (x_lo, x_hi, y_lo, y_hi), top):
        active.append("reach")
    if edge:
        active.append("box")
    sx, sy = posture.shoulder_m(body, best[0] / 1000, best[1] / 1000, best[2])
    within = {name: _merge(_region(xs, ys, map_vals, best[3], level, maximise),
                           _seen_region(ev.seen, best[3], level, maximise))
              for name, level in LEVELS.items()}
    return SeatOptimum(seat_mm=(best[0], best[1]), trunk_deg=best[2],
                       shoulder_mm=(1000 * float(sx), 1000 * float(sy)), value=best[3],
                       maximise=maximise, active_constraints=tuple(dict.fromkeys(active)),
                       held_by=held, within_mm=within,
                       bounds=bounds.to_dict(),
                       map_x_mm=xs, map_y_mm=ys, map_values=map_vals, map_trunk_deg=map_beta,
                       evaluations=ev.calls)


def _fine_edge(best, fx, fy, fo, beta_min, x_lo, x_hi, y_lo, y_hi, top):
    """True when the best lies on an edge of the fine grid that is no bound of the region."""
    x, y, b, _ = best
    off = b - float(beta_min(y))
    on = [(abs(x - fx.min()) < 1e-9 and x > x_lo + 1e-9), (abs(x - fx.max()) < 1e-9 and x < x_hi - 1e-9),
          (abs(y - fy.min()) < 1e-9 and y > y_lo + 1e-9), (abs(y - fy.max()) < 1e-9 and y < y_hi - 1e-9),
          (abs(off - fo.max()) < 1e-6 and b < top - 1e-9), (abs(off - fo.min()) < 1e-6 and off > 1e-6)]
    return any(on)


def _held_by(best, bounds, beta_min, top, region, tol):
    x, y, b, _ = best
    x_lo, x_hi, y_lo, y_hi = region
    held = {"x": "interior", "y": "interior", "trunk": "interior"}
    if abs(x - x_lo) < tol or abs(x - x_hi) < tol:
        held["x"] = bounds.x_names[0 if abs(x - x_lo) < tol else 1]
    if abs(y - y_lo) < tol or abs(y - y_hi) < tol:
        held["y"] = bounds.y_names[0 if abs(y - y_lo) < tol else 1]
    if abs(b - float(beta_min(y))) < tol:
        held["trunk"] = "trunk_min"
    elif abs(b - top) < tol:
        held["trunk"] = "trunk_upright"
    return held


def _next_to_infeasible(ev, best, step, beta_min, region, top):
    """True when a seat one fine step away (inside the region) has no answer (no reach, too weak)."""
    x, y, b, _ = best
    x_lo, x_hi, y_lo, y_hi = region
    off = b - float(beta_min(y))
    pts = []
    for dx, dy, db in ((step, 0, 0), (-step, 0, 0), (0, step, 0), (0, -step, 0), (0, 0, 1), (0, 0, -1)):
        nx, ny = x + dx, y + dy
        if not (x_lo - 1e-9 <= nx <= x_hi + 1e-9 and y_lo - 1e-9 <= ny <= y_hi + 1e-9):
            continue
        if off + db < 0:
            continue
        nb = float(beta_min(ny)) + off + db
        if np.isfinite(nb) and nb <= top + 1e-9 and float(beta_min(ny)) <= top + 1e-9:
            pts.append((nx, ny, nb))
    if not pts:
        return False
    x_, y_, b_ = (np.array(c) for c in zip(*pts, strict=True))
    v = ev(x_, y_, b_)
    return bool(np.any(~np.isfinite(v)))


def _region(xs, ys, values, best, level, maximise) -> dict:
    """Projection on each axis of the map's set within ``level`` of ``best``, edges interpolated."""
    limit = best * (1 - level) if maximise else best * (1 + level)
    ok = values >= limit if maximise else values <= limit
    ok &= np.isfinite(values)
    if not ok.any():
        return {"x": [None, None], "y": [None, None]}

    def edges(axis_vals, mask, vals):  # mask, vals: (n_lines, n_along)
        lo, hi = np.inf, -np.inf
        for m, v in zip(mask, vals, strict=True):
            idx = np.flatnonzero(m)
            if not idx.size:
                continue
            i0, i1 = idx[0], idx[-1]
            lo = min(lo, _cross(axis_vals, v, i0, i0 - 1, limit))
            hi = max(hi, _cross(axis_vals, v, i1, i1 + 1, limit))
        return [float(lo), float(hi)]

    return {"x": edges(xs, ok, values), "y": edges(ys, ok.T, values.T)}


def _cross(axis, v, inside, outside, limit):
    """Where the objective crosses ``limit`` between a point inside the set and its neighbour."""
    if outside < 0 or outside >= axis.size or not np.isfinite(v[outside]):
        return float(axis[inside])
    a, b = v[inside], v[outside]
    t = 0.0 if a == b else float(np.clip((a - limit) / (a - b), 0.0, 1.0))
    return float(axis[inside] + t * (axis[outside] - axis[inside]))


def _seen_region(seen: dict, best, level, maximise) -> dict:
    """Extent of the evaluated hips (best over the trunk) within ``level`` of ``best``."""
    limit = best * (1 - level) if maximise else best * (1 + level)
    per_hip = {}
    for (x, y, _), v in seen.items():
        if np.isfinite(v):
            old = per_hip.get((x, y))
            per_hip[(x, y)] = v if old is None or _better(v, old, maximise) else old
    pts = [k for k, v in per_hip.items() if (v >= limit if maximise else v <= limit)]
    if not pts:
        return {"x": [None, None], "y": [None, None]}
    x, y = np.array(pts).T
    return {"x": [float(x.min()), float(x.max())], "y": [float(y.min()), float(y.max())]}


def _merge(a: dict, b: dict) -> dict:
    out = {}
    for k in ("x", "y"):
        lo = [v for v in (a[k][0], b[k][0]) if v is not None]
        hi = [v for v in (a[k][1], b[k][1]) if v is not None]
        out[k] = [min(lo) if lo else None, max(hi) if hi else None]
    return out
