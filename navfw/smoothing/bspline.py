"""OMPL's PathSimplifier::smoothBSpline, on navfw path rows with the world's checks."""

from __future__ import annotations

import math

import numpy as np

from navfw.smoothing.checks import PathChecker


def smooth_bspline(rows: np.ndarray, checker: PathChecker, steps: int, min_change: float,
                   max_rows: int) -> np.ndarray:
    """`steps` rounds of: subdivide (up to `max_rows` rows), then move every interior row halfway
    towards its neighbours' midpoint where the row and both motions it changes are free; stop
    early when no row moved more than `min_change` metres."""
    rows = np.array(rows, dtype=float)
    for _ in range(steps):
        if 2 * len(rows) - 1 <= max_rows:
            rows = subdivide(rows, checker)
        moved = 0.0
        for i in range(1, len(rows) - 1):
            target = blend(rows[i], blend(rows[i - 1], rows[i + 1], 0.5), 0.5)
            if (checker.pose_hit(target) is None and checker.motion_hit(rows[i - 1], target) is None
                    and checker.motion_hit(target, rows[i + 1]) is None):
                moved = max(moved, math.dist(rows[i][:2], target[:2]))
                rows[i] = target
        if moved <= min_change:
            break
    return rows


def blend(a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
    """The row at fraction t from a to b (a heading turns the short way)."""
    out = a + (b - a) * t
    if len(a) == 3:
        turn = math.atan2(math.sin(b[2] - a[2]), math.cos(b[2] - a[2]))
        out[2] = math.atan2(math.sin(a[2] + turn * t), math.cos(a[2] + turn * t))
    return out


def subdivide(rows: np.ndarray, checker: PathChecker) -> np.ndarray:
    """The rows with the midpoint of every segment inserted (OMPL's PathGeometric::subdivide),
    except a midpoint the world calls blocked (a grid path's diagonal step through the corner
    of two blocked cells: free as a motion, its midpoint on the blocked corner)."""
    out = [rows[0]]
    for a, b in zip(rows[:-1], rows[1:]):
        mid = blend(a, b, 0.5)
        if checker.pose_hit(mid) is None:
            out.append(mid)
        out.append(b)
    return np.asarray(out)
