"""The one atomic writer and the one JSON canonicaliser of the package (no model, no inputs).

Every file the package writes goes through :func:`write_atomic` (one file) or
:func:`commit_files` (several files that belong together): the text is written to a temporary
file in the destination folder and renamed into place, so that a failed or interrupted run never
leaves half a file and never replaces a good file with a partial one. Every JSON result goes
through :func:`canonical` / :func:`canonical_json`: sorted keys, floats rounded to
:data:`DIGITS` decimals, no NaN, a final newline -- so that reruns are byte-identical.

:func:`commit_files` raises the operating system's errors (``OSError``); its callers turn them
into their own one-line messages. :func:`write_atomic` (and the preflight :func:`check_writable`,
called before a long computation) raise a one-line ``rcmodel.errors.InputError`` (the command
line: exit 2).
"""

from __future__ import annotations

import json
import math
import os
import stat
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

#: Decimals kept for every float of a result file (mm to 1 um, m/s to 1 um/s, s to 1 us).
DIGITS = 6


def canonical(obj: Any, digits: int | None = DIGITS) -> Any:
    """JSON-ready copy: floats rounded to ``digits`` decimals (-0.0 -> 0.0, NaN/inf -> None).

    ``digits=None`` keeps every float as it is (the command line's ``--json`` output).

    Tuples and arrays become lists, NumPy scalars Python scalars, mapping keys text.
    """
    if isinstance(obj, dict):
        return {str(k): canonical(v, digits) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [canonical(v, digits) for v in obj]
    if isinstance(obj, np.ndarray):
        return canonical(obj.tolist(), digits)
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        if not math.isfinite(v):
            return None
        if digits is None:
            return v
        v = round(v, digits)
        return 0.0 if v == 0 else v
    return obj


def canonical_json(obj: Any, digits: int = DIGITS) -> str:
    """The canonical text of a JSON file: :func:`canonical`, sorted keys, indent 2, final newline."""
    return json.dumps(canonical(obj, digits), sort_keys=True, indent=2, ensure_ascii=False) + "\n"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def commit_files(files: Mapping[str | Path, str], *, before_rename: Callable[[], None] | None = None
                 ) -> None:
    """Write every file through a temporary name in its folder, then rename them all into place.

    Nothing is renamed unless every temporary file was written; on any error or interruption the
    temporary files are removed and the previous files are untouched. ``before_rename`` (if given)
    is called after the writes and before the first rename; raising there aborts the commit (the
    sweep's workers use it to check that their parent is still alive).
    """
    temps: list[tuple[str, Path]] = []
    try:
        for path, text in files.items():
            path = Path(path)
            fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
            temps.append((tmp, path))
            with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
                fh.write(text)
            os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600 files
        if before_rename is not None:
            before_rename()
        for tmp, path in temps:
            os.replace(tmp, path)
    finally:
        for tmp, _ in temps:
            Path(tmp).unlink(missing_ok=True)


def check_writable(path: str | Path, what: str = "output") -> Path:
    """The real path a file can be written to, or a one-line ``InputError`` (before any work).

    Refused: a folder given as a file, a device, FIFO or socket (use ``-`` for stdout), a missing
    parent folder or one that is a file, a folder where no file can be created (``/proc``, read
    only, no permission: a probe file is created and removed). Symbolic links are followed, so
    that a link stays a link.
    """
    from rcmodel.errors import InputError

    shown = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(path))
    shown = shown if len(shown) <= 120 else shown[:120] + "..."
    try:
        real = Path(os.path.realpath(path))
        if real.exists():
            mode = real.stat().st_mode
            if stat.S_ISDIR(mode):
                raise InputError(f"{what} {shown}: is a folder; give a file name")
            if not stat.S_ISREG(mode):
                raise InputError(f"{what} {shown}: is a device, pipe or socket, not a regular "
                                 "file; give a file name ('-' for stdout where allowed)")
        parent = real.parent
        if not parent.exists():
            raise InputError(f"{what} {shown}: folder {Path(path).parent} does not exist")
        if not parent.is_dir():
            raise InputError(f"{what} {shown}: {Path(path).parent} is not a folder")
        fd, probe = tempfile.mkstemp(prefix=f".{real.name[:50]}.", suffix=".probe", dir=parent)
        os.close(fd)
        os.unlink(probe)
    except InputError:
        raise
    except OSError as exc:
        raise InputError(f"{what} {shown}: cannot write there ({exc.strerror or exc})") from None
    except ValueError as exc:  # a NUL byte in the path
        raise InputError(f"{what} {shown}: not a usable path ({exc})") from None
    return real


def write_atomic(path: str | Path, text: str, what: str = "output") -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename.

    The path is checked first (:func:`check_writable`); any error is a one-line ``InputError``
    naming the file, and the previous file, if any, is left untouched.
    """
    from rcmodel.errors import InputError

    real = check_writable(path, what)
    try:
        commit_files({real: text})
    except OSError as exc:
        raise InputError(f"{what} {real}: cannot write ({exc.strerror or exc})") from None
