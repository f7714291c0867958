"""Non-convex robot footprints (issue 19, item 1): an L-shaped robot is checked as the union of
its exact convex pieces in every world query, never as its hull; shapely is the oracle."""

from __future__ import annotations

import math

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")
from shapely.geometry import Point, Polygon as ShapelyPolygon, box as shapely_box  # noqa: E402
from shapely.ops import unary_union  # noqa: E402

import navfw  # noqa: E402
from navfw import errors  # noqa: E402
from navfw.footprint import NonConvexPolygon, Polygon, parse_footprint, polygon_footprint  # noqa: E402
from navfw.pose import Pose  # noqa: E402
from tests._grid_oracle import ArrayWorld  # noqa: E402
from tests.test_fcl_motion import world_of  # noqa: E402

#: An L: a 1.6 x 0.3 m arm along x and a 0.3 x 1.0 m foot at its rear, the notch up and forward.
L_SHAPE = "polygon:-0.8,-0.5;0.8,-0.5;0.8,-0.2;-0.5,-0.2;-0.5,0.5;-0.8,0.5"
L = parse_footprint(L_SHAPE)

#: A room with a block (the "tooth") reaching down into where the L's notch is at the goal
#: pose (3, 2, 0): the L parks with the tooth in its notch, 0.2 m clear; its hull cannot.
NOOK = [{"shape": "box", "center": [4.35, 3.5], "size": [3.3, 3.0], "name": "tooth"}]
NOOK_START, NOOK_GOAL = Pose(1.2, 1.0, 0.0), Pose(3.0, 2.0, 0.0)


def nook_world():
    return world_of(NOOK, bounds=(0.0, 6.0, 0.0, 5.0), inflation=0.0)


def placed(footprint, pose) -> ShapelyPolygon:
    """The footprint at a Pose or an (x, y, theta) row, as shapely's polygon."""
    theta = pose.theta if isinstance(pose, Pose) else pose[2]
    return ShapelyPolygon(footprint.at(pose[0], pose[1], theta))


# ------------------------------------------------------------------ the value

def test_a_non_convex_outline_is_exact_convex_pieces():
    assert isinstance(L, NonConvexPolygon)
    outline = ShapelyPolygon(L.vertices)
    union = unary_union([ShapelyPolygon(p.vertices) for p in L.pieces])
    assert len(L.pieces) >= 2 and all(isinstance(p, Polygon) for p in L.pieces)
    assert union.symmetric_difference(outline).area < 1e-12      # the outline, not its hull
    assert outline.convex_hull.area - outline.area > 0.4
    assert math.isclose(L.bounding_radius, math.hypot(0.8, 0.5))
    assert math.isclose(L.smallest_dimension, 0.3)
    assert L.describe() == L_SHAPE and parse_footprint(L.describe()) == L
    # clockwise input is stored counter-clockwise; a convex outline stays a Polygon
    assert polygon_footprint(L.vertices[::-1]) == L
    assert isinstance(parse_footprint("polygon:0,0;1,0;1,1;0,1"), Polygon)


@pytest.mark.parametrize("text, says", [
    ("polygon:0,0;1,1;1,0;0,1", "cross"),            # a bow tie
    ("polygon:0,0;1,0;2,0", "area"),
    ("polygon:0,0;2,0;2,2;1,0.5;0,2;1,2", "cross"),   # a notch through its own edge
])
def test_bad_polygon_footprints_get_one_line(text, says):
    with pytest.raises(errors.BadInput) as exc:
        parse_footprint(text)
    assert says in str(exc.value) and "\n" not in str(exc.value)


# ------------------------------------------------------------------ worlds against shapely

