"""One athlete, both race models: everything an athlete report shows, as one JSON-ready dict.

:func:`athlete_result` runs the long-distance search of the shoulder and the sprint search of the
pelvis for one validated athlete file and a parameter set, and returns the numbers (no figures, no
text). The batch (``rcmodel sweep``) computes it once per athlete, outside the report's kernel,
and hands it to the report notebook, which shows it; the grids of a parameter sweep
(:mod:`rcmodel.studies.grid`) call it once per point.
"""

from __future__ import annotations

from pathlib import Path

from rcmodel import __version__
from rcmodel.errors import InputError, one_line
from rcmodel.inputs.config import Params, Setup
from rcmodel.io import canonical
from rcmodel.model import search
from rcmodel.model.body import resistance, wheelie
from rcmodel.model.paper import longdist, sprint
from rcmodel.model.push import cruise
from rcmodel.model.push import seat as push_seat
from rcmodel.model.push import sprint as push_sprint
from rcmodel.studies import seat_answer

#: Long-distance search: the paper's grids (:data:`rcmodel.model.search.PAPER_GRIDS`) and a
#: continuous refinement; ``quick`` is a coarser preview than ``search.QUICK_GRIDS`` (50 mm then
#: 10 mm, no refinement), so that a quick report stays a few seconds (tests, previews).
LONG_STEPS_MM = {False: search.PAPER_GRIDS.long_steps_mm, True: (50.0, 10.0)}
#: Sprint pelvis search: the paper's grids and a refinement; ``quick``: 100 mm then 25 mm.
SPRINT_STEPS_MM = {False: search.PAPER_GRIDS.sprint_steps_mm, True: (100.0, 25.0)}
#: Push-recovery model's shoulder search (:func:`rcmodel.model.push.seat.optimise`): as the paper's.
PUSH_STEPS_MM = LONG_STEPS_MM
#: Which race models a result holds (``rcmodel sweep --model``); ``both`` is the default.
MODELS = ("paper", "push", "both")
#: Keys of the push-recovery sprint kept in a result (:func:`rcmodel.model.push.sprint.simulate`).
PUSH_SPRINT_KEYS = ("pelvis_mm", "t_100m_s", "v_finish_m_s", "v_max_m_s", "pushes",
                     "push_frequency_hz", "beta_deg_range")


def models_of(result: dict) -> tuple[str, ...]:
    """The race models a result holds: ``("paper",)``, ``("push",)`` or ``("paper", "push")``."""
    return tuple(m for m, key in (("paper", "long"), ("push", "push")) if key in result)


def athlete_result(setup: Setup, params: Params, *, quick: bool = False,
                   model: str = "both") -> dict:
    """Everything one report shows, as a JSON-ready dict.

    Parameters
    ----------
    setup, params : Setup, Params
        The athlete file (parameter-set overrides applied) and the parameter set.
    quick : bool
        Coarse search grids (:data:`LONG_STEPS_MM`, :data:`SPRINT_STEPS_MM`), for tests and previews.
    model : {"both", "paper", "push"}
        The paper's models (keys ``long`` and ``sprint``), the push-recovery model (key
        ``cycle``, :func:`push_result`), or both.

    Returns
    -------
    dict
        ``athlete`` (name, file name, source), ``setup`` (the validated athlete file), ``params``,
        ``options``; ``long`` -- the long-distance model at the seat's shoulder (``seat``), the
        coarse/fine/refined search (``optimum``) and the full result at the best shoulder
        (``best``); ``sprint`` -- see :func:`sprint_result`; ``cycle`` -- see
        :func:`push_result`. Floats rounded by :func:`rcmodel.io.canonical`; no machine paths.
        With ``model="paper"`` exactly the result of the paper's models alone (no new key).
    """
    if model not in MODELS:
        raise InputError(f"--model = {str(model)[:40]!r}: allowed {', '.join(MODELS)}")
    steps = LONG_STEPS_MM[bool(quick)]
    result = {
        "athlete": {"name": setup.name, "source": setup.source,
                    "file": Path(setup.path).name if setup.path else None},
        "setup": setup_dict(setup),
        "params": params_summary(params),
        "options": {"quick": bool(quick), "long_steps_mm": list(steps), "refine": not quick,
                    "search_box_mm": {k: list(v) for k, v in longdist.SEARCH_BOX_MM.items()}},
    }
    if model in ("paper", "both"):
        result.update(paper_result(setup, params, quick=quick))
    if model in ("push", "both"):
        result["push"] = push_result(setup, params, quick=quick, paper=result.get("long"))
    result["rcmodel_version"] = __version__  # last, as before the push–recovery model (same bytes)
    return canonical(result)


