"""The SE(2) / Dubins / Reeds-Shepp motion check (navfw.ompl.curve_check): its poses are OMPL's
own curve, the compiled kernel answers as the readable reference, and it is exact: a graze
between two sample poses is refused, while a car through a 3 m aisle still passes."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.footprint import Disc, NonConvexPolygon, Polygon, parse_footprint
from navfw.ompl import curve_kernel, curve_reference as ref, query as omplquery, spaces
from navfw.types import Problem

pytest.importorskip("ompl")
shapely = pytest.importorskip("shapely")
from shapely.geometry import Point, Polygon as ShapelyPolygon  # noqa: E402

CAR = Polygon.box(0.5, 0.3)
SUITE_CAR = Polygon.box(4.2, 2.4)
#: An L (a 0.6 x 0.15 m arm, a 0.15 x 0.4 m foot at its rear): two convex pieces.
L = parse_footprint("polygon:-0.3,-0.2;0.3,-0.2;0.3,-0.05;-0.15,-0.05;-0.15,0.2;-0.3,0.2")


def _space(kind: int, radius: float):
    from ompl import base as ob

    return {2: lambda: ob.ReedsSheppStateSpace(radius), 1: lambda: ob.DubinsStateSpace(radius, False),
            0: ob.SE2StateSpace}[kind]()


def _state(space, pose):
    state = spaces.alloc_state(space)
    spaces.write_state(space, state, *pose)
    return state


def _angle_gap(a: float, b: float) -> float:
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)


@pytest.mark.parametrize("kind", [2, 1, 0], ids=["reeds-shepp", "dubins", "se2"])
def test_sample_poses_are_omples_interpolation_and_the_reference(kind):
    """Kernel = reference to 1e-12 on random pairs, steps, reaches and radii, and both = OMPL's
    interpolate at each sample's parameter to 1e-9; Reeds-Shepp pairs with cusps included.
    Where two Reeds-Shepp words are exactly equally short OMPL's pick rests on rounding: there
    the curve must still be as short as OMPL's and end at b."""
    rng = np.random.default_rng(11)
    agree = cusps = 0
    trials = 300
    for _ in range(trials):
        radius = float(rng.uniform(0.3, 5.0))
        space = _space(kind, radius)
        a = (*rng.uniform(-10, 10, 2), rng.uniform(-math.pi, math.pi))
        b = (*(np.array(a[:2]) + rng.normal(0, 3, 2)), rng.uniform(-math.pi, math.pi))
        step, reach = float(rng.uniform(0.02, 0.5)), float(rng.uniform(0.0, 2.0))
        fast = curve_kernel.poses(kind, *a, *b, radius, step, reach)
        slow = np.asarray(ref.sample_poses(kind, a, b, radius, step, reach))
        params = ref.sample_params(kind, a, b, radius, step, reach)
        assert fast.shape == slow.shape == (len(params), 3)
        assert np.abs(fast[:, :2] - slow[:, :2]).max() <= 1e-12
        assert max(_angle_gap(p, q) for p, q in zip(fast[:, 2], slow[:, 2])) <= 1e-12
        sa, sb, work = _state(space, a), _state(space, b), space.allocState()
        worst = 0.0
        for pose, t in zip(fast, params):
            space.interpolate(sa, sb, t, work)
            worst = max(worst, abs(work.getX() - pose[0]), abs(work.getY() - pose[1]),
                        _angle_gap(work.getYaw(), pose[2]))
        pieces = ref.layout(kind, a, b, radius, step, reach)
        cusps += any(p[1] * q[1] < 0 for p, q in zip(pieces, pieces[1:]))
        if worst <= 1e-9:
            agree += 1
            continue
        assert kind == 2, f"pose {worst} m off OMPL's curve"
        length = sum(abs(p[1]) for p in pieces) * radius
        assert length == pytest.approx(space.distance(sa, sb), rel=1e-12)
        end = ref.sample_poses(kind, a, b, radius, 1e-3, 0.0)   # integrated to the end
        steer = np.zeros(5, dtype=np.int64)
        lengths = np.zeros(5)
        curve_kernel.segments(kind, *a, *b, radius, steer, lengths)
        x, y, th = 0.0, 0.0, a[2]
        for s, v in zip(steer.tolist(), lengths.tolist()):
            x, y, th = ref._advance((x, y, th), s, v)
        assert math.hypot(x * radius + a[0] - b[0], y * radius + a[1] - b[1]) <= 1e-9
        assert _angle_gap(th, b[2]) <= 1e-9 and len(end) > 2
    assert agree >= 0.95 * trials
    if kind == 2:
        assert cusps >= trials // 10


