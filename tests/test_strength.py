"""Maximal joint torque: Anderson form anchors, literature T_iso values, user tables."""

import numpy as np
import pytest

from _athlete import athlete_yaml
from rcmodel.errors import InputError
from rcmodel.inputs.config import Params, Setup
from rcmodel.model.body import strength

# literature.md 1e-2 (RBDL Gymnast set in Anderson et al. 2007 form): C4, C5 per actuator
C45 = {"shoulder flexion": (1.9045, 4.7626), "shoulder extension": (1.6259, 4.0644),
       "elbow flexion": (1.3059, 3.4237), "elbow extension": (1.3456, 3.5229)}


@pytest.mark.parametrize("name", sorted(C45))
def test_anderson_velocity_factor_anchor_points(name):
    """f(0) = 1, f(C4) = 0.75, f(C5) = 0.5 (the documented meaning of C4 and C5)."""
    c4, c5 = C45[name]
    f = strength.anderson_velocity_factor(np.array([0.0, c4, c5]), c4, c5)
    np.testing.assert_allclose(f, [1.0, 0.75, 0.5], atol=1e-12)


def test_anderson_omega_max_matches_rbdl_table():
    """omega_max = |2 C4 C5 / (C5 - 3 C4)|: 19.08 / 16.25 / 18.10 / 18.45 rad/s (RBDL table 1e-1)."""
    model = strength.anderson(60, 1.75)
    np.testing.assert_allclose(strength.omega_max(model.vf_b, model.vf_c),
                               [19.0764, 16.249, 18.10, 18.45], rtol=2e-3)


def test_anderson_tiso_scaled_to_60kg_175m():
    """T_iso = C1 m g h: 0.076738*60*9.81*1.75 = 79.05 N m etc. (literature.md 1e-3)."""
    model = strength.anderson(60, 1.75)
    expected = [c1 * 60 * 9.81 * 1.75 for c1 in (0.076738, 0.10727, 0.085364, 0.058832)]
    np.testing.assert_allclose(model.tau_iso_Nm, expected, rtol=1e-12)
    np.testing.assert_allclose(model.tau_iso_Nm, [79.0, 110.5, 87.9, 60.6], atol=0.06)


def test_anderson_angle_factor_peaks_at_c3():
    model = strength.anderson(60, 1.75)
    # shoulder flexion peaks at C3 = 0.89012 rad
    q = np.linspace(-0.5, 2.5, 3001)
    t = model.torque(0, q, 0.0)
    assert q[np.argmax(t)] == pytest.approx(0.89012, abs=1e-3)
    assert model.torque(0, 0.89012, 0.0) == pytest.approx(model.tau_iso_Nm[0])


def test_strength_scale_multiplies_torque():
    a, b = strength.anderson(60, 1.75, 1.0), strength.anderson(60, 1.75, 0.8)
    assert b.torque(3, 1.2, 5.0) == pytest.approx(0.8 * a.torque(3, 1.2, 5.0))


def test_hill_factor_at_half_omega_max():
    """Hill (1 - x)/(1 + x/kappa) at x = 1/2: 0.25 for kappa 0.5, 0.19 for kappa 0.31."""
    m = strength.separable(69.6, 1.732)
    wm = strength.omega_max(m.vf_b, m.vf_c)
    f = strength.rational_velocity_factor(wm / 2, m.vf_b, m.vf_c)
    np.testing.assert_allclose(f, [0.25, 0.25, 0.5 / (1 + 0.5 / 0.31), 0.5 / (1 + 0.5 / 0.31)],
                               atol=1e-12)
    np.testing.assert_allclose(m.tau_iso_Nm, [91.1388, 127.401, 101.384, 69.8728])


def test_eccentric_velocity_is_rejected():
    with pytest.raises(ValueError, match="concentric"):
        strength.rational_velocity_factor(-1.0, -0.05, 0.1)


