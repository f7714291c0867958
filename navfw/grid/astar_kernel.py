"""The compiled (numba) kernel of grid A*: the same search as `navfw.grid.search.astar_reference`.

Imported only when a grid search runs. Cells are flat indices `iy * nx + ix`. Per-cell state
lives in a reusable workspace whose entries are valid only when `mark[cell]` carries the
current query's stamp (`qid`: open, `qid + 1`: closed), so a query never clears whole-grid
arrays. The open list is an indexed binary heap of (f, h, insertion counter, cell) entries,
four float64 each (exact for counters and cells below 2**53), ordered by f, then h, then
counter. A cheaper path to an open cell lowers its key in place (an equal f keeps the old
place), which orders expansions exactly as the reference's lazy-deletion heap does: there a
cell's first popped entry is always its latest, lowest-f one (earliest among equal f), so the
reference's closed and stale checks on pop never fire here and are not repeated.

Speed notes (measured with benchmarks/grid_search.py and per-variant timing): the eight
neighbours are visited by flat offsets, with the grid's border tested once per expansion
(four compares) instead of per neighbour and the corner rule reusing the orthogonal
neighbours' blocked flags (a few per cent); the push of an expansion's best new entry and
the next pop are one walk down the heap (about 10% on the MovingAI maps); the search state
(stamp, sizes, counters) stays in one reused array and the four int32 per-cell arrays in one
buffer, so a call converts few arguments. Tried and dropped, no measurable gain on the
benchmark maps (their open lists hold only ~150-550 entries, so the heap stays in L1): a
4-ary heap, a lazy-deletion heap without positions (slower: the ~0.5-1 re-parentings per
expansion become extra pushes and pops), division by multiplication. Unrolling the
neighbour loop through an inlined helper returning the updated state made numba's code
5x slower.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.jit import cache_enabled, import_numba
from navfw.grid.open_list import before, pop_indexed, sift_hole, sift_up
from navfw.grid.path_kernel import chain
# The state slots and stamps of a resumable search (S_*, QID_LIMIT: public here too).
from navfw.grid.resumable import (QID_LIMIT, S_COUNTER, S_EXPANDED, S_QID, S_SIZE,  # noqa: F401
                                  STATE_SLOTS, pause_query, resume_query, start_query)

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")

SOLVED, NO_PATH, BUDGET, PAUSED, FULL = 0, 1, 2, 3, 4
#: Heuristic codes: 0 diagonal distance with D2 = d2, 1 manhattan, 2 euclidean, 3 zero.
H_DIAGONAL, H_MANHATTAN, H_EUCLIDEAN, H_ZERO = 0, 1, 2, 3



@numba.njit(inline="always")
def heuristic(dx, dy, code, d2):
    if code == 0:
        return (dx + dy) + (d2 - 2.0) * min(dx, dy)
    if code == 1:
        return float(dx + dy)
    if code == 2:
        return math.sqrt(float(dx * dx + dy * dy))
    return 0.0


#: The order of navfw.grid.search.NEIGHBOURS: E N W S, then NE NW SW SE.
_DX = np.array([1, 0, -1, 0, 1, -1, -1, 1], dtype=np.int64)
_DY = np.array([0, 1, 0, -1, 1, 1, -1, -1], dtype=np.int64)
_SEARCH_SIG = ("int64(boolean[::1], float64[::1], int64, int64, int64, int64, float64, int64, "
               "float64, float64, boolean, int64, int64, boolean, int32[::1], float64[::1], "
               "float64[::1], int64[::1])")


@numba.njit(_SEARCH_SIG, **_JIT)
def search(blocked, cost, nx, ny, start, goal, diag, hcode, d2, weight, corner_cutting,
           max_expansions, stop_at, resume, ibuf, g, heap, st):
    """Run A* from `start` to `goal` until solved, exhausted or out of budget; or pause
    (PAUSED after `stop_at` expansions, FULL when the heap needs room): then call again with
    `resume` and the same arrays (a bigger heap after FULL) to continue.

    `ibuf` holds four int32 arrays of m >= nx * ny cells: mark, parent, the expansion order
    and heap position (navfw.grid.compiled_search.Workspace; m is fixed per workspace, so a smaller grid's state never lands in
    a bigger grid's marks). `st` holds the state slots S_*; a fresh query (not `resume`) takes
    the next stamp there.

    The open list is `heap` plus at most one entry held out of it, the next to expand:
    after an expansion, its best new entry, when it precedes everything in the heap, is the
    very next one the reference would pop, so it is held without a heap push and pop;
    otherwise it replaces the heap's first entry, which is held instead (a push and a pop
    in one walk down the heap).
    """
    n = ibuf.shape[0] // 4
    mark = ibuf[0:n]
    parent = ibuf[n:2 * n]
    order = ibuf[2 * n:3 * n]
    pos = ibuf[3 * n:4 * n]
    gx = goal % nx
    gy = goal // nx
    if not resume:
        h0 = heuristic(abs(start % nx - gx), abs(start // nx - gy), hcode, d2)
        start_query(st, mark, g, parent, heap, start, -1, 0.0 + weight * h0, h0)
        pos[start] = 0
    qid, size, counter, expanded, capacity = resume_query(st, heap)
    closed_mark = qid + 1
    offsets = np.empty(8, dtype=np.int64)           # flat index steps of the 8 moves
    for k in range(8):
        offsets[k] = _DY[k] * nx + _DX[k]
    status = NO_PATH
    held = False                                  # an entry held out of the heap
    hf = hh = hcount = 0.0
    hcell = 0
    while held or size > 0:
        if expanded >= stop_at or size + 9 > capacity:
            if held:                              # pause with the whole open list in the heap
                sift_up(heap, pos, size, hf, hh, hcount, float(hcell))
                size += 1
            status = PAUSED if expanded >= stop_at else FULL
            break
        if held:
            cell = hcell
            held = False
        else:
            cell = np.int64(heap[3])
            pop_indexed(heap, pos, size)
            size -= 1
        g_cur = g[cell]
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
        in_e, in_n, in_w, in_s = cx + 1 < nx, cy + 1 < ny, cx > 0, cy > 0
        free_e = in_e and not blocked[cell + 1]
        free_n = in_n and not blocked[cell + nx]
        free_w = in_w and not blocked[cell - 1]
        free_s = in_s and not blocked[cell - nx]
        if corner_cutting:
            ok_ne, ok_nw, ok_sw, ok_se = in_e and in_n, in_w and in_n, in_w and in_s, in_e and in_s
        else:
            ok_ne, ok_nw = free_e and free_n, free_w and free_n
            ok_sw, ok_se = free_w and free_s, free_e and free_s
        # Bit k: move k of _DX/_DY is allowed (inside the grid, free, corner rule kept).
        moves = (np.int64(free_e) | (np.int64(free_n) << 1) | (np.int64(free_w) << 2)
                 | (np.int64(free_s) << 3)
                 | (np.int64(ok_ne and not blocked[cell + nx + 1]) << 4)
                 | (np.int64(ok_nw and not blocked[cell + nx - 1]) << 5)
                 | (np.int64(ok_sw and not blocked[cell - nx - 1]) << 6)
                 | (np.int64(ok_se and not blocked[cell - nx + 1]) << 7))
        best = False                              # best new entry of this expansion so far
        bf = bh = bc = 0.0
        bcell = 0
        for k in range(8):
            if not (moves >> k) & 1:
                continue
            nb = cell + offsets[k]
            x = cx + _DX[k]
            y = cy + _DY[k]
            step = 1.0 if k < 4 else diag
            m = mark[nb]
            if m == closed_mark:
                continue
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
                    sift_up(heap, pos, i, f_new, heap[4 * i + 1], float(counter), float(nb))
                continue
            if not g_new < math.inf:              # as the reference: g < inf to be opened
                continue
            mark[nb] = qid
            g[nb] = g_new
            parent[nb] = cell
            h_new = heuristic(abs(x - gx), abs(y - gy), hcode, d2)
            f_new = g_new + weight * h_new
            counter += 1
            if not best:
                best, bf, bh, bc, bcell = True, f_new, h_new, float(counter), nb
            elif before(f_new, h_new, float(counter), bf, bh, bc):
                sift_up(heap, pos, size, bf, bh, bc, float(bcell))
                size += 1
                bf, bh, bc, bcell = f_new, h_new, float(counter), nb
            else:
                sift_up(heap, pos, size, f_new, h_new, float(counter), float(nb))
                size += 1
        if best:
            if size == 0 or before(bf, bh, bc, heap[0], heap[1], heap[2]):
                held, hf, hh, hcount, hcell = True, bf, bh, bc, bcell
            else:                                 # push it and pop the first, in one walk
                held, hf, hh, hcount, hcell = True, heap[0], heap[1], heap[2], np.int64(heap[3])
                sift_hole(heap, pos, size, bf, bh, bc, float(bcell))
    pause_query(st, size, counter, expanded)
    return status


@numba.njit("int64[:, ::1](int32[::1], int64, int64)", **_JIT)
def trace(parent, goal, nx):
    """The (ix, iy) cells from the start to `goal`, following the `parent` links a search
    left in its workspace (the start's parent is -1)."""
    return chain(parent, goal, nx, False)


@numba.njit("int64[:, ::1](int32[::1], int64)", **_JIT)
def cells(order, nx):
    """(ix, iy) of flat cell indices."""
    out = np.empty((order.shape[0], 2), dtype=np.int64)
    for i in range(order.shape[0]):
        c = order[i]
        out[i, 0] = c % nx
        out[i, 1] = c // nx
    return out
