"""The reproduction page's computations: the paper's numbers beside the model's, and the checks.

:func:`rcmodel.studies.calibrate.reproduction_table` computes the table; the functions here turn
it into what the book prints (:func:`display_table`, :func:`literature_text`) and compute the
discrepancy checks of the page (:func:`refinement_check`, :func:`sprint_optimum_reach`) and the
summary of the variant study (:func:`variant_text`). Every text value is a string ready for
``myst_nb.glue``.
"""

from __future__ import annotations

import numpy as np

from rcmodel import paper
from rcmodel.errors import InputError
from rcmodel.inputs.config import Params, Setup
from rcmodel.model import search
from rcmodel.model.body import kinematics
from rcmodel.model.paper import longdist, sprint
from rcmodel.studies import calibrate, variants


def gap(model: float, paper_value: float, unit: str) -> str:
    """Model against paper: the difference for positions and angles, else the relative error."""
    if model is None or not np.isfinite(model):
        return ""
    if unit in ("mm", "deg"):
        return f"{model - paper_value:+.0f} {unit}"
    return f"{model / paper_value - 1:+.1%}"


#: How the reproduction table prints a value of each unit (positions and angles whole, as the paper
#: gives them; speeds and times to 0.01).
UNIT_FORMAT = {"mm": "{:.0f}", "deg": "{:.0f}", "m/s": "{:.2f}", "s": "{:.2f}"}


def _value(x, unit: str) -> str:
    import pandas as pd

    return "" if pd.isna(x) else UNIT_FORMAT.get(unit, "{:.4g}").format(x)


def display_table(table, param_sets=("literature", "calibrated")):
    """The reproduction table as printed: quantity [unit], paper, and per set value and error,
    each value at its unit's precision (:data:`UNIT_FORMAT`)."""
    import pandas as pd

    shown = pd.DataFrame({"quantity": table["quantity"] + " [" + table["unit"] + "]",
                          "paper": [_value(x, u) for x, u in zip(table["paper"], table["unit"],
                                                                  strict=True)]})
    for name in param_sets:
        if name in table:
            shown[name] = [_value(x, u) for x, u in zip(table[name], table["unit"], strict=True)]
            shown[f"{name} error"] = [gap(r[name], r["paper"], r["unit"])
                                      for _, r in table.iterrows()]
    return shown


def literature_text(table, name="literature") -> dict[str, str]:
    """Glue texts of the page's summary paragraph (``lit_*``) from the reproduction table."""
    row = table.set_index("key")[name]
    f2, f0 = "{:.2f}".format, "{:.0f}".format
    out = {"lit_v_paper_opt": f2(row["long_v_max_at_paper_optimum_m_s"]),
           "lit_fine_v": f2(row["long_fine_v_max_m_s"]),
           "lit_fine_x": f0(row["long_fine_x_mm"]), "lit_fine_y": f0(row["long_fine_y_mm"]),
           "lit_t_start": f2(row["sprint_start_t_100m_s"]),
           "lit_t_opt": f2(row["sprint_opt_t_100m_s"]),
           "lit_sprint_x": f0(row["sprint_opt_x_mm"]), "lit_sprint_y": f0(row["sprint_opt_y_mm"]),
           "lit_contact": f"{row['contact_start_deg']:.0f}–{row['contact_end_deg']:.0f}"}
    if "calibrated" in table:
        cal = table.set_index("key")["calibrated"]
        out["cal_status"] = (f"(its column in the table) holds {f2(cal['long_v_max_at_paper_optimum_m_s'])}"
                             f" m/s at the paper's optimal shoulder and runs the 100 m from its best "
                             f"pelvis in {f2(cal['sprint_opt_t_100m_s'])} s")
    else:
        out["cal_status"] = "has not been written yet (run rcmodel calibrate)"
    return out


def calibration_tables(setup: Setup, name: str = "calibrated"):
    """The provenance of a calibrated set: (targets, fitted unknowns, command, glue texts).

    Returns ``None`` when the set has not been written (``rcmodel calibrate`` makes it).
    ``at_bound`` lists the unknowns fitted within 5 % of a bound.
    """
    import pandas as pd

    try:
        cal = Params.load(name)
    except InputError:
        return None
    prov = cal.provenance
    fit = pd.DataFrame([{"target": k, **v} for k, v in prov["fitted_to"].items()])
    fitted = pd.DataFrame([{"unknown": k, "literature value": prov["starting_values"][k],
                            "fitted": v, "bounds": prov["bounds"][k]}
                           for k, v in prov["fitted"].items()])
    at_bound = [k for k, v in prov["fitted"].items()
                if min(abs(v - b) for b in prov["bounds"][k]) <= 0.05 * abs(v)]
    text = {"at_bound": ", ".join(at_bound) if at_bound else "none",
            "mu_fit": f"{cal.apply(setup).environment.rolling_coefficient:.4f}"}
    return fit, fitted, prov["command"], text


