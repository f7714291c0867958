"""Small exact 2-D geometry helpers used by worlds and by tests' independent checks."""

from __future__ import annotations

import math

import numpy as np


def path_points(path) -> np.ndarray:
    """The (N, 2) points of a path given as rows [x, y] or SE(2) rows [x, y, theta]."""
    p = np.asarray(path, dtype=float)
    if p.size == 0:
        return np.empty((0, 2))
    if p.ndim == 2 and p.shape[1] == 3:
        return p[:, :2]
    return p.reshape(-1, 2)


def segment_point_distance(a: np.ndarray, b: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distance from each of `points` (M, 2) to each segment a[i]-b[i]; shape (N, M)."""
    a = np.asarray(a, dtype=float).reshape(-1, 1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 1, 2)
    p = np.asarray(points, dtype=float).reshape(1, -1, 2)
    ab = b - a
    denom = np.sum(ab * ab, axis=2)
    t = np.where(denom > 0, np.sum((p - a) * ab, axis=2) / np.where(denom > 0, denom, 1.0), 0.0)
    t = np.clip(t, 0.0, 1.0)
    closest = a + t[..., None] * ab
    return np.hypot(*(p - closest).transpose(2, 0, 1))


def point_segment_distance(a, b, c) -> float:
    """Distance from point c to the segment a-b (plain floats: a scalar hot path)."""
    ax, ay, bx, by, cx, cy = a[0], a[1], b[0], b[1], c[0], c[1]
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((cx - ax) * dx + (cy - ay) * dy) / length2))
    return math.hypot(ax + t * dx - cx, ay + t * dy - cy)


def first_disc_hit(polyline: np.ndarray, centers: np.ndarray, radii: np.ndarray | float) -> tuple[int, int] | None:
    """First segment of a polyline that comes closer than radii[j] to centre j.

    Returns (index of the segment's end point, j) or None. A single point is checked alone.
    """
    polyline = np.asarray(polyline, dtype=float).reshape(-1, 2)
    if len(centers) == 0 or len(polyline) == 0:
        return None
    radii = np.broadcast_to(np.asarray(radii, dtype=float), (len(centers),))
    if len(polyline) == 1:
        d = np.hypot(*(polyline[0] - np.asarray(centers)).T)[None, :]
        offset = 0
    else:
        d = segment_point_distance(polyline[:-1], polyline[1:], centers)
        offset = 1
    hits = d < radii[None, :]
    rows = np.nonzero(hits.any(axis=1))[0]
    if len(rows) == 0:
        return None
    i = int(rows[0])
    return i + offset, int(np.argmax(hits[i]))
