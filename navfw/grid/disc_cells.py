"""A disc against a grid's blocked cells, exactly: the readable reference of the compiled tests.

A blocked cell is its closed square. A disc of radius r > 0 centred at p collides when p is
closer than r to a blocked square (touching is free); radius 0 is the point-in-cell lookup of
the clamped cell (OccupancyGrid.clamped_cell_of), as every grid query has always done. A disc
moving straight a -> b collides when the swept disc (a capsule) does, and its first contact is
the least t in [0, 1] whose disc overlaps a square. navfw.grid.collide_kernel's `disc_hit` and
`capsule_hit` compute the same answers bit for bit (tests/test_grid_disc_exact.py).

`verdict_codes` is the raster that answers most poses with one index: 0 certainly free (the
cell's centre is at least r + half a cell diagonal from every blocked square, so no point of the
cell is within r), 1 certainly blocked (every point of the cell is within r of a blocked
square), 2 ask the exact test.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.occupancy import OccupancyGrid, inflate

#: Slack, in cells, that keeps the verdict raster and the scan windows conservative under the
#: cell lookup's 1e-9 rounding (OccupancyGrid.cell_of) and float round-off.
SLACK = 1e-6
_HALF_DIAGONAL = math.sqrt(0.5)


def window(grid: OccupancyGrid, lo: float, hi: float, axis: int) -> range:
    """Cell indices along `axis` (0: x, 1: y) whose span may come within [lo, hi] (one spare
    cell each side), clipped to the grid."""
    origin, n = (grid.xmin, grid.nx) if axis == 0 else (grid.ymin, grid.ny)
    first = math.floor((lo - origin) / grid.resolution) - 1
    last = math.floor((hi - origin) / grid.resolution) + 1
    return range(max(first, 0), min(last, n - 1) + 1)


def square_gap2(grid: OccupancyGrid, ix: int, iy: int, x: float, y: float) -> float:
    """Squared distance from (x, y) to the closed square of cell (ix, iy)."""
    x0 = grid.xmin + ix * grid.resolution
    y0 = grid.ymin + iy * grid.resolution
    gx = max(x0 - x, 0.0, x - (x0 + grid.resolution))
    gy = max(y0 - y, 0.0, y - (y0 + grid.resolution))
    return gx * gx + gy * gy


def disc_hit(grid: OccupancyGrid, x: float, y: float, radius: float) -> tuple[int, int] | None:
    """The first blocked cell (row-major) the disc at (x, y) overlaps, or None (touching is free).
    Radius 0: the clamped cell's lookup."""
    if radius <= 0.0:
        ix, iy = grid.clamped_cell_of(x, y)
        return (ix, iy) if grid.blocked[iy, ix] else None
    r2 = radius * radius
    for iy in window(grid, y - radius, y + radius, 1):
        for ix in window(grid, x - radius, x + radius, 0):
            if grid.blocked[iy, ix] and square_gap2(grid, ix, iy, x, y) < r2:
                return ix, iy
    return None


def _box_entry(ax: float, ay: float, dx: float, dy: float,
               x0: float, x1: float, y0: float, y1: float) -> float:
    """First t in [0, 1] where a + t d is strictly inside the open box (x0, x1) x (y0, y1), -1: never."""
    enter, leave = 0.0, 1.0
    for a, d, lo, hi in ((ax, dx, x0, x1), (ay, dy, y0, y1)):
        if d == 0.0:
            if not (lo < a < hi):
                return -1.0
            continue
        t0, t1 = (lo - a) / d, (hi - a) / d
        if t0 > t1:
            t0, t1 = t1, t0
        enter, leave = max(enter, t0), min(leave, t1)
    return enter if enter < leave else -1.0


