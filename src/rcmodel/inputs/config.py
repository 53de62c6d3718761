"""Athlete files and parameter sets: frozen dataclasses with validation.

An athlete file (YAML) describes one athlete, one chair and one seat (``data/athletes/*.yaml``); its
contract is in ``ARCHITECTURE.md``. Every key carries its unit (``arm_length_mm``); inside the model every
quantity is SI, exposed through properties (``Athlete.arm_length_m``).

A parameter set (``data/parameters/*.yaml``, chosen with ``--params literature|calibrated|FILE``)
holds the model's interpretation choices (sign rule, torso rule, ...) and overrides of athlete-file
fields (for example a calibrated ``athlete.strength_scale``).

Every bad value raises :class:`InputError`, whose message is one line naming the file, the field, the
value (cut to a readable length) and the allowed range. Files are read by
:mod:`rcmodel.inputs.safeyaml`: bounded size, YAML 1.2 numbers, no duplicate keys, no aliases that
expand beyond a budget.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rcmodel import paper
from rcmodel.errors import InputError
from rcmodel.inputs import fields, origins, safeyaml
from rcmodel.inputs.choices import CHOICES, spelled
from rcmodel.inputs.safeyaml import show

DATA_DIR = Path(__file__).resolve().parents[1] / "data"
ATHLETES_DIR = DATA_DIR / "athletes"
PARAMETERS_DIR = DATA_DIR / "parameters"
DEFAULT_ATHLETE = ATHLETES_DIR / "paper.yaml"
#: Environment variable naming the athletes folder (first place :func:`athletes_dir` looks).
ATHLETES_ENV = "RCMODEL_ATHLETES"


def athletes_dir(cwd: Path | None = None) -> Path:
    """The folder of athlete files that lists of athletes use (the live app's menu).

    Search order: ``$RCMODEL_ATHLETES``; else the first ``data/athletes`` folder in the current
    folder or one of its parents (a clone of the repository, also when the package is installed
    as a plain copy, and from ``book/``); else the package's own copy (:data:`ATHLETES_DIR`).
    A file named on the command line (``--athlete PATH``) is read from that path, not from here.
    """
    forced = os.environ.get(ATHLETES_ENV)
    if forced:
        return Path(forced)
    here = Path.cwd() if cwd is None else Path(cwd)
    for folder in (here, *here.resolve().parents):
        if (folder / "data" / "athletes").is_dir():
            return folder / "data" / "athletes"
    return ATHLETES_DIR
#: Allowed range of a parameter set's ``velocity_scale``.
VELOCITY_SCALE_RANGE = (0.2, 5.0)


def _spec(default, lo=None, hi=None, *, unit="", kind=float, hint=None, optional=False,
          choices=None):
    """A dataclass field with its allowed range and unit (used by the validator); ``choices``
    maps the accepted spellings of a text field to the stored name."""
    meta = {"lo": lo, "hi": hi, "unit": unit, "kind": kind, "hint": hint, "optional": optional,
            "choices": choices}
    if isinstance(default, (list, tuple)):
        return field(default=tuple(default), metadata=meta)
    return field(default=default, metadata=meta)


_MM_HINT = "the unit is mm; a value below 1 looks like metres"


@dataclass(frozen=True)
class Athlete:
    """Anthropometry and strength of the athlete (paper sec. 2.3; mass and height: literature values)."""

    arm_length_mm: float = _spec(paper.ARM_LENGTH_MM, 100, 600, unit="mm", hint=_MM_HINT)
    forearm_length_mm: float = _spec(paper.FOREARM_LENGTH_MM, 100, 600, unit="mm", hint=_MM_HINT)
    torso_length_mm: float = _spec(paper.TORSO_LENGTH_MM, 200, 1000, unit="mm", hint=_MM_HINT)
    body_mass_kg: float = _spec(60.0, 20, 200, unit="kg")
    height_m: float = _spec(1.75, 1.0, 2.5, unit="m", hint="the unit is m; a value above 3 looks like cm")
    strength_scale: float = _spec(1.0, 0.0, 5.0)
    #: Optional dynamometer table (CSV: joint, direction, angle_deg, velocity_deg_s, torque_Nm),
    #: relative to the athlete file. When given it replaces the literature torque model.
    strength_table: str | None = _spec(None, kind=str, optional=True)
    #: ``male`` or ``female`` (or ``m``, ``f``), needed where a length says ``estimate``, and the
    #: racing class (recorded only): :mod:`rcmodel.inputs.origins`.
    sex: str | None = _spec(None, kind=str, optional=True, choices=origins.SEX_NAMES)
    classification: str | None = _spec(None, kind=str, optional=True, choices=origins.CLASSES)
    #: Racing posture (:mod:`rcmodel.model.body.posture`): ``kneeling`` (T54-style cage) or
    #: ``sitting`` (knees up, feet on the cage floor).
    posture: str = _spec("kneeling", kind=str, choices={"kneeling": "kneeling", "sitting": "sitting"})
    #: Posture segments [mm] (landmarks: :mod:`rcmodel.inputs.anthropometry`); empty: estimated by
    #: :func:`rcmodel.model.body.posture.body` from height, mass and sex, and marked as estimates.
    thigh_length_mm: float | None = _spec(None, 200, 700, unit="mm", hint=_MM_HINT, optional=True)
    shank_length_mm: float | None = _spec(None, 200, 700, unit="mm", hint=_MM_HINT, optional=True)
    trunk_depth_mm: float | None = _spec(None, 100, 500, unit="mm", hint=_MM_HINT, optional=True)
    thigh_depth_mm: float | None = _spec(None, 50, 300, unit="mm", hint=_MM_HINT, optional=True)
    shank_depth_mm: float | None = _spec(None, 40, 250, unit="mm", hint=_MM_HINT, optional=True)
    #: The recovery's arm links (rcmodel.model.body.inertia; empty: de Leva 1996 by sex, scaled).
    upper_arm_mass_kg: float | None = _spec(None, 0.3, 10.0, unit="kg", optional=True)
    forearm_hand_mass_kg: float | None = _spec(None, 0.3, 10.0, unit="kg", optional=True)
    upper_arm_inertia_kg_m2: float | None = _spec(None, 1e-4, 0.2, unit="kg m^2", optional=True)
    forearm_hand_inertia_kg_m2: float | None = _spec(None, 1e-4, 0.2, unit="kg m^2", optional=True)

    @property
    def arm_length_m(self) -> float:
        return self.arm_length_mm / 1000.0

    @property
    def forearm_length_m(self) -> float:
        return self.forearm_length_mm / 1000.0

    @property
    def torso_length_m(self) -> float:
        return self.torso_length_mm / 1000.0


@dataclass(frozen=True)
class Chair:
    """Racing-chair geometry and mass.

    ``wheelbase_mm`` (rear axle to front-wheel contact) and the centre-of-mass position of chair plus
    athlete are used only by the wheelie check (Kirby et al. 2006). Their defaults are assumptions
    (flagged in the book): a 1.5 m racing-chair wheelbase inside the 64-76 inch overall length of
    Invacare Top End's guide, a centre of mass 250 mm ahead of the rear axle and 300 mm above the
    ground.
    """

    wheel_diameter_mm: float = _spec(paper.WHEEL_DIAMETER_MM, 400, 720, unit="mm", hint=_MM_HINT)
    pushrim_diameter_mm: float = _spec(paper.PUSHRIM_DIAMETER_MM, 200, 600, unit="mm", hint=_MM_HINT)
    mass_kg: float = _spec(9.0, 3, 40, unit="kg")
    wheelbase_mm: float = _spec(1500.0, 800, 2200, unit="mm", hint=_MM_HINT)
    centre_of_mass_ahead_mm: float = _spec(250.0, 0, 1500, unit="mm", hint=_MM_HINT)
    centre_of_mass_height_mm: float = _spec(300.0, 100, 1000, unit="mm", hint=_MM_HINT)
    #: Lowest height of the cage floor (knees or feet) above the ground [mm]: ASSUMPTION (no
    #: measured racing-chair value found); :mod:`rcmodel.model.body.posture`.
    ground_clearance_mm: float = _spec(60.0, 10, 300, unit="mm", hint=_MM_HINT)

    @property
    def wheel_radius_m(self) -> float:
        return self.wheel_diameter_mm / 2000.0

    @property
    def rim_radius_m(self) -> float:
        return self.pushrim_diameter_mm / 2000.0


@dataclass(frozen=True)
class Limits:
    """Joint ranges [min, max] in degrees (paper sec. 2.3).

    ``elbow_deg`` applies to the interior elbow angle gamma = -theta (180 deg = straight arm).
    """

    torso_deg: tuple[float, float] = _spec(paper.TORSO_DEG, -90, 90, unit="deg")
    shoulder_deg: tuple[float, float] = _spec(paper.SHOULDER_DEG, -180, 360, unit="deg")
    elbow_deg: tuple[float, float] = _spec(paper.ELBOW_DEG, 0, 180, unit="deg")


@dataclass(frozen=True)
class Seat:
    """Where the athlete sits, relative to the rear-wheel centre (+X forward, +Y up).

    ``shoulder_mm`` is the long-distance model's fixed shoulder, with the trunk at ``torso_deg``
    to the horizontal; ``pelvis_mm`` is the sprint model's pelvis (Annex:
    X_shoulder = L_torso cos(beta) - X_pelvis, Y_shoulder = L_torso sin(beta) + Y_pelvis).
    """

    shoulder_mm: tuple[float, float] = _spec(paper.LONG_FINE_SHOULDER_MM, -1500, 1500, unit="mm")
    pelvis_mm: tuple[float, float] = _spec(paper.SPRINT_START_PELVIS_MM, -1500, 1500, unit="mm")
    torso_deg: float = _spec(paper.TORSO_DEG[0], -90, 90, unit="deg")


@dataclass(frozen=True)
class Environment:
    """Resistance parameters (literature.md sec. 3 and 4).

    ``drag_area_m2: samozino`` (the string) asks for C_d A from Samozino et al.'s frontal area.
    """

    rolling_coefficient: float = _spec(0.008, 0.0, 0.1)
    rolling_coefficient_v2_s2_m2: float = _spec(0.0, 0.0, 0.01, unit="s^2/m^2")
    drag_area_m2: float | str = _spec(0.22, 0.0, 2.0, unit="m^2")
    air_density_kg_m3: float = _spec(1.205, 0.5, 1.5, unit="kg/m^3")
    gravity_m_s2: float = _spec(9.81, 9.7, 9.9, unit="m/s^2")


@dataclass(frozen=True)
class Setup:
    """One athlete file: athlete, chair, joint limits, seat and environment."""

    name: str
    source: str = ""
    athlete: Athlete = field(default_factory=Athlete)
    chair: Chair = field(default_factory=Chair)
    limits: Limits = field(default_factory=Limits)
    seat: Seat = field(default_factory=Seat)
    environment: Environment = field(default_factory=Environment)
    path: str | None = field(default=None, compare=False)
    #: Field path -> where its value comes from (:mod:`rcmodel.inputs.origins`); empty for a
    #: Setup built in code.
    origins: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def total_mass_kg(self) -> float:
        """Athlete plus chair [kg]."""
        return self.athlete.body_mass_kg + self.chair.mass_kg

    @classmethod
    def from_yaml(cls, path: str | Path | None = None) -> Setup:
        """Read and validate an athlete file (:mod:`~rcmodel.inputs.safeyaml`); ``None``: the paper's."""
        path = Path(path) if path is not None else DEFAULT_ATHLETE
        data = _read_yaml(path, "athlete file")
        shown = safeyaml.show_path(path)
        setup = cls.from_dict(data, origin=shown)
        return setup if shown == str(path) else dataclasses.replace(setup, path=str(path))

    @classmethod
    def from_dict(cls, data: Any, *, origin: str = "<dict>") -> Setup:
        """Build a validated Setup from a mapping shaped like an athlete file."""
        if not isinstance(data, dict):
            got = "an empty file" if data is None else f"a {type(data).__name__}"
            raise InputError(
                f"{origin}: the file must be a mapping of sections (name, athlete, chair, ...), "
                f"got {got}"
            )
        sections = {f.name: f.type for f in dataclasses.fields(cls)}
        allowed = [k for k in sections if k != "path"]
        _reject_unknown(data, allowed, origin, "")
        if "name" not in data or data["name"] in (None, ""):
            raise InputError(f"{origin}: field 'name' is missing: every athlete file needs a name")
        _check_text(data["name"], origin, "name", one_line=True)
        source = data.get("source", "")
        _check_text(source, origin, "source")
        parts = {}
        for key, klass in SECTIONS.items():
            parts[key] = _build_section(klass, data.get(key, {}), origin, key)
        parts["athlete"], found = origins.complete(parts["athlete"], data, SECTIONS, origin)
        return cls(name=data["name"], source=source, path=origin, **parts, origins=found)

    def to_dict(self) -> dict:
        """The athlete-file mapping (lists for ranges), suitable for ``yaml.safe_dump``."""
        out: dict[str, Any] = {"name": self.name, "source": self.source}
        for key in SECTIONS:
            sec = dataclasses.asdict(getattr(self, key))
            out[key] = {k: (list(v) if isinstance(v, tuple) else v) for k, v in sec.items()}
        return out

    def replace(self, by: str = "changed", **dotted: Any) -> Setup:
        """A validated copy with fields changed, by field path (:mod:`rcmodel.inputs.fields`).

        ``replace(**{"chair.mass_kg": 8})``; one coordinate of a pair: ``"seat.shoulder_mm[1]"``.
        ``by`` names who changed them in :attr:`origins` (``set: <by>``).
        """
        data = self.to_dict()
        for key, value in dotted.items():
            try:
                path = fields.parse(key)
            except InputError:
                raise InputError(f"{self.path or self.name}: unknown field '{key}'") from None
            section, name = path.section, path.name
            if section not in SECTIONS:
                raise InputError(f"{self.path or self.name}: unknown field '{key}'")
            _reject_unknown({name: value}, [f.name for f in dataclasses.fields(SECTIONS[section])],
                            self.path or self.name, section + ".")
            if path.index is not None:
                pair = list(data[section][name])
                pair[path.index] = value
                value = pair
            data[section][name] = value
        new = Setup.from_dict(data, origin=self.path or self.name)
        changed = {fields.parse(k).dotted: f"set: {by}" for k in dotted}
        return dataclasses.replace(new, origins={**self.origins, **changed} if self.origins else {})

    @property
    def base_dir(self) -> Path:
        """Folder that relative paths inside the athlete file are resolved against."""
        return Path(self.path).resolve().parent if self.path and Path(self.path).exists() else Path(".")


