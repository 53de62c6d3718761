"""Athlete files and parameter sets: frozen dataclasses with validation.

An athlete file (YAML) describes one athlete, one chair and one seat (``data/athletes/*.yaml``); its
contract is in ``DESIGN.md``. Every key carries its unit (``arm_length_mm``); inside the model every
quantity is SI, exposed through properties (``Athlete.arm_length_m``).

A parameter set (``data/parameters/*.yaml``, chosen with ``--params literature|calibrated|FILE``)
holds the model's interpretation choices (sign rule, torso rule, ...) and overrides of athlete-file
fields (for example a calibrated ``athlete.strength_scale``).

Every bad value raises :class:`InputError`, whose message is one line naming the file, the field, the
value and the allowed range.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

DATA_DIR = Path(__file__).resolve().parents[1] / "data"
ATHLETES_DIR = DATA_DIR / "athletes"
PARAMETERS_DIR = DATA_DIR / "parameters"
DEFAULT_ATHLETE = ATHLETES_DIR / "paper.yaml"


class InputError(ValueError):
    """A bad value in an athlete file, a parameter set or a command-line option (one line)."""


def _spec(default, lo=None, hi=None, *, unit="", kind=float, hint=None, optional=False):
    """A dataclass field with its allowed range and unit (used by the validator)."""
    meta = {"lo": lo, "hi": hi, "unit": unit, "kind": kind, "hint": hint, "optional": optional}
    if isinstance(default, (list, tuple)):
        return field(default=tuple(default), metadata=meta)
    return field(default=default, metadata=meta)


_MM_HINT = "the unit is mm; a value below 1 looks like metres"


@dataclass(frozen=True)
class Athlete:
    """Anthropometry and strength of the athlete (paper sec. 2.3; mass and height: DESIGN.md)."""

    arm_length_mm: float = _spec(250.0, 100, 600, unit="mm", hint=_MM_HINT)
    forearm_length_mm: float = _spec(300.0, 100, 600, unit="mm", hint=_MM_HINT)
    torso_length_mm: float = _spec(550.0, 200, 1000, unit="mm", hint=_MM_HINT)
    body_mass_kg: float = _spec(60.0, 20, 200, unit="kg")
    height_m: float = _spec(1.75, 1.0, 2.5, unit="m", hint="the unit is m; a value above 3 looks like cm")
    strength_scale: float = _spec(1.0, 0.0, 5.0)
    #: Optional dynamometer table (CSV: joint, direction, angle_deg, velocity_deg_s, torque_Nm),
    #: relative to the athlete file. When given it replaces the literature torque model.
    strength_table: str | None = _spec(None, kind=str, optional=True)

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

    wheel_diameter_mm: float = _spec(700.0, 400, 720, unit="mm", hint=_MM_HINT)
    pushrim_diameter_mm: float = _spec(350.0, 200, 600, unit="mm", hint=_MM_HINT)
    mass_kg: float = _spec(9.0, 3, 40, unit="kg")
    wheelbase_mm: float = _spec(1500.0, 800, 2200, unit="mm", hint=_MM_HINT)
    centre_of_mass_ahead_mm: float = _spec(250.0, 0, 1500, unit="mm", hint=_MM_HINT)
    centre_of_mass_height_mm: float = _spec(300.0, 100, 1000, unit="mm", hint=_MM_HINT)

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

    torso_deg: tuple[float, float] = _spec((20.0, 45.0), -90, 90, unit="deg")
    shoulder_deg: tuple[float, float] = _spec((-30.0, 170.0), -180, 360, unit="deg")
    elbow_deg: tuple[float, float] = _spec((20.0, 175.0), 0, 180, unit="deg")


@dataclass(frozen=True)
class Seat:
    """Where the athlete sits, relative to the rear-wheel centre (+X forward, +Y up).

    ``shoulder_mm`` is the long-distance model's fixed shoulder, with the trunk at ``torso_deg``
    to the horizontal; ``pelvis_mm`` is the sprint model's pelvis (Annex:
    X_shoulder = L_torso cos(beta) - X_pelvis, Y_shoulder = L_torso sin(beta) + Y_pelvis).
    """

    shoulder_mm: tuple[float, float] = _spec((80.0, 332.0), -1500, 1500, unit="mm")
    pelvis_mm: tuple[float, float] = _spec((100.0, 50.0), -1500, 1500, unit="mm")
    torso_deg: float = _spec(20.0, -90, 90, unit="deg")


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

    @property
    def total_mass_kg(self) -> float:
        """Athlete plus chair [kg]."""
        return self.athlete.body_mass_kg + self.chair.mass_kg

    @classmethod
    def from_yaml(cls, path: str | Path | None = None) -> Setup:
        """Read and validate an athlete file (``safe_load`` only); ``None`` is the paper's dataset."""
        path = Path(path) if path is not None else DEFAULT_ATHLETE
        data = _read_yaml(path)
        return cls.from_dict(data, origin=str(path))

    @classmethod
    def from_dict(cls, data: Any, *, origin: str = "<dict>") -> Setup:
        """Build a validated Setup from a mapping shaped like an athlete file."""
        if not isinstance(data, dict):
            raise InputError(
                f"{origin}: the file must be a mapping of sections (name, athlete, chair, ...), "
                f"got {type(data).__name__}"
            )
        sections = {f.name: f.type for f in dataclasses.fields(cls)}
        allowed = [k for k in sections if k != "path"]
        _reject_unknown(data, allowed, origin, "")
        if "name" not in data or data["name"] in (None, ""):
            raise InputError(f"{origin}: field 'name' is missing: every athlete file needs a name")
        if not isinstance(data["name"], str):
            raise InputError(f"{origin}: field 'name' = {data['name']!r}: must be a text")
        source = data.get("source", "")
        if not isinstance(source, str):
            raise InputError(f"{origin}: field 'source' = {source!r}: must be a text")
        parts = {}
        for key, klass in SECTIONS.items():
            parts[key] = _build_section(klass, data.get(key, {}), origin, key)
        return cls(name=data["name"], source=source, path=origin, **parts)

    def to_dict(self) -> dict:
        """The athlete-file mapping (lists for ranges), suitable for ``yaml.safe_dump``."""
        out: dict[str, Any] = {"name": self.name, "source": self.source}
        for key in SECTIONS:
            sec = dataclasses.asdict(getattr(self, key))
            out[key] = {k: (list(v) if isinstance(v, tuple) else v) for k, v in sec.items()}
        return out

    def replace(self, **dotted: Any) -> Setup:
        """A validated copy with fields changed, by dotted name: ``replace(**{"chair.mass_kg": 8})``."""
        data = self.to_dict()
        for key, value in dotted.items():
            section, _, name = key.partition(".")
            if section not in SECTIONS or not name:
                raise InputError(f"{self.path or self.name}: unknown field '{key}'")
            _reject_unknown({name: value}, [f.name for f in dataclasses.fields(SECTIONS[section])],
                            self.path or self.name, section + ".")
            data[section][name] = value
        return Setup.from_dict(data, origin=self.path or self.name)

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


