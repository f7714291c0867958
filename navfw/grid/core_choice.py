"""Which core a grid search runs in: the compiled (numba) kernels or their readable references.

Both give the same expansions, paths and costs (tests check it); only the time differs. Loading
numba and the cached kernels costs about 1 s of start-up, more than a whole search on a small
grid takes in Python (online A* on hw0: 0.3 ms), so a one-off `navfw run` on a small grid would
spend most of its wall time loading code it barely uses. The rule (NAVFW_GRID_CORE=auto, the
default): a search runs compiled when numba is already loaded in the process, when its grid has
more than SMALL_GRID_CELLS cells, or once this process has spent PYTHON_SECONDS in reference
searches (a script planning many queries then pays the load once and runs compiled from there).
NAVFW_GRID_CORE=compiled always compiles (the bench sets it: a comparison times the compiled
planners, never Python glue), =python never does (NAVFW_PURE_PYTHON=1 is the older spelling).
"""

from __future__ import annotations

import os
import sys
import time
from typing import Callable, TypeVar

#: Grids up to this many cells search in Python until numba is loaded anyway.
SMALL_GRID_CELLS = 40_000
#: Seconds of reference searches after which a process loads the compiled cores.
PYTHON_SECONDS = 0.5

MODES = ("auto", "compiled", "python")
_python_seconds = 0.0

T = TypeVar("T")


def _environment_reader() -> Callable[[], tuple]:
    """() -> the raw values of NAVFW_PURE_PYTHON and NAVFW_GRID_CORE (None when unset), read
    once per search. On POSIX it looks in the bytes dict behind os.environ (what os.environ.get
    reads, and setenv/monkeypatch write) directly: os.environ.get of a missing name raises and
    catches a KeyError inside, ~2 us of a grid plan's fixed cost for these two names."""
    data = getattr(os.environ, "_data", None)
    if os.name != "posix" or not isinstance(data, dict):
        return lambda: (os.environ.get("NAVFW_PURE_PYTHON"), os.environ.get("NAVFW_GRID_CORE"))
    pure, core = os.fsencode("NAVFW_PURE_PYTHON"), os.fsencode("NAVFW_GRID_CORE")
    return lambda: (data.get(pure), data.get(core))


_read = _environment_reader()
_last: tuple = (object(), "auto")      # (raw values, the mode they mean): the last answer


def mode() -> str:
    """The NAVFW_GRID_CORE mode in force (auto, compiled or python)."""
    global _last
    raw = _read()
    if raw == _last[0]:                 # the usual case: unchanged since the last search
        return _last[1]
    pure, value = (None if v is None else os.fsdecode(v) if isinstance(v, bytes) else v for v in raw)
    if (pure or "0") != "0":
        chosen = "python"
    elif value is None or value == "auto":
        chosen = "auto"
    else:
        chosen = value.strip().lower() or "auto"
        if chosen not in MODES:
            from navfw.errors import BadInput

            raise BadInput(f"NAVFW_GRID_CORE={chosen!r}: use auto, compiled or python")
    _last = (raw, chosen)
    return chosen


def set_mode(value: str) -> None:
    """Set NAVFW_GRID_CORE for this process and the processes it starts."""
    if value not in MODES:
        raise ValueError(f"NAVFW_GRID_CORE must be one of {', '.join(MODES)}, not {value!r}")
    os.environ["NAVFW_GRID_CORE"] = value


def compiled_allowed() -> bool:
    """Whether compiled cores may be used at all (not the python mode)."""
    return mode() != "python"


def wants_compiled(cells: int | None) -> bool:
    """Whether a search on a grid of `cells` cells (None: unknown) should run compiled now."""
    chosen = mode()
    if chosen != "auto":
        return chosen == "compiled"
    if "numba" in sys.modules or cells is None:
        return True
    return cells > SMALL_GRID_CELLS or _python_seconds >= PYTHON_SECONDS


def timed_reference(search: Callable[[], T]) -> T:
    """Run a reference search and add its time to this process's Python-search total."""
    global _python_seconds
    started = time.perf_counter()
    try:
        return search()
    finally:
        _python_seconds += time.perf_counter() - started
