"""The SE(2) / Dubins / Reeds-Shepp motion check in readable Python: where it samples, why that
is exact, and the grown footprint it tests (the reference of navfw.ompl.curve_kernel).

**The poses.** A motion is OMPL's curve from a to b (curve_kernel.segments: up to five arcs of
the turning radius rho and straight pieces; SE(2): one straight piece whose heading turns
linearly the short way). Each piece of arc length L and heading change |dtheta| (L / rho on an
arc) gets n = ceil((L + R |dtheta|) / step) equal intervals, R being the footprint's reach
(its farthest point from the reference point; 0 for a disc, which turning does not move).
The first and the last interval of the whole motion are then halved. The sample poses, a and b
included, are the plan's rows (readout.pose_rows), so a curve piece lies between every two
consecutive rows: cusps and junctions are rows.

**The bound.** Take consecutive samples P_i, P_{i+1} on one piece, arc length ds and heading
change dth apart. A footprint point at body offset r (|r| <= R) is at w(s) = c(s) + Rot(theta(s)) r,
so |dw/ds| <= |c'(s)| + |theta'(s)| |r| and its path between the samples is at most
l = ds + R |dth| <= step long. Every point of a path of length l lies within l / 2 of one of its
ends (along the path, so in the plane too). Hence the footprint anywhere between the samples
lies inside the union of the footprints at P_i and P_{i+1}, each grown by l / 2 (Minkowski sum
with a disc). The interior samples are tested with the footprint grown by step / 2 >= l / 2;
the end states a and b are tested as they are (OMPL's start state is valid, b by the world's
own query), so their neighbouring intervals, halved to length <= step / 2, are covered wholly
by the grown footprint at the adjacent sample (its growth step / 2 >= the whole l). The grown
footprint is the regular octagon around the disc of radius r + step / 2 (every world's polygon
test is exact, while a disc test may look the reference point up in a raster, as a grid's does), or the
polygon with every edge pushed out by step / 2 (it contains the polygon's Minkowski sum with
that disc). So a motion this check passes keeps
the true footprint clear of every obstacle by the world's planning margin: no false "valid",
at any pose between samples. The same holds for the straight motion between two consecutive
rows (what navfw.validity and an independent checker interpolate): its chord is no longer
than the arc and its heading turns at most |dth|, so its points move at most l too. The
reference point stays in the world's bounds: interior samples must be inside them shrunk by
step / 2 (the reference point moves at most ds <= step between samples).

**How conservative.** Obstacles closer than step / 2 to the footprint (2.5 cm at the usual 5 cm
step) block a motion; the polygon's corners are pushed out by at most step / 2 / cos(half the
corner's turn). The suite car (4.2 x 2.4 m) keeps 0.3 m a side in a 3 m aisle.
"""

from __future__ import annotations

import math
from typing import Any, Callable

from navfw.footprint import Disc, Footprint, Polygon

KIND = {"se2": 0, "dubins": 1, "reeds-shepp": 2}


def grown_footprint(footprint: Footprint, margin: float, polygonal: bool = False) -> Footprint:
    """A footprint containing every point within `margin` of `footprint`: a disc of radius +
    margin (with `polygonal`, the regular octagon around that disc, for a world whose disc test
    may be a raster lookup rather than exact, as a grid's is), or the convex polygon with each edge
    moved out by `margin` (its vertices where the moved edges meet)."""
    if isinstance(footprint, Disc):
        radius = footprint.radius + margin
        if not polygonal:
            return Disc(radius)
        corner = radius / math.cos(math.pi / 8)
        return Polygon(tuple((corner * math.cos((k + 0.5) * math.pi / 4),
                              corner * math.sin((k + 0.5) * math.pi / 4)) for k in range(8)))
    if not isinstance(footprint, Polygon):
        raise TypeError(f"no grown form of a {type(footprint).__name__} footprint")
    v = footprint.vertices                       # counter-clockwise (Polygon's invariant)
    k = len(v)
    normals = []
    for i in range(k):
        (x0, y0), (x1, y1) = v[i], v[(i + 1) % k]
        length = math.hypot(x1 - x0, y1 - y0)
        normals.append(((y1 - y0) / length, -(x1 - x0) / length))   # outward for ccw
    out = []
    for i in range(k):
        (ax, ay), (bx, by) = normals[i - 1], normals[i]
        scale = margin / (1.0 + ax * bx + ay * by)
        out.append((v[i][0] + (ax + bx) * scale, v[i][1] + (ay + by) * scale))
    return Polygon(tuple(out))


def rotation_reach(footprint: Footprint) -> float:
    """How far the footprint's farthest point is from the reference point, for turning: 0 for a
    disc (turning does not move it), else the bounding radius."""
    return 0.0 if isinstance(footprint, Disc) else float(footprint.bounding_radius)


