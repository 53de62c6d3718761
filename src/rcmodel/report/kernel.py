"""One warm kernel per process for consecutive athlete reports (``rcmodel sweep``).

Starting a kernel and importing the package, NumPy, SciPy, pandas and Plotly into it takes a few
seconds per report. A sweep process therefore keeps one kernel (:func:`warm`): before each report
it clears the kernel's namespace (``%reset -f``; imported modules stay loaded) and sends it the
report's imports *without waiting*, so that the kernel gets ready while the caller computes the
model; :func:`run` then executes the notebook in it with nbclient. A failed or timed-out report
shuts the kernel down (the next report starts a fresh one), so that no broken state is reused.
Execution counts are the notebook's own (nbclient counts per notebook), so a reused kernel gives
the same bytes as a fresh one.

The kernel dies with its process: jupyter_client gives it the parent's pid and ipykernel exits
when that process is gone; :func:`shutdown` stops it at the end of a sweep.

A kernel that dies (killed, out of memory) or hangs (a cell gives no reply within the timeout)
during a report is usually a passing fault: :func:`run` retries the report once in a fresh
kernel, then raises :class:`KernelFault` with one line naming the cause. nbclient is handed an
asynchronous client (:data:`NBCLIENT_CLIENT`): with the manager's blocking one, nbclient's wait
for the cell's outputs blocks its event loop, so neither its liveness poll nor its timeout ever
runs and a kernel killed mid-cell hangs the report for ever. nbclient also registers an ``atexit``
clean-up for each run that, after a kernel died at start-up, fails at interpreter exit with an
``AssertionError`` traceback on stderr; :func:`run` unregisters it (the kernel is cleaned up here).
After a cell timeout nbclient leaves its output-polling task pending, and asyncio logs "Task was
destroyed but it is pending!" when it is collected: :class:`_QuietPendingPoll` drops that record.

The kernel talks over Unix sockets in a private temporary folder (ZeroMQ's ``ipc`` transport),
not TCP ports: jupyter_client picks free ports, releases them and lets the kernel bind them, so two
sweep workers starting kernels at the same moment can pick the same port and one kernel dies with
"Address already in use" (papermill#511; seen here as a failed report in ``make book``). Where
Unix sockets are not available (or the folder's path is too long for one), TCP is used.
"""

from __future__ import annotations

import atexit
import copy
import logging
import os
import shutil
import tempfile
import threading
from pathlib import Path

#: Kernel used for every report (the template's kernelspec is ignored: papermill #638).
KERNEL_NAME = "python3"
#: ipykernel 7 logs a warning about unencrypted local TCP at every start, and "KeyboardInterrupt
#: caught in kernel" when it is interrupted before shutdown: stray stderr lines. Cell errors still
#: reach the caller through the notebook.
KERNEL_ARGUMENTS = ["--IPKernelApp.log_level=CRITICAL"]
#: What the kernel runs before each report: a clean namespace, then the report's imports.
WARM_UP = ("get_ipython().run_line_magic('reset', '-f')\n"
           "import rcmodel.figures, rcmodel.figures.sprint, rcmodel.inputs.reference, "
           "rcmodel.report.notebook, rcmodel.studies.athlete, rcmodel.figures.push, "
           "plotly.offline")

#: How long a report kernel may take to start and import the report's modules [s].
STARTUP_TIMEOUT_S = 120.0
#: Kernel client class nbclient gets (its waits must not block its event loop, see above).
NBCLIENT_CLIENT = "jupyter_client.asynchronous.AsyncKernelClient"
#: Runs of a report after the first when its kernel dies or hangs (each in a fresh kernel).
RETRIES = 1
#: Longest socket path of the ``ipc`` transport (sockaddr_un holds 108 bytes on Linux, 104 on
#: macOS; jupyter_client appends "-<port number>").
IPC_PATH_MAX = 90



class KernelFault(RuntimeError):
    """The report kernel died or hung in every try (:data:`RETRIES` + 1, the later ones fresh)."""


class _QuietPendingPoll(logging.Filter):
    """Drops asyncio's "Task was destroyed but it is pending!" about nbclient's output poll."""

    def filter(self, record: logging.LogRecord) -> bool:
        text = record.getMessage()
        return not ("Task was destroyed but it is pending" in text
                    and "NotebookClient._async_poll_output_msg" in text)


_QUIET = _QuietPendingPoll()
_state: dict = {}  # "km": the kernel manager, "cwd": its folder, "kc": the warm-up client,
#                    "sockets": the private folder of its ipc sockets


def shutdown() -> None:
    """Stop this process's report kernel, if any."""
    kc, km = _state.pop("kc", None), _state.pop("km", None)
    _state.pop("cwd", None)
    _state.pop("warm", None)
    if kc is not None:
        kc.stop_channels()
    if km is not None and km.has_kernel:
        km.shutdown_kernel(now=True)
    sockets = _state.pop("sockets", None)
    if sockets is not None:
        shutil.rmtree(sockets, ignore_errors=True)


