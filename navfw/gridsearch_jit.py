"""The compiled (numba) kernel of grid A*: the same search as `gridsearch.astar_reference`.

Imported only when a grid search runs. Cells are flat indices `iy * nx + ix`. Per-cell state
lives in a reusable workspace whose entries are valid only when `mark[cell]` carries the
current query's stamp (`qid`: open, `qid + 1`: closed), so a query never clears whole-grid
arrays. The open list is an indexed binary heap keyed by (f, h, insertion counter); a cheaper
path to an open cell lowers its key in place, which orders expansions exactly as the
reference's lazy-deletion heap does.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.jit import cache_enabled, import_numba

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")

SOLVED, NO_PATH, BUDGET, PAUSED, FULL = 0, 1, 2, 3, 4
#: Heuristic codes: 0 diagonal distance with D2 = d2, 1 manhattan, 2 euclidean, 3 zero.
H_DIAGONAL, H_MANHATTAN, H_EUCLIDEAN, H_ZERO = 0, 1, 2, 3

# State slots carried between calls (the search can pause and resume).
S_QID, S_SIZE, S_COUNTER, S_EXPANDED, S_STARTED = range(5)


@numba.njit(inline="always")
def _heuristic(dx, dy, code, d2):
    if code == 0:
        return (dx + dy) + (d2 - 2.0) * min(dx, dy)
    if code == 1:
        return float(dx + dy)
    if code == 2:
        return math.sqrt(float(dx * dx + dy * dy))
    return 0.0


@numba.njit(inline="always")
def _before(heap, a, b):
    """Heap order of entries a and b: lower f, then lower h, then earlier insertion."""
    fa, fb = heap[a, 0], heap[b, 0]
    if fa != fb:
        return fa < fb
    ha, hb = heap[a, 1], heap[b, 1]
    if ha != hb:
        return ha < hb
    return heap[a, 2] < heap[b, 2]


@numba.njit(inline="always")
def _sift_up(heap, i, f, h, c, cell):
    """Place entry (f, h, c, cell) at hole `i` and move it up to its place."""
    while i > 0:
        p = (i - 1) >> 1
        pf = heap[p, 0]
        if f > pf or (f == pf and (h > heap[p, 1] or (h == heap[p, 1] and c > heap[p, 2]))):
            break
        heap[i, 0], heap[i, 1], heap[i, 2], heap[i, 3] = pf, heap[p, 1], heap[p, 2], heap[p, 3]
        i = p
    heap[i, 0], heap[i, 1], heap[i, 2], heap[i, 3] = f, h, c, cell


@numba.njit(inline="always")
def _pop(heap, size):
    """Remove the first entry of a heap of `size` > 0 entries (the hole goes down to a leaf,
    then the last entry moves up into it: fewer comparisons than a plain sift-down)."""
    size -= 1
    if size > 0:
        i = 0
        while True:
            child = 2 * i + 1
            if child >= size:
                break
            if child + 1 < size and _before(heap, child + 1, child):
                child += 1
            heap[i, 0], heap[i, 1], heap[i, 2], heap[i, 3] = \
                heap[child, 0], heap[child, 1], heap[child, 2], heap[child, 3]
            i = child
        _sift_up(heap, i, heap[size, 0], heap[size, 1], heap[size, 2], heap[size, 3])


_DX = np.array([1, 0, -1, 0, 1, -1, -1, 1], dtype=np.int64)
_DY = np.array([0, 1, 0, -1, 1, 1, -1, -1], dtype=np.int64)

_SEARCH_SIG = ("int64(boolean[::1], float64[::1], int64, int64, int64, int64, float64, int64, "
               "float64, float64, boolean, int64, int64, int32[::1], float64[::1], int32[::1], "
               "float64[:, ::1], int32[::1], int64[::1])")


@numba.njit(_SEARCH_SIG, **_JIT)
def search(blocked, cost, nx, ny, start, goal, diag, hcode, d2, weight, corner_cutting,
           max_expansions, stop_at, mark, g, parent, heap, order, st):
    """Run A* from `start` to `goal` until solved, exhausted or out of budget; or pause
    (PAUSED after `stop_at` expansions, FULL when the heap needs room): then call again with
    the same arrays (a bigger heap after FULL) to resume."""
    qid = st[S_QID]
    closed_mark = qid + 1
    size = st[S_SIZE]
    counter = st[S_COUNTER]
    expanded = st[S_EXPANDED]
    capacity = heap.shape[0]
    gx = goal % nx
    gy = goal // nx
    if st[S_STARTED] == 0:
        sx = start % nx
        sy = start // nx
        h0 = _heuristic(abs(sx - gx), abs(sy - gy), hcode, d2)
        mark[start] = qid
        g[start] = 0.0
        parent[start] = -1
        heap[0, 0], heap[0, 1], heap[0, 2], heap[0, 3] = 0.0 + weight * h0, h0, 0.0, start
        size = 1
        st[S_STARTED] = 1
    status = NO_PATH
    while size > 0:
        if expanded >= stop_at:
            status = PAUSED
            break
        if size + 8 > capacity:
            status = FULL
            break
        f_cur = heap[0, 0]
        h_cur = heap[0, 1]
        cell = np.int64(heap[0, 3])
        _pop(heap, size)
        size -= 1
        if mark[cell] == closed_mark:
            continue
        g_cur = g[cell]
        if f_cur > g_cur + weight * h_cur + 1e-12:   # stale: re-parented since (defensive)
            continue
        mark[cell] = closed_mark
        order[expanded] = cell
        expanded += 1
        if cell == goal:
            status = SOLVED
            break
        if max_expansions > 0 and expanded >= max_expansions:
            status = BUDGET
            break
        cy = cell // nx
        cx = cell - cy * nx
        for k in range(8):   # the order of gridsearch.NEIGHBOURS: E N W S, then diagonals
            x = cx + _DX[k]
            y = cy + _DY[k]
            if x < 0 or x >= nx or y < 0 or y >= ny:
                continue
            nb = y * nx + x
            if blocked[nb]:
                continue
            m = mark[nb]
            if m == closed_mark:
                continue
            if k >= 4:
                if not corner_cutting and (blocked[cy * nx + x] or blocked[y * nx + cx]):
                    continue
                step = diag
            else:
                step = 1.0
            if cost.shape[0] > 0:
                step *= cost[nb]
            g_new = g_cur + step
            if m == qid and not g_new < g[nb]:
                continue
            mark[nb] = qid
            g[nb] = g_new
            parent[nb] = cell
            h_new = _heuristic(abs(x - gx), abs(y - gy), hcode, d2)
            counter += 1
            _sift_up(heap, size, g_new + weight * h_new, h_new, float(counter), float(nb))
            size += 1
    st[S_SIZE] = size
    st[S_COUNTER] = counter
    st[S_EXPANDED] = expanded
    return status


@numba.njit("int64[:, ::1](int32[::1], int64, int64)", **_JIT)
def trace(parent, goal, nx):
    """The (ix, iy) cells from the start to `goal`, following parent links."""
    n = 0
    c = goal
    while c != -1:
        n += 1
        c = parent[c]
    out = np.empty((n, 2), dtype=np.int64)
    c = goal
    for i in range(n - 1, -1, -1):
        out[i, 0] = c % nx
        out[i, 1] = c // nx
        c = parent[c]
    return out


@numba.njit("int64[:, ::1](int32[::1], int64, int64)", **_JIT)
def cells(order, count, nx):
    """(ix, iy) of the first `count` flat cell indices of `order`."""
    out = np.empty((count, 2), dtype=np.int64)
    for i in range(count):
        c = order[i]
        out[i, 0] = c % nx
        out[i, 1] = c // nx
    return out