def test_scene_world_queries_equal_shapely_on_random_poses():
    rng = np.random.default_rng(7)
    obstacles, geoms = [], []
    for k in range(14):
        cx, cy, w, h = rng.uniform(1, 11), rng.uniform(1, 9), *rng.uniform(0.2, 1.2, 2)
        if k % 2:
            obstacles.append({"shape": "box", "center": [cx, cy], "size": [w, h]})
            geoms.append(shapely_box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2))
        else:
            obstacles.append({"shape": "circle", "center": [cx, cy], "radius": w / 2})
            geoms.append(Point(cx, cy).buffer(w / 2, 64))
    world = world_of(obstacles, bounds=(0.0, 12.0, 0.0, 10.0), inflation=0.0)
    fast = world.queries(L)
    hull_only = agreed = 0
    for _ in range(250):
        pose = Pose(*rng.uniform(1.0, 11.0, 1), *rng.uniform(1.0, 9.0, 1), rng.uniform(-math.pi, math.pi))
        shape = placed(L, pose)
        want = min(shape.distance(g) for g in geoms)
        if abs(want) < 2e-3:                            # a 64-gon circle is within 1e-4 m of true
            continue
        hit = world.collision(pose, L)
        assert (hit is None) == (want > 0), (pose, hit, want)
        assert fast.pose_free(pose[0], pose[1], pose.theta) == (want > 0)
        assert world.clearance(pose, L) == pytest.approx(want, abs=2e-3)
        hull_only += want > 0 and any(shape.convex_hull.intersects(g) for g in geoms)
        agreed += 1
    assert agreed > 160 and hull_only >= 5             # poses a hull check would have refused
    rows = np.array([[2.0, 2.0, 0.3], [6.0, 5.0, 1.0], [9.0, 8.0, -2.0]])
    each = [world.clearance(Pose(*r), L) for r in rows]
    assert np.allclose(world.clearances(rows, L), each, atol=1e-9)


def test_grid_world_queries_equal_shapely_on_random_poses():
    rng = np.random.default_rng(3)
    blocked = rng.random((60, 80)) < 0.006
    world = ArrayWorld(blocked, resolution=0.1)
    cells = unary_union([shapely_box(ix * 0.1, iy * 0.1, ix * 0.1 + 0.1, iy * 0.1 + 0.1)
                         for iy, ix in np.argwhere(blocked)])
    fast = world.queries(L)
    hull_only = free = 0
    for _ in range(300):
        pose = Pose(*rng.uniform(1.0, 7.0, 1), *rng.uniform(1.0, 5.0, 1), rng.uniform(-math.pi, math.pi))
        shape = placed(L, pose)
        overlap = shape.intersection(cells).area
        if 0 < overlap < 1e-9 or (overlap == 0 and shape.distance(cells) < 1e-9):
            continue                                   # touching a cell's side: either answer
        hit = world.collision(pose, L)
        assert (hit is None) == (overlap == 0), (pose, hit, overlap)
        assert fast.pose_free(pose[0], pose[1], pose.theta) == (overlap == 0)
        if overlap == 0:
            free += 1
            hull_only += shape.convex_hull.intersection(cells).area > 1e-9
            assert world.clearance(pose, L) == pytest.approx(shape.distance(cells), abs=1e-9)
    assert free > 100 and hull_only >= 5


def _graze_offsets():
    """Offsets (m) across the touch of the L's arm with the tooth's underside: blocked above
    0, free below, exact touches left out (either answer)."""
    return [d for d in np.linspace(-2e-5, 2e-5, 41) if abs(d) > 1e-8]


def _nook_grid():
    """The nook on a 0.05 m grid: the tooth's cells (x >= 2.7, y >= 2.0)."""
    blocked = np.zeros((100, 120), dtype=bool)
    blocked[40:, 54:] = True
    return ArrayWorld(blocked, resolution=0.05)


@pytest.mark.parametrize("world_kind", ["scene", "grid", "hw0-coarse"])
def test_world_queries_take_the_l_whole_and_answer_as_its_pieces(world_kind):
    """`World.queries(L)` on a built-in world tests every piece inside each compiled call (no
    Python loop over the pieces' queries, navfw.compat.PieceQueries) and answers exactly as
    the pieces' own compiled queries combined: random poses and SE(2) motions, and motions
    grazing the tooth by micrometres (blocked when the arm overlaps it, free when it does not)."""
    from navfw.compat import PieceQueries

    if world_kind == "hw0-coarse":          # grid cells and the landmark discs they miss
        world = navfw.create("world", "hw0", cell_size=1.0, inflation=0.0)
    else:
        world = nook_world() if world_kind == "scene" else _nook_grid()
    whole = world.queries(L)
    assert not isinstance(whole, PieceQueries)
    pieces = PieceQueries(tuple(world.queries(p) for p in L.pieces))
    rng, b = np.random.default_rng(5), world.bounds
    answers = set()
    for _ in range(400):
        a = (rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax), rng.uniform(-3, 3))
        z = (a[0] + rng.uniform(-1, 1), a[1] + rng.uniform(-1, 1), rng.uniform(-3, 3))
        assert whole.pose_free(*a) == pieces.pose_free(*a)
        assert whole.motion_free(*a, *z) == pieces.motion_free(*a, *z)
        if hasattr(whole, "motion_hit"):
            assert whole.motion_hit(*a, *z)[0] == pytest.approx(
                min((t for t in (q.motion_hit(*a, *z)[0] for q in pieces.pieces) if t >= 0),
                    default=-1.0), abs=1e-12)
        answers.add(whole.motion_free(*a, *z))
    assert answers == {True, False}
    if world_kind == "hw0-coarse":
        return
    for d in _graze_offsets():             # the arm's top edge is 0.2 below the pose's y
        y = 2.2 + d
        assert whole.pose_free(3.0, y, 0.0) == pieces.pose_free(3.0, y, 0.0) == (d < 0)
        rise = (3.0, 1.5, 0.0, 3.0, y, 0.0)      # up under the tooth, stopping d above it
        assert whole.motion_free(*rise) == pieces.motion_free(*rise) == (d < 0)
        slide = (1.0, y, 0.0, 3.0, y, 0.0)       # along its underside (conservative advancement
        assert whole.motion_free(*slide) == pieces.motion_free(*slide)   # calls a graze a hit)


