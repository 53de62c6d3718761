"""The Annex kinematics: hand-computed values, closure on the rim, reach window, broadcasting."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rcmodel.apps import cli
from rcmodel.model.body import kinematics
from rcmodel.model.body.kinematics import arm, forward

LA, LF, R = 0.250, 0.300, 0.175  # paper sec. 2.3
BETA = math.radians(20.0)


def test_annex_by_hand_at_top_dead_centre():
    """Shoulder (0, 400) mm, alpha = 0: the hand is at the rim's top, straight below the shoulder.

    inc = 90 deg, D = 400, nu = 0 + 90 - 90 = 0, L = 400 - 175 = 225 mm;
    theta = -acos((250^2 + 300^2 - 225^2) / (2*250*300)) = -acos(101875/150000) = -47.222 deg;
    psi = -atan(0 / (400 - 175)) = 0;
    mu = -acos((225^2 + 250^2 - 300^2) / (2*250*225)) + 0 = -acos(23125/112500) = -78.138 deg;
    phi = mu + theta = -125.360 deg; delta = inc + mu - beta = 90 - 78.138 - 20 = -8.138 deg.
    """
    k = arm(0.0, 0.400, arm_length_m=LA, forearm_length_m=LF, rim_radius_m=R, beta_rad=BETA,
            alpha_rad=np.array([0.0]))
    assert math.degrees(k.nu[0]) == pytest.approx(0.0, abs=1e-9)
    assert k.L[0] * 1000 == pytest.approx(225.0, abs=1e-9)
    assert math.degrees(k.theta[0]) == pytest.approx(-47.222, abs=1e-3)
    assert math.degrees(k.psi[0]) == pytest.approx(0.0, abs=1e-9)
    assert math.degrees(k.mu[0]) == pytest.approx(-78.138, abs=1e-3)
    assert math.degrees(k.phi[0]) == pytest.approx(-125.360, abs=1e-3)
    assert math.degrees(k.delta[0]) == pytest.approx(-8.138, abs=1e-3)


def test_annex_by_hand_at_the_rear():
    """Shoulder (0, 400) mm, alpha = 90 deg: the hand is at (-175, 0) mm.

    nu = 90 deg, L = sqrt(175^2 + 400^2) = 436.606 mm; psi = -atan(175/400) = -23.629 deg;
    theta = -acos((62500 + 90000 - 190625) / 150000) = -acos(-0.254167) = -104.725 deg;
    mu = -acos((190625 + 62500 - 90000) / (2*250*436.606)) + psi = -41.648 - 23.629 = -65.277 deg;
    delta = 90 - 65.277 - 20 = 4.723 deg.
    """
    k = arm(0.0, 0.400, arm_length_m=LA, forearm_length_m=LF, rim_radius_m=R, beta_rad=BETA,
            alpha_rad=np.array([math.pi / 2]))
    assert k.L[0] * 1000 == pytest.approx(436.606, abs=1e-3)
    assert math.degrees(k.psi[0]) == pytest.approx(-23.629, abs=1e-3)
    assert math.degrees(k.theta[0]) == pytest.approx(-104.725, abs=1e-3)
    assert math.degrees(k.mu[0]) == pytest.approx(-65.277, abs=1e-3)
    assert math.degrees(k.delta[0]) == pytest.approx(4.723, abs=1e-3)
    assert bool(k.reachable[0])


@settings(max_examples=200, deadline=None)
@given(x=st.floats(-0.3, 0.45), y=st.floats(0.0, 0.6), beta_deg=st.floats(20, 45),
       alpha=st.integers(0, 359))
def test_forward_kinematics_lands_on_the_rim(x, y, beta_deg, alpha):
    """Hand rebuilt from (beta, delta, theta) is on the rim at alpha + 90 deg (<= 1e-9 m)."""
    beta = math.radians(beta_deg)
    k = arm(x, y, arm_length_m=LA, forearm_length_m=LF, rim_radius_m=R, beta_rad=beta)
    if not k.triangle[alpha]:
        return
    elbow, hand = forward(x, y, beta, k.delta[alpha], k.theta[alpha], arm_length_m=LA,
                          forearm_length_m=LF)
    a = math.radians(alpha) + math.pi / 2
    assert math.hypot(hand[0] - R * math.cos(a), hand[1] - R * math.sin(a)) <= 1e-9
    assert math.hypot(elbow[0] - x, elbow[1] - y) == pytest.approx(LA, abs=1e-12)


def test_reach_window_at_the_paper_optimum():
    """Independent check of the Annex: shoulder (80, 332) mm, beta 20 deg reaches alpha 65-343 deg.

    The paper reports contact 70-260 deg (Fig. 4): see the book's discrepancy page.
    """
    k = arm(0.080, 0.332, arm_length_m=LA, forearm_length_m=LF, rim_radius_m=R, beta_rad=BETA)
    assert kinematics.contact_runs(kinematics.ALPHA_DEG, k.reachable) == [[65.0, 343.0]]
    # both ends are cut by the shoulder limit delta >= -30 deg
    assert math.degrees(k.delta[64]) < -30 < math.degrees(k.delta[65])
    assert math.degrees(k.delta[344]) < -30 < math.degrees(k.delta[343])


def test_literal_arctan_loses_shoulders_behind_the_axle():
    """Annex arctan(Y/X) is off by pi for X < 0: no reach there; atan2 reaches."""
    kw = dict(arm_length_m=LA, forearm_length_m=LF, rim_radius_m=R, beta_rad=BETA)
    assert arm(-0.05, 0.30, **kw).reachable.any()
    assert not arm(-0.05, 0.30, inc_form="literal", **kw).reachable.any()
    # identical where X > 0
    a, b = arm(0.08, 0.332, **kw), arm(0.08, 0.332, inc_form="literal", **kw)
    np.testing.assert_allclose(a.delta, b.delta, atol=1e-12)


def test_broadcasting_over_a_grid_equals_pointwise():
    xs = np.array([[-0.05, 0.0, 0.08], [0.1, 0.15, 0.2]])
    ys = np.array([[0.30], [0.35]])
    kw = dict(arm_length_m=LA, forearm_length_m=LF, rim_radius_m=R, beta_rad=BETA)
    k = arm(xs, ys, **kw)
    assert k.delta.shape == (2, 3, 360)
    one = arm(0.15, 0.35, **kw)
    np.testing.assert_allclose(k.delta[1, 1], one.delta, atol=1e-12)
    np.testing.assert_array_equal(k.reachable[1, 1], one.reachable)


def test_rates_are_the_derivatives_of_the_angles():
    kw = dict(arm_length_m=LA, forearm_length_m=LF, rim_radius_m=R, beta_rad=BETA)
    a = kinematics.ALPHA_RAD
    h = 1e-6
    k = arm(0.08, 0.332, **kw)
    kp, km = arm(0.08, 0.332, alpha_rad=a + h, **kw), arm(0.08, 0.332, alpha_rad=a - h, **kw)
    m = k.reachable
    np.testing.assert_allclose(k.d_delta[m], ((kp.delta - km.delta) / (2 * h))[m], atol=1e-6)
    np.testing.assert_allclose(k.d_gamma[m], ((kp.gamma - km.gamma) / (2 * h))[m], atol=1e-6)


def test_sprint_mapping_pelvis_to_shoulder():
    """Annex: X_s = 550 cos 20 - 100 = 516.831 - 100 = 416.831 mm, Y_s = 550 sin 20 + 50 = 238.1 mm."""
    x, y = kinematics.shoulder_from_pelvis(0.100, 0.050, BETA, 0.550)
    assert x * 1000 == pytest.approx(416.831, abs=1e-3)
    assert y * 1000 == pytest.approx(238.1111, abs=1e-3)


def test_float32_matches_float64():
    kw = dict(arm_length_m=LA, forearm_length_m=LF, rim_radius_m=R, beta_rad=BETA)
    a, b = arm(0.08, 0.332, **kw), arm(0.08, 0.332, dtype=np.float32, **kw)
    np.testing.assert_allclose(b.delta, a.delta, atol=2e-5)
    assert (a.reachable != b.reachable).sum() <= 1


def test_contact_runs_wrap_around():
    m = np.zeros(360, bool)
    m[300:] = True
    m[:40] = True
    assert kinematics.contact_runs(kinematics.ALPHA_DEG, m) == [[300.0, 39.0]]
    assert kinematics.contact_runs(kinematics.ALPHA_DEG, np.zeros(360, bool)) == []


def test_cli_kinematics_prints_360_rows(capsys):
    assert cli.main(["kinematics", "--shoulder-mm", "80", "332", "--beta-deg", "20",
                     "--csv", "-"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == ("alpha_deg,nu_deg,L_mm,theta_deg,psi_deg,mu_deg,phi_deg,delta_deg,"
                        "reachable")
    assert len(lines) == 361
    assert lines[1].endswith("false") and lines[91].endswith("true")


def test_cli_kinematics_csv_file_is_atomic(tmp_path):
    out = tmp_path / "k.csv"
    out.write_text("previous good content\n", encoding="utf-8")
    assert cli.main(["kinematics", "--shoulder-mm", "80", "332", "--csv", str(out)]) == 0
    assert len(out.read_text().splitlines()) == 361
    assert not list(tmp_path.glob(".k.csv.*"))
