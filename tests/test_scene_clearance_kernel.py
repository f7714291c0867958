"""The compiled path clearance of scene worlds (navfw.scene.clearance_kernel, FclWorld.clearances)
equals shapely's exact distances and the readable per-pose reference on random cases."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")
from shapely.geometry import Point, Polygon as ShapelyPolygon  # noqa: E402

from navfw.footprint import Disc, Polygon as FootprintPolygon  # noqa: E402
from navfw.grid import Bounds  # noqa: E402
from navfw.pose import Pose  # noqa: E402
from navfw.scene.clearance import path_clearances, shape_clearance  # noqa: E402
from navfw.scene.shapes import Circle, box, convex_polygon  # noqa: E402

CAR = FootprintPolygon(vertices=((2.1, -0.9), (2.1, 0.9), (1.8, 1.2), (-1.8, 1.2), (-2.1, 0.9),
                                 (-2.1, -0.9), (-1.8, -1.2), (1.8, -1.2)))


def random_shapes(rng: np.random.Generator, count: int) -> list:
    """Circles, boxes and convex hulls of random points over a 40 x 30 m area."""
    shapes = []
    for i in range(count):
        cx, cy = rng.uniform(0, 40), rng.uniform(0, 30)
        kind = i % 3
        if kind == 0:
            shapes.append(Circle(cx, cy, float(rng.uniform(0.2, 1.2))))
        elif kind == 1:
            shapes.append(box((cx, cy), tuple(rng.uniform(0.3, 2.5, 2)), float(rng.uniform(-3, 3))))
        else:
            pts = rng.normal(0.0, 0.8, (8, 2)) + (cx, cy)
            hull = np.asarray(ShapelyPolygon(pts).convex_hull.exterior.coords)[:-1]
            shapes.append(convex_polygon(hull))
    return shapes


def shapely_clearance(shapes: list, pose: tuple[float, float, float], footprint) -> float:
    """Independent: shapely's exact distance of the placed footprint to each shape (a circle as
    its centre's distance minus its radius, which is exact for a convex footprint)."""
    if isinstance(footprint, FootprintPolygon):
        placed = ShapelyPolygon(footprint.at(*pose))
    else:
        placed = Point(pose[0], pose[1])                    # the centre; the radius is taken off
    best = math.inf
    for shape in shapes:
        if isinstance(shape, Circle):
            d = placed.distance(Point(shape.cx, shape.cy)) - shape.radius
        else:
            d = placed.distance(ShapelyPolygon(shape.points))
        if not isinstance(footprint, FootprintPolygon):
            d -= footprint.radius
        best = min(best, d)
    return max(best, 0.0)


def fake_world(shapes: list) -> SimpleNamespace:
    """What path_clearances reads of a world: its obstacles and bounds."""
    return SimpleNamespace(obstacles=tuple(shapes), bounds=Bounds(0.0, 40.0, 0.0, 30.0))


def random_path(rng: np.random.Generator, n: int) -> np.ndarray:
    """A wandering dense path of poses (part of it may leave the bounds, as a bad path can)."""
    steps = np.column_stack((rng.normal(0, 0.25, n), rng.normal(0, 0.25, n), rng.normal(0, 0.08, n)))
    return np.cumsum(steps, axis=0) + (rng.uniform(5, 35), rng.uniform(5, 25), rng.uniform(-3, 3))


@pytest.mark.parametrize("seed", range(4))
def test_car_path_clearance_equals_shapely(seed):
    rng = np.random.default_rng(seed)
    shapes = random_shapes(rng, 20)
    rows = random_path(rng, 120)
    got = path_clearances(fake_world(shapes), rows, CAR)
    want = np.array([shapely_clearance(shapes, tuple(r), CAR) for r in rows])
    assert np.all(got >= 0.0)
    assert (want > 0).sum() > 10                     # not a path buried in obstacles
    np.testing.assert_allclose(got, want, atol=1e-9)


