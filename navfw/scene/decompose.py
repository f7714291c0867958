"""Exact convex decomposition of a simple polygon with holes (ear clipping + Hertel-Mehlhorn).

A non-convex obstacle reaches the collision queries as convex pieces whose union is exactly
the polygon: the holes are bridged into the outer ring (Eberly's method: a cut from each
hole's rightmost vertex to a visible outer vertex), the resulting weakly simple ring is
triangulated by ear clipping, and neighbouring triangles are merged while the merged piece
stays convex (Hertel-Mehlhorn: at most four times the minimum number of convex pieces). No
vertex is moved or added, so the pieces' union is the polygon up to floating-point rounding.
`check_rings` refuses outlines that cross themselves or each other, which would make the
fill ambiguous.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np


class DecompositionError(ValueError):
    """The rings are not a simple polygon with holes (the message says why, in one line)."""


def signed_area(ring: np.ndarray) -> float:
    """Shoelace area of a closed ring (positive when counter-clockwise)."""
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def clean_ring(points: Sequence[Sequence[float]], tol: float) -> np.ndarray:
    """The ring without its closing duplicate, repeated points and straight-through vertices
    (a vertex within `tol` of the line through its neighbours, between them)."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    keep = [q for i, q in enumerate(p) if i == 0 or np.hypot(*(q - p[i - 1])) > tol]
    while len(keep) > 1 and np.hypot(*(keep[0] - keep[-1])) <= tol:
        keep.pop()
    changed = True
    while changed and len(keep) >= 3:
        changed = False
        for i in range(len(keep)):
            a, b, c = keep[i - 1], keep[i], keep[(i + 1) % len(keep)]
            ac = c - a
            length = math.hypot(*ac)
            if length <= tol:
                continue
            off = abs(_cross(a, b, c)) / length
            along = float(np.dot(b - a, ac)) / (length * length)
            if off <= tol and 0.0 < along < 1.0:
                del keep[i]
                changed = True
                break
    return np.array(keep, dtype=float).reshape(-1, 2)


