"""Footprint-to-obstacle distances on grids: the exact queries behind World.clearance.

`grid_clearance` measures a placed footprint against the blocked cells of an occupancy grid
(each cell a closed square), `shape_clearance` against exact obstacle shapes. Both return 0
when the footprint touches or overlaps an obstacle and inf when there is none. A disc's
clearance is its centre's distance minus its radius; a convex polygon's is the distance
between two convex sets: 0 when a separating-axis test finds no gap, else the smallest
vertex-to-other-set distance either way (the closest points of two disjoint convex polygons
always include a vertex of one of them).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navfw.footprint import Footprint, Polygon
from navfw.pose import Pose


def placed_vertices(pose: Pose, footprint: Footprint) -> np.ndarray | None:
    """The world vertices of a polygon footprint at `pose` (a free heading counts as 0), or None
    for a disc."""
    if not isinstance(footprint, Polygon):
        return None
    theta = pose.theta if pose.theta is not None else 0.0
    return np.asarray(footprint.at(float(pose[0]), float(pose[1]), theta), dtype=float)


def point_box_distance(points: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Distance from each of P points to each of M axis-aligned boxes [lo, hi]; shape (P, M)."""
    p = np.asarray(points, dtype=float).reshape(-1, 1, 2)
    d = np.maximum(np.maximum(lo[None] - p, p - hi[None]), 0.0)
    return np.hypot(d[..., 0], d[..., 1])


def point_polygon_distance(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Distance from each (..., 2) point to the boundary of a polygon (its edges); shape (...)."""
    p = np.asarray(points, dtype=float)
    a = vertices
    b = np.roll(vertices, -1, axis=0)
    ab = b - a
    length2 = np.maximum(np.sum(ab * ab, axis=1), 1e-300)
    rel = p[..., None, :] - a                                        # (..., K, 2)
    t = np.clip(np.einsum("...kj,kj->...k", rel, ab) / length2, 0.0, 1.0)
    closest = rel - t[..., None] * ab
    return np.min(np.hypot(closest[..., 0], closest[..., 1]), axis=-1)


def polygon_box_distance(vertices: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Distance between a convex polygon (CCW world vertices) and each of M boxes; 0 where they
    touch or overlap; shape (M,)."""
    v = np.asarray(vertices, dtype=float)
    if len(lo) == 0:
        return np.empty(0)
    centre, half = (lo + hi) / 2.0, (hi - lo) / 2.0
    edges = np.roll(v, -1, axis=0) - v
    normals = np.column_stack((edges[:, 1], -edges[:, 0]))
    normals /= np.maximum(np.hypot(normals[:, 0], normals[:, 1]), 1e-300)[:, None]
    axes = np.vstack(([1.0, 0.0], [0.0, 1.0], normals))               # (A, 2)
    proj = v @ axes.T                                                  # (K, A)
    pmin, pmax = proj.min(axis=0), proj.max(axis=0)
    c = centre @ axes.T                                                # (M, A)
    r = half @ np.abs(axes).T
    separation = np.max(np.maximum(c - r - pmax, pmin - (c + r)), axis=1)
    from_vertices = point_box_distance(v, lo, hi).min(axis=0)          # (M,)
    corners = np.stack([lo, np.column_stack((hi[:, 0], lo[:, 1])), hi,
                        np.column_stack((lo[:, 0], hi[:, 1]))], axis=1)   # (M, 4, 2)
    from_corners = point_polygon_distance(corners, v).min(axis=1)
    return np.where(separation <= 0.0, 0.0, np.minimum(from_vertices, from_corners))


def point_clearance(grid: Any, x: float, y: float) -> float:
    """Exact distance from (x, y) to the nearest blocked cell (a square) of `grid`; inf if none."""
    blocked = grid.blocked
    if not blocked.any():
        return math.inf
    res = grid.resolution
    ix, iy = grid.cell_of(x, y)
    ny, nx = blocked.shape
    r = 1
    limit = max(nx, ny) + abs(ix) + abs(iy) + 2
    while r <= limit:
        d = _window_min(grid, x, y, ix, iy, r)
        if d is not None:
            # A blocked cell farther than r rings could still be closer than the best found only
            # if d > r * res; widen the window once to cover every candidate.
            need = int(math.ceil(d / res)) + 1
            if need > r:
                d2 = _window_min(grid, x, y, ix, iy, need)
                d = min(d, d2) if d2 is not None else d
            return d
        r *= 2
    return math.inf


def _window_min(grid: Any, x: float, y: float, ix: int, iy: int, r: int) -> float | None:
    ny, nx = grid.blocked.shape
    x0, x1 = max(ix - r, 0), min(ix + r + 1, nx)
    y0, y1 = max(iy - r, 0), min(iy + r + 1, ny)
    if x0 >= x1 or y0 >= y1:
        return None
    cells = np.argwhere(grid.blocked[y0:y1, x0:x1])
    if len(cells) == 0:
        return None
    res = grid.resolution
    cx0 = grid.xmin + (cells[:, 1] + x0) * res
    cy0 = grid.ymin + (cells[:, 0] + y0) * res
    dx = np.maximum(np.maximum(cx0 - x, x - (cx0 + res)), 0.0)
    dy = np.maximum(np.maximum(cy0 - y, y - (cy0 + res)), 0.0)
    return float(np.min(np.hypot(dx, dy)))



#: Boundary cells of recently measured grids: id -> (grid, lower corners (B, 2)); the grid is
#: kept so its id stays its own.
_BOUNDARY: dict[int, tuple[Any, np.ndarray]] = {}


def boundary_corners(grid: Any) -> np.ndarray:
    """Lower corners of the blocked cells with a free 8-neighbour (the only cells that can be
    nearest to a free point), cached per grid."""
    found = _BOUNDARY.get(id(grid))
    if found is not None and found[0] is grid:
        return found[1]
    blocked = grid.blocked
    padded = np.pad(blocked, 1, constant_values=True)
    ny, nx = blocked.shape
    surrounded = np.ones_like(blocked)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            surrounded &= padded[1 + dy:1 + dy + ny, 1 + dx:1 + dx + nx]
    cells = np.argwhere(blocked & ~surrounded)
    corners = np.column_stack((grid.xmin + cells[:, 1] * grid.resolution,
                               grid.ymin + cells[:, 0] * grid.resolution))
    if len(_BOUNDARY) >= 8:
        _BOUNDARY.pop(next(iter(_BOUNDARY)))
    _BOUNDARY[id(grid)] = (grid, corners)
    return corners


def grid_point_clearance(grid: Any, x: float, y: float) -> float:
    """Exact distance from (x, y) to the nearest blocked cell of `grid` (0 inside one; inf if none)."""
    ix, iy = grid.cell_of(x, y)
    if 0 <= ix < grid.nx and 0 <= iy < grid.ny and grid.blocked[iy, ix]:
        return 0.0
    corners = boundary_corners(grid)
    if len(corners) == 0:
        return math.inf
    d = np.maximum(np.maximum(corners - (x, y), (x, y) - (corners + grid.resolution)), 0.0)
    return float(np.sqrt(np.min(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1])))


