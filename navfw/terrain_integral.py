"""The exact line integral of piecewise-constant terrain along a segment (readable reference).

Terrain costs are constant on pieces of the plane (grid cells; FCL scene regions), so the
integral of the cost along a straight segment is a finite sum: the length inside each piece
times its cost. Computing it exactly leaves an optimiser nothing to exploit (the midpoint rule
undercounts where a segment clips the corner of a costly cell, and RRT* seeks such paths out).

- Grid cost layers (`grid_segment_cost`): the exact cell walk navfw.grid.cellwalk (the one
  Theta* uses), in the coordinates of `OccupancyGrid.cells_of`: (x - xmin) / resolution + 1e-9,
  so every point of the segment is costed in the cell `cells_of` puts it in; a segment lying
  on a cell line costs as the cell above / to the right of the line, as its points do.
  Points off the grid cost as the nearest grid cell (`GridWorld.terrain_costs` clips).
- Region scenes (`scene_segment_cost`): the segment's entry and exit parameters for every region
  (circle: the roots of a quadratic; convex polygon: Cyrus-Beck clipping against its edges),
  sorted; between consecutive breakpoints the set of regions holding the segment cannot change,
  so each piece is costed at its midpoint by the world's own point rule (`terrain_costs`:
  strictly inside a region, the highest cost of those holding the point). A segment tangent to
  a circle or running along a polygon edge has no breakpoint there and is costed by that rule
  (on the border is outside, up to the rounding of the shapes' signed distance).
- Any other terrain (`midpoint_segment_cost`): the midpoint rule with pieces of at most `step`,
  the documented fallback of `World.terrain_segment_cost` for worlds that only define
  `terrain_cost(point)`.

The compiled twins are in navfw.grid.terrain_kernel (used by the OMPL objective).
"""

from __future__ import annotations

import math
from typing import Any, Callable, Sequence

import numpy as np

from navfw.grid.cellwalk import walk_integral
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
# The midpoint rule is World.terrain_segment_cost's default, so it lives with the defaults.
from navfw.defaults import midpoint_segment_cost  # noqa: F401

#: OccupancyGrid.cells_of's shift: a point within 1e-9 cell below a cell line is in the cell above.
CELL_SHIFT = 1e-9


def grid_segment_cost(grid: Any, a: Sequence[float], b: Sequence[float]) -> float:
    """Exact integral of `grid.cost` (an OccupancyGrid's cost layer) along a->b, in metres x cost."""
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if grid.cost is None or length == 0.0:
        return length
    res = grid.resolution
    return walk_integral((a[0] - grid.xmin) / res + CELL_SHIFT, (a[1] - grid.ymin) / res + CELL_SHIFT,
                         (b[0] - grid.xmin) / res + CELL_SHIFT, (b[1] - grid.ymin) / res + CELL_SHIFT,
                         length, grid.cost, grid.nx, grid.ny)


def circle_breakpoints(cx: float, cy: float, radius: float, ax: float, ay: float,
                       dx: float, dy: float) -> tuple[float, ...]:
    """The t where a + t*d crosses the circle (the roots of |a + t d - c|^2 = r^2); none when it
    misses or only touches it."""
    fx, fy = ax - cx, ay - cy
    qa = dx * dx + dy * dy
    qb = 2.0 * (fx * dx + fy * dy)
    qc = fx * fx + fy * fy - radius * radius
    disc = qb * qb - 4.0 * qa * qc
    if disc <= 0.0:
        return ()
    root = math.sqrt(disc)
    return ((-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa))