@pytest.mark.parametrize("seed", range(2))
def test_disc_path_clearance_equals_shapely(seed):
    rng = np.random.default_rng(100 + seed)
    shapes = random_shapes(rng, 20)
    rows = random_path(rng, 120)[:, :2]
    disc = Disc(0.4)
    got = path_clearances(fake_world(shapes), rows, disc)
    want = np.array([shapely_clearance(shapes, (r[0], r[1], 0.0), disc) for r in rows])
    np.testing.assert_allclose(got, want, atol=1e-9)


def test_compiled_equals_the_readable_reference():
    rng = np.random.default_rng(7)
    shapes = random_shapes(rng, 40)
    rows = random_path(rng, 80)
    got = path_clearances(fake_world(shapes), rows, CAR)
    want = [shape_clearance(shapes, Pose(*r), CAR) for r in rows]
    np.testing.assert_allclose(got, want, rtol=0.0, atol=1e-12)


def test_no_shapes_is_inf_and_far_shapes_count():
    rows = np.array([[5.0, 5.0, 0.0], [6.0, 5.0, 0.5]])
    assert np.isinf(path_clearances(fake_world([]), rows, CAR)).all()
    # a shape outside the bounds still is the nearest obstacle
    far = [Circle(100.0, 5.0, 1.0)]
    got = path_clearances(fake_world(far), rows, Disc(0.5))
    np.testing.assert_allclose(got, [100.0 - 5.0 - 1.5, 100.0 - 6.0 - 1.5])


def test_scene_world_clearances_match_its_clearance(tmp_path):
    from navfw import registry
    from navfw.bench.suite import load

    scene = load("trust").folder / "parking-rows.toml"
    world = registry.create("world", "scene", file=str(scene))
    rng = np.random.default_rng(3)
    b = world.bounds
    rows = np.column_stack((rng.uniform(b.xmin, b.xmax, 60), rng.uniform(b.ymin, b.ymax, 60),
                            rng.uniform(-math.pi, math.pi, 60)))
    got = world.clearances(rows, CAR)
    want = [world.clearance(Pose(*r), CAR) for r in rows]
    np.testing.assert_allclose(got, want, rtol=0.0, atol=1e-12)
    assert (got > 0).sum() > 10


def test_compiled_trajectory_check_equals_the_python_one(monkeypatch):
    """FclWorld's driven-path check of a polygon (the bench's `valid`): compiled steps find the
    same first contact and obstacle as the Python conservative advancement."""
    from navfw import registry
    from navfw.bench.suite import load
    from navfw.grid import anysearch

    world = registry.create("world", "scene", file=str(load("trust").folder / "parking-rows.toml"))
    rng = np.random.default_rng(11)
    b = world.bounds
    paths = []
    while len(paths) < 12:
        start = (rng.uniform(b.xmin + 3, b.xmax - 3), rng.uniform(b.ymin + 3, b.ymax - 3), rng.uniform(-3, 3))
        if world.collision(Pose(*start), CAR) is not None:
            continue                                   # drives that start free, some hit later
        steps = np.column_stack((rng.normal(0, 0.2, 40), rng.normal(0, 0.2, 40), rng.normal(0, 0.05, 40)))
        paths.append(np.cumsum(steps, axis=0) + start)
    compiled = [world.trajectory_collision(p, CAR) for p in paths]
    monkeypatch.setattr(anysearch, "load", lambda name, cells=None: None)
    python = [world.trajectory_collision(p, CAR) for p in paths]
    assert compiled == python
    assert sum(hit is None for hit in compiled) >= 1 and sum(hit is not None for hit in compiled) >= 3


def test_shapes_beyond_the_far_bounds_are_candidates():
    """The bucket grid lists a shape that begins beyond the bounds' far edge in its last bucket;
    the compiled queries visit it there (they skipped it)."""
    from navfw.scene.queries import pack_index
    from navfw.scene.shape_kernel import disc_hit

    far = [Circle(10.4, 5.0, 0.5), Circle(5.0, 10.3, 0.5)]      # bounds end at 10
    F, I = pack_index(far, Bounds(0.0, 10.0, 0.0, 10.0))
    assert disc_hit(F, I, 9.8, 5.0, 0.2) == 0
    assert disc_hit(F, I, 5.0, 9.7, 0.2) == 1
    assert disc_hit(F, I, 9.0, 5.0, 0.2) == -1
