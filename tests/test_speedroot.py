"""The lean long-distance terms and root (rcmodel.model.paper.speedroot) against the full cycle terms."""

import dataclasses

import numpy as np
import pytest

from rcmodel.inputs.config import Params, load
from rcmodel.model.body import kinematics, strength
from rcmodel.model.body.resistance import energy_needed_coefficients
from rcmodel.model.paper import cycle, longdist, speedroot
from rcmodel.model.search import grid_mm

#: Shoulder positions around the paper's box, some beyond the reach and behind the axle [m].
XS = np.array([0.080, 0.100, -0.050, 0.150, 0.000, 0.600, -0.100, 0.200])
YS = np.array([0.332, 0.350, 0.300, 0.450, 0.250, 0.600, 0.200, 0.500])

VARIANTS = [{}, {"sign_rule": "push"}, {"push_direction": "increasing"},
            {"shoulder_x": "backward"}, {"inc_form": "literal"}, {"energy_per": "push_arc"},
            {"velocity_scale": 1.3}, {"strength_model": "separable"}, {"arms": "both"}]


def _params(**changes):
    return dataclasses.replace(Params.load("literature"), **changes)


def _full_rows(setup, params, xs, ys):
    """(A, B, C, K) of cycle.terms, in speedroot's (P, 2, n) layout."""
    t = cycle.terms(setup, params, xs, ys)
    b, c, k = t.solver_coefficients()
    return [np.moveaxis(a, -1, -2) for a in (t.amp, b, c, k)]


@pytest.mark.parametrize("changes", VARIANTS, ids=lambda c: ",".join(c) or "default")
def test_lean_terms_equal_the_cycle_terms(changes):
    setup, _ = load()
    params = _params(**changes)
    model = strength.for_setup(setup, params)
    lean = speedroot.rows(setup, params, XS, YS, model=model, dtype=np.float64)
    for name, got, want in zip("ABCK", (lean.amp, lean.b, lean.c, lean.k),
                               _full_rows(setup, params, XS, YS), strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12, err_msg=name)
    reach = cycle.terms(setup, params, XS, YS).reach
    np.testing.assert_array_equal(lean.reach_any, reach.any(axis=-1))


def test_lean_kinematics_equal_the_annex_kinematics():
    setup, params = load()
    xx, yy = np.meshgrid(np.linspace(-0.4, 0.4, 41), np.linspace(-0.2, 0.7, 46))
    full = kinematics.for_setup(setup, xx.ravel(), yy.ravel())
    lean = speedroot.lean_kinematics(setup, params, xx.ravel(), yy.ravel(), dtype=np.float64)
    np.testing.assert_array_equal(lean.reachable, full.reachable)
    m = full.reachable
    for name in ("delta", "gamma", "d_delta", "d_gamma"):
        np.testing.assert_allclose(getattr(lean, name)[m], getattr(full, name)[m], rtol=1e-9,
                                   atol=1e-9, err_msg=name)
        assert np.isfinite(getattr(lean, name)).all(), name


def test_lean_kinematics_take_one_torso_angle_per_position():
    """The sprint's rows: a torso angle per position, as kinematics.arm takes it; an angle
    outside limits.torso_deg reaches nothing."""
    setup, params = load()
    lo, hi = setup.limits.torso_deg
    betas = np.deg2rad(np.array([lo, 0.5 * (lo + hi), hi, hi + 5.0, lo - 5.0, lo, hi, 0.3 * hi]))
    full = kinematics.for_setup(setup, XS, YS, beta_rad=betas)
    lean = speedroot.lean_kinematics(setup, params, XS, YS, dtype=np.float64, beta_rad=betas)
    np.testing.assert_array_equal(lean.reachable, full.reachable)
    assert not lean.reachable[3].any() and not lean.reachable[4].any()
    assert lean.reachable[[0, 1, 2]].any(axis=1).all()
    m = full.reachable
    for name in ("delta", "gamma", "d_delta", "d_gamma"):
        np.testing.assert_allclose(getattr(lean, name)[m], getattr(full, name)[m], rtol=1e-9,
                                   atol=1e-9, err_msg=name)


