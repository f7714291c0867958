"""Footprint-to-obstacle distance against exact scene shapes (World.clearance of FCL worlds)."""

from __future__ import annotations

import math
from typing import Any, Iterable

import numpy as np

from navfw.clearance import placed_vertices
from navfw.footprint import Footprint
from navfw.pose import Pose


def shape_clearance(shapes: Iterable[Any], pose: Pose, footprint: Footprint) -> float:
    """Distance from the footprint at `pose` to the nearest of exact obstacle `shapes` (scene
    Circles and convex Polygons; see module)."""
    from navfw.scene.contact import footprint_gap

    vertices = placed_vertices(pose, footprint)
    best = math.inf
    centre = np.array([[float(pose[0]), float(pose[1])]])
    for shape in shapes:
        if vertices is None:
            gap = float(shape.signed_distance(centre)[0]) - footprint.radius
        else:
            gap = footprint_gap(vertices, shape)
        best = min(best, gap)
        if best <= 0.0:
            return 0.0
    return best
