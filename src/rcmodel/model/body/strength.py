"""Maximal joint torque T(q, omega) of the shoulder and elbow.

The paper takes "the maximal torque" of each joint from the strength literature as a function of joint
angle and angular speed (sec. 2.1, refs. 12-14) but prints no number. Here three torque models share
one interface (:class:`TorqueModel`):

``anderson`` (default)
    Anderson, Madigan & Nussbaum (2007) torque-angle-velocity form with the shoulder and elbow
    coefficients of the RBDL "Gymnast" set (Jackson 2010; Kentel et al. 2011), literature.md sec. 1e:

    .. math:: T = s \\cdot C_1 m g h \\cdot \\max(0, \\cos(C_2 (q - C_3))) \\cdot f(\\omega)

    .. math:: f(\\omega) = \\frac{2 C_4 C_5 + \\omega (C_5 - 3 C_4)}{2 C_4 C_5 + \\omega (2 C_5 - 4 C_4)},
              \\quad \\omega \\ge 0,

    the concentric branch through f(0) = 1, f(C4) = 0.75, f(C5) = 0.5 (zero at
    omega_max = 2 C4 C5 / (3 C4 - C5)), clipped at 0 above omega_max.
``separable``
    A Gaussian angle factor exp(-((q - q_opt)/w)^2) times a Hill (1 - x)/(1 + x/kappa), linear
    (1 - x) or Anderson velocity factor, x = omega / omega_max, with the RBDL Gymnast peak torque,
    omega_max, angle at peak and active width (literature.md sec. 1e-1), scaled by
    m h / (m_ref h_ref) to the athlete. For sensitivity studies.
``table``
    The athlete's own dynamometer table (CSV: joint, direction, angle_deg, velocity_deg_s,
    torque_Nm on a full angle x velocity grid per joint and direction), interpolated bilinearly.
    Outside the table: the angle is held at the nearest measured angle; above the fastest measured
    velocity the torque is extrapolated linearly from the two fastest velocities and clipped at 0;
    below the slowest it is held.

Every velocity factor of the first two models has the rational form
f(omega) = max(0, (1 + b omega) / (1 + c omega)), which the long-distance solver exploits.

Joint angles (the mapping from the Annex, tested): the shoulder angle is q_s = delta, the flexion of
the humerus from the trunk line (0 = arm along the trunk, as in the anatomical position of the
source's flexion angle); the elbow angle is q_e = pi - gamma, elbow flexion with 0 = straight (the
source's elbow-extension peak at 1.64 rad = 94 deg of flexion is where elbow extensors peak).
Positive directions are flexion for both joints.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rcmodel.errors import InputError
from rcmodel.inputs.config import DATA_DIR
from rcmodel.inputs.safeyaml import read_bounded, show, show_path

STRENGTH_DIR = DATA_DIR / "strength"
GRAVITY_M_S2 = 9.81

#: Actuator order used everywhere: index = 2 * joint + direction.
ACTUATORS = (("shoulder", "flexion"), ("shoulder", "extension"),
             ("elbow", "flexion"), ("elbow", "extension"))
SHOULDER, ELBOW = 0, 1
FLEXION, EXTENSION = 0, 1


def actuator_index(joint: str, direction: str) -> int:
    """Index of (joint, direction) in :data:`ACTUATORS`."""
    try:
        return ACTUATORS.index((joint, direction))
    except ValueError:
        raise InputError(
            f"joint/direction {joint}/{direction}: allowed shoulder|elbow and flexion|extension"
        ) from None


def anderson_velocity_factor(omega_rad_s, c4_rad_s, c5_rad_s):
    """Anderson et al. (2007) concentric velocity factor (literature.md 1e; zero-clipped).

    .. math:: f = \\frac{2 C_4 C_5 + \\omega (C_5 - 3 C_4)}{2 C_4 C_5 + \\omega (2 C_5 - 4 C_4)}

    Examples
    --------
    >>> round(float(anderson_velocity_factor(1.9045, 1.9045, 4.7626)), 12)
    0.75
    """
    b, c = anderson_coefficients(c4_rad_s, c5_rad_s)
    return rational_velocity_factor(omega_rad_s, b, c)


def anderson_coefficients(c4_rad_s, c5_rad_s):
    """(b, c) of f = (1 + b w)/(1 + c w) for Anderson's C4, C5: b=(C5-3C4)/(2C4C5), c=(2C5-4C4)/(2C4C5)."""
    c4, c5 = np.asarray(c4_rad_s, float), np.asarray(c5_rad_s, float)
    den = 2 * c4 * c5
    return (c5 - 3 * c4) / den, (2 * c5 - 4 * c4) / den


