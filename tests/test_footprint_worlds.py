"""Polygon footprints in worlds (issue 12, item 2): grid worlds test a rotated polygon against
blocked cell squares exactly; FCL worlds check it with FCL shapes and its motion continuously in
translation and rotation, the time of contact checked against a densely sampled answer."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.footprint import Disc, Polygon
from navfw.grid import OccupancyGrid
from navfw.grid.footprint_cells import polygon_blocked_cells
from navfw.pose import Pose
from tests.test_fcl_motion import world_of


# ------------------------------------------------------------------ independent oracles

def clipped_area(poly: np.ndarray, x0: float, y0: float, size: float) -> float:
    """Area of a convex polygon clipped to the square [x0, x0+size] x [y0, y0+size]
    (Sutherland-Hodgman), the exact overlap measure."""
    pts = [tuple(p) for p in poly]
    for axis, bound, keep_below in ((0, x0, False), (0, x0 + size, True), (1, y0, False),
                                    (1, y0 + size, True)):
        out = []
        for i, p in enumerate(pts):
            q = pts[(i + 1) % len(pts)]
            inside_p = (p[axis] <= bound) if keep_below else (p[axis] >= bound)
            inside_q = (q[axis] <= bound) if keep_below else (q[axis] >= bound)
            if inside_p:
                out.append(p)
            if inside_p != inside_q:
                t = (bound - p[axis]) / (q[axis] - p[axis])
                out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
        pts = out
        if not pts:
            return 0.0
    x, y = np.array(pts).T
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def test_grid_polygon_cells_are_exactly_the_cells_it_overlaps():
    rng = np.random.default_rng(4)
    blocked = rng.random((30, 30)) < 0.3
    grid = OccupancyGrid(blocked, 0.0, 0.0, 0.1)
    for shape in (Polygon.box(0.6, 0.2), Polygon(((0, 0), (0.35, 0.05), (0.1, 0.3))),
                  Polygon.box(0.1, 0.1)):
        for _ in range(60):
            x, y, th = rng.uniform(0.5, 2.5), rng.uniform(0.5, 2.5), rng.uniform(-math.pi, math.pi)
            v = shape.at(x, y, th)
            found = {tuple(c) for c in polygon_blocked_cells(grid, v)}
            expected = {(ix, iy) for iy in range(30) for ix in range(30) if blocked[iy, ix]
                        and clipped_area(v, ix * 0.1, iy * 0.1, 0.1) > 1e-12}
            assert found == expected
    # Touching a blocked cell's side is free: a 0.2 box whose edge lies on the cell boundary.
    one = np.zeros((10, 10), dtype=bool)
    one[5, 5] = True
    g = OccupancyGrid(one, 0.0, 0.0, 0.1)
    assert len(polygon_blocked_cells(g, Polygon.box(0.2, 0.2).at(0.4, 0.55, 0.0))) == 0
    assert len(polygon_blocked_cells(g, Polygon.box(0.2, 0.2).at(0.41, 0.55, 0.0))) == 1


def test_grid_world_checks_a_rotated_box():
    world = navfw.create("world", "hw0")
    box = Polygon.box(0.6, 0.1)
    x, y = 2.45, -3.55                          # free at the point; a long box may reach a block
    hits = [world.collision(Pose(x, y, th), box) for th in np.linspace(-math.pi, math.pi, 73)]
    assert world.collision(Pose(x, y), Disc(0.0)) is None
    grid = world.occupancy()
    for th, hit in zip(np.linspace(-math.pi, math.pi, 73), hits):
        v = box.at(x, y, th)
        cells = [(ix, iy) for iy in range(grid.ny) for ix in range(grid.nx) if grid.blocked[iy, ix]
                 and clipped_area(v, grid.xmin + ix * 0.1, grid.ymin + iy * 0.1, 0.1) > 1e-12]
        assert (hit is not None) == bool(cells)


SCENE = [{"shape": "circle", "center": [3.0, 0.4], "radius": 0.5, "name": "rock"},
         {"shape": "box", "center": [6.0, -0.8], "size": [0.3, 1.2], "angle": 0.4, "name": "crate"},
         {"shape": "polygon", "points": [[8.0, 0.9], [9.0, 0.6], [8.6, 1.6]], "name": "wedge"},
         {"shape": "box", "center": [5.0, 2.5], "size": [4.0, 0.02], "name": "thin wall"}]


def sampled_toc(world, a, b, footprint, n=20000):
    """The first of n+1 evenly spaced poses along the motion whose footprint collides."""
    from navfw.interfaces import interpolate_pose
    for k in range(n + 1):
        if world.collision(interpolate_pose(a, b, k / n), footprint) is not None:
            return k / n
    return None


def test_fcl_polygon_motion_time_of_contact_matches_dense_sampling():
    world = world_of(SCENE, bounds=(-2.0, 12.0, -4.0, 4.0))
    box = Polygon.box(0.8, 0.3)
    rng = np.random.default_rng(7)
    checked = hit = 0
    while checked < 25:
        a = Pose(rng.uniform(-1, 11), rng.uniform(-3, 3), rng.uniform(-math.pi, math.pi))
        b = Pose(a[0] + rng.uniform(-4, 4), a[1] + rng.uniform(-2, 2), rng.uniform(-math.pi, math.pi))
        if world.collision(a, box) is not None or not world.bounds.contains(*b):
            continue
        checked += 1
        contact = world.motion_contact(a, b, box)
        dense = sampled_toc(world, a, b, box, n=4000)
        if dense is None:
            # Free at every sample: a contact found between samples must be a real one (a
            # corner crossing in under 1/4000 of the motion), confirmed by finer sampling.
            if contact is not None:
                ts = np.clip(contact.t + np.linspace(0, 1.0 / 4000, 400), 0, 1)
                assert any(world.collision(Pose(*_pose(a, b, t)), box) is not None for t in ts)
            continue
        hit += 1
        assert contact is not None
        # The exact contact lies just before the first colliding sample (within one step).
        assert dense - 1.0 / 4000 - 1e-9 <= contact.t <= dense + 1e-9, (a, b, contact, dense)
    assert hit >= 5


def _pose(a, b, t):
    from navfw.interfaces import interpolate_pose
    p = interpolate_pose(a, b, t)
    return (p[0], p[1], p.theta)


def test_fcl_polygon_motion_never_tunnels_through_a_thin_wall():
    world = world_of(SCENE, bounds=(-2.0, 12.0, -4.0, 4.0))
    box = Polygon.box(0.3, 0.2)
    # Starts below the 2 cm wall and ends above it: both poses free, the motion is not.
    a, b = Pose(5.0, 1.9, 0.0), Pose(5.0, 3.1, math.pi / 2)
    assert world.collision(a, box) is None and world.collision(b, box) is None
    contact = world.motion_contact(a, b, box)
    assert contact is not None and contact.obstacle.startswith("thin wall")
    # Rotation alone: a long box turning on the spot next to the rock sweeps into it.
    long_box = Polygon.box(2.0, 0.1)
    a, b = Pose(3.0, -0.6, 0.0), Pose(3.0, -0.6, math.pi / 2)
    assert world.collision(a, long_box) is None
    turn = world.motion_contact(a, b, long_box)
    assert turn is not None and turn.obstacle.startswith("rock") and 0 < turn.t < 1


def test_a_box_robot_runs_end_to_end_on_grid_and_fcl_worlds():
    from navfw.runner import PluginChoice, RunConfig, run
    for world in ("hw0", "hw0-fcl"):
        result = run(RunConfig(world=PluginChoice(world), planner=PluginChoice("astar"),
                               robot=PluginChoice("unicycle", {"footprint": "box:0.3x0.2"}),
                               controller=PluginChoice("p"), case="fine-a"))
        assert result.status == "reached", (world, result.message)
        assert result.footprint == "box:0.3x0.2"


def test_hw0_checks_a_driven_box_against_the_landmark_discs_continuously():
    world = navfw.create("world", "hw0")
    box = Polygon.box(0.4, 0.2)
    x, y = world.landmarks()[7]
    name = world.layers.names[7]
    r = world.params.landmark_radius
    assert world.trajectory_collision(np.array([[x - 1, y + 0.45, 0.0], [x + 1, y + 0.45, 0.0]]), box) is None
    # Turning on the spot 0.3 m above a landmark: the corner (0.224 m out) dips to 0.076 m < r.
    hit = world.trajectory_collision(np.array([[x, y + 0.3, 0.0], [x, y + 0.3, math.pi / 2]]), box)
    assert hit == (1, name)
    # Dense sampling agrees: some intermediate heading overlaps the disc, neither end does.
    from navfw.scene.contact import footprint_gap
    from navfw.scene.shapes import Circle
    disc = Circle(float(x), float(y), r)
    gaps = [footprint_gap(box.at(x, y + 0.3, th), disc) for th in np.linspace(0, math.pi / 2, 2001)]
    assert gaps[0] >= -1e-9 and gaps[-1] >= -1e-9 and min(gaps) < -0.02
