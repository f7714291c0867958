"""The compiled search core of the grid SE(2) planners (`hybrid-astar` and `lattice`).

Why one core: both search (x, y, heading) with motion primitives made of Dubins-style segments
(steer -1/0/+1 at the turning radius, signed length); Hybrid-A* applies three (or six) one-cell
primitives from a node's continuous pose, the lattice applies per-heading multi-cell primitives
that join lattice poses. States are keyed by (cell, heading bin) in an open-addressing hash
table (a dense table of 1,500^2 x 72 keys would take gigabytes); g, the continuous pose, the
parent and the primitive are kept per node; the open list is a lazy binary heap.

Collision: a pose is free when none of the cells in its heading bin's mask, placed at the
pose's cell, is blocked (masks from navfw.se2.cells as row runs, tested by row prefix sums, or
the one cell (0, 0) on a grid already grown for a disc); a pose whose cell is farther from
every blocked cell than the mask reaches is free at once. Where a mask refuses a polygon pose,
the world's own exact test decides when the model carries one (checked_pose_free); a
primitive from its nominal heading is first tested whole against its swept mask
(navfw.se2.swept), and sub-step by sub-step only when that is not certainly free. Primitives and the analytic shot are
checked at sub-steps of at most `step` metres; the masks carry the slack for poses between
sub-steps.

Heuristic: max(holonomic-with-obstacles distance from a 2-D Dijkstra from the goal on a
coarser grid, Dubins / Reeds-Shepp obstacle-free distance) as in Dolgov et al. and nav2's Smac;
the curve distance (2-4 us a call) is evaluated only within `window` metres of the goal, where
it can exceed the holonomic one by much (further out, the Euclidean distance stands in: the
maximum stays admissible).
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.jit import cache_enabled, import_numba
from navfw.scene import shape_kernel
from navfw.se2 import curves
from navfw.compile_clock import planning_clock_ns

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")

SOLVED, NO_PATH, BUDGET, FULL = 0, 1, 2, 3
SPACE_DUBINS, SPACE_REEDS_SHEPP = 0, 1
SQRT2 = math.sqrt(2.0)
TWO_PI = 2.0 * math.pi
#: How far (radians) a node's heading may be from a primitive's nominal start heading for its
#: swept mask (navfw.se2.swept) to apply. Why not ~0: a start typed as 1.5708 or 3.14 (not
#: exactly pi/2, pi) puts every lattice node that far off, and without swept masks the
#: lattice checked every sub-step (the trust suite's `across`: 5.2 million, 13.5 s).
SWEPT_HEADING_TOLERANCE = 2e-3


# ------------------------------------------------------------------------ holonomic heuristic

@numba.njit(**_JIT)
def dijkstra_from(blocked, gx, gy, res):
    """Distances in metres from cell (gx, gy) over free cells of `blocked` (8-connected,
    diagonals sqrt2, no corner cutting past two blocked sides); inf where unreachable."""
    ny, nx = blocked.shape
    dist = np.full((ny, nx), np.inf)
    heap_d = np.empty(8 * nx * ny // 4 + 64)
    heap_c = np.empty(8 * nx * ny // 4 + 64, dtype=np.int64)
    size = 0
    if blocked[gy, gx]:
        return dist
    dist[gy, gx] = 0.0
    heap_d[0], heap_c[0], size = 0.0, gy * nx + gx, 1
    ddx = np.array([1, -1, 0, 0, 1, 1, -1, -1])
    ddy = np.array([0, 0, 1, -1, 1, -1, 1, -1])
    while size > 0:
        d, c = heap_d[0], heap_c[0]
        size -= 1
        _heap_refill_root(heap_d, heap_c, size)
        cy, cx = c // nx, c % nx
        if d > dist[cy, cx]:
            continue
        for k in range(8):
            x, y = cx + ddx[k], cy + ddy[k]
            if x < 0 or y < 0 or x >= nx or y >= ny or blocked[y, x]:
                continue
            if k >= 4 and (blocked[cy, x] and blocked[y, cx]):
                continue
            nd = d + (res if k < 4 else res * SQRT2)
            if nd < dist[y, x]:
                dist[y, x] = nd
                if size >= heap_d.shape[0]:
                    heap_d = np.concatenate((heap_d, np.empty(heap_d.shape[0])))
                    heap_c = np.concatenate((heap_c, np.empty(heap_c.shape[0], dtype=np.int64)))
                _heap_push(heap_d, heap_c, size, nd, y * nx + x)
                size += 1
    return dist


# ------------------------------------------------------------------------------ clearance

@numba.njit(**_JIT)
def row_prefix_sums(blocked):
    """rowsum[y, x]: how many cells of row y left of column x are blocked ((ny, nx + 1) int32)."""
    ny, nx = blocked.shape
    out = np.zeros((ny, nx + 1), dtype=np.int32)
    for y in range(ny):
        for x in range(nx):
            out[y, x + 1] = out[y, x] + (1 if blocked[y, x] else 0)
    return out


@numba.njit(**_JIT)
def chebyshev_clearance(blocked):
    """clear[iy, ix]: the Chebyshev distance in cells from each cell to the nearest blocked
    cell or to the outside of the grid (0 on a blocked cell); two exact chessboard passes."""
    ny, nx = blocked.shape
    d = np.empty((ny, nx), dtype=np.int32)
    for y in range(ny):
        for x in range(nx):
            d[y, x] = 0 if blocked[y, x] else min(min(x + 1, y + 1), min(nx - x, ny - y))
    for y in range(ny):
        for x in range(nx):
            v = d[y, x]
            if v == 0:
                continue
            if x > 0:
                v = min(v, d[y, x - 1] + 1)
            if y > 0:
                v = min(v, d[y - 1, x] + 1)
                if x > 0:
                    v = min(v, d[y - 1, x - 1] + 1)
                if x < nx - 1:
                    v = min(v, d[y - 1, x + 1] + 1)
            d[y, x] = v
    for y in range(ny - 1, -1, -1):
        for x in range(nx - 1, -1, -1):
            v = d[y, x]
            if v == 0:
                continue
            if x < nx - 1:
                v = min(v, d[y, x + 1] + 1)
            if y < ny - 1:
                v = min(v, d[y + 1, x] + 1)
                if x < nx - 1:
                    v = min(v, d[y + 1, x + 1] + 1)
                if x > 0:
                    v = min(v, d[y + 1, x - 1] + 1)
            d[y, x] = v
    return d


# ------------------------------------------------------------------------------ the search

@numba.njit(inline="always")
def _fine_bin(th, fine):
    b = int(math.floor(th / TWO_PI * fine + 0.5)) % fine
    return b + fine if b < 0 else b


@numba.njit(inline="always")
def _probe(x, y, th, xmin, ymin, key_res, knx, key_bins, key_of_fine, fine, keys, mask):
    """The closed-set key of pose (x, y, th) and its open-addressing slot in `keys` (the key's
    own slot when present, else the empty one where it would go)."""
    ix = int(math.floor((x - xmin) / key_res))
    iy = int(math.floor((y - ymin) / key_res))
    key = (iy * knx + ix) * key_bins + key_of_fine[_fine_bin(th, fine)]
    hsh = (key * 2654435761) & mask
    while keys[hsh] != -1 and keys[hsh] != key:
        hsh = (hsh + 1) & mask
    return key, hsh


@numba.njit(inline="always")
def _heap_refill_root(heap_f, heap_n, size):
    """After the root was taken (the heap now holds `size` entries): the last entry, at index
    `size`, sifted down from the root."""
    lf, ln = heap_f[size], heap_n[size]
    i = 0
    while True:
        ch = 2 * i + 1
        if ch >= size:
            break
        if ch + 1 < size and heap_f[ch + 1] < heap_f[ch]:
            ch += 1
        if heap_f[ch] >= lf:
            break
        heap_f[i], heap_n[i] = heap_f[ch], heap_n[ch]
        i = ch
    heap_f[i], heap_n[i] = lf, ln


@numba.njit(inline="always")
def _heap_push(heap_f, heap_n, size, fv, m):
    """Push node m with priority fv onto the binary min-heap of `size` entries."""
    j = size
    while j > 0:
        q = (j - 1) >> 1
        if heap_f[q] <= fv:
            break
        heap_f[j], heap_n[j] = heap_f[q], heap_n[q]
        j = q
    heap_f[j], heap_n[j] = fv, m


@numba.njit(inline="always")
def _runs_free(ix, iy, runs, first, last, rowsum, nx, ny):
    """Whether runs[first:last] (dy, dx0, dx1) placed at cell (ix, iy) lie inside the grid and
    hold no blocked cell: one pair of row prefix sums per run."""
    for k in range(first, last):
        cy = iy + runs[k, 0]
        x0 = ix + runs[k, 1]
        x1 = ix + runs[k, 2]
        if cy < 0 or cy >= ny or x0 < 0 or x1 >= nx:
            return False
        if rowsum[cy, x1 + 1] != rowsum[cy, x0]:
            return False
    return True


@numba.njit(**_JIT)
def pose_free(x, y, th, blocked, rowsum, clear, far, xmin, ymin, res, runs, mask_start,
              mask_of_fine, fine):
    """Whether the footprint at pose (x, y, th) overlaps no blocked cell (outside = blocked).

    The heading bin's mask is a list of row runs (dy, dx0, dx1): cells (ix + dx0 .. ix + dx1,
    iy + dy); `rowsum[y, x]` counts the blocked cells of row y left of x, so a run is free when
    its two prefix sums are equal (one test per mask row instead of one per cell).
    `clear[iy, ix]` is the Chebyshev distance (cells) from the cell to the nearest blocked or
    outside cell, `far` the largest Chebyshev norm of any mask cell: where clear > far no mask
    cell can be blocked, so the pose is free without reading its mask. Both are exact."""
    ny, nx = blocked.shape
    ix = int(math.floor((x - xmin) / res))
    iy = int(math.floor((y - ymin) / res))
    if ix < 0 or iy < 0 or ix >= nx or iy >= ny:
        return False
    if clear[iy, ix] > far:
        return True
    m = mask_of_fine[_fine_bin(th, fine)]
    return _runs_free(ix, iy, runs, mask_start[m], mask_start[m + 1], rowsum, nx, ny)


@numba.njit(**_JIT)
def checked_pose_free(x, y, th, blocked, rowsum, clear, far, xmin, ymin, res, runs, mask_start,
                      mask_of_fine, fine, exact_f, exact_i, exact_margin):
    """pose_free, and where its conservative mask refuses the pose, the world's own exact test
    when the model has one (exact_margin >= 0: navfw.scene.shape_kernel.polygon_hit of the
    placed polygon, or of every convex piece of a non-convex one, within exact_margin of an
    obstacle, the reference point inside the world's bounds, all packed in exact_f / exact_i;
    numba caches this function with polygon_hit compiled in, so a change of that packing must
    change this file too). Why: the masks' slack (a cell, the heading bin's
    turn, the sub-step) adds up to about 0.25 m for a 4.2 x 2.4 m car on 0.1 m cells, which
    closes passages a car passes with 0.3 m to spare (the trust suite's aisle-to-aisle)."""
    if pose_free(x, y, th, blocked, rowsum, clear, far, xmin, ymin, res, runs, mask_start,
                 mask_of_fine, fine):
        return True
    if exact_margin < 0.0:
        return False
    if x < exact_f[5] or x > exact_f[6] or y < exact_f[7] or y > exact_f[8]:
        return False
    return shape_kernel.polygon_hit(exact_f, exact_i, x, y, th, exact_margin) < 0


@numba.njit(inline="always")
def _swept_free(x, y, th, p, prim_heading, swept_runs, swept_start, swept_far, blocked, rowsum,
                clear, xmin, ymin, res):
    """Whether primitive p's swept mask (navfw.se2.swept) placed at the node (x, y, th) is
    certainly free: the node's heading must be the primitive's nominal one, every run inside
    the grid and free. False means "check the sub-steps", not "blocked"."""
    if swept_start[p + 1] == swept_start[p]:
        return False
    d = (th - prim_heading[p] + math.pi) % TWO_PI - math.pi
    if abs(d) > SWEPT_HEADING_TOLERANCE:
        return False
    ny, nx = blocked.shape
    ix = int(math.floor((x - xmin) / res))
    iy = int(math.floor((y - ymin) / res))
    if ix < 0 or iy < 0 or ix >= nx or iy >= ny:
        return False
    if clear[iy, ix] > swept_far[p]:
        return True
    return _runs_free(ix, iy, swept_runs, swept_start[p], swept_start[p + 1], rowsum, nx, ny)


@numba.njit(**_JIT)
def _segments_free(x, y, th, steer, lengths, radius, step, blocked, rowsum, clear, far, xmin,
                   ymin, res, runs, mask_start, mask_of_fine, fine, exact_f, exact_i,
                   exact_margin):
    """Check a multi-segment motion (lengths in metres) at sub-steps <= step; returns
    (free, end x, end y, end heading)."""
    for k in range(steer.shape[0]):
        seg = lengths[k]
        if seg == 0.0:
            continue
        n = max(1, int(math.ceil(abs(seg) / step)))
        for j in range(1, n + 1):
            px, py, pt = curves.advance(x, y, th, steer[k], seg * j / n, radius)
            if not checked_pose_free(px, py, pt, blocked, rowsum, clear, far, xmin, ymin, res,
                                     runs, mask_start, mask_of_fine, fine, exact_f, exact_i,
                                     exact_margin):
                return False, x, y, th
        x, y, th = curves.advance(x, y, th, steer[k], seg, radius)
    return True, x, y, th


@numba.njit(**_JIT)
def _nonholonomic(x, y, th, gx, gy, gth, radius, space, free_heading, window):
    d = math.hypot(gx - x, gy - y)
    if free_heading or d > window:
        return d
    rx, ry, rphi = curves.relative(x, y, th, gx, gy, gth, radius)
    if space == SPACE_REEDS_SHEPP:
        return curves.reeds_shepp_distance(rx, ry, rphi) * radius
    return curves.dubins_distance(rx, ry, rphi) * radius


@numba.njit(**_JIT)
def _holonomic(x, y, hol, hxmin, hymin, hres):
    """The coarse Dijkstra distance at (x, y), bilinear between coarse cell centres (no
    plateaus inside a coarse cell); a cell's own value where a neighbour is unreachable."""
    hy, hx = hol.shape
    u = (x - hxmin) / hres - 0.5
    v = (y - hymin) / hres - 0.5
    cx = min(max(int(math.floor(u)), 0), hx - 2)
    cy = min(max(int(math.floor(v)), 0), hy - 2)
    fu = min(max(u - cx, 0.0), 1.0)
    fv = min(max(v - cy, 0.0), 1.0)
    a, b = hol[cy, cx], hol[cy, cx + 1]
    c, d = hol[cy + 1, cx], hol[cy + 1, cx + 1]
    if math.isfinite(a) and math.isfinite(b) and math.isfinite(c) and math.isfinite(d):
        return (a * (1 - fu) + b * fu) * (1 - fv) + (c * (1 - fu) + d * fu) * fv
    ox = min(max(int(math.floor(u + 0.5)), 0), hx - 1)
    oy = min(max(int(math.floor(v + 0.5)), 0), hy - 1)
    return hol[oy, ox]


@numba.njit(**_JIT)
def _heuristic(x, y, th, gx, gy, gth, radius, space, free_heading, window, hol, hxmin, hymin,
               hres):
    h = _holonomic(x, y, hol, hxmin, hymin, hres)
    if not math.isfinite(h):
        return math.inf
    return max(h, _nonholonomic(x, y, th, gx, gy, gth, radius, space, free_heading, window))


@numba.njit(**_JIT)
def _shot_cost(steer, lengths, radius, reverse_penalty, change_penalty, direction):
    """Cost of an analytic shot (lengths in radius units) driven after `direction`."""
    cost = 0.0
    d = direction
    for k in range(steer.shape[0]):
        seg = lengths[k] * radius
        if seg == 0.0:
            continue
        nd = 1 if seg > 0 else -1
        cost += abs(seg) * (reverse_penalty if nd < 0 else 1.0)
        if d != 0 and nd != d:
            cost += change_penalty
        d = nd
    return cost


@numba.njit(cache=cache_enabled(), boundscheck=False, error_model="numpy")  # objmode clock: no nogil
def search(blocked, rowsum, clear, far, xmin, ymin, res, runs, mask_start, mask_of_fine,
           key_of_fine, fine, key_bins, roots, root_g, root_dir, goal, free_heading, targets,
           target_g, bearing_slot, radius, space, window, weight, prim_start, prim_steer,
           prim_len, step, hol, hxmin, hymin, hres, reverse_penalty, change_penalty,
           turn_penalty, analytic_ratio, max_expansions, deadline_ns, capacity, key_res,
           exact_f, exact_i, exact_margin, prim_heading, swept_runs, swept_start, swept_far):
    """Search from the `roots` (R, 3) poses (entered at cost root_g after driving root_dir) to
    the goal; returns (status, node ids of the path from a root, the shot's steer/lengths
    (radius units), expanded count, node poses, node prims, node g, the shot's target, whether
    each node was expanded).

    The roots are the start itself, or the ends of short moves out of a start the conservative
    grid refuses (checked by the caller with the world's own queries); a root node's prim is
    -1 - its root index. An analytic shot may end at any of `targets` (T, 3) (x, y, heading),
    costing target_g more: the goal at each allowed heading, or the far ends of short moves
    into a goal the grid refuses. With `bearing_slot`, target 0's heading is the bearing from
    the node (a free goal heading). `goal` (x, y, th) is what the heuristic aims at.
    Primitives of start bin b are prim_start[b]:prim_start[b+1] of prim_steer/prim_len
    (lengths in metres).
    """
    ny, nx = blocked.shape
    knx = int(math.ceil(nx * res / key_res)) + 1
    table = 1
    while table < 2 * capacity:
        table *= 2
    mask = table - 1
    keys = np.full(table, -1, dtype=np.int64)
    slots = np.empty(table, dtype=np.int32)
    px = np.empty(capacity)
    py = np.empty(capacity)
    pt = np.empty(capacity)
    g = np.empty(capacity)
    parent = np.empty(capacity, dtype=np.int32)
    prim = np.empty(capacity, dtype=np.int32)
    direction = np.zeros(capacity, dtype=np.int8)
    closed = np.zeros(capacity, dtype=np.bool_)
    heap_f = np.empty(4 * capacity)
    heap_n = np.empty(4 * capacity, dtype=np.int32)
    size = 0
    count = 0
    shot_steer = np.zeros(curves.MAX_SEGMENTS, dtype=np.int64)
    shot_len = np.zeros(curves.MAX_SEGMENTS)
    best_steer = np.zeros(curves.MAX_SEGMENTS, dtype=np.int64)
    best_len = np.zeros(curves.MAX_SEGMENTS)
    shot_m = np.zeros(curves.MAX_SEGMENTS)
    empty_path = np.empty(0, dtype=np.int32)
    gx, gy, gth = goal[0], goal[1], goal[2]

    for r in range(roots.shape[0]):
        sx, sy, sth = roots[r, 0], roots[r, 1], roots[r, 2]
        h0 = _heuristic(sx, sy, sth, gx, gy, gth, radius, space, free_heading, window, hol,
                        hxmin, hymin, hres)
        if not math.isfinite(h0):
            continue
        key, hsh = _probe(sx, sy, sth, xmin, ymin, key_res, knx, key_bins, key_of_fine, fine,
                          keys, mask)
        if keys[hsh] == key:
            m = slots[hsh]
            if root_g[r] >= g[m]:
                continue
        else:
            m = count
            count += 1
            keys[hsh], slots[hsh] = key, m
        px[m], py[m], pt[m], g[m], parent[m], prim[m] = sx, sy, sth, root_g[r], -1, -1 - r
        direction[m] = root_dir[r]
        _heap_push(heap_f, heap_n, size, root_g[r] + h0 * weight, m)
        size += 1
    if size == 0:
        return NO_PATH, empty_path, best_steer, best_len, 0, px[:1], py[:1], pt[:1], prim[:1], \
            g[:1], -1, closed[:1]
    expanded = 0
    best_target = -1
    since_shot = 0
    status = NO_PATH
    final = -1
    while size > 0:
        f, n = heap_f[0], heap_n[0]
        size -= 1
        _heap_refill_root(heap_f, heap_n, size)
        if closed[n]:
            continue
        closed[n] = True
        expanded += 1
        if max_expansions > 0 and expanded > max_expansions:
            status = BUDGET
            break
        if (expanded & 255) == 0:
            with numba.objmode(now="int64"):
                now = _now_ns()
            if now > deadline_ns:
                status = BUDGET
                break
        x, y, th = px[n], py[n], pt[n]
        # Analytic expansion: a Dubins / Reeds-Shepp shot to the goal, checked for collision.
        hn = (f - g[n]) / weight
        since_shot += 1
        interval = max(1, int(hn / (analytic_ratio * step * 4.0))) if analytic_ratio > 0 else 1
        if since_shot >= interval:
            since_shot = 0
            best = math.inf
            for gi in range(targets.shape[0]):
                tx, ty, ght = targets[gi, 0], targets[gi, 1], targets[gi, 2]
                if bearing_slot and gi == 0:
                    ght = math.atan2(ty - y, tx - x)
                rx, ry, rphi = curves.relative(x, y, th, tx, ty, ght, radius)
                if space == SPACE_REEDS_SHEPP:
                    curves.reeds_shepp(rx, ry, rphi, shot_steer, shot_len)
                else:
                    curves.dubins(rx, ry, rphi, shot_steer, shot_len)
                c = _shot_cost(shot_steer, shot_len, radius, reverse_penalty, change_penalty,
                               direction[n]) + target_g[gi]
                if c >= best:
                    continue
                for k in range(curves.MAX_SEGMENTS):
                    shot_m[k] = shot_len[k] * radius
                ok, ex, ey, et = _segments_free(x, y, th, shot_steer, shot_m, radius, step,
                                                blocked, rowsum, clear, far, xmin, ymin, res, runs,
                                                mask_start, mask_of_fine, fine, exact_f, exact_i,
                                                exact_margin)
                if ok:
                    best = c
                    best_target = gi
                    best_steer[:] = shot_steer
                    best_len[:] = shot_len
            if best < math.inf:
                status = SOLVED
                final = n
                break
        kb = key_of_fine[_fine_bin(th, fine)]
        for p in range(prim_start[kb], prim_start[kb + 1]):
            if _swept_free(x, y, th, p, prim_heading, swept_runs, swept_start, swept_far,
                           blocked, rowsum, clear, xmin, ymin, res):
                ex, ey, et = x, y, th
                for k in range(prim_steer.shape[1]):
                    if prim_len[p, k] != 0.0:
                        ex, ey, et = curves.advance(ex, ey, et, prim_steer[p, k], prim_len[p, k],
                                                    radius)
            else:
                ok, ex, ey, et = _segments_free(x, y, th, prim_steer[p], prim_len[p], radius,
                                                step, blocked, rowsum, clear, far, xmin, ymin,
                                                res, runs, mask_start, mask_of_fine, fine,
                                                exact_f, exact_i, exact_margin)
                if not ok:
                    continue
            cost = 0.0
            nd = 0
            for k in range(prim_steer.shape[1]):
                seg = prim_len[p, k]
                if seg == 0.0:
                    continue
                nd = 1 if seg > 0 else -1
                cost += abs(seg) * (reverse_penalty if nd < 0 else 1.0) * \
                    (turn_penalty if prim_steer[p, k] != 0 else 1.0)
            if direction[n] != 0 and nd != direction[n]:
                cost += change_penalty
            ng = g[n] + cost
            key, hsh = _probe(ex, ey, et, xmin, ymin, key_res, knx, key_bins, key_of_fine, fine,
                              keys, mask)
            if keys[hsh] == key:
                m = slots[hsh]
                if closed[m] or ng >= g[m]:
                    continue
            else:
                if count >= capacity:
                    return FULL, empty_path, best_steer, best_len, expanded, px[:1], py[:1], \
                        pt[:1], prim[:1], g[:1], -1, closed[:1]
                m = count
                count += 1
                keys[hsh], slots[hsh] = key, m
            h = _heuristic(ex, ey, et, gx, gy, gth, radius, space, free_heading, window, hol, hxmin,
                           hymin, hres)
            if not math.isfinite(h):
                continue
            px[m], py[m], pt[m], g[m], parent[m], prim[m] = ex, ey, et, ng, n, p
            direction[m] = nd
            if size >= heap_f.shape[0]:
                return FULL, empty_path, best_steer, best_len, expanded, px[:1], py[:1], \
                    pt[:1], prim[:1], g[:1], -1, closed[:1]
            _heap_push(heap_f, heap_n, size, ng + h * weight, m)
            size += 1
    if status != SOLVED:
        return status, empty_path, best_steer, best_len, expanded, px[:count], py[:count], \
            pt[:count], prim[:count], g[:count], -1, closed[:count]
    length = 0
    n = final
    while n >= 0:
        length += 1
        n = parent[n]
    chain = np.empty(length, dtype=np.int32)
    n = final
    for i in range(length - 1, -1, -1):
        chain[i] = n
        n = parent[n]
    return SOLVED, chain, best_steer, best_len, expanded, px[:count], py[:count], pt[:count], \
        prim[:count], g[:count], best_target, closed[:count]


def _now_ns() -> int:
    return planning_clock_ns()          # the planning clock: it stands still while kernels compile


@numba.njit(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")
def shortcut(xs, ys, ts, gs, radius, space, step, reverse_penalty, change_penalty, blocked, rowsum,
             clear, far, xmin, ymin, res, runs, mask_start, mask_of_fine, fine, exact_f, exact_i,
             exact_margin):
    """Greedy shortcuts of a solved path (poses xs/ys/ts with costs gs, the goal last): from
    pose i, the farthest pose j (tried at spans shrinking by 7/8) whose Dubins / Reeds-Shepp path
    from i is collision-free and cheaper than the path between them replaces it, as OMPL's
    simplifier does with its state space's curves. Returns jump[i] (-1 = keep) and the shots'
    steer / lengths (radius units) per i."""
    n = xs.shape[0]
    jump = np.full(n, -1, dtype=np.int64)
    steer = np.zeros((n, curves.MAX_SEGMENTS), dtype=np.int64)
    lengths = np.zeros((n, curves.MAX_SEGMENTS))
    s_steer = np.zeros(curves.MAX_SEGMENTS, dtype=np.int64)
    s_len = np.zeros(curves.MAX_SEGMENTS)
    s_m = np.zeros(curves.MAX_SEGMENTS)
    i = 0
    while i < n - 2:
        span = n - 1 - i
        done = False
        while span >= 2 and not done:
            j = i + span
            rx, ry, rphi = curves.relative(xs[i], ys[i], ts[i], xs[j], ys[j], ts[j], radius)
            if space == SPACE_REEDS_SHEPP:
                curves.reeds_shepp(rx, ry, rphi, s_steer, s_len)
            else:
                curves.dubins(rx, ry, rphi, s_steer, s_len)
            c = _shot_cost(s_steer, s_len, radius, reverse_penalty, change_penalty, 0)
            if c < gs[j] - gs[i] - 1e-9:
                for k in range(curves.MAX_SEGMENTS):
                    s_m[k] = s_len[k] * radius
                ok, ex, ey, et = _segments_free(xs[i], ys[i], ts[i], s_steer, s_m, radius, step,
                                                blocked, rowsum, clear, far, xmin, ymin, res, runs,
                                                mask_start, mask_of_fine, fine, exact_f, exact_i,
                                                exact_margin)
                if ok:
                    jump[i] = j
                    steer[i, :] = s_steer
                    lengths[i, :] = s_len
                    done = True
                    i = j
            span = span * 7 // 8 if span > 7 else span - 1
        if not done:
            i += 1
    return jump, steer, lengths
