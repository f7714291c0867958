"""Compiled (numba) twins of the grid worlds' collision queries, for the sampling planners.

Each function has a readable reference it equals (tests/test_speed_collide.py compares them on
random queries):

- `segment_hit`: navfw.grid.world.first_blocked_on_segment (exact Amanatides-Woo cell walk);
- `disc_hit`, `capsule_hit`: navfw.grid.disc_cells.disc_hit / first_capsule_hit (a disc and
  its straight motion against the blocked cells' squares, exact; tests/test_grid_disc_exact.py);
- `polygon_hit`: navfw.grid.footprint_cells.first_polygon_hit (separating axes against cells);
- `polygon_motion_hit`: navfw.interfaces.sampled_motion_contact on a GridWorld (the footprint at
  evenly spaced poses, the reference point inside the bounds at each).

Grids are flat row-major bool arrays (iy * nx + ix). `geo` packs a grid's placement and the
footprint (one array: numba unboxes each array argument for ~0.17 us): [xmin, ymin,
resolution, nx, ny, bounds xmin, xmax, ymin, ymax, K, then the K robot-frame vertices x0, y0, ...;
a footprint of several convex pieces has them one after another and then its piece table,
see pack_geo].
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.jit import cache_enabled, import_numba

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")
_TOUCH = 1e-9     # navfw.grid.footprint_cells.TOUCH
_PI = math.pi


def pack_geo(grid, bounds, vertices=None, pieces=None) -> np.ndarray:
    """`geo` for an OccupancyGrid, the world's Bounds and a footprint's robot-frame vertices;
    for a footprint of several convex pieces, their vertices one after another and `pieces`
    (vertex count, bounding radius, motion step) per piece, appended as [Q, then those three
    per piece] (a convex footprint has no such table)."""
    local = np.zeros((0, 2)) if vertices is None else np.asarray(vertices, dtype=np.float64)
    head = [grid.xmin, grid.ymin, grid.resolution, grid.nx, grid.ny,
            bounds.xmin, bounds.xmax, bounds.ymin, bounds.ymax, len(local)]
    table = [] if not pieces else [len(pieces)] + [float(v) for row in pieces for v in row]
    return np.concatenate((np.array(head, dtype=np.float64), local.ravel(),
                           np.array(table, dtype=np.float64)))


@numba.njit(inline="always")
def _local(geo):
    k = int(geo[9])
    return geo[10:10 + 2 * k].reshape((k, 2))


@numba.njit(inline="always")
def _piece_count(geo):
    """How many convex pieces the footprint's table lists (0: no table, one convex footprint)."""
    o = 10 + 2 * int(geo[9])
    return int(geo[o]) if geo.shape[0] > o else 0


@numba.njit(inline="always")
def _piece(geo, q):
    """(vertex count, bounding radius, motion step) of piece q of the footprint's table."""
    o = 10 + 2 * int(geo[9]) + 1 + 3 * q
    return int(geo[o]), geo[o + 1], geo[o + 2]


@numba.njit(inline="always")
def _boundary_cell(u, du, n, moving_in):
    k = math.floor(u + 0.5)
    if abs(u - k) >= 1e-9:
        return int(math.floor(u))
    if du == 0.0:
        return int(min(max(k, 0), n - 1))
    forward = du > 0
    return int(k) if forward == moving_in else int(k) - 1


@numba.njit(inline="always")
def _blocked(blocked, nx, ny, ix, iy):
    return ix < 0 or iy < 0 or ix >= nx or iy >= ny or blocked[iy * nx + ix]


# Explicit signatures: compiled (or loaded from the cache) at import, and integer arguments
# convert instead of compiling another version.
_B, _G, _U = "boolean[::1]", "float64[::1]", "uint8[::1]"


