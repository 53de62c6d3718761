"""Run a vectorised block function over chunks of positions, on every core (threads).

NumPy releases the GIL inside its loops, so threads share the work of the big maps without
copying the inputs; chunks keep the temporaries small enough to stay in cache.

Each block allocates and frees tens of MB of temporaries. glibc's default allocator hands freed
memory back to the kernel as soon as the free top of a heap exceeds twice its (adaptive) mmap
threshold, so the next block takes every page again as a fresh, zeroed page fault (61,000 for
the 2 mm map; the solver's terms of one block took about twice as long with them as without, timed
alone). :func:`keep_freed_memory` (called by :func:`map_chunks`, once per process) keeps up to
256 MiB of freed memory for reuse instead: 23,000 faults for the map (benchmarks/bench_longdist.py).
"""

from __future__ import annotations

import ctypes
import os
import sys
from concurrent.futures import ThreadPoolExecutor

#: glibc ``mallopt`` parameters (malloc.h) and the values :func:`keep_freed_memory` sets: blocks
#: up to 32 MiB (glibc's largest mmap threshold on 64-bit) come from the heap, and a heap keeps
#: up to 256 MiB of freed memory at its top.
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
MMAP_THRESHOLD_BYTES, TRIM_THRESHOLD_BYTES = 32 * 2**20, 256 * 2**20
_kept = False


def keep_freed_memory() -> bool:
    """Ask glibc's malloc to keep freed memory for reuse (once per process; True if it did).

    A no-op off Linux or without glibc's ``mallopt`` (musl's ignores it); the resident memory
    then stays near its peak until the process ends, at most 256 MiB above what it uses.
    """
    global _kept
    if _kept:
        return True
    if not sys.platform.startswith("linux"):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    _kept = bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)) and bool(
        mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES))
    return _kept


def map_chunks(block, n: int, chunk: int, workers: int | None = None) -> list:
    """``[block(slice(i, i + chunk)) for i in range(0, n, chunk)]``, in order, on threads.

    ``workers`` defaults to the number of cores (at most the number of chunks); 1 runs serially.
    An empty input still calls ``block`` once, with an empty slice.
    """
    slices = [slice(i, i + chunk) for i in range(0, n, chunk)] or [slice(0, 0)]
    keep_freed_memory()
    workers = workers or min(os.cpu_count() or 1, len(slices))
    if workers > 1:
        with ThreadPoolExecutor(workers) as pool:
            return list(pool.map(block, slices))
    return [block(s) for s in slices]