SECTIONS: dict[str, type] = {
    "athlete": Athlete,
    "chair": Chair,
    "limits": Limits,
    "seat": Seat,
    "environment": Environment,
}


def _read_yaml(path: Path, what: str = "file") -> Any:
    """A YAML input file, read by :func:`rcmodel.inputs.safeyaml.load` (bounded, strict)."""
    return safeyaml.load(path, what)


#: Longest name of an athlete or a parameter set [characters].
MAX_NAME_CHARS = 200


def _check_text(value: Any, origin: str, name: str, *, one_line: bool = False) -> str:
    if not isinstance(value, str):
        raise InputError(f"{origin}: field '{name}' = {show(value)}: must be a text "
                         "(put it in quotes)")
    if one_line:
        if len(value) > MAX_NAME_CHARS:
            raise InputError(f"{origin}: field '{name}' = {show(value)}: {len(value)} characters; "
                             f"allowed at most {MAX_NAME_CHARS}")
        if any(ord(c) < 32 or ord(c) == 127 for c in value):
            raise InputError(f"{origin}: field '{name}' = {show(value)}: must be one line of text "
                             "without control characters")
    return value


def _reject_unknown(data: dict, allowed: list[str], origin: str, prefix: str) -> None:
    names = ", ".join(allowed)        # a long list is cut (the message stays one short line)
    names = names if len(names) <= 160 else names[:names.rfind(", ", 0, 150)] + f", ... ({len(allowed)})"
    for key in data:
        if not isinstance(key, str):
            raise InputError(f"{origin}: field name {prefix}{show(key)} is not a text; allowed: {names}")
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f"; did you mean '{prefix}{close[0]}'?" if close else f"; allowed: {names}"
            shown = show(key)[1:-1]
            shown = shown if len(shown) <= 40 else shown[:18] + "..." + shown[-18:]
            raise InputError(f"{origin}: unknown field '{prefix}{shown}'{hint}")


