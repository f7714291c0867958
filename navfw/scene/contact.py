"""Exact 2-D geometry of a placed convex polygon footprint against obstacle shapes.

`footprint_gap` is the distance between the footprint and a shape when they are apart, zero
when they touch and minus the penetration depth (along the best separating axis) when they
overlap. `polygon_motion_contact` finds the first time of contact of a footprint moving from one
pose to another (straight translation, heading turning the short way) by conservative
advancement on that exact distance: no point of the footprint moves faster than
|b - a| + |dtheta| * R per unit of t (R: its bounding radius), so advancing t by gap / speed
can never pass through an obstacle, however thin.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.footprint import Polygon as Footprint
from navfw.occupancy import Bounds
from navfw.pose import Pose, wrap_angle
from navfw.scene.shapes import Circle, Polygon, Shape

#: Gaps at or below this (metres) count as contact when advancing.
CONTACT = 1e-9
#: How far past a touch (in t) the gap is probed to tell entering from grazing.
PROBE = 1e-6
#: At most this many advancement steps per motion and shape (a grazing motion stops early,
#: reporting contact: conservative).
MAX_STEPS = 20000


def sat_gap(a: np.ndarray, b: np.ndarray) -> float:
    """The largest gap between the projections of two convex polygons over their edge normals
    (> 0: apart, a lower bound of their distance; <= 0: overlapping by at least -gap)."""
    best = -math.inf
    for poly in (a, b):
        e = np.roll(poly, -1, axis=0) - poly
        n = np.column_stack((e[:, 1], -e[:, 0]))
        n /= np.hypot(n[:, 0], n[:, 1])[:, None]
        pa, pb = a @ n.T, b @ n.T                                   # (Ka, E), (Kb, E)
        gaps = np.maximum(pb.min(axis=0) - pa.max(axis=0), pa.min(axis=0) - pb.max(axis=0))
        best = max(best, float(gaps.max()))
    return best


def footprint_gap(vertices: np.ndarray, shape: Shape) -> float:
    """Signed gap between a placed convex footprint (world (K, 2) vertices, CCW) and a shape."""
    placed = Polygon(points=np.array(vertices, dtype=float))
    if isinstance(shape, Circle):
        return float(placed.signed_distance(np.array([[shape.cx, shape.cy]]))[0]) - shape.radius
    if isinstance(shape, Polygon):
        gap = sat_gap(placed.points, shape.points)
        if gap < 0.0:
            return gap
        return min(float(shape.signed_distance(placed.points).min()),
                   float(placed.signed_distance(shape.points).min()))
    raise TypeError(f"no footprint geometry for {type(shape).__name__}")


def bounds_gap(vertices: np.ndarray, bounds: Bounds) -> float:
    """How far the footprint's nearest vertex is inside the bounds (negative: outside)."""
    v = np.asarray(vertices, dtype=float)
    return float(min((v[:, 0] - bounds.xmin).min(), (bounds.xmax - v[:, 0]).min(),
                     (v[:, 1] - bounds.ymin).min(), (bounds.ymax - v[:, 1]).min()))


def pose_at(a: Pose, b: Pose, t: float) -> tuple[float, float, float]:
    """(x, y, theta) at fraction t of the motion (a free heading counts as the other's, or 0)."""
    ta = a.theta if a.theta is not None else (b.theta or 0.0)
    tb = b.theta if b.theta is not None else ta
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, ta + wrap_angle(tb - ta) * t)


def motion_speed(a: Pose, b: Pose, footprint: Footprint) -> float:
    """An upper bound of how far any footprint point moves per unit of t."""
    ta = a.theta if a.theta is not None else (b.theta or 0.0)
    tb = b.theta if b.theta is not None else ta
    return math.dist(a, b) + abs(wrap_angle(tb - ta)) * footprint.bounding_radius


def advance(gap_at, speed: float, margin: float = 0.0) -> float | None:
    """First t in [0, 1] at which gap_at(t) - margin goes below zero (conservative
    advancement), or None. A touch that does not go deeper (grazing) is free, as for discs:
    at each touch the gap just after it is probed."""
    t = 0.0
    for _ in range(MAX_STEPS):
        gap = gap_at(t) - margin
        if gap < -CONTACT:
            return t
        if gap <= CONTACT:                       # touching: entering, or grazing past?
            probe = min(1.0, t + PROBE)
            if gap_at(probe) - margin < -CONTACT:
                return t
            if probe >= 1.0:
                return None
            t = probe
            continue
        if speed <= 0.0:
            return None
        t += gap / speed
        if t > 1.0:
            return None if gap_at(1.0) - margin >= -CONTACT else 1.0
    return t


def polygon_motion_contact(a: Pose, b: Pose, footprint: Footprint, shape: Shape,
                           margin: float = 0.0) -> float | None:
    """First t at which the footprint moving a -> b comes within `margin` of `shape` (0 when it
    already does at a), or None when the whole motion keeps clear."""
    speed = motion_speed(a, b, footprint)
    return advance(lambda t: footprint_gap(footprint.at(*pose_at(a, b, t)), shape), speed, margin)


def polygon_leaves_bounds(a: Pose, b: Pose, footprint: Footprint, bounds: Bounds) -> float | None:
    """First t at which a footprint vertex reaches the bounds' edge, or None."""
    speed = motion_speed(a, b, footprint)
    return advance(lambda t: bounds_gap(footprint.at(*pose_at(a, b, t)), bounds), speed)