def layout(kind: int, a: tuple[float, float, float], b: tuple[float, float, float],
           radius: float, step: float, reach: float) -> list[tuple[int, float, int]]:
    """(steer, signed length in radius units (SE(2): metres, heading change), intervals) per
    non-empty piece of the motion (curve_kernel.segments gives the pieces, OMPL's word)."""
    import numpy as np

    from navfw.ompl import curve_kernel

    steer = np.zeros(5, dtype=np.int64)
    lengths = np.zeros(5)
    curve_kernel.segments(kind, *a, *b, radius, steer, lengths)
    if kind == 0:
        dist, turn = float(lengths[0]), float(lengths[1])
        if dist == 0.0 and turn == 0.0:
            return []
        return [(curve_kernel.TURNING, turn, max(1, math.ceil((dist + reach * abs(turn)) / step)))]
    pieces = []
    for s, length in zip(steer.tolist(), lengths.tolist()):
        if length == 0.0:
            continue
        travel = abs(length) * radius + (reach * abs(length) if s != 0 else 0.0)
        pieces.append((int(s), float(length), max(1, math.ceil(travel / step))))
    return pieces


def sample_fractions(pieces: list[tuple[int, float, int]]) -> list[tuple[int, float]]:
    """(piece, fraction of it) of every sample pose, a = (0, 0.0) first, b last: each piece's
    interval ends, the first and last interval of the motion halved."""
    if not pieces:
        return [(0, 0.0)]
    out = [(0, 0.0)]
    for k, (_, _, n) in enumerate(pieces):
        out += [(k, j / n) for j in range(1, n + 1)]
    first_n, last_n = pieces[0][2], pieces[-1][2]
    last = (len(pieces) - 1, (last_n - 0.5) / last_n)
    out.insert(1, (0, 0.5 / first_n))
    if len(out) > 3:              # more than one interval: halve the last one too
        out.insert(len(out) - 1, last)
    return out


def _advance(p: tuple[float, float, float], steer: int, v: float) -> tuple[float, float, float]:
    """OMPL's interpolation step of v (radius units) from p on a piece, radius 1."""
    x, y, th = p
    if steer == 1:
        return x + math.sin(th + v) - math.sin(th), y - math.cos(th + v) + math.cos(th), th + v
    if steer == -1:
        return x - math.sin(th - v) + math.sin(th), y + math.cos(th - v) - math.cos(th), th - v
    return x + v * math.cos(th), y + v * math.sin(th), th


def wrap(theta: float) -> float:
    """OMPL's SO2 bounds: theta into [-pi, pi)."""
    v = math.fmod(theta, 2.0 * math.pi)
    if v < -math.pi:
        v += 2.0 * math.pi
    elif v >= math.pi:
        v -= 2.0 * math.pi
    return v


def sample_poses(kind: int, a: tuple[float, float, float], b: tuple[float, float, float],
                 radius: float, step: float, reach: float) -> list[tuple[float, float, float]]:
    """The motion's sample poses (x, y, theta), a first and b last, exactly as given."""
    pieces = layout(kind, a, b, radius, step, reach)
    fractions = sample_fractions(pieces)
    starts = [(0.0, 0.0, a[2])]
    for s, length, _ in pieces[:-1]:
        starts.append(_advance(starts[-1], s, length))
    out = []
    for k, f in fractions[1:-1]:
        s, length, _ = pieces[k]
        if kind == 0:
            out.append((a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, wrap(a[2] + length * f)))
            continue
        x, y, th = _advance(starts[k], s, length * f)
        out.append((x * radius + a[0], y * radius + a[1], wrap(th)))
    return [tuple(a)] + out + ([tuple(b)] if pieces else [])


def sample_params(kind: int, a: tuple[float, float, float], b: tuple[float, float, float],
                  radius: float, step: float, reach: float) -> list[float]:
    """OMPL's interpolation parameter t (arc length / length; SE(2): the fraction) of each
    sample pose, for comparing with `space.interpolate` (the tests)."""
    pieces = layout(kind, a, b, radius, step, reach)
    if kind == 0 or not pieces:
        return [f for _, f in sample_fractions(pieces)]
    total = sum(abs(length) for _, length, _ in pieces)
    before = [sum(abs(p[1]) for p in pieces[:k]) for k in range(len(pieces))]
    return [(before[k] + f * abs(pieces[k][1])) / total for k, f in sample_fractions(pieces)]


def motion_free(kind: int, a: tuple[float, float, float], b: tuple[float, float, float],
                radius: float, step: float, reach: float, grown_free: Callable[..., bool],
                bounds: Any) -> tuple[bool, int]:
    """(free, poses tested): every sample strictly between a and b has its reference point in
    `bounds` (xmin, xmax, ymin, ymax) shrunk by step / 2 and `grown_free` (the world's pose
    query for the footprint grown by step / 2) true; every 8th first, as the kernel."""
    inner = sample_poses(kind, a, b, radius, step, reach)[1:-1]
    half = 0.5 * step
    x0, x1, y0, y1 = bounds[0] + half, bounds[1] - half, bounds[2] + half, bounds[3] - half
    order = [i for i in range(1, len(inner) + 1) if i % 8 == 0] + \
            [i for i in range(1, len(inner) + 1) if i % 8]
    for tested, i in enumerate(order, start=1):
        x, y, th = inner[i - 1]
        if not (x0 <= x <= x1 and y0 <= y <= y1) or not grown_free(x, y, th):
            return False, tested
    return True, len(order)
