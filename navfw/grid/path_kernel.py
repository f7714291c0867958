"""Compiled paths of compiled searches: the cells along the parent links (`chain`) and their
world points (`centers`) (numba).

`centers` is `OccupancyGrid.centers` (xmin + (ix + 0.5) * resolution per coordinate, the same
float64 operations in the same order, so the same bits; tests check) in one call: on a plan's
short path numpy's four array operations cost ~4 us, more than many searches. `chain` is the
trace A* (astar_kernel.trace) and Theta* (theta_plan_kernel.rooted_trace) share, inlined into
each. Imported only by compiled kernels and the results of compiled cores
(navfw.grid.search.LazyClosedResult), so a run on the readable cores never loads it.
"""

from __future__ import annotations

import numpy as np

from navfw.grid.jit import cache_enabled, import_numba

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")


@numba.njit("float64[:, ::1](int64[:, ::1], float64, float64, float64)", **_JIT)
def centers(cells, xmin, ymin, resolution):
    """World coordinates of the centres of (ix, iy) cells, as OccupancyGrid.centers computes them."""
    out = np.empty((cells.shape[0], 2), dtype=np.float64)
    for i in range(cells.shape[0]):
        out[i, 0] = (cells[i, 0] + 0.5) * resolution + xmin
        out[i, 1] = (cells[i, 1] + 0.5) * resolution + ymin
    return out


@numba.njit(inline="always")
def chain(parent, goal, nx, rooted):
    """The (ix, iy) cells from the start to `goal` along `parent` links a search left in its
    workspace: the start's parent is -1, or, `rooted`, the start itself (Theta*'s)."""
    count = 1
    c = goal
    while (parent[c] != c) if rooted else (parent[c] != -1):
        count += 1
        c = parent[c]
    out = np.empty((count, 2), dtype=np.int64)
    c = goal
    for i in range(count - 1, -1, -1):
        out[i, 0] = c % nx
        out[i, 1] = c // nx
        c = parent[c]
    return out