def _old_sample_params(space, a, b, step: float) -> list[float]:
    """The sampling of the check this module replaces: t = k / n, no two poses more than
    `step` apart in the plane (navfw/ompl/curves.py segment_params)."""
    work = space.allocState()
    n0 = max(1, math.ceil(space.distance(a, b) / step))
    for multiple in range(1, 64):
        n = n0 * multiple
        pts = []
        for k in range(n + 1):
            space.interpolate(a, b, k / n, work)
            pts.append((work.getX(), work.getY()))
        if max(math.dist(p, q) for p, q in zip(pts, pts[1:])) <= step:
            return [k / n for k in range(n + 1)]
    return [k / n for k in range(n + 1)]


def _placed(footprint: Polygon, x: float, y: float, th: float) -> ShapelyPolygon:
    return ShapelyPolygon(footprint.at(x, y, th))


@pytest.mark.parametrize("kind", ["reeds-shepp", "se2"])
def test_a_graze_between_two_sample_poses_is_refused(tmp_path, kind):
    """A tiny disc just inside the path the car's corner sweeps between two poses the old check
    sampled: free at every sample (shapely says so), hit half-way. The check must refuse the
    motion (the old one passed it), and accept it once the disc is gone."""
    radius = 1.0
    a_pose = (5.0, 5.0, 0.0)
    b_pose = (5.0 + radius * math.sin(1.2), 5.0 + radius * (1 - math.cos(1.2)), 1.2) \
        if kind == "reeds-shepp" else (5.0, 5.0, 1.2)            # an arc / a turn on the spot
    space = _space({"reeds-shepp": 2, "se2": 0}[kind], radius)
    sa, sb, work = _state(space, a_pose), _state(space, b_pose), space.allocState()
    world = navfw.create("world", "scene", file=str(_scene(tmp_path, [])))
    step = omplquery.oriented_check_step(Problem(world, a_pose, b_pose, footprint=CAR), None)
    old = _old_sample_params(space, sa, sb, step)
    samples = []
    for t in old:
        space.interpolate(sa, sb, t, work)
        samples.append(_placed(CAR, work.getX(), work.getY(), work.getYaw()))
    k = len(old) // 2
    space.interpolate(sa, sb, 0.5 * (old[k] + old[k + 1]), work)
    middle = _placed(CAR, work.getX(), work.getY(), work.getYaw())
    # the middle footprint's vertex farthest from the two neighbouring samples' footprints
    corner = max((Point(v) for v in middle.exterior.coords[:-1]),
                 key=lambda p: min(samples[k].distance(p), samples[k + 1].distance(p)))
    inward = np.subtract(middle.centroid.coords[0], corner.coords[0])
    inward /= np.linalg.norm(inward)
    r = 0.2 * min(samples[k].distance(corner), samples[k + 1].distance(corner))
    centre = np.asarray(corner.coords[0]) + inward * r * 0.5
    disc = Point(centre).buffer(r, 256)
    assert disc.intersects(middle)
    assert not any(disc.intersects(s) for s in samples)        # every old sample pose is free
    blocked = navfw.create("world", "scene", file=str(_scene(tmp_path, [(*centre, r)])))
    for w, expected in ((blocked, False), (world, True)):
        query = _query(w, CAR, kind, radius, a_pose, b_pose)
        validator = query.keep[0]
        qa, qb = _state(query.si.getStateSpace(), a_pose), _state(query.si.getStateSpace(), b_pose)
        assert validator.checkMotion(qa, qb) is expected