def polygon_breakpoints(points: Sequence[Sequence[float]], normals: Sequence[Sequence[float]],
                        ax: float, ay: float, dx: float, dy: float) -> tuple[float, ...]:
    """Cyrus-Beck: the t where a + t*d enters and leaves the open convex polygon whose edge m
    leaves vertex points[m] with unit outward normal normals[m]; none when it stays outside."""
    t_in, t_out = -math.inf, math.inf
    for (vx, vy), (nx, ny) in zip(points, normals):
        offset = (ax - vx) * nx + (ay - vy) * ny       # outward offset of a from the edge line
        rate = dx * nx + dy * ny
        if rate == 0.0:
            if offset >= 0.0:                          # parallel, on or outside the edge line
                return ()
        elif rate < 0.0:
            t_in = max(t_in, -offset / rate)
        else:
            t_out = min(t_out, -offset / rate)
    if not t_in < t_out:
        return ()
    return (t_in, t_out)


def region_geometry(regions: Sequence[Any]) -> list[tuple[str, tuple[Any, ...]]] | None:
    """Each terrain region's shape as ("circle", (cx, cy, r)) or ("polygon", (points, normals)),
    or None when a shape is of a kind with no exact breakpoints here (then use the fallback)."""
    from navfw.scene.shapes import Circle, Polygon

    out: list[tuple[str, tuple[Any, ...]]] = []
    for region in regions:
        shape = region.shape
        if type(shape).signed_distance is Circle.signed_distance:
            out.append(("circle", (shape.cx, shape.cy, shape.radius)))
        elif type(shape).signed_distance is Polygon.signed_distance:
            _, normals, _ = shape.edges
            out.append(("polygon", (shape.points.tolist(), normals.tolist())))
        else:
            return None
    return out


def scene_breakpoints(geometry: Sequence[tuple[str, tuple[Any, ...]]], a: Sequence[float],
                      b: Sequence[float]) -> list[float]:
    """0, 1 and every region entry/exit strictly between them, sorted."""
    ax, ay = a[0], a[1]
    dx, dy = b[0] - ax, b[1] - ay
    ts = [0.0, 1.0]
    lox, hix, loy, hiy = min(ax, b[0]), max(ax, b[0]), min(ay, b[1]), max(ay, b[1])
    for kind, shape in geometry:
        if kind == "circle":
            cx, cy, r = shape
            if cx + r < lox or cx - r > hix or cy + r < loy or cy - r > hiy:
                continue              # bounding boxes apart: no crossing (as the kernel skips it)
            found = circle_breakpoints(shape[0], shape[1], shape[2], ax, ay, dx, dy)
        else:
            found = polygon_breakpoints(shape[0], shape[1], ax, ay, dx, dy)
        ts.extend(t for t in found if 0.0 < t < 1.0)
    ts.sort()
    return ts


def scene_segment_cost(geometry: Sequence[tuple[str, tuple[Any, ...]]],
                       point_costs: Callable[[np.ndarray], Any],
                       a: Sequence[float], b: Sequence[float]) -> float:
    """Exact integral along a->b of the region terrain described by `geometry`
    (`region_geometry`), each piece between breakpoints costed at its midpoint by
    `point_costs` (the world's `terrain_costs` of (N, 2) points)."""
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if length == 0.0:
        return 0.0
    ts = scene_breakpoints(geometry, a, b)
    pieces = [(t0, t1) for t0, t1 in zip(ts[:-1], ts[1:]) if t1 > t0]
    ax, ay = a[0], a[1]
    dx, dy = b[0] - ax, b[1] - ay
    mids = np.array([(ax + dx * ((t0 + t1) * 0.5), ay + dy * ((t0 + t1) * 0.5)) for t0, t1 in pieces])
    costs = np.asarray(point_costs(mids), dtype=float).tolist()
    total = 0.0
    for (t0, t1), c in zip(pieces, costs):
        total += (t1 - t0) * c
    return total * length


def path_terrain_cost(segment_cost: Callable[[Any, Any], float], points: Any) -> float:
    """Sum of `segment_cost(a, b)` over a polyline's segments, left to right."""
    p = np.asarray(points, dtype=float).reshape(-1, 2).tolist()
    total = 0.0
    for a, b in zip(p[:-1], p[1:]):
        total += segment_cost(tuple(a), tuple(b))
    return total
