"""World checks of a path for the robot's footprint, timed, and SE(2) curve connections."""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from navfw.footprint import Footprint
from navfw.pose import Pose
from navfw.types import Problem


class PathChecker:
    """Pose and motion checks of path rows against a problem's world for its footprint: at the
    row's heading for SE(2) rows, the planar footprint (bounding disc) for rows without one.
    Counts the seconds spent in world queries (`collision_time_s`)."""

    def __init__(self, problem: Problem, width: int) -> None:
        self.world = problem.world
        self.footprint: Footprint = problem.footprint if width == 3 else problem.planar_footprint
        self.collision_time_s = 0.0

    @staticmethod
    def pose(row: Any) -> Pose:
        return Pose(float(row[0]), float(row[1]), float(row[2])) if len(row) > 2 else Pose(float(row[0]), float(row[1]))

    def pose_hit(self, row: Any) -> str | None:
        """What the footprint at `row` hits, or None."""
        t = time.perf_counter()
        try:
            return self.world.collision(self.pose(row), self.footprint)
        finally:
            self.collision_time_s += time.perf_counter() - t

    def motion_hit(self, a: Any, b: Any) -> str | None:
        """What the straight motion a -> b hits, or None."""
        t = time.perf_counter()
        try:
            contact = self.world.motion_contact(self.pose(a), self.pose(b), self.footprint)
            return None if contact is None else contact.obstacle
        finally:
            self.collision_time_s += time.perf_counter() - t

    def rows_free(self, rows: np.ndarray) -> bool:
        """Whether every row and every motion between consecutive rows is free."""
        return self.first_hit(rows) is None

    def first_hit(self, rows: np.ndarray) -> tuple[int, str] | None:
        """(index, what) of the first row whose pose or incoming motion collides, or None."""
        for i, row in enumerate(rows):
            hit = self.pose_hit(row)
            if hit is None and i > 0:
                hit = self.motion_hit(rows[i - 1], row)
            if hit is not None:
                return i, hit
        return None


def reverses(path: np.ndarray) -> bool:
    """Whether an SE(2) path drives backwards somewhere (so Reeds-Shepp, not Dubins, curves)."""
    p = np.asarray(path, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2:
        return False
    step = np.diff(p[:, :2], axis=0)
    turn = np.arctan2(np.sin(np.diff(p[:, 2])), np.cos(np.diff(p[:, 2])))
    mid = p[:-1, 2] + turn / 2.0
    along = step[:, 0] * np.cos(mid) + step[:, 1] * np.sin(mid)
    return bool(np.any(along < -1e-9))


def curve_between(a: np.ndarray, b: np.ndarray, radius: float, reverse: bool, step: float) -> np.ndarray:
    """Rows [x, y, theta] of the shortest Dubins (or, with `reverse`, Reeds-Shepp) curve of
    `radius` from pose a to pose b, at most `step` apart, both ends included (b's heading exact)."""
    from navfw.se2 import curves

    x, y, phi = curves.relative(float(a[0]), float(a[1]), float(a[2]), float(b[0]), float(b[1]),
                                float(b[2]), radius)
    steer = np.zeros(curves.MAX_SEGMENTS, dtype=np.int64)
    lengths = np.zeros(curves.MAX_SEGMENTS)
    total = (curves.reeds_shepp if reverse else curves.dubins)(x, y, phi, steer, lengths)
    if not math.isfinite(total):
        return np.empty((0, 3))
    rows = curves.walk(float(a[0]), float(a[1]), float(a[2]), steer, lengths, radius, step)
    rows = np.asarray(rows, dtype=float)
    rows[:, 2] = np.arctan2(np.sin(rows[:, 2]), np.cos(rows[:, 2]))
    rows[-1] = b
    return rows


def polyline_length(rows: np.ndarray) -> float:
    """Length of the rows' (x, y) polyline."""
    if len(rows) < 2:
        return 0.0
    return float(np.hypot(*np.diff(rows[:, :2], axis=0).T).sum())
