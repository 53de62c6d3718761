"""A new athlete file from stature, body mass, sex and class, every value commented with its origin.

:func:`athlete_file_text` is what ``rcmodel athlete new`` writes. The athlete's stature, mass, sex
and class are the coach's; every segment that :func:`rcmodel.inputs.anthropometry.estimate` knows
(the lengths of de Leva 1996, the depths of the posture model) is written as the word ``estimate``
(:mod:`rcmodel.inputs.origins`: filled from stature, mass and sex when the file is read, and
listed as estimated by ``rcmodel athlete check``), with the estimated value, its source and the
landmarks to measure it between in the comment above it: measuring a segment is replacing
``estimate`` by the number. The chair, joint limits, seat and environment are the paper's dataset
(``data/athletes/paper.yaml``, the :class:`rcmodel.inputs.config.Setup` defaults), written out so
that nothing is silent, each with what it is, its unit and, for a position, its origin and axes
(:data:`NOTES`).
"""

from __future__ import annotations

import dataclasses
import json

from rcmodel.inputs import anthropometry, origins, safeyaml
from rcmodel.inputs.config import SECTIONS, Setup

#: Field path -> what it is (unit, origin and direction of a position), for the file's comments.
NOTES = {
    "athlete.body_mass_kg": "body mass [kg], as weighed",
    "athlete.height_m": "stature [m], standing or from the lying length",
    "athlete.sex": "male or female: the proportions the estimates use",
    "athlete.classification": "racing class, recorded only: the model does not change with it",
    "athlete.strength_scale": "multiplies the literature torque model (Anderson et al. 2007 form, "
                              "gymnasts' coefficients); 1: unscaled",
    "athlete.strength_table": "optional; a dynamometer table FILE.csv (joint, direction, "
                              "angle_deg, velocity_deg_s, torque_Nm) that replaces the literature "
                              "torque model",
    "athlete.posture": "kneeling (T54-style cage) or sitting (knees up, feet on the cage floor)",
    "athlete.upper_arm_mass_kg": "optional; empty: de Leva 1996's segment mass by sex, scaled to "
                                 "this athlete (the recovery's arm dynamics)",
    "athlete.forearm_hand_mass_kg": "optional; empty: de Leva 1996's segment mass by sex, scaled",
    "athlete.upper_arm_inertia_kg_m2": "optional; empty: de Leva 1996's radius of gyration by sex",
    "athlete.forearm_hand_inertia_kg_m2": "optional; empty: de Leva 1996's radius of gyration by "
                                          "sex",
    "chair.wheel_diameter_mm": "rear wheel with its tyre [mm] (700: the World Para Athletics "
                               "maximum)",
    "chair.pushrim_diameter_mm": "pushrim, outer diameter [mm] (usually 350-410)",
    "chair.mass_kg": "the chair alone [kg]",
    "chair.wheelbase_mm": "rear axle to the front wheel's ground contact, horizontally [mm]; "
                          "wheelie check only",
    "chair.centre_of_mass_ahead_mm": "centre of mass of chair AND athlete, horizontally ahead of "
                                     "the rear axle [mm]; wheelie check only",
    "chair.centre_of_mass_height_mm": "that centre of mass above the ground [mm]; wheelie check "
                                      "only",
    "chair.ground_clearance_mm": "lowest point of the cage floor (knees or feet) above the ground "
                                 "[mm]; posture model",
    "limits.torso_deg": "trunk angle beta to the horizontal [min, max] deg (90: upright)",
    "limits.shoulder_deg": "shoulder angle delta between trunk and upper arm [min, max] deg",
    "limits.elbow_deg": "interior elbow angle [min, max] deg (180: arm straight)",
    "seat.shoulder_mm": "shoulder joint centre [X, Y] mm from the rear-wheel centre, X FORWARD, Y "
                        "up: the long-distance model's fixed shoulder",
    "seat.pelvis_mm": "hip joint centre [X, Y] mm from the rear-wheel centre, X counted BACKWARDS "
                      "(the paper's Annex), Y up: the sprint model's pelvis",
    "seat.torso_deg": "trunk angle beta to the horizontal of the long-distance model [deg]",
    "environment.rolling_coefficient": "rolling resistance coefficient mu0 (F = mu0 m g)",
    "environment.rolling_coefficient_v2_s2_m2": "speed term mu2 of rolling resistance [s^2/m^2] "
                                                "(F = (mu0 + mu2 v^2) m g); 0: none",
    "environment.drag_area_m2": "drag area Cd A [m^2]; 'samozino': from stature and mass "
                                "(Samozino et al. 2016)",
    "environment.air_density_kg_m3": "air density [kg/m^3] (1.205: 760 Torr, 20 C)",
    "environment.gravity_m_s2": "gravity [m/s^2]",
}
#: Classes whose arm and hand function is impaired (the literature torque model is able-bodied).
ARM_IMPAIRED = ("T32", "T33", "T34", "T51", "T52")
#: What an optional field left empty means, where :data:`NOTES` does not say.
_EMPTY = "optional; empty: the model's own estimate where it needs one"


