"""Disk cache for figures that take seconds to compute (the static sliders of the interactive page).

The interactive page's static sliders run the model on a grid (about 40 s for its three figures).
The book build computes them once; in JupyterLab or Binder, Run All then loads them from this
cache instead of recomputing them.

Key
    the figure's name, ``repr`` of the inputs it is built from, and a fingerprint of the
    installed ``rcmodel`` package: SHA-256 of every ``.py`` and data file in it (the athlete
    files and parameter sets of ``rcmodel/data`` included). Any change of code, data or inputs
    gives a new key, so a cached figure is always the one the code would compute now.
Folder
    ``$RCMODEL_CACHE_DIR``, else ``$XDG_CACHE_HOME/rcmodel/figures``, else
    ``~/.cache/rcmodel/figures``. One JSON file per figure (``plotly.io.to_json``), written
    atomically. A folder that cannot be written just means no cache (the figure is computed).
"""

from __future__ import annotations

import functools
import hashlib
import os
import tempfile
from pathlib import Path

#: Environment variable that overrides the cache folder.
CACHE_ENV = "RCMODEL_CACHE_DIR"
#: Number of figures loaded from the cache / computed in this process (for tests).
stats = {"hits": 0, "misses": 0}


def cache_dir() -> Path:
    """The cache folder (see the module docstring; not created here)."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "rcmodel" / "figures"


@functools.cache
def package_fingerprint() -> str:
    """SHA-256 over the relative path and bytes of every source and data file of ``rcmodel``."""
    import rcmodel

    root = Path(rcmodel.__file__).resolve().parent
    digest = hashlib.sha256()
    for folder, dirs, files in os.walk(root, followlinks=True):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(files):
            if name.endswith((".pyc", ".pyo")):
                continue
            path = Path(folder) / name
            digest.update(str(path.relative_to(root)).encode() + b"\0")
            digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()


def cache_path(name: str, *inputs) -> Path:
    """File of the figure ``name`` built from ``inputs`` (their ``repr`` is part of the key)."""
    key = hashlib.sha256("\0".join([name, repr(inputs), package_fingerprint()]).encode())
    return cache_dir() / f"{name}-{key.hexdigest()[:20]}.json"


def cached_figure(name: str, build, *inputs):
    """``build()`` (a ``go.Figure``), or the same figure from the cache when it is there.

    ``inputs`` are what the figure is computed from (setup, parameter set, grid values); they
    only enter the key. A cache file that cannot be read is recomputed and rewritten.
    """
    import plotly.io as pio

    path = cache_path(name, *inputs)
    try:
        fig = pio.from_json(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        fig = None
    if fig is not None:
        stats["hits"] += 1
        return fig
    stats["misses"] += 1
    fig = build()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile("w", encoding="utf-8", dir=path.parent,
                                         suffix=".tmp", delete=False) as tmp:
            tmp.write(pio.to_json(fig, validate=False))
        os.chmod(tmp.name, 0o644)
        os.replace(tmp.name, path)
    except OSError:
        pass          # a read-only home: no cache, the figure is still shown
    return fig


__all__ = ["CACHE_ENV", "cache_dir", "cache_path", "cached_figure", "package_fingerprint",
           "stats"]
