"""Compiled SE(2) / Dubins / Reeds-Shepp motions, sampled and checked in one call (numba).

Why: OMPL's binding forces one Python entry per motion check, but interpolating the curve pose
by pose through `space.interpolate` cost one more Python call per pose (issue 20: Reeds-Shepp
RRT-Connect 7.9x its direct-OMPL floor). Here the two states' (x, y, theta) go in once and the
curve, its sample poses and their footprint tests run compiled: every grown convex piece of
the footprint (one for a disc or a convex polygon) against the world's verdict raster and exact
test, and against the landmark discs hw0's coarse grid guards (navfw.scene.disc_guard).
The readable reference of
everything here is navfw.ompl.curve_reference (tests/test_ompl_curve_check.py compares them,
and both with OMPL's own interpolate).

A motion is up to five segments (`segments`): a steering (+1 left, -1 right, 0 straight; SE(2):
TURNING, a straight line whose heading turns linearly the short way) and a signed length in
units of the turning radius (negative: reverse), integrated exactly as OMPL's interpolate does
(from (0, 0, theta_a), scaled by the radius, the heading wrapped into [-pi, pi)). Reeds-Shepp
words are tried in OMPL's order with its strict "shorter" test, so equal-length words (common:
a word and its "backwards" twin) break ties as OMPL does; the base formulas are
navfw.se2.curves'. Dubins uses navfw.se2.curves.dubins (the same word OMPL picks).

Where the poses are and why they are enough: navfw.ompl.curve_reference's module docstring
(the bound: every footprint point moves at most `step` between samples, and each sample's
footprint is tested grown by step / 2).
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid import collide_kernel
from navfw.grid.jit import cache_enabled, import_numba
from navfw.scene import shape_kernel
from navfw.se2 import curves

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, error_model="numpy")

KIND_SE2, KIND_DUBINS, KIND_REEDS_SHEPP = 0, 1, 2
#: SE(2)'s one segment: straight, the heading turning linearly (its change in `lengths`' slot 1).
TURNING = 2
#: Pose test modes (`motion_free`): which exact test answers the raster's "ask" cells.
GRID_POLYGON, SCENE_POLYGON = 1, 2
FREE, BLOCKED, ASK = 0, 1, 2
_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi


@numba.njit(**_JIT)
def so2(theta):
    """OMPL's SO2 enforceBounds: theta wrapped into [-pi, pi)."""
    v = np.fmod(theta, _TWO_PI)
    if v < -math.pi:
        v += _TWO_PI
    elif v >= math.pi:
        v -= _TWO_PI
    return v


@numba.njit(**_JIT)
def _rs_try(word, back, x, y, phi, xb, yb, best, steer, lengths):
    """Reeds-Shepp base word `word` (navfw.se2.curves numbering), read backwards or not, under
    OMPL's four symmetries in its order; keeps a candidate strictly shorter than `best` (the
    running total, compared as OMPL compares: the variable part against best minus the fixed
    quarter turns). Returns the new best total."""
    n = curves._RS_COUNT[word]
    fixed = _HALF_PI if (word == 5 or word == 6) else (math.pi if word == 7 else 0.0)
    bx, by = (xb, yb) if back else (x, y)
    for sym in range(4):
        flip, reflect, qx, qy, qphi = curves.rs_symmetry(sym, bx, by, phi)
        ok, l0, l1, l2, l3, l4 = curves._rs_base(word, qx, qy, qphi)
        if not ok:
            continue
        if word == 3 or word == 4:
            var = abs(l0) + 2.0 * abs(l1) + abs(l3)
        elif word == 5 or word == 6:
            var = abs(l0) + abs(l2) + abs(l3)
        elif word == 7:
            var = abs(l0) + abs(l2) + abs(l4)
        else:
            var = abs(l0) + abs(l1) + abs(l2)
        if not best - fixed > var:
            continue
        seg = (l0, l1, l2, l3, l4)
        sign = -1.0 if flip else 1.0
        side = -1 if reflect else 1
        total = 0.0
        for k in range(5):
            if k < n:
                src = n - 1 - k if back else k
                steer[k] = side * curves._RS_STEER[word, src]
                lengths[k] = sign * seg[src]
            else:
                steer[k], lengths[k] = 0, 0.0
            total += abs(lengths[k])
        best = total
    return best


