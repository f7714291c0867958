"""Compiled (numba) terrain integral of one segment, for the OMPL terrain objective's motionCost.

The exact line integral of navfw.terrain_integral (the readable reference), step for step:
grid cost layers by the shared cell walk (navfw.grid.cellwalk_kernel), region scenes by the
regions' entry/exit breakpoints with each piece costed at its midpoint. OMPL calls motionCost
about 200 times per RRT* iteration; in Python that made a terrain run several times slower
than the same iterations on path length.

Two ways to cost a point (`mode`, `point_cost`; the scene integral costs its pieces' midpoints so):

- MODE_SCENE (FCL scene worlds): the raster is `PlainTerrain`'s cell mask (the one cost of a
  cell whose closed square lies inside or outside every region, NaN for cells near a border).
  NaN cells and points off the raster ask the regions exactly, with the very arithmetic of
  `worlds.shapes` (`Circle.signed_distance`: hypot(p - c) - r < 0; `Polygon.signed_distance`
  < 0: every outward offset (p - v_m) . n_m is < 0), taking the largest cost of the regions the
  point is strictly inside, at least 1.
- MODE_GRID (grid worlds): the raster is the cost layer; the cell is
  floor((p - min) / size + 1e-9), clipped into the grid, as `OccupancyGrid.cells_of` and
  `GridWorld.terrain_costs` compute it.

Everything is packed into one float64 array (`pack`), because numba's per-call dispatch costs
about 0.1 us per array argument and motionCost is called hundreds of thousands of times:

    [mode, xmin, ymin, size, nx, ny, R, geom_at, raster_at, 0,
     R region rows (kind, cost, first geom row, geom row count),
     geom rows of 4: (cx, cy, radius, 0) for a circle, (vx, vy, nx, ny) - a vertex and the unit
     outward normal of the edge leaving it - for a convex polygon,
     the raster, ny x nx, row-major]
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.cellwalk_kernel import walk_integral
from navfw.grid.jit import cache_enabled, import_numba
from navfw.terrain_integral import CELL_SHIFT   # OccupancyGrid.cells_of's rounding

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, error_model="numpy")

MODE_SCENE = 0
MODE_GRID = 1
KIND_CIRCLE = 0
KIND_POLYGON = 1
HEADER = 10
_NO_BLOCKED = np.zeros(0, dtype=np.bool_)


def pack(mode: int, raster: np.ndarray, xmin: float, ymin: float, size: float,
         regions: np.ndarray, geom: np.ndarray) -> np.ndarray:
    """The one float64 array the kernels read (layout in the module docstring)."""
    raster = np.asarray(raster, dtype=np.float64)
    regions = np.asarray(regions, dtype=np.float64).reshape(-1, 4)
    geom = np.asarray(geom, dtype=np.float64).reshape(-1, 4)
    ny, nx = raster.shape
    geom_at = HEADER + regions.size
    raster_at = geom_at + geom.size
    header = [mode, xmin, ymin, size, nx, ny, len(regions), geom_at, raster_at, 0.0]
    return np.concatenate((np.array(header, dtype=np.float64), regions.ravel(), geom.ravel(),
                           raster.ravel()))


def direct_entry(kernel, *example):
    """`kernel`'s compiled entry for the argument types of `example` (numba's C wrapper of
    that one overload, which unboxes the arguments itself): calling it skips the dispatcher's
    typing of every argument, 0.5 of the 1.1 us a terrain call costs from Python. Loads (or
    compiles) the overload; the dispatcher itself where numba offers no such entry."""
    kernel(*example)
    try:
        return kernel.overloads[tuple(numba.typeof(value) for value in example)].entry_point
    except (AttributeError, KeyError):      # numba's JIT off, or a numba without this entry
        return kernel


@numba.njit(**_JIT)
def region_cost(x: float, y: float, terrain: np.ndarray) -> float:
    """The terrain cost at (x, y) from the region shapes: max(1, costs of the regions holding it)."""
    cost = 1.0
    geom_at = int(terrain[7])
    for r in range(int(terrain[6])):
        row = HEADER + 4 * r
        kind = int(terrain[row])
        g = geom_at + 4 * int(terrain[row + 2])
        if kind == KIND_CIRCLE:
            inside = math.hypot(x - terrain[g], y - terrain[g + 1]) - terrain[g + 2] < 0.0
        else:
            inside = True
            for m in range(int(terrain[row + 3])):
                v = g + 4 * m
                if (x - terrain[v]) * terrain[v + 2] + (y - terrain[v + 1]) * terrain[v + 3] >= 0.0:
                    inside = False
                    break
        if inside and terrain[row + 1] > cost:
            cost = terrain[row + 1]
    return cost


@numba.njit(**_JIT)
def point_cost(x: float, y: float, terrain: np.ndarray) -> float:
    """The terrain cost at (x, y) as the world's `terrain_costs` gives it (see the module doc)."""
    xmin, ymin, size = terrain[1], terrain[2], terrain[3]
    nx, ny, raster_at = int(terrain[4]), int(terrain[5]), int(terrain[8])
    if int(terrain[0]) == MODE_GRID:
        ix = min(max(int(math.floor((x - xmin) / size + CELL_SHIFT)), 0), nx - 1)
        iy = min(max(int(math.floor((y - ymin) / size + CELL_SHIFT)), 0), ny - 1)
        return terrain[raster_at + iy * nx + ix]
    qx = (x - xmin) / size
    qy = (y - ymin) / size
    if qx >= 0.0 and qy >= 0.0 and qx < nx and qy < ny:   # int() is floor for q >= 0
        known = terrain[raster_at + int(qy) * nx + int(qx)]
        if known == known:                                # not NaN: the cell's one cost
            return known
    return region_cost(x, y, terrain)