def _value(v) -> str:
    if isinstance(v, tuple):
        return "[" + ", ".join(f"{x:g}" for x in v) + "]"
    return f"{v:g}" if isinstance(v, float) else str(v)


def athlete_file_text(height_m: float, body_mass_kg: float, sex: str, classification: str,
                      name: str, *, command: str = "rcmodel athlete new") -> str:
    """The text of a complete, commented athlete file (module docstring); validated before return.

    Raises :class:`rcmodel.errors.InputError` (one line) for a stature, mass, sex or class out of
    range.
    """
    sex = origins.SEX_NAMES.get(str(sex).strip().lower(), str(sex))
    estimates = anthropometry.estimate(height_m, body_mass_kg, sex)
    given = {"athlete.body_mass_kg": body_mass_kg, "athlete.height_m": height_m,
             "athlete.sex": sex, "athlete.classification": classification}
    lines = [
        f"# Athlete file written by `{command}`.",
        "# Every value says where it comes from. 'estimate' marks a segment estimated from",
        "# stature, mass and sex ('# estimate:' its source; the comment above: the estimated value",
        "# and the landmarks to measure between): measure it and write the number instead.",
        "# 'default' marks a value of data/athletes/paper.yaml (the paper's dataset, literature",
        "# values where the paper gives none): replace it with this athlete's and this chair's.",
        "# `rcmodel athlete check FILE` lists what is measured, estimated or default. Positions:",
        "# mm from the rear-wheel centre, Y up; the shoulder's X counts forward, the pelvis's X",
        "# backwards.",
        f"name: {json.dumps(name, ensure_ascii=False)}",   # a JSON string is a YAML 1.2 scalar
        "source: >-",
        f"  {command}: stature, body mass, sex and class given; segments estimated (de Leva 1996",
        "  lengths; ANSUR II depths, an assumption); chair, joint limits, seat and environment:",
        "  data/athletes/paper.yaml, to be replaced by this athlete's.",
    ]
    for section, klass in SECTIONS.items():
        lines.append(f"{section}:")
        for f in dataclasses.fields(klass):
            key = f"{section}.{f.name}"
            if f.default is None and key not in given and f.name not in estimates:
                lines.append(f"  # {f.name}:    ({NOTES.get(key, _EMPTY)})")
                continue
            if f.name in estimates and section == "athlete":
                e = estimates[f.name]
                lines += [f"  # {f.name} = {e.value:g} {e.unit} from stature, mass and sex; measure: "
                          f"{e.how_to_measure}",
                          f"  {f.name}: {origins.ESTIMATE}    # estimate: {e.source}"]
                continue
            note = NOTES.get(key, "")
            if key in given:
                value, origin = given[key], "given"
            else:
                value, origin = f.default, "default"
            if key == "athlete.strength_scale" and classification in ARM_IMPAIRED:
                note += (f". Class {classification}: arm and hand function impaired, so the "
                         "able-bodied model overestimates: measure torques (strength_table) or set "
                         "this scale")
            lines.append(f"  {f.name}: {_value(value)}    # {origin}: {note}".rstrip(": "))
    text = "\n".join(lines) + "\n"
    Setup.from_dict(safeyaml.loads(text, "the new athlete file"), origin="the new athlete file")
    return text
