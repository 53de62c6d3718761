"""Where the sweep's tasks run: local worker processes (default) or a Dask cluster.

An executor runs a task function over payloads and yields the task's return values in completion
order. Tasks never write files: they return the texts of their files, and the sweep (the client,
in the caller's process) writes them atomically. So nothing can be written after the sweep is gone.

* :class:`LocalExecutor` -- ``--jobs N`` processes (``spawn``) on this machine; ``N = 1`` runs in
  the sweep's own process. Each worker dies with the sweep, however the sweep dies: on Linux the
  kernel sends it SIGTERM when its parent ends (``PR_SET_PDEATHSIG``, also after a SIGKILL of the
  parent), every task first checks that the parent is still the one that started it, and the
  report kernels a worker starts exit when their worker is gone (ipykernel's parent poller).
* :class:`DaskExecutor` -- ``--scheduler tcp://HOST:PORT``: the tasks go to the workers of a
  ``dask.distributed`` cluster, the results come back to the client. Every worker needs the same
  ``rcmodel`` installed, and reads the athlete files and the output folder at the same paths as
  the client (a shared file system), since the report kernels run there.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
from collections.abc import Callable, Iterable, Iterator

from rcmodel.errors import InputError

_PR_SET_PDEATHSIG = 1
#: Pid of the sweep that started this worker process (``None`` in the sweep's own process).
_parent_pid: int | None = None


class ParentGone(RuntimeError):
    """The sweep that started this worker has ended: the worker stops without writing anything."""


def check_parent() -> None:
    """Raise :class:`ParentGone` if this is a worker whose sweep has ended (its parent changed)."""
    if _parent_pid is not None and os.getppid() != _parent_pid:
        raise ParentGone(f"the sweep (pid {_parent_pid}) has ended")


def _exit_worker(signum, frame):
    raise SystemExit(128 + signum)  # unwinds (kernels shut down), no traceback


def _init_worker(parent_pid: int) -> None:
    """Worker start: die with the parent, leave Ctrl-C to the parent, unwind cleanly on SIGTERM."""
    global _parent_pid
    _parent_pid = parent_pid
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _exit_worker)
    if sys.platform.startswith("linux"):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(128 + signal.SIGTERM)
    quiet_environment()
    from multiprocessing.util import Finalize

    from rcmodel.report import kernel

    Finalize(None, kernel.shutdown, exitpriority=10)  # the worker's report kernel, at its exit


def quiet_environment() -> None:
    """No stray stderr lines from the report kernels (debugpy's frozen-modules warning)."""
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")


def _shutdown_kernel() -> None:
    from rcmodel.report import kernel

    kernel.shutdown()


class LocalExecutor:
    """``jobs`` worker processes on this machine (``1``: the caller's own process)."""

    def __init__(self, jobs: int = 1):
        self.jobs = jobs

    def run(self, task: Callable, payloads: list, on_error: Callable | None = None) -> Iterator:
        """Yield ``task(p)`` for every payload, in completion order (tasks catch their own errors)."""
        if self.jobs <= 1 or len(payloads) <= 1:
            quiet_environment()
            for p in payloads:
                yield task(p)
            return
        import multiprocessing

        ctx = multiprocessing.get_context("spawn")
        pool = ctx.Pool(min(self.jobs, len(payloads)), initializer=_init_worker,
                        initargs=(os.getpid(),))
        try:
            yield from pool.imap_unordered(task, payloads)
            pool.close()
        except BaseException:
            pool.terminate()
            raise
        finally:
            pool.join()


def _probe(address: str, timeout_s: float = 5.0) -> None:
    """One plain TCP connect to a ``tcp://HOST:PORT`` address (raises OSError or ValueError).

    ``distributed.Client`` retries a refused connection until its timeout (30 s here), so a mistyped
    port would look like a hang; the connect tells a refusal or an unknown host in milliseconds.
    Other address schemes (``tls://``, ``inproc://``) are left to the client.
    """
    import socket
    from urllib.parse import urlsplit

    if not address.startswith("tcp://"):
        return
    where = urlsplit(address)
    if not where.hostname or where.port is None:   # .port raises ValueError when out of range
        raise ValueError("expected tcp://HOST:PORT")
    socket.create_connection((where.hostname, where.port), timeout=timeout_s).close()


class DaskExecutor:
    """The workers of a ``dask.distributed`` scheduler at ``address`` (``tcp://HOST:PORT``)."""

    def __init__(self, address: str, *, timeout_s: float = 30.0):
        try:
            from distributed import Client
        except ImportError:
            raise InputError(f"--scheduler {address}: needs dask.distributed "
                             "(pip install 'dask[distributed]')") from None
        try:
            _probe(address)
            self.client = Client(address, timeout=timeout_s, set_as_default=True)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"--scheduler {address}: cannot connect "
                             f"({type(exc).__name__}: {str(exc)[:120]})") from None

    def run(self, task: Callable, payloads: list, on_error: Callable | None = None) -> Iterator:
        """Submit every payload, yield the results as they come back; cancel the rest on exit.

        A task that the cluster could not run (a worker lost, a payload it cannot unpickle) gives
        ``on_error(payload, exc)`` in its place.
        """
        from distributed import as_completed

        futures = self.client.map(task, payloads, pure=False)
        which = {f.key: p for f, p in zip(futures, payloads, strict=True)}
        # the futures still pending, by key: a finished one is dropped at once, so that the cluster
        # forgets its result (a report's texts) instead of holding every result to the end
        pending = {f.key: f for f in futures}
        done = as_completed(futures)
        del futures
        try:
            for fut in done:
                try:
                    outcome = fut.result()
                except Exception as exc:
                    if on_error is None:
                        raise
                    outcome = on_error(which[fut.key], exc)
                which.pop(fut.key)
                pending.pop(fut.key).release()
                del fut
                yield outcome
        except Exception as exc:  # the cluster itself failed (connection lost, ...)
            if on_error is None:
                raise
            for payload in list(which.values()):
                yield on_error(payload, exc)
        finally:
            self.client.cancel(list(pending.values()))
            self.client.run(_shutdown_kernel)  # no idle report kernel left on the workers

    def close(self) -> None:
        self.client.close()


def make_executor(jobs: int, scheduler: str | None):
    """The executor for ``--jobs`` and ``--scheduler`` (the scheduler wins when given)."""
    if scheduler:
        return DaskExecutor(scheduler)
    return LocalExecutor(jobs)


def close(executor) -> None:
    """Release what an executor holds (a Dask client; nothing for local processes)."""
    if hasattr(executor, "close"):
        executor.close()


def run_all(executor, task: Callable, payloads: Iterable, on_error: Callable | None = None
            ) -> Iterator:
    """``executor.run`` over a list of payloads (closing a Dask client afterwards)."""
    try:
        yield from executor.run(task, list(payloads), on_error)
    finally:
        close(executor)
