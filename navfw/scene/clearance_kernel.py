"""Compiled (numba) exact clearance of a footprint along a path against scene shapes.

What the clearance metrics ask of a scene world (FclWorld.clearances): at every row of a path,
the exact distance from the placed footprint (a convex polygon, or a disc) to the nearest true
shape, 0 when they touch or overlap, inf when there is no shape. The readable reference is
navfw.scene.clearance.shape_clearance, one pose at a time; tests/test_scene_clearance_kernel.py
checks the two, and shapely, agree on random cases.

The narrow phase is navfw.scene.shape_kernel's exact gap (separating axes, then the smallest
vertex-to-polygon distance either way; a circle by its centre's signed distance). Broad phase,
per row: the shape nearest the previous row is measured first (paths move little between
rows), so its gap bounds the answer from the start; every other shape costs one box-to-box
distance (a lower bound of its gap) and is measured exactly only when that bound is below the
best gap so far. Every shape is visited that way (no bucket grid: a shape outside the world's
bounds still counts), which keeps the minimum exact. The index is
navfw.scene.queries.pack_index's.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.jit import cache_enabled, import_numba
from navfw.scene.shape_kernel import _footprint_gap, _place, _shape_sd, unpack

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")


@numba.njit(inline="always")
def _box_gap(x0, x1, y0, y1, box, s):
    """Distance between the box [x0, x1] x [y0, y1] and shape s's box (0 when they overlap)."""
    dx = max(0.0, box[s, 0] - x1, x0 - box[s, 1])
    dy = max(0.0, box[s, 2] - y1, y0 - box[s, 3])
    return math.sqrt(dx * dx + dy * dy)


@numba.njit(inline="always")
def _gap(polygon, v, radius, px, py, circ, span, pts, s):
    """Exact gap of the placed footprint to shape s (negative: overlap)."""
    if polygon:
        return _footprint_gap(v, circ, span, pts, s)
    return _shape_sd(circ, span, pts, s, px, py) - radius


@numba.njit("float64[::1](float64[::1], int64[::1], float64[:, ::1], float64)", **_JIT)
def path_clearances(F, I, rows, radius):
    """Clearance at every row [x, y, theta] of `rows`: the packed footprint (F's robot-frame
    vertices) when it has vertices, else a disc of `radius` at (x, y)."""
    grid, start, items, box, circ, span, pts, nrm, local = unpack(F, I)
    S = box.shape[0]
    K = local.shape[0]
    polygon = K > 0
    n_rows = rows.shape[0]
    out = np.empty(n_rows)
    v = np.empty((max(K, 1), 2))
    nearest = -1
    for r in range(n_rows):
        px, py = rows[r, 0], rows[r, 1]
        if S == 0:
            out[r] = math.inf
            continue
        if polygon:
            _place(local, px, py, rows[r, 2], v)
            x0, x1, y0, y1 = v[0, 0], v[0, 0], v[0, 1], v[0, 1]
            for k in range(1, K):
                x0, x1 = min(x0, v[k, 0]), max(x1, v[k, 0])
                y0, y1 = min(y0, v[k, 1]), max(y1, v[k, 1])
        else:
            x0, x1, y0, y1 = px - radius, px + radius, py - radius, py + radius
        best = math.inf
        if nearest >= 0:
            best = _gap(polygon, v, radius, px, py, circ, span, pts, nearest)
        s = 0
        while s < S and best > 0.0:
            if s != nearest and _box_gap(x0, x1, y0, y1, box, s) < best:
                gap = _gap(polygon, v, radius, px, py, circ, span, pts, s)
                if gap < best:
                    best, nearest = gap, s
            s += 1
        out[r] = max(best, 0.0)
    return out