def paper_result(setup: Setup, params: Params, *, quick: bool = False) -> dict:
    """The paper models' part of :func:`athlete_result`: ``long`` and ``sprint``."""
    steps = LONG_STEPS_MM[bool(quick)]
    sx, sy = (v / 1000.0 for v in setup.seat.shoulder_mm)
    seat = longdist.at_shoulder(setup, params, sx, sy)
    opt = longdist.optimise(setup, params, steps_mm=steps, refine=not quick)
    bx, by = (v / 1000.0 for v in opt.refined["shoulder_mm"])
    best = longdist.at_shoulder(setup, params, bx, by)
    return {"seat_answer": seat_answers(setup, params, "paper", quick=quick),
            "long": {"seat": seat, "best": best,
                     "optimum": {"coarse": opt.coarse, "fine": opt.fine, "refined": opt.refined}},
            "sprint": sprint_result(setup, params, quick=quick)}


#: Events of the posture seat search a report runs per family: the push family's sprint search
#: integrates every push (tens of seconds to minutes per athlete, issue 24), so reports leave it to
#: ``rcmodel seat --event sprint --model push``.
REPORT_SEAT_EVENTS = {"paper": ("long", "sprint"), "push": ("long",)}


def seat_answers(setup: Setup, params: Params, model: str, *, quick: bool = False) -> dict:
    """Where this athlete should sit (:func:`rcmodel.studies.seat_answer.answer`), per event of
    :data:`REPORT_SEAT_EVENTS`, with the checks against measured trunk angles."""
    out = {}
    for event in REPORT_SEAT_EVENTS[model]:
        ans = seat_answer.answer(setup, params, event, model, quick=quick, timed=False)
        out[event] = {**ans, "checks": seat_answer.checks(ans)}
    return out


def push_result(setup: Setup, params: Params, *, quick: bool = False,
                 paper: dict | None = None) -> dict:
    """The push-recovery model's part of :func:`athlete_result` (issue 13).

    ``at_shoulder``: the cruising cycle at the athlete file's shoulder (the keys of
    ``rcmodel long --model push --json``, :meth:`rcmodel.model.push.cruise.Cruise.at`);
    ``optimum``: the best shoulder for the mean speed (:func:`rcmodel.model.push.seat.optimise`,
    grids :data:`PUSH_STEPS_MM`); ``best``: the cruising cycle there; ``sprint``: the 100 m race
    from rest at the athlete file's pelvis (:data:`PUSH_SPRINT_KEYS` of
    :func:`rcmodel.model.push.sprint.simulate`, or ``{"pelvis_mm", "error"}``). The pelvis search
    of this model is not run (tens of seconds per athlete). ``paper_model`` (only beside the
    paper's ``long`` result): the paper model's push frequency at the same shoulder, one push
    per wheel revolution (v_max / (pi D_wheel), :func:`rcmodel.model.body.resistance.cycle_distance_m`),
    and whether its best shoulder lies on the search box's edge.
    """
    steps = PUSH_STEPS_MM[bool(quick)]
    sx, sy = (v / 1000.0 for v in setup.seat.shoulder_mm)
    opt = push_seat.optimise(setup, params, steps_mm=steps, refine=not quick).to_dict()
    bx, by = (v / 1000.0 for v in opt["shoulder_mm"])
    px, py = (v / 1000.0 for v in setup.seat.pelvis_mm)
    race = push_sprint.simulate(setup, params, px, py).to_dict()
    out = {
        "at_shoulder": {"shoulder_mm": list(setup.seat.shoulder_mm),
                        **cruise.cruise(setup, params, sx, sy).at()},
        "optimum": {**opt, "steps_mm": list(steps), "refine": not quick},
        "best": {"shoulder_mm": list(opt["shoulder_mm"]),
                 **cruise.cruise(setup, params, bx, by).at()},
        "sprint": race if "error" in race else {k: race[k] for k in PUSH_SPRINT_KEYS},
        "sprint_optimised": False,
        "seat_answer": seat_answers(setup, params, "push", quick=quick),
    }
    if paper is not None:
        v, best_mm = paper["seat"].get("v_max_m_s"), paper["best"].get("shoulder_mm")
        out["paper_model"] = {
            "seat_push_frequency_hz": None if v is None else v / resistance.cycle_distance_m(setup),
            "best_at_edge": None if best_mm is None else push_seat.at_edge(best_mm),
        }
    return out