@pytest.mark.parametrize("changes", VARIANTS, ids=lambda c: ",".join(c) or "default")
def test_newton_root_equals_a_plain_bisection_of_the_cycle_terms(changes):
    """v_max from the lean terms = 60 halvings of W(v) - E_n(v) on cycle.terms (float64)."""
    setup, _ = load()
    params = _params(**changes)
    t = cycle.terms(setup, params, XS, YS)
    if params.energy_per == "push_arc":
        n = t.reach.sum(axis=-1)
        t = cycle.scale_work(t, np.where(n > 0, 360 / np.maximum(n, 1), 0))
    e0, e2 = energy_needed_coefficients(setup)
    lo, hi = np.zeros(XS.size), np.full(XS.size, 20.0)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        up = cycle.work(t, mid) > e0 + e2 * mid * mid
        lo, hi = np.where(up, mid, lo), np.where(up, hi, mid)
    got = longdist.max_speed(setup, params, XS, YS)
    np.testing.assert_allclose(got.v_max_m_s, 0.5 * (lo + hi), atol=1e-8)
    assert set(got.reason[got.v_max_m_s == 0]) <= {"no_reach", "too_weak"}
    assert (got.reason[got.v_max_m_s > 0] == "").all()


def test_float32_maps_within_1e5_m_s_of_float64(paper):
    setup, params = paper
    yy, xx = np.meshgrid(grid_mm(200, 500, 10), grid_mm(-100, 200, 10), indexing="ij")
    a = longdist.max_speed(setup, params, xx / 1000, yy / 1000, dtype=np.float64).v_max_m_s
    b = longdist.max_speed(setup, params, xx / 1000, yy / 1000, dtype=np.float32).v_max_m_s
    assert np.max(np.abs(a - b)) < 1e-5
    big = np.full(speedroot.FLOAT32_FROM, 0.08), np.full(speedroot.FLOAT32_FROM, 0.332)
    v_auto = longdist.max_speed(setup, params, *big).v_max_m_s
    v_one = float(longdist.max_speed(setup, params, 0.08, 0.332).v_max_m_s)
    assert np.all(np.abs(v_auto - v_one) < 1e-5)   # a map is solved in float32, to 1e-5 m/s


def test_speed_map_energy_is_w_at_the_speed_from_the_same_terms(paper):
    setup, params = paper
    m = longdist.speed_map(setup, params, [0, 40, 80], [300, 332], speed_m_s=8.0)
    t = cycle.terms(setup, params, np.array([0.0, 0.04, 0.08]), np.full(3, 0.332))
    np.testing.assert_allclose(m.energy_J[1], cycle.work(t, 8.0), rtol=1e-12)


def test_table_torque_model_takes_the_cycle_terms_path(tmp_path, paper):
    """A non-separable model is refused by the lean terms and solved by bisection instead."""
    setup, params = paper
    held = dataclasses.replace(params, velocity_hold_deg_s=400.0)
    model = strength.for_setup(setup, held)
    assert not model.separable
    with pytest.raises(ValueError, match="not separable"):
        speedroot.rows(setup, held, XS, YS, model=model)
    v = longdist.max_speed(setup, held, 0.08, 0.332).v_max_m_s
    assert 0 < float(v) < 30


def test_map_csv_text_is_what_pandas_writes(paper):
    setup, params = paper
    m = longdist.speed_map(setup, params, [-10, 0, 40], [300, 332.5])
    want = m.to_frame().drop(columns="reason").round(6).to_csv(index=False, lineterminator="\n")
    assert m.to_csv() == want


def test_cli_map_does_not_import_pandas(tmp_path):
    """`rcmodel map` starts without pandas (its import costs as much as a small map)."""
    import subprocess
    import sys

    code = ("import sys; from rcmodel.apps import cli; "
            f"rc = cli.main(['map', '--x-mm', '0', '10', '--y-mm', '300', '310', '--step-mm', '5',"
            f" '--csv', {str(tmp_path / 'm.csv')!r}]); "
            "print(rc, 'pandas' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["0", "False"]
    assert (tmp_path / "m.csv").read_text().startswith("x_mm,y_mm,v_max_m_s,energy_J\n")
