"""Arm kinematics on the pushrim: the Annex formulas of Loiseau et al. (2022).

Conventions (ARCHITECTURE.md): origin at the rear-wheel centre, +X forward, +Y up, angles counter-clockwise
from +X. The hand sits on the pushrim at absolute angle alpha + 90 deg (alpha = 0 is top dead centre,
90 deg rear, 180 deg bottom, 270 deg front). Forward rolling turns the rim clockwise, so during a
push the hand moves towards decreasing alpha at the wheel's angular speed v / R_wheel.

All functions take SI inputs (m, rad) and broadcast: shoulder coordinates of any shape ``S`` against
an alpha vector of length ``n`` give arrays of shape ``S + (n,)``; no Python loop over positions.

Annex (literal), with R = R_mc the pushrim radius:

.. math::

    inc = \\arctan(Y_s / X_s),\\quad D = \\sqrt{X_s^2 + Y_s^2},\\quad \\nu = \\alpha + \\pi/2 - inc

    L = \\sqrt{R^2 + D^2 - 2 D R \\cos\\nu},\\quad
    \\theta = -\\arccos\\frac{L_a^2 + L_f^2 - L^2}{2 L_a L_f}

    \\psi = -\\arctan\\frac{R \\sin\\nu}{D - R\\cos\\nu},\\quad
    \\mu = -\\arccos\\frac{L^2 + L_a^2 - L_f^2}{2 L_a L} + \\psi,\\quad
    \\varphi = \\mu + \\theta,\\quad \\delta = inc + \\mu - \\beta

Choices (tested, documented in the book's methods page):

* ``inc`` uses ``atan2(Y, X)`` by default; the literal ``arctan(Y/X)`` (``inc_form="literal"``) is
  wrong by pi for shoulders behind the axle (X < 0), where it then finds no reach.
* ``psi`` uses ``atan2(R sin nu, D - R cos nu)``, equal to the Annex's arctan whenever the shoulder is
  outside the pushrim (D > R), and continuous when it is not.
* Joint angular rates are the exact derivatives d(delta)/d(alpha) and d(gamma)/d(alpha) of the Annex
  formulas (the paper differentiates with "a second point close to the first one"; this is its limit).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: The paper's discretisation: 360 points, one per degree (sec. 2.1).
ALPHA_DEG = np.arange(360, dtype=float)
ALPHA_RAD = np.deg2rad(ALPHA_DEG)
STEP_RAD = np.deg2rad(1.0)
#: The paper's joint ranges (sec. 2.3) [rad]: torso beta, shoulder delta, interior elbow gamma.
PAPER_TORSO_RAD = (np.deg2rad(20.0), np.deg2rad(45.0))
PAPER_SHOULDER_RAD = (np.deg2rad(-30.0), np.deg2rad(170.0))
PAPER_ELBOW_RAD = (np.deg2rad(20.0), np.deg2rad(175.0))


@dataclass(frozen=True)
class ArmKinematics:
    """Annex angles over alpha for one or many shoulder positions (arrays of shape ``S + (n,)``).

    Angles in rad, lengths in m. ``gamma`` is the interior elbow angle (= -theta, pi = straight);
    ``d_delta`` and ``d_gamma`` are derivatives with respect to alpha [rad/rad]. ``triangle`` says
    where the arm triangle closes (both arccos arguments in [-1, 1]); ``reachable`` adds the joint
    limits. Outside ``triangle`` the angles are those of the clipped triangle (finite, never NaN).
    """

    alpha: np.ndarray
    inc: np.ndarray
    D: np.ndarray
    nu: np.ndarray
    L: np.ndarray
    theta: np.ndarray
    psi: np.ndarray
    mu: np.ndarray
    phi: np.ndarray
    delta: np.ndarray
    gamma: np.ndarray
    d_delta: np.ndarray
    d_gamma: np.ndarray
    triangle: np.ndarray
    reachable: np.ndarray


def travel_angle_deg(alpha_deg):
    """The one converter from the hand's alpha to the angle along its travel [deg]:
    (360 - alpha) mod 360, from top dead centre in the push direction.

    Every ``catch_deg`` and ``release_deg`` the package emits is alpha (the hand on the rim at
    absolute angle alpha + 90 deg; alpha grows towards the rear while the hand pushes towards
    decreasing alpha). A measured angle "from the top, in the push direction" is this one: the
    validation tables show it as ``catch_travel_deg`` / ``release_travel_deg``.

    >>> float(travel_angle_deg(260.0)), float(travel_angle_deg(70.0))
    (100.0, 290.0)
    """
    return np.mod(360.0 - np.asarray(alpha_deg, float), 360.0)


def inclination(shoulder_x_m, shoulder_y_m, *, inc_form: str = "atan2"):
    """Annex ``inc`` [rad]: direction of the shoulder seen from the wheel centre.

    ``inc_form="atan2"`` gives the true polar angle; ``"literal"`` is the Annex's arctan(Y/X)
    (equal for X > 0, off by pi for X < 0).
    """
    x = np.asarray(shoulder_x_m, dtype=float)
    y = np.asarray(shoulder_y_m, dtype=float)
    if inc_form == "atan2":
        return np.arctan2(y, x)
    if inc_form == "literal":
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.arctan(y / x)
    raise ValueError(f"inc_form = {inc_form!r}: allowed 'atan2' or 'literal'")


def shoulder_from_pelvis(pelvis_x_m, pelvis_y_m, beta_rad, torso_length_m):
    """Sprint model: shoulder centre from pelvis and torso angle (Annex).

    .. math:: X_s = L_t \\cos\\beta - X_p,\\qquad Y_s = L_t \\sin\\beta + Y_p

    ``X_pelvis`` is measured backwards from the wheel centre (the Annex subtracts it). Broadcasts.
    """
    beta = np.asarray(beta_rad, dtype=float)
    return (torso_length_m * np.cos(beta) - np.asarray(pelvis_x_m, dtype=float),
            torso_length_m * np.sin(beta) + np.asarray(pelvis_y_m, dtype=float))


def arm(
    shoulder_x_m,
    shoulder_y_m,
    *,
    arm_length_m: float,
    forearm_length_m: float,
    rim_radius_m: float,
    beta_rad=PAPER_TORSO_RAD[0],
    shoulder_limits_rad=PAPER_SHOULDER_RAD,
    elbow_limits_rad=PAPER_ELBOW_RAD,
    torso_limits_rad=PAPER_TORSO_RAD,
    alpha_rad=ALPHA_RAD,
    inc_form: str = "atan2",
    dtype=np.float64,
) -> ArmKinematics:
    """Annex kinematics and reach mask for shoulder positions against alpha.

    Parameters
    ----------
    shoulder_x_m, shoulder_y_m : array_like
        Shoulder centre relative to the rear-wheel centre [m], any (broadcastable) shape ``S``.
    arm_length_m, forearm_length_m : float
        Segment lengths L_arm and L_forearm (shoulder-elbow, elbow-hand) [m].
    rim_radius_m : float
        Pushrim radius R_mc [m].
    beta_rad : array_like
        Torso angle to the horizontal [rad], broadcast against ``S``.
    shoulder_limits_rad, elbow_limits_rad, torso_limits_rad : (float, float)
        Ranges of delta, of the interior elbow angle gamma and of beta [rad].
    alpha_rad : array_like
        Hand positions on the rim [rad] (default: the paper's 360 points, 1 deg apart).
    inc_form : {"atan2", "literal"}
        See :func:`inclination`.
    dtype : numpy dtype
        ``np.float32`` is ~5x faster for the big maps (angles good to ~1e-6 rad).

    Returns
    -------
    ArmKinematics
        Arrays of shape ``S + (n_alpha,)``.

    Examples
    --------
    >>> k = arm(0.080, 0.332, arm_length_m=0.25, forearm_length_m=0.30, rim_radius_m=0.175)
    >>> k.delta.shape, bool(k.reachable[90]), bool(k.reachable[0])
    ((360,), True, False)
    """
    la, lf, r = float(arm_length_m), float(forearm_length_m), float(rim_radius_m)
    xs = np.asarray(shoulder_x_m, dtype=float)[..., None]
    ys = np.asarray(shoulder_y_m, dtype=float)[..., None]
    beta = np.asarray(beta_rad, dtype=float)[..., None]
    inc = inclination(xs, ys, inc_form=inc_form).astype(dtype)
    dist = np.hypot(xs, ys).astype(dtype)
    alpha = np.asarray(alpha_rad, dtype=float)
    # nu = alpha + pi/2 - inc; cos/sin through the angle-sum rule so that the transcendental
    # functions run on the short alpha and position vectors, not on the full grid.
    a90 = alpha + np.pi / 2
    ca, sa = np.cos(a90).astype(dtype), np.sin(a90).astype(dtype)
    ci, si = np.cos(inc), np.sin(inc)
    cos_nu = ca * ci + sa * si
    sin_nu = sa * ci - ca * si
    nu = (a90.astype(dtype) - inc)
    L2 = r * r + dist * dist - 2 * dist * r * cos_nu
    L = np.sqrt(np.maximum(L2, 0))
    L_safe = np.maximum(L, np.finfo(dtype).tiny)
    c_gamma = (la * la + lf * lf - L2) / (2 * la * lf)
    c_eps = (L2 + la * la - lf * lf) / (2 * la * L_safe)
    triangle = (np.abs(c_gamma) <= 1) & (np.abs(c_eps) <= 1)
    c_gamma = np.clip(c_gamma, -1, 1)
    c_eps = np.clip(c_eps, -1, 1)
    gamma = np.arccos(c_gamma)
    eps = np.arccos(c_eps)
    # psi: Annex arctan(R sin nu / (D - R cos nu)), written with atan2 (same value for D > R)
    psi = -np.arctan2(r * sin_nu, dist - r * cos_nu)
    mu = -eps + psi
    theta = -gamma
    phi = mu + theta
    delta = inc + mu - beta.astype(dtype)

    # exact derivatives with respect to alpha (d nu / d alpha = 1)
    dL = dist * r * sin_nu / L_safe
    s_gamma = np.sqrt(np.maximum(1 - c_gamma * c_gamma, 0))
    s_eps = np.sqrt(np.maximum(1 - c_eps * c_eps, 0))
    tiny = np.finfo(dtype).tiny
    # rates are set to 0 where the triangle does not close (they are infinite at its edge)
    s_gamma = np.where(triangle, s_gamma, 1)
    s_eps = np.where(triangle, s_eps, 1)
    d_gamma = np.where(triangle, L * dL / (la * lf * np.maximum(s_gamma, tiny)), 0)
    d_ceps = (L2 - la * la + lf * lf) / (2 * la * L_safe * L_safe) * dL
    d_eps = np.where(triangle, -d_ceps / np.maximum(s_eps, tiny), 0)
    d_psi = -(dist * r * cos_nu - r * r) / np.maximum(L2, tiny)
    d_delta = -d_eps + d_psi

    lo_s, hi_s = shoulder_limits_rad
    lo_e, hi_e = elbow_limits_rad
    lo_t, hi_t = torso_limits_rad
    eps_tol = 1e-9
    reach = (
        triangle
        & (gamma >= lo_e - eps_tol) & (gamma <= hi_e + eps_tol)
        & (delta >= lo_s - eps_tol) & (delta <= hi_s + eps_tol)
        & (beta >= lo_t - eps_tol) & (beta <= hi_t + eps_tol)
    )
    if inc_form == "literal":
        reach &= np.isfinite(inc)
    return ArmKinematics(
        alpha=np.broadcast_to(alpha.astype(dtype), nu.shape), inc=np.broadcast_to(inc, nu.shape),
        D=np.broadcast_to(dist, nu.shape), nu=nu, L=L, theta=theta, psi=psi, mu=mu, phi=phi,
        delta=delta, gamma=gamma, d_delta=d_delta, d_gamma=d_gamma, triangle=triangle,
        reachable=reach,
    )


def forward(shoulder_x_m, shoulder_y_m, beta_rad, delta_rad, theta_rad, *, arm_length_m,
            forearm_length_m):
    """Elbow and hand positions from the torso angle and the two joint angles.

    The trunk line from shoulder to pelvis points at beta + pi; the upper arm is delta further
    counter-clockwise (delta = shoulder flexion), and the forearm turns by pi + theta from the upper
    arm (theta = -gamma, the Annex's elbow angle):

    .. math:: E = S + L_a\\,u(\\beta + \\pi + \\delta),\\qquad H = E + L_f\\,u(\\beta + \\delta + \\theta)

    with u(a) = (cos a, sin a). Returns ``(elbow_xy, hand_xy)``, each of shape ``(..., 2)`` [m].
    """
    xs, ys = np.asarray(shoulder_x_m, float), np.asarray(shoulder_y_m, float)
    a_arm = np.asarray(beta_rad, float) + np.pi + np.asarray(delta_rad, float)
    a_fore = a_arm + np.pi + np.asarray(theta_rad, float)
    ex = xs + arm_length_m * np.cos(a_arm)
    ey = ys + arm_length_m * np.sin(a_arm)
    hx = ex + forearm_length_m * np.cos(a_fore)
    hy = ey + forearm_length_m * np.sin(a_fore)
    return np.stack([ex, ey], axis=-1), np.stack([hx, hy], axis=-1)


def contact_runs(alpha_deg, reachable) -> list[list[float]]:
    """Runs of consecutive reachable alpha as ``[[start_deg, end_deg], ...]`` (1-D input).

    A run that wraps through 0/360 deg is reported with ``end < start`` (e.g. ``[300, 40]``).
    """
    a = np.asarray(alpha_deg, float)
    m = np.asarray(reachable, bool)
    if not m.any():
        return []
    if m.all():
        return [[float(a[0]), float(a[-1])]]
    idx = np.flatnonzero(m)
    breaks = np.flatnonzero(np.diff(idx) > 1)
    starts = np.r_[idx[0], idx[breaks + 1]]
    ends = np.r_[idx[breaks], idx[-1]]
    runs = [[float(a[s]), float(a[e])] for s, e in zip(starts, ends, strict=True)]
    if len(runs) > 1 and m[0] and m[-1]:
        first = runs.pop(0)
        runs[-1][1] = first[1]
    return runs


def for_setup(setup, shoulder_x_m, shoulder_y_m, *, beta_rad=None, inc_form="atan2",
              dtype=np.float64, alpha_rad=ALPHA_RAD, shoulder_x="forward") -> ArmKinematics:
    """:func:`arm` with lengths and limits taken from a :class:`rcmodel.inputs.config.Setup`.

    ``beta_rad`` defaults to the seat's torso angle (the long-distance model's fixed trunk).
    ``shoulder_x="backward"`` reads the given X as counted backwards from the axle (the shoulder
    sits at -X in our frame; a reading of the paper's labels, ``Params.shoulder_x``).
    """
    if shoulder_x == "backward":
        shoulder_x_m = -np.asarray(shoulder_x_m, dtype=float)
    elif shoulder_x != "forward":
        raise ValueError(f"shoulder_x = {shoulder_x!r}: allowed 'forward' or 'backward'")
    a, c, lim = setup.athlete, setup.chair, setup.limits
    beta = np.deg2rad(setup.seat.torso_deg) if beta_rad is None else beta_rad
    return arm(
        shoulder_x_m, shoulder_y_m,
        arm_length_m=a.arm_length_m, forearm_length_m=a.forearm_length_m,
        rim_radius_m=c.rim_radius_m, beta_rad=beta,
        shoulder_limits_rad=tuple(np.deg2rad(lim.shoulder_deg)),
        elbow_limits_rad=tuple(np.deg2rad(lim.elbow_deg)),
        torso_limits_rad=tuple(np.deg2rad(lim.torso_deg)),
        alpha_rad=alpha_rad, inc_form=inc_form, dtype=dtype,
    )


def contact_window_deg(reachable, alpha_label="ours") -> tuple[float, float]:
    """(from, to) of the contact window [deg], as :func:`contact_runs` reports it (first run's start,
    last run's end; NaN when the hand never holds the rim).

    ``alpha_label="along_push"`` gives it in a frame whose alpha counts from the top along the
    push, alpha' = 360 - alpha (our push runs towards decreasing alpha): our 100-290 deg is
    that frame's 70-260 deg.
    """
    runs = contact_runs(ALPHA_DEG, reachable)
    if not runs:
        return float("nan"), float("nan")
    start, end = runs[0][0], runs[-1][1]
    if alpha_label == "along_push":
        return (360.0 - end) % 360.0, (360.0 - start) % 360.0
    if alpha_label != "ours":
        raise ValueError(f"alpha_label = {alpha_label!r}: allowed 'ours' or 'along_push'")
    return start, end
