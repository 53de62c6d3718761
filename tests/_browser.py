"""Shared pieces of the browser tests: Debian's chromium and a local static file server."""

from __future__ import annotations

import contextlib
import functools
import http.server
import os
import threading

#: Debian's chromium (never a downloaded browser); RCMODEL_CHROMIUM overrides it.
CHROMIUM = os.environ.get("RCMODEL_CHROMIUM", "/usr/bin/chromium")
#: Flags for a headless root run with a closed network (see the environment notes).
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-quic", "--no-first-run", "--disable-component-update", "--disable-sync"]


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002 - signature of the base class
        pass


@contextlib.contextmanager
def serve_directory(directory):
    """Serve ``directory`` on 127.0.0.1 at a free port; yields the base URL (with a final /)."""
    handler = functools.partial(QuietHandler, directory=str(directory))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=5)


def free_port() -> int:
    """A free TCP port on 127.0.0.1."""
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def server(cmd, *, name, url, probe, log, cwd, env=None, timeout_s=90):
    """Run ``cmd`` (a Jupyter server) until ``url + probe`` answers; always terminated after.

    Fails the test with one line (and the log file's name) if the process exits or does not
    answer within ``timeout_s``. Any HTTP answer counts (a GET of the app page would start a
    kernel, hence a static ``probe`` path).
    """
    import subprocess
    import time
    import urllib.error
    import urllib.request

    import pytest

    log.parent.mkdir(parents=True, exist_ok=True)
    with open(log, "w", encoding="utf-8") as logfile:
        proc = subprocess.Popen([str(c) for c in cmd], cwd=cwd, env=env, stdout=logfile,
                                stderr=subprocess.STDOUT)
        try:
            deadline = time.monotonic() + timeout_s
            while True:
                if proc.poll() is not None:
                    pytest.fail(f"{name} exited with {proc.returncode}; see {log}", pytrace=False)
                try:
                    with urllib.request.urlopen(url + probe, timeout=2):
                        break
                except urllib.error.HTTPError:
                    break
                except (urllib.error.URLError, OSError):
                    pass
                if time.monotonic() > deadline:
                    pytest.fail(f"{name} did not answer on {url} within {timeout_s} s",
                                pytrace=False)
                time.sleep(0.5)
            yield url
        finally:
            proc.terminate()
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout=15)


@contextlib.contextmanager
def chromium():
    """Debian's chromium through Playwright (skips without Playwright, fails without chromium)."""
    import pytest

    sync_api = pytest.importorskip("playwright.sync_api")
    if not os.path.isfile(CHROMIUM):
        pytest.fail(f"{CHROMIUM} not found (Debian package chromium)", pytrace=False)
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            yield b
        finally:
            b.close()


def expected_readout(arm_length_mm: float) -> str:
    """The live app's readout text for the paper's athlete with another arm length (the model)."""
    from rcmodel.inputs import config
    from rcmodel.model.paper import longdist

    setup, params = config.load()
    s = setup.replace(**{"athlete.arm_length_mm": arm_length_mm})
    x, y = (c / 1000 for c in s.seat.shoulder_mm)
    v = float(longdist.max_speed(s, params, x, y).v_max_m_s)
    return f"v_max = {v:.3f} m/s"