def hill_coefficients(omega_max_rad_s, kappa):
    """(b, c) of the Hill factor (1 - w/w_max)/(1 + w/(kappa w_max)): b = -1/w_max, c = 1/(kappa w_max)."""
    wm = np.asarray(omega_max_rad_s, float)
    return -1.0 / wm, 1.0 / (np.asarray(kappa, float) * wm)


def rational_velocity_factor(omega_rad_s, b, c):
    """f(omega) = max(0, (1 + b omega) / (1 + c omega)) for omega >= 0 (concentric).

    Negative (eccentric) velocities are not used by either sign rule and are rejected.
    """
    w = np.asarray(omega_rad_s, float)
    if np.any(w < 0):
        raise ValueError("the velocity factor is defined for concentric (omega >= 0) motion only")
    return np.maximum(0.0, (1 + b * w) / (1 + c * w))


def by_sign(sign, flexion_value, extension_value, dtype):
    """``flexion_value`` where ``sign`` = -1, ``extension_value`` where ``sign`` = +1 (their mean
    where it is 0), as a new array of ``dtype``:

    .. math:: x = \\frac{x_f + x_e}{2} - \\mathrm{sign}\\,\\frac{x_f - x_e}{2}

    Two arithmetic passes instead of ``np.where`` (about ten times one pass on float32 maps).
    """
    vf, ve = float(flexion_value), float(extension_value)
    dt = np.dtype(dtype)
    out = np.multiply(sign, dt.type(-(vf - ve) / 2), dtype=dt)
    out += dt.type((vf + ve) / 2)
    return out


def omega_max(b, c):
    """Velocity where f reaches zero, -1/b [rad/s] (inf when b >= 0)."""
    b = np.asarray(b, float)
    with np.errstate(divide="ignore"):
        return np.where(b < 0, -1.0 / b, np.inf)


@dataclass(frozen=True)
class TorqueModel:
    """Maximal torque of the four actuators (see module docstring).

    For the separable models ``tau_iso_Nm`` (4,), ``angle_kind`` and ``angle_params`` (4, 2) define
    T_iso g(q); ``vf_b``, ``vf_c`` (4,) the velocity factor. For the table model ``table`` holds,
    per actuator, ``(angles_rad, velocities_rad_s, torque_Nm)``.
    """

    name: str
    tau_iso_Nm: np.ndarray | None = None
    angle_kind: str = "cosine"
    angle_params: np.ndarray | None = None
    vf_b: np.ndarray | None = None
    vf_c: np.ndarray | None = None
    table: tuple | None = None
    source: str = ""
    #: Above this joint speed [rad/s] the velocity factor is held at its value there instead of
    #: falling further (None: not held). A held model is solved like a table model.
    omega_hold_rad_s: float | None = None

    @property
    def separable(self) -> bool:
        return self.table is None and self.omega_hold_rad_s is None

    def angle_torque(self, actuator, q_rad):
        """T_iso g(q) [N m] for actuator indices and joint angles (separable models)."""
        act = np.asarray(actuator)
        q = np.asarray(q_rad)
        if not np.issubdtype(q.dtype, np.floating):
            q = q.astype(float)
        # parameters in q's precision (float32 maps stay float32)
        p = self.angle_params[act].astype(q.dtype)
        tau = self.tau_iso_Nm[act].astype(q.dtype)
        if self.angle_kind == "cosine":
            g = np.maximum(0, np.cos(p[..., 0] * (q - p[..., 1])))
        else:  # gaussian: p = (q_opt, width)
            g = np.exp(-(((q - p[..., 0]) / p[..., 1]) ** 2))
        return tau * g

    def angle_torque_by_sign(self, flexion: int, extension: int, q_rad, sign):
        """T_iso g(q) [N m] of actuator ``flexion`` where ``sign`` < 0 and of ``extension`` where
        ``sign`` > 0 (``sign`` in {-1, 0, 1}, an array like ``q_rad``; where it is 0 the value is
        that of neither, and callers weight it by 0).

        Equal to :meth:`angle_torque` to rounding, with one evaluation of g instead of two: each
        parameter is taken by :func:`by_sign`, arithmetic in q's precision instead of a select.
        """
        dt = np.asarray(q_rad).dtype

        def pick(values):
            return by_sign(sign, values[flexion], values[extension], dt)

        p0, p1 = pick(self.angle_params[:, 0]), pick(self.angle_params[:, 1])
        if self.angle_kind == "cosine":
            np.subtract(q_rad, p1, out=p1)
            p1 *= p0
            g = np.cos(p1, out=p1)
            np.maximum(g, 0, out=g)
        else:  # gaussian: p = (q_opt, width)
            np.subtract(q_rad, p0, out=p0)
            p0 /= p1
            p0 *= p0
            np.negative(p0, out=p0)
            g = np.exp(p0, out=p0)
        g *= pick(self.tau_iso_Nm)
        return g

    def torque(self, actuator, q_rad, omega_rad_s):
        """Maximal concentric torque [N m] (>= 0) of ``actuator`` at angle q and speed omega >= 0."""
        act = np.asarray(actuator)
        w = np.asarray(omega_rad_s, float)
        if self.separable:
            return self.angle_torque(act, q_rad) * rational_velocity_factor(
                w, self.vf_b[act], self.vf_c[act])
        if self.table is None:   # held velocity factor
            return self.angle_torque(act, q_rad) * rational_velocity_factor(
                np.minimum(w, self.omega_hold_rad_s), self.vf_b[act], self.vf_c[act])
        out = np.zeros(np.broadcast(act, np.asarray(q_rad), w).shape)
        act_b, q_b, w_b = np.broadcast_arrays(act, np.asarray(q_rad, float), w)
        for i, entry in enumerate(self.table):
            sel = act_b == i
            if entry is not None and sel.any():
                out[sel] = _table_torque(entry, q_b[sel], w_b[sel])
        return out


