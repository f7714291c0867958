"""The compiled (numba) kernel of grid A*: the same search as `gridsearch.astar_reference`.

Imported only when a grid search runs. Cells are flat indices `iy * nx + ix`. Per-cell state
lives in a reusable workspace whose entries are valid only when `mark[cell]` carries the
current query's stamp (`qid`: open, `qid + 1`: closed), so a query never clears whole-grid
arrays. The open list is an indexed binary heap of (f, h, insertion counter, cell) entries,
four float64 each (exact for counters and cells below 2**53), ordered by f, then h, then
counter. A cheaper path to an open cell lowers its key in place (an equal f keeps the old
place), which orders expansions exactly as the reference's lazy-deletion heap does.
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
def _before(fa, ha, ca, fb, hb, cb):
    """Open-list order: lower f, then lower h, then earlier insertion (counter)."""
    return fa < fb or (fa == fb and (ha < hb or (ha == hb and ca < cb)))


@numba.njit(inline="always")
def _push(heap, pos, i, f, h, c, cell):
    """Put entry (f, h, c, cell) in the hole at `i` and move it up to its place
    (entry i is heap[4i:4i+4]; pos[cell] tracks where each cell's entry is)."""
    while i > 0:
        p = (i - 1) >> 1
        if not _before(f, h, c, heap[4 * p], heap[4 * p + 1], heap[4 * p + 2]):
            break
        heap[4 * i], heap[4 * i + 1], heap[4 * i + 2], heap[4 * i + 3] = \
            heap[4 * p], heap[4 * p + 1], heap[4 * p + 2], heap[4 * p + 3]
        pos[np.int64(heap[4 * i + 3])] = i
        i = p
    heap[4 * i], heap[4 * i + 1], heap[4 * i + 2], heap[4 * i + 3] = f, h, c, cell
    pos[np.int64(cell)] = i


@numba.njit(inline="always")
def _pop(heap, pos, size):
    """Remove the first of `size` > 0 entries: the hole sinks to a leaf along the smaller
    children (chosen without branches), then the last entry rises into it."""
    size -= 1
    if size > 0:
        i = 0
        while True:
            child = 2 * i + 1
            if child >= size:
                break
            right = child + 1
            fr, fc = heap[4 * right], heap[4 * child]
            hr, hc = heap[4 * right + 1], heap[4 * child + 1]
            take = (right < size) & ((fr < fc) | ((fr == fc) & (
                (hr < hc) | ((hr == hc) & (heap[4 * right + 2] < heap[4 * child + 2])))))
            child += np.int64(take)
            heap[4 * i], heap[4 * i + 1], heap[4 * i + 2], heap[4 * i + 3] = \
                heap[4 * child], heap[4 * child + 1], heap[4 * child + 2], heap[4 * child + 3]
            pos[np.int64(heap[4 * i + 3])] = i
            i = child
        last = 4 * size
        _push(heap, pos, i, heap[last], heap[last + 1], heap[last + 2], heap[last + 3])


_DX = np.array([1, 0, -1, 0, 1, -1, -1, 1], dtype=np.int64)
_DY = np.array([0, 1, 0, -1, 1, 1, -1, -1], dtype=np.int64)

_SEARCH_SIG = ("int64(boolean[::1], float64[::1], int64, int64, int64, int64, float64, int64, "
               "float64, float64, boolean, int64, int64, int32[::1], float64[::1], int32[::1], "
               "int32[::1], float64[::1], int32[::1], int64[::1])")


@numba.njit(_SEARCH_SIG, **_JIT)
def search(blocked, cost, nx, ny, start, goal, diag, hcode, d2, weight, corner_cutting,
           max_expansions, stop_at, mark, g, parent, pos, heap, order, st):
    """Run A* from `start` to `goal` until solved, exhausted or out of budget; or pause
    (PAUSED after `stop_at` expansions, FULL when the heap needs room): then call again with
    the same arrays (a bigger heap after FULL) to resume.

    The open list is `heap` plus at most one entry held out of it: after an expansion, its
    best new entry, when it precedes everything in the heap, is the very next one the
    reference would pop, so it is expanded without a heap push and pop.
    """
    qid = st[S_QID]
    closed_mark = qid + 1
    size = st[S_SIZE]
    counter = st[S_COUNTER]
    expanded = st[S_EXPANDED]
    capacity = heap.shape[0] // 4
    gx = goal % nx
    gy = goal // nx
    if st[S_STARTED] == 0:
        sx = start % nx
        sy = start // nx
        h0 = _heuristic(abs(sx - gx), abs(sy - gy), hcode, d2)
        mark[start] = qid
        g[start] = 0.0
        parent[start] = -1
        heap[0], heap[1], heap[2], heap[3] = 0.0 + weight * h0, h0, 0.0, start
        pos[start] = 0
        size = 1
        st[S_STARTED] = 1
    status = NO_PATH
    held = False                                  # an entry held out of the heap
    hf = hh = hcount = 0.0
    hcell = 0
    while held or size > 0:
        if expanded >= stop_at or size + 9 > capacity:
            if held:                              # pause with the whole open list in the heap
                _push(heap, pos, size, hf, hh, hcount, float(hcell))
                size += 1
            status = PAUSED if expanded >= stop_at else FULL
            break
        if held:
            f_cur, h_cur, cell = hf, hh, hcell
            held = False
        else:
            f_cur, h_cur, cell = heap[0], heap[1], np.int64(heap[3])
            _pop(heap, pos, size)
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
        best = False                              # best new entry of this expansion so far
        bf = bh = bc = 0.0
        bcell = 0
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
            if m == qid:                          # open: re-parent on a strictly cheaper path
                if not g_new < g[nb]:
                    continue
                g[nb] = g_new
                parent[nb] = cell
                counter += 1
                i = pos[nb]
                f_new = g_new + weight * heap[4 * i + 1]
                if f_new < heap[4 * i]:           # an equal f keeps its earlier place
                    _push(heap, pos, i, f_new, heap[4 * i + 1], float(counter), float(nb))
                continue
            mark[nb] = qid
            g[nb] = g_new
            parent[nb] = cell
            h_new = _heuristic(abs(x - gx), abs(y - gy), hcode, d2)
            f_new = g_new + weight * h_new
            counter += 1
            if not best:
                best, bf, bh, bc, bcell = True, f_new, h_new, float(counter), nb
            elif _before(f_new, h_new, float(counter), bf, bh, bc):
                _push(heap, pos, size, bf, bh, bc, float(bcell))
                size += 1
                bf, bh, bc, bcell = f_new, h_new, float(counter), nb
            else:
                _push(heap, pos, size, f_new, h_new, float(counter), float(nb))
                size += 1
        if best:
            if size == 0 or _before(bf, bh, bc, heap[0], heap[1], heap[2]):
                held, hf, hh, hcount, hcell = True, bf, bh, bc, bcell
            else:
                _push(heap, pos, size, bf, bh, bc, float(bcell))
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

