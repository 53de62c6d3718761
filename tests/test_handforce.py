"""Hand force on the rim: virtual work, the paper model's limit, contact rules, optimality."""

import math

import numpy as np
import pytest

from rcmodel.model.body import handforce, kinematics
from rcmodel.model.body.kinematics import STEP_RAD
from rcmodel.model.paper import cycle
from rcmodel.model.push import stroke


def test_virtual_work_tangential_force_times_rim_travel(paper):
    """F = J^-T tau (explicit 2x2 solve): F_t x rim travel = tau . dq with the Annex's dq/dalpha."""
    setup, params = paper
    k = kinematics.for_setup(setup, 0.08, 0.332)
    beta = math.radians(setup.seat.torso_deg)
    geo = handforce.geometry(k, arm_length_m=0.25, forearm_length_m=0.30, beta_rad=beta)
    rng = np.random.default_rng(1)
    r = setup.chair.rim_radius_m
    checked = 0
    for i in np.flatnonzero(k.reachable)[::9]:
        tau = rng.uniform(-60, 60, 2)
        J = handforce.jacobian(beta, k.delta[i], k.theta[i], 0.25, 0.30)
        F = np.linalg.solve(J.T, tau)
        t, n = handforce.rim_directions(k.alpha[i])
        # the hand moves towards decreasing alpha: dq = -dq/dalpha x 1 deg
        dq = -np.array([k.d_delta[i], -k.d_gamma[i]]) * STEP_RAD
        assert (F @ t) * r * STEP_RAD == pytest.approx(tau @ dq, rel=1e-9, abs=1e-12)
        assert F @ t == pytest.approx(geo.a[i] @ tau, rel=1e-9, abs=1e-9)
        assert F @ n == pytest.approx(geo.b[i] @ tau, rel=1e-9, abs=1e-9)
        checked += 1
    assert checked > 20


@pytest.mark.parametrize("v", [0.0, 4.0, 8.0])
def test_free_contact_gives_the_paper_step_energy(paper, v):
    """Without a contact rule the best pair is the paper model's concentric step energy."""
    setup, params = paper
    p = params.replace(hand_contact="free")
    t = stroke.terms(setup, p, 0.08, 0.332)
    f = stroke.force(t, np.array([[v]])).f_t_N[0, ::2][: t.n_nodes[0]]
    paper_step = cycle.evaluate(setup, params, 0.08, 0.332, v).step_energy_J
    alpha = np.rint(t.alpha_deg[0, ::2][: t.n_nodes[0]]).astype(int)
    np.testing.assert_allclose(f * setup.chair.rim_radius_m * STEP_RAD, paper_step[alpha],
                               rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("rule", ["grip", "press"])
def test_best_pair_is_admissible_and_beats_every_sampled_pair(rule):
    rng = np.random.default_rng(7)
    n = 400
    a, b = rng.normal(0, 5, (n, 2)), rng.normal(0, 5, (n, 2))
    lo, hi = -rng.uniform(0, 80, (n, 2)), rng.uniform(0, 80, (n, 2))
    mu = 1.5
    res = handforce.best_torques(a, b, lo, hi, hand_contact=rule, grip_coefficient=mu)
    tau = res.tau_Nm
    assert (tau >= lo - 1e-9).all() and (tau <= hi + 1e-9).all()
    assert (res.f_t_N >= 0).all()
    assert np.all(res.effectiveness <= 1 + 1e-12)
    if rule == "grip":
        assert (res.f_t_N <= mu * res.f_n_N + 1e-7).all()
    else:
        assert (res.f_n_N >= -1e-7).all()
    # brute force over a 201 x 201 grid of each box
    g = np.linspace(0, 1, 201)
    for i in range(0, n, 40):
        t0, t1 = np.meshgrid(lo[i, 0] + g * (hi[i, 0] - lo[i, 0]), lo[i, 1] + g * (hi[i, 1] - lo[i, 1]))
        ft = a[i, 0] * t0 + a[i, 1] * t1
        fn = b[i, 0] * t0 + b[i, 1] * t1
        ok = ft <= mu * fn if rule == "grip" else fn >= 0
        sampled = np.max(np.where(ok, ft, 0.0))
        assert sampled <= res.f_t_N[i] + 1e-9
        assert res.f_t_N[i] <= sampled + 0.02 * np.abs(a[i]) @ (hi[i] - lo[i]) + 1e-9


def test_out_of_plane_factor_scales_force_and_effectiveness():
    a, b = np.array([[2.0, -3.0]]), np.array([[1.0, 4.0]])
    lo, hi = np.array([[-50.0, -40.0]]), np.array([[60.0, 30.0]])
    full = handforce.best_torques(a, b, lo, hi)
    part = handforce.best_torques(a, b, lo, hi, out_of_plane_factor=0.8)
    assert part.f_t_N[0] == pytest.approx(0.8 * full.f_t_N[0])
    assert part.effectiveness[0] == pytest.approx(0.8 * full.effectiveness[0])


def test_push_sign_rule_bounds():
    iso = np.full((2, 2), 10.0)
    conc = np.full((2, 2), 5.0)
    lo, hi = handforce.torque_bounds(iso, conc, np.array([1.0, -1.0]), "push")
    assert lo.tolist() == [0.0, -5.0] and hi.tolist() == [5.0, 0.0]
    lo, hi = handforce.torque_bounds(iso, conc, np.array([1.0, -1.0]))
    assert lo.tolist() == [-10.0, -5.0] and hi.tolist() == [5.0, 10.0]


@pytest.mark.parametrize("hold_deg_s", [None, 400.0])
@pytest.mark.parametrize("sign_rule", ["concentric", "push"])
@pytest.mark.parametrize("rule", ["grip", "press", "free"])
def test_model_force_equals_bounds_and_best_pair_from_the_torque_model(paper, rule, sign_rule,
                                                                        hold_deg_s):
    """stroke.force (speed-independent parts computed once per terms) against the plain
    route at every point: each actuator's torque from the torque model at the joint speed the
    rim imposes, torque_bounds, best_torques. hold_deg_s: the held velocity factor (the
    non-separable branch)."""
    setup, params = paper
    p = params.replace(hand_contact=rule, sign_rule=sign_rule, velocity_hold_deg_s=hold_deg_s)
    t = stroke.terms(setup, p, np.array([0.08, -0.05]), np.array([0.332, 0.45]))
    model = t.model
    assert model.separable == (hold_deg_s is None)
    ratio = setup.chair.rim_radius_m / setup.chair.wheel_radius_m
    for v in (0.0, 3.0, 9.0):
        got = stroke.force(t, np.full((2, 1), v))
        qdot = t.a * v * ratio
        act = np.arange(4).reshape(2, 2)
        iso = model.torque(act, t.q[..., None], 0.0)
        conc = model.torque(act, t.q[..., None], np.abs(qdot)[..., None] * p.velocity_scale)
        lo, hi = handforce.torque_bounds(iso, conc, qdot, sign_rule)
        ref = handforce.best_torques(t.a, t.b, lo, hi, hand_contact=rule, grip_coefficient=1.5)
        scale = np.abs(ref.f_t_N).max()
        assert scale > 10
        for f in ("f_t_N", "f_n_N", "f_abs_N"):
            np.testing.assert_allclose(getattr(got, f), getattr(ref, f), rtol=0,
                                       atol=1e-9 * scale, err_msg=f"{f} at v = {v}")
        np.testing.assert_allclose(stroke.tangential_force(t, np.full((2, 1), v)), ref.f_t_N,
                                   rtol=0, atol=1e-9 * scale)
