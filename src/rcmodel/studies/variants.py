"""Variant study: which interpretation choices move which of the paper's numbers.

The paper leaves several choices unstated (the book's reproduction page). Each variant below
changes one of them from the ``literature`` set; :func:`study` computes the paper's headline
numbers under each and counts how many land near the paper's values (:data:`TOLERANCES`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from rcmodel import paper
from rcmodel.inputs.config import Params, Setup
from rcmodel.model import search
from rcmodel.studies import calibrate

#: name -> (parameter-set changes, athlete-file overrides, what it tests)
VARIANTS = {
    "literature": ({}, {}, "the default set: every choice as documented in the methods page"),
    "elbow cut 84 deg": ({}, {"limits.elbow_deg": [84.0, paper.ELBOW_DEG[1]]},
                         "an unstated elbow limit gamma >= 84 deg (gives contact near the "
                         f"paper's {paper.text()['paper_contact_deg']} deg)"),
    "push sign rule": ({"sign_rule": "push"}, {},
                       "shoulder flexion and elbow extension only, negative work clipped"),
    "literal arctan": ({"inc_form": "literal"}, {}, "the Annex's inc = arctan(Y/X) as printed"),
    "torso per step": ({"torso_rule": "step"}, {}, "sprint: best torso angle at every 1 deg step"),
    "torso fixed": ({"torso_rule": "fixed"}, {}, "sprint: torso held at the seat's 20 deg"),
    "trapezoid start": ({"start_rule": "trapezoid"}, {},
                        "sprint: every cycle timed with its mean speed"),
    "Hill velocity factor": ({"strength_model": "separable", "velocity_factor": "hill"}, {},
                             "Gaussian angle x Hill velocity factor"),
    "linear velocity factor": ({"strength_model": "separable", "velocity_factor": "linear"}, {},
                               "Gaussian angle x linear velocity factor"),
    "Samozino drag": ({}, {"environment.drag_area_m2": "samozino"},
                      "C_dA = 0.9 x Samozino's standing frontal area (the paper's cited model)"),
}

#: How close counts as reproduced: relative for speeds and times, absolute mm for positions,
#: absolute deg for contact angles.
TOLERANCES = {"rel": 0.03, "mm": 20.0, "deg": 5.0}

#: The numbers compared (keys of :func:`rcmodel.studies.calibrate.model_numbers`) and their kind.
COMPARED = {
    "long_fine_v_max_m_s": "rel", "long_fine_x_mm": "mm", "long_fine_y_mm": "mm",
    "long_v_max_at_paper_optimum_m_s": "rel", "contact_start_deg": "deg",
    "contact_end_deg": "deg", "sprint_start_t_100m_s": "rel", "sprint_start_v_max_m_s": "rel",
    "sprint_opt_t_100m_s": "rel", "sprint_opt_x_mm": "mm", "sprint_opt_y_mm": "mm",
}


#: Short labels (with units) of the compared numbers, for tables.
LABELS = {
    "long_fine_v_max_m_s": "best v_max [m/s]", "long_fine_x_mm": "best shoulder X [mm]",
    "long_fine_y_mm": "best shoulder Y [mm]",
    "long_v_max_at_paper_optimum_m_s":
        f"v_max at {paper.text()['paper_long_fine_shoulder_mm']} [m/s]",
    "contact_start_deg": "contact from [deg]", "contact_end_deg": "contact to [deg]",
    "sprint_start_t_100m_s": f"t_100m at {paper.text()['paper_sprint_start_pelvis_mm']} [s]",
    "sprint_start_v_max_m_s": f"v_max at {paper.text()['paper_sprint_start_pelvis_mm']} [m/s]",
    "sprint_opt_t_100m_s": "best t_100m [s]", "sprint_opt_x_mm": "best pelvis X [mm]",
    "sprint_opt_y_mm": "best pelvis Y [mm]",
}


def paper_value(key):
    """The paper's number for a key of :data:`COMPARED` (:data:`rcmodel.paper.RESULTS`)."""
    return paper.value(key)


def reproduced(key, value) -> bool:
    """Whether ``value`` is within :data:`TOLERANCES` of the paper's number ``key``."""
    kind, target = COMPARED[key], paper_value(key)
    if value is None or not np.isfinite(value):
        return False
    if kind == "rel":
        return abs(value / target - 1) <= TOLERANCES["rel"]
    return abs(value - target) <= TOLERANCES[kind]


def variant_params(base: Params, name: str) -> Params:
    changes, overrides, _ = VARIANTS[name]
    return dataclasses.replace(base.replace(**changes), name=name,
                               overrides={**base.overrides, **overrides})


def study(setup: Setup | None = None, base: Params | None = None, names=None, *, sprint_model=True,
          quick=False):
    """DataFrame: one row per variant, the compared numbers, and how many are reproduced.

    ``quick`` uses :data:`rcmodel.model.search.QUICK_GRIDS` instead of the paper's grids.
    """
    g = search.grids(quick)
    kw = {"long_steps_mm": g.long_steps_mm, "sprint_steps_mm": g.sprint_steps_mm,
          "map_step_mm": g.map_step_mm}
    import pandas as pd

    setup = setup if setup is not None else Setup.from_yaml()
    base = base if base is not None else Params.load("literature")
    rows = []
    for name in names or VARIANTS:
        p = variant_params(base, name)
        nums = calibrate.model_numbers(setup, p, sprint_model=sprint_model, **kw)
        row = {"variant": name, "what": VARIANTS[name][2]}
        hits = 0
        for key in COMPARED:
            row[key] = nums.get(key, np.nan)
            hits += reproduced(key, row[key])
        row["reproduced"] = hits
        rows.append(row)
    df = pd.DataFrame(rows)
    paper = {"variant": "paper", "what": "Loiseau et al. 2022, sec. 3",
             **{k: paper_value(k) for k in COMPARED}, "reproduced": len(COMPARED)}
    return pd.concat([pd.DataFrame([paper]), df], ignore_index=True)