def grid_point_clearances(grid: Any, points: np.ndarray, chunk: int = 64) -> np.ndarray:
    """grid_point_clearance of every (N, 2) point at once (the same values, vectorised).

    Points are taken `chunk` at a time: the chunk's first point's exact distance plus the
    chunk's box diagonal bounds every point's distance in it, so only boundary cells within
    that bound of the chunk's box can be nearest (consecutive points of a path share a few)."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    corners = boundary_corners(grid)
    res = grid.resolution
    out = np.full(len(p), math.inf)
    if len(corners):
        for k in range(0, len(p), chunk):
            q = p[k:k + chunk]
            lo, hi = q.min(axis=0), q.max(axis=0)
            reach = _nearest_cell(q[:1], corners, res)[0] + math.hypot(*(hi - lo))
            gap = np.maximum(np.maximum(corners - hi, lo - (corners + res)), 0.0)
            near = corners[np.hypot(gap[:, 0], gap[:, 1]) <= reach * (1 + 1e-12) + 1e-12]
            out[k:k + chunk] = _nearest_cell(q, near, res)
    cells = np.floor((p - (grid.xmin, grid.ymin)) / grid.resolution).astype(np.int64)
    inside = (cells[:, 0] >= 0) & (cells[:, 0] < grid.nx) & (cells[:, 1] >= 0) & (cells[:, 1] < grid.ny)
    hit = np.zeros(len(p), dtype=bool)
    hit[inside] = grid.blocked[cells[inside, 1], cells[inside, 0]]
    out[hit] = 0.0
    return out


def _nearest_cell(q: np.ndarray, corners: np.ndarray, res: float) -> np.ndarray:
    """Exact distance from each (P, 2) point to the nearest of the squares at `corners` (size res)."""
    d = np.maximum(np.maximum(corners[None] - q[:, None, :], q[:, None, :] - (corners[None] + res)), 0.0)
    return np.sqrt(np.min(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1], axis=1))


def grid_clearances(grid: Any, rows: np.ndarray, footprint: Footprint) -> np.ndarray:
    """grid_clearance at every row [x, y] or [x, y, theta] (discs vectorised)."""
    rows = np.asarray(rows, dtype=float)
    if isinstance(footprint, Polygon):
        return np.array([grid_clearance(grid, Pose(r[0], r[1], r[2] if len(r) > 2 else None), footprint)
                         for r in rows])
    centre = grid_point_clearances(grid, rows[:, :2])
    return np.where(np.isfinite(centre), np.maximum(centre - footprint.radius, 0.0), math.inf)


def grid_clearance(grid: Any, pose: Pose, footprint: Footprint) -> float:
    """Distance from the footprint at `pose` to the nearest blocked cell of `grid` (see module)."""
    x, y = float(pose[0]), float(pose[1])
    centre = grid_point_clearance(grid, x, y)
    vertices = placed_vertices(pose, footprint)
    if vertices is None:
        return max(0.0, centre - footprint.radius) if math.isfinite(centre) else math.inf
    if not math.isfinite(centre):
        return math.inf
    # The nearest cell to the polygon lies within (its distance + R) <= centre + 2R of the centre.
    reach = centre + 2.0 * footprint.bounding_radius + grid.resolution
    res = grid.resolution
    ix0 = max(int(math.floor((x - reach - grid.xmin) / res)), 0)
    iy0 = max(int(math.floor((y - reach - grid.ymin) / res)), 0)
    ix1 = min(int(math.ceil((x + reach - grid.xmin) / res)) + 1, grid.nx)
    iy1 = min(int(math.ceil((y + reach - grid.ymin) / res)) + 1, grid.ny)
    cells = np.argwhere(grid.blocked[iy0:iy1, ix0:ix1])
    if len(cells) == 0:
        return math.inf
    lo = np.column_stack((grid.xmin + (cells[:, 1] + ix0) * res, grid.ymin + (cells[:, 0] + iy0) * res))
    return float(polygon_box_distance(vertices, lo, lo + res).min())
