"""Compiled (numba) exact collision queries of discs and convex polygons against scene shapes.

The readable references are navfw.scene.queries' `reference_*` functions (built on the shapes'
own numpy geometry, navfw/scene/shapes.py and contact.py); tests/test_speed_collide.py checks
the two agree on random queries. Shapes are circles and convex polygons (a box is a polygon).

Broad phase: a uniform grid of buckets over the bounds, each listing the shapes whose bounding
box overlaps it, in CSR form (a query grows its own box by its reach). A query visits the buckets its box overlaps and
takes a shape only in the first bucket where the shape's and the query's boxes both begin,
so no shape is seen twice and no per-query memory is written (safe from several threads).

Narrow phase: circles by the distance of centres; polygons by their exact signed distance
(`_polygon_sd`, Polygon.signed_distance's expression); a placed footprint against a shape by
navfw.scene.contact.footprint_gap (separating axes, then the exact distance when apart), and a
moving footprint by that module's conservative advancement on the exact gap.

Everything a query reads is packed in two arrays (each array argument costs numba ~0.17 us to
unbox, so a query takes two; built by navfw.scene.queries.pack_index):
F (float64): `grid` [xmin, ymin, bucket size, nx, ny, bounds xmin, xmax, ymin, ymax], `circ`
(S, 3) centre and radius of circles, `box` (S, 4) xmin, xmax, ymin, ymax, `pts` and `nrm` (P, 2)
polygon vertices and unit outward edge normals, `local` (K, 2) the footprint's vertices in the
robot frame (a non-convex footprint's convex pieces one after another); I (int64): S, P,
number of buckets, K, `span` (S, 3) kind (0 circle, 1 polygon), first vertex row, vertex
count, `start` (buckets + 1), `items` (CSR bucket lists) and last `pieces` (Q + 1 for Q
pieces: piece q is rows pieces[q] .. pieces[q + 1] of `local`; [0, K] for a convex polygon).
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.jit import cache_enabled, import_numba

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")
_PI = math.pi
_EPS = 1e-12       # navfw.scene.shapes._EPS
CONTACT = 1e-9     # navfw.scene.contact.CONTACT
PROBE = 1e-6       # navfw.scene.contact.PROBE
MAX_STEPS = 20000  # navfw.scene.contact.MAX_STEPS


@numba.njit(inline="always")
def _wrap(theta):
    """navfw.pose.wrap_angle."""
    wrapped = np.fmod(theta + _PI, 2.0 * _PI)
    if wrapped < 0.0:
        wrapped += 2.0 * _PI
    result = wrapped - _PI
    return -_PI if result >= _PI else result


@numba.njit(inline="always")
def unpack(F, I):
    """Views of the packed index (see the module docstring): grid, start, items, box, circ,
    span, pts, nrm, local."""
    S, P, nb, K = I[0], I[1], I[2], I[3]
    o = 4
    span = I[o:o + 3 * S].reshape((S, 3))
    o += 3 * S
    start = I[o:o + nb + 1]
    o += nb + 1
    items = I[o:o + start[nb]]
    grid = F[0:9]
    f = 9
    circ = F[f:f + 3 * S].reshape((S, 3))
    f += 3 * S
    box = F[f:f + 4 * S].reshape((S, 4))
    f += 4 * S
    pts = F[f:f + 2 * P].reshape((P, 2))
    f += 2 * P
    nrm = F[f:f + 2 * P].reshape((P, 2))
    f += 2 * P
    local = F[f:f + 2 * K].reshape((K, 2))
    return grid, start, items, box, circ, span, pts, nrm, local


@numba.njit(inline="always")
def piece_rows(I):
    """The footprint's pieces: piece q is rows piece_rows(I)[q] .. [q + 1] of `local`."""
    S, nb = I[0], I[2]
    o = 4 + 3 * S + nb + 1
    return I[o + I[o - 1]:]


@numba.njit(inline="always")
def _bucket_range(grid, lo, hi, axis):
    size = grid[2]
    n = int(grid[3 + axis])
    i0 = int(math.floor((lo - grid[axis]) / size))
    i1 = int(math.floor((hi - grid[axis]) / size))
    return max(i0, 0), min(i1, n - 1)


