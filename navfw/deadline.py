"""A wall-clock bound on one call in the main thread (SIGALRM), nested inside any bound already
armed (e.g. `navfw run --timeout`), so that a plugin which ignores its own budget is stopped.

Python code is interrupted at once; native code that never returns to Python is not (the
outer `--timeout` watchdog covers that). The interruption is a BaseException, so a plugin's
`except Exception` cannot swallow it. Time numba spends compiling kernels inside the block is
added to the bound (navfw.compile_clock): a first run on a fresh install is not stopped for it.
"""

from __future__ import annotations

import math
import signal
import threading
import time
from contextlib import contextmanager
from typing import Iterator

from navfw import compile_clock

#: Seconds between looks at a compilation in progress when the bound expires during it.
_RECHECK_S = 0.25


class DeadlinePassed(BaseException):
    """Raised inside the bounded call when its deadline passes."""


@contextmanager
def deadline(seconds: float) -> Iterator[None]:
    """Raise DeadlinePassed in the block after `seconds` (no bound off the main thread, for
    seconds <= 0 or inf, or when an outer timer fires first anyway)."""
    if (not math.isfinite(seconds) or seconds <= 0
            or threading.current_thread() is not threading.main_thread()):
        yield
        return
    outer_left, _ = signal.getitimer(signal.ITIMER_REAL)
    if outer_left and outer_left <= seconds:
        yield                           # the outer limit ends it first: leave that timer alone
        return
    armed = [True]
    granted = [compile_clock.compile_seconds()]     # compile time already added to the bound

    def expire(signum, frame):
        if not armed[0]:
            return
        if compile_clock.compiling():               # never interrupt the compiler: look again
            signal.setitimer(signal.ITIMER_REAL, _RECHECK_S)
            return
        extra = compile_clock.compile_seconds() - granted[0]
        if extra > 1e-3:                            # kernels compiled meanwhile: that much more
            granted[0] += extra
            signal.setitimer(signal.ITIMER_REAL, extra)
            return
        armed[0] = False
        raise DeadlinePassed

    started = time.monotonic()
    outer_handler = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        armed[0] = False
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, outer_handler)
        if outer_left:                  # re-arm the outer limit with what is left of it
            left = outer_left - (time.monotonic() - started)
            signal.setitimer(signal.ITIMER_REAL, max(left, 1e-3))
