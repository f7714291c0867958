"""The exact first blocked cell along a segment of a grid (Amanatides-Woo traversal).

Grid worlds' motion checks and their compiled queries' readable reference both walk segments
with it (navfw.grid.world re-exports it, its 0.2 home).
"""

from __future__ import annotations

import math

from navfw.grid import OccupancyGrid
from navfw.types import Point


def first_blocked_on_segment(grid: OccupancyGrid, a: Point, b: Point) -> tuple[float, int, int] | None:
    """The first blocked cell whose interior the segment a->b crosses, as (t, ix, iy).

    Exact cell traversal (Amanatides-Woo). Passing exactly through a corner between cells
    touches no interior, so a diagonal step between two blocked cells' corners is free;
    this matches grid A* with corner cutting. Out-of-grid cells count as blocked.
    """
    res = grid.resolution
    ax, ay = (a[0] - grid.xmin) / res, (a[1] - grid.ymin) / res
    bx, by = (b[0] - grid.xmin) / res, (b[1] - grid.ymin) / res
    dx, dy = bx - ax, by - ay
    ix, iy = _start_cell(ax, dx, grid.nx), _start_cell(ay, dy, grid.ny)
    end_x, end_y = _end_cell(bx, dx, grid.nx), _end_cell(by, dy, grid.ny)
    step_x = 1 if dx > 0 else -1
    step_y = 1 if dy > 0 else -1
    t_max_x = ((ix + (step_x > 0)) - ax) / dx if dx != 0 else math.inf
    t_max_y = ((iy + (step_y > 0)) - ay) / dy if dy != 0 else math.inf
    t_dx = abs(1.0 / dx) if dx != 0 else math.inf
    t_dy = abs(1.0 / dy) if dy != 0 else math.inf
    t = 0.0
    limit = abs(end_x - ix) + abs(end_y - iy) + 2
    for _ in range(limit + 1):
        if grid.is_blocked_cell(ix, iy):
            return (max(0.0, min(1.0, t)), ix, iy)
        if ix == end_x and iy == end_y:
            return None
        if math.isfinite(t_max_x) and abs(t_max_x - t_max_y) <= 1e-9 * max(1.0, t_max_x):
            t = t_max_x
            ix += step_x
            iy += step_y
            t_max_x += t_dx
            t_max_y += t_dy
        elif t_max_x < t_max_y:
            t = t_max_x
            ix += step_x
            t_max_x += t_dx
        else:
            t = t_max_y
            iy += step_y
            t_max_y += t_dy
        if t > 1.0 + 1e-9:
            return None
    return None


def _start_cell(u: float, du: float, n: int) -> int:
    """Cell index of a segment's start along one axis; on a boundary, the cell it moves into."""
    return _boundary_cell(u, du, n, moving_in=True)


def _end_cell(u: float, du: float, n: int) -> int:
    """Cell index of a segment's end along one axis; on a boundary, the cell it arrives from."""
    return _boundary_cell(u, du, n, moving_in=False)


def _boundary_cell(u: float, du: float, n: int, moving_in: bool) -> int:
    k = round(u)
    if abs(u - k) >= 1e-9:
        return math.floor(u)
    if du == 0:                 # running along a cell boundary: take the cell above/right of it
        return min(max(k, 0), n - 1)
    forward = du > 0
    return k if forward == moving_in else k - 1
