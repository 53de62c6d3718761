"""Parameter grids over athlete-file fields: ``--grid FIELD=START:STOP:STEP`` of ``rcmodel sweep``.

A grid varies athlete-file fields by dotted name (``chair.pushrim_diameter_mm``;
``seat.shoulder_mm[1]`` picks one member of a pair; a pair named without an index,
``seat.shoulder_mm=0:100:50``, varies both coordinates over the same values, every combination).
:func:`parse_grids` reads the options, :func:`check_values` refuses a value outside its field's
range whatever the athlete, :func:`grid_points` makes every combination and validates each through
:meth:`Setup.replace` before anything runs, so that a bad grid is a one-line error; each point is
then one :func:`rcmodel.studies.athlete.athlete_result`.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from rcmodel.errors import InputError
from rcmodel.inputs.config import SECTIONS, Setup, field_range

#: Most points of one grid (all fields together): each point is two searches (about a second).
MAX_GRID_POINTS = 2000


@dataclass(frozen=True)
class Grid:
    """One ``--grid`` option: a field (dotted name, optional pair index) and its values."""

    spec: str
    field: str
    index: int | None
    values: tuple[float, ...]

    @property
    def label(self) -> str:
        return self.field if self.index is None else f"{self.field}[{self.index}]"


_GRID_RE = re.compile(r"^\s*([A-Za-z_][\w]*\.[A-Za-z_]\w*)(?:\[([01])\])?\s*=\s*(.+?)\s*$")


def _grid_number(text: str, spec: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"--grid {spec}: {text[:40]!r} is not a number") from None
    if not math.isfinite(v):
        raise InputError(f"--grid {spec}: {text[:40]!r} is not a finite number")
    return v


def parse_grid(spec: str) -> Grid:
    """Parse ``FIELD=START:STOP:STEP`` (inclusive) or ``FIELD=A,B,C``; one-line errors."""
    shown = spec if len(spec) <= 120 else spec[:119] + "…"
    m = _GRID_RE.match(spec)
    if not m:
        raise InputError(f"--grid {shown}: expected FIELD=START:STOP:STEP or FIELD=A,B,C, "
                         "e.g. chair.pushrim_diameter_mm=330:410:20")
    name, index, rhs = m.group(1), m.group(2), m.group(3)
    if ":" in rhs:
        parts = rhs.split(":")
        if len(parts) != 3:
            raise InputError(f"--grid {shown}: a range is START:STOP:STEP (three numbers)")
        start, stop, step = (_grid_number(p, shown) for p in parts)
        if not step > 0:
            raise InputError(f"--grid {shown}: STEP = {step:g}: must be > 0")
        if stop < start:
            raise InputError(f"--grid {shown}: STOP = {stop:g} is below START = {start:g}")
        n = math.floor((stop - start) / step + 1e-9) + 1
        if n > MAX_GRID_POINTS:
            raise InputError(f"--grid {shown}: {n} values; allowed at most {MAX_GRID_POINTS}")
        values = tuple(round(start + i * step, 9) for i in range(n))
    else:
        parts = rhs.split(",")
        if len(parts) > MAX_GRID_POINTS:
            raise InputError(f"--grid {shown}: {len(parts)} values; allowed at most {MAX_GRID_POINTS}")
        values = tuple(_grid_number(p, shown) for p in parts)
        if len(set(values)) != len(values):
            raise InputError(f"--grid {shown}: repeated values")
    return Grid(spec=shown, field=name, index=None if index is None else int(index), values=values)


def _is_pair(name: str) -> bool:
    section, _, field = name.partition(".")
    klass = SECTIONS.get(section)
    found = [f for f in dataclasses.fields(klass) if f.name == field] if klass else []
    return bool(found) and isinstance(found[0].default, tuple)


def parse_grids(specs: list[str]) -> list[Grid]:
    """Every ``--grid`` option parsed (:func:`parse_grid`); a pair field without an index
    (``seat.shoulder_mm=0:100:50``) becomes two grids, ``[0]`` and ``[1]``, over the same values."""
    out = []
    for spec in specs:
        g = parse_grid(spec)
        if g.index is None and _is_pair(g.field):
            out += [dataclasses.replace(g, index=i) for i in (0, 1)]
        else:
            out.append(g)
    return out


def _specs(grids: list[Grid]) -> str:
    """The options as given (a pair's option once)."""
    return " --grid ".join(dict.fromkeys(g.spec for g in grids))


def check_values(grids: list[Grid]) -> None:
    """Refuse a value outside its field's range, whatever the athlete (one line naming --grid).

    For one coordinate of a pair the other is put at the far end of the field's range, so that only
    an athlete's own pair can make it invalid (``limits.torso_deg[0]=50`` with a file's maximum of
    45 deg: that athlete's error, which names its file).
    """
    probe = Setup(name="--grid")
    for g in grids:
        lo, hi = field_range(g.field)
        for v in g.values:
            value = v if g.index is None else ((v, hi) if g.index == 0 else (lo, v))
            try:
                probe.replace("--grid", **{g.field: value})
            except InputError as exc:
                why = str(exc).removeprefix("--grid: ")
                raise InputError(f"--grid {g.spec} ({g.label}={v:g}): {why}") from None


def _grid_changes(setup: Setup, grids: list[Grid], values: tuple[float, ...]) -> dict:
    changes: dict[str, Any] = {}
    for g, v in zip(grids, values, strict=True):
        if g.index is None:
            changes[g.field] = v
        else:
            section, _, name = g.field.partition(".")
            current = changes.get(g.field) or getattr(getattr(setup, section, None), name, None)
            if not isinstance(current, tuple | list) or len(current) != 2:
                raise InputError(f"--grid {g.spec}: field '{g.field}' is not a pair [a, b]; "
                                 "drop the [index]")
            pair = list(current)
            pair[g.index] = v
            changes[g.field] = tuple(pair)
    return changes


def check_grids(grids: list[Grid]) -> None:
    """The checks that need no athlete: no field twice, at most :data:`MAX_GRID_POINTS` points."""
    labels = [g.label for g in grids]
    if len(set(labels)) != len(labels):
        raise InputError(f"--grid: field repeated ({', '.join(labels)})")
    total = math.prod(len(g.values) for g in grids)
    if total > MAX_GRID_POINTS:
        raise InputError(f"--grid: {total} combinations; allowed at most {MAX_GRID_POINTS}")


def grid_points(setup: Setup, grids: list[Grid]) -> list[tuple[dict, Setup]]:
    """Every combination of the grids' values, each validated through :meth:`Setup.replace`.

    Returns ``[(values, setup), ...]`` with ``values`` keyed by grid label. Raises
    :class:`InputError` (one line, naming the ``--grid`` option) at the first bad value.
    """
    check_grids(grids)
    labels = [g.label for g in grids]
    out = []
    for combo in np.ndindex(*(len(g.values) for g in grids)):
        values = tuple(g.values[i] for g, i in zip(grids, combo, strict=True))
        try:
            point = setup.replace("--grid", **_grid_changes(setup, grids, values))
        except InputError as exc:  # the caller names the athlete file: not its path again here
            bad = ", ".join(f"{lab}={v:g}" for lab, v in zip(labels, values, strict=True))
            why = str(exc).removeprefix(f"{setup.path or setup.name}: ")
            raise InputError(f"--grid {_specs(grids)} ({bad}): {why}") from None
        out.append((dict(zip(labels, values, strict=True)), point))
    return out
