"""Per-run path metrics, defined as OMPL defines them so the numbers compare with OMPL's.

smoothness (ompl::geometric::PathGeometric::smoothness): for every three consecutive waypoints
with segment lengths a = |s0 s1|, b = |s1 s2| and c = |s0 s2|, the turning angle
theta = pi - acos((a^2 + b^2 - c^2) / (2ab)) contributes (2 theta / (a + b))^2; the sum over the
path (0 for a straight path, lower is smoother; collinear or degenerate triples add nothing).
clearance (PathGeometric::clearance): the mean over the path's waypoints (no interpolation) of
the state's clearance cl(s), here the Euclidean distance to the nearest blocked cell of the
world's planning grid; infinite for an empty path. `clearance_min` is the smallest cl(s), the tightest squeeze of the path.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navfw.geometry import path_points
from navfw.clearance import grid_point_clearances, point_clearance  # noqa: F401  (point_clearance: its old home)
from navfw.pathmetrics.tracking import tracking_error  # noqa: F401  (its old home)


def path_length(path: np.ndarray) -> float:
    """Euclidean length of a polyline."""
    path = path_points(path)
    if len(path) < 2:
        return 0.0
    return float(np.sum(np.hypot(*np.diff(path, axis=0).T)))


def smoothness(path: np.ndarray) -> float:
    """OMPL's smoothness of a waypoint path (see the module docstring)."""
    p = path_points(path)
    s = 0.0
    if len(p) <= 2:
        return s
    a = math.dist(p[0], p[1])
    for i in range(2, len(p)):
        b = math.dist(p[i - 1], p[i])
        c = math.dist(p[i - 2], p[i])
        if a > 0 and b > 0:
            cos_value = (a * a + b * b - c * c) / (2.0 * a * b)
            if -1.0 < cos_value < 1.0:
                angle = math.pi - math.acos(cos_value)
                k = 2.0 * angle / (a + b)
                s += k * k
        a = b
    return s


def state_clearances(world: Any, path: np.ndarray) -> np.ndarray:
    """cl(s) of every waypoint: its distance to the nearest obstacle."""
    p = path_points(path)
    return grid_point_clearances(world.occupancy(), p)      # point_clearance's values, at once


def clearance(world: Any, path: np.ndarray) -> float:
    """OMPL's path clearance: the mean of cl(s) over the waypoints (inf for an empty path)."""
    cl = state_clearances(world, path)
    return float(np.mean(cl)) if len(cl) else math.inf


def clearance_min(world: Any, path: np.ndarray) -> float:
    """The smallest cl(s) over the waypoints (inf for an empty path)."""
    cl = state_clearances(world, path)
    return float(np.min(cl)) if len(cl) else math.inf


def clearance_pair(world: Any, path: np.ndarray) -> tuple[float, float]:
    """(clearance, clearance_min) from one pass over the waypoints (each alone measures them again)."""
    cl = state_clearances(world, path)
    return (float(np.mean(cl)), float(np.min(cl))) if len(cl) else (math.inf, math.inf)


def terrain_path_cost(world: Any, path: np.ndarray) -> float:
    """The integral of the world's terrain cost along the polyline (its plain length when the
    world has no terrain): `world.terrain_segment_cost` per segment, exact for grid and FCL
    worlds (navfw.terrain_integral), so every planner's path is costed alike, whatever rule
    the planner itself optimised."""
    p = path_points(path)
    if not getattr(world, "has_terrain", False):
        return path_length(p)
    from navfw.terrain_integral import path_terrain_cost
    return path_terrain_cost(world.terrain_segment_cost, p)