@numba.njit(inline="always")
def _walk_start(geo, ax, ay, bx, by):
    """The Amanatides-Woo walk's state for a -> b in cell units: (ix, iy, end_x, end_y, step_x,
    step_y, t_max_x, t_max_y, t_dx, t_dy, steps)."""
    xmin, ymin, res = geo[0], geo[1], geo[2]
    nx, ny = int(geo[3]), int(geo[4])
    ax, ay = (ax - xmin) / res, (ay - ymin) / res
    bx, by = (bx - xmin) / res, (by - ymin) / res
    dx, dy = bx - ax, by - ay
    ix, iy = _boundary_cell(ax, dx, nx, True), _boundary_cell(ay, dy, ny, True)
    end_x, end_y = _boundary_cell(bx, dx, nx, False), _boundary_cell(by, dy, ny, False)
    step_x = 1 if dx > 0 else -1
    step_y = 1 if dy > 0 else -1
    t_max_x = ((ix + (1 if step_x > 0 else 0)) - ax) / dx if dx != 0 else math.inf
    t_max_y = ((iy + (1 if step_y > 0 else 0)) - ay) / dy if dy != 0 else math.inf
    t_dx = abs(1.0 / dx) if dx != 0 else math.inf
    t_dy = abs(1.0 / dy) if dy != 0 else math.inf
    steps = abs(end_x - ix) + abs(end_y - iy) + 2
    return ix, iy, end_x, end_y, step_x, step_y, t_max_x, t_max_y, t_dx, t_dy, steps


@numba.njit(inline="always")
def _walk_step(ix, iy, step_x, step_y, t_max_x, t_max_y, t_dx, t_dy):
    """One step of the walk into the next cell: (t entering it, ix, iy, t_max_x, t_max_y); a
    corner crossing steps diagonally."""
    if math.isfinite(t_max_x) and abs(t_max_x - t_max_y) <= 1e-9 * max(1.0, t_max_x):
        return t_max_x, ix + step_x, iy + step_y, t_max_x + t_dx, t_max_y + t_dy
    if t_max_x < t_max_y:
        return t_max_x, ix + step_x, iy, t_max_x + t_dx, t_max_y
    return t_max_y, ix, iy + step_y, t_max_x, t_max_y + t_dy


@numba.njit(f"Tuple((float64, int64, int64))({_B}, {_G}, float64, float64, float64, float64)", **_JIT)
def segment_hit(blocked, geo, ax, ay, bx, by):
    """first_blocked_on_segment: (t, ix, iy) of the first blocked cell a->b enters, t < 0: none."""
    nx, ny = int(geo[3]), int(geo[4])
    ix, iy, end_x, end_y, step_x, step_y, t_max_x, t_max_y, t_dx, t_dy, steps = \
        _walk_start(geo, ax, ay, bx, by)
    t = 0.0
    for _ in range(steps + 1):
        if _blocked(blocked, nx, ny, ix, iy):
            return max(0.0, min(1.0, t)), ix, iy
        if ix == end_x and iy == end_y:
            return -1.0, 0, 0
        t, ix, iy, t_max_x, t_max_y = _walk_step(ix, iy, step_x, step_y, t_max_x, t_max_y,
                                                 t_dx, t_dy)
        if t > 1.0 + 1e-9:
            return -1.0, 0, 0
    return -1.0, 0, 0


@numba.njit(f"boolean({_B}, {_G}, float64, float64, float64, float64)", **_JIT)
def segment_free(blocked, geo, ax, ay, bx, by):
    """GridWorld.motion_free for a disc on its grown grid: both ends in the bounds, no cell hit."""
    if not (geo[5] <= ax <= geo[6] and geo[7] <= ay <= geo[8]):
        return False
    if not (geo[5] <= bx <= geo[6] and geo[7] <= by <= geo[8]):
        return False
    return segment_hit(blocked, geo, ax, ay, bx, by)[0] < 0.0