@numba.njit(**_JIT)
def _circle_breakpoints(cx, cy, radius, ax, ay, dx, dy, out, count):
    """navfw.terrain_integral.circle_breakpoints, appending the roots in (0, 1) to `out`."""
    fx = ax - cx
    fy = ay - cy
    qa = dx * dx + dy * dy
    qb = 2.0 * (fx * dx + fy * dy)
    qc = fx * fx + fy * fy - radius * radius
    disc = qb * qb - 4.0 * qa * qc
    if disc <= 0.0:
        return count
    root = math.sqrt(disc)
    t = (-qb - root) / (2.0 * qa)
    if 0.0 < t < 1.0:
        out[count] = t
        count += 1
    t = (-qb + root) / (2.0 * qa)
    if 0.0 < t < 1.0:
        out[count] = t
        count += 1
    return count


@numba.njit(**_JIT)
def _polygon_breakpoints(terrain, g, edges, ax, ay, dx, dy, out, count):
    """navfw.terrain_integral.polygon_breakpoints (Cyrus-Beck), appending to `out`."""
    t_in = -math.inf
    t_out = math.inf
    for m in range(edges):
        v = g + 4 * m
        offset = (ax - terrain[v]) * terrain[v + 2] + (ay - terrain[v + 1]) * terrain[v + 3]
        rate = dx * terrain[v + 2] + dy * terrain[v + 3]
        if rate == 0.0:
            if offset >= 0.0:
                return count
        elif rate < 0.0:
            t_in = max(t_in, -offset / rate)
        else:
            t_out = min(t_out, -offset / rate)
    if not t_in < t_out:
        return count
    if 0.0 < t_in < 1.0:
        out[count] = t_in
        count += 1
    if 0.0 < t_out < 1.0:
        out[count] = t_out
        count += 1
    return count


@numba.njit(**_JIT)
def segment_cost(ax: float, ay: float, bx: float, by: float, length: float,
                 terrain: np.ndarray) -> float:
    """The exact integral of the terrain cost along a->b; `length` is math.hypot(b - a)
    (Python's, which rounds differently from the C library's in the last bit).

    MODE_GRID: the shared cell walk (navfw.grid.cellwalk_kernel) in `cells_of` coordinates.
    MODE_SCENE: navfw.terrain_integral.scene_segment_cost: the regions' entries and exits,
    sorted, each piece costed at its midpoint (the raster when it knows the cell, else the
    regions), summed left to right."""
    if length == 0.0:
        return 0.0
    xmin, ymin, size = terrain[1], terrain[2], terrain[3]
    nx, ny, raster_at = int(terrain[4]), int(terrain[5]), int(terrain[8])
    if int(terrain[0]) == MODE_GRID:
        return walk_integral((ax - xmin) / size + CELL_SHIFT, (ay - ymin) / size + CELL_SHIFT,
                             (bx - xmin) / size + CELL_SHIFT, (by - ymin) / size + CELL_SHIFT,
                             length, terrain, raster_at, nx, ny, _NO_BLOCKED, True)
    dx = bx - ax
    dy = by - ay
    regions = int(terrain[6])
    geom_at = int(terrain[7])
    ts = np.empty(2 * regions + 2)
    ts[0] = 0.0
    count = 1
    lox, hix = min(ax, bx), max(ax, bx)
    loy, hiy = min(ay, by), max(ay, by)
    for r in range(regions):
        row = HEADER + 4 * r
        g = geom_at + 4 * int(terrain[row + 2])
        if int(terrain[row]) == KIND_CIRCLE:
            cx, cy, rad = terrain[g], terrain[g + 1], terrain[g + 2]
            if cx + rad < lox or cx - rad > hix or cy + rad < loy or cy - rad > hiy:
                continue              # bounding boxes apart: no crossing
            count = _circle_breakpoints(cx, cy, rad, ax, ay, dx, dy, ts, count)
        else:
            count = _polygon_breakpoints(terrain, g, int(terrain[row + 3]), ax, ay, dx, dy,
                                         ts, count)
    # every breakpoint lies in (0, 1): sort them in place between 0 and 1 (np.sort would copy,
    # ~0.2 us a call), then close with 1
    for i in range(2, count):
        t = ts[i]
        j = i - 1
        while j >= 1 and ts[j] > t:
            ts[j + 1] = ts[j]
            j -= 1
        ts[j + 1] = t
    ts[count] = 1.0
    count += 1
    total = 0.0
    for i in range(count - 1):
        t0 = ts[i]
        t1 = ts[i + 1]
        if not t1 > t0:
            continue
        tm = (t0 + t1) * 0.5
        x = ax + dx * tm
        y = ay + dy * tm
        qx = (x - xmin) / size
        qy = (y - ymin) / size
        known = math.nan
        if qx >= 0.0 and qy >= 0.0 and qx < nx and qy < ny:
            known = terrain[raster_at + int(qy) * nx + int(qx)]
        if known != known:
            known = region_cost(x, y, terrain)
        total += (t1 - t0) * known
    return total * length


@numba.njit(**_JIT)
def point_costs(points: np.ndarray, terrain: np.ndarray) -> np.ndarray:
    """`point_cost` of each of (N, 2) points (for tests against the world's `terrain_costs`)."""
    out = np.empty(points.shape[0])
    for i in range(points.shape[0]):
        out[i] = point_cost(points[i, 0], points[i, 1], terrain)
    return out
