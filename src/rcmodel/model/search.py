"""Position search shared by the two models: the paper's coarse-to-fine grid, then scipy.

The paper searches a 20 mm grid, then a 2 mm grid around the coarse best (sec. 3.1); we add a
continuous refinement (Nelder-Mead, kept inside the box) because a grid optimum is only as good as
its step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rcmodel import paper
from rcmodel.errors import InputError

#: Most arm-model evaluations one command may ask for: a map or the long-distance search counts
#: positions x alpha steps (about 1e6 per second on one core of the reference machine, so this is
#: about 90 s); the sprint search counts positions x torso angles x (alpha steps + cycles).
#: The long-distance models' shoulder search box [mm] (X forward, Y up from the rear axle); both
#: families search it (:func:`rcmodel.model.paper.longdist.optimise`,
#: :func:`rcmodel.model.push.seat.optimise`).
SHOULDER_BOX_MM = {"x": (-100.0, 200.0), "y": (200.0, 500.0)}
#: The sprint models' pelvis search box [mm] (X_pelvis backwards from the rear axle, Y up); see
#: :data:`rcmodel.model.paper.sprint.SEARCH_BOX_MM` for why these limits.
SPRINT_BOX_MM = {"x": (0.0, 500.0), "y": (0.0, 500.0)}

MAX_GRID_WORK = 100_000_000
MAX_SPRINT_WORK = 400_000_000


def grid_size(lo, hi, step) -> int:
    """Number of points of :func:`grid_mm` (without building the grid)."""
    if step <= 0 or hi < lo:
        raise ValueError(f"grid {lo}..{hi} step {step}: needs step > 0 and lo <= hi")
    return int(np.floor((hi - lo) / step + 1e-9)) + 1


@dataclass(frozen=True)
class SearchGrids:
    """The grids of a study's searches: shoulder and pelvis (coarse, fine) steps, the map step [mm]
    and whether a continuous refinement follows the fine grid."""

    long_steps_mm: tuple[float, float]
    sprint_steps_mm: tuple[float, float]
    map_step_mm: float
    refine: bool = True


#: The paper's grids (sec. 3.1): 20 mm then 2 mm, for both models; the good region on a 10 mm map.
PAPER_GRIDS = SearchGrids(long_steps_mm=(paper.LONG_COARSE_STEP_MM, paper.LONG_FINE_STEP_MM),
                          sprint_steps_mm=(paper.LONG_COARSE_STEP_MM, paper.LONG_FINE_STEP_MM),
                          map_step_mm=10.0)
#: The one "quick" setting (``--quick``, book pages that must stay light, tests): shoulder 20 then
#: 5 mm, pelvis 50 then 10 mm, each refined continuously, map at 20 mm. Positions come out good to
#: a few mm, enough for the studies' 20 mm tolerance on positions.
QUICK_GRIDS = SearchGrids(long_steps_mm=(20.0, 5.0), sprint_steps_mm=(50.0, 10.0), map_step_mm=20.0)


def grids(quick: bool = False) -> SearchGrids:
    """:data:`QUICK_GRIDS` if ``quick`` else :data:`PAPER_GRIDS`."""
    return QUICK_GRIDS if quick else PAPER_GRIDS


def grid_mm(lo, hi, step):
    """Grid points lo, lo + step, ... <= hi [mm] (inclusive, robust to rounding)."""
    return lo + step * np.arange(grid_size(lo, hi, step))


def search_positions(x_mm, y_mm, steps_mm) -> int:
    """Most positions :func:`coarse_to_fine` evaluates on its grids: the coarse one plus the fine one."""
    s0, s1 = steps_mm
    fine_side = int(np.floor(2 * s0 / s1 + 1e-9)) + 1
    return (grid_size(*x_mm, s0) * grid_size(*y_mm, s0)
            + min(grid_size(*x_mm, s1), fine_side) * min(grid_size(*y_mm, s1), fine_side))


def check_work(option: str, value, positions: int, per_position: int, what: str,
               limit: int = MAX_GRID_WORK) -> None:
    """Refuse a grid whose work (positions x evaluations per position) exceeds ``limit``."""
    work = positions * per_position
    if work > limit:
        raise InputError(f"{option} = {value}: {positions} positions x {per_position} ({what}) "
                         f"= {work:.3g} evaluations; allowed at most {limit:.3g} (use a coarser "
                         "step or a smaller box)")


@dataclass(frozen=True)
class SearchResult:
    """Best points [mm] and objective values of the three stages."""

    coarse: tuple[float, float, float]
    fine: tuple[float, float, float]
    refined: tuple[float, float, float]


@dataclass(frozen=True)
class Optimum:
    """Best position of each search stage, for either race model.

    ``coarse``, ``fine`` and ``refined`` are JSON-ready dicts: the position (``shoulder_mm`` for
    the long-distance model, ``pelvis_mm`` for the sprint) and the objective with its unit in the
    key (``v_max_m_s``; ``t_100m_s`` and ``t_s``). ``box_mm`` is the search box and ``at_edge``
    says whether the refined best lies on its boundary (the unconstrained optimum is then outside
    the box). ``active_constraints`` names what holds the optimum where it is: ``box`` for the
    search region's artificial edge (a finding to explain, never an answer), or the model's own
    limits (e.g. ``wheel_top``; ``torso_range`` where the push sprint's best race takes an end of
    the torso range); empty for an interior optimum. The seat search a builder sets
    (:mod:`rcmodel.model.seat`) names its physical constraints the same way.
    """

    coarse: dict
    fine: dict
    refined: dict
    box_mm: dict
    at_edge: bool
    active_constraints: tuple = ()

    def to_dict(self) -> dict:
        """JSON-ready: the refined best's keys, then ``at_edge``, ``active_constraints``,
        ``coarse``, ``fine``, ``refined`` and ``search_box_mm``."""
        out = dict(self.refined)
        out.update({"at_edge": bool(self.at_edge),
                    "active_constraints": list(self.active_constraints),
                    "coarse": self.coarse, "fine": self.fine, "refined": self.refined,
                    "search_box_mm": {k: list(v) for k, v in self.box_mm.items()}})
        return out


def optimum(result: SearchResult, pack, x_mm, y_mm, *, key: str, tol_mm: float = 1e-6) -> Optimum:
    """:class:`Optimum` of a :func:`coarse_to_fine` result; ``pack(point) -> dict`` per stage."""
    refined = pack(result.refined)
    bx, by = refined[key]
    edge = (abs(bx - x_mm[0]) < tol_mm or abs(bx - x_mm[1]) < tol_mm
            or abs(by - y_mm[0]) < tol_mm or abs(by - y_mm[1]) < tol_mm)
    return Optimum(coarse=pack(result.coarse), fine=pack(result.fine), refined=refined,
                   box_mm={"x": list(x_mm), "y": list(y_mm)}, at_edge=bool(edge),
                   active_constraints=("box",) if edge else ())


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