@numba.njit(inline="always")
def _window(origin, res, n, lo, hi):
    """navfw.grid.disc_cells.window: (first, last) cell along one axis, one spare each side."""
    first = int(math.floor((lo - origin) / res)) - 1
    last = int(math.floor((hi - origin) / res)) + 1
    return max(first, 0), min(last, n - 1)


@numba.njit(inline="always")
def _clamped_cell(geo, x, y):
    """OccupancyGrid.clamped_cell_of as a flat index."""
    nx, ny = int(geo[3]), int(geo[4])
    ix = int(math.floor((x - geo[0]) / geo[2] + 1e-9))
    iy = int(math.floor((y - geo[1]) / geo[2] + 1e-9))
    ix = 0 if ix < 0 else (nx - 1 if ix >= nx else ix)
    iy = 0 if iy < 0 else (ny - 1 if iy >= ny else iy)
    return iy * nx + ix


@numba.njit(inline="always")
def _disc_cells(blocked, geo, r, x, y):
    """navfw.grid.disc_cells.disc_hit: the flat index of the first blocked cell (row-major)
    the disc overlaps, -1 free; radius 0 the clamped cell's lookup."""
    if r <= 0.0:
        k = _clamped_cell(geo, x, y)
        return k if blocked[k] else -1
    xmin, ymin, res = geo[0], geo[1], geo[2]
    nx, ny = int(geo[3]), int(geo[4])
    r2 = r * r
    lo_y, hi_y = _window(ymin, res, ny, y - r, y + r)
    lo_x, hi_x = _window(xmin, res, nx, x - r, x + r)
    for iy in range(lo_y, hi_y + 1):
        y0 = ymin + iy * res
        gy = max(y0 - y, 0.0, y - (y0 + res))
        for ix in range(lo_x, hi_x + 1):
            if not blocked[iy * nx + ix]:
                continue
            x0 = xmin + ix * res
            gx = max(x0 - x, 0.0, x - (x0 + res))
            if gx * gx + gy * gy < r2:
                return iy * nx + ix
    return -1


@numba.njit(f"int64({_B}, {_G}, float64, float64, float64)", **_JIT)
def disc_hit(blocked, geo, r, x, y):
    """GridWorld.collision for a disc: -2 outside the bounds, the flat index of the first
    blocked cell it overlaps, or -1 when free."""
    if not (geo[5] <= x <= geo[6] and geo[7] <= y <= geo[8]):
        return -2
    return _disc_cells(blocked, geo, r, x, y)


@numba.njit(inline="always")
def _slab(a, d, lo, hi, enter, leave):
    """One axis of `_box_entry`: (enter, leave) narrowed to the t where lo < a + t d < hi
    (enter >= leave: nowhere)."""
    if d == 0.0:
        return (enter, leave) if lo < a < hi else (1.0, 0.0)
    t0, t1 = (lo - a) / d, (hi - a) / d
    if t0 > t1:
        t0, t1 = t1, t0
    return max(enter, t0), min(leave, t1)


@numba.njit(inline="always")
def _box_entry(ax, ay, dx, dy, x0, x1, y0, y1):
    """navfw.grid.disc_cells._box_entry."""
    enter, leave = _slab(ax, dx, x0, x1, 0.0, 1.0)
    enter, leave = _slab(ay, dy, y0, y1, enter, leave)
    return enter if enter < leave else -1.0


@numba.njit(inline="always")
def _circle_entry(fx, fy, dx, dy, r2):
    """navfw.grid.disc_cells._circle_entry."""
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


@numba.njit(inline="always")
def _earlier(t, best):
    return t >= 0.0 and (best < 0.0 or t < best)