@numba.njit(**_JIT)
def candidates(grid, start, items, box, x0, x1, y0, y1, out):
    """Shapes whose box overlaps [x0, x1] x [y0, y1], each once, written to `out`; their count."""
    bx0, bx1 = _bucket_range(grid, x0, x1, 0)
    by0, by1 = _bucket_range(grid, y0, y1, 1)
    nx = int(grid[3])
    count = 0
    for by in range(by0, by1 + 1):
        for bx in range(bx0, bx1 + 1):
            b = by * nx + bx
            for k in range(start[b], start[b + 1]):
                s = items[k]
                if box[s, 0] > x1 or box[s, 1] < x0 or box[s, 2] > y1 or box[s, 3] < y0:
                    continue
                # visit s in the first bucket both boxes share, only (a shape beginning
                # beyond the grid's far edge is listed in its last bucket)
                sx = min(_bucket_range(grid, box[s, 0], box[s, 0], 0)[0], nx - 1)
                sy = min(_bucket_range(grid, box[s, 2], box[s, 2], 1)[0], int(grid[4]) - 1)
                if bx == max(bx0, sx) and by == max(by0, sy):
                    out[count] = s
                    count += 1
    return count


@numba.njit(inline="always")
def _polygon_sd(pts, first, count, px, py):
    """Polygon.signed_distance of one point: max outward offset inside, distance outside."""
    inside = True
    best_side = -math.inf
    best2 = math.inf
    for i in range(first, first + count):
        j = i + 1 if i + 1 < first + count else first
        ex, ey = pts[j, 0] - pts[i, 0], pts[j, 1] - pts[i, 1]
        length2 = ex * ex + ey * ey
        length = math.sqrt(length2)
        nx, ny = ey / length, -ex / length
        rx, ry = px - pts[i, 0], py - pts[i, 1]
        side = rx * nx + ry * ny
        if side > 0.0:
            inside = False
        best_side = max(best_side, side)
        t = min(max((rx * ex + ry * ey) / length2, 0.0), 1.0)
        cx, cy = rx - t * ex, ry - t * ey
        best2 = min(best2, cx * cx + cy * cy)
    return best_side if inside else math.sqrt(best2)


@numba.njit(inline="always")
def _shape_sd(circ, span, pts, s, px, py):
    if span[s, 0] == 0:
        return math.hypot(px - circ[s, 0], py - circ[s, 1]) - circ[s, 2]
    return _polygon_sd(pts, int(span[s, 1]), int(span[s, 2]), px, py)


# Explicit signatures: compiled (or loaded from the cache) at import, and integer arguments
# convert instead of compiling another version.
_FI = "float64[::1], int64[::1]"


@numba.njit(f"int64({_FI}, float64, float64, float64)", **_JIT)
def disc_hit(F, I, x, y, r):
    """The lowest-numbered shape a disc of radius r at (x, y) overlaps (distance < r), or -1."""
    grid, start, items, box, circ, span, pts, nrm, local = unpack(F, I)
    work = np.empty(box.shape[0], dtype=np.int64)
    n = candidates(grid, start, items, box, x - r, x + r, y - r, y + r, work)
    best = -1
    for k in range(n):
        s = work[k]
        if (best < 0 or s < best) and _shape_sd(circ, span, pts, s, x, y) < r:
            best = s
    return best


@numba.njit(inline="always")
def _circle_contact(ax, ay, bx, by, cx, cy, reach):
    """navfw.scene.shapes.disc_circle_contact; -1 for None."""
    px, py = ax - cx, ay - cy
    dx, dy = bx - ax, by - ay
    cc = px * px + py * py - reach * reach
    if cc < 0.0:
        return 0.0
    aa = dx * dx + dy * dy
    bb = px * dx + py * dy
    if aa <= _EPS or bb >= 0.0:
        return -1.0
    disc = bb * bb - aa * cc
    if disc <= 0.0:
        return -1.0
    t = cc / (-bb + math.sqrt(disc))
    return t if t <= 1.0 else -1.0


@numba.njit(inline="always")
def _polygon_contact(pts, nrm, first, count, ax, ay, bx, by, radius):
    """navfw.scene.shapes.disc_polygon_contact; -1 for None."""
    if _polygon_sd(pts, first, count, ax, ay) < radius:
        return 0.0
    dx, dy = bx - ax, by - ay
    if dx * dx + dy * dy <= _EPS:
        return -1.0
    best = math.inf
    for i in range(first, first + count):
        j = i + 1 if i + 1 < first + count else first
        px, py = pts[i, 0], pts[i, 1]
        ex, ey = pts[j, 0] - px, pts[j, 1] - py
        qx, qy = px + radius * nrm[i, 0] - ax, py + radius * nrm[i, 1] - ay
        den = dx * ey - dy * ex
        if abs(den) > _EPS:
            t = (qx * ey - qy * ex) / den
            s = (qx * dy - qy * dx) / den
            if 0.0 <= t <= 1.0 and -1e-12 <= s <= 1.0 + 1e-12 and t < best:
                best = t
        if radius > 0.0:
            t = _circle_contact(ax, ay, bx, by, px, py, radius)
            if t >= 0.0 and t < best:
                best = t
    return best if best <= 1.0 else -1.0