def _read_yaml(path: Path) -> Any:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the file ({exc.__class__.__name__})") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise InputError(f"{path}: not valid YAML{where}") from None


def _reject_unknown(data: dict, allowed: list[str], origin: str, prefix: str) -> None:
    for key in data:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f"; did you mean '{prefix}{close[0]}'?" if close else f"; allowed: {', '.join(allowed)}"
            raise InputError(f"{origin}: unknown field '{prefix}{key}'{hint}")


def _range_text(meta: dict) -> str:
    unit = f" {meta['unit']}" if meta["unit"] else ""
    return f"allowed range {meta['lo']:g} to {meta['hi']:g}{unit}"


def _check_number(value: Any, meta: dict, origin: str, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{origin}: field '{name}' = {value!r}: must be a number, {_range_text(meta)}")
    value = float(value)
    if not math.isfinite(value) or not meta["lo"] <= value <= meta["hi"]:
        hint = ""
        if meta["hint"] and meta["unit"] == "mm" and 0 < abs(value) < 1:
            hint = f" ({meta['hint']})"
        elif meta["hint"] and meta["unit"] == "m" and value > 3:
            hint = f" ({meta['hint']})"
        raise InputError(f"{origin}: field '{name}' = {value:g}: {_range_text(meta)}{hint}")
    return value


def _build_section(klass: type, data: Any, origin: str, section: str):
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise InputError(f"{origin}: section '{section}' = {data!r}: must be a mapping of fields")
    fields = {f.name: f for f in dataclasses.fields(klass)}
    _reject_unknown(data, list(fields), origin, section + ".")
    values = {}
    for name, value in data.items():
        meta = fields[name].metadata
        full = f"{section}.{name}"
        default = fields[name].default
        if value is None and meta["optional"]:
            values[name] = None
        elif meta["kind"] is str:
            if not isinstance(value, str):
                raise InputError(f"{origin}: field '{full}' = {value!r}: must be a file path (text)")
            values[name] = value
        elif isinstance(default, tuple):
            if not isinstance(value, (list, tuple)) or len(value) != 2:
                raise InputError(
                    f"{origin}: field '{full}' = {value!r}: must be a pair [a, b], {_range_text(meta)}"
                )
            pair = tuple(_check_number(v, meta, origin, full) for v in value)
            if name.endswith("_deg") and section == "limits" and not pair[0] < pair[1]:
                raise InputError(f"{origin}: field '{full}' = {list(value)!r}: needs min < max")
            values[name] = pair
        elif name == "drag_area_m2" and value == "samozino":
            values[name] = value
        else:
            values[name] = _check_number(value, meta, origin, full)
    return klass(**values)


# --------------------------------------------------------------------------------------------
# Parameter sets
# --------------------------------------------------------------------------------------------

_CHOICES = {
    "strength_model": ("anderson", "separable"),
    "velocity_factor": ("anderson", "hill", "linear"),
    "sign_rule": ("concentric", "push"),
    "inc_form": ("atan2", "literal"),
    "torso_rule": ("cycle", "step", "fixed"),
    "start_rule": ("static", "trapezoid"),
}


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
        if not path.exists():
            path = Path(key)
            if not path.exists():
                known = sorted(p.stem for p in PARAMETERS_DIR.glob("*.yaml"))
                raise InputError(
                    f"--params {key}: no such parameter set; choose one of {', '.join(known)} "
                    "or give a file path"
                )
        return cls.from_dict(_read_yaml(path), origin=str(path))

    @classmethod
    def from_dict(cls, data: Any, *, origin: str = "<dict>") -> Params:
        if not isinstance(data, dict):
            raise InputError(f"{origin}: a parameter set must be a mapping")
        names = [f.name for f in dataclasses.fields(cls) if f.name != "path"]
        _reject_unknown(data, names, origin, "")
        values = dict(data)
        for key, choices in _CHOICES.items():
            if key in values and values[key] not in choices:
                raise InputError(
                    f"{origin}: field '{key}' = {values[key]!r}: allowed {', '.join(choices)}"
                )
        if "velocity_scale" in values:
            values["velocity_scale"] = _check_number(
                values["velocity_scale"], {"lo": 0.2, "hi": 5.0, "unit": "", "hint": None},
                origin, "velocity_scale")
        for key in ("overrides", "provenance"):
            if not isinstance(values.get(key, {}), dict):
                raise InputError(f"{origin}: field '{key}' must be a mapping")
        return cls(path=origin, **values)

    def to_dict(self) -> dict:
        out = dataclasses.asdict(self)
        out.pop("path")
        return out

    def apply(self, setup: Setup) -> Setup:
        """The setup with this set's overrides applied (validated like an athlete file)."""
        return setup.replace(**self.overrides) if self.overrides else setup

    def replace(self, **changes: Any) -> Params:
        return Params.from_dict({**self.to_dict(), **changes}, origin=self.path or self.name)


def get_value(setup: Setup, params: Params, name: str) -> float:
    """The value of a dotted athlete-file field, or of ``velocity_scale``, as a number.

    ``environment.drag_area_m2: samozino`` gives the Samozino drag area it stands for.
    """
    if name == "velocity_scale":
        return params.velocity_scale
    section, _, field_name = name.partition(".")
    if section not in SECTIONS:
        raise InputError(f"unknown field '{name}'")
    value = getattr(getattr(setup, section), field_name)
    if isinstance(value, str):
        from rcmodel.model.resistance import drag_area

        return drag_area(setup)
    return float(value)


def field_range(name: str) -> tuple[float, float]:
    """Allowed (min, max) of a dotted athlete-file field, or of ``velocity_scale``."""
    if name == "velocity_scale":
        return 0.2, 5.0
    section, _, field_name = name.partition(".")
    meta = next(f for f in dataclasses.fields(SECTIONS[section]) if f.name == field_name).metadata
    return meta["lo"], meta["hi"]


def load(athlete: str | Path | None = None, params: str | Path | Params | None = None):
    """Read an athlete file and a parameter set; returns ``(setup, params)`` with overrides applied."""
    p = params if isinstance(params, Params) else Params.load(params)
    return p.apply(Setup.from_yaml(athlete)), p
