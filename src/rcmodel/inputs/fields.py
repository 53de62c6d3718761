"""The one parser of dotted field paths: ``section.field`` and ``section.field[i]``.

Athlete-file fields are named by their section and key (``chair.mass_kg``); one coordinate of a
pair is named with an index (``seat.shoulder_mm[1]``, the shoulder's height). Parameter-set
overrides, calibration unknowns, sensitivity parameters, sweep grids and the interactive page's
sliders all name fields this way and parse them here.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from rcmodel.errors import InputError

_PATH = re.compile(r"^(?P<section>[a-z_]+)\.(?P<name>[a-z0-9_]+)(?:\[(?P<index>[01])\])?$")


@dataclass(frozen=True)
class FieldPath:
    """A parsed field path: ``section``, ``name`` and the coordinate ``index`` (or ``None``)."""

    section: str
    name: str
    index: int | None = None

    @property
    def dotted(self) -> str:
        """``section.name`` without the index (the key ``Setup.replace`` takes)."""
        return f"{self.section}.{self.name}"

    def __str__(self) -> str:
        return self.dotted + ("" if self.index is None else f"[{self.index}]")


def parse(path: str, *, what: str = "field") -> FieldPath:
    """Parse ``section.field`` or ``section.field[i]`` (i = 0 or 1).

    Checks the form only; whether the section and the field exist is checked where the athlete
    file is defined (:meth:`rcmodel.inputs.config.Setup.replace`,
    :func:`rcmodel.inputs.config.field_range`). Raises :class:`rcmodel.errors.InputError` naming
    ``what`` for a malformed path.

    >>> parse("seat.shoulder_mm[1]")
    FieldPath(section='seat', name='shoulder_mm', index=1)
    """
    m = _PATH.match(str(path).strip())
    if not m:
        raise InputError(f"{what} {path!r}: not a field path; write section.field or "
                         "section.field[0|1], e.g. chair.mass_kg or seat.shoulder_mm[1]")
    return FieldPath(m["section"], m["name"], None if m["index"] is None else int(m["index"]))


def get(setup, path: str | FieldPath):
    """The value of a field path in a :class:`rcmodel.inputs.config.Setup` (a coordinate if indexed)."""
    p = path if isinstance(path, FieldPath) else parse(path)
    value = getattr(getattr(setup, p.section), p.name)
    return value[p.index] if p.index is not None else value
