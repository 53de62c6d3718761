"""Named quantities the studies vary: athlete-file fields (field paths) and ``velocity_scale``.

The calibration's unknowns and the sensitivity study's parameters are named like athlete-file
fields (:mod:`rcmodel.inputs.fields`), plus ``velocity_scale``, the parameter set's factor on every
joint speed inside the velocity factor.
"""

from __future__ import annotations

from rcmodel.inputs import fields
from rcmodel.inputs.config import VELOCITY_SCALE_RANGE, Params, Setup, field_range
from rcmodel.model.body.resistance import drag_area


def get_value(setup: Setup, params: Params, name: str) -> float:
    """The value of a named quantity as a number.

    ``environment.drag_area_m2: samozino`` gives the Samozino drag area it stands for.
    """
    if name == "velocity_scale":
        return params.velocity_scale
    value = fields.get(setup, name)
    if isinstance(value, str):
        return drag_area(setup)
    return float(value)


def value_range(name: str) -> tuple[float, float]:
    """Allowed (min, max) of a named quantity."""
    if name == "velocity_scale":
        return VELOCITY_SCALE_RANGE
    return field_range(name)