@numba.njit(**_JIT)
def reeds_shepp(x, y, phi, steer, lengths):
    """The Reeds-Shepp path OMPL's ReedsSheppStateSpace picks to relative pose (x, y, phi)
    (radius units) into `steer`, `lengths`; its length in radius units."""
    xb = x * math.cos(phi) + y * math.sin(phi)
    yb = x * math.sin(phi) - y * math.cos(phi)
    best = math.inf
    # OMPL's families in its order: CSC, CCC (+ backwards), CCCC, CCSC (+ backwards), CCSCC
    best = _rs_try(0, False, x, y, phi, xb, yb, best, steer, lengths)
    best = _rs_try(1, False, x, y, phi, xb, yb, best, steer, lengths)
    best = _rs_try(2, False, x, y, phi, xb, yb, best, steer, lengths)
    best = _rs_try(2, True, x, y, phi, xb, yb, best, steer, lengths)
    best = _rs_try(3, False, x, y, phi, xb, yb, best, steer, lengths)
    best = _rs_try(4, False, x, y, phi, xb, yb, best, steer, lengths)
    best = _rs_try(5, False, x, y, phi, xb, yb, best, steer, lengths)
    best = _rs_try(6, False, x, y, phi, xb, yb, best, steer, lengths)
    best = _rs_try(5, True, x, y, phi, xb, yb, best, steer, lengths)
    best = _rs_try(6, True, x, y, phi, xb, yb, best, steer, lengths)
    best = _rs_try(7, False, x, y, phi, xb, yb, best, steer, lengths)
    return best


@numba.njit(**_JIT)
def segments(kind, ax, ay, at, bx, by, bt, radius, steer, lengths):
    """The motion a -> b as OMPL interpolates it, into `steer` and `lengths` (5 each; radius
    units, SE(2): one TURNING segment of length |b - a| whose heading change is lengths[1])."""
    for k in range(5):
        steer[k], lengths[k] = 0, 0.0
    if kind == KIND_SE2:
        diff = bt - at
        if abs(diff) > math.pi:           # OMPL's SO2 interpolate: the short way round
            diff = diff - _TWO_PI if diff > 0.0 else diff + _TWO_PI
        steer[0] = TURNING
        lengths[0] = math.hypot(bx - ax, by - ay)
        lengths[1] = diff
        return
    x, y, phi = curves.relative(ax, ay, at, bx, by, bt, radius)
    if kind == KIND_DUBINS:
        d = math.hypot(bx - ax, by - ay) / radius
        th = math.atan2(by - ay, bx - ax)
        alpha = at - th - _TWO_PI * math.floor((at - th) / _TWO_PI)
        beta = bt - th - _TWO_PI * math.floor((bt - th) / _TWO_PI)
        if d < 1e-6 and abs(alpha - beta) < 1e-6:    # OMPL: a straight line (or nothing)
            steer[0], lengths[0] = 0, d
            return
        curves.dubins(x, y, phi, steer, lengths)
        return
    reeds_shepp(x, y, phi, steer, lengths)


@numba.njit(**_JIT)
def _advance(px, py, pt, steer, v):
    """OMPL's step of `v` (radius units) along one segment from (px, py, pt), radius 1."""
    if steer == 1:
        return px + math.sin(pt + v) - math.sin(pt), py - math.cos(pt + v) + math.cos(pt), pt + v
    if steer == -1:
        return px - math.sin(pt - v) + math.sin(pt), py + math.cos(pt - v) - math.cos(pt), pt - v
    return px + v * math.cos(pt), py + v * math.sin(pt), pt