def paper_refinement() -> tuple[float, float]:
    """What the paper's 2 mm refinement added: (v_max gain [m/s], shoulder shift [mm]), sec. 3.1."""
    gain = paper.LONG_FINE_V_MAX_M_S - paper.LONG_COARSE_V_MAX_M_S
    shift = float(np.hypot(*np.subtract(paper.LONG_FINE_SHOULDER_MM, paper.LONG_COARSE_SHOULDER_MM)))
    return gain, shift


def refinement_check(setup: Setup, params: Params, optimum: search.Optimum, *,
                     map_step_mm: float = 10.0, radius_mm: float = 20.0) -> dict[str, str]:
    """Can refining a 20 mm grid add the paper's gain? The largest rise within one coarse step.

    Maps v_max over :data:`rcmodel.model.paper.longdist.SEARCH_BOX_MM` at ``map_step_mm`` and compares
    :func:`rcmodel.studies.calibrate.largest_rise_within` with the paper's gain
    (:func:`paper_refinement`) and with our own coarse-to-fine gain.
    """
    box = longdist.SEARCH_BOX_MM
    m = longdist.speed_map(setup, params, search.grid_mm(*box["x"], map_step_mm),
                           search.grid_mm(*box["y"], map_step_mm))
    rise = calibrate.largest_rise_within(m, radius_mm)
    gain, shift = paper_refinement()
    return {"rise20": f"{rise:.2f}", "rise_cmp": "smaller than" if gain < rise else "larger than",
            "our_refine_gain": f"{optimum.fine['v_max_m_s'] - optimum.coarse['v_max_m_s']:.3f}",
            "paper_refine_gain": f"{gain:.2f}", "paper_refine_shift": f"{shift:.0f}"}


def sprint_optimum_reach(setup: Setup, pelvis_mm=paper.SPRINT_OPT_PELVIS_MM) -> dict[str, str]:
    """Where the Annex puts the shoulder for the paper's optimal pelvis, and how much rim it reaches.

    Glue texts: shoulder height range over the torso range (``opt_shoulder_lo``/``_hi`` [mm]), the
    arm's reach (``arm_reach`` [mm]) and the most one-degree steps reachable at any 1 deg torso
    angle (``reach_opt``).
    """
    lo, hi = calibrate.shoulder_height_range_mm(setup, pelvis_mm)
    betas = np.deg2rad(sprint.torso_grid_deg(setup))
    sx, sy = kinematics.shoulder_from_pelvis(pelvis_mm[0] / 1000, pelvis_mm[1] / 1000, betas,
                                             setup.athlete.torso_length_m)
    k = kinematics.for_setup(setup, sx, sy, beta_rad=betas)
    reach = setup.athlete.arm_length_mm + setup.athlete.forearm_length_mm
    return {"opt_shoulder_lo": f"{lo:.0f}", "opt_shoulder_hi": f"{hi:.0f}",
            "arm_reach": f"{reach:.0f}", "reach_opt": f"{int(k.reachable.sum(axis=-1).max())}"}


def variant_tables(study):
    """The variant study as three tables: summary, long-distance numbers, sprint numbers."""
    long_keys = [k for k in variants.COMPARED if not k.startswith("sprint")]
    sprint_keys = [k for k in variants.COMPARED if k.startswith("sprint")]
    return (study[["variant", "reproduced", "what"]],
            study[["variant", *long_keys]].rename(columns=variants.LABELS),
            study[["variant", *sprint_keys]].rename(columns=variants.LABELS))


def variant_text(study, *, edge_mm: float = 20.0) -> dict[str, str]:
    """Glue texts of the variant summary: the best variant, what none reproduces, edge optima."""
    rest = study.iloc[1:]
    best = rest.sort_values("reproduced", ascending=False).iloc[0]
    never = [k for k in variants.COMPARED
             if not any(variants.reproduced(k, r[k]) for _, r in rest.iterrows())]
    box_x = longdist.SEARCH_BOX_MM["x"][0]
    sbox = sprint.SEARCH_BOX_MM["x"][1]
    return {"best_variant": str(best["variant"]), "best_count": f"{int(best['reproduced'])}",
            "n_compared": f"{len(variants.COMPARED)}",
            "never": "; ".join(variants.LABELS[k] for k in never) if never else "none",
            "n_var": f"{len(rest)}",
            "n_back": f"{int((rest['long_fine_x_mm'] <= box_x + edge_mm).sum())}",
            "box_x": f"{box_x:.0f}",
            "n_pelvis_back": f"{int((rest['sprint_opt_x_mm'] >= sbox - edge_mm).sum())}",
            "sbox_x": f"{sbox:.0f}"}
