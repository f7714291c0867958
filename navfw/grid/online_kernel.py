"""The compiled (numba) walk of online A*: navfw.grid.search.online_step repeated to the goal.

Imported only when `astar-online` plans a whole walk. Each step closes the current cell and
moves to the free, unclosed neighbour with the lowest f = g + weight * h, then lowest h (first
in move order on ties), exactly as the reference; the walk ends at the goal, at a dead end
(STUCK) or after max_expansions steps (BUDGET).
"""

from __future__ import annotations

import numpy as np

from navfw.grid.jit import cache_enabled, import_numba
from navfw.grid.astar_kernel import heuristic

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")

SOLVED, STUCK, BUDGET = 0, 1, 2
_DX = np.array([1, 0, -1, 0, 1, -1, -1, 1], dtype=np.int64)
_DY = np.array([0, 1, 0, -1, 1, 1, -1, -1], dtype=np.int64)

_SIG = ("int64(boolean[::1], float64[::1], int64, int64, int64, int64, float64, int64, float64, "
        "float64, boolean, int64, uint8[::1], int64[::1], float64[::1])")


@numba.njit(_SIG, **_JIT)
def walk(blocked, cost, nx, ny, start, goal, diag, hcode, d2, weight, corner_cutting,
         max_expansions, closed, path, out):
    """Walk from `start`; path[0:n] receives the visited cells (n = out[1] on return), out[0]
    the walked cost g and out[2] the steps taken (expansions). Returns SOLVED/STUCK/BUDGET."""
    gx = goal % nx
    gy = goal // nx
    has_cost = cost.shape[0] > 0
    cell = start
    g = 0.0
    n = 1
    path[0] = start
    expanded = 0
    status = SOLVED
    while cell != goal:
        if max_expansions > 0 and expanded >= max_expansions:
            status = BUDGET
            break
        expanded += 1
        closed[cell] = 1
        cx = cell % nx
        cy = cell // nx
        best = -1
        bf = bh = bg = 0.0
        for k in range(8):
            x = cx + _DX[k]
            y = cy + _DY[k]
            if not (0 <= x < nx and 0 <= y < ny):
                continue
            nb = y * nx + x
            if blocked[nb] or closed[nb]:
                continue
            if k >= 4 and not corner_cutting and (blocked[cy * nx + x] or blocked[y * nx + cx]):
                continue
            step = diag if k >= 4 else 1.0
            if has_cost:
                step *= cost[nb]
            g_new = g + step
            h = heuristic(abs(x - gx), abs(y - gy), hcode, d2)
            f = g_new + weight * h
            if best < 0 or f < bf or (f == bf and h < bh):
                best, bf, bh, bg = nb, f, h, g_new
        if best < 0:
            status = STUCK
            break
        cell = best
        g = bg
        path[n] = cell
        n += 1
    out[0] = g
    out[1] = n
    out[2] = expanded
    return status
