"""Debouncing of widget callbacks: one run after a burst of changes (the live app's sliders)."""

from __future__ import annotations

import threading


class Debouncer:
    """Call ``fn`` once, ``delay_s`` after the last of a burst of calls (``delay_s <= 0``: at once).

    Inside a kernel the timer is the kernel's own asyncio loop (``loop.call_later``, the recipe of
    the ipywidgets documentation, "Debouncing"): ``fn`` then runs in the thread that handles the
    widget messages, never concurrently with them. Without a running loop (plain Python) a
    ``threading.Timer`` is used instead; a lock keeps two runs from overlapping either way.
    """

    def __init__(self, fn, delay_s: float = 0.15):
        self.fn = fn
        self.delay_s = float(delay_s)
        self._handle = None          # asyncio.TimerHandle or threading.Timer
        self._lock = threading.Lock()
        self._run_lock = threading.Lock()
        self.calls = 0        # requests received
        self.runs = 0         # times fn actually ran

    def __call__(self, *_ignored) -> None:
        import asyncio

        self.calls += 1
        if self.delay_s <= 0:
            self._run()
            return
        with self._lock:
            self._cancel()
            try:
                loop = asyncio.get_running_loop()
            except RuntimeError:
                loop = None
            if loop is not None:
                self._handle = loop.call_later(self.delay_s, self._fire)
            else:
                timer = threading.Timer(self.delay_s, self._fire)
                timer.daemon = True
                self._handle = timer
                timer.start()

    def _cancel(self) -> None:
        if self._handle is not None:
            self._handle.cancel()
            self._handle = None

    @property
    def pending(self) -> bool:
        return self._handle is not None

    def flush(self) -> None:
        """Run a pending call now (and cancel its timer)."""
        with self._lock:
            was_pending = self._handle is not None
            self._cancel()
        if was_pending:
            self._run()

    def _fire(self) -> None:
        with self._lock:
            if self._handle is None:          # cancelled or flushed meanwhile
                return
            self._handle = None
        self._run()

    def _run(self) -> None:
        with self._run_lock:
            self.runs += 1
            self.fn()


__all__ = ["Debouncer"]
