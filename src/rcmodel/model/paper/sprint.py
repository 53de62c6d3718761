"""Sprint model: a race from rest, cycle by cycle (paper sec. 2.2 and 3.2, Fig. 5).

The trunk moves (the shoulder follows the pelvis and the torso angle beta, Annex):

.. math:: X_s = L_t \\cos\\beta - X_p,\\qquad Y_s = L_t \\sin\\beta + Y_p

and the race is a sequence of push cycles. One cycle is one wheel (and rim) revolution: the chair
travels d = pi D_wheel per cycle whatever its speed, so a race of length L has exactly
N = ceil(L / d) cycles (46 for 100 m with the paper's 700 mm wheel). The loop over cycles is
therefore bounded by construction; it can never run forever.

Energy (ARCHITECTURE.md, book methods page): the speed is constant within a cycle (paper sec. 2.2) and

.. math:: \\tfrac12 m v_{k+1}^2 = \\tfrac12 m v_k^2 + W(v_k) - E_n(v_k),\\qquad v_0 = 0,

with m = ``setup.total_mass_kg`` (athlete + chair), W the energy one push cycle gives at the speed
(:mod:`rcmodel.model.paper.cycle`) and E_n(v) = (F_rr + F_a) pi D_wheel
(:mod:`rcmodel.model.body.resistance`). Summed over the cycles, sum_k (W_k - E_n,k) = 1/2 m v_N^2 exactly.

Start rule (``params.start_rule``; the paper gives only "speed constant during one cycle"):

``static`` (default)
    the first cycle starts from rest: its energy is W(0) (the isometric push, every joint at zero
    speed; near a straight elbow the joint turns up to ~10 deg per deg of rim, so a few steps weigh
    heavily in W(0), whatever beta) and it is timed at uniform acceleration from 0 to v_1,
    t_0 = 2 d / v_1 (a cycle timed at its own constant speed v_0 = 0 would last forever). Every
    later cycle runs at its constant speed: dt_k = d / v_k, the speed stepping to v_{k+1} at the end
    of the cycle. This is the project's default, the literal reading of the paper for every cycle but the
    first.
``trapezoid``
    every cycle is timed with its mean speed, dt_k = 2 d / (v_k + v_{k+1}) (speed linear in time
    inside the cycle), the energy still taken at the cycle's starting speed v_k. Its first cycle is
    the static rule's; afterwards it is a little faster (the chair is credited with the speed it
    gains during the cycle).

Finish: inside the last cycle the speed goes linearly in time from u to w (static: u = w = v_k, or
0 -> v_1 if the race ends in the first cycle; trapezoid: u = v_k, w = v_{k+1}); with s the distance
left at the start of that cycle, v_f^2 = u^2 + (w^2 - u^2) s / d and the cycle's share of time is
2 s / (u + v_f). The finish is therefore exact in distance (the last row of the table ends at L).

Torso rule (``params.torso_rule``; the paper says only that the trunk moves at the start):

``cycle`` (default)
    one beta per cycle: the beta of the 1 deg grid inside ``limits.torso_deg`` (20, 21, ... 45 deg
    for the paper) that maximises W(v_k). Default because (i) the Annex computes the arm for one
    beta per pass, (ii) the paper's T53 athlete has no abdominal control and his back is bound to
    the chair (sec. 2.2), so the trunk can be re-set between pushes but not swung within one, and
    (iii) it is cheap and exact (see below).
``step``
    each 1 deg alpha step takes the beta that maximises that step's energy, W = sum_alpha max_beta
    Delta W(alpha, beta, v). An upper bound: the trunk may jump across its whole range between two
    neighbouring degrees of the rim. The ``beta_deg`` column is then the energy-weighted mean beta.
``fixed``
    beta = ``seat.torso_deg`` throughout (the long-distance model's fixed trunk).

Speed: the speed-independent cycle terms (kinematics, actuator, T_iso g(q)) are computed once per
(pelvis, beta) and reused for every cycle (float32 for the many-position helper, ~1e-4 s on a
100 m time). For the separable torque models every step energy Delta W(alpha, beta, v) never rises
with v (every velocity factor falls), so a value at an earlier, lower speed is an upper bound and
both torso rules search beta by branch and bound (exact; checked against brute-force searches in
the tests). ``cycle``: the (alpha, joint) entries where no row of a block does work are cropped,
W is evaluated only for the betas whose bound is not below the current best's exact W. ``step``:
only the (alpha, beta) entries that do work are packed (about a third); per (pelvis, alpha) the
previous cycle's best beta is evaluated first, then only the betas whose bound reaches it (a
quarter to a third of the entries per cycle), in float64 with the plain search's operations, so W
and beta are the same floats as evaluating every beta at every step.

A seat where the hand cannot hold the rim at any beta, where the push from rest cannot overcome
rolling resistance, or where the chair stops later, gives reason ``no_reach``, ``too_weak`` or
``stalled`` (and an infinite time) in :func:`simulate_many`; :func:`simulate` returns a result
with that ``reason`` and a one-line ``message``. These are model outcomes, not input errors.

The torso search itself (which beta each cycle takes, exactly and fast) lives in
:mod:`rcmodel.model.paper.torso_search`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rcmodel import chunks, errors
from rcmodel.errors import InputError
from rcmodel.inputs import choices
from rcmodel.model import search
from rcmodel.model.body import kinematics, strength
from rcmodel.model.body.kinematics import STEP_RAD
from rcmodel.model.body.resistance import cycle_distance_m, energy_needed_coefficients
from rcmodel.model.paper import cycle, speedroot
from rcmodel.model.paper.torso_search import BestTorsoPerCycle, BestTorsoPerStep, CycleRows
from rcmodel.model.race import MAX_DISTANCE_M, check_distance, time_key, torso_grid_deg  # noqa: F401

#: Reason codes of :class:`SprintMap` and :class:`SprintResult` (:data:`rcmodel.errors.REASONS`).
REASONS = errors.REASONS
#: Pelvis positions per kinematics sub-block (short arrays stay in cache).
TERMS_BLOCK = 8

#: Search box of :func:`optimise` [mm] (X_pelvis backwards from the rear axle, Y_pelvis up). It holds
#: the paper's first position (100, 50) and its optimum (386, 386) with >= 50 mm on every side:
#: X 0..500 (pelvis from above the axle to half a metre behind it), Y 0..500 (from axle height up;
#: note WPA's 50 cm chair-body limit, literature.md sec. 6, is 150 mm above a 350 mm axle, so the
#: paper's Y = 386 mm is a high seat). With the literature parameters the times keep falling
#: beyond X = 500 mm (the shoulder then ends behind the axle); ``Optimum.at_edge`` says so.
SEARCH_BOX_MM = search.SPRINT_BOX_MM


def cycle_count(distance_m: float, cycle_m: float) -> int:
    """Cycles started before the finish, ceil(L / d) (at least 1)."""
    return max(1, int(math.ceil(distance_m / cycle_m - 1e-9)))


def _rules(params, torso_rule, start_rule):
    torso = torso_rule or params.torso_rule
    start = start_rule or params.start_rule
    return choices.check("torso_rule", torso), choices.check("start_rule", start)


# --------------------------------------------------------------------------------------------
# The race
# --------------------------------------------------------------------------------------------

@dataclass
class _Race:
    """Per-cycle arrays of one chunk: v (P, N+1), W and beta (P, N), reason (P,)."""

    v: np.ndarray
    W: np.ndarray
    beta: np.ndarray
    reason: np.ndarray
    rows: CycleRows
    rule: object
    betas_deg: np.ndarray


def _race(setup, params, px, py, n_cycles, *, torso_rule, dtype, model, sub=TERMS_BLOCK,
          lean=False) -> _Race:
    """The race of each pelvis position, cycle by cycle, with the best torso angle per cycle.

    ``lean``: build the packed rows straight from :func:`rcmodel.model.paper.speedroot.rows` (maps:
    times only) instead of :func:`rcmodel.model.paper.cycle.terms`, whose traces a single race's step
    energies read (``rows.steps``). Only where the rows are packed (separable model, not the
    ``step`` rule).
    """
    px, py = np.asarray(px, float).reshape(-1), np.asarray(py, float).reshape(-1)
    P = px.size
    betas = (np.array([float(setup.seat.torso_deg)]) if torso_rule == "fixed"
             else torso_grid_deg(setup))
    beta_rad = np.deg2rad(betas)[None, :]
    # terms in cache-sized sub-blocks (kinematics are cheapest on short arrays), packed together
    pack = model.separable and torso_rule != "step"
    if not pack:
        sub = max(P, 1)
    parts = []
    for i in range(0, max(P, 1), sub):
        sx, sy = kinematics.shoulder_from_pelvis(px[i:i + sub, None], py[i:i + sub, None],
                                                 beta_rad, setup.athlete.torso_length_m)
        beta_rows = np.broadcast_to(beta_rad, sx.shape)
        if pack and lean:   # only the solver's coefficients (no traces)
            parts.append(speedroot.rows(setup, params, sx.reshape(-1), sy.reshape(-1),
                                        model=model, dtype=dtype, beta_rad=beta_rows.reshape(-1)))
        else:
            parts.append(cycle.terms(setup, params, sx, sy, beta_rad=beta_rows, dtype=dtype,
                                     torque_model=model))
    rows = CycleRows(parts, betas.size, pack=pack, model=model)
    rule = BestTorsoPerStep(rows, betas) if torso_rule == "step" else BestTorsoPerCycle(rows, betas)
    e0, e2 = energy_needed_coefficients(setup)
    m = setup.total_mass_kg
    v = np.zeros((P, n_cycles + 1))
    W = np.zeros((P, n_cycles))
    beta = np.full((P, n_cycles), np.nan)
    reason = np.full(P, "", dtype="<U8")
    alive = rows.reach_any.any(axis=1)
    reason[~alive] = "no_reach"
    for k in range(n_cycles):           # bounded: one pass per cycle of the race
        idx = np.flatnonzero(alive)
        if idx.size == 0:
            break
        vk = v[idx, k]
        w, b = rule(idx, vk)
        W[idx, k], beta[idx, k] = w, b
        v2 = vk * vk + 2.0 * (w - (e0 + e2 * vk * vk)) / m
        ok = v2 > 0
        v[idx[ok], k + 1] = np.sqrt(v2[ok])
        bad = idx[~ok]
        reason[bad] = "too_weak" if k == 0 else "stalled"
        alive[bad] = False
    return _Race(v=v, W=W, beta=beta, reason=reason, rows=rows, rule=rule, betas_deg=betas)


def _timing(v, reason, distance_m, cycle_m, start_rule):
    """Per-cycle end times, finish time, finish speed and v_max, vectorised over positions.

    Returns ``(t_end (P, N), t_finish (P,), v_finish (P,), v_max (P,), u (P, N), w (P, N))``
    with u, w the speeds at the start and end of each cycle's linear-in-time speed profile.
    """
    N = v.shape[1] - 1
    d = cycle_m
    u = v[:, :-1].copy()
    if start_rule == "trapezoid":
        w = v[:, 1:].copy()
    else:
        w = u.copy()
        w[:, 0] = v[:, 1]
    ok = reason == ""
    with np.errstate(divide="ignore", invalid="ignore"):
        dt = 2 * d / (u + w)                  # d / v for a constant-speed cycle
        s = distance_m - (N - 1) * d          # distance left when the last cycle starts
        uN, wN = u[:, -1], w[:, -1]
        v_f = np.sqrt(np.maximum(uN * uN + (wN * wN - uN * uN) * s / d, 0.0))
        tau = 2 * s / (uN + v_f)
    dt[:, -1] = tau
    dt[~ok] = np.inf
    t_end = np.cumsum(dt, axis=1)
    t_finish = t_end[:, -1]
    v_max = np.maximum(np.maximum(w[:, :-1].max(axis=1, initial=0.0), uN), v_f)
    v_f = np.where(ok, v_f, np.nan)
    v_max = np.where(ok, v_max, np.nan)
    return t_end, t_finish, v_f, v_max, u, w


# --------------------------------------------------------------------------------------------
# Many positions
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class SprintMap:
    """Race summaries over pelvis positions (arrays of the input's broadcast shape).

    ``t_s`` is inf and ``v_max_m_s`` NaN where ``reason`` is not '' (see :data:`REASONS`).
    """

    t_s: np.ndarray
    v_max_m_s: np.ndarray
    reason: np.ndarray
    distance_m: float
    cycles: int
    torso_rule: str
    start_rule: str
    evaluations: int = 0

    def message(self, index=()) -> str:
        return REASONS[str(self.reason[index])]


def simulate_many(setup, params, pelvis_x_m, pelvis_y_m, distance_m=100.0, *, torso_rule=None,
                  start_rule=None, dtype=np.float32, chunk=16, workers=None) -> SprintMap:
    """The race at many pelvis positions [m] (broadcast, any shape): times, v_max, reasons.

    Parameters
    ----------
    setup, params : Setup, Params
        Athlete file and parameter set (:func:`rcmodel.inputs.config.load`).
    pelvis_x_m, pelvis_y_m : array_like
        Pelvis relative to the rear-wheel centre [m] (X backwards, as in the Annex).
    distance_m : float
        Race length [m].
    torso_rule, start_rule : str, optional
        Override ``params.torso_rule`` / ``params.start_rule`` (module docstring).
    dtype : numpy dtype
        ``np.float32`` (default here, ~1e-4 s on a 100 m time) or ``np.float64``.
    chunk, workers : int
        Pelvis positions per block and threads (NumPy releases the GIL); defaults use every core.
    """
    distance_m = check_distance(distance_m)
    torso, start = _rules(params, torso_rule, start_rule)
    xs, ys = np.broadcast_arrays(np.asarray(pelvis_x_m, float), np.asarray(pelvis_y_m, float))
    shape = xs.shape
    xs, ys = xs.reshape(-1), ys.reshape(-1)
    d = cycle_distance_m(setup)
    N = cycle_count(distance_m, d)
    model = strength.for_setup(setup, params)

    def block(sl):
        if sl.stop <= sl.start:
            return np.zeros(0), np.zeros(0), np.zeros(0, dtype="<U8"), 0
        race = _race(setup, params, xs[sl], ys[sl], N, torso_rule=torso, dtype=dtype, model=model,
                     lean=True)
        _, t_fin, _, v_max, _, _ = _timing(race.v, race.reason, distance_m, d, start)
        return t_fin, v_max, race.reason, getattr(race.rule, "evaluations", 0)

    parts = chunks.map_chunks(block, xs.size, max(int(chunk), 1), workers)
    t = np.concatenate([p[0] for p in parts]).reshape(shape)
    vmax = np.concatenate([p[1] for p in parts]).reshape(shape)
    reason = np.concatenate([p[2] for p in parts]).reshape(shape)
    return SprintMap(t_s=t, v_max_m_s=vmax, reason=reason, distance_m=distance_m, cycles=N,
                     torso_rule=torso, start_rule=start,
                     evaluations=int(sum(p[3] for p in parts)))


# --------------------------------------------------------------------------------------------
# One position
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SprintResult:
    """One race: per-cycle ``table``, ``summary`` and the speed ``trace`` (see :func:`simulate`)."""

    pelvis_mm: tuple
    distance_m: float
    torso_rule: str
    start_rule: str
    mass_kg: float
    cycle_m: float
    table: object          # pandas.DataFrame, one row per cycle (empty when there is no race)
    trace_table: object    # pandas.DataFrame, speed breakpoints (t_s, distance_m, v_m_s)
    summary: dict
    #: '' for a race, else a code of :data:`REASONS` (a model outcome, not an input error).
    reason: str = ""
    #: one line saying why there is no race ('' for a race).
    message: str = ""

    @property
    def ok(self) -> bool:
        """Whether the chair finished the race (``reason == ''``)."""
        return not self.reason

    @property
    def t_s(self) -> float:
        """Race time [s]; infinite when there is no race."""
        return float(self.summary["t_s"]) if self.ok else math.inf

    @property
    def v_max_m_s(self) -> float:
        """Highest speed of the race [m/s]; NaN when there is no race."""
        return float(self.summary["v_max_m_s"]) if self.ok else math.nan

    def trace(self):
        """Speed against time and distance at the breakpoints of the model's speed profile.

        Within a cycle the speed is linear in time (constant for the static rule's cycles after
        the first); a static-rule step in speed at a cycle's end shows as two rows at one time.
        """
        return self.trace_table

    def to_dict(self) -> dict:
        """JSON-ready result (ARCHITECTURE.md): ``{"pelvis_mm", "t_100m_s", ...}`` for a race,
        ``{"pelvis_mm", "error"}`` (the one-line :attr:`message`) when there is none."""
        return dict(self.summary)


def _no_race(setup, race, where, torso, e0, px, py, distance_m, start, d) -> SprintResult:
    """The :class:`SprintResult` of a seat that gives no race, with its one-line message."""
    import pandas as pd

    reason = str(race.reason[0])
    if reason == "no_reach":
        lo, hi = setup.limits.torso_deg
        span = (f"torso angle {setup.seat.torso_deg:g} deg (seat.torso_deg)" if torso == "fixed"
                else f"any torso angle in limits.torso_deg [{lo:g}, {hi:g}] deg")
        message = (f"{where}: the hand cannot hold the rim at {span}; no propulsion, "
                   "move the pelvis closer to the wheel")
    elif reason == "too_weak":
        message = (f"{where}: the push from rest gives W(0) = {race.W[0, 0]:.3g} J per "
                   f"cycle, not more than rolling resistance's {e0:.3g} J; the chair cannot start")
    else:
        k = int(np.flatnonzero(race.v[0, 1:] == 0)[0])
        message = (f"{where}: the chair stops in cycle {k + 1}: the push gives less "
                   "than the resistance takes")
    pelvis_mm = [round(px * 1000, 6), round(py * 1000, 6)]
    return SprintResult(pelvis_mm=(px * 1000, py * 1000), distance_m=distance_m, torso_rule=torso,
                        start_rule=start, mass_kg=setup.total_mass_kg, cycle_m=d,
                        table=pd.DataFrame(),
                        trace_table=pd.DataFrame(columns=["t_s", "distance_m", "v_m_s"]),
                        summary={"pelvis_mm": pelvis_mm, "error": message}, reason=reason,
                        message=message)


def simulate(setup, params, pelvis_x_m=None, pelvis_y_m=None, distance_m=100.0, *,
             torso_rule=None, start_rule=None, dtype=np.float64) -> SprintResult:
    """The race from rest at one pelvis position [m] (default: ``seat.pelvis_mm``).

    Returns a :class:`SprintResult` whose ``table`` has one row per cycle (the last one ends at
    the finish line):

    ``cycle``
        1, 2, ... N.
    ``t_s``, ``distance_m``
        time and distance at the end of the cycle (the finish for the last row).
    ``v_m_s``
        v_k, the speed the cycle's energy is computed at (0 for the first cycle from rest).
    ``v_end_m_s``
        v_{k+1}: the speed after the cycle's energy update (for the last row, the speed the chair
        would have after completing its cycle past the line).
    ``energy_J``, ``energy_needed_J``
        W(v_k) and E_n(v_k) of the whole cycle, so that
        sum(energy_J - energy_needed_J) = 1/2 m v_end^2 of the last row.
    ``acceleration_m_s2``
        the cycle's mean acceleration, (W - E_n) / (m pi D) = (v_{k+1}^2 - v_k^2) / (2 pi D)
        (mean net force over the cycle / m; the wheelie check uses it).
    ``peak_force_N``, ``peak_acceleration_m_s2``
        the largest 1 deg step's propulsive force at the ground, max Delta W / (R_wheel Delta
        alpha), and (that force - resistance) / m: the within-push peak the cycle mean smooths.
    ``beta_deg``
        the torso angle of the cycle (``step`` rule: energy-weighted mean).
    ``cycle_fraction``
        share of the cycle inside the race (1 except the last).

    A seat that gives no race (the hand cannot hold the rim, the chair cannot start or stops) is
    a model outcome, not an input error: the result then has ``reason`` (:data:`REASONS`) and a
    one-line ``message``, an empty table and trace, and ``summary == {"pelvis_mm", "error"}``.
    Bad options (distance, rule names) raise :class:`rcmodel.errors.InputError`.
    """
    import pandas as pd

    distance_m = check_distance(distance_m)
    torso, start = _rules(params, torso_rule, start_rule)
    if pelvis_x_m is None or pelvis_y_m is None:
        pelvis_x_m, pelvis_y_m = (c / 1000.0 for c in setup.seat.pelvis_mm)
    px, py = float(pelvis_x_m), float(pelvis_y_m)
    d = cycle_distance_m(setup)
    N = cycle_count(distance_m, d)
    model = strength.for_setup(setup, params)
    race = _race(setup, params, px, py, N, torso_rule=torso, dtype=dtype, model=model)
    where = f"pelvis ({px * 1000:g}, {py * 1000:g}) mm"
    reason = str(race.reason[0])
    e0, e2 = energy_needed_coefficients(setup)
    if reason:
        return _no_race(setup, race, where, torso, e0, px, py, distance_m, start, d)
    t_end, t_fin, v_f, v_max, u, w = _timing(race.v, race.reason, distance_m, d, start)
    v = race.v[0]
    vk = v[:-1]
    W = race.W[0]
    En = e0 + e2 * vk * vk
    m = setup.total_mass_kg
    # within-push peak force: the largest 1 deg step's energy over the chair's travel in that step
    idx = np.zeros(N, dtype=np.intp)
    if torso == "step":
        steps = race.rule.steps(idx, vk)
    else:
        j = np.searchsorted(race.betas_deg, race.beta[0])
        steps = race.rows.steps(j, vk)
    peak_force = steps.max(axis=-1) / (setup.chair.wheel_radius_m * STEP_RAD)
    x_end = np.minimum((np.arange(N) + 1) * d, distance_m)
    x_end[-1] = distance_m
    frac = np.ones(N)
    frac[-1] = (distance_m - (N - 1) * d) / d
    table = pd.DataFrame({
        "cycle": np.arange(1, N + 1),
        "t_s": t_end[0],
        "distance_m": x_end,
        "v_m_s": vk,
        "v_end_m_s": v[1:],
        "energy_J": W,
        "energy_needed_J": En,
        "acceleration_m_s2": (W - En) / (m * d),
        "peak_force_N": peak_force,
        "peak_acceleration_m_s2": (peak_force - En / d) / m,
        "beta_deg": race.beta[0],
        "cycle_fraction": frac,
    })
    # speed breakpoints: start and end of each cycle's linear-in-time profile, finish last
    t_start = np.r_[0.0, t_end[0, :-1]]
    x_start = np.arange(N) * d
    tt = np.column_stack([t_start, t_end[0]]).reshape(-1)
    xx = np.column_stack([x_start, x_end]).reshape(-1)
    vv = np.column_stack([u[0], np.r_[w[0, :-1], v_f[0]]]).reshape(-1)
    trace = pd.DataFrame({"t_s": tt, "distance_m": xx, "v_m_s": vv})
    trace = trace[~trace.duplicated()].reset_index(drop=True)
    t_fin, v_max, v_fin = float(t_fin[0]), float(v_max[0]), float(v_f[0])
    summary = {
        "pelvis_mm": [round(px * 1000, 6), round(py * 1000, 6)],
        "distance_m": distance_m,
        time_key(distance_m): t_fin,
        "t_s": t_fin,
        "v_max_m_s": v_max,
        "v_finish_m_s": v_fin,
        "cycles": N,
        "cycle_m": d,
        "energy_first_cycle_J": float(W[0]),
        "beta_deg_range": [float(np.nanmin(race.beta[0])), float(np.nanmax(race.beta[0]))],
        "mass_kg": m,
        "torso_rule": torso,
        "start_rule": start,
    }
    return SprintResult(pelvis_mm=(px * 1000, py * 1000), distance_m=distance_m, torso_rule=torso,
                        start_rule=start, mass_kg=m, cycle_m=d, table=table, trace_table=trace,
                        summary=summary)


# --------------------------------------------------------------------------------------------
# Pelvis optimisation
# --------------------------------------------------------------------------------------------

def optimise(setup, params, *, x_mm=SEARCH_BOX_MM["x"], y_mm=SEARCH_BOX_MM["y"],
             steps_mm=(20.0, 2.0), distance_m=100.0, refine=True, torso_rule=None,
             start_rule=None) -> search.Optimum:
    """The paper's coarse-to-fine search of the pelvis for the shortest race time.

    A ``steps_mm[0]`` grid over the box (:data:`SEARCH_BOX_MM` by default: it contains the paper's
    first position (100, 50) and its optimum (386, 386) mm), a ``steps_mm[1]`` grid over +-1 coarse
    step around the coarse best, then Nelder-Mead from the fine best, kept inside the box
    (:func:`rcmodel.model.search.coarse_to_fine`). The grids run in float32 (:func:`simulate_many`),
    the refinement and the reported times in float64. ``at_edge`` says whether the best lies on
    the box's boundary (then the unconstrained optimum is outside it).
    """
    distance_m = check_distance(distance_m)
    for name, (a, b) in (("x_mm", x_mm), ("y_mm", y_mm)):
        if not a < b:
            raise InputError(f"{name} = {a:g} {b:g}: needs a < b")
    key = time_key(distance_m)

    def objective(xx_mm, yy_mm):
        dt = np.float64 if np.size(xx_mm) <= 4 else np.float32
        return simulate_many(setup, params, xx_mm / 1000, yy_mm / 1000, distance_m,
                             torso_rule=torso_rule, start_rule=start_rule, dtype=dt).t_s

    r = search.coarse_to_fine(objective, x_mm, y_mm, steps_mm, maximise=False, refine=refine)

    def pack(p):
        res = simulate_many(setup, params, p[0] / 1000, p[1] / 1000, distance_m,
                            torso_rule=torso_rule, start_rule=start_rule, dtype=np.float64)
        t = float(res.t_s)
        return {"pelvis_mm": [float(p[0]), float(p[1])], key: t, "t_s": t,
                "v_max_m_s": float(res.v_max_m_s)}

    return search.optimum(r, pack, x_mm, y_mm, key="pelvis_mm")