def _range_text(meta: dict) -> str:
    unit = f" {meta['unit']}" if meta["unit"] else ""
    return f"allowed range {meta['lo']:g} to {meta['hi']:g}{unit}"


def _check_number(value: Any, meta: dict, origin: str, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{origin}: field '{name}' = {show(value)}: must be a number, "
                         f"{_range_text(meta)}")
    if isinstance(value, int) and not -1e300 < value < 1e300:  # exact: float() would overflow
        raise InputError(f"{origin}: field '{name}' = {show(value)}: {_range_text(meta)}")
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"{origin}: field '{name}' = {value}: must be a finite number, "
                         f"{_range_text(meta)}")
    if meta["unit"] == "mm" and 0 < abs(value) < 1:  # in range or not: no position is 0.5 mm
        raise InputError(f"{origin}: field '{name}' = {value:g}: {_range_text(meta)} "
                         f"({_MM_HINT})")
    if not meta["lo"] <= value <= meta["hi"]:
        hint = ""
        if meta["hint"] and meta["unit"] == "m" and value > 3:
            hint = f" ({meta['hint']})"
        raise InputError(f"{origin}: field '{name}' = {value:g}: {_range_text(meta)}{hint}")
    return value


def _build_section(klass: type, data: Any, origin: str, section: str):
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise InputError(f"{origin}: section '{section}' = {show(data)}: must be a mapping of fields")
    fields = {f.name: f for f in dataclasses.fields(klass)}
    _reject_unknown(data, list(fields), origin, section + ".")
    values = {}
    estimable = origins.estimable(fields) if section == "athlete" else ()
    for name, value in data.items():
        meta = fields[name].metadata
        full = f"{section}.{name}"
        default = fields[name].default
        if origins.asks_estimate(value, name, estimable, f"{origin}: field '{full}'"):
            continue  # filled by origins.complete once every section is read
        if value is None and meta["optional"]:
            values[name] = None
        elif meta.get("choices"):
            values[name] = spelled(value, meta["choices"], f"{origin}: field '{full}'")
        elif meta["kind"] is str:
            if not isinstance(value, str):
                raise InputError(f"{origin}: field '{full}' = {show(value)}: must be a file path "
                                 "(text)")
            values[name] = value
        elif isinstance(default, tuple):
            if not isinstance(value, (list, tuple)) or len(value) != 2:
                raise InputError(
                    f"{origin}: field '{full}' = {show(value)}: must be a pair [a, b], "
                    f"{_range_text(meta)}"
                )
            pair = tuple(_check_number(v, meta, origin, full) for v in value)
            if name.endswith("_deg") and section == "limits" and not pair[0] < pair[1]:
                raise InputError(f"{origin}: field '{full}' = {show(list(value))}: needs min < max")
            values[name] = pair
        elif name == "drag_area_m2" and value == "samozino":
            values[name] = value
        else:
            values[name] = _check_number(value, meta, origin, full)
    return klass(**values)


