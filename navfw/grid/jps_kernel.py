"""The compiled (numba) core of jump point search: navfw.grid.jps.jump_point_search exactly.

Imported only when `jps` runs. Cells are flat indices iy * nx + ix. Per-cell state (see
navfw.grid.compiled_search.Workspace) is valid where `mark` carries the query's stamp (qid: seen,
qid + 1: closed), so a query never clears whole-grid arrays. The four straight "next stop"
tables are int32 (16 bytes per cell), built here in one pass each.
"""

from __future__ import annotations

import numpy as np

from navfw.grid.jit import cache_enabled, import_numba
from navfw.grid.astar_kernel import heuristic
from navfw.grid.open_list import before, pop, push  # noqa: F401  (before: used by push/pop)
from navfw.grid.resumable import (QID_LIMIT, S_COUNTER, S_EXPANDED, S_QID, S_SIZE,  # noqa: F401
                                  pause_query, resume_query, start_query)

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")

SOLVED, NO_PATH, BUDGET, PAUSED, FULL = 0, 1, 2, 3, 4
_EPS = 1e-12
_SQRT2 = np.sqrt(2.0)
_ALL_DX = np.array([1, 0, -1, 0, 1, -1, -1, 1], dtype=np.int64)
_ALL_DY = np.array([0, 1, 0, -1, 1, 1, -1, -1], dtype=np.int64)


@numba.njit(inline="always")
def _blk(blocked, nx, ny, x, y):
    return x < 0 or y < 0 or x >= nx or y >= ny or blocked[y * nx + x]


@numba.njit("void(boolean[::1], int64, int64, int32[::1], int32[::1], int32[::1], int32[::1])", **_JIT)
def build_tables(blocked, nx, ny, stop_e, stop_w, stop_n, stop_s):
    """The next-stop tables of navfw.grid.jps.JumpTables (flat, row-major). The grid is
    copied once into a border of blocked cells (ny + 2 rows of nx + 2), so neighbour tests
    need no bounds checks (~1 byte per cell while building)."""
    w = nx + 2
    pad = np.ones((ny + 2) * w, dtype=np.uint8)
    for y in range(ny):
        for x in range(nx):
            pad[(y + 1) * w + x + 1] = blocked[y * nx + x]
    for y in range(ny):
        row = (y + 1) * w + 1
        nxt = nx
        for x in range(nx - 1, -1, -1):
            i = row + x
            if pad[i] or (pad[i + w - 1] and not pad[i + w]) or (pad[i - w - 1] and not pad[i - w]):
                nxt = x
            stop_e[y * nx + x] = nxt
        nxt = -1
        for x in range(nx):
            i = row + x
            if pad[i] or (pad[i - w + 1] and not pad[i - w]) or (pad[i + w + 1] and not pad[i + w]):
                nxt = x
            stop_w[y * nx + x] = nxt
    for y in range(ny - 1, -1, -1):
        row = (y + 1) * w + 1
        for x in range(nx):
            i = row + x
            if pad[i] or (pad[i - w - 1] and not pad[i - 1]) or (pad[i - w + 1] and not pad[i + 1]):
                stop_n[y * nx + x] = y
            elif y == ny - 1:
                stop_n[y * nx + x] = ny
            else:
                stop_n[y * nx + x] = stop_n[(y + 1) * nx + x]
    for y in range(ny):
        row = (y + 1) * w + 1
        for x in range(nx):
            i = row + x
            if pad[i] or (pad[i + w + 1] and not pad[i + 1]) or (pad[i + w - 1] and not pad[i - 1]):
                stop_s[y * nx + x] = y
            elif y == 0:
                stop_s[y * nx + x] = -1
            else:
                stop_s[y * nx + x] = stop_s[(y - 1) * nx + x]


@numba.njit(inline="always")
def _jump_straight(blocked, nx, ny, E, W, N, S, x, y, dx, dy, gx, gy):
    """First jump point scanning from (x, y) (exclusive) straight along (dx, dy), or -1."""
    if dx == 1:
        if x + 1 >= nx:
            return -1
        s = np.int64(E[y * nx + x + 1])
        if gy == y and x < gx <= s:
            return gy * nx + gx
        return y * nx + s if s < nx and not blocked[y * nx + s] else -1
    if dx == -1:
        if x - 1 < 0:
            return -1
        s = np.int64(W[y * nx + x - 1])
        if gy == y and s <= gx < x:
            return gy * nx + gx
        return y * nx + s if s >= 0 and not blocked[y * nx + s] else -1
    if dy == 1:
        if y + 1 >= ny:
            return -1
        s = np.int64(N[(y + 1) * nx + x])
        if gx == x and y < gy <= s:
            return gy * nx + gx
        return s * nx + x if s < ny and not blocked[s * nx + x] else -1
    if y - 1 < 0:
        return -1
    s = np.int64(S[(y - 1) * nx + x])
    if gx == x and s <= gy < y:
        return gy * nx + gx
    return s * nx + x if s >= 0 and not blocked[s * nx + x] else -1