def _scene(tmp_path, circles) -> object:
    lines = ["bounds = [0.0, 10.0, 0.0, 10.0]", "resolution = 0.1"]
    for cx, cy, r in circles:
        lines.append(f'[[obstacle]]\nshape = "circle"; center = [{float(cx)!r}, {float(cy)!r}]; radius = {float(r)!r}')
    path = tmp_path / f"scene{len(circles)}.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def _query(world, footprint, kind, radius, start=(1.0, 1.0, 0.0), goal=(9.0, 7.0, 0.0)):
    problem = Problem(world, start[:2], goal[:2], footprint=footprint)
    choice = spaces.SpaceChoice(kind, radius if kind != "se2" else 0.0)
    return omplquery.build_query(problem, None, choice, 0.0)


def _aisle_world(tmp_path):
    """Two 40 m racks with a 3 m aisle between them (y 8.5 .. 11.5)."""
    text = ("bounds = [0.0, 50.0, 0.0, 20.0]\nresolution = 0.1\n"
            '[[obstacle]]\nshape = "box"; center = [25.0, 4.25]; size = [40.0, 8.5]\n'
            '[[obstacle]]\nshape = "box"; center = [25.0, 15.75]; size = [40.0, 8.5]\n')
    path = tmp_path / "aisle.toml"
    path.write_text(text)
    return navfw.create("world", "scene", file=str(path))


def test_the_suite_car_still_drives_a_3_m_aisle(tmp_path):
    """4.2 x 2.4 m car along the middle of a 3 m aisle (0.3 m a side): passes; 0.28 m off the
    middle (2 cm from a rack, closer than the growth of 2.5 cm) is refused."""
    world = _aisle_world(tmp_path)
    for offset, expected in ((0.0, True), (0.28, False)):
        a, b = (3.0, 10.0 + offset, 0.0), (47.0, 10.0 + offset, 0.0)
        query = _query(world, SUITE_CAR, "reeds-shepp", 4.0, a, b)
        space = query.si.getStateSpace()
        assert query.si.isValid(_state(space, a))
        assert query.keep[0].checkMotion(_state(space, a), _state(space, b)) is expected


def _random_motions(world, footprint, kind, radius, count, seed):
    query = _query(world, footprint, kind, radius)
    check = query.curve
    b, rng = world.bounds, np.random.default_rng(seed)
    for _ in range(count):
        a = (rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax), rng.uniform(-3, 3))
        z = (a[0] + rng.uniform(-2, 2), a[1] + rng.uniform(-2, 2), rng.uniform(-3, 3))
        yield check, a, z


def _world(world_kind: str):
    if world_kind == "scene":
        return navfw.create("world", "scene", file="examples/scenes/door.toml")
    if world_kind == "hw0-coarse":          # grid queries behind the landmark-disc guard
        return navfw.create("world", "hw0", cell_size=1.0, inflation=0.0)
    return navfw.create("world", "hw0")


@pytest.mark.parametrize("world_kind", ["scene", "grid", "hw0-coarse"])
@pytest.mark.parametrize("footprint", [CAR, Disc(0.2), L], ids=["car", "disc", "L"])
def test_compiled_check_answers_as_the_reference(world_kind, footprint):
    """curve_kernel.motion_free = curve_reference.motion_free (the world's Python pose query of
    each grown piece at the same poses) on random Reeds-Shepp and SE(2) motions: convex and
    non-convex footprints, and hw0's coarse grid with the landmark discs its cells miss."""
    world = _world(world_kind)
    answers = set()
    for kind in ("reeds-shepp", "se2"):
        for check, a, z in _random_motions(world, footprint, kind, 0.6, 40, 3):
            assert check.compiled
            fast = check.motion_free(*a, *z)
            slow = ref.motion_free(check.kind, a, z, check.radius, check.step, check.reach,
                                   check.grown_free, check.bounds)
            assert fast == slow
            answers.add(fast[0])
    assert answers == {True, False}


