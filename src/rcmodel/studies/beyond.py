"""The book chapter "Beyond the paper: pushes and recoveries": the studies behind its figures.

Each function returns what one figure or one table of the chapter needs, so that a notebook cell
is one call here, one call into :mod:`rcmodel.figures.push` and a glue:

* :func:`one_stroke`: the push-recovery model's cruising cycle at the seat's shoulder (speed within
  the cycle) and the paper model's constant cruising speed there;
* :func:`sprint_pair`: both models' 100 m from rest at the seat's pelvis, with the race data, and
  the push-recovery sprint's per-push table (catch, release, frequency against speed);
* :func:`seat_maps`: both models' cruising-speed maps over the long-distance search box;
* :func:`texts`: the numbers the chapter quotes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rcmodel.inputs.reference import race_data
from rcmodel.model.paper import longdist, sprint
from rcmodel.model.push import cruise
from rcmodel.model.push import seat as push_seat
from rcmodel.model.push import sprint as push_sprint
from rcmodel.model.search import grid_mm
from rcmodel.studies import push_validation


def _load(setup, params):
    from rcmodel.inputs.config import load

    return load() if setup is None or params is None else (setup, params)


def one_stroke(setup=None, params=None) -> dict:
    """The cruising cycle at ``seat.shoulder_mm``: its trace, its summary, the paper's v_max."""
    setup, params = _load(setup, params)
    x, y = (v / 1000 for v in setup.seat.shoulder_mm)
    cr = cruise.cruise(setup, params, x, y, trace=True)
    v_paper = float(longdist.max_speed(setup, params, x, y).v_max_m_s)
    return {"trace": cr.trace, "summary": cr.at(), "v_paper_m_s": v_paper,
            "shoulder_mm": list(setup.seat.shoulder_mm)}


@dataclass(frozen=True)
class SprintPair:
    """Both models' race from rest at one pelvis, the race data and the measured cycle data."""

    cycle: push_sprint.PushSprintResult
    paper: sprint.SprintResult
    races: object
    measured: object


def sprint_pair(setup=None, params=None, pelvis_mm=None, distance_m=100.0) -> SprintPair:
    """Both sprints from rest at ``pelvis_mm`` over ``distance_m``.

    ``pelvis_mm``: (x, y) [mm], None for the seat's, or ``"paper_best"`` for the paper sprint
    model's optimal pelvis (:func:`rcmodel.model.paper.sprint.optimise`, the paper's search box).
    """
    setup, params = _load(setup, params)
    if isinstance(pelvis_mm, str):
        if pelvis_mm != "paper_best":
            raise ValueError(f"pelvis_mm = {pelvis_mm!r}: allowed (x, y), None or 'paper_best'")
        pelvis_mm = sprint.optimise(setup, params, distance_m=distance_m).refined["pelvis_mm"]
    x, y = (v / 1000 for v in (pelvis_mm or setup.seat.pelvis_mm))
    return SprintPair(cycle=push_sprint.simulate(setup, params, x, y, distance_m),
                      paper=sprint.simulate(setup, params, x, y, distance_m),
                      races=race_data(), measured=push_validation.propulsion_cycle())


@dataclass(frozen=True)
class SeatMaps:
    """Both models' cruising speed over the shoulder grid, and each map's best point [mm]."""

    paper: longdist.SpeedMap
    cycle: push_seat.CruiseMap
    paper_best_mm: tuple
    push_best_mm: tuple
    paper_edge: bool
    push_edge: bool


def seat_maps(setup=None, params=None, step_mm=25.0) -> SeatMaps:
    """Both maps over :data:`rcmodel.model.paper.longdist.SEARCH_BOX_MM` at ``step_mm``."""
    setup, params = _load(setup, params)
    box = longdist.SEARCH_BOX_MM
    xs, ys = grid_mm(*box["x"], step_mm), grid_mm(*box["y"], step_mm)
    pm = longdist.speed_map(setup, params, xs, ys)
    cm = push_seat.cruise_map(setup, params, xs, ys)
    pb, cb = pm.best()[:2], cm.best()[:2]

    def edge(p):
        return bool(p[0] in box["x"] or p[1] in box["y"])

    return SeatMaps(paper=pm, cycle=cm, paper_best_mm=pb, push_best_mm=cb,
                    paper_edge=edge(pb), push_edge=edge(cb))


def texts(cycle: dict, pair: SprintPair, maps: SeatMaps) -> dict:
    """The glue strings of the chapter (numbers rounded as the text quotes them)."""
    s = cycle["summary"]
    cs = pair.cycle.summary if pair.cycle.ok else {}
    ps = pair.paper.summary if pair.paper.ok else {}
    pushes = pair.cycle.pushes

    def where(p, e):
        return f"({p[0]:.0f}, {p[1]:.0f}) mm" + (", on the edge of the box" if e else
                                                   ", inside the box")

    out = {
        "cyc_v_mean": f"{s['v_mean_m_s']:.2f}", "cyc_v_min": f"{s['speed_min_m_s']:.2f}",
        "cyc_v_max": f"{s['speed_max_m_s']:.2f}",
        "cyc_dv_pct": f"{(s['speed_max_m_s'] - s['speed_min_m_s']) / s['v_mean_m_s']:.1%}",
        "cyc_freq": f"{s['push_frequency_hz']:.1f}", "cyc_rel": f"{s['relative_push_time']:.0%}",
        "cyc_arc": f"{s['contact_arc_deg']:.0f}", "cyc_push_ms": f"{s['push_time_s'] * 1e3:.0f}",
        "cyc_rec_ms": f"{s['recovery_time_s'] * 1e3:.0f}",
        "cyc_eff": f"{s['force_effectiveness']:.2f}",
        "paper_v": f"{cycle['v_paper_m_s']:.2f}",
        "seat_shoulder": f"({cycle['shoulder_mm'][0]:.0f}, {cycle['shoulder_mm'][1]:.0f}) mm",
        "sprint_pelvis": f"({pair.cycle.pelvis_mm[0]:.0f}, {pair.cycle.pelvis_mm[1]:.0f}) mm",
        "sprint_cyc_t": f"{cs.get('t_s', np.inf):.2f}", "sprint_paper_t": f"{ps.get('t_s', np.inf):.2f}",
        "sprint_cyc_pushes": f"{cs.get('cycles', 0)}", "sprint_paper_cycles": f"{ps.get('cycles', 0)}",
        "sprint_cyc_freq": f"{cs.get('push_frequency_hz', np.nan):.1f}",
        "sprint_cyc_freq_last": f"{cs.get('push_frequency_last_hz', np.nan):.1f}",
        "sprint_cyc_v_end": f"{cs.get('v_finish_m_s', np.nan):.2f}",
        "sprint_first_arc": f"{pushes['contact_arc_deg'].iloc[0]:.0f}" if len(pushes) else "—",
        "sprint_last_arc": f"{cs.get('contact_arc_last_deg', np.nan):.0f}",
        "map_paper_best": where(maps.paper_best_mm, maps.paper_edge),
        "map_cycle_best": where(maps.push_best_mm, maps.push_edge),
        "map_paper_v": f"{np.nanmax(maps.paper.v_max_m_s):.2f}",
        "map_cycle_v": f"{np.nanmax(maps.cycle.v_mean_m_s):.2f}",
    }
    return out
