"""Footprint-to-obstacle distance against exact scene shapes (World.clearance and
World.clearances of FCL worlds): `shape_clearance` one pose at a time (the readable reference),
`path_clearances` every row of a path in one compiled call (navfw.scene.clearance_kernel)."""

from __future__ import annotations

import math
from typing import Any, Iterable

import numpy as np

from navfw.clearance import placed_vertices
from navfw.footprint import Footprint, Polygon
from navfw.pose import Pose


def shape_clearance(shapes: Iterable[Any], pose: Pose, footprint: Footprint) -> float:
    """Distance from the footprint at `pose` to the nearest of exact obstacle `shapes` (scene
    Circles and convex Polygons; see module).

    Broad phase: the distance between the footprint's and a shape's bounding boxes is a lower
    bound on their gap, so shapes are visited nearest box first and the exact test stops once
    no remaining box can beat the best gap (the same minimum; a car on a 50-shape parking lot
    measured ~0.1 s a pose with every shape tested exactly)."""
    from navfw.scene.contact import footprint_gap

    vertices = placed_vertices(pose, footprint)
    centre = np.array([[float(pose[0]), float(pose[1])]])
    if vertices is None:
        r = float(footprint.radius)
        box = (centre[0, 0] - r, centre[0, 0] + r, centre[0, 1] - r, centre[0, 1] + r)
    else:
        v = np.asarray(vertices, dtype=float)
        box = (float(v[:, 0].min()), float(v[:, 0].max()), float(v[:, 1].min()), float(v[:, 1].max()))
    ordered = sorted(((_box_gap(box, _bbox(shape)), i, shape) for i, shape in enumerate(shapes)),
                     key=lambda item: (item[0], item[1]))
    best = math.inf
    for bound, _, shape in ordered:
        if bound >= best:
            break
        if vertices is None:
            gap = float(shape.signed_distance(centre)[0]) - footprint.radius
        else:
            gap = footprint_gap(vertices, shape)
        best = min(best, gap)
        if best <= 0.0:
            return 0.0
    return best


def path_clearances(world: Any, rows: np.ndarray, footprint: Footprint) -> np.ndarray:
    """shape_clearance of `footprint` at every row [x, y] or [x, y, theta] of a path against
    `world.obstacles` (a missing heading counts as 0): one compiled call over the packed shapes
    (kept per world and footprint), or the reference per row where compiled code is off."""
    from navfw.grid import anysearch

    rows = np.asarray(rows, dtype=float).reshape(len(rows), -1) if len(rows) else np.empty((0, 3))
    kernel = anysearch.load("navfw.scene.clearance_kernel")
    if kernel is None:
        return np.array([shape_clearance(world.obstacles, Pose(r[0], r[1], r[2] if len(r) > 2 else None),
                                         footprint) for r in rows], dtype=float)
    polygon = isinstance(footprint, Polygon)
    F, I = packed_index(world, footprint if polygon else None)
    poses = np.zeros((len(rows), 3))
    poses[:, :min(rows.shape[1], 3)] = rows[:, :3]
    return kernel.path_clearances(F, I, poses, 0.0 if polygon else float(footprint.radius))


def packed_index(world: Any, footprint: Polygon | None) -> tuple[np.ndarray, np.ndarray]:
    """navfw.scene.queries.pack_index of the world's true shapes with `footprint` (None: no
    vertices), once per world and footprint (kept on the world): what the compiled clearance
    and trajectory checks read."""
    from navfw.scene.queries import pack_index

    cache = world.__dict__.setdefault("_clearance_index", {})
    key = footprint.array.tobytes() if footprint is not None else None
    if key not in cache:
        cache[key] = pack_index(tuple(world.obstacles), world.bounds, footprint)
    return cache[key]


def _bbox(shape: Any) -> tuple[float, float, float, float] | None:
    """(xmin, xmax, ymin, ymax) of a scene shape, or None when it has none to offer."""
    if hasattr(shape, "bbox"):
        try:
            return shape.bbox()
        except NotImplementedError:
            return None
    if all(hasattr(shape, k) for k in ("cx", "cy", "radius")):
        return (shape.cx - shape.radius, shape.cx + shape.radius,
                shape.cy - shape.radius, shape.cy + shape.radius)
    return None


def _box_gap(a: tuple[float, float, float, float],
             b: tuple[float, float, float, float] | None) -> float:
    """Euclidean distance between two axis-aligned boxes (0 when they touch; -inf: no box)."""
    if b is None:
        return -math.inf
    dx = max(0.0, b[0] - a[1], a[0] - b[1])
    dy = max(0.0, b[2] - a[3], a[2] - b[3])
    return math.hypot(dx, dy)