@numba.njit(**_JIT)
def layout(kind, ax, ay, at, bx, by, bt, radius, step, reach, table):
    """Fill `table` (5 x 6: steer, signed length in radius units, start x, y, theta in radius
    units from a, poses in the segment) and return the number of sample poses, a included.

    Each segment gets ceil(travel / step) intervals, travel being how far any footprint point
    moves along it (arc length, plus `reach` times the heading change); the first and the last
    interval of the motion are then halved (see curve_reference)."""
    steer = np.zeros(5, dtype=np.int64)
    lengths = np.zeros(5)
    segments(kind, ax, ay, at, bx, by, bt, radius, steer, lengths)
    px, py, pt = 0.0, 0.0, at
    count = 1
    for k in range(5):
        table[k, 0], table[k, 1] = steer[k], lengths[k]
        table[k, 2], table[k, 3], table[k, 4] = px, py, pt
        table[k, 5] = 0.0
        if kind == KIND_SE2:
            if k == 0 and (lengths[0] > 0.0 or lengths[1] != 0.0):
                travel = lengths[0] + reach * abs(lengths[1])
                table[0, 5] = max(1.0, math.ceil(travel / step))
                count += int(table[0, 5])
            continue
        if lengths[k] == 0.0:
            continue
        arc = abs(lengths[k]) * radius
        travel = arc + (reach * abs(lengths[k]) if steer[k] != 0 else 0.0)
        table[k, 5] = max(1.0, math.ceil(travel / step))
        count += int(table[k, 5])
        px, py, pt = _advance(px, py, pt, steer[k], lengths[k])
    return count


@numba.njit(**_JIT)
def _base_pose(kind, table, ax, ay, bx, by, radius, j):
    """The pose of base sample j (0 = a) of a layout."""
    if j == 0:
        return ax, ay, so2(table[0, 4])
    for k in range(5):
        n = int(table[k, 5])
        if j <= n:
            f = j / n
            if kind == KIND_SE2:
                return (ax + (bx - ax) * f, ay + (by - ay) * f,
                        so2(table[0, 4] + table[1, 1] * f))
            px, py, pt = _advance(table[k, 2], table[k, 3], table[k, 4], int(table[k, 0]),
                                  table[k, 1] * f)
            return px * radius + ax, py * radius + ay, so2(pt)
        j -= n
    return bx, by, 0.0


@numba.njit(**_JIT)
def _half_pose(kind, table, ax, ay, bx, by, radius, last):
    """The pose halfway through the first (last=False) or the last interval of a layout."""
    first_k, last_k = -1, -1
    for k in range(5):
        if table[k, 5] > 0:
            if first_k < 0:
                first_k = k
            last_k = k
    k = last_k if last else first_k
    n = table[k, 5]
    f = (n - 0.5) / n if last else 0.5 / n
    if kind == KIND_SE2:
        return ax + (bx - ax) * f, ay + (by - ay) * f, so2(table[0, 4] + table[1, 1] * f)
    px, py, pt = _advance(table[k, 2], table[k, 3], table[k, 4], int(table[k, 0]),
                          table[k, 1] * f)
    return px * radius + ax, py * radius + ay, so2(pt)


@numba.njit(**_JIT)
def sample_pose(kind, table, count, ax, ay, bx, by, radius, i):
    """Sample i of a layout with `count` base poses (pose_count(count) samples): i = 0 is a,
    i = 1 halves the first interval, i = count the last one (count >= 3; count = 2: one
    interval, halved by i = 1), the others are base poses i - 1."""
    if i == 0:
        return _base_pose(kind, table, ax, ay, bx, by, radius, 0)
    if i == 1:
        return _half_pose(kind, table, ax, ay, bx, by, radius, False)
    if i == count:
        return _half_pose(kind, table, ax, ay, bx, by, radius, True)
    return _base_pose(kind, table, ax, ay, bx, by, radius, i - 1)


@numba.njit(**_JIT)
def pose_count(count):
    """How many sample poses a layout of `count` base poses has, a and b included."""
    return count + 2 if count >= 3 else (3 if count == 2 else 1)


@numba.njit(**_JIT)
def poses(kind, ax, ay, at, bx, by, bt, radius, step, reach):
    """(N, 3) sample poses of the motion a -> b, a first and b last, both exactly as given
    (what the plan's rows are)."""
    table = np.zeros((5, 6))
    count = layout(kind, ax, ay, at, bx, by, bt, radius, step, reach, table)
    total = pose_count(count)
    out = np.empty((total, 3))
    out[0, 0], out[0, 1], out[0, 2] = ax, ay, at
    for i in range(1, total - 1):
        out[i, 0], out[i, 1], out[i, 2] = sample_pose(kind, table, count, ax, ay, bx, by,
                                                      radius, i)
    if total > 1:
        out[total - 1, 0], out[total - 1, 1], out[total - 1, 2] = bx, by, bt
    return out


