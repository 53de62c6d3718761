"""The sweep's progress line on stderr: done of total, failures so far, reused reports, an ETA.

On a terminal the line is rewritten in place after every finished run (``\\r``, then erase to the
end of the line); an error line is printed above it and the line drawn again. Anywhere else (a
log file, a CI job) a plain line is printed at most once every :data:`LOG_INTERVAL_S` seconds,
and only when a run has finished since: never one line per report, and none at all for a sweep
shorter than that.

The ETA is the time left at the pace of the runs computed so far (wall time since the start per
computed run; reused reports and files refused before running take no time and are not counted).
"""

from __future__ import annotations

import sys
import time

#: Seconds between two progress lines when stderr is not a terminal.
LOG_INTERVAL_S = 30.0


def clock_text(seconds: float) -> str:
    """``seconds`` as ``H:MM:SS`` (``M:SS`` under an hour)."""
    s = max(0, int(round(seconds)))
    h, rest = divmod(s, 3600)
    m, sec = divmod(rest, 60)
    return f"{h}:{m:02d}:{sec:02d}" if h else f"{m}:{sec:02d}"


class Progress:
    """Progress of ``total`` runs on ``stream`` (stderr); silent when ``enabled`` is false."""

    def __init__(self, total: int, *, enabled: bool = True, what: str = "runs", stream=None,
                 clock=time.monotonic, prog: str = "rcmodel sweep"):
        self.total, self.what, self.prog = total, what, prog
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.clock = clock
        self.start = clock()
        self.last_line = self.start
        self.done = self.failed = self.reused = self.computed = 0
        self.shown = False   # a line is on the terminal, to be erased before other text

    def line(self) -> str:
        """The progress line (no line break)."""
        parts = [f"{self.prog}: {self.done}/{self.total} {self.what} done",
                 f"{self.failed} failed"]
        if self.reused:
            parts.append(f"{self.reused} reused")
        left = self.total - self.done
        if left == 0:
            parts.append(f"took {clock_text(self.clock() - self.start)}")
        elif self.computed:
            pace = (self.clock() - self.start) / self.computed
            parts.append(f"ETA {clock_text(pace * left)}")
        else:
            parts.append("ETA –")
        return ", ".join(parts)

    def update(self, *, ok: bool = True, reused: bool = False, computed: bool = True) -> None:
        """One run finished (``reused``: its report kept; ``computed``: it took running time)."""
        self.done += 1
        self.failed += not ok
        self.reused += reused
        self.computed += computed and not reused
        if not self.enabled:
            return
        if self.tty:
            self._draw()
        elif self.clock() - self.last_line >= LOG_INTERVAL_S and self.done < self.total:
            self.stream.write(self.line() + "\n")
            self.stream.flush()
            self.last_line = self.clock()

    def say(self, text: str) -> None:
        """Print one line (an error) on the stream, above the progress line."""
        self._erase()
        self.stream.write(text + "\n")
        if self.enabled and self.tty and self.done:
            self._draw()
        else:
            self.stream.flush()

    def close(self) -> None:
        """Erase the line (the sweep's last line on stdout says what it did)."""
        self._erase()
        self.stream.flush()

    def _draw(self) -> None:
        self.stream.write("\r\x1b[K" + self.line())
        self.stream.flush()
        self.shown = True

    def _erase(self) -> None:
        if self.shown:
            self.stream.write("\r\x1b[K")
            self.shown = False
