"""One sweep at a time in an output folder: a lock file that names its holder.

Two sweeps writing into one ``--out`` folder at once would each write ``summary.csv`` and
``index.md`` from what they saw, the last one to finish winning. So a sweep holds
:data:`LOCK_NAME` in its folder for its whole run (:func:`acquire`, :meth:`FolderLock.release`):
an advisory ``flock`` on the file, and in it the holder's pid, host and start time. A second
sweep there gets one line naming the holder (an :class:`rcmodel.errors.InputError`: exit 2).

The lock belongs to the holder's open file, so the operating system releases it when that process
ends, however it ends (SIGKILL included): a lock file left by a dead sweep holds no lock, and the
next sweep takes it over, with no pid check and no race between two newcomers (``flock`` is
atomic). The holder removes the file when it finishes; a newcomer that locked a file just removed
that way sees that the path no longer names its file and tries again.

Where ``flock`` is missing (not POSIX) there is no lock: the folder's summary is still rebuilt
from every report in it (:mod:`rcmodel.apps.sweep`).
"""

from __future__ import annotations

import json
import os
import socket
import time
from pathlib import Path

from rcmodel.errors import InputError

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX
    fcntl = None

#: The lock file in an output folder (hidden: the book does not list it).
LOCK_NAME = ".rcmodel-sweep.lock"


class FolderLock:
    """A held lock on an output folder (release it with :meth:`release`)."""

    def __init__(self, path: Path, fd: int | None):
        self.path, self.fd = path, fd

    def release(self) -> None:
        """Remove the lock file, then let the lock go (idempotent)."""
        if self.fd is None:
            return
        try:
            self.path.unlink(missing_ok=True)
        finally:
            os.close(self.fd)
            self.fd = None

    def __enter__(self) -> FolderLock:
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def holder_text(text: str) -> str:
    """The holder of a lock, in words, from the lock file's text."""
    try:
        info = json.loads(text)
        return f"pid {int(info['pid'])} on host {str(info['host'])[:80]}, started {info['started']}"
    except (ValueError, KeyError, TypeError):
        return "holder unknown: its lock file is being written or unreadable"


def _read(fd: int) -> str:
    os.lseek(fd, 0, os.SEEK_SET)
    return os.read(fd, 4096).decode("utf-8", "replace")


def acquire(out: Path, *, what: str = "--out") -> FolderLock:
    """Lock the folder ``out`` for this process; :class:`InputError` naming the holder if taken."""
    path = Path(out) / LOCK_NAME
    if fcntl is None:  # pragma: no cover - not POSIX
        return FolderLock(path, None)
    shown = str(out)[:200]
    for _ in range(100):
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise InputError(f"{what} {shown}: cannot create its lock file {LOCK_NAME} "
                             f"({exc.strerror or type(exc).__name__})") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = holder_text(_read(fd))
            os.close(fd)
            raise InputError(f"{what} {shown}: another sweep is writing there ({holder}); "
                             f"wait for it to end or give another {what}") from None
        except OSError as exc:   # a file system without locks
            os.close(fd)
            raise InputError(f"{what} {shown}: cannot lock {LOCK_NAME} there "
                             f"({exc.strerror or type(exc).__name__})") from None
        try:
            mine = os.fstat(fd).st_ino == os.stat(path).st_ino
        except FileNotFoundError:
            mine = False
        if not mine:  # its holder removed it as we locked it: lock the new file
            os.close(fd)
            continue
        info = {"pid": os.getpid(), "host": socket.gethostname(),
                "started": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())}
        os.ftruncate(fd, 0)
        os.lseek(fd, 0, os.SEEK_SET)
        os.write(fd, (json.dumps(info) + "\n").encode("utf-8"))
        return FolderLock(path, fd)
    raise InputError(f"{what} {shown}: its lock file keeps changing; another sweep is "
                     "starting and ending there")
