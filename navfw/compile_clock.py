"""The planning clock: wall time less the time numba spent compiling navfw's kernels.

On a fresh install (or a new numba cache) the first plan of a compiled planner compiles its
kernels, which can take 10-30 s on a slow machine. That is not planning: planners' time limits,
the runner's grace deadline and the reported planning time all count the planning clock, so a
first run is not a timeout, and the compile time is reported apart (`compile_seconds`).

navfw.grid.jit.import_numba installs the listener (numba's "numba:compile" event fires only for a
real compilation, not for a kernel loaded from the disk cache). Compiles are serialised by
numba's compiler lock; nested ones (a kernel compiling its callees) count once.
"""

from __future__ import annotations

import time
from typing import Callable

_total = 0.0          # seconds of finished outermost compilations
_depth = 0            # compilations in progress (nested ones included)
_since = 0.0          # perf_counter() when the outermost one in progress began
_on_first: Callable[[], None] | None = None    # called once, when the first compilation begins


def on_first_compile(callback: Callable[[], None] | None) -> None:
    """Call `callback` once when this process first compiles a kernel (the command line says
    that a first run compiles, so a long first plan is not mistaken for a hang)."""
    global _on_first
    _on_first = callback


def compile_started() -> None:
    """A compilation began (numba's event listener calls this)."""
    global _depth, _since, _on_first
    if _depth == 0:
        if _on_first is not None:
            callback, _on_first = _on_first, None
            callback()
        _since = time.perf_counter()
    _depth += 1


def compile_ended() -> None:
    """A compilation ended (numba's event listener calls this)."""
    global _depth, _total
    if _depth == 0:
        return
    _depth -= 1
    if _depth == 0:
        _total += time.perf_counter() - _since


def compiling() -> bool:
    """Whether a compilation is in progress now."""
    return _depth > 0


def compile_seconds() -> float:
    """Seconds this process has spent compiling kernels so far (one in progress included)."""
    if _depth:
        return _total + (time.perf_counter() - _since)
    return _total


def planning_clock() -> float:
    """time.perf_counter() less compile_seconds(): it stands still while a kernel compiles."""
    if _depth:
        return _since - _total
    return time.perf_counter() - _total


def planning_clock_ns() -> int:
    """planning_clock() in integer nanoseconds (for compiled kernels' deadlines)."""
    return int(planning_clock() * 1e9)