@pytest.mark.parametrize("footprint", [CAR, L], ids=["car", "L"])
def test_compiled_check_grazes_a_coarse_landmark_disc_as_the_reference(footprint):
    """Straight SE(2) motions past landmark 13's disc (it pokes out of its free-looking 1 m
    cell on hw0's coarse grid), swept across the offset where the grown footprint starts to
    touch it: compiled = reference at every offset, blocked close in, free further out."""
    world = _world("hw0-coarse")
    guard = world.disc_guard
    k = next(i for i, name in enumerate(guard.names) if name.startswith("landmark 13 "))
    cx, cy = guard.centers[k]
    query = _query(world, footprint, "se2", 0.0, (cx - 0.6, cy - 1.0, 0.0), (cx - 0.6, cy + 1.0, 0.0))
    check = query.curve
    assert check.compiled
    seen = set()
    for offset in np.linspace(0.05, 0.45, 81):
        a, z = (cx - offset, cy - 0.6, math.pi / 2), (cx - offset, cy + 0.6, math.pi / 2)
        fast = check.motion_free(*a, *z)
        assert fast == ref.motion_free(check.kind, a, z, check.radius, check.step, check.reach,
                                       check.grown_free, check.bounds)
        seen.add(fast[0])
    assert seen == {True, False}


def test_a_non_convex_check_is_sound_against_shapely():
    """The L's curve check against shapely on the door scene: a motion it passes keeps the L
    (the union of its pieces, never its hull) clear of every obstacle at densely interpolated
    poses; a motion whose dense poses overlap an obstacle is refused."""
    from shapely.ops import unary_union

    from navfw.scene.scenefile import load_scene

    world = _world("scene")
    shapes = []
    for shape in load_scene("examples/scenes/door.toml").obstacles:
        d = shape.drawing()
        shapes.append(Point(d["center"]).buffer(d["radius"], 256) if d["shape"] == "circle"
                      else ShapelyPolygon(d["points"]))
    obstacles = unary_union(shapes)
    passed = refused = 0
    for check, a, z in _random_motions(world, L, "reeds-shepp", 0.6, 20, 5):
        free, _ = check.motion_free(*a, *z)
        dense = ref.sample_poses(check.kind, a, z, check.radius, check.step / 4.0, check.reach)
        hit = any(ShapelyPolygon(L.at(*p)).intersects(obstacles) for p in dense[1:-1])
        if free:
            assert not hit
            passed += 1
        elif hit:
            refused += 1
    assert passed >= 3 and refused >= 3


def test_rows_are_the_checked_poses_and_lie_on_the_plan():
    """A Reeds-Shepp plan's rows are the check's sample poses of its motions: consecutive rows
    no more than one step of footprint travel apart, and every row's footprint free."""
    world = navfw.create("world", "scene", file="examples/scenes/door.toml")
    plan = navfw.create("planner", "rrtconnect", space="reeds-shepp", turning_radius=0.6,
                        iterations=20000, time_limit=60).plan(
        world, (1.0, 1.0, 0.0), (9.0, 7.0, math.pi / 2), footprint=CAR, seed=2)
    assert plan.solved
    rows = plan.path
    step = plan.stats.extra["readout_step"]
    travel = np.hypot(*np.diff(rows[:, :2], axis=0).T) + CAR.bounding_radius * np.abs(
        (np.diff(rows[:, 2]) + math.pi) % (2 * math.pi) - math.pi)
    assert travel.max() <= step * (1 + 1e-9)
    assert world.trajectory_collision(rows, CAR) is None


def test_grown_footprint_contains_the_footprint_grown_by_the_margin():
    """Every point within `margin` of the polygon lies inside grown_footprint (shapely)."""
    for footprint in (CAR, SUITE_CAR, Polygon(((0.0, 0.0), (1.0, 0.2), (0.4, 0.9)))):
        grown = ShapelyPolygon(ref.grown_footprint(footprint, 0.05).vertices)
        exact = ShapelyPolygon(footprint.vertices).buffer(0.05, 64)
        assert grown.buffer(1e-12).contains(exact)
        assert grown.area <= exact.area * 1.05
    assert ref.grown_footprint(Disc(0.3), 0.05) == Disc(0.35)
    assert isinstance(L, NonConvexPolygon) and len(L.pieces) == 2