# --------------------------------------------------------------------------------------------
# Parameter sets
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Params:
    """A parameter set: the model's interpretation choices and athlete-file overrides.

    Defaults are the ``literature`` set (``data/parameters/literature.yaml``); each choice is
    explained in the book's methods page.
    """

    name: str = "literature"
    description: str = ""
    #: ``anderson`` (Anderson et al. 2007 form, gymnast coefficients) or ``separable``
    #: (Gaussian angle factor x velocity factor).
    strength_model: str = "anderson"
    #: Velocity factor of the ``separable`` model: ``anderson``, ``hill`` or ``linear``.
    velocity_factor: str = "hill"
    #: ``concentric``: every joint gives its maximal torque along its motion; ``push``: shoulder
    #: flexion and elbow extension only, negative work clipped.
    sign_rule: str = "concentric"
    #: ``atan2`` (default) or the Annex's literal arctan(Y/X), wrong by pi for X < 0.
    inc_form: str = "atan2"
    #: Sprint torso rule: one beta per cycle (``cycle``), best beta per 1 deg step (``step``),
    #: or the seat's fixed torso angle (``fixed``).
    torso_rule: str = "cycle"
    #: Sprint first cycle: ``static`` (from rest at uniform acceleration, then one speed per
    #: cycle) or ``trapezoid`` (every cycle timed with its mean speed).
    start_rule: str = "static"
    #: Multiplies every joint angular velocity inside the velocity factor (1 = literature).
    velocity_scale: float = 1.0
    # Readings of the paper tried by the combined study (rcmodel.studies.combined); the
    # defaults are the model's own reading, so a set that omits them behaves as before.
    #: The hand moves towards ``decreasing`` alpha during a push (forward rolling), or
    #: ``increasing`` (the rim read the other way round; matters for the push sign rule).
    push_direction: str = "decreasing"
    #: Torque-velocity curve held at its value at this joint speed [deg/s] above it, instead
    #: of falling to zero (None: not held).
    velocity_hold_deg_s: float | None = None
    #: Long-distance energy needed per ``revolution`` (pi D_wheel of travel) or per
    #: ``push_arc`` (the travel while the hand holds the rim).
    energy_per: str = "revolution"
    #: The joint work of ``one`` arm, or of ``both`` arms (twice the torque), against the
    #: chair's whole resistance.
    arms: str = "one"
    #: The paper's shoulder X counts ``forward`` from the axle (ours) or ``backward``.
    shoulder_x: str = "forward"
    #: The paper's alpha labels: ``ours`` or counted from the top ``along_push``
    #: (alpha_paper = 360 - alpha); used when contact windows are compared with the paper.
    alpha_label: str = "ours"
    # Push-recovery model, rcmodel.model.push.stroke; sources in its docstrings.
    #: Arms pushing the rims at the same time (both, in racing).
    push_arms: int = _spec(2, 1, 2, kind=int)
    #: Hand-rim contact: ``grip`` (press, F_t <= mu F_n), ``press`` (F_n >= 0) or ``free``.
    hand_contact: str = "grip"
    #: mu of the grip rule; ASSUMPTION (skin on a grab rail 1.42-1.72; no glove value found).
    grip_coefficient: float = _spec(1.5, 0.05, 10.0)
    #: Share of the hand force left in the wheel plane (1 = off; no source value).
    out_of_plane_factor: float = _spec(1.0, 0.1, 1.0)
    #: Rotational inertia of one rear wheel; ASSUMPTION (no racing value found).
    wheel_inertia_kg_m2: float = _spec(0.065, 0.0, 1.0, unit="kg m^2")
    #: Peak joint speeds of the unloaded recovery (elite racers, maximal speed, roller).
    recovery_shoulder_speed_deg_s: float = _spec(506.3, 50.0, 3000.0, unit="deg/s")
    recovery_elbow_speed_deg_s: float = _spec(465.6, 50.0, 3000.0, unit="deg/s")
    #: Peak over mean joint speed of the recovery motion (minimum jerk: 15/8; 1: constant).
    recovery_profile_factor: float = _spec(1.875, 1.0, 3.0)
    #: Optional user floor on the recovery time (0: off; the recovery comes from the arm's
    #: dynamics, ``recovery_rule: dynamics``).
    recovery_min_s: float = _spec(0.0, 0.0, 2.0, unit="s")
    #: Catch and release: ``optimal`` (highest mean speed) or ``window`` (whole reach window).
    contact_rule: str = "optimal"
    #: Recovery duration from the arm's ``dynamics`` (rcmodel.model.push.recovery), the
    #: ``joints`` ranges at the measured recovery speeds, or the rest of the ``revolution``.
    recovery_rule: str = "dynamics"
    #: Seat search constraint of the push–recovery model: ``none``, or ``wheel_top`` (shoulder no lower
    #: than the top of the rear wheel; ASSUMPTION, see rcmodel.model.push.seat.allowed).
    seat_constraint: str = "none"
    #: Drag area against the trunk angle in the posture seat search (rcmodel.model.body.resistance.
    #: posture_drag_area): ``frontal_area`` (MacLeish et al. 1993, +30 % frontal area trunk up,
    #: anchored at the file's drag area and seat.torso_deg), ``forte_range`` (Forte et al. 2018 CFD,
    #: 0.24-0.41 m2) or ``fixed`` (the file's drag area at every trunk angle).
    drag_posture: str = "frontal_area"
    #: Athlete-file fields replaced by this set, by dotted name.
    overrides: dict = field(default_factory=dict)
    #: Free-form provenance (targets, residuals, command) for calibrated sets.
    provenance: dict = field(default_factory=dict)
    path: str | None = field(default=None, compare=False)

    @classmethod
    def load(cls, name_or_path: str | Path | None = None) -> Params:
        """``literature`` (default), ``calibrated``, or the path of a parameter YAML file."""
        key = str(name_or_path) if name_or_path is not None else "literature"
        path = PARAMETERS_DIR / f"{key}.yaml"
        if not _exists(path):
            path = Path(key)
            if not _exists(path):
                known = sorted(p.stem for p in PARAMETERS_DIR.glob("*.yaml"))
                raise InputError(
                    f"--params {show(key)[1:-1]}: no such parameter set; choose one of "
                    f"{', '.join(known)} or give a file path"
                )
        shown = safeyaml.show_path(path)
        params = cls.from_dict(_read_yaml(path, "parameter set"), origin=shown)
        return params if shown == str(path) else dataclasses.replace(params, path=str(path))

    @classmethod
    def from_dict(cls, data: Any, *, origin: str = "<dict>") -> Params:
        if not isinstance(data, dict):
            raise InputError(f"{origin}: a parameter set must be a mapping")
        names = [f.name for f in dataclasses.fields(cls) if f.name != "path"]
        _reject_unknown(data, names, origin, "")
        values = dict(data)
        if "name" in values:
            _check_text(values["name"], origin, "name", one_line=True)
        if "description" in values:
            _check_text(values["description"], origin, "description")
        for key, choices in CHOICES.items():
            if key in values and values[key] not in choices:
                raise InputError(
                    f"{origin}: field '{key}' = {show(values[key])}: allowed {', '.join(choices)}"
                )
        if "velocity_scale" in values:
            values["velocity_scale"] = _check_number(
                values["velocity_scale"], {"lo": VELOCITY_SCALE_RANGE[0], "hi": VELOCITY_SCALE_RANGE[1],
                                           "unit": "", "hint": None},
                origin, "velocity_scale")
        if values.get("velocity_hold_deg_s") is not None:
            values["velocity_hold_deg_s"] = _check_number(
                values["velocity_hold_deg_s"], {"lo": 1.0, "hi": 3000.0, "unit": "deg/s",
                                                "hint": None}, origin, "velocity_hold_deg_s")
        for f in dataclasses.fields(cls):   # numeric fields declared with a range (_spec)
            if f.metadata.get("lo") is not None and f.name in values:
                num = _check_number(values[f.name], f.metadata, origin, f.name)
                if f.metadata["kind"] is int and num != int(num):
                    raise InputError(f"{origin}: field '{f.name}' = {num:g}: must be a whole "
                                     f"number, {_range_text(f.metadata)}")
                values[f.name] = f.metadata["kind"](num)
        for key in ("overrides", "provenance"):
            if not isinstance(values.get(key, {}), dict):
                raise InputError(f"{origin}: field '{key}' = {show(values[key])}: must be a mapping")
        _check_overrides(values.get("overrides", {}), origin)
        return cls(path=origin, **values)

    def to_dict(self) -> dict:
        out = dataclasses.asdict(self)
        out.pop("path")
        return out

    def apply(self, setup: Setup) -> Setup:
        """The setup with this set's overrides applied (validated like an athlete file)."""
        return setup.replace(f"parameter set {self.name}", **self.overrides) if self.overrides else setup

    def replace(self, **changes: Any) -> Params:
        return Params.from_dict({**self.to_dict(), **changes}, origin=self.path or self.name)


