"""File names of the sweep's pages: a safe ASCII stem per athlete, unique within one sweep."""

from __future__ import annotations

import re
import unicodedata

#: Stems that would collide with the sweep's own files.
RESERVED = {"index", "summary"}


def slugify(name: str, *, max_length: int = 60) -> str:
    """An ASCII file-name stem for an athlete name: ``"José / T54 sprinter"`` -> ``jose-t54-sprinter``.

    Accents are dropped (NFKD), every run of other characters (spaces, slashes, dots...) becomes
    one ``-``; empty names give ``athlete``; names of the sweep's own files get ``-athlete``.
    """
    text = unicodedata.normalize("NFKD", str(name)[: 4 * max_length]).encode("ascii", "ignore")
    text = re.sub(r"[^A-Za-z0-9]+", "-", text.decode("ascii")).strip("-").lower()
    text = text[:max_length].strip("-") or "athlete"
    if text in RESERVED or text.endswith("-grid") or text.endswith("-grid-figure"):
        text += "-athlete"
    return text


def unique_slugs(names: list[str]) -> list[str]:
    """:func:`slugify` each name, adding ``-2``, ``-3``... to repeats (in order)."""
    seen: set[str] = set()
    out = []
    for name in names:
        base = slugify(name)
        slug, n = base, 1
        while slug in seen:
            n += 1
            slug = f"{base}-{n}"
        seen.add(slug)
        out.append(slug)
    return out
