"""The sweep's report kernel: private Unix sockets, not TCP ports (papermill#511); the warm-up
client and nbclient's are two peers to it (own sessions), so reports run right after their
warm-up and in a reused kernel."""

import os
from pathlib import Path

import nbformat
import pytest

from rcmodel.report import kernel


@pytest.mark.slow
@pytest.mark.skipif(os.name != "posix", reason="Unix sockets")
def test_report_kernel_uses_ipc_sockets_in_a_private_folder_removed_at_shutdown(tmp_path):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("print(6 * 7)")])
    try:
        kernel.warm(tmp_path)
        km = kernel._state["km"]
        folder = Path(kernel._state["sockets"])
        assert km.transport == "ipc" and km.ip == str(folder / "k")
        assert folder.is_dir() and folder != tmp_path and (os.stat(folder).st_mode & 0o077) == 0
        out = kernel.run(nb, cwd=tmp_path, timeout_s=120)   # at once after the warm-up
        assert out.cells[0].outputs[0]["text"] == "42\n"
        assert kernel._state["kc"].session.session != km.session.session
        for _ in range(2):   # the same kernel again, as a sweep's next report
            kernel.warm(tmp_path)
            assert kernel._state["km"] is km
            again = kernel.run(nbformat.from_dict(nb), cwd=tmp_path, timeout_s=120)
            assert again.cells[0].outputs[0]["text"] == "42\n"
        assert any(p.is_socket() for p in folder.iterdir())   # the kernel's sockets live there
        assert not list(tmp_path.iterdir())                    # nothing in the report's folder
    finally:
        kernel.shutdown()
    assert not folder.exists() and "sockets" not in kernel._state


def test_a_socket_path_too_long_falls_back_to_tcp(tmp_path, monkeypatch):
    monkeypatch.setattr(kernel.tempfile, "tempdir", str(tmp_path / ("x" * 100)))
    (tmp_path / ("x" * 100)).mkdir()
    assert kernel._transport() == {}
    assert not list((tmp_path / ("x" * 100)).iterdir())   # its folder is not left behind
