"""How far a drive strays from its plan, measured from what the run recorded: the tracking error
of the driven positions against the planned path(s), the final heading error, and the headings
along a path. The runner records them in every result; bench records and plots read them too."""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from navfw.pathmetrics.tracking import tracking_error


def wrap(angle: float | np.ndarray) -> float | np.ndarray:
    """Angles wrapped into [-pi, pi)."""
    return (np.asarray(angle) + math.pi) % (2.0 * math.pi) - math.pi if isinstance(angle, np.ndarray) \
        else (angle + math.pi) % (2.0 * math.pi) - math.pi


def as_path(path: Any) -> np.ndarray:
    """`path` as a float array of rows [x, y] or [x, y, theta] (empty: shape (0, 2))."""
    p = np.asarray(path, dtype=float)
    if p.size == 0:
        return np.empty((0, 2))
    if p.ndim != 2 or p.shape[1] not in (2, 3):
        raise ValueError(f"a path has rows [x, y] or [x, y, theta], got shape {p.shape}")
    return p


def path_headings(path: Any) -> np.ndarray:
    """The heading at every row: the recorded theta, or for a polyline the direction of travel."""
    p = as_path(path)
    if p.shape[1] == 3:
        return p[:, 2].copy()
    if len(p) < 2:
        return np.zeros(len(p))
    seg = np.diff(p, axis=0)
    heading = np.arctan2(seg[:, 1], seg[:, 0])
    return np.append(heading, heading[-1])


def heading_error(theta: float, goal_theta: float | None) -> float | None:
    """|theta - goal_theta| wrapped into [0, pi]; None when the goal leaves the heading free."""
    if goal_theta is None:
        return None
    return abs(float(wrap(float(theta) - float(goal_theta))))


def tracking_errors(trajectory: Any, paths: Sequence[Any]) -> dict[str, float] | None:
    """Mean and max distance of the driven positions (trajectory rows [t, x, y, theta]) to the
    nearest point of the planned path(s); None without a trajectory or a path."""
    traj = np.asarray(trajectory, dtype=float)
    xy_paths = [as_path(path)[:, :2] for path in paths if len(path)]
    if traj.ndim != 2 or len(traj) == 0 or not xy_paths:
        return None
    found = tracking_error(traj, xy_paths)
    return None if found is None else {"mean": found[0], "max": found[1]}
