"""The sources of the data files: the line comments that name where each value comes from.

Athlete files and parameter sets cite their values in YAML line comments
(``arm_length_mm: 250   # Loiseau et al. 2022, sec. 2.3``); :func:`annotated_fields` reads a file
into a table of (section, field, value, source) for the book's methods page.
"""

from __future__ import annotations

from pathlib import Path

from rcmodel.inputs import safeyaml


def _comments(text: str) -> dict:
    """(section or None, key) -> the line comment of that key (text after '#')."""
    comments, section = {}, None
    for line in text.splitlines():
        body, _, comment = line.partition("#")
        if not body.strip():
            continue
        key = body.split(":", 1)[0].strip()
        nested = line.startswith(" ")
        if not nested:
            section = key
        comments[(section if nested else None, key)] = comment.strip()
    return comments


def annotated_fields(path: str | Path):
    """A YAML data file as a DataFrame: ``section``, ``field``, ``value`` and ``source`` (its comment).

    Top-level scalars have an empty section; mappings one row per field.
    """
    import pandas as pd

    path = Path(path)
    text = path.read_text(encoding="utf-8")
    data = safeyaml.load(path)
    comments = _comments(text)
    rows = []
    for key, value in data.items():
        if isinstance(value, dict):
            rows += [(key, sub, str(v), comments.get((key, sub), "")) for sub, v in value.items()]
        else:
            rows.append(("", key, str(value), comments.get((None, key), "")))
    return pd.DataFrame(rows, columns=["section", "field", "value", "source"])