@numba.njit(f"Tuple((float64, int64))({_FI}, {', '.join(['float64'] * 5)})", **_JIT)
def disc_contact(F, I, ax, ay, bx, by, r):
    """(first t at which a disc of radius r moving a -> b overlaps a shape, that shape), or
    (-1, -1): the exact contact time of each candidate, the smallest (lowest shape on ties)."""
    grid, start, items, box, circ, span, pts, nrm, local = unpack(F, I)
    work = np.empty(box.shape[0], dtype=np.int64)
    n = candidates(grid, start, items, box, min(ax, bx) - r, max(ax, bx) + r,
                   min(ay, by) - r, max(ay, by) + r, work)
    best_t, best_s = math.inf, -1
    for k in range(n):
        s = work[k]
        if span[s, 0] == 0:
            t = _circle_contact(ax, ay, bx, by, circ[s, 0], circ[s, 1], circ[s, 2] + r)
        else:
            t = _polygon_contact(pts, nrm, int(span[s, 1]), int(span[s, 2]), ax, ay, bx, by, r)
        if t >= 0.0 and (t < best_t or (t == best_t and s < best_s)):
            best_t, best_s = t, s
    if best_s < 0:
        return -1.0, -1
    return best_t, best_s


# ------------------------------------------------------------------ polygon footprints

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


@numba.njit(inline="always")
def _axis_gaps(a, a0, an, b, b0, bn, best):
    """sat_gap's pass over polygon a's edge normals: the largest projection gap, given `best`."""
    for i in range(a0, a0 + an):
        j = i + 1 if i + 1 < a0 + an else a0
        ex, ey = a[j, 0] - a[i, 0], a[j, 1] - a[i, 1]
        length = math.hypot(ey, -ex)
        nx, ny = ey / length, -ex / length
        amin, amax, bmin, bmax = math.inf, -math.inf, math.inf, -math.inf
        for k in range(a0, a0 + an):
            p = a[k, 0] * nx + a[k, 1] * ny
            amin = min(amin, p)
            amax = max(amax, p)
        for k in range(b0, b0 + bn):
            p = b[k, 0] * nx + b[k, 1] * ny
            bmin = min(bmin, p)
            bmax = max(bmax, p)
        best = max(best, max(bmin - amax, amin - bmax))
    return best


@numba.njit(inline="always")
def _footprint_gap(v, circ, span, pts, s):
    """navfw.scene.contact.footprint_gap of placed vertices v against shape s."""
    k = v.shape[0]
    if span[s, 0] == 0:
        return _polygon_sd(v, 0, k, circ[s, 0], circ[s, 1]) - circ[s, 2]
    first, count = int(span[s, 1]), int(span[s, 2])
    gap = _axis_gaps(v, 0, k, pts, first, count, -math.inf)
    gap = _axis_gaps(pts, first, count, v, 0, k, gap)
    if gap < 0.0:
        return gap
    best = math.inf
    for i in range(k):
        best = min(best, _polygon_sd(pts, first, count, v[i, 0], v[i, 1]))
    for i in range(first, first + count):
        best = min(best, _polygon_sd(v, 0, k, pts[i, 0], pts[i, 1]))
    return best


@numba.njit(inline="always")
def _hit_placed(grid, start, items, box, circ, span, pts, v, margin, work):
    """The lowest-numbered shape a convex footprint placed at world vertices v comes within
    `margin` of, or -1; `work` is scratch for the candidates (one int per shape)."""
    x0, x1, y0, y1 = v[0, 0], v[0, 0], v[0, 1], v[0, 1]
    for i in range(1, v.shape[0]):
        x0, x1 = min(x0, v[i, 0]), max(x1, v[i, 0])
        y0, y1 = min(y0, v[i, 1]), max(y1, v[i, 1])
    n = candidates(grid, start, items, box, x0 - margin, x1 + margin, y0 - margin, y1 + margin,
                   work)
    best = -1
    for k in range(n):
        s = work[k]
        if (best < 0 or s < best) and _footprint_gap(v, circ, span, pts, s) < margin - CONTACT:
            best = s
    return best


