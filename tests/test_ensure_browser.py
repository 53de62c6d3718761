"""``make browser`` (.ci/ensure-browser), the fresh-machine step of ``make test``, with chromium absent.

The browser is never uninstalled here: ``RCMODEL_CHROMIUM`` points at a path that does not exist,
and ``id`` and ``apt-get`` are stubs on ``PATH`` (``id -u`` answers 0 for root or 1000, the stub
``apt-get`` records its arguments and, on ``install``, puts an executable at the browser path as
the Debian package would).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / ".ci" / "ensure-browser"
BASH = shutil.which("bash")
INSTALL_LINE = "sudo apt-get install -y chromium fonts-dejavu-core"


def _stubs(tmp_path, *, uid, apt="ok"):
    """A stub folder (id, apt-get) and the environment that puts it first on PATH."""
    stubs = tmp_path / "stubs"
    stubs.mkdir()
    browser = tmp_path / "no-such" / "chromium"
    log = tmp_path / "apt.log"
    (stubs / "id").write_text(f"#!{BASH}\necho {uid}\n")
    if apt is not None:
        make = (f'mkdir -p "{browser.parent}"; printf "#!{BASH}\\necho Chromium 0.stub\\n" '
                f'> "{browser}"; chmod +x "{browser}"') if apt == "ok" else ":"
        code = 100 if apt == "fails" else 0
        (stubs / "apt-get").write_text(
            f'#!{BASH}\necho "$*" >> "{log}"\n'
            f'if [ "$1" = install ]; then {make}; exit {code}; fi\nexit 0\n')
    for stub in stubs.iterdir():
        stub.chmod(0o755)
    env = {k: v for k, v in os.environ.items() if k != "RCMODEL_CHROMIUM"}
    env["RCMODEL_CHROMIUM"] = str(browser)
    return env, stubs, browser, log


def _run(env, cmd):
    return subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=60,
                          stdin=subprocess.DEVNULL)


def test_present_browser_is_left_alone(tmp_path):
    env, stubs, browser, log = _stubs(tmp_path, uid=0)
    env["PATH"] = f"{stubs}:{os.environ['PATH']}"
    browser.parent.mkdir()
    browser.write_text(f"#!{BASH}\necho present\n")
    browser.chmod(0o755)
    r = _run(env, [BASH, str(SCRIPT)])
    assert (r.returncode, r.stdout, r.stderr) == (0, "", "")
    assert not log.exists()                  # apt-get never called


def test_root_installs_debian_chromium(tmp_path):
    env, stubs, browser, log = _stubs(tmp_path, uid=0)
    env["PATH"] = f"{stubs}:{os.environ['PATH']}"
    r = _run(env, [BASH, str(SCRIPT)])
    assert r.returncode == 0, r.stderr
    assert log.read_text().splitlines() == ["update -qq",
                                            "install -y -qq chromium fonts-dejavu-core"]
    assert browser.is_file()
    assert "installed Chromium 0.stub" in r.stderr


def test_make_test_runs_it_first(tmp_path):
    """``make browser`` is what ``make test`` runs first; non-root: one line naming the command."""
    env, stubs, browser, log = _stubs(tmp_path, uid=1000)
    env["PATH"] = f"{stubs}:{os.environ['PATH']}"
    dry = _run(env, ["make", "--no-print-directory", "-n", "test"])
    assert dry.stdout.splitlines()[0] == "bash .ci/ensure-browser"
    r = _run(env, ["make", "--no-print-directory", "browser"])
    assert r.returncode == 2
    # make's own error line ("make: ***", or "make[1]: ***" when run inside make test)
    ours = [line for line in r.stderr.splitlines() if not re.match(r"make(\[\d+\])?: ", line)]
    assert ours == [f"browser tests: {browser} not found; run: {INSTALL_LINE}"]
    assert not log.exists() and not browser.exists()


@pytest.mark.parametrize("apt, expected", [
    ("fails", "apt-get install chromium fonts-dejavu-core failed"),
    ("empty", "is still missing: set RCMODEL_CHROMIUM"),
])
def test_root_install_that_gives_no_browser_fails(tmp_path, apt, expected):
    env, stubs, browser, log = _stubs(tmp_path, uid=0, apt=apt)
    env["PATH"] = f"{stubs}:{os.environ['PATH']}"
    r = _run(env, [BASH, str(SCRIPT)])
    assert r.returncode == 2
    assert expected in r.stderr.splitlines()[-1]


def test_no_apt_get_names_the_variable(tmp_path):
    env, stubs, browser, log = _stubs(tmp_path, uid=0, apt=None)
    env["PATH"] = str(stubs)                 # no apt-get anywhere on PATH
    r = _run(env, [BASH, str(SCRIPT)])
    assert r.returncode == 2
    assert r.stderr.splitlines() == [
        f"browser tests: {browser} not found and no apt-get here: install Chromium and set "
        "RCMODEL_CHROMIUM=/path/to/chromium"]
