"""What both model families' races share: the distance check, the time key, the torso grid.

Shared by :mod:`rcmodel.model.paper.sprint` and :mod:`rcmodel.model.push.sprint` (neither
family imports the other).
"""

from __future__ import annotations

import math

import numpy as np

from rcmodel.errors import InputError

#: Longest race either sprint model runs [m].
MAX_DISTANCE_M = 10000.0


def check_distance(distance_m) -> float:
    """``distance_m`` as a float in (0, MAX_DISTANCE_M] [m]; :class:`InputError` otherwise."""
    d = float(distance_m)
    if not (math.isfinite(d) and 0 < d <= MAX_DISTANCE_M):
        raise InputError(f"distance_m = {distance_m!r}: allowed range >0 to {MAX_DISTANCE_M:g} m")
    return d


def time_key(distance_m: float) -> str:
    """JSON key of the race time: ``t_100m_s`` for 100 m (CLI contract), ``t_{L}m_s`` otherwise."""
    return f"t_{distance_m:g}m_s".replace(".", "p")


def torso_grid_deg(setup) -> np.ndarray:
    """The 1 deg beta grid inside ``limits.torso_deg``: lo, lo + 1, ... <= hi [deg]."""
    lo, hi = setup.limits.torso_deg
    return lo + np.arange(int(math.floor(hi - lo + 1e-9)) + 1, dtype=float)
