"""The compiled (numba) D* Lite core: navfw.grid.dstar.DStarLiteCore's search, step for step.

Imported only when `dstar-lite` runs. Cells are flat indices iy * nx + ix. The open list is a
lazy heap of (k0, k1, cell) entries ordered as Python orders the reference's heap tuples; an
entry is live when it equals the cell's recorded open key (ok0, ok1 with inopen set), as the
reference's `open` dict decides. Keys are snapped exactly like the reference's (`snap`).
Scalars live in small arrays: st = [start, heap size, expansions], fst = [km].
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.jit import cache_enabled, import_numba
from navfw.grid.astar_kernel import heuristic
from navfw.grid.open_list import before, pop, push  # noqa: F401  (before: used by push/pop)

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")

DONE, BUDGET, PAUSED, FULL = 0, 2, 3, 4
S_START, S_SIZE, S_EXPANDED, S_STAMP = range(4)
SNAP_SCALE = float(2**20)
_DX = np.array([1, 0, -1, 0, 1, -1, -1, 1], dtype=np.int64)
_DY = np.array([0, 1, 0, -1, 1, 1, -1, -1], dtype=np.int64)


@numba.njit(inline="always")
def snap(v):
    if v == np.inf:
        return np.inf
    return math.floor(v * SNAP_SCALE + 0.5) / SNAP_SCALE


@numba.njit(inline="always")
def _edge(blocked, cost, nx, ny, u, k, into, diag, cc):
    """(v, cost) of the k-th move u->v (into: the edge v->u, costed by u), or (-1, inf)."""
    if blocked[u]:
        return -1, np.inf
    ux = u % nx
    uy = u // nx
    dx = _DX[k]
    dy = _DY[k]
    x = ux + dx
    y = uy + dy
    if not (0 <= x < nx and 0 <= y < ny):
        return -1, np.inf
    v = u + dy * nx + dx
    if blocked[v]:
        return -1, np.inf
    if k >= 4 and not cc and (blocked[u + dx] or blocked[u + dy * nx]):
        return -1, np.inf
    base = diag if k >= 4 else 1.0
    if cost.shape[0] == 0:
        return v, base
    return v, base * cost[u if into else v]


@numba.njit(inline="always")
def _h(a, b, nx, hcode, d2):
    return heuristic(abs(a % nx - b % nx), abs(a // nx - b // nx), hcode, d2)


@numba.njit(inline="always")
def _key0(s, g, rhs, st, fst, nx, hcode, d2):
    m = min(g[s], rhs[s])
    if m == np.inf:
        return np.inf
    return snap(m + _h(st[S_START], s, nx, hcode, d2) + fst[0])


@numba.njit(inline="always")
def _push_key(s, g, rhs, ok0, ok1, inopen, heap, st, fst, nx, hcode, d2):
    m = min(g[s], rhs[s])
    k0 = _key0(s, g, rhs, st, fst, nx, hcode, d2)
    k1 = snap(m)
    ok0[s] = k0
    ok1[s] = k1
    inopen[s] = 1
    push(heap, st[S_SIZE], k0, k1, float(s), float(s))
    st[S_SIZE] += 1


@numba.njit(inline="always")
def _update(s, g, rhs, ok0, ok1, inopen, heap, st, fst, nx, hcode, d2):
    if snap(g[s]) != snap(rhs[s]):
        _push_key(s, g, rhs, ok0, ok1, inopen, heap, st, fst, nx, hcode, d2)
    else:
        inopen[s] = 0


@numba.njit(inline="always")
def _best_rhs(s, blocked, cost, nx, ny, diag, cc, g):
    best = np.inf
    for k in range(8):
        v, c = _edge(blocked, cost, nx, ny, s, k, False, diag, cc)
        if v >= 0 and c + g[v] < best:
            best = c + g[v]
    return best


_ARRAYS = ("uint8[::1], float64[::1], int64, int64, float64, boolean, int64, float64, int64, "
           "float64[::1], float64[::1], float64[::1], float64[::1], uint8[::1], float64[::1], "
           "int64[::1], float64[::1]")


@numba.njit("int64(" + _ARRAYS + ", uint8[::1], int64, int64)", **_JIT)
def compute(blocked, cost, nx, ny, diag, cc, hcode, d2, goal, g, rhs, ok0, ok1, inopen, heap,
            st, fst, touched, max_expansions, stop_at):
    """ComputeShortestPath until the start is consistent and its key lowest (DONE); BUDGET at
    max_expansions (> 0); PAUSED when the expansion count reaches stop_at, FULL when the heap
    needs room: call again (after growing the heap) to go on."""
    capacity = heap.shape[0] // 4
    while True:
        # the live top entry (stale ones dropped, as the reference's _top)
        found = False
        while st[S_SIZE] > 0:
            k0, k1, s = heap[0], heap[1], np.int64(heap[3])
            if inopen[s] and ok0[s] == k0 and ok1[s] == k1:
                found = True
                break
            pop(heap, st[S_SIZE])
            st[S_SIZE] -= 1
        if not found:
            return DONE
        start = st[S_START]
        ks0 = _key0(start, g, rhs, st, fst, nx, hcode, d2)
        ks1 = snap(min(g[start], rhs[start]))
        if not ((k0 < ks0 or (k0 == ks0 and k1 < ks1)) or snap(rhs[start]) > snap(g[start])):
            return DONE
        if st[S_EXPANDED] >= stop_at:
            return PAUSED
        if st[S_SIZE] + 20 > capacity:
            return FULL
        pop(heap, st[S_SIZE])
        st[S_SIZE] -= 1
        u = s
        n0 = _key0(u, g, rhs, st, fst, nx, hcode, d2)
        n1 = snap(min(g[u], rhs[u]))
        if k0 < n0 or (k0 == n0 and k1 < n1):
            ok0[u] = n0
            ok1[u] = n1
            push(heap, st[S_SIZE], n0, n1, float(u), float(u))
            st[S_SIZE] += 1
            continue
        st[S_EXPANDED] += 1
        touched[u] = 1
        if max_expansions > 0 and st[S_EXPANDED] >= max_expansions:
            return BUDGET
        if g[u] > rhs[u]:
            g[u] = rhs[u]
            inopen[u] = 0
            gu = g[u]
            for k in range(8):
                w, c = _edge(blocked, cost, nx, ny, u, k, True, diag, cc)
                if w >= 0 and w != goal and c + gu < rhs[w]:
                    rhs[w] = c + gu
                    _update(w, g, rhs, ok0, ok1, inopen, heap, st, fst, nx, hcode, d2)
        else:
            g_old = g[u]
            g[u] = np.inf
            for k in range(8):
                w, c = _edge(blocked, cost, nx, ny, u, k, True, diag, cc)
                if w >= 0 and w != goal and rhs[w] >= c + g_old - 1e-9:
                    rhs[w] = _best_rhs(w, blocked, cost, nx, ny, diag, cc, g)
                    _update(w, g, rhs, ok0, ok1, inopen, heap, st, fst, nx, hcode, d2)
            if u != goal:
                rhs[u] = _best_rhs(u, blocked, cost, nx, ny, diag, cc, g)
            _update(u, g, rhs, ok0, ok1, inopen, heap, st, fst, nx, hcode, d2)


@numba.njit("void(" + _ARRAYS + ", int64[::1], int32[::1], boolean)", **_JIT)
def add_obstacles(blocked, cost, nx, ny, diag, cc, hcode, d2, goal, g, rhs, ok0, ok1, inopen,
                  heap, st, fst, cells, seen, expand):
    """Block `cells` (flat) and, with `expand`, recompute rhs and the queue entry of every cell
    within one step of them, once each (the reference's `affected` set). The heap must have
    room for 9 * len(cells) more entries."""
    for i in range(cells.shape[0]):
        blocked[cells[i]] = 1
    if not expand:
        return
    st[S_STAMP] += 1
    stamp = st[S_STAMP]
    for i in range(cells.shape[0]):
        x = cells[i] % nx
        y = cells[i] // nx
        for dx in range(-1, 2):
            for dy in range(-1, 2):
                if 0 <= x + dx < nx and 0 <= y + dy < ny:
                    s = (y + dy) * nx + x + dx
                    if seen[s] == stamp:
                        continue
                    seen[s] = stamp
                    if s != goal:
                        rhs[s] = _best_rhs(s, blocked, cost, nx, ny, diag, cc, g)
                    _update(s, g, rhs, ok0, ok1, inopen, heap, st, fst, nx, hcode, d2)


@numba.njit("int64(uint8[::1], float64[::1], int64, int64, float64, boolean, float64[::1], int64)",
            **_JIT)
def argmin_successor(blocked, cost, nx, ny, diag, cc, g, s):
    """The neighbour v of s minimising c + g[v] (first in move order on ties), or -1."""
    best = np.inf
    best_v = -1
    for k in range(8):
        v, c = _edge(blocked, cost, nx, ny, s, k, False, diag, cc)
        if v >= 0 and c + g[v] < best:
            best = c + g[v]
            best_v = v
    return best_v


@numba.njit("float64(uint8[::1], float64[::1], int64, int64, float64, boolean, int64, int64)", **_JIT)
def step_cost(blocked, cost, nx, ny, diag, cc, u, v):
    """Cost of the move u -> v on the known map (inf when it is not a move)."""
    for k in range(8):
        w, c = _edge(blocked, cost, nx, ny, u, k, False, diag, cc)
        if w == v:
            return c
    return np.inf
