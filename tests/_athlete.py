"""The athlete's own values every athlete file must give (rcmodel.inputs.origins.REQUIRED).

The paper's test subject (Loiseau et al. 2022, sec. 2.3: arm 250, forearm 300, torso 550 mm) with
the mass and stature of data/athletes/paper.yaml: tests that write small athlete files start from
this body and add the fields they are about.
"""

BODY = ("arm_length_mm: 250, forearm_length_mm: 300, torso_length_mm: 550, body_mass_kg: 60, "
        "height_m: 1.75")


def athlete_yaml(name: str = "a", extra: str = "") -> str:
    """``name: NAME`` and an ``athlete:`` flow mapping with :data:`BODY` and ``extra`` fields."""
    more = f", {extra}" if extra else ""
    return f"name: {name}\nathlete: {{{BODY}{more}}}\n"