@numba.njit(**_JIT)
def placed_hit(F, I, v, margin):
    """polygon_hit of a convex footprint already placed: world vertices v (K, 2), counter-
    clockwise (what callers testing several footprints or pieces per pose use, e.g.
    navfw.ompl.curve_kernel; F's own footprint is not read)."""
    grid, start, items, box, circ, span, pts, nrm, local = unpack(F, I)
    work = np.empty(box.shape[0], dtype=np.int64)
    return _hit_placed(grid, start, items, box, circ, span, pts, v, margin, work)


@numba.njit(f"int64({_FI}, float64, float64, float64, float64)", **_JIT)
def polygon_hit(F, I, x, y, theta, margin):
    """The lowest-numbered shape the footprint at (x, y, theta) comes within `margin` of
    (gap < margin - CONTACT), or -1 (FclWorld._polygon_collision without the bounds); for a
    footprint of several convex pieces, the first piece's that hits one. One unpacking and
    one scratch array per call (a convex footprint costs what it did before pieces existed)."""
    grid, start, items, box, circ, span, pts, nrm, local = unpack(F, I)
    rows = piece_rows(I)
    work = np.empty(box.shape[0], dtype=np.int64)
    v = np.empty((local.shape[0], 2))
    _place(local, x, y, theta, v)
    if rows.shape[0] <= 2:
        return _hit_placed(grid, start, items, box, circ, span, pts, v, margin, work)
    for q in range(rows.shape[0] - 1):
        hit = _hit_placed(grid, start, items, box, circ, span, pts, v[rows[q]:rows[q + 1]],
                          margin, work)
        if hit >= 0:
            return hit
    return -1


@numba.njit(inline="always")
def _gap_at(local, v, circ, span, pts, s, ax, ay, ta, bx, by, delta, t):
    _place(local, ax + (bx - ax) * t, ay + (by - ay) * t, ta + delta * t, v)
    return _footprint_gap(v, circ, span, pts, s)


@numba.njit(inline="always")
def _advance(local, v, circ, span, pts, s, ax, ay, ta, bx, by, delta, speed, margin):
    """navfw.scene.contact.advance on one shape's exact gap; -1 for None."""
    t = 0.0
    for _ in range(MAX_STEPS):
        gap = _gap_at(local, v, circ, span, pts, s, ax, ay, ta, bx, by, delta, t) - margin
        if gap < -CONTACT:
            return t
        if gap <= CONTACT:
            probe = min(1.0, t + PROBE)
            if _gap_at(local, v, circ, span, pts, s, ax, ay, ta, bx, by, delta, probe) - margin < -CONTACT:
                return t
            if probe >= 1.0:
                return -1.0
            t = probe
            continue
        if speed <= 0.0:
            return -1.0
        t += gap / speed
        if t > 1.0:
            end = _gap_at(local, v, circ, span, pts, s, ax, ay, ta, bx, by, delta, 1.0) - margin
            return -1.0 if end >= -CONTACT else 1.0
    return t


@numba.njit(f"Tuple((float64, int64))({_FI}, {', '.join(['float64'] * 8)})", **_JIT)
def polygon_contact(F, I, reach, ax, ay, ta, bx, by, tb, margin):
    """(first t at which the footprint moving a -> b comes within `margin` of a shape, that
    shape) or (-1, -1): FclWorld._polygon_motion without the bounds (ta, tb: the headings
    navfw.scene.contact.pose_at resolves); `reach` is the footprint's bounding radius, and a
    footprint of several convex pieces is advanced piece by piece, the earliest contact first."""
    grid, start, items, box, circ, span, pts, nrm, local = unpack(F, I)
    rows = piece_rows(I)
    work = np.empty(box.shape[0], dtype=np.int64)
    grow = reach + margin
    n = candidates(grid, start, items, box, min(ax, bx) - grow, max(ax, bx) + grow,
                   min(ay, by) - grow, max(ay, by) + grow, work)
    delta = _wrap(tb - ta)
    distance = math.sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay))
    v = np.empty((local.shape[0], 2))
    best_t, best_s = math.inf, -1
    pieces = rows.shape[0] - 1
    for q in range(pieces):
        part, placed = local[rows[q]:rows[q + 1]], v[rows[q]:rows[q + 1]]
        own = reach
        if pieces > 1:                  # each piece advances by its own reach
            own = 0.0
            for i in range(part.shape[0]):
                own = max(own, math.hypot(part[i, 0], part[i, 1]))
        speed = distance + abs(delta) * own
        for k in range(n):
            s = work[k]
            t = _advance(part, placed, circ, span, pts, s, ax, ay, ta, bx, by, delta, speed,
                         margin)
            if t >= 0.0 and (t < best_t or (t == best_t and s < best_s)):
                best_t, best_s = t, s
    if best_s < 0:
        return -1.0, -1
    return best_t, best_s