def _circle_entry(fx: float, fy: float, dx: float, dy: float, r2: float) -> float:
    """First t in [0, 1] where f + t d is strictly inside the circle of squared radius r2 about
    the origin, -1: never."""
    a = dx * dx + dy * dy
    if a == 0.0:
        return 0.0 if fx * fx + fy * fy < r2 else -1.0
    closest = -(fx * dx + fy * dy) / a            # t of the closest approach, then its depth:
    qx, qy = fx + closest * dx, fy + closest * dy  # an axis-parallel tangent stays exactly free
    depth = r2 - (qx * qx + qy * qy)
    if depth <= 0.0:
        return -1.0
    half = math.sqrt(depth / a)
    enter, leave = max(closest - half, 0.0), min(closest + half, 1.0)
    return enter if enter < leave else -1.0


def capsule_entry(ax: float, ay: float, bx: float, by: float, radius: float,
                  x0: float, y0: float, x1: float, y1: float) -> float:
    """First t in [0, 1] where the disc moving a -> b comes closer than `radius` to the square
    [x0, x1] x [y0, y1], -1: never. That open set is two open boxes (the square stretched by
    the radius along x, along y) and four open discs at its corners."""
    dx, dy = bx - ax, by - ay
    r2 = radius * radius
    best = -1.0
    for t in (_box_entry(ax, ay, dx, dy, x0 - radius, x1 + radius, y0, y1),
              _box_entry(ax, ay, dx, dy, x0, x1, y0 - radius, y1 + radius),
              _circle_entry(ax - x0, ay - y0, dx, dy, r2),
              _circle_entry(ax - x1, ay - y0, dx, dy, r2),
              _circle_entry(ax - x0, ay - y1, dx, dy, r2),
              _circle_entry(ax - x1, ay - y1, dx, dy, r2)):
        if t >= 0.0 and (best < 0.0 or t < best):
            best = t
    return best


def first_capsule_hit(grid: OccupancyGrid, a: tuple[float, float], b: tuple[float, float],
                      radius: float) -> tuple[float, int, int] | None:
    """(t, ix, iy) of the disc's first contact moving straight a -> b, or None. The start pose
    by `disc_hit` (t = 0), then the earliest entry into any blocked square's reach (ties: the
    lowest row-major cell), then the end pose by `disc_hit` (t = 1). Radius 0: the exact cell
    walk (navfw.grid.segment_walk.first_blocked_on_segment)."""
    if radius <= 0.0:
        from navfw.grid.segment_walk import first_blocked_on_segment
        return first_blocked_on_segment(grid, a, b)
    (ax, ay), (bx, by) = (float(a[0]), float(a[1])), (float(b[0]), float(b[1]))
    start = disc_hit(grid, ax, ay, radius)
    if start is not None:
        return 0.0, start[0], start[1]
    best: tuple[float, int, int, int] | None = None
    res = grid.resolution
    for iy in window(grid, min(ay, by) - radius, max(ay, by) + radius, 1):
        for ix in window(grid, min(ax, bx) - radius, max(ax, bx) + radius, 0):
            if not grid.blocked[iy, ix]:
                continue
            x0, y0 = grid.xmin + ix * res, grid.ymin + iy * res
            t = capsule_entry(ax, ay, bx, by, radius, x0, y0, x0 + res, y0 + res)
            if t >= 0.0 and (best is None or (t, iy * grid.nx + ix) < best[:2]):
                best = (t, iy * grid.nx + ix, ix, iy)
    if best is not None:
        return best[0], best[2], best[3]
    end = disc_hit(grid, bx, by, radius)
    return None if end is None else (1.0, end[0], end[1])


def verdict_codes(grid: OccupancyGrid, radius: float) -> np.ndarray:
    """(ny, nx) uint8: 0 certainly free, 1 certainly blocked, 2 ask `disc_hit` (module docstring).
    Radius 0: the grid's own cells (0 free, 1 blocked)."""
    if radius <= 0.0:
        return grid.blocked.astype(np.uint8)
    cells = radius / grid.resolution
    codes = np.where(inflate(grid.blocked, cells + _HALF_DIAGONAL + SLACK), 2, 0).astype(np.uint8)
    if cells > SLACK:
        sure = grid.blocked if cells <= _HALF_DIAGONAL + SLACK \
            else inflate(grid.blocked, cells - _HALF_DIAGONAL - SLACK)
        codes[sure] = 1
    return codes