@numba.njit(inline="always")
def _capsule_entry(ax, ay, bx, by, r, x0, y0, x1, y1):
    """navfw.grid.disc_cells.capsule_entry."""
    dx, dy = bx - ax, by - ay
    r2 = r * r
    best = _box_entry(ax, ay, dx, dy, x0 - r, x1 + r, y0, y1)
    t = _box_entry(ax, ay, dx, dy, x0, x1, y0 - r, y1 + r)
    best = t if _earlier(t, best) else best
    t = _circle_entry(ax - x0, ay - y0, dx, dy, r2)
    best = t if _earlier(t, best) else best
    t = _circle_entry(ax - x1, ay - y0, dx, dy, r2)
    best = t if _earlier(t, best) else best
    t = _circle_entry(ax - x0, ay - y1, dx, dy, r2)
    best = t if _earlier(t, best) else best
    t = _circle_entry(ax - x1, ay - y1, dx, dy, r2)
    return t if _earlier(t, best) else best


@numba.njit(inline="always")
def _capsule_cells(blocked, codes, geo, r, ax, ay, bx, by):
    """navfw.grid.disc_cells.first_capsule_hit for r > 0: (t, flat index) or (-1, -1). The walk
    visits the cells the segment crosses; where `codes` does not call a cell certainly free,
    the blocked squares within reach of it are tested exactly. It stops once it enters cells
    after the earliest contact found (a later cell's squares cannot be entered earlier)."""
    start = _disc_cells(blocked, geo, r, ax, ay)
    if start >= 0:
        return 0.0, start
    xmin, ymin, res = geo[0], geo[1], geo[2]
    nx, ny = int(geo[3]), int(geo[4])
    reach = int(math.floor(r / res + 1e-6)) + 1
    ix, iy, end_x, end_y, step_x, step_y, t_max_x, t_max_y, t_dx, t_dy, steps = \
        _walk_start(geo, ax, ay, bx, by)
    best_t, best_k = -1.0, -1
    t = 0.0
    for _ in range(steps + 1):
        if best_k >= 0 and t > best_t:
            break
        if 0 <= ix < nx and 0 <= iy < ny and codes[iy * nx + ix] != 0:
            for jy in range(max(iy - reach, 0), min(iy + reach, ny - 1) + 1):
                y0 = ymin + jy * res
                for jx in range(max(ix - reach, 0), min(ix + reach, nx - 1) + 1):
                    k = jy * nx + jx
                    if not blocked[k]:
                        continue
                    x0 = xmin + jx * res
                    te = _capsule_entry(ax, ay, bx, by, r, x0, y0, x0 + res, y0 + res)
                    if te >= 0.0 and (best_k < 0 or te < best_t or (te == best_t and k < best_k)):
                        best_t, best_k = te, k
        if ix == end_x and iy == end_y:
            break
        t, ix, iy, t_max_x, t_max_y = _walk_step(ix, iy, step_x, step_y, t_max_x, t_max_y,
                                                 t_dx, t_dy)
        if t > 1.0 + 1e-9:
            break
    if best_k >= 0:
        return best_t, best_k
    end = _disc_cells(blocked, geo, r, bx, by)
    return (1.0, end) if end >= 0 else (-1.0, -1)


@numba.njit(f"Tuple((float64, int64))({_B}, {_U}, {_G}, float64, float64, float64, float64, float64)",
            **_JIT)
def capsule_hit(blocked, codes, geo, r, ax, ay, bx, by):
    """GridWorld.motion_contact for a disc (ends inside the bounds): (t of the first contact, flat
    index of the cell), t < 0 when free; radius 0 the exact cell walk of `segment_hit`."""
    if r <= 0.0:
        t, ix, iy = segment_hit(blocked, geo, ax, ay, bx, by)
        return (t, iy * int(geo[3]) + ix) if t >= 0.0 else (-1.0, -1)
    return _capsule_cells(blocked, codes, geo, r, ax, ay, bx, by)


@numba.njit(f"boolean({_B}, {_U}, {_G}, float64, float64, float64, float64, float64)", **_JIT)
def capsule_free(blocked, codes, geo, r, ax, ay, bx, by):
    """GridWorld.motion_free for a disc: both ends in the bounds and no contact on the way."""
    if not (geo[5] <= ax <= geo[6] and geo[7] <= ay <= geo[8]):
        return False
    if not (geo[5] <= bx <= geo[6] and geo[7] <= by <= geo[8]):
        return False
    return capsule_hit(blocked, codes, geo, r, ax, ay, bx, by)[0] < 0.0


