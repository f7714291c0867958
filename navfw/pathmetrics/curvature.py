"""The curvature of a path: per-step curvature of SE(2) rows (arcs between poses) or polyline
vertices (kinks are unbounded), the maximum, and whether a path keeps a turning radius. The
bench's kinematic records, the smoothers and the curvature metric measure paths with it."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navfw.tracking.errors import as_path, wrap

#: A step whose chord direction is further than this (radians) outside the swept headings is
#: not a car motion.
CHORD_TOLERANCE = 0.01
#: A polyline vertex turning by more than this (radians) is a kink.
KINK_TOLERANCE = 1e-6
#: Consecutive SE(2) rows closer than SAME_PLACE (metres) are one place: the step is skipped,
#: unless it turns by more than TURN_ON_THE_SPOT (radians), a turn on the spot. These are the
#: thresholds of the independent feasibility checker of the tests (tests/se2_oracle.py): no row
#: is merged into a longer step, because a step that joins rows on both sides of a cusp would
#: measure the heading change of two arcs over the chord of their difference.
SAME_PLACE = 1e-12
TURN_ON_THE_SPOT = 1e-9
#: Steps shorter than this (metres) carry no direction of travel.
MIN_STEP = 1e-6


def is_se2(path: Any) -> bool:
    """Whether the path carries headings (rows [x, y, theta])."""
    return as_path(path).shape[1] == 3


def step_curvatures(path: Any) -> np.ndarray:
    """The curvature of every step (SE(2) path) or interior vertex (polyline); see the module."""
    p = as_path(path)
    if len(p) < 2:
        return np.empty(0)
    if p.shape[1] == 2:
        phi, _ = _vertex_turns(p)
        return np.where(phi > KINK_TOLERANCE, math.inf, 0.0)
    d = np.hypot(*np.diff(p[:, :2], axis=0).T)
    dtheta = wrap(np.diff(p[:, 2]))
    kappa = np.zeros(len(d))
    moving = d >= SAME_PLACE
    kappa[moving] = 2.0 * np.abs(np.sin(dtheta[moving] / 2.0)) / d[moving]
    kappa[~moving & (np.abs(dtheta) > TURN_ON_THE_SPOT)] = math.inf       # turning on the spot
    chord = np.arctan2(*np.diff(p[:, :2], axis=0).T[::-1])
    off = np.abs(wrap(chord - (p[:-1, 2] + dtheta / 2.0)))
    sideways = moving & (np.minimum(off, math.pi - off) > np.abs(dtheta) / 2.0 + CHORD_TOLERANCE)
    kappa[sideways] = math.inf
    return kappa


def _vertex_turns(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Turning angle at every interior vertex of a polyline, and the adjacent lengths a + b."""
    seg = np.diff(p[:, :2], axis=0)
    lengths = np.hypot(*seg.T)
    keep = lengths > MIN_STEP
    seg, lengths = seg[keep], lengths[keep]
    if len(seg) < 2:
        return np.zeros(1), np.ones(1)
    heading = np.arctan2(seg[:, 1], seg[:, 0])
    return np.abs(wrap(np.diff(heading))), lengths[:-1] + lengths[1:]


def discrete_curvatures(path: Any) -> np.ndarray:
    """2 phi / (a + b) at every interior vertex of the path's polyline (finite at kinks)."""
    phi, spans = _vertex_turns(as_path(path))
    return 2.0 * phi / spans


def max_curvature(path: Any) -> float:
    """The largest curvature along the path (1/m; 0 for a straight line or a single pose)."""
    k = step_curvatures(path)
    return float(np.max(k)) if len(k) else 0.0


def respects_turning_radius(path: Any, turning_radius: float, tolerance: float = 1e-6) -> bool:
    """Whether the path's curvature stays within 1 / turning_radius (+ tolerance).

    A robot that turns on the spot (turning_radius 0) can follow any path."""
    if turning_radius <= 0.0:
        return True
    return max_curvature(path) <= 1.0 / turning_radius + tolerance
