"""Whether a returned path is valid for the robot: the world's own trajectory check for the true
footprint (no planning inflation) along the path.

Why: a planner's status says what the planner believes; a comparison must also say whether the
path it returned is one the robot can occupy. The run, the bench records and the Python API all
judge a path here, so a bench record and `navfw run` agree on the same path.

A path with headings ([x, y, theta] rows) is checked pose by pose and along the straight motions
between consecutive poses (the heading turning the short way), by `World.trajectory_collision`.
A path without headings ([x, y] rows) places a footprint that is not a disc the way a robot
following it does: facing along each segment, turning on the spot at each waypoint in between.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from navfw.footprint import Disc, Footprint


@dataclass(frozen=True)
class PathCheck:
    """The verdict on one path: `valid` None when there is no path to judge; else whether the
    footprint is free along it, and where it first collides (waypoint index, what it hit)."""

    valid: bool | None
    first_waypoint: int | None = None
    obstacle: str | None = None

    def describe(self) -> str:
        """One line for summaries: 'valid', 'no path', or where the path collides."""
        if self.valid is None:
            return "no path"
        if self.valid:
            return "valid"
        return f"INVALID: collides with {self.obstacle} at waypoint {self.first_waypoint}"


NO_PATH = PathCheck(None)


def check_path(world: Any, path: Any, footprint: Footprint | None = None) -> PathCheck:
    """The world's own check of `footprint` (default: a point) along `path` (rows [x, y] or
    [x, y, theta]); PathCheck(None) for an empty path."""
    points = np.asarray(path, dtype=float)
    if points.ndim != 2 or len(points) == 0:
        return NO_PATH
    footprint = footprint if footprint is not None else Disc(0.0)
    poses, waypoint = driven_poses(points, footprint)
    hit = world.trajectory_collision(poses, footprint)
    if hit is None:
        return PathCheck(True)
    index, obstacle = hit
    return PathCheck(False, int(waypoint[index]), str(obstacle))


def driven_poses(points: np.ndarray, footprint: Footprint) -> tuple[np.ndarray, np.ndarray]:
    """The poses a robot occupies along `points`, and for each the waypoint it belongs to.

    Rows with headings, or any path for a disc, are used as they are; a headingless path for a
    polygon gets the heading of travel of each segment, with a turn on the spot at every
    waypoint where the direction changes (and no heading change over zero-length segments)."""
    if points.shape[1] >= 3 or isinstance(footprint, Disc) or len(points) < 2:
        return points[:, :3] if points.shape[1] >= 3 else points[:, :2], np.arange(len(points))
    headings = _segment_headings(points[:, :2])
    rows, owner = [], []
    for i in range(len(points) - 1):
        x, y = points[i, :2]
        if i > 0 and headings[i] != headings[i - 1]:
            rows.append((x, y, headings[i - 1]))
            owner.append(i)
        rows.append((x, y, headings[i]))
        owner.append(i)
    rows.append((points[-1, 0], points[-1, 1], headings[-1]))
    owner.append(len(points) - 1)
    return np.asarray(rows, dtype=float), np.asarray(owner, dtype=np.int64)


def _segment_headings(xy: np.ndarray) -> list[float]:
    """The direction of each segment; a zero-length one keeps the previous (or next) heading."""
    raw: list[float | None] = []
    for a, b in zip(xy[:-1], xy[1:]):
        dx, dy = float(b[0] - a[0]), float(b[1] - a[1])
        raw.append(math.atan2(dy, dx) if math.hypot(dx, dy) > 1e-12 else None)
    known = next((h for h in raw if h is not None), 0.0)
    out = []
    for h in raw:
        known = h if h is not None else known
        out.append(known)
    return out