@numba.njit(f"Tuple((int64, int64))({_B}, {_U}, {_G}, float64, float64[:, ::1])", **_JIT)
def path_capsule_hit(blocked, codes, geo, r, points):
    """A driven path of points against the cells: (index of the first point that is outside the
    bounds, or whose segment from the previous point collides, -2 or the cell's flat index);
    (-1, -1) when the whole path is free. Point 0 by the pose test alone."""
    for i in range(points.shape[0]):
        x, y = points[i, 0], points[i, 1]
        if not (geo[5] <= x <= geo[6] and geo[7] <= y <= geo[8]):
            return i, -2
        if i == 0:
            k = _disc_cells(blocked, geo, r, x, y)
        else:
            k = capsule_hit(blocked, codes, geo, r, points[i - 1, 0], points[i - 1, 1], x, y)[1]
        if k >= 0:
            return i, k
    return -1, -1


@numba.njit(inline="always")
def _place(local, x, y, theta, out):
    """Footprint.at: world vertices of the robot-frame `local` at (x, y, theta)."""
    if theta == 0.0:
        c, s = 1.0, 0.0
    else:
        c, s = math.cos(theta), math.sin(theta)
    for k in range(local.shape[0]):
        vx, vy = local[k, 0], local[k, 1]
        out[k, 0] = x + c * vx - s * vy
        out[k, 1] = y + s * vx + c * vy


@numba.njit(**_JIT)
def _polygon_cells(blocked, geo, v):
    """first_polygon_hit on placed vertices v: flat index of the first overlapped blocked
    cell in row-major order, or -1."""
    xmin, ymin, res = geo[0], geo[1], geo[2]
    nx, ny = int(geo[3]), int(geo[4])
    k = v.shape[0]
    vxmin, vxmax, vymin, vymax = v[0, 0], v[0, 0], v[0, 1], v[0, 1]
    for i in range(1, k):
        vxmin = min(vxmin, v[i, 0])
        vxmax = max(vxmax, v[i, 0])
        vymin = min(vymin, v[i, 1])
        vymax = max(vymax, v[i, 1])
    lo_x = int(math.floor((vxmin - xmin) / res))
    hi_x = int(math.floor((vxmax - xmin) / res))
    lo_y = int(math.floor((vymin - ymin) / res))
    hi_y = int(math.floor((vymax - ymin) / res))
    for iy in range(max(lo_y, 0), min(hi_y, ny - 1) + 1):
        y0 = ymin + iy * res
        if not (vymax > y0 + _TOUCH and vymin < y0 + res - _TOUCH):
            continue
        for ix in range(max(lo_x, 0), min(hi_x, nx - 1) + 1):
            if not blocked[iy * nx + ix]:
                continue
            x0 = xmin + ix * res
            if not (vxmax > x0 + _TOUCH and vxmin < x0 + res - _TOUCH):
                continue
            overlap = True
            for e in range(k):
                f = e + 1 if e + 1 < k else 0
                ex, ey = v[f, 0] - v[e, 0], v[f, 1] - v[e, 1]
                length = math.hypot(ex, ey)
                if length == 0.0:
                    continue
                nxe, nye = ey / length, -ex / length
                pmin, pmax = math.inf, -math.inf
                for q in range(k):
                    p = v[q, 0] * nxe + v[q, 1] * nye
                    pmin = min(pmin, p)
                    pmax = max(pmax, p)
                c0 = x0 * nxe + y0 * nye
                cmin = c0 + res * (min(nxe, 0.0) + min(nye, 0.0))
                cmax = c0 + res * (max(nxe, 0.0) + max(nye, 0.0))
                if not (cmax > pmin + _TOUCH and cmin < pmax - _TOUCH):
                    overlap = False
                    break
            if overlap:
                return iy * nx + ix
    return -1