def _table_torque(entry, q, w):
    """Bilinear interpolation in one actuator's (angle x velocity) table; extrapolation rules above."""
    angles, vels, torque = entry
    qc = np.clip(q, angles[0], angles[-1])
    # torque at each table velocity, interpolated in angle: shape (n, n_vel)
    cols = np.stack([np.interp(qc, angles, torque[:, j]) for j in range(len(vels))], axis=-1)
    wc = np.maximum(w, vels[0])
    j = np.clip(np.searchsorted(vels, wc) - 1, 0, len(vels) - 2)
    t = (wc - vels[j]) / (vels[j + 1] - vels[j])  # > 1 above the table: linear extrapolation
    rows = np.arange(len(q))
    val = cols[rows, j] + t * (cols[rows, j + 1] - cols[rows, j])
    return np.maximum(val, 0.0)


def anderson(body_mass_kg: float, height_m: float, strength_scale: float = 1.0, *,
             path: Path = STRENGTH_DIR / "anderson_gymnast.csv",
             gravity_m_s2: float = GRAVITY_M_S2) -> TorqueModel:
    """The default model: Anderson et al. (2007) form, T_iso = s C1 m g h (literature.md 1e-2).

    Examples
    --------
    >>> m = anderson(60, 1.75)
    >>> [round(float(t), 1) for t in m.tau_iso_Nm]   # literature.md 1e-3: 79.0, 110.5, 87.9, 60.6
    [79.0, 110.5, 87.9, 60.6]
    """
    df = _read_coefficients(path, ["C1", "C2_per_rad", "C3_rad", "C4_rad_s", "C5_rad_s"])
    tau = strength_scale * df["C1"] * body_mass_kg * gravity_m_s2 * height_m
    b, c = anderson_coefficients(df["C4_rad_s"], df["C5_rad_s"])
    return TorqueModel(
        name="anderson", tau_iso_Nm=tau, angle_kind="cosine",
        angle_params=np.column_stack([df["C2_per_rad"], df["C3_rad"]]), vf_b=b, vf_c=c,
        source="; ".join(sorted(set(df["source"]))),
    )


