"""Rolling resistance, drag and the energy needed per cycle, against the cited formulas."""

import math

import pytest

from rcmodel.inputs.config import Setup
from rcmodel.model.body import resistance


def test_samozino_frontal_area_for_175m_60kg():
    """A_f = 0.2025 h^0.725 m^0.425 x 0.266 (Samozino et al. 2016); literature.md: 0.460 m^2."""
    expected = 0.2025 * 1.75 ** 0.725 * 60 ** 0.425 * 0.266
    assert resistance.samozino_frontal_area(1.75, 60) == pytest.approx(expected, rel=1e-12)
    assert expected == pytest.approx(0.460, abs=5e-4)
    assert resistance.samozino_drag_area(1.75, 60) == pytest.approx(0.9 * expected)


def test_air_density_760_torr_20c():
    """rho = 1.293 (760/760) 273/293 = 1.2047 kg/m^3."""
    assert resistance.air_density(760, 20) == pytest.approx(1.293 * 273 / 293, rel=1e-12)
    assert resistance.air_density(760, 15) == pytest.approx(1.226, abs=5e-4)


def test_energy_needed_per_cycle_by_hand():
    """E_n(8.88) = (0.008*69*9.81 + 0.5*1.205*0.22*8.88^2) * pi * 0.7 = 34.894 J."""
    s = Setup.from_yaml()
    f = 0.008 * 69 * 9.81 + 0.5 * 1.205 * 0.22 * 8.88 ** 2
    assert resistance.energy_needed(s, 8.88) == pytest.approx(f * math.pi * 0.7, rel=1e-12)
    assert resistance.energy_needed(s, 8.88) == pytest.approx(34.894, abs=1e-3)


def test_speed_dependent_rolling_and_samozino_option():
    s = Setup.from_yaml().replace(**{"environment.rolling_coefficient_v2_s2_m2": 0.0001,
                                     "environment.drag_area_m2": "samozino"})
    v = 6.0
    f = ((0.008 + 0.0001 * v * v) * 69 * 9.81
         + 0.5 * 1.205 * 0.9 * resistance.samozino_frontal_area(1.75, 60) * v * v)
    assert resistance.energy_needed(s, v) == pytest.approx(f * math.pi * 0.7, rel=1e-12)
    assert resistance.rolling_force(v, 69, 0.008, 0.0001) == pytest.approx(
        (0.008 + 0.0036) * 69 * 9.81)