@numba.njit(f"int64({_B}, {_G}, float64, float64, float64)", **_JIT)
def polygon_hit(blocked, geo, x, y, theta):
    """GridWorld.collision for a polygon: -2 outside the bounds, the flat index of a blocked
    cell it overlaps, or -1 when free."""
    if not (geo[5] <= x <= geo[6] and geo[7] <= y <= geo[8]):
        return -2
    local = _local(geo)
    v = np.empty((local.shape[0], 2))
    pieces = _piece_count(geo)
    if pieces == 0:
        _place(local, x, y, theta, v)
        return _polygon_cells(blocked, geo, v)
    row = 0
    for q in range(pieces):         # a non-convex footprint: the first piece that hits
        n = _piece(geo, q)[0]
        part, placed = local[row:row + n], v[row:row + n]
        _place(part, x, y, theta, placed)
        hit = _polygon_cells(blocked, geo, placed)
        if hit >= 0:
            return hit
        row += n
    return -1


@numba.njit(inline="always")
def _wrap(theta):
    """navfw.pose.wrap_angle."""
    wrapped = np.fmod(theta + _PI, 2.0 * _PI)
    if wrapped < 0.0:
        wrapped += 2.0 * _PI
    result = wrapped - _PI
    return -_PI if result >= _PI else result


@numba.njit(inline="always")
def _sampled_hit(blocked, geo, local, v, reach, step, ax, ay, at, bx, by, bt, headings):
    """polygon_motion_hit of one convex footprint (robot-frame `local`, work array v)."""
    turn = abs(_wrap(bt - at)) if headings == 3 else 0.0
    travel = math.sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay)) + turn * reach
    n = max(1, int(math.ceil(travel / max(step, 1e-9))))
    delta = _wrap(bt - at) if headings == 3 else 0.0
    for k in range(n + 1):
        t = k / n
        x = ax + (bx - ax) * t
        y = ay + (by - ay) * t
        if headings == 3:
            theta = at + delta * t
        elif headings == 1:
            theta = at
        elif headings == 2:
            theta = bt
        else:
            theta = 0.0
        if not (geo[5] <= x <= geo[6] and geo[7] <= y <= geo[8]):
            return t, -2
        _place(local, x, y, theta, v)
        hit = _polygon_cells(blocked, geo, v)
        if hit >= 0:
            return t, hit
    return -1.0, -1


@numba.njit(f"Tuple((float64, int64))({_B}, {_G}, {', '.join(['float64'] * 8)}, int64)", **_JIT)
def polygon_motion_hit(blocked, geo, reach, step, ax, ay, at, bx, by, bt, headings):
    """sampled_motion_contact of a polygon on a grid world: (t of the first colliding sample,
    its polygon_hit code), t < 0 when every sample is free. `headings`: 0 neither pose has one
    (heading 0), 1 only a's, 2 only b's, 3 both. A footprint of several convex pieces samples
    each piece as its own footprint (its reach and step from geo's table; `reach` and `step`
    are then unused) and reports the earliest contact, the first piece's on a tie."""
    local = _local(geo)
    v = np.empty((local.shape[0], 2))
    pieces = _piece_count(geo)
    if pieces == 0:
        return _sampled_hit(blocked, geo, local, v, reach, step, ax, ay, at, bx, by, bt,
                            headings)
    best_t, best_code = -1.0, -1
    row = 0
    for q in range(pieces):
        n, own_reach, own_step = _piece(geo, q)
        t, code = _sampled_hit(blocked, geo, local[row:row + n], v[row:row + n], own_reach,
                               own_step, ax, ay, at, bx, by, bt, headings)
        if t >= 0.0 and (best_t < 0.0 or t < best_t):
            best_t, best_code = t, code
        row += n
    return best_t, best_code
