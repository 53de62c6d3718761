"""The model families, one entry each: what a family provides to the CLI, the sweep and the book.

Two families answer the same questions on the same inputs (:mod:`rcmodel.inputs.config`):

* ``paper`` -- the reproduction of Loiseau et al. (2022): one push per wheel revolution at a
  constant speed (:mod:`rcmodel.model.paper`);
* ``push`` -- the push-recovery model: pushes, recoveries and a speed that varies within each
  stroke (:mod:`rcmodel.model.push`).

Every front end (``rcmodel --model``, ``rcmodel sweep --model``, the athlete report, the widgets,
the book) looks a family up here instead of branching on its name, so that a new family is one
:class:`Family` entry in :data:`FAMILIES` plus its package under ``rcmodel/model/``
(ARCHITECTURE.md, "Where to add: a model").

The old name ``cycle`` of the push family is accepted by :func:`get` for one release, with a
one-line notice on stderr (CHANGELOG.md): "cycle" now names only the paper's quantities (the
energy of one wheel revolution, ``rcmodel cycle``).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass

from rcmodel.errors import InputError


@dataclass(frozen=True)
class Family:
    """What one model family provides (every callable takes ``(setup, params, ...)``, SI inside).

    Attributes
    ----------
    name : str
        The ``--model`` value and the key of the family's part of a result file.
    label : str
        How pages, figures and widgets name it.
    long_at : callable
        ``(setup, params, shoulder_mm) -> dict``: the long-distance answer at one shoulder (JSON
        keys of ``rcmodel long --model NAME --json``).
    long_optimise : callable
        ``(setup, params, steps_mm) -> dict``: the best shoulder (with ``shoulder_mm`` and the
        edge flag ``at_edge``).
    speed_key : str
        The long-distance speed the family reports (``v_max_m_s`` or ``v_mean_m_s``).
    map_cost : tuple
        Work per shoulder of a map, for :func:`rcmodel.model.search.check_work`.
    optimise_cost : tuple or None
        Work per shoulder of the long-distance search (``None``: bounded by the step limits).
    long_line : callable
        ``(out, optimised) -> str``: the one-line answer of ``rcmodel long`` without ``--json``.
    json_tag : dict
        Keys added to the family's JSON answers (the paper's contract has none).
    sprint_module : str
        The module holding ``simulate`` and ``optimise`` of the family's race.
    race_counter : str
        What the race counts: ``cycles`` (wheel revolutions) or ``pushes``.
    book_sections : tuple of str
        The book pages that present the family.
    """

    name: str
    label: str
    long_at: Callable
    long_optimise: Callable
    speed_key: str
    map_cost: tuple
    optimise_cost: tuple | None
    long_line: Callable
    json_tag: dict
    sprint_module: str
    race_counter: str
    book_sections: tuple


def _paper_long_at(setup, params, shoulder_mm) -> dict:
    from rcmodel.model.paper import longdist

    return longdist.at_shoulder(setup, params, shoulder_mm[0] / 1000, shoulder_mm[1] / 1000)


def _paper_long_optimise(setup, params, steps_mm) -> dict:
    from rcmodel.model.paper import longdist

    opt = longdist.optimise(setup, params, steps_mm=tuple(steps_mm))
    best = opt.refined
    out = longdist.at_shoulder(setup, params, best["shoulder_mm"][0] / 1000,
                               best["shoulder_mm"][1] / 1000)
    out.update({"coarse": opt.coarse, "fine": opt.fine, "refined": opt.refined})
    return out


def _paper_long_line(out, optimised) -> str:
    from rcmodel.errors import REASONS

    msg = f" ({REASONS[out['reason']]})" if out["reason"] else ""
    return f"v_max = {out['v_max_m_s']:.3f} m/s at shoulder {out['shoulder_mm']} mm{msg}"


def _push_long_at(setup, params, shoulder_mm) -> dict:
    from rcmodel.model.push import cruise

    x_m, y_m = (v / 1000 for v in shoulder_mm)
    return {"shoulder_mm": list(shoulder_mm), **cruise.cruise(setup, params, x_m, y_m).at()}


def _push_long_line(out, optimised) -> str:
    if optimised:
        edge = " (at the edge of the search box)" if out["at_edge"] else ""
        return f"v_mean = {out['v_mean_m_s']:.3f} m/s at shoulder {out['shoulder_mm']} mm{edge}"
    return (f"v_mean = {out['v_mean_m_s']:.3f} m/s, {out['push_frequency_hz']:.2f} Hz, push "
            f"{out['relative_push_time']:.0%} of the stroke, catch {out['catch_deg']:g} deg, "
            f"release {out['release_deg']:g} deg at shoulder {out['shoulder_mm']} mm")


def _push_long_optimise(setup, params, steps_mm) -> dict:
    from rcmodel.model.push import seat as push_seat

    out = push_seat.optimise(setup, params, steps_mm=tuple(steps_mm)).to_dict()
    out["on_seat_constraint"] = "wheel_top" in out["active_constraints"]
    return out


#: Work per position of the push family's map: ~24 speeds x 720 half-degree points.
PUSH_MAP_COST = (24 * 720, "hand-force evaluations: ~24 speeds x 720 half-degree points")
#: Work per position of the paper family's map: one energy balance per alpha step.
PAPER_MAP_COST = (360, "alpha steps")

FAMILIES: dict[str, Family] = {
    "paper": Family(
        name="paper", label="paper model", long_at=_paper_long_at,
        long_optimise=_paper_long_optimise, speed_key="v_max_m_s", map_cost=PAPER_MAP_COST,
        optimise_cost=None, long_line=_paper_long_line, json_tag={},
        sprint_module="rcmodel.model.paper.sprint", race_counter="cycles",
        book_sections=("methods", "workspace", "energy", "energy_map", "sprint", "reproduction")),
    "push": Family(
        name="push", label="push–recovery model", long_at=_push_long_at,
        long_optimise=_push_long_optimise, speed_key="v_mean_m_s", map_cost=PUSH_MAP_COST,
        optimise_cost=PUSH_MAP_COST, long_line=_push_long_line, json_tag={"model": "push"},
        sprint_module="rcmodel.model.push.sprint", race_counter="pushes",
        book_sections=("beyond", "seat", "validation")),
}
#: Old names still accepted for one release (CHANGELOG.md), with a notice on stderr.
DEPRECATED = {"cycle": "push"}
#: What ``--model`` accepts on the commands that run one family.
NAMES = tuple(FAMILIES)


def resolve(name: str, *, option: str = "--model", allowed=NAMES) -> str:
    """The family name for ``name`` (a deprecated alias gets one line on stderr)."""
    if name in DEPRECATED:
        new = DEPRECATED[name]
        print(f"rcmodel: {option} {name} is deprecated, use {option} {new} (the push–recovery "
              f"model; 'cycle' now names only the paper's energy of one wheel revolution)",
              file=sys.stderr)
        name = new
    if name not in allowed:
        raise InputError(f"{option} = {str(name)[:40]!r}: allowed {', '.join(allowed)}")
    return name


def get(name: str) -> Family:
    """The :class:`Family` called ``name`` (or a deprecated alias of it)."""
    return FAMILIES[resolve(name)]


def label(name: str) -> str:
    """How the pages name a family."""
    return FAMILIES[name].label
