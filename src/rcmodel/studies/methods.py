"""The methods page: the inputs and defaults of the paper model, as the page quotes and tables them.

:func:`texts` gives every number the page's text quotes (the joint limits, the athlete, the
strength model's joint speeds at the paper's optimum, the resistance coefficients, the speed
solver against the paper's incremental search, the race's cycle count, the default choices);
the table functions give the page's tables (strength coefficients, the athlete's torque model,
the parameter sets, the sources).
"""

from __future__ import annotations

import numpy as np

from rcmodel import paper
from rcmodel.inputs import config, sources
from rcmodel.model.body import resistance, strength
from rcmodel.model.paper import cycle, longdist, sprint
from rcmodel.studies import energy, scans

#: The speed step [m/s] of the paper's incremental search the exact solver is compared with.
INC_STEP_M_S = 0.01
#: The literature choices the page lists (``d_<field>`` keys).
DEFAULT_FIELDS = ("sign_rule", "inc_form", "torso_rule", "start_rule", "strength_model",
                  "velocity_factor")
#: The parameter-set fields of :func:`parameter_sets`.
SET_FIELDS = ("description", "strength_model", "velocity_factor", "sign_rule", "inc_form",
              "torso_rule", "start_rule", "velocity_scale", "overrides")
STRENGTH_DIR = config.DATA_DIR / "strength"


def _range(lo, hi, fmt="g") -> str:
    return f"{lo:{fmt}}…{hi:{fmt}}"


def texts(setup=None, params=None, ref: energy.Reference | None = None) -> dict[str, str]:
    """The glue strings of the methods page (the paper's dataset and literature set by default).

    ``ref``: :func:`rcmodel.studies.energy.reference` if already computed.
    """
    setup, params = (config.load() if setup is None or params is None else (setup, params))
    ref = ref if ref is not None else energy.reference(setup, params)
    lim, a, env = setup.limits, setup.athlete, setup.environment
    x, y = ref.shoulder_m
    q_deg = np.rad2deg(cycle.terms(setup, params, x, y).q[ref.at_paper.reachable])
    e0, e2 = resistance.energy_needed_coefficients(setup)
    v = ref.v_paper_m_s
    cda = resistance.drag_area(setup)
    cda_samozino = resistance.samozino_drag_area(a.height_m, a.body_mass_kg)
    v_inc = float(longdist.max_speed(setup, params, x, y, method="incremental",
                                     step_m_s=INC_STEP_M_S).v_max_m_s)
    box = longdist.SEARCH_BOX_MM
    lit = config.Params.load("literature")
    out = {
        **energy.reference_texts(ref),
        "lim_torso": _range(*lim.torso_deg), "lim_shoulder": _range(*lim.shoulder_deg),
        "lim_elbow": _range(*lim.elbow_deg),
        "body_mass": f"{a.body_mass_kg:g}", "height": f"{a.height_m:g}",
        "strength_scale": f"{a.strength_scale:g}",
        "qs_range": _range(q_deg[:, 0].min(), q_deg[:, 0].max(), ".0f"),
        "qe_range": _range(q_deg[:, 1].min(), q_deg[:, 1].max(), ".0f"),
        "total_mass": f"{setup.total_mass_kg:g}", "crr": f"{env.rolling_coefficient:g}",
        "cda": f"{cda:g}", "rho": f"{env.air_density_kg_m3:g}",
        "e0": f"{e0:.2f}", "e2": f"{e2:.3f}", "drag_share": f"{e2 * v**2 / (e0 + e2 * v**2):.0%}",
        "cda_samozino": f"{cda_samozino:.2f}", "cda_ratio": f"{cda_samozino / cda:.1f}",
        "v_exact": f"{ref.v_max_m_s:.4f}", "v_incremental": f"{v_inc:.2f}",
        "inc_step": f"{INC_STEP_M_S:g}",
        "box_x": _range(*box["x"]), "box_y": _range(*box["y"]),
        "n_cycles": str(sprint.cycle_count(paper.RACE_DISTANCE_M, ref.cycle_m)),
        "d_velocity_scale": f"{lit.velocity_scale:g}", "d_torso_deg": f"{setup.seat.torso_deg:g}",
    }
    out.update({f"d_{f}": str(getattr(lit, f)) for f in DEFAULT_FIELDS})
    return out


def _coefficients(name):
    import pandas as pd

    return pd.read_csv(STRENGTH_DIR / f"{name}_gymnast.csv")


def anderson_coefficients():
    """The Anderson-form coefficients of the four actuators (data/strength/anderson_gymnast.csv)."""
    return _coefficients("anderson").drop(columns="source")


def separable_coefficients():
    """The separable model's parameters (data/strength/separable_gymnast.csv)."""
    return _coefficients("separable").drop(columns="source")


def strength_table(setup=None):
    """Per actuator: isometric torque, the angle of its peak and the speed where it reaches zero."""
    import pandas as pd

    setup = setup if setup is not None else config.Setup.from_yaml()
    a = setup.athlete
    model = strength.anderson(a.body_mass_kg, a.height_m, a.strength_scale)
    wmax = strength.omega_max(model.vf_b, model.vf_c)
    return pd.DataFrame({
        "joint": [j for j, _ in strength.ACTUATORS],
        "direction": [d for _, d in strength.ACTUATORS],
        "T_iso [N m]": model.tau_iso_Nm,
        "angle at peak C3 [deg]": np.rad2deg(_coefficients("anderson")["C3_rad"]),
        "omega_max [rad/s]": wmax,
        "omega_max [deg/s]": np.rad2deg(wmax)})


def strength_curves(setup=None) -> dict:
    """The athlete's torque over joint angle and speed (:func:`rcmodel.studies.scans.strength_curves`)."""
    return scans.strength_curves(setup if setup is not None else config.Setup.from_yaml())


def athlete_table():
    """The paper's athlete file, field by field with its source comment."""
    return sources.annotated_fields(config.DEFAULT_ATHLETE)


def parameter_sets():
    """Every parameter set of data/parameters/ side by side (one column each)."""
    import pandas as pd

    sets = {p.stem: config.Params.load(p.stem) for p in sorted(config.PARAMETERS_DIR.glob("*.yaml"))}
    return pd.DataFrame({name: [str(getattr(p, f)) for f in SET_FIELDS] for name, p in sets.items()},
                        index=list(SET_FIELDS))


def strength_sources():
    """Where each actuator's strength data come from (both coefficient files)."""
    import pandas as pd

    both = pd.concat([_coefficients("anderson"), _coefficients("separable")])
    return both[["joint", "direction", "source"]].drop_duplicates()
