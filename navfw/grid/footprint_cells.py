"""Exact overlap of a placed convex polygon with the blocked cells of a grid (no sampling).

A cell is a closed axis-aligned square; the polygon overlaps it when their interiors
intersect (touching along an edge or at a corner is free, as for the disc checks). The test
is the separating axis theorem: two convex shapes are disjoint exactly when their projections
on one of the square's two axes or one of the polygon's edge normals do not overlap.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.occupancy import OccupancyGrid

#: Overlaps thinner than this (metres) count as touching, so rounding never blocks a pose that
#: only meets a cell's side.
TOUCH = 1e-9


def polygon_blocked_cells(grid: OccupancyGrid, vertices: np.ndarray) -> np.ndarray:
    """(M, 2) [ix, iy] of the blocked cells the polygon (world-frame (K, 2) vertices, convex)
    overlaps, in row-major order. Cells outside the grid are not obstacles (the bounds
    constrain the footprint's reference point, as for a disc)."""
    v = np.asarray(vertices, dtype=float)
    res = grid.resolution
    lo = np.floor((v.min(axis=0) - (grid.xmin, grid.ymin)) / res).astype(int)
    hi = np.floor((v.max(axis=0) - (grid.xmin, grid.ymin)) / res).astype(int)
    ix = np.arange(lo[0], hi[0] + 1)
    iy = np.arange(lo[1], hi[1] + 1)
    gx, gy = np.meshgrid(ix, iy)
    gx, gy = gx.ravel(), gy.ravel()
    inside = (gx >= 0) & (gx < grid.nx) & (gy >= 0) & (gy < grid.ny)
    blocked = np.zeros(len(gx), dtype=bool)
    blocked[inside] = grid.blocked[gy[inside], gx[inside]]
    gx, gy = gx[blocked], gy[blocked]
    if len(gx) == 0:
        return np.empty((0, 2), dtype=int)
    x0 = grid.xmin + gx * res
    y0 = grid.ymin + gy * res
    overlap = ((v[:, 0].max() > x0 + TOUCH) & (v[:, 0].min() < x0 + res - TOUCH)
               & (v[:, 1].max() > y0 + TOUCH) & (v[:, 1].min() < y0 + res - TOUCH))
    edges = np.roll(v, -1, axis=0) - v
    for (ex, ey), (px, py) in zip(edges, v):
        length = math.hypot(ex, ey)
        if length == 0.0:
            continue
        nx, ny = ey / length, -ex / length            # outward normal of a CCW polygon
        poly = v @ np.array([nx, ny])
        pmin, pmax = float(poly.min()), float(poly.max())
        # The square's projection: its lower-left corner's, plus the positive parts of the normal.
        c0 = x0 * nx + y0 * ny
        cmin = c0 + res * (min(nx, 0.0) + min(ny, 0.0))
        cmax = c0 + res * (max(nx, 0.0) + max(ny, 0.0))
        overlap &= (cmax > pmin + TOUCH) & (cmin < pmax - TOUCH)
    return np.column_stack((gx[overlap], gy[overlap]))


def first_polygon_hit(grid: OccupancyGrid, vertices: np.ndarray) -> tuple[int, int] | None:
    """One blocked cell (ix, iy) the polygon overlaps, or None when it overlaps none."""
    cells = polygon_blocked_cells(grid, vertices)
    if len(cells) == 0:
        return None
    return int(cells[0, 0]), int(cells[0, 1])
