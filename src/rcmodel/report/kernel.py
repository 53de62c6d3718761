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

The kernel talks over Unix sockets in a private temporary folder (ZeroMQ's ``ipc`` transport),
not TCP ports: jupyter_client picks free ports, releases them and lets the kernel bind them, so two
sweep workers starting kernels at the same moment can pick the same port and one kernel dies with
"Address already in use" (papermill#511; seen here as a failed report in ``make book``). Where
Unix sockets are not available (or the folder's path is too long for one), TCP is used.
"""

from __future__ import annotations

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
           "rcmodel.report.notebook, rcmodel.studies.athlete, rcmodel.figures.pushcycle, "
           "plotly.offline")

#: How long a report kernel may take to start and import the report's modules [s].
STARTUP_TIMEOUT_S = 120.0
#: Longest socket path of the ``ipc`` transport (sockaddr_un holds 108 bytes on Linux, 104 on
#: macOS; jupyter_client appends "-<port number>").
IPC_PATH_MAX = 90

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

        km = KernelManager(kernel_name=KERNEL_NAME, **_transport())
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
        from jupyter_client.session import Session

        own = Session(key=km.session.key, signature_scheme=km.session.signature_scheme)
        _state["kc"] = km.client(session=own)
        _state["kc"].start_channels()
    _state["kc"].execute(WARM_UP, silent=True, store_history=False)
    _state["warm"] = True


def run(nb, *, cwd: Path, timeout_s: float):
    """Execute ``nb`` in the warm kernel (:func:`warm` first if the caller did not); returns it.

    Raises nbclient's ``CellExecutionError``/``CellTimeoutError``/``DeadKernelError``; the kernel
    is shut down then.
    """
    from nbclient import NotebookClient

    if not _state.pop("warm", False) or _state.get("cwd") != Path(cwd):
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
        if client.kc is not None and not thread.is_alive():
            client.kc.stop_channels()
    return nb