@numba.njit
def _jump_diagonal(blocked, nx, ny, E, W, N, S, x, y, dx, dy, gx, gy):
    while True:
        if _blk(blocked, nx, ny, x + dx, y) or _blk(blocked, nx, ny, x, y + dy) \
                or _blk(blocked, nx, ny, x + dx, y + dy):
            return -1
        x += dx
        y += dy
        if x == gx and y == gy:
            return gy * nx + gx
        if _jump_straight(blocked, nx, ny, E, W, N, S, x, y, dx, 0, gx, gy) >= 0 \
                or _jump_straight(blocked, nx, ny, E, W, N, S, x, y, 0, dy, gx, gy) >= 0:
            return y * nx + x


_SIG = ("int64(boolean[::1], int64, int64, int32[::1], int32[::1], int32[::1], int32[::1], "
        "int64, int64, int64, float64, int64, int64, boolean, int32[::1], int32[::1], "
        "float64[::1], int32[::1], float64[::1], int64[::1])")


@numba.njit(_SIG, **_JIT)
def search(blocked, nx, ny, E, W, N, S, start, goal, hcode, d2, max_expansions, stop_at, resume,
           mark, parent, g, order, heap, st):
    """JPS from `start` to `goal`; pauses (PAUSED) after `stop_at` expansions and when the heap
    needs room (FULL: call again with a bigger heap) - call again with `resume` to go on."""
    gx = goal % nx
    gy = goal // nx
    if not resume:
        h0 = heuristic(abs(start % nx - gx), abs(start // nx - gy), hcode, d2)
        start_query(st, mark, g, parent, heap, start, -1, h0, h0)
    qid, size, counter, expanded, capacity = resume_query(st, heap)
    closed = qid + 1
    dirs_x = np.empty(8, dtype=np.int64)
    dirs_y = np.empty(8, dtype=np.int64)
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
        if f > g_cur + hc + _EPS:                    # stale: improved since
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
        x = cell % nx
        y = cell // nx
        up = parent[cell]
        ndirs = 0
        if up < 0:
            for k in range(8):
                dirs_x[k] = _ALL_DX[k]
                dirs_y[k] = _ALL_DY[k]
            ndirs = 8
        else:
            px = up % nx
            py = up // nx
            dx = (x > px) - (x < px)
            dy = (y > py) - (y < py)
            if dx != 0 and dy != 0:
                dirs_x[0], dirs_y[0] = dx, 0
                dirs_x[1], dirs_y[1] = 0, dy
                dirs_x[2], dirs_y[2] = dx, dy
                ndirs = 3
            else:
                dirs_x[0], dirs_y[0] = dx, dy
                ndirs = 1
                for side in (1, -1):
                    if dx != 0:
                        sx, sy = 0, side
                    else:
                        sx, sy = side, 0
                    if _blk(blocked, nx, ny, x - dx + sx, y - dy + sy) \
                            and not _blk(blocked, nx, ny, x + sx, y + sy):
                        dirs_x[ndirs], dirs_y[ndirs] = sx, sy
                        dirs_x[ndirs + 1], dirs_y[ndirs + 1] = dx + sx, dy + sy
                        ndirs += 2
        for k in range(ndirs):
            dx = dirs_x[k]
            dy = dirs_y[k]
            if dx != 0 and dy != 0:
                j = _jump_diagonal(blocked, nx, ny, E, W, N, S, x, y, dx, dy, gx, gy)
            else:
                j = _jump_straight(blocked, nx, ny, E, W, N, S, x, y, dx, dy, gx, gy)
            if j < 0 or mark[j] == closed:
                continue
            jx = j % nx
            jy = j // nx
            ax = abs(jx - x)
            ay = abs(jy - y)
            if dx != 0 and dy != 0:
                g_new = g_cur + _SQRT2 * ax
            else:
                g_new = g_cur + float(ax + ay)
            known = g[j] if mark[j] == qid else np.inf
            if g_new < known - _EPS:
                mark[j] = qid
                g[j] = g_new
                parent[j] = cell
                counter += 1
                h = heuristic(abs(jx - gx), abs(jy - gy), hcode, d2)
                push(heap, size, g_new + h, h, float(counter), float(j))
                size += 1
    pause_query(st, size, counter, expanded)
    return status


@numba.njit("int64[:, ::1](int32[::1], int64, int64)", **_JIT)
def fill_path(parent, goal, nx):
    """Every cell of the path to `goal`: the straight or diagonal runs between the jump points
    linked by `parent` (the start's parent is -1), as jps._fill does."""
    count = 1
    c = goal
    while parent[c] >= 0:
        up = np.int64(parent[c])
        count += max(abs(c % nx - up % nx), abs(c // nx - up // nx))
        c = up
    out = np.empty((count, 2), dtype=np.int64)
    i = count - 1
    c = goal
    out[i, 0], out[i, 1] = c % nx, c // nx
    while parent[c] >= 0:
        up = np.int64(parent[c])
        x, y = c % nx, c // nx
        sx = (up % nx > x) - (up % nx < x)
        sy = (up // nx > y) - (up // nx < y)
        for _ in range(max(abs(x - up % nx), abs(y - up // nx))):
            x += sx
            y += sy
            i -= 1
            out[i, 0], out[i, 1] = x, y
        c = up
    return out
