"""The sprint page's questions: races at named pelvis positions, the wheelie check, longer sprints.

Each function runs :func:`rcmodel.model.paper.sprint.simulate` and returns a table or glue texts; a seat
that gives no race is reported with its one-line reason, never an exception. :func:`study`
runs the page's races; :func:`texts`, :func:`wheelies` and :func:`longer` give
what it quotes and shows.
"""

from __future__ import annotations

from dataclasses import dataclass

from rcmodel import paper
from rcmodel.inputs.config import Params, Setup, load
from rcmodel.model.paper import sprint


def race_text(setup: Setup, params: Params, pelvis_mm) -> str:
    """``"t s with v m/s at the end"`` for the race at ``pelvis_mm``, or ``"no race: why"``."""
    r = sprint.simulate(setup, params, pelvis_mm[0] / 1000, pelvis_mm[1] / 1000)
    if not r.ok:
        return f"no race: {r.message}"
    return f"{r.summary['t_100m_s']:.2f} s with {r.summary['v_max_m_s']:.2f} m/s at the end"


def wheelie_table(checks: dict):
    """One row per race (label -> :class:`rcmodel.model.body.wheelie.WheelieCheck`)."""
    import pandas as pd

    return pd.DataFrame([{"race": name, "largest cycle-mean acceleration [m/s2]": c.a_max_m_s2,
                          "in cycle": c.cycle_of_max, "critical g d / h [m/s2]": c.a_critical_m_s2,
                          "front wheel lifts": c.lifts,
                          "smallest safe centre of mass ahead of the axle [mm]": c.d_min_mm}
                         for name, c in checks.items()])


def longer_sprints(setup: Setup, params: Params, pelvis_mm, races, distances_m=(100.0, 200.0, 400.0),
                   *, sex: str = "M"):
    """Race time and final speed over each distance from one pelvis, beside the records in
    ``races`` (:func:`rcmodel.inputs.reference.race_data`) for that distance and sex."""
    import pandas as pd

    rows = []
    for dist in distances_m:
        r = sprint.simulate(setup, params, pelvis_mm[0] / 1000, pelvis_mm[1] / 1000, distance_m=dist)
        recs = races[(races["kind"] == "race_time") & (races["event_m"] == dist)
                     & (races["sex"] == sex)]
        rows.append({"distance [m]": dist, "model time [s]": r.t_s,
                     "model final speed [m/s]": r.summary.get("v_finish_m_s", float("nan")),
                     "records [s]": ", ".join(f"{v:.2f} ({c})" for v, c in
                                              zip(recs["value"], recs["class"], strict=True))})
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------------------------
# The page: one study, its texts, its tables
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class SprintStudy:
    """The races from the paper's first pelvis and from the model's optimal one, with their
    wheelie checks, the race data and the race at the paper's optimal pelvis (as text)."""

    start: sprint.SprintResult
    check_start: object            # :class:`rcmodel.model.body.wheelie.WheelieCheck`
    optimum: object                # :class:`rcmodel.model.search.Optimum`
    best: sprint.SprintResult
    check_best: object
    races: object                  # :func:`rcmodel.inputs.reference.race_data`
    at_paper_opt: str              # :func:`race_text` at the paper's optimal pelvis
    longer: object                 # :func:`longer_sprints` from the optimal pelvis

    @property
    def best_mm(self):
        return tuple(self.optimum.refined["pelvis_mm"])


def study(setup: Setup | None = None, params: Params | None = None) -> SprintStudy:
    """The sprint page's races (the paper's dataset and literature set by default)."""
    from rcmodel.inputs.reference import race_data
    from rcmodel.model.body import wheelie

    if setup is None or params is None:
        setup, params = load()
    start = sprint.simulate(setup, params, *(c / 1000 for c in paper.SPRINT_START_PELVIS_MM))
    opt = sprint.optimise(setup, params)
    px, py = opt.refined["pelvis_mm"]
    best = sprint.simulate(setup, params, px / 1000, py / 1000)
    races = race_data()
    return SprintStudy(start=start, check_start=wheelie.check_race(setup, start), optimum=opt,
                       best=best, check_best=wheelie.check_race(setup, best), races=races,
                       at_paper_opt=race_text(setup, params, paper.SPRINT_OPT_PELVIS_MM),
                       longer=longer_sprints(setup, params, (px, py), races))


def _labels(s: SprintStudy) -> dict[str, str]:
    start = paper.text()["paper_sprint_start_pelvis_mm"]
    px, py = s.best_mm
    return {"start": f"pelvis {start} mm", "best": f"optimal pelvis ({px:.0f}, {py:.0f}) mm",
            "title_start": f"Sprint from pelvis {start} mm, literature parameters",
            "title_best": f"Sprint from the optimal pelvis ({px:.0f}, {py:.0f}) mm"}


def texts(s: SprintStudy) -> dict[str, str]:
    """The glue strings of the sprint page and its figure titles."""
    px, py = s.best_mm
    st, be = s.start.summary, s.best.summary
    return {"t_start": f"{st['t_100m_s']:.2f}", "v_start": f"{st['v_max_m_s']:.2f}",
            "cycles": f"{st['cycles']}", "opt_x": f"{px:.0f}", "opt_y": f"{py:.0f}",
            "t_opt": f"{be['t_100m_s']:.2f}", "v_opt": f"{be['v_max_m_s']:.2f}",
            "edge": ("on the edge of the search box, so the unconstrained optimum lies outside it"
                     if s.optimum.at_edge else "inside the search box"),
            "at_paper_opt": s.at_paper_opt,
            **{k: v for k, v in _labels(s).items() if k.startswith("title_")}}


def wheelies(s: SprintStudy):
    """The wheelie check of both races (:func:`wheelie_table`), labelled by pelvis."""
    lab = _labels(s)
    return wheelie_table({lab["start"]: s.check_start, lab["best"]: s.check_best})


def longer(s: SprintStudy):
    """Race time and final speed over 100, 200 and 400 m beside the men's records."""
    return s.longer.rename(columns={"records [s]": "men's records [s]"})