def separable(body_mass_kg: float, height_m: float, strength_scale: float = 1.0, *,
              velocity_factor: str = "hill",
              path: Path = STRENGTH_DIR / "separable_gymnast.csv") -> TorqueModel:
    """Gaussian angle factor x ``hill`` | ``linear`` | ``anderson`` velocity factor (sensitivity).

    Peak torque scaled by m h / (m_ref h_ref), like Anderson's C1 m g h normalisation.
    """
    df = _read_coefficients(path, ["tau_iso_Nm", "omega_max_rad_s", "angle_at_peak_rad",
                                   "active_width_rad", "hill_kappa", "reference_mass_kg",
                                   "reference_height_m"])
    scale = body_mass_kg * height_m / (df["reference_mass_kg"] * df["reference_height_m"])
    tau = strength_scale * (df["tau_iso_Nm"] * scale)
    wm = df["omega_max_rad_s"]
    if velocity_factor == "hill":
        b, c = hill_coefficients(wm, df["hill_kappa"])
    elif velocity_factor == "linear":
        b, c = -1.0 / wm, np.zeros_like(wm)
    elif velocity_factor == "anderson":
        a = anderson(body_mass_kg, height_m)
        b, c = a.vf_b, a.vf_c
    else:
        raise InputError(f"velocity_factor = {velocity_factor!r}: allowed hill, linear, anderson")
    return TorqueModel(
        name=f"separable-{velocity_factor}", tau_iso_Nm=tau, angle_kind="gaussian",
        angle_params=np.column_stack([df["angle_at_peak_rad"], df["active_width_rad"]]),
        vf_b=b, vf_c=c,
        source="; ".join(sorted(set(df["source"]))),
    )


TABLE_COLUMNS = ["joint", "direction", "angle_deg", "velocity_deg_s", "torque_Nm"]
#: Allowed range of each numeric column of a strength table.
TABLE_LIMITS = {"angle_deg": (-180, 360, "deg"), "velocity_deg_s": (0, 3000, "deg/s"),
                "torque_Nm": (0, 1000, "N m")}
#: Largest strength table [bytes]: 4 actuators x 60 angles x 40 velocities is about 300 kB.
MAX_TABLE_BYTES = 2 * 1024 * 1024
#: Smallest step between two angles [deg] or two velocities [deg/s] of a strength table.
MIN_TABLE_STEP = 0.01


def from_table(path: str | Path, strength_scale: float = 1.0) -> TorqueModel:
    """An athlete's dynamometer table (see module docstring); every actuator must be present.

    Angles in the source convention of this module (shoulder flexion from the trunk, elbow flexion
    from straight) [deg], velocities >= 0 (concentric) [deg/s], torques >= 0 [N m]. Each actuator
    must be a full grid of >= 2 angles x >= 2 velocities: a missing grid point, a duplicated one,
    an unknown joint or direction, a cell that is not a finite number or outside
    :data:`TABLE_LIMITS` is a one-line :class:`InputError` naming the row.
    """
    import pandas as pd

    path = Path(path)
    where = show_path(path)
    text = read_bounded(path, MAX_TABLE_BYTES, "strength table")
    try:
        df = pd.read_csv(io.StringIO(text), dtype=str, keep_default_na=False,
                         skipinitialspace=True)
    except Exception as exc:  # pandas raises several parser errors
        raise InputError(f"{where}: not a readable CSV table ({exc.__class__.__name__})") from None
    missing = [c for c in TABLE_COLUMNS if c not in df.columns]
    if missing:
        raise InputError(f"{where}: strength table lacks column(s) {', '.join(missing)}; "
                         f"needs {', '.join(TABLE_COLUMNS)}")
    for col, allowed in (("joint", ("shoulder", "elbow")), ("direction", ("flexion", "extension"))):
        df[col] = df[col].str.strip()
        bad = ~df[col].isin(allowed)
        if bad.any():
            row = int(np.flatnonzero(bad.to_numpy())[0])
            raise InputError(f"{where}: row {row + 2}, field '{col}' = {show(df[col].iloc[row])}: "
                             f"allowed {', '.join(allowed)}")
    for col, (lo, hi, unit) in TABLE_LIMITS.items():
        vals = np.array([_cell(v) for v in df[col]], dtype=float)
        bad = ~np.isfinite(vals)
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            raise InputError(f"{where}: row {row + 2}, field '{col}' = {show(df[col].iloc[row])}: "
                             f"must be a finite number, allowed range {lo} to {hi} {unit}")
        out = (vals < lo) | (vals > hi)
        if out.any():
            row = int(np.flatnonzero(out)[0])
            raise InputError(f"{where}: row {row + 2}, field '{col}' = {vals[row]:g}: "
                             f"allowed range {lo} to {hi} {unit}")
        df[col] = vals
    key = ["joint", "direction", "angle_deg", "velocity_deg_s"]
    dup = df.duplicated(subset=key, keep="first").to_numpy()
    if dup.any():
        row = int(np.flatnonzero(dup)[0])
        r = df.iloc[row]
        first = int(np.flatnonzero((df[key] == r[key]).all(axis=1).to_numpy())[0])
        raise InputError(f"{where}: row {row + 2}, {r['joint']} {r['direction']} at angle_deg "
                         f"{r['angle_deg']:g}, velocity_deg_s {r['velocity_deg_s']:g}: a duplicate "
                         f"of row {first + 2}; every grid point may appear once")
    entries = []
    for joint, direction in ACTUATORS:
        sub = df[(df["joint"] == joint) & (df["direction"] == direction)]
        if sub.empty:
            raise InputError(f"{where}: strength table has no rows for {joint} {direction}; "
                             "every joint and direction is needed")
        angles = np.sort(sub["angle_deg"].unique())
        vels = np.sort(sub["velocity_deg_s"].unique())
        if len(angles) < 2 or len(vels) < 2:
            raise InputError(f"{where}: {joint} {direction} must be a full grid of >= 2 angles x "
                             f">= 2 velocities (got {len(angles)} angles x {len(vels)} velocities)")
        for col, grid_values in (("angle_deg", angles), ("velocity_deg_s", vels)):
            gap = float(np.diff(grid_values).min())
            if gap < MIN_TABLE_STEP:  # interpolation across a tiny step would overflow
                raise InputError(f"{where}: {joint} {direction}: two {col} values {gap:.3g} apart; "
                                 f"grid values must differ by at least {MIN_TABLE_STEP:g}")
        if len(sub) != len(angles) * len(vels):  # no duplicates: some grid points are missing
            a, v = _first_hole(sub, angles, vels)
            raise InputError(f"{where}: {joint} {direction} lacks the grid point angle_deg {a:g}, "
                             f"velocity_deg_s {v:g} ({len(angles) * len(vels) - len(sub)} of "
                             f"{len(angles)} angles x {len(vels)} velocities missing); the table "
                             "must be a full grid")
        grid = sub.pivot_table(index="angle_deg", columns="velocity_deg_s", values="torque_Nm")
        grid = grid.loc[angles, vels].to_numpy() * strength_scale
        if not np.all(np.isfinite(grid)):  # cannot happen after the checks above
            raise InputError(f"{where}: {joint} {direction}: torque table has gaps")
        entries.append((np.deg2rad(angles), np.deg2rad(vels), grid))
    return TorqueModel(name="table", table=tuple(entries), source=str(path))


