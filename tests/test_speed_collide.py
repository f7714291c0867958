"""The compiled collision queries (navfw.grid.queries, navfw.scene.queries) equal their readable
references on random queries, and the scene worlds' planning inflation is an exact margin."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.footprint import Disc, Polygon, parse_footprint
from navfw.grid import compiled_search
from navfw.grid.footprint_cells import first_polygon_hit
from navfw.grid.world import first_blocked_on_segment
from navfw.interfaces import sampled_motion_contact
from navfw.pose import Pose
from navfw.scene import queries as sq
from navfw.scene.shapes import Circle, box, convex_polygon

pytestmark = pytest.mark.skipif(compiled_search.load("collide_kernel") is None, reason="needs numba")

CAR = Polygon(((-0.15, -0.1), (0.3, -0.1), (0.35, 0.0), (0.3, 0.1), (-0.15, 0.1)))
#: An L (two convex pieces): a 0.6 x 0.15 m arm and a 0.15 x 0.4 m foot at its rear.
L = parse_footprint("polygon:-0.3,-0.2;0.3,-0.2;0.3,-0.05;-0.15,-0.05;-0.15,0.2;-0.3,0.2")


def random_scene(rng: np.random.Generator, n: int = 25):
    shapes = []
    for i in range(n):
        x, y = rng.uniform(0, 10, 2)
        kind = i % 3
        if kind == 0:
            shapes.append(Circle(float(x), float(y), float(rng.uniform(0.05, 0.6)), name=f"c{i}"))
        elif kind == 1:
            shapes.append(box((x, y), tuple(rng.uniform(0.05, 1.2, 2)), float(rng.uniform(-3, 3)),
                              name=f"b{i}"))
        else:
            angles = np.sort(rng.uniform(0, 2 * np.pi, 5))
            r = rng.uniform(0.2, 0.8)
            pts = np.column_stack((x + r * np.cos(angles), y + r * np.sin(angles)))
            try:
                shapes.append(convex_polygon(pts, name=f"p{i}"))
            except ValueError:
                continue
    return tuple(shapes)


def scene_world(shapes, inflation: float = 0.0):
    from navfw.fcl.world import FclWorld
    from navfw.grid import Bounds
    from navfw.scene.scenefile import Scene

    class Random(FclWorld):
        def build_scene(self) -> Scene:
            return Scene(Bounds(0.0, 10.0, 0.0, 10.0), shapes, resolution=0.1)

    return Random(inflation=inflation)


def grid_world():
    from navfw.grid import OccupancyGrid
    from navfw.grid.world import GridLayers, GridWorld

    rng = np.random.default_rng(3)
    blocked = rng.random((60, 80)) < 0.08

    class Cells(GridWorld):
        def build_layers(self) -> GridLayers:
            raw = OccupancyGrid(blocked, -1.0, -2.0, 0.1)
            return GridLayers(raw, raw)

    return Cells()


def test_grid_point_queries_equal_the_cell_walk():
    # a disc of radius > 0: tests/test_grid_disc_exact.py (exact against the cells' squares)
    world, rng = grid_world(), np.random.default_rng(0)
    for radius in (0.0,):
        q = world.queries(Disc(radius))
        grid = world.occupancy(footprint=Disc(radius))
        for _ in range(3000):
            ax, bx = rng.uniform(-1.2, 7.2, 2)
            ay, by = rng.uniform(-2.2, 4.2, 2)
            if rng.random() < 0.2:       # on cell lines and corners
                ax, ay = round(ax, 1), round(ay, 1)
            free = world.bounds.contains(ax, ay) and not grid.blocked[grid.clamped_cell_of(ax, ay)[::-1]]
            assert q.pose_free(ax, ay) == free
            ref = first_blocked_on_segment(grid, (ax, ay), (bx, by))
            t, ix, iy = q.kernel.segment_hit(q.flat, q.geo, ax, ay, bx, by)
            assert (ref is None) == (t < 0)
            if ref is not None:
                assert (t, ix, iy) == ref
            inside = world.bounds.contains(ax, ay) and world.bounds.contains(bx, by)
            assert q.motion_free(ax, ay, 0.0, bx, by, 0.0) == (inside and ref is None)


class _ReferenceGrid:
    """GridWorld.collision for a polygon by the readable separating-axis test."""

    def __init__(self, world):
        self.world, self.motion_resolution = world, world.motion_resolution

    def collision(self, pose, footprint):
        if not self.world.bounds.contains(pose[0], pose[1]):
            return "outside"
        hit = first_polygon_hit(self.world.layers.planning, footprint.at(pose[0], pose[1], pose.theta))
        return None if hit is None else str(hit)


def test_grid_polygon_queries_equal_the_readable_test():
    world, rng = grid_world(), np.random.default_rng(1)
    q, ref = world.queries(CAR), _ReferenceGrid(world)
    for _ in range(2000):
        x, y, theta = rng.uniform(-1.1, 7.1), rng.uniform(-2.1, 4.1), rng.uniform(-4, 4)
        expected = ref.collision(Pose(x, y, theta), CAR) is None
        assert q.pose_free(x, y, theta) == expected
        assert (q.pose_hit(x, y, theta) == -1) == expected
    for _ in range(400):
        a = Pose(rng.uniform(-1, 7), rng.uniform(-2, 4), rng.uniform(-4, 4))
        b = Pose(a[0] + rng.uniform(-1, 1), a[1] + rng.uniform(-1, 1), rng.uniform(-4, 4))
        contact = sampled_motion_contact(ref, a, b, CAR)
        t, _ = q.motion_hit(a[0], a[1], a.theta, b[0], b[1], b.theta)
        assert (contact is None) == (t < 0)
        if contact is not None:
            assert t == contact.t
        assert q.motion_free(a[0], a[1], a.theta, b[0], b[1], b.theta) == (contact is None)


#: Random queries per test: a quarter in the default run, all of them in the slow run.
SCALES = [pytest.param(0.25, id="quarter"), pytest.param(1.0, id="full", marks=pytest.mark.slow)]


@pytest.mark.parametrize("scale", SCALES)
@pytest.mark.parametrize("inflation", [0.0, 0.15])
def test_scene_disc_queries_equal_the_shapes_geometry(inflation, scale):
    rng = np.random.default_rng(2)
    shapes = random_scene(rng)
    world = scene_world(shapes, inflation)
    for radius in (0.0, 0.2):
        q = world.queries(Disc(radius))
        r = radius + inflation
        for _ in range(int(2000 * scale)):
            x, y = rng.uniform(0, 10, 2)
            hit = sq.reference_disc_hit(shapes, x, y, r)
            assert q.pose_hit(x, y) == hit
            assert q.pose_free(x, y) == (hit < 0)
            assert (world.fcl.point_hit(x, y, r) is None) == (hit < 0)   # FCL agrees
        for _ in range(int(600 * scale)):
            a = tuple(rng.uniform(0, 10, 2))
            b = (a[0] + rng.uniform(-3, 3), a[1] + rng.uniform(-3, 3))
            t_ref, s_ref = sq.reference_disc_contact(shapes, a, b, r)
            t, s = q.kernel.disc_contact(q.F, q.I, a[0], a[1], b[0], b[1], r)
            assert s == s_ref
            if s >= 0:
                assert t == pytest.approx(t_ref, abs=1e-12)


@pytest.mark.parametrize("scale", SCALES)
@pytest.mark.parametrize("inflation", [0.0, 0.1])
def test_scene_polygon_queries_equal_the_shapes_geometry(inflation, scale):
    rng = np.random.default_rng(4)
    shapes = random_scene(rng)
    world = scene_world(shapes, inflation)
    q = world.queries(CAR)
    for _ in range(int(2000 * scale)):
        x, y, theta = rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(-4, 4)
        hit = sq.reference_polygon_hit(shapes, CAR.at(x, y, theta), inflation)
        assert q.pose_hit(x, y, theta) == hit
        assert q.pose_free(x, y, theta) == (hit < 0)
    for _ in range(int(150 * scale)):
        a = Pose(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(-4, 4))
        b = Pose(a[0] + rng.uniform(-2, 2), a[1] + rng.uniform(-2, 2), rng.uniform(-4, 4))
        t_ref, s_ref = sq.reference_polygon_contact(shapes, a, b, CAR, inflation)
        t, s = q.kernel.polygon_contact(q.F, q.I, CAR.bounding_radius, a[0], a[1], a.theta,
                                        b[0], b[1], b.theta, inflation)
        assert s == s_ref or abs(t - t_ref) < 1e-9   # equal times: either shape
        if s >= 0:
            assert t == pytest.approx(t_ref, abs=1e-9)


def test_pure_python_queries_give_the_same_answers(monkeypatch):
    """Compiled = readable queries for a disc, a convex car and a non-convex L (its pieces
    all tested inside one compiled call, one at a time in the readable version)."""
    rng = np.random.default_rng(5)
    shapes = random_scene(rng, 12)
    footprints = (Disc(0.1), CAR, L)
    compiled = [scene_world(shapes, 0.05).queries(f) for f in footprints]
    compiled += [grid_world().queries(f) for f in footprints]
    monkeypatch.setenv("NAVFW_PURE_PYTHON", "1")
    readable = [scene_world(shapes, 0.05).queries(f) for f in footprints]
    readable += [grid_world().queries(f) for f in footprints]
    for c, r in zip(compiled, readable):
        assert r.kernel is None and c.kernel is not None
        # the readable L (its pieces' numpy geometry, conservative advancement) costs ~10 ms
        # a motion: fewer of them
        for _ in range(25 if c.footprint is L else 150):
            x, y, th = rng.uniform(0, 6), rng.uniform(0, 4), rng.uniform(-3, 3)
            assert c.pose_free(x, y, th) == r.pose_free(x, y, th)
            bx, by = x + rng.uniform(-1, 1), y + rng.uniform(-1, 1)
            assert c.motion_free(x, y, th, bx, by, -th) == r.motion_free(x, y, th, bx, by, -th)


def test_inflation_grows_obstacles_by_a_disc_with_rounded_corners():
    square = box((5.0, 5.0), (2.0, 2.0), name="square")
    world = scene_world((square,), inflation=0.3)
    point = Disc(0.0)
    assert world.collision(Pose(6.29, 5.0), point) is not None          # 0.29 from the side
    assert world.collision(Pose(6.31, 5.0), point) is None
    d = 0.3 / math.sqrt(2.0)                                             # the corner is rounded
    assert world.collision(Pose(6.0 + d - 0.001, 6.0 + d - 0.001), point) is not None
    assert world.collision(Pose(6.0 + d + 0.001, 6.0 + d + 0.001), point) is None
    assert world.collision(Pose(6.25, 6.25), point) is None              # inside the square's box grown
    car = Polygon.box(0.4, 0.2)
    assert world.collision(Pose(6.49, 5.0, 0.0), car) is not None        # nose 0.29 from the side
    assert world.collision(Pose(6.51, 5.0, 0.0), car) is None
    # planning keeps the margin; the drive is checked against the true square
    assert world.motion_contact(Pose(6.2, 3.0), Pose(6.2, 7.0), point) is not None
    assert world.trajectory_collision(np.array([[6.2, 3.0], [6.2, 7.0]]), point) is None
    assert "inflation 0.3" in world.collision(Pose(6.49, 5.0, 0.0), car)


def test_clearance_is_the_old_name_of_inflation():
    world = navfw.create("world", "hw0-fcl", clearance=0.0)
    assert world.planning_inflation == 0.0
    assert navfw.create("world", "hw0-fcl").planning_inflation == 0.2
    assert navfw.create("world", "hw0-fcl", inflation=0.1).planning_inflation == 0.1
