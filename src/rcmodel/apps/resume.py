"""What a sweep's output folder already holds: every report in it, and the inputs of each.

``rcmodel sweep`` writes beside each report ``<slug>.inputs.json``, in the same atomic commit as
the report's two files and renamed into place after them: the report's inputs (:func:`inputs_record`)
with their hash, and the SHA-256 of the two files. ``--resume`` keeps an athlete's report, without
computing it or touching its files, when :func:`reusable` finds that record unchanged and the
files it names unchanged too (an interrupted commit or a file edited by hand is computed again).

The inputs of a report:

* the athlete file's bytes, and those of its strength table (``athlete.strength_table``);
* the parameter set (every field, so a set given by name or by file counts by content) and the
  ``params`` argument the report shows;
* the search grids (``--quick`` or the paper's) and the model family (``--model``);
* the report template's bytes and the athlete file's path as the report names it;
* the package: its version and a digest of its files (:func:`package_digest`), so that an edited
  checkout counts as a new version, and the versions of the stack that shapes the report's bytes
  (:data:`STACK`).

:func:`reports_in` lists every report in a folder (a ``<slug>.json`` result with its
``<slug>.ipynb``), whichever sweep wrote it: the folder's summary is rebuilt from them.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import os
from importlib import metadata
from pathlib import Path

from rcmodel import __version__
from rcmodel.io import canonical_json
from rcmodel.report import tables

#: Suffix of a report's inputs file.
SUFFIX = ".inputs.json"
#: Distributions whose versions shape a report's bytes (numbers, figures, notebook format).
STACK = ("numpy", "scipy", "pandas", "plotly", "papermill", "nbformat", "nbclient", "ipykernel")


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


@functools.cache
def package_digest() -> str:
    """SHA-256 over the relative paths and bytes of the installed package's files (no caches)."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for p in sorted(root.rglob("*")):
        rel = p.relative_to(root)
        if p.is_file() and "__pycache__" not in rel.parts and p.suffix != ".pyc":
            h.update(rel.as_posix().encode() + b"\0" + hashlib.sha256(p.read_bytes()).digest())
    return h.hexdigest()


@functools.cache
def stack_versions() -> dict:
    out = {}
    for name in STACK:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def _file_hash(path: Path | None) -> str | None:
    try:
        return sha256(path.read_bytes()) if path is not None else None
    except OSError:
        return None


def inputs_record(job, *, params, params_arg: str, quick: bool, model: str, template: Path,
                  out_dir: Path) -> dict:
    """Everything that goes into one athlete's report (see the module docstring), as JSON data."""
    setup = job.setup
    table = setup.athlete.strength_table
    table_path = None
    if table:
        table_path = Path(table) if Path(table).is_absolute() else setup.base_dir / table
    return {
        "athlete_file": Path(os.path.relpath(Path(job.path).resolve(), out_dir)).as_posix(),
        "athlete_sha256": _file_hash(Path(job.path)),
        "strength_table": Path(table).name if table else None,
        "strength_table_sha256": _file_hash(table_path),
        "params": params.name, "params_argument": params_arg,
        "params_sha256": sha256(canonical_json(dataclasses.asdict(params)).encode()),
        "quick": bool(quick), "model": model,
        "template": template.name, "template_sha256": _file_hash(template),
        "rcmodel_version": __version__, "package_sha256": package_digest(),
        "stack": stack_versions(),
    }


def inputs_hash(record: dict) -> str:
    return sha256(canonical_json(record).encode())


def inputs_file(slug: str, record: dict, files: dict[str, str]) -> tuple[str, str]:
    """Name and text of ``<slug>.inputs.json`` for a report's ``files`` (name -> text)."""
    doc = {"inputs": record, "inputs_sha256": inputs_hash(record),
           "files": {name: sha256(text.encode("utf-8")) for name, text in sorted(files.items())}}
    return f"{slug}{SUFFIX}", canonical_json(doc)


def reusable(out: Path, slug: str, record: dict) -> dict | None:
    """The result of the report ``slug`` in ``out`` if its inputs are ``record`` and its files are
    those its inputs file names; ``None`` otherwise."""
    try:
        doc = json.loads((out / f"{slug}{SUFFIX}").read_text(encoding="utf-8"))
        if doc["inputs_sha256"] != inputs_hash(record) or set(doc["files"]) != {
                f"{slug}.ipynb", f"{slug}.json"}:
            return None
        for name, digest in doc["files"].items():
            if sha256((out / name).read_bytes()) != digest:
                return None
        result = json.loads((out / f"{slug}.json").read_text(encoding="utf-8"))
        tables.summary_row(result)
    except (OSError, ValueError, KeyError, TypeError, IndexError, AttributeError):
        return None
    return result


def read_result(out: Path, slug: str) -> dict | None:
    """The result of the report ``slug`` in ``out`` (its ``.json`` beside its ``.ipynb``), or None."""
    if not (out / f"{slug}.ipynb").is_file():
        return None
    try:
        result = json.loads((out / f"{slug}.json").read_text(encoding="utf-8"))
        tables.summary_row(result)
    except (OSError, ValueError, KeyError, TypeError, IndexError, AttributeError):
        return None
    return result


def reports_in(out: Path) -> dict[str, dict]:
    """Every report in ``out``: slug -> result, for each ``<slug>.json`` result with its notebook."""
    found = {}
    for p in sorted(out.glob("*.json")):
        slug = p.name[:-len(".json")]
        if slug.endswith(SUFFIX[:-len(".json")]) or slug.endswith("-grid") or slug.endswith("-figure"):
            continue
        result = read_result(out, slug)
        if result is not None:
            found[slug] = result
    return found