def params_summary(params: Params) -> dict:
    """The parameter set as a result file shows it (no provenance, no description)."""
    out = params.to_dict()
    out.pop("provenance", None)
    out.pop("description", None)
    return out


def setup_dict(setup: Setup) -> dict:
    """The athlete file as a result file shows it: a strength table by its file name only."""
    d = setup.to_dict()
    table = d["athlete"].get("strength_table")
    if table:  # no machine paths in result files
        d["athlete"]["strength_table"] = Path(table).name
    return d


def sprint_result(setup: Setup, params: Params, *, quick: bool = False) -> dict:
    """The sprint part of :func:`athlete_result`.

    ``seat``: the 100 m race at the athlete file's ``seat.pelvis_mm``; ``optimum``: the
    coarse/fine/refined pelvis search (:func:`rcmodel.model.paper.sprint.optimise`, box and ``at_edge``);
    ``best``: the race at the refined pelvis; ``wheelie``: the wheelie check of that race (``None``
    without a race). A seat that gives no race has ``{"pelvis_mm", "error"}`` instead (one line,
    never NaN).
    """
    steps = SPRINT_STEPS_MM[bool(quick)]
    seat_race = _race(setup, params, setup.seat.pelvis_mm)
    opt = sprint.optimise(setup, params, steps_mm=steps, refine=not quick)
    best_pelvis = opt.refined["pelvis_mm"]
    best_race = _race(setup, params, best_pelvis)
    return {
        "steps_mm": list(steps), "refine": not quick,
        "seat": _race_summary(seat_race, setup.seat.pelvis_mm),
        "optimum": {"coarse": opt.coarse, "fine": opt.fine, "refined": opt.refined,
                    "search_box_mm": opt.box_mm, "at_edge": opt.at_edge},
        "best": _race_summary(best_race, best_pelvis),
        "wheelie": None if isinstance(best_race, str) else wheelie.check_race(setup, best_race).to_dict(),
    }


def _race(setup: Setup, params: Params, pelvis_mm):
    """The 100 m race at a pelvis, or the one-line reason why there is none."""
    try:
        return sprint.simulate(setup, params, pelvis_mm[0] / 1000.0, pelvis_mm[1] / 1000.0)
    except InputError as exc:
        return one_line(exc)


def _race_summary(race, pelvis_mm) -> dict:
    if isinstance(race, str):
        return {"pelvis_mm": list(pelvis_mm), "error": race}
    return race.to_dict()


def search_map(setup: Setup, params: Params, result: dict):
    """v_max over the long-distance search box at the coarse step of ``result``'s search (a figure's data)."""
    box, step = result["options"]["search_box_mm"], result["options"]["long_steps_mm"][0]
    return longdist.speed_map(setup, params, search.grid_mm(*box["x"], step),
                              search.grid_mm(*box["y"], step))