def inside_ring(point: np.ndarray, ring: np.ndarray) -> bool:
    """Even-odd point-in-ring test (for a point not on the ring: rings checked not to meet)."""
    x, y = point
    a, b = ring, np.roll(ring, -1, axis=0)
    crosses = (a[:, 1] > y) != (b[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return bool(np.count_nonzero(crosses & (xs > x)) % 2)


def check_rings(rings: Sequence[np.ndarray]) -> None:
    """DecompositionError when an edge of any ring crosses or touches a non-adjacent edge."""
    starts, ends, owner, index = [], [], [], []
    for k, ring in enumerate(rings):
        starts.append(ring)
        ends.append(np.roll(ring, -1, axis=0))
        owner.append(np.full(len(ring), k))
        index.append(np.arange(len(ring)))
    a, b = np.concatenate(starts), np.concatenate(ends)
    ring_of, at = np.concatenate(owner), np.concatenate(index)
    sizes = np.array([len(r) for r in rings])
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    chunk = max(1, 2_000_000 // max(1, len(a)))
    for s in range(0, len(a), chunk):
        i = np.arange(s, min(len(a), s + chunk))[:, None]
        j = np.arange(len(a))[None, :]
        cand = (j > i) & np.all(lo[i] <= hi[j], axis=2) & np.all(lo[j] <= hi[i], axis=2)
        same = ring_of[i] == ring_of[j]
        n = sizes[ring_of[i]]
        step = (at[j] - at[i]) % np.maximum(n, 1)
        adjacent = same & ((step == 1) | (step == n - 1))
        ii, jj = np.nonzero(cand & ~adjacent)
        if len(ii) == 0:
            continue
        ii = ii + s
        hit = _segments_meet(a[ii], b[ii], a[jj], b[jj])
        if hit.any():
            k = int(np.argmax(hit))
            p, q = int(ii[k]), int(jj[k])
            where = ("the outline crosses or touches itself" if ring_of[p] == ring_of[q]
                     else "two of its outlines (an outline and a hole, or two holes) cross or touch")
            x, y = a[p]
            raise DecompositionError(f"{where} near ({x:.6g}, {y:.6g})")


def _segments_meet(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Whether segments a-b and c-d share a point (touching and collinear overlap included)."""
    def orient(p, q, r):
        v = (q[:, 0] - p[:, 0]) * (r[:, 1] - p[:, 1]) - (q[:, 1] - p[:, 1]) * (r[:, 0] - p[:, 0])
        scale = np.maximum(np.abs(q - p).max(axis=1), np.abs(r - p).max(axis=1))
        return np.where(np.abs(v) <= 1e-12 * scale * scale, 0.0, np.sign(v))

    def on(p, q, r):   # r on segment p-q, given collinear
        return np.all((np.minimum(p, q) <= r) & (r <= np.maximum(p, q)), axis=1)

    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    proper = (o1 * o2 < 0) & (o3 * o4 < 0)
    touch = ((o1 == 0) & on(a, b, c)) | ((o2 == 0) & on(a, b, d)) \
        | ((o3 == 0) & on(c, d, a)) | ((o4 == 0) & on(c, d, b))
    return proper | touch


def convex_pieces(outer: np.ndarray, holes: Sequence[np.ndarray] = ()) -> list[np.ndarray]:
    """Convex CCW pieces (each (K, 2)) whose union is `outer` minus `holes`.

    The rings must be simple and not meet one another (see `check_rings`), every hole inside
    `outer`; either winding is accepted. A convex outer ring without holes is returned as is.
    """
    outer = np.asarray(outer, dtype=float)
    if signed_area(outer) < 0:
        outer = outer[::-1]
    holes = [np.asarray(h, dtype=float)[::-1] if signed_area(np.asarray(h, float)) > 0
             else np.asarray(h, dtype=float) for h in holes]      # holes clockwise
    scale = max(float(np.ptp(outer[:, 0])), float(np.ptp(outer[:, 1])), 1e-300)
    eps = 1e-12 * scale * scale
    if not holes and _is_convex(outer, eps):
        return [outer.copy()]
    points, ring = _bridged(outer, holes)
    triangles = _ear_clip(points, ring, eps)
    return [_strip_straight(points[p], eps) for p in _merge(points, triangles, eps)]


def _cross(a, b, c) -> float:
    return float((b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]))


def _is_convex(ring: np.ndarray, eps: float) -> bool:
    """Every corner of the CCW ring turns left or goes straight."""
    e = np.roll(ring, -1, axis=0) - ring
    nxt = np.roll(e, -1, axis=0)
    return bool(np.all(e[:, 0] * nxt[:, 1] - e[:, 1] * nxt[:, 0] >= -eps))


# ------------------------------------------------------------------------ hole bridging

def _bridged(outer: np.ndarray, holes: Sequence[np.ndarray]) -> tuple[np.ndarray, list[int]]:
    """All vertices (outer first, then each hole's) and one ring of indices into them that
    visits the outer ring and every hole, joined by two-way bridges (a weakly simple ring)."""
    chunks = [outer, *holes]
    points = np.concatenate(chunks)
    offset = np.cumsum([0] + [len(c) for c in chunks])
    ring = list(range(len(outer)))
    order = sorted(range(len(holes)), key=lambda h: -float(holes[h][:, 0].max()))
    for h in order:
        hole = list(range(offset[h + 1], offset[h + 2]))
        m = int(np.argmax(points[hole, 0]))
        hole = hole[m:] + hole[:m]                       # starts at its rightmost vertex
        at = _bridge_target(points, ring, hole[0])
        ring = ring[:at + 1] + hole + [hole[0]] + ring[at:]
    return points, ring


def _bridge_target(points: np.ndarray, ring: list[int], m: int) -> int:
    """Position in `ring` of a vertex visible from hole vertex m (the +x ray, then Eberly's
    reflex-vertex correction), the occurrence whose corner the bridge leaves into."""
    mx, my = points[m]
    ring_pts = points[ring]
    nxt = np.roll(ring_pts, -1, axis=0)
    best_x, best_edge = math.inf, -1
    for i, ((ax, ay), (bx, by)) in enumerate(zip(ring_pts, nxt)):
        if (ay > my) == (by > my) and not (ay == my == by):
            continue
        if ay == by:                                     # horizontal edge on the ray's line
            x = min(ax, bx) if min(ax, bx) >= mx else (mx if max(ax, bx) >= mx else math.inf)
        else:
            x = ax + (my - ay) * (bx - ax) / (by - ay)
        if mx <= x < best_x:
            best_x, best_edge = x, i
    if best_edge < 0:
        raise DecompositionError("a hole is not inside its outline")
    n = len(ring)
    i, j = best_edge, (best_edge + 1) % n
    hit = np.array([best_x, my])
    for k in (i, j):
        if np.array_equal(ring_pts[k], hit):
            return _best_occurrence(points, ring, ring[k], m)
    p = i if ring_pts[i, 0] > ring_pts[j, 0] else j     # the edge's endpoint further along +x
    px, py = ring_pts[p]
    # Reflex vertices inside the triangle (m, hit, p) would block the view: take the one
    # making the smallest angle with the ray (then the nearest).
    tri = np.array([[mx, my], hit, [px, py]])
    best, best_key = ring[p], (abs(math.atan2(py - my, px - mx)), math.hypot(px - mx, py - my))
    for k in range(n):
        q = ring_pts[k]
        if ring[k] == ring[p] or not _reflex(ring_pts[k - 1], q, ring_pts[(k + 1) % n]):
            continue
        if _in_triangle(tri, q):
            key = (abs(math.atan2(q[1] - my, q[0] - mx)), math.hypot(q[0] - mx, q[1] - my))
            if key < best_key:
                best, best_key = ring[k], key
    return _best_occurrence(points, ring, best, m)


def _best_occurrence(points: np.ndarray, ring: list[int], vertex: int, m: int) -> int:
    """The position of `vertex` in `ring` (it may occur twice after earlier bridges) whose
    interior corner contains the direction towards m."""
    spots = [k for k, v in enumerate(ring) if v == vertex]
    if len(spots) == 1:
        return spots[0]
    n = len(ring)
    target = points[m]
    for k in spots:
        a, b, c = points[ring[k - 1]], points[ring[k]], points[ring[(k + 1) % n]]
        if _in_corner(a, b, c, target):
            return k
    return spots[0]


def _in_corner(a, b, c, p) -> bool:
    """Whether direction b->p lies inside the interior corner a-b-c of a CCW ring."""
    if _cross(a, b, c) >= 0:     # convex corner: left of both edges
        return _orient(a, b, p) >= 0 and _orient(b, c, p) >= 0
    return _orient(a, b, p) >= 0 or _orient(b, c, p) >= 0   # reflex: left of either


def _orient(a, b, p) -> float:
    return float((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]))


def _reflex(a, b, c) -> bool:
    return _cross(a, b, c) < 0


def _in_triangle(tri: np.ndarray, q: np.ndarray) -> bool:
    a, b, c = tri
    d1, d2, d3 = _orient(a, b, q), _orient(b, c, q), _orient(c, a, q)
    neg = d1 < 0 or d2 < 0 or d3 < 0
    pos = d1 > 0 or d2 > 0 or d3 > 0
    return not (neg and pos)


# ------------------------------------------------------------------------ ear clipping

def _ear_clip(points: np.ndarray, ring: list[int], eps: float) -> list[list[int]]:
    """Triangles (CCW index triples) of the weakly simple CCW ring, by ear clipping."""
    ring = list(ring)
    out: list[list[int]] = []
    stall = 0
    i = 0
    while len(ring) > 3:
        n = len(ring)
        i %= n
        ia, ib, ic = ring[i - 1], ring[i], ring[(i + 1) % n]
        a, b, c = points[ia], points[ib], points[ic]
        turn = _cross(a, b, c)
        if abs(turn) <= eps and ia != ic:        # a straight or zero-width corner: no area
            del ring[i]
            stall = 0
            continue
        if turn > eps and _is_ear(points, ring, i):
            out.append([ia, ib, ic])
            del ring[i]
            stall = 0
            continue
        i += 1
        stall += 1
        if stall > n:
            raise DecompositionError("could not triangulate the outline (it may cross itself "
                                     "or have a hole touching its boundary)")
    if len(ring) == 3 and _cross(*points[ring]) > eps:
        out.append(ring)
    return out


def _is_ear(points: np.ndarray, ring: list[int], i: int) -> bool:
    """No other ring vertex lies inside or on the triangle at ring[i] (copies of its own three
    vertices, from bridges, excepted)."""
    n = len(ring)
    tri = points[[ring[i - 1], ring[i], ring[(i + 1) % n]]]
    others = points[ring]
    a, b, c = tri
    d1 = (b[0] - a[0]) * (others[:, 1] - a[1]) - (b[1] - a[1]) * (others[:, 0] - a[0])
    d2 = (c[0] - b[0]) * (others[:, 1] - b[1]) - (c[1] - b[1]) * (others[:, 0] - b[0])
    d3 = (a[0] - c[0]) * (others[:, 1] - c[1]) - (a[1] - c[1]) * (others[:, 0] - c[0])
    inside = (d1 >= 0) & (d2 >= 0) & (d3 >= 0)
    corner = np.zeros(len(others), dtype=bool)
    for v in tri:
        corner |= (others[:, 0] == v[0]) & (others[:, 1] == v[1])
    if not np.any(inside & ~corner):
        return _diagonal_clear(points, ring, i)
    return False


def _diagonal_clear(points: np.ndarray, ring: list[int], i: int) -> bool:
    """The new edge ring[i-1] -> ring[i+1] meets no ring edge except at shared endpoints (a
    check needed for the bridged, weakly simple ring, whose copies of a vertex coincide)."""
    n = len(ring)
    p, q = points[ring[i - 1]], points[ring[(i + 1) % n]]
    a = points[ring]
    b = np.roll(a, -1, axis=0)
    shares = (np.all(a == p, axis=1) | np.all(a == q, axis=1) | np.all(b == p, axis=1)
              | np.all(b == q, axis=1))
    keep = ~shares
    if not keep.any():
        return True
    m = int(keep.sum())
    hit = _segments_meet(np.repeat(p[None], m, 0), np.repeat(q[None], m, 0), a[keep], b[keep])
    return not hit.any()


# ------------------------------------------------------------------------ Hertel-Mehlhorn

def _merge(points: np.ndarray, triangles: list[list[int]], eps: float) -> list[list[int]]:
    """Greedily remove diagonals between pieces while the merged piece stays convex."""
    pieces: dict[int, list[int]] = {k: list(t) for k, t in enumerate(triangles)}
    owner: dict[tuple[int, int], int] = {}
    for k, t in pieces.items():
        for u, v in zip(t, t[1:] + t[:1]):
            owner[(u, v)] = k
    changed = True
    while changed:
        changed = False
        for (u, v), ka in list(owner.items()):
            kb = owner.get((v, u))
            if kb is None or ka == kb or owner.get((u, v)) != ka:
                continue
            merged = _joined(pieces[ka], pieces[kb], u, v)
            if merged is None or not _is_convex(points[merged], eps):
                continue
            for x, y in zip(pieces[kb], pieces[kb][1:] + pieces[kb][:1]):
                owner.pop((x, y), None)
            for x, y in zip(pieces[ka], pieces[ka][1:] + pieces[ka][:1]):
                owner.pop((x, y), None)
            del pieces[kb]
            pieces[ka] = merged
            for x, y in zip(merged, merged[1:] + merged[:1]):
                owner[(x, y)] = ka
            changed = True
    return list(pieces.values())


def _joined(a: list[int], b: list[int], u: int, v: int) -> list[int] | None:
    """Piece a (holding edge u->v) and piece b (holding v->u) as one ring without that edge."""
    try:
        ia = next(k for k in range(len(a)) if a[k] == v and a[k - 1] == u)
        ib = next(k for k in range(len(b)) if b[k] == u and b[k - 1] == v)
    except StopIteration:
        return None
    ra = a[ia:] + a[:ia]          # v ... u
    rb = b[ib:] + b[:ib]          # u ... v
    merged = ra + rb[1:-1]
    return merged if len(set(merged)) == len(merged) else None


def _strip_straight(ring: np.ndarray, eps: float) -> np.ndarray:
    """A convex piece without its straight-through vertices (merges leave some)."""
    keep = list(ring)
    k = 0
    while len(keep) > 3 and k < len(keep):
        if abs(_cross(keep[k - 1], keep[k], keep[(k + 1) % len(keep)])) <= eps:
            del keep[k]
        else:
            k += 1
    return np.array(keep, dtype=float)
