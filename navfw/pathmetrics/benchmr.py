"""Bench-MR's path-quality metrics (Heiden et al., RA-L 2021), as its source defines them.

Every metric reads the path's (x, y) points after Bench-MR's interpolation (`interpolated`):
OMPL's PathGeometric::interpolate(500), which spreads up to 500 states along the path, each
segment receiving a share proportional to its length; a path of more than 500 states is used
as it is. navfw's paths are straight segments between their rows (SE(2) planners return rows
sampled densely along their curves), so the new states lie on those segments.

- `length`: the sum of the segment lengths (m).
- `max_curvature`: the largest 1/R over point triples (p1, p2, p3), R the radius of the circle
  through them (1/m). Triples are taken as Bench-MR walks them: p1 is a point, p2 the first
  later point at least 0.3 m from p1, p3 the first later point at least 0.3 m from p2; the
  next triple starts at the point after p3. Triples with a repeated point, or with p1 == p3,
  are skipped; collinear triples have curvature 0.
- `normalized_curvature`: the sum over the same triples of 1/R times (|p1 p2| + |p2 p3|) (no
  unit: radians-like, the curvature integrated along the path).
- `aol` (angle over length): the sum of |yaw change| between consecutive segments (yaw the
  segment's direction, the change wrapped into [-pi, pi]) divided by the length (rad/m);
  repeated points are skipped.
- `cusps`: the number of those yaw changes larger than 60 degrees.
"""

from __future__ import annotations

import math

import numpy as np


#: Bench-MR's interpolation_limit: paths interpolated to this many states, longer ones kept.
INTERPOLATION_STATES = 500
#: Bench-MR's spacing of curvature triples (metres between p1, p2 and p3).
TRIPLE_SPACING = 0.3
#: Bench-MR's cusp_angle_threshold (radians).
CUSP_ANGLE = math.radians(60.0)


def interpolated(path: np.ndarray, count: int = INTERPOLATION_STATES) -> np.ndarray:
    """The path's rows after OMPL's PathGeometric::interpolate(count) (see module): [x, y], or
    [x, y, theta] with the heading turning the short way along each segment."""
    p = np.asarray(path, dtype=float)
    if p.size == 0:
        return np.empty((0, 2))
    p = p.reshape(len(p), -1)
    if p.shape[1] == 3:
        p = p.copy()
        p[1:, 2] = p[0, 2] + np.cumsum(np.arctan2(np.sin(np.diff(p[:, 2])), np.cos(np.diff(p[:, 2]))))
    n = len(p)
    if n < 2 or n > count:
        return p.copy()
    seg = np.hypot(*np.diff(p[:, :2], axis=0).T)
    remaining = float(seg.sum())
    out = []
    left = count
    for i in range(n - 1):
        out.append(p[i])
        room = left + i - n          # states that may still go inside this segment
        if room > 0:
            if i + 1 == n - 1:
                inside = room
            else:
                share = (left * seg[i] / remaining) if remaining > 0 else 0.0
                inside = int(math.floor(0.5 + share)) + 1 - 2
                inside = min(max(inside, 0), room)
            if inside:
                t = np.arange(1, inside + 1)[:, None] / (inside + 1)
                out.extend(p[i] + (p[i + 1] - p[i]) * t)
            left -= inside + 1
            remaining -= seg[i]
        else:
            left -= 1
    out.append(p[-1])
    rows = np.asarray(out, dtype=float)
    if rows.shape[1] == 3:
        rows[:, 2] = np.arctan2(np.sin(rows[:, 2]), np.cos(rows[:, 2]))
    return rows


def length(points: np.ndarray) -> float:
    """Sum of segment lengths of (N, 2) points."""
    if len(points) < 2:
        return 0.0
    return float(np.hypot(*np.diff(points, axis=0).T).sum())


def circle_curvature(p1: np.ndarray, p2: np.ndarray, p3: np.ndarray) -> float:
    """1 / radius of the circle through three points (0 when they are collinear)."""
    a, b, c = math.dist(p1, p2), math.dist(p2, p3), math.dist(p1, p3)
    cross = abs((p2[0] - p1[0]) * (p3[1] - p1[1]) - (p2[1] - p1[1]) * (p3[0] - p1[0]))
    if a * b * c == 0.0:
        return 0.0
    return 2.0 * cross / (a * b * c)      # 1/R = 4 * area / (abc), area = cross / 2


def curvature_triples(points: np.ndarray) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """The (p1, p2, p3) triples Bench-MR's curvature metrics visit (see module)."""
    rows = np.asarray(points, dtype=float)
    pts = [tuple(map(float, row)) for row in rows]     # math.dist on tuples is fast
    triples = []
    n = len(pts)
    i = 0
    while i < n - 2:
        j = i + 1
        while j < n and math.dist(pts[i], pts[j]) < TRIPLE_SPACING:
            j += 1
        k = j + 1
        while k < n and math.dist(pts[j], pts[k]) < TRIPLE_SPACING:
            k += 1
        if k >= n:
            break
        first = i
        i = k + 1
        if pts[first] == pts[j] or pts[j] == pts[k] or pts[first] == pts[k]:
            continue
        triples.append((rows[first], rows[j], rows[k]))
    return triples


def max_curvature(points: np.ndarray) -> float:
    """Bench-MR's maximum curvature (1/m) of interpolated points; 0 for fewer than 3."""
    return max((circle_curvature(*t) for t in curvature_triples(points)), default=0.0)


def normalized_curvature(points: np.ndarray) -> float:
    """Bench-MR's normalized curvature: sum of curvature x (|p1 p2| + |p2 p3|) over the triples."""
    return float(sum(circle_curvature(p1, p2, p3) * (math.dist(p1, p2) + math.dist(p2, p3))
                     for p1, p2, p3 in curvature_triples(points)))


def yaw_changes(points: np.ndarray) -> np.ndarray:
    """|wrapped change| of the segment direction at every interior point, repeated points skipped."""
    if len(points) < 2:
        return np.empty(0)
    keep = np.concatenate(([True], np.any(np.diff(points, axis=0) != 0.0, axis=1)))
    q = points[keep]
    if len(q) < 3:
        return np.empty(0)
    d = np.diff(q, axis=0)
    yaw = np.arctan2(d[:, 1], d[:, 0])
    change = np.diff(yaw)
    return np.abs(np.arctan2(np.sin(change), np.cos(change)))


def aol(points: np.ndarray) -> float | None:
    """Angle over length (rad/m); None for a path of zero length."""
    total = length(points)
    if total <= 0.0:
        return None
    return float(yaw_changes(points).sum() / total)


def cusps(points: np.ndarray, threshold: float = CUSP_ANGLE) -> int:
    """How many yaw changes exceed `threshold` (radians; Bench-MR: 60 degrees)."""
    return int(np.count_nonzero(yaw_changes(points) > threshold))
