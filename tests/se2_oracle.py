"""An independent kinematic-feasibility checker for SE(2) paths (rows [x, y, theta]).

It shares no code with the planners: between consecutive poses it rebuilds the unique circular
arc (or straight segment) leaving the first pose tangentially and ending at the second, insists
the second pose's heading is that arc's end heading, that no pose turns on the spot, and that
the curvature is at most 1 / r_min (+1e-6); it then walks every arc at steps of at most 1/10 of
the footprint's smallest dimension and asks the world's own collision query at every step, and
asks the world's own motion query for the straight move between consecutive poses (what the
conformance kit and path followers check: the dense poses joined by segments must be free too).
"""

from __future__ import annotations

import inspect
import math

import numpy as np

from navfw.footprint import Disc, Polygon

TOL = 1e-6


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def world_collision(world, x: float, y: float, theta: float, footprint) -> str | None:
    """The world's answer for the footprint at a pose, in its 0.2 or 0.1 form."""
    names = list(inspect.signature(world.collision).parameters)
    if len(names) >= 2 and names[1] != "radius":           # 0.2 contract: poses and footprints
        from navfw.pose import Pose
        return world.collision(Pose(x, y, theta), footprint)
    if isinstance(footprint, Disc):
        return world.collision((x, y), footprint.radius)
    return _polygon_on_cells(world, x, y, theta, footprint)


def _polygon_on_cells(world, x, y, theta, footprint: Polygon) -> str | None:
    """For a 0.1 grid world only: the polygon against its blocked cells, exactly (SAT)."""
    grid = world.occupancy(None, 0.0)
    poly = footprint.at(x, y, theta)
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    if lo[0] < grid.xmin or lo[1] < grid.ymin or hi[0] > grid.bounds.xmax or hi[1] > grid.bounds.ymax:
        return "outside the bounds"
    (i0, j0), (i1, j1) = grid.cell_of(*lo), grid.cell_of(*hi)
    normals = [(-(b[1] - a[1]), b[0] - a[0]) for a, b in zip(poly, np.roll(poly, -1, axis=0))]
    for iy in range(max(j0, 0), min(j1, grid.ny - 1) + 1):
        for ix in range(max(i0, 0), min(i1, grid.nx - 1) + 1):
            if not grid.blocked[iy, ix]:
                continue
            x0, y0 = grid.xmin + ix * grid.resolution, grid.ymin + iy * grid.resolution
            sq = np.array([[x0, y0], [x0 + grid.resolution, y0], [x0 + grid.resolution,
                           y0 + grid.resolution], [x0, y0 + grid.resolution]])
            separated = False
            for n in normals + [(1.0, 0.0), (0.0, 1.0)]:
                a, b = poly @ np.array(n), sq @ np.array(n)
                if a.max() <= b.min() or b.max() <= a.min():
                    separated = True
                    break
            if not separated:
                return f"blocked cell ({ix}, {iy})"
    return None


def check_se2_path(world, path: np.ndarray, footprint, turning_radius: float,
                   start=None, goal=None, goal_heading_tolerance: float = 1e-6) -> list[str]:
    """Every way `path` is not drivable by a car of `turning_radius` with `footprint` (empty = fine)."""
    path = np.asarray(path, dtype=float)
    problems: list[str] = []
    if path.ndim != 2 or path.shape[1] != 3 or len(path) < 1:
        return [f"an SE(2) path is (N, 3), got shape {path.shape}"]
    if start is not None:
        if math.dist(path[0, :2], start[:2]) > TOL or (start[2] is not None and abs(
                _wrap(path[0, 2] - start[2])) > TOL):
            problems.append(f"path starts at {path[0]}, not at the start {start}")
    if goal is not None:
        if math.dist(path[-1, :2], goal[:2]) > TOL:
            problems.append(f"path ends at {path[-1]}, not at the goal {goal}")
        if goal[2] is not None and abs(_wrap(path[-1, 2] - goal[2])) > goal_heading_tolerance + TOL:
            problems.append(f"final heading {path[-1, 2]:.6f} is not the goal's {goal[2]:.6f}")
    dim = footprint.smallest_dimension
    step = dim / 10.0 if dim > 0 else 0.01
    kmax = 1.0 / turning_radius + TOL
    for i in range(len(path) - 1):
        (xa, ya, ta), (xb, yb, tb) = path[i], path[i + 1]
        chord = math.hypot(xb - xa, yb - ya)
        dth = _wrap(tb - ta)
        if chord < 1e-12:
            if abs(dth) > 1e-9:
                problems.append(f"pose {i}: turns {dth:.3g} rad on the spot")
            continue
        kappa = 2.0 * math.sin(abs(dth) / 2.0) / chord
        if kappa > kmax:
            problems.append(f"pose {i}: curvature {kappa:.6f} > 1/r_min = {1 / turning_radius:.6f}")
        bearing = math.atan2(yb - ya, xb - xa)
        ahead = abs(_wrap(bearing - ta - dth / 2.0))
        behind = abs(_wrap(bearing - ta - dth / 2.0 - math.pi))
        if min(ahead, behind) > 1e-5:
            problems.append(f"pose {i}: ({xb:.4f}, {yb:.4f}, {tb:.4f}) is not on an arc tangent "
                            f"to ({xa:.4f}, {ya:.4f}, {ta:.4f}) (off by {min(ahead, behind):.2e} rad)")
            continue
        sign = 1.0 if ahead <= behind else -1.0
        arc = chord if abs(dth) < 1e-12 else chord * (abs(dth) / 2.0) / math.sin(abs(dth) / 2.0)
        n = max(1, math.ceil(arc / step))
        for j in range(1, n + 1):
            u = j / n
            if abs(dth) < 1e-12:
                x, y, t = xa + u * (xb - xa), ya + u * (yb - ya), ta
            else:
                rad = sign * arc / dth          # signed radius: position = a + R (sin, -cos) change
                t = ta + u * dth
                x = xa + rad * (math.sin(t) - math.sin(ta))
                y = ya - rad * (math.cos(t) - math.cos(ta))
            hit = world_collision(world, x, y, t, footprint)
            if hit is not None:
                problems.append(f"pose {i} + {u:.2f}: ({x:.4f}, {y:.4f}, {t:.4f}) hits {hit}")
                return problems
        contact = world_motion_contact(world, path[i], path[i + 1], footprint)
        if contact is not None:
            problems.append(f"segment {i} ({xa:.5f}, {ya:.5f}, {ta:.4f}) -> ({xb:.5f}, {yb:.5f}, "
                            f"{tb:.4f}) is not free under the world's motion query: {contact}")
            return problems
    return problems


def world_motion_contact(world, a, b, footprint) -> str | None:
    """The world's motion query between two poses (0.2 worlds; None for 0.1 ones)."""
    names = list(inspect.signature(world.motion_contact).parameters)
    if len(names) < 2 or names[1] == "radius":
        return None
    from navfw.pose import Pose
    contact = world.motion_contact(Pose(*a), Pose(*b), footprint)
    return None if contact is None else str(contact.obstacle)
