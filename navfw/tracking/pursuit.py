"""Pure pursuit's geometry: the robot projected onto a path and the look-ahead point it pursues.
The controller `pure-pursuit` (navfw.controllers.pure_pursuit) registers the class.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Tracking:
    """The robot's projection onto a path and the look-ahead point it pursues."""

    point: tuple[float, float]
    remaining: float  # path length from `point` to the end
    offset: float  # distance from the robot to the path
    beyond_first: bool  # whether the projection lies past the current waypoint
    index: int = 0      # the segment the robot projects onto


class Polyline:
    """A path as Python floats with the length left after each vertex (built once per path)."""

    def __init__(self, path: np.ndarray) -> None:
        self.points: list[tuple[float, float]] = [(float(p[0]), float(p[1])) for p in np.asarray(path)]
        seg = np.hypot(*np.diff(np.asarray(path, dtype=float).reshape(-1, 2), axis=0).T)
        self.after: list[float] = np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]]).tolist()


def track(path: np.ndarray | Polyline, x: float, y: float, distance: float, window: float,
          first: int = 0, start: int = 0) -> Tracking:
    """Project (x, y) onto `path` (segments from `start` on, starting within `window` of arc
    length), then find the first point after the projection at least `distance` from (x, y).

    `beyond_first` tells whether the projection lies past vertex `first` (the current waypoint)."""
    line = path if isinstance(path, Polyline) else Polyline(path)
    pts, after = line.points, line.after
    start = min(max(start, 0), max(len(pts) - 2, 0))
    best, best_i, best_t = math.inf, start, 0.0
    arc = 0.0
    for i in range(start, len(pts) - 1):
        (px, py), (qx, qy) = pts[i], pts[i + 1]
        ex, ey = qx - px, qy - py
        a = ex * ex + ey * ey
        t = 0.0 if a == 0.0 else min(1.0, max(0.0, ((x - px) * ex + (y - py) * ey) / a))
        d = math.hypot(px + t * ex - x, py + t * ey - y)
        if d < best:
            best, best_i, best_t = d, i, t
        arc += math.sqrt(a)
        if arc > window:
            break
    if len(pts) == 1:
        best = math.hypot(pts[0][0] - x, pts[0][1] - y)
    (px, py) = pts[best_i]
    if len(pts) > 1:
        qx, qy = pts[best_i + 1]
        px, py = px + best_t * (qx - px), py + best_t * (qy - py)
    beyond = best_i > first or (best_i == first and best_t > 0.0)
    nxt = best_i + 1
    if best >= distance:
        left = (math.hypot(pts[nxt][0] - px, pts[nxt][1] - py) + after[nxt]) if nxt < len(pts) else 0.0
        return Tracking((px, py), left, best, beyond, best_i)
    for i in range(nxt, len(pts)):
        qx, qy = pts[i]
        if math.hypot(qx - x, qy - y) >= distance:
            # The segment leaves the circle once: solve |p + t (q - p) - c| = distance for t.
            ex, ey = qx - px, qy - py
            fx, fy = px - x, py - y
            a = ex * ex + ey * ey
            b = 2.0 * (fx * ex + fy * ey)
            c = fx * fx + fy * fy - distance * distance
            t = min(max((-b + math.sqrt(max(b * b - 4.0 * a * c, 0.0))) / (2.0 * a), 0.0), 1.0)
            return Tracking((px + t * ex, py + t * ey), (1.0 - t) * math.sqrt(a) + after[i],
                            best, beyond, best_i)
        px, py = qx, qy
    return Tracking((px, py), 0.0, best, beyond, best_i)
