"""rcmodel.chunks: blocks on threads, in order; the allocator keeps freed memory (glibc)."""

import ctypes
import subprocess
import sys

import pytest

from rcmodel import chunks


def test_map_chunks_returns_the_blocks_in_order_on_threads():
    got = chunks.map_chunks(lambda s: (s.start, s.stop), 10, 3, workers=2)
    assert got == [(0, 3), (3, 6), (6, 9), (9, 12)]
    assert chunks.map_chunks(lambda s: (s.start, s.stop), 0, 3) == [(0, 0)]


_PROBE = """
import resource, sys
import numpy as np
from rcmodel import chunks

kept = chunks.keep_freed_memory() if sys.argv[1] == "keep" else None
assert kept is None or chunks.keep_freed_memory() is kept   # once per process


def blocks():   # what a map's block does: allocate, fill and free tens of MB of temporaries
    for _ in range(10):
        arrays = [np.ones(2**20, np.float32) for _ in range(8)]   # 8 x 4 MiB
        del arrays


blocks()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
blocks()
print(kept, resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc mallopt")
def test_keep_freed_memory_stops_the_page_faults_of_repeated_blocks():
    """glibc's default hands the freed blocks back to the kernel, so each repeat takes all its
    pages again as page faults (320 MiB: ~80,000); after keep_freed_memory it reuses them."""
    try:
        ctypes.CDLL(None).mallopt  # noqa: B018
    except AttributeError:
        pytest.skip("no mallopt in this libc")

    def probe(mode):
        return subprocess.run([sys.executable, "-c", _PROBE, mode], capture_output=True,
                              text=True, check=True).stdout.split()

    kept, faults = probe("default")
    assert kept == "None" and int(faults) > 20_000
    kept, faults = probe("keep")
    assert kept == "True" and int(faults) < 1_000