def _transport() -> dict:
    """KernelManager arguments: ipc sockets in a new private folder where possible, else TCP."""
    if os.name != "posix":
        return {}
    folder = tempfile.mkdtemp(prefix="rcmodel-kernel-")
    ip = os.path.join(folder, "k")
    if len(ip) + 6 > IPC_PATH_MAX:
        os.rmdir(folder)
        return {}
    _state["sockets"] = folder
    return {"transport": "ipc", "ip": ip}


def _manager(cwd: Path):
    km = _state.get("km")
    if km is not None and (_state.get("cwd") != cwd or not km.is_alive()):
        shutdown()
        km = None
    if km is None:
        from jupyter_client.manager import KernelManager

        km = KernelManager(kernel_name=KERNEL_NAME, client_class=NBCLIENT_CLIENT, **_transport())
        km.start_kernel(cwd=str(cwd), extra_arguments=KERNEL_ARGUMENTS)
        _state.update(km=km, cwd=cwd)
    return km


def warm(cwd: Path) -> None:
    """Start (or reuse) the kernel in ``cwd``, clear it and send it the imports; do not wait."""
    km = _manager(Path(cwd))
    if _state.get("kc") is None:
        # its own session: km.client() would share the manager's, whose id is also the shell
        # socket's ZeroMQ identity, so nbclient's client (which has it too) and this one would
        # be one peer to the kernel, and the kernel's replies to either could reach the other
        # (a report right after its warm-up: "Kernel didn't respond in 120 seconds", one time in
        # three; a reused kernel: the warm-up's replies lost)
        # (a blocking client: the manager's own client class is nbclient's asynchronous one)
        from jupyter_client.blocking import BlockingKernelClient
        from jupyter_client.session import Session

        own = Session(key=km.session.key, signature_scheme=km.session.signature_scheme)
        _state["kc"] = BlockingKernelClient(**{**km.get_connection_info(session=True),
                                               "connection_file": km.connection_file,
                                               "parent": km, "session": own})
        _state["kc"].start_channels()
    _state["kc"].execute(WARM_UP, silent=True, store_history=False)
    _state["warm"] = True


def _fault(exc: BaseException, timeout_s: float) -> str | None:
    """What went wrong with the kernel, when ``exc`` says it died or hung; ``None`` otherwise."""
    from nbclient.exceptions import CellTimeoutError, DeadKernelError

    text = str(exc)
    if isinstance(exc, DeadKernelError) or (isinstance(exc, RuntimeError)
                                            and text.startswith("Kernel died")):
        return "the report kernel died"
    if isinstance(exc, CellTimeoutError):
        return f"the report kernel gave no reply within {timeout_s:g} s (a cell hung)"
    if isinstance(exc, RuntimeError) and text.startswith("Kernel didn't respond"):
        return f"the report kernel did not start within {STARTUP_TIMEOUT_S:g} s"
    return None


def run(nb, *, cwd: Path, timeout_s: float, retries: int = RETRIES):
    """Execute ``nb`` in the warm kernel (:func:`warm` first if the caller did not); returns it.

    A kernel that dies or hangs is shut down and the notebook run again from its unexecuted copy
    in a fresh kernel, ``retries`` times; then :class:`KernelFault` (one line: the cause, the
    tries). A notebook's own error (nbclient's ``CellExecutionError``) is raised at once. The
    kernel is shut down after any failure.
    """
    pristine = copy.deepcopy(nb)
    for attempt in range(retries + 1):
        try:
            return _run_once(nb if attempt == 0 else copy.deepcopy(pristine), cwd=Path(cwd),
                             timeout_s=timeout_s)
        except Exception as exc:
            cause = _fault(exc, timeout_s)
            if cause is None:
                raise
            if attempt == retries:
                tries = "once" if retries == 0 else f"in {retries + 1} tries, the later in a fresh kernel"
                raise KernelFault(f"{cause} ({tries})") from exc
    raise AssertionError("unreachable")


def _run_once(nb, *, cwd: Path, timeout_s: float):
    """One execution of ``nb`` (the kernel shut down if it fails)."""
    from nbclient import NotebookClient

    logging.getLogger("asyncio").addFilter(_QUIET)   # once: a filter is added only once
    km = _state.get("km")
    if km is not None and not km.is_alive():   # died since its warm-up (while the model ran)
        shutdown()
    if not _state.pop("warm", False) or _state.get("cwd") != cwd:
        warm(cwd)
    client = NotebookClient(nb, km=_state["km"], timeout=timeout_s, kernel_name=KERNEL_NAME,
                            allow_errors=False, record_timing=False,
                            startup_timeout=STARTUP_TIMEOUT_S)
    failure: list[BaseException] = []

    def work():
        try:
            client.execute()
        except BaseException as exc:
            failure.append(exc)

    # nbclient replaces SIGINT/SIGTERM handlers with its own while it runs, but only on the main
    # thread: in a helper thread it leaves them to the caller (a sweep: interrupt; its worker: exit).
    thread = threading.Thread(target=work, name="report-notebook", daemon=True)
    try:
        thread.start()
        thread.join()
        if failure:
            raise failure[0]
    except BaseException:
        shutdown()
        raise
    finally:
        atexit.unregister(client._cleanup_kernel)   # nbclient's, left behind by a failed start
        if client.kc is not None and not thread.is_alive():
            client.kc.stop_channels()
    return nb
