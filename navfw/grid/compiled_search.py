"""Python side of every compiled grid core (astar, jps, theta-star, dstar-lite, astar-online):
loading, the per-thread workspace, and driving a resumable search to its end.

A kernel module (navfw.grid.astar_kernel, jps_kernel, theta_kernel, dstar_kernel,
online_kernel) is imported - loaded from numba's disk cache or compiled - on first use or by
`load`, which the planners' `warm_up` calls so that timing a search measures the search only.
NAVFW_GRID_CORE=python (or NAVFW_PURE_PYTHON=1, or a missing numba) selects the readable
references instead. Every core keeps its state between calls in the workspace
(navfw.grid.resumable) and pauses every few thousand expansions or when its heap is full;
`drive` resumes it, growing the heap or checking the deadline in between.

Memory per cell of a workspace: mark, parent and expansion order (int32, 12 bytes) and g
(float64, 8 bytes), 20 bytes, plus 4 for the heap positions of an indexed open list
(navfw.grid.open_list; A*), and 32 bytes per open-list entry (the heap starts at 1024 entries,
a quarter of the grid for A*, and doubles when full). Workspaces are per thread and sized for
the largest grid seen; on grids over a million cells only the pages a search writes take
memory (navfw.grid.buffers).
"""

from __future__ import annotations

import importlib
import math
import threading

import numpy as np

from navfw.grid import core_choice
from navfw.grid.buffers import grid_buffer
from navfw.compile_clock import planning_clock

_MODULES: dict[str, object] = {}
_LOCK = threading.Lock()
_LOCAL = threading.local()
CHUNK = 1 << 14           # expansions between deadline checks
NO_STOP = 1 << 62


def pure_python() -> bool:
    """Whether NAVFW_GRID_CORE=python (or NAVFW_PURE_PYTHON=1) asks for the readable references."""
    return not core_choice.compiled_allowed()


def load(name: str, cells: int | None = None):
    """The compiled kernel module navfw.grid.<name> (a dotted name: that module, e.g.
    navfw.scene.shape_kernel), imported on first use, or None when the readable reference
    should run: NAVFW_GRID_CORE=python, numba unavailable, or a grid of `cells` cells too small
    for loading numba to pay (navfw.grid.core_choice)."""
    if not core_choice.wants_compiled(cells):
        return None
    module = _MODULES.get(name)
    if module is None:
        with _LOCK:
            module = _MODULES.get(name)
            if module is None:
                try:
                    module = importlib.import_module(name if "." in name else f"navfw.grid.{name}")
                except ImportError as exc:
                    import warnings
                    warnings.warn(f"numba unavailable ({exc}); {name} runs in pure Python",
                                  RuntimeWarning, stacklevel=3)
                    module = False
                _MODULES[name] = module
    return module or None


class Workspace:
    """Per-thread arrays of one kernel family, valid where `mark` holds the query's stamp.

    The int32 per-cell arrays are views of one buffer `ibuf` (mark, parent, expansion order,
    and with `indexed` the heap positions), so a core may take them as one argument."""

    def __init__(self, n: int, indexed: bool = False) -> None:
        self.n = n
        self.indexed = indexed
        # On large grids mapped page by page as a search reaches them (navfw.grid.buffers).
        self.ibuf = grid_buffer((4 if indexed else 3) * n, np.int32, n)
        self.mark = self.ibuf[0:n]
        self.parent = self.ibuf[n:2 * n]
        self.order = self.ibuf[2 * n:3 * n]
        self.pos = self.ibuf[3 * n:4 * n] if indexed else None
        self.g = grid_buffer(n, np.float64, n)
        entries = max(64, n // 4) if indexed else 1024
        self.heap = grid_buffer(4 * entries, np.float64, n)
        self.st = np.zeros(8, dtype=np.int64)

    def grow_heap(self) -> None:
        """Double the open list's capacity, keeping its entries."""
        bigger = np.empty(2 * len(self.heap), dtype=np.float64)
        bigger[:len(self.heap)] = self.heap
        self.heap = bigger


_BOOL = np.dtype(np.bool_)


def flat_blocked(blocked: np.ndarray) -> np.ndarray:
    """`blocked` as the flat C-ordered bool array the cores take (a view of a grid's array)."""
    if blocked.dtype is _BOOL:
        return blocked.ravel()                  # a view when C-contiguous, else a copy
    return np.ascontiguousarray(blocked, dtype=np.bool_).reshape(-1)


def workspace(kind: str, n: int, indexed: bool = False) -> Workspace:
    """The calling thread's workspace for kernel family `kind`, with room for n cells (and
    heap positions when `indexed`)."""
    if n >= 2**31 - 1:
        raise ValueError(f"grid of {n} cells is too large for the compiled core")
    spaces = getattr(_LOCAL, "spaces", None)
    if spaces is None:
        spaces = _LOCAL.spaces = {}
    ws = spaces.get(kind)
    if ws is None or ws.n < n:
        ws = spaces[kind] = Workspace(n, indexed)
    return ws


def drive(kernel, call, ws: Workspace, deadline: float, chunk: int = CHUNK,
          first: int | None = None) -> int:
    """Run `call(stop_at, resume)` until the kernel finishes: grow the heap when it is FULL,
    check the deadline every `chunk` expansions when one is set. Returns the final status.
    `first`: the status of a first call(chunk or NO_STOP, False) the caller already made."""
    timed = deadline != math.inf
    stop_at = chunk if timed else NO_STOP
    status = call(stop_at, False) if first is None else first
    while status >= kernel.PAUSED:
        if status == kernel.FULL:
            ws.grow_heap()
        elif planning_clock() > deadline:
            return kernel.BUDGET
        else:
            stop_at += chunk
        status = call(stop_at, True)
    return status


def trace(parent: np.ndarray, goal: int, nx: int, stop: int = -1) -> list[tuple[int, int]]:
    """The (ix, iy) cells from the start to `goal` along `parent` links (the start's parent is
    `stop`, or the start itself when stop is -2)."""
    cells = []
    c = goal
    while True:
        cells.append((c % nx, c // nx))
        up = int(parent[c])
        if up == stop or (stop == -2 and up == c):
            break
        c = up
    cells.reverse()
    return cells
