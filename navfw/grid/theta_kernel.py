"""The compiled (numba) core of Theta*: navfw.grid.theta.theta_star_reference exactly.

Imported only when `theta-star` runs. Cells are flat indices iy * nx + ix; the workspace is
navfw.grid.compiled_search's (stamped marks, so a query never clears whole-grid arrays). The line
of sight is navfw.grid.lineofsight.rows_segment_cost's exact integer walk; the cost along
a segment is the shared exact walk navfw.grid.cellwalk_kernel.walk_integral.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.cellwalk_kernel import walk_integral
from navfw.grid.jit import cache_enabled, import_numba
from navfw.grid.open_list import before, pop, push  # noqa: F401  (before: used by push/pop)
from navfw.grid.resumable import (QID_LIMIT, S_COUNTER, S_EXPANDED, S_QID, S_SIZE,  # noqa: F401
                                  pause_query, resume_query, start_query)

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")

SOLVED, NO_PATH, BUDGET, PAUSED, FULL = 0, 1, 2, 3, 4
_EPS = 1e-12
_SQRT2 = math.sqrt(2.0)
_DX = np.array([1, 0, -1, 0, 1, -1, -1, 1], dtype=np.int64)
_DY = np.array([0, 1, 0, -1, 1, 1, -1, -1], dtype=np.int64)


@numba.njit("float64(boolean[::1], float64[::1], int64, int64, int64, int64, int64, int64, boolean)",
            **_JIT)
def segment_cost(blocked, cost, nx, ny, x, y, x1, y1, corner_cutting):
    """Cost of the segment between the centres of cells (x, y) and (x1, y1): its length, or
    the integral of `cost` along it when `cost` is not empty; inf when it crosses a blocked
    cell or leaves the grid (lineofsight.rows_segment_cost, step for step)."""
    if not (0 <= x < nx and 0 <= y < ny and 0 <= x1 < nx and 0 <= y1 < ny):
        return np.inf
    if blocked[y * nx + x] or blocked[y1 * nx + x1]:
        return np.inf
    dx = x1 - x
    dy = y1 - y
    n = abs(dx)
    m = abs(dy)
    length = math.sqrt(float(dx * dx + dy * dy))
    if n == 0 and m == 0:
        return 0.0
    has_cost = cost.shape[0] > 0
    sx = 1 if dx > 0 else -1
    sy = 1 if dy > 0 else -1
    k = 1
    j = 1
    if not has_cost:                 # sight only: the same walk without the cost fractions
        while k <= n or j <= m:
            ax = (2 * k - 1) * m
            ay = (2 * j - 1) * n
            if j > m or (k <= n and ax < ay):
                x += sx
                k += 1
            elif k > n or ay < ax:
                y += sy
                j += 1
            else:
                if not corner_cutting and (blocked[y * nx + x + sx] or blocked[(y + sy) * nx + x]):
                    return np.inf
                x += sx
                y += sy
                k += 1
                j += 1
            if blocked[y * nx + x]:
                return np.inf
        return length
    return walk_integral(x + 0.5, y + 0.5, x1 + 0.5, y1 + 0.5, length, cost, 0, nx, ny, blocked,
                         corner_cutting)


@numba.njit(inline="always")
def _h(x, y, gx, gy, euclidean):
    if euclidean:
        return math.sqrt(float((x - gx) ** 2 + (y - gy) ** 2))
    return 0.0


_SIG = ("int64(boolean[::1], float64[::1], int64, int64, int64, int64, boolean, boolean, int64, "
        "int64, boolean, int32[::1], int32[::1], float64[::1], int32[::1], float64[::1], int64[::1])")


@numba.njit(_SIG, **_JIT)
def search(blocked, cost, nx, ny, start, goal, corner_cutting, euclidean, max_expansions,
           stop_at, resume, mark, parent, g, order, heap, st):
    """Basic Theta* from `start` to `goal` (the start is its own parent); pauses like
    navfw.grid.jps_kernel.search."""
    gx = goal % nx
    gy = goal // nx
    has_cost = cost.shape[0] > 0
    if not resume:
        h0 = _h(start % nx, start // nx, gx, gy, euclidean)
        start_query(st, mark, g, parent, heap, start, start, h0, h0)
    qid, size, counter, expanded, capacity = resume_query(st, heap)
    closed = qid + 1
    status = NO_PATH
    while size > 0:
        if expanded >= stop_at or size + 9 > capacity:
            status = PAUSED if expanded >= stop_at else FULL
            break
        f = heap[0]
        hc = heap[1]
        cell = np.int64(heap[3])
        pop(heap, size)
        size -= 1
        if mark[cell] == closed:
            continue
        g_cur = g[cell]
        if f > g_cur + hc + _EPS:
            continue
        mark[cell] = closed
        order[expanded] = cell
        expanded += 1
        if cell == goal:
            status = SOLVED
            break
        if max_expansions > 0 and expanded >= max_expansions:
            status = BUDGET
            break
        cx = cell % nx
        cy = cell // nx
        up = np.int64(parent[cell])
        ux = up % nx
        uy = up // nx
        g_up = g[up]
        for k in range(8):
            dx = _DX[k]
            dy = _DY[k]
            x = cx + dx
            y = cy + dy
            if not (0 <= x < nx and 0 <= y < ny):
                continue
            nb = y * nx + x
            if blocked[nb] or mark[nb] == closed:
                continue
            diagonal = k >= 4
            if diagonal and not corner_cutting and (blocked[cy * nx + x] or blocked[y * nx + cx]):
                continue
            base = _SQRT2 if diagonal else 1.0
            if has_cost:
                best = g_cur + base * 0.5 * (cost[cell] + cost[nb])
            else:
                best = g_cur + base
            best_parent = cell
            known = g[nb] if mark[nb] == qid else np.inf
            if up != cell and g_up + math.sqrt(float((x - ux) ** 2 + (y - uy) ** 2)) \
                    < min(best, known) - _EPS:
                through = segment_cost(blocked, cost, nx, ny, ux, uy, x, y, corner_cutting)
                if g_up + through < best - _EPS:
                    best = g_up + through
                    best_parent = up
            if best < known - _EPS:
                mark[nb] = qid
                g[nb] = best
                parent[nb] = best_parent
                counter += 1
                h = _h(x, y, gx, gy, euclidean)
                push(heap, size, best + h, h, float(counter), float(nb))
                size += 1
    pause_query(st, size, counter, expanded)
    return status