def test_motion_and_trajectory_checks_see_every_piece():
    world = nook_world()
    tooth = shapely_box(2.7, 2.0, 6.0, 5.0)
    # sliding in under the tooth is free; the same slide 0.3 m higher drives the arm into it
    assert world.motion_free(Pose(1.0, 2.0, 0.0), NOOK_GOAL, L)
    contact = world.motion_contact(Pose(1.0, 2.3, 0.0), Pose(3.0, 2.3, 0.0), L)
    assert contact is not None and 0 < contact.t < 1
    # the first contact: free just before it, touching just after (shapely on the placed L)
    before, after = contact.t - 1e-3, contact.t + 1e-3
    assert not placed(L, (1.0 + 2.0 * before, 2.3, 0.0)).intersects(tooth)
    assert placed(L, (1.0 + 2.0 * after, 2.3, 0.0)).intersects(tooth)
    path = np.array([[1.0, 2.0, 0.0], [2.0, 2.0, 0.0], [3.0, 2.0, 0.0], [3.0, 2.3, 0.0]])
    assert world.trajectory_collision(path[:3], L) is None
    assert world.trajectory_collision(path, L)[0] == 3
    assert world.queries(L).motion_free(1.0, 2.0, 0.0, 3.0, 2.0, 0.0)
    assert not world.queries(L).motion_free(1.0, 2.3, 0.0, 3.0, 2.3, 0.0)


def test_the_nook_goal_fits_the_l_and_not_its_hull():
    world = nook_world()
    hull = Polygon(tuple(ShapelyPolygon(L.vertices).convex_hull.exterior.coords)[:-1])
    assert world.collision(NOOK_GOAL, L) is None
    assert world.collision(NOOK_GOAL, hull) is not None
    turned = [world.collision(Pose(3.0, 2.0, th), L) for th in (math.pi / 2, math.pi, -math.pi / 2)]
    assert all(hit is not None for hit in turned)      # only this orientation fits


# ------------------------------------------------------------------ planners end to end

def check_path(world, plan, footprint) -> None:
    """Solved, and every pose and segment free for the true footprint (the world's trajectory
    check, and shapely at each returned pose)."""
    assert plan.status == "solved", plan.message
    path = np.asarray(plan.path, dtype=float)
    if path.shape[1] == 2:
        path = np.column_stack((path, np.zeros(len(path))))
    assert world.trajectory_collision(path, footprint) is None
    tooth = shapely_box(2.7, 2.0, 6.0, 5.0)
    assert not any(placed(footprint, row).intersects(tooth) for row in path)


@pytest.mark.parametrize("planner, params", [
    ("hybrid-astar", {"turning_radius": 0.8}),
    ("rrtconnect", {"space": "se2", "iterations": 20000}),
])
def test_se2_planners_park_the_l_in_the_nook(planner, params):
    world = nook_world()
    plan = navfw.create("planner", planner, **params).plan(world, NOOK_START, NOOK_GOAL,
                                                           seed=1, footprint=L)
    check_path(world, plan, L)
    end = plan.path[-1]
    assert math.hypot(end[0] - 3.0, end[1] - 2.0) < 0.05


def test_astar_plans_the_l_as_its_bounding_disc():
    world = nook_world()
    plan = navfw.create("planner", "astar").plan(world, NOOK_START, Pose(1.2, 4.0), seed=0, footprint=L)
    check_path(world, plan, L)
    # the nook goal is refused: a planner that ignores headings checks every heading
    refused = navfw.create("planner", "astar").plan(world, NOOK_START, NOOK_GOAL, seed=0, footprint=L)
    assert refused.status != "solved"
