"""Race data to compare the sprint model with: summary values only, each row with its source.

``data/reference/race_data.csv`` holds the published numbers we have (research/literature.md sec. 5;
Sauret et al. 2021 only as the paper quotes it). No speed curve was available, so nothing here is a
curve point: every row is one summary number and ``kind`` says which:

``race_time``
    ``value`` [s] is the time for the race of ``event_m`` metres.
``max_speed``
    ``value`` [m/s] is a maximal speed, reached at ``at_distance_m`` / ``at_time_s`` when known.
``max_speed_location``
    where (``at_distance_m``, ``at_time_s``) the maximal speed was reached; the speed is not given.
``split_mean_speed``
    ``value`` [m/s] is the mean speed between ``from_m`` and ``to_m``.
``mean_speed``
    ``value`` [m/s] is a race's mean speed (``from_m`` 0 to ``to_m`` = ``event_m``).
``distance_in_time``
    ``value`` [m] covered in ``at_time_s`` (``setting`` says where: track or ergometer).

``provenance`` says how the number was read; ``label`` is a short name for figure legends.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rcmodel.errors import InputError
from rcmodel.inputs.config import DATA_DIR

REFERENCE_DIR = DATA_DIR / "reference"
RACE_DATA = REFERENCE_DIR / "race_data.csv"
KINDS = ("race_time", "max_speed", "max_speed_location", "split_mean_speed", "mean_speed",
         "distance_in_time")
COLUMNS = ("source", "label", "provenance", "athlete", "class", "sex", "event_m", "setting",
           "kind", "value", "unit", "at_distance_m", "at_time_s", "from_m", "to_m", "note")


def race_data(path: str | Path = RACE_DATA):
    """The reference race data as a DataFrame (columns of the CSV, numbers as floats).

    One derived column is added: ``mean_speed_m_s`` = ``event_m`` / ``value`` for ``race_time``
    rows (the race's mean speed, a summary value), the ``value`` itself for ``mean_speed`` and
    ``split_mean_speed`` rows, NaN otherwise.

    >>> df = race_data()
    >>> float(df.loc[(df.kind == "race_time") & (df.event_m == 100), "value"].min())
    13.63
    """
    import pandas as pd

    path = Path(path)
    try:
        df = pd.read_csv(path, dtype={"class": str, "sex": str, "athlete": str, "note": str})
    except FileNotFoundError:
        raise InputError(f"{path}: reference data not found") from None
    missing = [c for c in COLUMNS if c not in df.columns]
    if missing:
        raise InputError(f"{path}: lacks column(s) {', '.join(missing)}")
    if df["source"].isna().any() or (df["source"].astype(str).str.strip() == "").any():
        row = int(np.flatnonzero(df["source"].isna().to_numpy()
                                 | (df["source"].astype(str).str.strip() == "").to_numpy())[0])
        raise InputError(f"{path}: row {row + 2} has no source")
    bad = ~df["kind"].isin(KINDS)
    if bad.any():
        row = int(np.flatnonzero(bad.to_numpy())[0])
        raise InputError(f"{path}: row {row + 2}, field 'kind' = {df['kind'].iloc[row]!r}: "
                         f"allowed {', '.join(KINDS)}")
    for col in ("event_m", "value", "at_distance_m", "at_time_s", "from_m", "to_m"):
        df[col] = pd.to_numeric(df[col], errors="raise").astype(float)
    mean = np.where(df["kind"] == "race_time", df["event_m"] / df["value"], np.nan)
    mean = np.where(df["kind"].isin(["mean_speed", "split_mean_speed"]), df["value"], mean)
    df["mean_speed_m_s"] = mean
    return df
