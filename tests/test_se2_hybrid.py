"""Hybrid-A* and the state lattice: curves against OMPL, exact footprint masks, and every
returned SE(2) path checked by the independent oracle (tests/se2_oracle.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw import errors
from navfw.footprint import Disc, Polygon
from navfw.pose import Pose
from navfw.types import PlanStatus, Problem
from tests._grid_oracle import ArrayWorld
from tests.se2_oracle import check_se2_path, world_collision


def make_problem(world, start, goal, footprint) -> Problem:
    radius = footprint.bounding_radius
    try:
        return Problem(world, start, goal, radius, 0, footprint=footprint)
    except TypeError:        # before the 0.2 contract: Problem has no footprint field yet
        problem = Problem(world, start, goal, radius, 0)
        problem.footprint = footprint
        return problem


@pytest.fixture(scope="module")
def warehouse_world():
    from navfw.se2.maps import warehouse
    return ArrayWorld(warehouse(size_m=16.0, resolution=0.1, seed=3), resolution=0.1)


def random_free_pose(world, footprint, rng, free_heading=False):
    b = world.bounds
    while True:
        x, y = rng.uniform(b.xmin + 0.5, b.xmax - 0.5), rng.uniform(b.ymin + 0.5, b.ymax - 0.5)
        th = float(rng.uniform(-math.pi, math.pi))
        # Aisle-aligned headings half the time (the usual warehouse query), any heading otherwise.
        if rng.random() < 0.5:
            th = float(rng.choice([0.0, math.pi / 2, -math.pi / 2, -math.pi]))
        if world_collision(world, x, y, th, footprint) is None:
            return Pose(x, y, None if free_heading else th)


# ------------------------------------------------------------------------------------ curves

@pytest.mark.parametrize("space", ["reeds-shepp", "dubins"])
def test_curve_lengths_match_ompl_and_paths_end_at_the_goal(space):
    ob = pytest.importorskip("ompl.base")
    from navfw.ompl.spaces import alloc_state
    from navfw.se2 import curves
    rng = np.random.default_rng(7)
    steer, lengths = np.zeros(5, dtype=np.int64), np.zeros(5)
    spaces = {}
    for i in range(2500):
        r = float(rng.choice([0.3, 0.73, 1.7]))
        if r not in spaces:
            spaces[r] = ob.ReedsSheppStateSpace(r) if space == "reeds-shepp" else ob.DubinsStateSpace(r)
        ss = spaces[r]
        a, b = alloc_state(ss), alloc_state(ss)   # a fresh wrapper of the right type
        p = rng.uniform(-6, 6, 4) * (0.05 if i % 10 == 0 else 1.0)    # some very close pairs
        t0, t1 = rng.uniform(-math.pi, math.pi, 2)
        a.setXY(p[0], p[1]); a.setYaw(t0)
        b.setXY(p[2], p[3]); b.setYaw(t1)
        x, y, phi = curves.relative(p[0], p[1], t0, p[2], p[3], t1, r)
        solve = curves.reeds_shepp if space == "reeds-shepp" else curves.dubins
        distance = curves.reeds_shepp_distance if space == "reeds-shepp" else curves.dubins_distance
        ours = solve(x, y, phi, steer, lengths) * r
        assert ours == pytest.approx(ss.distance(a, b), abs=1e-6)
        assert distance(x, y, phi) * r == pytest.approx(ours, abs=1e-9)
        end = curves.walk(p[0], p[1], t0, steer, lengths, r, 0.05)[-1]
        assert math.hypot(end[0] - p[2], end[1] - p[3]) < 1e-6
        assert abs(curves.wrap_pi(end[2] - t1)) < 1e-6
        if space == "dubins":
            assert (lengths >= 0).all()


# ------------------------------------------------------------------------------------- masks

def _sampled_distance(poly, centre, half):
    """Distance between polygon and square boundaries sampled densely (a test-only estimate)."""
    sq = np.array([[-half, -half], [half, -half], [half, half], [-half, half]]) + centre
    def boundary(v):
        t = np.linspace(0, 1, 150)[:, None]
        return np.concatenate([a + t * (b - a) for a, b in zip(v, np.roll(v, -1, axis=0))])
    pa, pb = boundary(poly), boundary(sq)
    return float(np.min(np.hypot(*(pa[:, None, :] - pb[None, :, :]).transpose(2, 0, 1))))


def test_polygon_square_distance_is_exact():
    from navfw.se2.cells import polygon_square_distances
    rng = np.random.default_rng(1)
    for _ in range(40):
        poly = Polygon.box(rng.uniform(0.2, 1.0), rng.uniform(0.1, 0.6)).at(0, 0, rng.uniform(-3, 3))
        centre = rng.uniform(-1.2, 1.2, 2)
        half = rng.uniform(0.02, 0.2)
        exact = polygon_square_distances(poly, centre[None, :], half)[0]
        inside = np.all(np.abs(poly - centre) <= half, axis=1).any() or \
            (np.abs(centre) < 1e-9).all()
        sampled = _sampled_distance(poly, centre, half)
        assert sampled >= exact - 1e-9          # no boundary points closer than the exact distance
        if exact > 0:
            assert exact == pytest.approx(sampled, abs=5e-3)
        else:
            assert sampled < 2e-3 or inside or _overlap(poly, centre, half)


def _overlap(poly, centre, half):
    from matplotlib.path import Path
    return Path(poly).contains_point(centre)


def test_masks_hold_every_cell_the_footprint_can_touch():
    from navfw.se2.cells import polygon_masks, polygon_square_distances
    rng = np.random.default_rng(2)
    res, bins, slack, turn = 0.05, 72, 0.0125, 0.02
    fp = Polygon.box(0.5, 0.3, center_x=0.1)
    offsets, starts = polygon_masks(fp, res, bins, slack, turn)
    for _ in range(300):
        b = int(rng.integers(bins))
        th = b * 2 * math.pi / bins + rng.uniform(-1, 1) * (math.pi / bins + turn)
        p = rng.uniform(-res / 2 - slack, res / 2 + slack, 2)
        poly = fp.at(p[0], p[1], th)
        reach = 12
        dx, dy = np.meshgrid(np.arange(-reach, reach + 1), np.arange(-reach, reach + 1))
        cells = np.column_stack((dx.ravel(), dy.ravel()))
        touched = cells[polygon_square_distances(poly, cells * res, res / 2) == 0.0]
        mask = {tuple(c) for c in offsets[starts[b]:starts[b + 1]]}
        assert {tuple(c) for c in touched} <= mask


# ------------------------------------------------------------------------------------ oracle

def test_the_oracle_rejects_sharp_turns_spins_collisions_and_jumps(warehouse_world):
    w, fp = warehouse_world, Disc(0.2)
    free = w.occupancy(None, 0.45).blocked
    iy, ix = np.argwhere(~free[:, :-10] & ~np.roll(free, -8, axis=1)[:, :-10])[0]
    x0, y0 = (ix + 0.5) * 0.1, (iy + 0.5) * 0.1
    ok = np.array([[x0, y0, 0.0], [x0 + 0.4, y0, 0.0], [x0 + 0.8, y0, 0.0]])
    assert check_se2_path(w, ok, fp, 1.0) == []
    r = 0.5
    arc = np.array([[r * math.sin(t) + 8.0, r * (1 - math.cos(t)) + 8.0, t]
                    for t in np.linspace(0, 1.0, 20)])
    assert any("curvature" in m for m in check_se2_path(w, arc, fp, 0.8))
    spin = np.array([[8.0, 8.0, 0.0], [8.0, 8.0, 1.0]])
    assert any("on the spot" in m for m in check_se2_path(w, spin, fp, 0.8))
    jump = np.array([[8.0, 8.0, 0.0], [8.0, 8.5, 0.0]])       # sideways: not on a tangent arc
    assert any("not on an arc" in m for m in check_se2_path(w, jump, fp, 0.8))
    blocked = np.argwhere(w.occupancy(None, 0.0).blocked)[0]
    through = np.array([[(blocked[1] + 0.5) * 0.1 - 1.0, (blocked[0] + 0.5) * 0.1, 0.0],
                        [(blocked[1] + 0.5) * 0.1 + 1.0, (blocked[0] + 0.5) * 0.1, 0.0]])
    assert any("hits" in m for m in check_se2_path(w, through, fp, 0.8))


# ------------------------------------------------------------------------------------ planners

CASES = [("hybrid-astar", "reeds-shepp", Disc(0.25)), ("hybrid-astar", "dubins", Disc(0.25)),
         ("hybrid-astar", "reeds-shepp", Polygon.box(0.6, 0.35)),
         ("lattice", "reeds-shepp", Disc(0.25)), ("lattice", "dubins", Polygon.box(0.6, 0.35))]


@pytest.mark.parametrize("name,space,footprint", CASES)
def test_every_returned_path_is_kinematically_feasible(warehouse_world, name, space, footprint):
    import navfw
    import zlib
    rng = np.random.default_rng(zlib.crc32(f"{name} {space} {footprint.describe()}".encode()))
    # An expansion budget, not a time one: the outcome does not depend on the machine's load.
    planner = navfw.create("planner", name, turning_radius=0.6, space=space, time_limit=300.0,
                           max_expansions=50_000)
    solved = 0
    for i in range(14):
        free = i % 5 == 4
        start = random_free_pose(warehouse_world, footprint, rng)
        goal = random_free_pose(warehouse_world, footprint, rng, free_heading=free)
        plan = planner.plan_problem(make_problem(warehouse_world, start, goal, footprint))
        if not plan.solved:
            assert plan.status in (PlanStatus.NO_PATH, PlanStatus.INVALID_START,
                                   PlanStatus.INVALID_GOAL, PlanStatus.TIMEOUT), plan.status
            continue
        solved += 1
        assert plan.path.shape[1] == 3
        problems = check_se2_path(warehouse_world, plan.path, footprint, 0.6,
                                  start=(*start, start.theta), goal=(*goal, goal.theta))
        assert problems == [], (start, goal, problems[:3])
        if space == "dubins":
            d = np.diff(plan.path[:, :2], axis=0)
            ahead = d[:, 0] * np.cos(plan.path[:-1, 2]) + d[:, 1] * np.sin(plan.path[:-1, 2])
            assert (ahead > -1e-9).all()
    assert solved >= 9


def test_same_problem_same_path_and_a_goal_heading_tolerance(warehouse_world):
    import navfw
    fp = Disc(0.25)
    start, goal = Pose(1.0, 1.5, 0.0), Pose(14.0, 14.5, 2.0)
    a = navfw.create("planner", "hybrid-astar", turning_radius=0.6).plan_problem(
        make_problem(warehouse_world, start, goal, fp))
    b = navfw.create("planner", "hybrid-astar", turning_radius=0.6).plan_problem(
        make_problem(warehouse_world, start, goal, fp))
    assert a.solved and np.array_equal(a.path, b.path)
    tol = 0.3
    c = navfw.create("planner", "hybrid-astar", turning_radius=0.6,
                     goal_heading_tolerance=tol).plan_problem(make_problem(warehouse_world, start, goal, fp))
    assert c.solved
    assert check_se2_path(warehouse_world, c.path, fp, 0.6, goal=(*goal, goal.theta),
                          goal_heading_tolerance=tol) == []
    assert c.length <= a.length + 1e-9


def test_a_start_pose_in_an_obstacle_is_refused(warehouse_world):
    import navfw
    blocked = np.argwhere(warehouse_world.occupancy(None, 0.0).blocked)
    iy, ix = blocked[len(blocked) // 2]
    start = Pose((ix + 0.5) * 0.1, (iy + 0.5) * 0.1, 0.0)
    plan = navfw.create("planner", "hybrid-astar", turning_radius=0.6).plan_problem(
        make_problem(warehouse_world, start, Pose(8.0, 8.0, 0.0), Disc(0.2)))
    assert plan.status is PlanStatus.INVALID_START


def test_lattice_primitives_round_trip_through_json_and_bad_files_are_refused(tmp_path, warehouse_world):
    import navfw
    from navfw.planners.lattice import generate, load, save
    prims = generate(0.6, 0.1, reverse=True)
    path = tmp_path / "prims.json"
    save(prims, str(path))
    assert load(str(path), 0.6, 0.1) == prims
    planner = navfw.create("planner", "lattice", turning_radius=0.6, primitives_file=str(path))
    plan = planner.plan_problem(make_problem(warehouse_world, Pose(1.0, 1.5, 0.0),
                                             Pose(14.0, 14.5, 0.0), Disc(0.25)))
    assert plan.solved
    assert check_se2_path(warehouse_world, plan.path, Disc(0.25), 0.6) == []
    with pytest.raises(errors.BadInput, match="tighter"):
        load(str(path), 0.9, 0.1)
    data = path.read_text().replace('"length": [', '"length": [0.013, ', 1)
    data = data.replace('"steer": [', '"steer": [1, ', 1)
    bad = tmp_path / "bad.json"
    bad.write_text(data)
    with pytest.raises(errors.BadInput, match="lattice pose"):
        load(str(bad), 0.6, 0.1)


@pytest.mark.parametrize("name", ["hybrid-astar", "lattice"])
def test_plans_on_an_fcl_world_through_its_occupancy_and_a_free_start_heading(name):
    import navfw
    world = navfw.create("world", "hw0-fcl")
    case = world.cases["fine-c"]
    fp = Disc(0.1)
    start, goal = Pose(*case.start), Pose(*case.goal, 0.0)        # no start heading: faces the goal
    plan = navfw.create("planner", name, turning_radius=0.4).plan_problem(
        make_problem(world, start, goal, fp))
    assert plan.solved, plan.message
    bearing = math.atan2(goal[1] - start[1], goal[0] - start[0])
    assert plan.path[0, 2] == pytest.approx(bearing)
    assert check_se2_path(world, plan.path, fp, 0.4, start=(*start, None),
                          goal=(*goal, goal.theta)) == []


# ------------------------------------------- coarse worlds, exact goals, the turning radius

@pytest.mark.parametrize("name", ["hybrid-astar", "lattice"])
@pytest.mark.parametrize("footprint", [Disc(0.0), Disc(0.3), Polygon.box(0.8, 0.4)],
                         ids=["point", "disc", "box"])
def test_paths_on_a_coarse_world_are_free_under_its_motion_query_and_end_on_the_goal(
        name, footprint):
    """On a 0.5 m grid searched at 0.1 m, the chords between dense poses must not cut the
    corners of the world's cells (the world's margin was lost when grown at 0.5 m)."""
    import navfw
    from navfw.testing.worlds import kit_world
    world = kit_world("wall-gap")
    for r_min in (0.4, 0.5, 0.9):
        planner = navfw.create("planner", name, turning_radius=r_min)
        for start, goal in (((2.25, 2.25, None), (7.75, 2.25, None)),
                            ((2.25, 2.25, 0.0), (7.75, 2.25, -1.5708)),
                            ((1.25, 8.25, -0.5), (8.75, 6.75, None))):
            plan = planner.plan_problem(make_problem(world, Pose(*start), Pose(*goal), footprint))
            assert plan.solved, (r_min, start, goal, plan.message)
            assert check_se2_path(world, plan.path, footprint, r_min,
                                  start=start, goal=goal) == [], (r_min, start, goal)
            assert tuple(plan.path[-1, :2]) == goal[:2]


def test_the_turning_radius_comes_from_the_parameter_then_the_robot_then_the_plan_only_default():
    import navfw
    from navfw.se2.planning import PLAN_ONLY_TURNING_RADIUS
    from navfw.testing.worlds import kit_world
    problem = make_problem(kit_world("open"), Pose(1.25, 1.25, 0.0), Pose(8.75, 8.75, 0.0),
                           Disc(0.0))
    bicycle = navfw.create("robot", "bicycle")
    assert bicycle.turning_radius > 0
    for name in ("hybrid-astar", "lattice"):
        planner = navfw.create("planner", name)
        assert planner.turning_radius(problem) == PLAN_ONLY_TURNING_RADIUS
        assert planner.plan_problem(problem).stats.extra["turning_radius"] == PLAN_ONLY_TURNING_RADIUS
        planner.use_robot(bicycle)
        assert planner.turning_radius(problem) == bicycle.turning_radius
        plan = planner.plan_problem(problem)
        assert plan.solved and plan.stats.extra["turning_radius"] == bicycle.turning_radius
        given = navfw.create("planner", name, turning_radius=0.7)
        given.use_robot(bicycle)
        assert given.turning_radius(problem) == 0.7
        spinner = navfw.create("planner", name)
        spinner.use_robot(navfw.create("robot", "unicycle"))
        spinner.warm_up(problem.world)        # the warm-up does not refuse; the plan does
        with pytest.raises(errors.BadInput, match="turns on the spot.*turning_radius"):
            spinner.plan_problem(problem)


# ------------------------------------------------- endpoints inside the planner's check margin

@pytest.mark.parametrize("name", ["hybrid-astar", "lattice"])
@pytest.mark.parametrize("space", ["reeds-shepp", "dubins"])
def test_a_start_or_goal_next_to_the_map_edge_is_planned_from_and_to(name, space):
    """hw0's fine-b starts 0.05 m from the map's edge x = 5: the world calls the pose free, the
    planner's conservative grid (cells reaching past the bounds, grown by the check margin)
    does not. The search must leave (and enter) such a pose by moves the world checks itself,
    and every path must still pass the independent checker."""
    import navfw
    world = navfw.create("world", "hw0", cell_size=0.1)
    edge = Pose(4.95, -0.05, -math.pi / 2)
    inner = Pose(2.45, 0.25, None)
    r_min = 0.3
    planner = navfw.create("planner", name, turning_radius=r_min, space=space)
    fp = Disc(0.0)
    assert world_collision(world, *edge, edge.theta, fp) is None
    problem = make_problem(world, edge, inner, fp)
    res = planner.resolution(problem, r_min)
    fine = len(planner.primitives(r_min, res, space == "reeds-shepp").key_of_fine)
    model = planner.collision_model(problem, res, fine)
    from navfw.se2 import kernel
    assert not kernel.pose_free(*edge, edge.theta, model.blocked, model.rowsum, model.clear, model.far,
                                model.xmin, model.ymin, model.resolution, model.runs, model.mask_start,
                                model.mask_of_fine, model.fine), "the premise: the grid refuses it"
    side = Pose(4.95, -1.0, math.pi / 2)            # 0.05 m from the edge too, clear of landmarks
    for start, goal in ((edge, inner), (side, Pose(2.45, -1.0, math.pi)),
                        (Pose(2.45, -1.0, 0.0), Pose(4.95, -1.0, -math.pi / 2)),
                        (Pose(2.45, -1.0, math.pi), Pose(4.95, -1.0, None))):
        plan = planner.plan_problem(make_problem(world, start, goal, fp))
        assert plan.solved, (start, goal, plan.status, plan.message)
        problems = check_se2_path(world, plan.path, fp, r_min, start=(*start, start.theta),
                                  goal=(*goal, goal.theta))
        assert problems == [], (start, goal, problems[:3])
        if space == "dubins":
            d = np.diff(plan.path[:, :2], axis=0)
            ahead = d[:, 0] * np.cos(plan.path[:-1, 2]) + d[:, 1] * np.sin(plan.path[:-1, 2])
            assert (ahead > -1e-9).all()
    # A pose the world itself calls blocked (outside the bounds) is still refused.
    plan = planner.plan_problem(make_problem(world, Pose(5.2, -0.05, 0.0), inner, fp))
    assert plan.status is PlanStatus.INVALID_START


def test_a_start_refused_for_overhanging_the_map_edge_says_so():
    # The world lets a box overhang x = 5 (it bounds the reference point only); the planner's
    # grid blocks beyond the edge, and its refusal names the edge instead of a mystery cell.
    world = navfw.create("world", "hw0")
    planner = navfw.create("planner", "hybrid-astar", turning_radius=0.3)
    plan = planner.solve(Problem(world, Pose(4.95, -0.05, -math.pi / 2), Pose(2.0, -1.0, math.pi),
                                 footprint=Polygon.box(0.6, 0.4)))
    assert plan.status is PlanStatus.INVALID_START
    assert "reach past the map's edge, x in [-2, 5]" in plan.message


def _slot_world() -> ArrayWorld:
    """An open 8 x 8 m floor (0.1 m cells) with a 0.8 m wide slot running up from y = 5."""
    blocked = np.zeros((80, 80), dtype=bool)
    blocked[50:, 30:36] = True
    blocked[50:, 44:50] = True          # the slot: x in [3.6, 4.4]
    return ArrayWorld(blocked, resolution=0.1)


def test_a_goal_without_heading_is_accepted_where_the_box_fits_at_some_heading():
    # A 1.0 x 0.4 box fits the 0.8 m slot only lengthwise (heading +-pi/2); its bounding disc
    # (1.08 m across) fits nowhere in it. Planners that choose the heading accept the goal.
    world, box = _slot_world(), Polygon.box(1.0, 0.4)
    problem = Problem(world, Pose(4.0, 2.0, 0.0), Pose(4.0, 6.0), footprint=box)
    grid = navfw.create("planner", "astar").plan_problem(problem)
    assert grid.status is PlanStatus.INVALID_GOAL and "bounding disc" in grid.message
    plan = navfw.create("planner", "hybrid-astar", turning_radius=0.5).plan_problem(problem)
    assert plan.status is PlanStatus.SOLVED, plan.message
    assert abs(abs(plan.path[-1][2]) - math.pi / 2) < 0.2          # it arrives lengthwise
    assert check_se2_path(world, plan.path, box, 0.5) == []
    # at no heading free: one line naming the sweep
    inside = Problem(world, Pose(4.0, 2.0, 0.0), Pose(3.3, 6.0), footprint=box)
    refused = navfw.create("planner", "hybrid-astar", turning_radius=0.5).plan_problem(inside)
    assert refused.status is PlanStatus.INVALID_GOAL and "at every one of 72 headings" in refused.message


def test_the_lattice_keys_states_on_blocks_its_long_straight_always_leaves(tmp_path):
    """The default closed-set cell is 4 grid cells when the set has the 4-step straight (a
    one-step straight from a node stays in its block 3 times in 4 and is pruned there), and
    the grid's own cell for a loaded set with only one-step straights."""
    from navfw.se2.lattice import LONG_STRAIGHT, generate, save, straight_reach, to_tables
    long_set, short_set = generate(0.6, 0.1, True), generate(0.6, 0.1, True, long_straight=1)
    assert straight_reach(to_tables(long_set)) == pytest.approx(LONG_STRAIGHT * 0.1)
    assert straight_reach(to_tables(short_set)) == pytest.approx(0.1)
    path = tmp_path / "short.json"
    save(short_set, str(path))
    for params, cell in (({}, LONG_STRAIGHT * 0.1), ({"primitives_file": str(path)}, 0.1)):
        planner = navfw.create("planner", "lattice", turning_radius=0.6, **params)
        prims = planner.primitives(0.6, 0.1, True)
        assert planner.default_state_cell(prims, 0.1) == pytest.approx(cell)


def test_headings_are_wrapped_as_wrap_angle_wraps_each_bit_for_bit():
    from navfw.pose import wrap_angle
    from navfw.se2.planning import wrap_headings
    rng = np.random.default_rng(5)
    theta = np.concatenate((rng.uniform(-20.0, 20.0, 2000), [math.pi, -math.pi, 0.0, 3 * math.pi,
                                                              -3 * math.pi, np.nextafter(math.pi, 0)]))
    assert np.array_equal(wrap_headings(theta), [wrap_angle(t) for t in theta])