@numba.njit(inline="always")
def _guard_free(discs, v, k, reach, x, y):
    """Whether the placed piece v[:k] (bounding radius `reach` about (x, y)) overlaps none of
    the guard's discs (cx, cy, r rows of `discs`): navfw.scene.disc_guard.DiscGuard.pose_hit."""
    for d in range(discs.shape[0] // 3):
        cx, cy, r = discs[3 * d], discs[3 * d + 1], discs[3 * d + 2]
        if math.hypot(cx - x, cy - y) < r + reach and \
                shape_kernel._polygon_sd(v, 0, k, cx, cy) - r < 0.0:
            return False
    return True


@numba.njit(**_JIT)
def _pose_free(mode, raster, rgeo, blocked, F, I, size, body, discs, work, x, y, theta):
    """The grown footprint's pose test at (x, y, theta), every piece of `body` (see
    pack_body) placed in turn: the raster's verdict, its ASK cells by the world's exact test
    of each piece (rgeo: raster xmin, ymin, resolution, nx, ny, cell rounding eps), then the
    guard's discs (none: an empty `discs`)."""
    ix = int(math.floor((x - rgeo[0]) / rgeo[2] + rgeo[5]))
    iy = int(math.floor((y - rgeo[1]) / rgeo[2] + rgeo[5]))
    nx, ny = int(rgeo[3]), int(rgeo[4])
    ix = 0 if ix < 0 else (nx - 1 if ix >= nx else ix)
    iy = 0 if iy < 0 else (ny - 1 if iy >= ny else iy)
    v = raster[iy * nx + ix]
    if v == BLOCKED:
        return False
    if v == FREE and discs.shape[0] == 0:
        return True
    o = 2
    for _ in range(int(body[0])):
        k, reach = int(body[o]), body[o + 1]
        local = body[o + 2:o + 2 + 2 * k].reshape((k, 2))
        o += 2 + 2 * k
        placed = work[:k]
        collide_kernel._place(local, x, y, theta, placed)
        if v == ASK:
            if mode == GRID_POLYGON:
                if collide_kernel._polygon_cells(blocked, F, placed) != -1:
                    return False
            elif shape_kernel.placed_hit(F, I, placed, size) != -1:
                return False
        if not _guard_free(discs, placed, k, reach, x, y):
            return False
    return True


@numba.njit(**_JIT)
def motion_free(kind, radius, step, reach, ax, ay, at, bx, by, bt, mode, raster, rgeo, blocked,
                F, I, size, body, discs, bounds):
    """(free, poses tested) of the motion a -> b between its end states (neither tested here):
    every sample pose strictly between them, its reference point inside `bounds` shrunk by
    step / 2 and every piece of its footprint grown by step / 2 free (the pose test's arrays
    are those grown pieces'). Every 8th pose first, so a blocked motion ends early."""
    table = np.zeros((5, 6))
    count = layout(kind, ax, ay, at, bx, by, bt, radius, step, reach, table)
    inner = pose_count(count) - 2      # samples 1 .. inner lie strictly between a and b
    half = 0.5 * step
    x0, x1, y0, y1 = bounds[0] + half, bounds[1] - half, bounds[2] + half, bounds[3] - half
    work = np.empty((int(body[1]), 2))
    tested = 0
    for stride in (8, 1):
        for i in range(1, inner + 1):
            if stride == 8:
                if i % 8 != 0:
                    continue
            elif i % 8 == 0:
                continue
            x, y, th = sample_pose(kind, table, count, ax, ay, bx, by, radius, i)
            tested += 1
            if not (x0 <= x <= x1 and y0 <= y <= y1):
                return False, tested
            if not _pose_free(mode, raster, rgeo, blocked, F, I, size, body, discs, work,
                              x, y, th):
                return False, tested
    return True, tested


def pack_body(pieces) -> np.ndarray:
    """`body` of motion_free: [piece count, most vertices of a piece, then per piece its
    vertex count K, bounding radius and K robot-frame (x, y) vertices], from convex
    navfw.footprint.Polygon pieces (one array: numba unboxes each array argument for ~0.17 us)."""
    out = [float(len(pieces)), float(max(len(p.vertices) for p in pieces))]
    for piece in pieces:
        out += [float(len(piece.vertices)), float(piece.bounding_radius)]
        out += [c for xy in piece.vertices for c in xy]
    return np.asarray(out, dtype=np.float64)