def _cell(text: str) -> float:
    """A table cell as a float (NaN when it is not a number)."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def _first_hole(sub, angles, vels):
    """The first (angle, velocity) of the full grid absent from ``sub`` (lazy: no full product)."""
    present = set(zip(sub["angle_deg"], sub["velocity_deg_s"], strict=True))
    for a in angles:
        for v in vels:
            if (a, v) not in present:
                return a, v
    raise AssertionError("no hole")  # pragma: no cover


def _read_coefficients(path: Path, columns: list[str]) -> dict:
    """``{column: array}`` of a shipped coefficient table, rows in :data:`ACTUATORS` order, and
    ``"source"``: the rows' sources (the csv module: no pandas import on the solver's path)."""
    import csv

    with open(path, newline="", encoding="utf-8") as fh:
        rows = {(r["joint"], r["direction"]): r for r in csv.DictReader(fh)}
    picked = [rows[key] for key in ACTUATORS]
    if any(not (r.get("source") or "").strip() for r in picked):
        raise InputError(f"{path}: every coefficient row needs a source")
    out = {c: np.array([float(r[c]) for r in picked]) for c in columns}
    out["source"] = [r["source"] for r in picked]
    return out


def for_setup(setup, params) -> TorqueModel:
    """The torque model an athlete file and a parameter set ask for.

    An athlete's ``strength_table`` (resolved relative to the athlete file) wins over the
    parameter set's ``strength_model``.
    """
    import dataclasses

    a = setup.athlete
    scale = a.strength_scale * (2.0 if getattr(params, "arms", "one") == "both" else 1.0)
    if a.strength_table:
        path = Path(a.strength_table)
        if not path.is_absolute():
            path = setup.base_dir / path
        return from_table(path, scale)
    if params.strength_model == "separable":
        model = separable(a.body_mass_kg, a.height_m, scale,
                          velocity_factor=params.velocity_factor)
    else:
        model = anderson(a.body_mass_kg, a.height_m, scale,
                         gravity_m_s2=setup.environment.gravity_m_s2)
    hold = getattr(params, "velocity_hold_deg_s", None)
    if hold is not None:
        model = dataclasses.replace(model, omega_hold_rad_s=float(np.deg2rad(hold)))
    return model
