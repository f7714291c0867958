"""Benchmark progress: a live bar with rate and ETA on a terminal, one plain line per run otherwise."""

from __future__ import annotations

import shutil
import sys
import time
from typing import Any, TextIO


def _clock(seconds: float) -> str:
    seconds = max(0, int(round(seconds)))
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"


class Progress:
    """Reports each finished run against the total (runs already done on resume included)."""

    def __init__(self, total: int, done: int = 0, stream: TextIO | None = None,
                 live: bool | None = None) -> None:
        self.stream = stream or sys.stderr
        self.live = self.stream.isatty() if live is None else live
        self.total, self.done, self.resumed = total, done, done
        self.failed = 0
        self.started = time.monotonic()
        self._last_draw = 0.0

    def eta(self) -> float | None:
        """Seconds left at the rate of this session's runs, or None before the first run."""
        new = self.done - self.resumed
        if new <= 0:
            return None
        elapsed = time.monotonic() - self.started
        return elapsed / new * (self.total - self.done)

    def update(self, record: dict[str, Any]) -> None:
        """Count one finished run and show it."""
        self.done += 1
        if not record.get("solved"):
            self.failed += 1
        if self.live:
            now = time.monotonic()
            if now - self._last_draw > 0.1 or self.done == self.total:
                self._draw()
                self._last_draw = now
        else:
            t = record.get("time_s") or 0.0
            self.stream.write(f"[{self.done}/{self.total}] {record['world']} {record['query']} "
                              f"{record['planner']} seed {record['seed']}: {record['status']} "
                              f"({t * 1000:.1f} ms)\n")
            self.stream.flush()

    def _draw(self) -> None:
        width = shutil.get_terminal_size((80, 20)).columns
        eta = self.eta()
        tail = (f" {self.done}/{self.total}  {self.failed} unsolved  "
                f"elapsed {_clock(time.monotonic() - self.started)}  "
                f"ETA {_clock(eta) if eta is not None else '--:--'}")
        bar_width = max(10, width - len(tail) - 3)
        filled = int(bar_width * self.done / max(1, self.total))
        self.stream.write("\r[" + "#" * filled + "." * (bar_width - filled) + "]" + tail)
        self.stream.flush()

    def close(self) -> None:
        """End the live bar with a newline."""
        if self.live:
            self._draw()
            self.stream.write("\n")
            self.stream.flush()
