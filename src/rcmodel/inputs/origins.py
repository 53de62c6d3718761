"""Where each value of an athlete file comes from: the file, an estimate, or a default.

Nothing about the athlete is silent (ARCHITECTURE.md, athlete file):

* the athlete's own segment lengths, body mass and stature (:data:`REQUIRED`) must be in the file;
  a length may say ``estimate`` instead of a number (``arm_length_mm: estimate``), filled from
  ``height_m``, ``body_mass_kg`` and ``sex`` by :func:`rcmodel.inputs.anthropometry.estimate`
  (de Leva 1996 proportions) and marked as an estimate;
* a missing chair, limits, seat or environment value takes the paper's dataset's value (the
  dataclass default) and is listed by :func:`defaults_note`, the one line the command line and the
  sweep print on stderr; ``rcmodel athlete check`` lists every field with its origin
  (:func:`table`).

:attr:`rcmodel.inputs.config.Setup.origins` maps a field path (``chair.mass_kg``) to ``"file"``,
``"estimate: <source>"``, ``"default"`` or ``"set: <by whom>"`` (a parameter set's override, a
grid point).
"""

from __future__ import annotations

import dataclasses

from rcmodel.errors import InputError
from rcmodel.inputs import anthropometry, fields

#: The word that asks for an estimate in place of a number.
ESTIMATE = "estimate"
#: The athlete's own values every athlete file must give (or, for a length, ``estimate``).
REQUIRED = ("arm_length_mm", "forearm_length_mm", "torso_length_mm", "body_mass_kg", "height_m")
#: What :func:`rcmodel.inputs.anthropometry.estimate` needs from the file.
ESTIMATE_INPUTS = ("height_m", "body_mass_kg", "sex")
#: Accepted spellings of ``athlete.sex`` -> the name :mod:`rcmodel.inputs.anthropometry` takes.
SEX_NAMES = {"male": "male", "m": "male", "female": "female", "f": "female"}
#: Classes of wheelchair racing (World Para Athletics) ``athlete.classification`` may record. The
#: model does not change with the class: an athlete with impaired arm function (T51, T52, T32-T34)
#: needs measured strength (``strength_table``) or a ``strength_scale``, and a class's trunk range
#: goes into ``limits.torso_deg`` (no class-specific trunk range was found: research notes).
CLASSES = {c: c for c in ("T32", "T33", "T34", "T51", "T52", "T53", "T54")}

FILE, DEFAULT = "file", "default"


def estimable(athlete_fields) -> tuple[str, ...]:
    """The athlete fields an ``estimate`` can fill (those :func:`anthropometry.estimate` gives)."""
    known = anthropometry.estimate(1.75, 60.0, "male")
    return tuple(f for f in athlete_fields if f in known)


def asks_estimate(value, name: str, estimable: tuple[str, ...], where: str) -> bool:
    """Whether a file's ``value`` for athlete field ``name`` is the word ``estimate`` (and allowed)."""
    if not (isinstance(value, str) and value == ESTIMATE) or not (
            name in estimable or name in REQUIRED):
        return False
    if name not in estimable:
        raise InputError(f"{where} = {ESTIMATE}: only {', '.join(estimable)} can be estimated; "
                         "give the value")
    return True


def complete(athlete, data: dict, sections: dict[str, type], origin: str):
    """The athlete with its ``estimate`` fields filled, and the origin of every field.

    Checks that the file gives every :data:`REQUIRED` field (:func:`check_required`); returns
    ``(athlete, origins)`` for :class:`rcmodel.inputs.config.Setup`.
    """
    given = data.get("athlete") or {}
    check_required(given, origin)
    asked = [k for k, v in given.items() if isinstance(v, str) and v == ESTIMATE]
    athlete, estimated = fill_estimates(athlete, asked, given, origin)
    return athlete, of_file(data, sections, estimated)


def check_required(given: dict, origin: str) -> None:
    """One line naming every required athlete field the file leaves out."""
    missing = [f for f in REQUIRED if f not in given]
    if missing:
        raise InputError(
            f"{origin}: athlete {', '.join(missing)} missing: give the athlete's own values, or "
            f"'{ESTIMATE}' for a length (from height_m, body_mass_kg, sex); 'rcmodel athlete new' "
            "writes a complete file")


def fill_estimates(athlete, asked: list[str], given: dict, origin: str):
    """The athlete with the ``estimate`` fields filled; returns ``(athlete, origins)``.

    ``athlete`` is the validated :class:`rcmodel.inputs.config.Athlete` (its asked fields still at
    their defaults), ``given`` the file's athlete section (to tell a given stature from a default).
    """
    if not asked:
        return athlete, {}
    lacking = [f for f in ESTIMATE_INPUTS if given.get(f) in (None, ESTIMATE)]
    if lacking:
        raise InputError(
            f"{origin}: field 'athlete.{asked[0]}' = {ESTIMATE}: an estimate needs "
            f"{', '.join('athlete.' + f for f in ESTIMATE_INPUTS)} in the file "
            f"(missing: {', '.join('athlete.' + f for f in lacking)}; sex: male or female)")
    est = anthropometry.estimate(athlete.height_m, athlete.body_mass_kg, athlete.sex)
    values = {name: est[name].value for name in asked}
    return (dataclasses.replace(athlete, **values),
            {f"athlete.{name}": f"{ESTIMATE}: {est[name].source}" for name in asked})


def of_file(data: dict, sections: dict[str, type], estimated: dict[str, str]) -> dict[str, str]:
    """Every field path of an athlete file -> ``file``, ``default`` or its estimate's origin."""
    out = {}
    for section, klass in sections.items():
        given = data.get(section) or {}
        for f in dataclasses.fields(klass):
            out[f"{section}.{f.name}"] = FILE if f.name in given else DEFAULT
    out.update(estimated)
    return out


def defaulted(setup) -> list[str]:
    """The field paths of ``setup`` that hold the paper dataset's default (not the file's value);
    an optional field left empty (``None``: not used, or estimated where a model needs it) is not
    a default."""
    return [k for k, v in setup.origins.items()
            if v == DEFAULT and fields.get(setup, k) is not None]


def defaults_note(setup, shown: str | None = None) -> str | None:
    """One line listing the fields taken from the paper's dataset, or ``None`` when there are none.

    ``chair.wheelbase_mm = 1500`` style, grouped in the order of the file's sections.
    """
    keys = defaulted(setup)
    if not keys:
        return None
    values = ", ".join(f"{k} = {_show(fields.get(setup, k))}" for k in keys)
    return (f"{shown or setup.path or setup.name}: not in the file, the paper's dataset values "
            f"are used: {values}")


def _show(value) -> str:
    if isinstance(value, tuple):
        return "[" + ", ".join(f"{v:g}" for v in value) + "]"
    return f"{value:g}" if isinstance(value, float) else str(value)


def table(setup) -> list[tuple[str, str, str]]:
    """``(field path, value, origin)`` for every field of ``setup``, in file order."""
    rows = []
    for key, origin in setup.origins.items():
        value = fields.get(setup, key)
        if value is None and origin == DEFAULT:
            origin = "not given"
        rows.append((key, _show(value), origin))
    return rows