def _table_csv(path, torque_fn):
    rows = ["joint,direction,angle_deg,velocity_deg_s,torque_Nm"]
    for joint, direction in strength.ACTUATORS:
        for ang in (0, 60, 120):
            for vel in (0, 180, 360):
                rows.append(f"{joint},{direction},{ang},{vel},{torque_fn(ang, vel):.6f}")
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")


def test_user_table_round_trips_through_the_athlete_file(tmp_path):
    _table_csv(tmp_path / "torque.csv", lambda a, v: 80 - 0.1 * a - 0.1 * v)
    (tmp_path / "me.yaml").write_text(
        athlete_yaml("Table athlete", "strength_table: torque.csv"), encoding="utf-8")
    setup = Setup.from_yaml(tmp_path / "me.yaml")
    model = strength.for_setup(setup, Params.load())
    assert model.name == "table" and not model.separable
    # on the grid: the measured values; between: bilinear (exact for this linear table)
    assert model.torque(0, np.deg2rad(60), np.deg2rad(180)) == pytest.approx(80 - 6 - 18)
    assert model.torque(2, np.deg2rad(30), np.deg2rad(90)) == pytest.approx(80 - 3 - 9)
    # outside the angles: held at the edge; above the velocities: linear, clipped at 0
    assert model.torque(1, np.deg2rad(200), 0.0) == pytest.approx(80 - 12)
    assert model.torque(1, 0.0, np.deg2rad(540)) == pytest.approx(80 - 54)
    assert model.torque(1, 0.0, np.deg2rad(3000)) == 0.0


def test_malformed_tables_are_one_line_errors(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("joint,direction,angle_deg,torque_Nm\nshoulder,flexion,0,50\n", encoding="utf-8")
    with pytest.raises(InputError, match="lacks column.*velocity_deg_s"):
        strength.from_table(p)
    _table_csv(p, lambda a, v: 50.0)
    text = p.read_text().replace("50.000000", "-5", 1)
    p.write_text(text, encoding="utf-8")
    with pytest.raises(InputError, match=r"row 2, field 'torque_Nm' = -5: allowed range 0 to 1000"):
        strength.from_table(p)
    _table_csv(p, lambda a, v: 50.0)
    lines = [ln for ln in p.read_text().splitlines() if not ln.startswith("elbow,extension")]
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(InputError, match="no rows for elbow extension"):
        strength.from_table(p)
    with pytest.raises(InputError) as exc:
        strength.from_table(tmp_path / "missing.csv")
    assert "\n" not in str(exc.value)


def test_every_coefficient_row_has_a_source():
    import pandas as pd

    for name in ("anderson_gymnast.csv", "separable_gymnast.csv"):
        df = pd.read_csv(strength.STRENGTH_DIR / name)
        assert df["source"].str.len().min() > 10


@pytest.mark.parametrize("kind", ["anderson", "separable"])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_angle_torque_by_sign_picks_flexion_or_extension(kind, dtype):
    """The select-free form equals angle_torque of the flexor where sign < 0 and of the
    extensor where sign > 0, for both joints and both angle kinds (cosine, gaussian)."""
    model = getattr(strength, kind)(70.0, 1.75)
    rng = np.random.default_rng(1)
    q = rng.uniform(-1.0, 3.0, (5, 40)).astype(dtype)
    sign = rng.choice([-1.0, 1.0], q.shape).astype(dtype)
    for joint in (0, 1):
        flex, ext = 2 * joint + strength.FLEXION, 2 * joint + strength.EXTENSION
        got = model.angle_torque_by_sign(flex, ext, q, sign)
        want = np.where(sign < 0, model.angle_torque(flex, q), model.angle_torque(ext, q))
        assert got.dtype == dtype
        tol = 1e-12 if dtype == np.float64 else 2e-5
        np.testing.assert_allclose(got, want, rtol=tol, atol=tol * 100)
        assert not np.array_equal(model.angle_torque(flex, q), model.angle_torque(ext, q))