def _exists(path: Path) -> bool:
    try:
        return path.exists()
    except (OSError, ValueError):  # a name too long, a NUL byte
        return False


def _check_overrides(overrides: dict, origin: str) -> None:
    """Override keys are athlete-file field paths (text); values are checked like the file's."""
    pairs = {f"{s}.{f.name}": isinstance(f.default, tuple) for s, k in SECTIONS.items()
             for f in dataclasses.fields(k)}
    for key in overrides:
        if not isinstance(key, str):
            raise InputError(f"{origin}: field 'overrides' has the key {show(key)}: keys must be "
                             "dotted field names (text), e.g. athlete.strength_scale")
        try:
            path = fields.parse(key)
        except InputError:
            path = None
        if path is None or path.dotted not in pairs:
            close = difflib.get_close_matches(key[:100], list(pairs), n=1)
            hint = f"; did you mean 'overrides.{close[0]}'?" if close else (
                f"; sections: {', '.join(SECTIONS)}")
            raise InputError(f"{origin}: unknown field 'overrides.{show(key)[1:-1]}'{hint}")
        if path.index is not None and not pairs[path.dotted]:
            raise InputError(f"{origin}: field 'overrides.{key}': {path.dotted} is a number, "
                             "not a pair [a, b]; drop the index")
    dataclasses.replace(Setup(name="overrides"), path=origin).replace(**overrides)


def field_range(path: str) -> tuple[float, float]:
    """Allowed (min, max) of an athlete-file field path (:mod:`rcmodel.inputs.fields`)."""
    p = fields.parse(path)
    if p.section not in SECTIONS:
        raise InputError(f"unknown field '{path}'")
    meta = next((f.metadata for f in dataclasses.fields(SECTIONS[p.section]) if f.name == p.name),
                None)
    if meta is None:
        raise InputError(f"unknown field '{path}'")
    return meta["lo"], meta["hi"]


def load(athlete: str | Path | None = None, params: str | Path | Params | None = None):
    """Read an athlete file and a parameter set; returns ``(setup, params)`` with overrides applied."""
    p = params if isinstance(params, Params) else Params.load(params)
    return p.apply(Setup.from_yaml(athlete)), p
