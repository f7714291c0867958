"""The grid planners' per-plan fast paths give what the plain code gives (navfw/grid/planner.py,
navfw/occupancy.py, navfw/contract.py, navfw/defaults.py)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import navfw
from navfw.compile_clock import planning_clock
from navfw.grid.search import SearchOptions
from navfw.occupancy import OccupancyGrid
from navfw.types import Plan, PlanStatus

DEN312D = Path(__file__).parent / "data" / "den312d.map"
START, GOAL = (28.5, 42.5), (50.5, 10.5)


@pytest.mark.parametrize("name", ["astar", "dijkstra", "weighted-astar", "jps", "theta-star"])
def test_options_equal_the_dataclass_built_from_the_parameters(name):
    planner = navfw.create("planner", name, time_limit=3.5)
    p = planner.params
    before = planning_clock()
    options = planner.options()
    after = planning_clock()
    plain = SearchOptions(diagonal_cost=p.diagonal_cost, heuristic=p.heuristic,
                          corner_cutting=p.corner_cutting, max_expansions=p.max_expansions,
                          deadline=options.deadline, weight=getattr(p, "epsilon", 1.0))
    assert type(options) is SearchOptions and options == plain
    assert before + 3.5 <= options.deadline <= after + 3.5
    for field in dataclasses.fields(SearchOptions):          # a new field is not left unset
        assert getattr(options, field.name) == getattr(plain, field.name)
    with pytest.raises(dataclasses.FrozenInstanceError):
        options.deadline = 0.0


def test_options_follow_new_parameters():
    planner = navfw.create("planner", "astar", max_expansions=5)
    assert planner.options().max_expansions == 5
    planner.params = dataclasses.replace(planner.params, max_expansions=9, heuristic="zero")
    options = planner.options()
    assert (options.max_expansions, options.heuristic) == (9, "zero")


def test_centers_are_the_same_arithmetic_for_every_input():
    grid = OccupancyGrid(np.zeros((5, 7), dtype=bool), -3.7, 1.3, 0.1)
    rng = np.random.default_rng(0)
    cells = rng.integers(0, 7, size=(50, 2))
    expected = np.array([[-3.7 + (ix + 0.5) * 0.1, 1.3 + (iy + 0.5) * 0.1] for ix, iy in cells.tolist()])
    for given in (cells, cells.astype(np.int32), cells.tolist(), cells.astype(float)):
        got = grid.centers(given)
        assert got.dtype == np.float64 and np.array_equal(got, expected)
    assert grid.centers(np.empty((0, 2), dtype=np.int64)).shape == (0, 2)
    assert grid.centers(np.array([2, 3])).shape == (1, 2)
    assert cells.dtype.kind == "i"                           # the input is not changed


def test_a_grid_plan_is_usable_and_its_drawing_arrays_are_shared_read_only():
    world = navfw.create("world", "movingai", file=str(DEN312D))
    plan = navfw.create("planner", "astar").plan(world, START, GOAL)
    assert plan.status is PlanStatus.SOLVED and plan.path.dtype == np.float64
    assert plan.drawing.edges.shape == (0, 2, 2) and not plan.drawing.edges.flags.writeable
    assert len(plan.drawing.expanded) == plan.stats.expanded


def test_endpoint_fast_path_keeps_the_messages():
    world = navfw.create("world", "movingai", file=str(DEN312D))
    planner = navfw.create("planner", "astar")
    blocked = world.occupancy(None).blocked
    iy, ix = np.argwhere(blocked)[0]
    point = world.occupancy(None).center(int(ix), int(iy))
    start = planner.plan(world, point, GOAL)
    assert start.status is PlanStatus.INVALID_START and start.message.startswith("start (")
    goal = planner.plan(world, GOAL, point)
    assert goal.status is PlanStatus.INVALID_GOAL and goal.message.startswith("goal (")
    outside = planner.plan(world, GOAL, (1e6, 0.0))
    assert outside.status is PlanStatus.INVALID_GOAL and "outside the bounds" in outside.message


def test_contract_fast_path_still_names_bad_plans():
    from navfw import contract
    from navfw.errors import PluginContractError

    planner = navfw.create("planner", "astar")
    good = Plan(PlanStatus.SOLVED, np.zeros((3, 2)), 1.0)
    assert contract.plan(planner, good) is good
    for bad in (Plan(PlanStatus.SOLVED, np.zeros((0, 2)), 1.0), Plan(PlanStatus.SOLVED, np.zeros((3, 4)), 1.0),
                Plan("solved", np.zeros((3, 2)), 1.0)):
        with pytest.raises(PluginContractError):
            contract.plan(planner, bad)
    listed = contract.plan(planner, Plan(PlanStatus.SOLVED, [[0, 0], [1, 1]], 1.0))
    assert isinstance(listed.path, np.ndarray) and listed.path.dtype == np.float64


def test_compiled_path_centres_are_the_bits_of_grid_centers():
    from navfw.grid import path_kernel

    rng = np.random.default_rng(3)
    for xmin, ymin, res in ((-3.7, 1.3, 0.1), (0.0, 0.0, 1.0), (123.456, -98.7, 0.05), (1e-3, 7.0, 0.3)):
        grid = OccupancyGrid(np.zeros((4, 4), dtype=bool), xmin, ymin, res)
        cells = rng.integers(0, 100_000, size=(2000, 2))
        got = path_kernel.centers(cells, xmin, ymin, res)
        assert got.tobytes() == grid.centers(cells).tobytes()


def _problem(world, start, goal, **kw):
    from navfw.pose import Pose
    from navfw.types import Problem

    return Problem(world, Pose.of(start), Pose.of(goal), **kw)


def test_the_one_endpoint_check_answers_as_the_world_does():
    from navfw.defaults import validate_endpoints

    world = navfw.create("world", "movingai", file=str(DEN312D))
    planner = navfw.create("planner", "astar")
    grid = world.occupancy(None)
    free = [grid.center(int(ix), int(iy)) for iy, ix in np.argwhere(~grid.blocked)[::97]]
    blocked = [grid.center(int(ix), int(iy)) for iy, ix in np.argwhere(grid.blocked)[::211]]
    b = world.bounds
    edges = [(b.xmin, b.ymin), (b.xmax, b.ymax), (b.xmax + 1e-9, 5.5), (-0.5, 3.5)]
    for radius in (0.0, 0.6):
        for start in free[:6] + blocked[:3] + edges:
            for goal in free[6:9] + blocked[3:5] + edges:
                problem = _problem(world, start, goal, radius=radius)
                fast = planner.validate(problem)
                plain = validate_endpoints(problem)
                assert (fast is None) == (plain is None)
                if fast is not None:
                    assert (fast.status, fast.message) == (plain.status, plain.message)


def test_the_checked_cells_serve_only_their_own_problem():
    world = navfw.create("world", "movingai", file=str(DEN312D))
    planner = navfw.create("planner", "astar")
    there = (31.5, 40.5)
    problem = _problem(world, START, GOAL)
    assert planner.validate(problem) is None and planner._endpoints is not None
    other = _problem(world, START, there)
    direct = planner.solve(other)                      # another problem: its own cells
    assert direct.solved and np.allclose(direct.path[-1], there) and planner._endpoints is None
    assert planner.validate(problem) is None
    problem.goal = other.goal                          # changed after the check: checked again
    moved = planner.solve(problem)
    assert np.allclose(moved.path[-1], there) and planner._endpoints is None
    assert np.allclose(planner.plan(world, START, GOAL).path[-1], GOAL)
    stay = planner.plan(world, START, START)           # answered without solve: nothing kept
    assert stay.solved and len(stay.path) == 1 and planner._endpoints is None


def test_other_resolutions_and_worlds_take_the_generic_check():
    from navfw.footprint import parse_footprint
    from navfw.grid.planner import native_endpoints

    world = navfw.create("world", "movingai", file=str(DEN312D))
    problem = _problem(world, START, GOAL)
    assert native_endpoints(navfw.create("planner", "astar"), problem) is not None
    coarse = navfw.create("planner", "astar", resolution=2.0)
    assert native_endpoints(coarse, problem) is None and coarse.plan(world, START, GOAL).solved
    car = _problem(world, START, GOAL, footprint=parse_footprint("box:0.6x0.4"))
    assert native_endpoints(navfw.create("planner", "astar"), car) is None


def test_plan_takes_float_pairs_as_poses_and_refuses_bad_points_in_order():
    from navfw.defaults import endpoint_pose
    from navfw.pose import Pose

    pose = endpoint_pose("start", (1.5, -2.25))
    assert type(pose) is Pose and pose == Pose(1.5, -2.25) and pose.theta is None
    assert endpoint_pose("start", [1, 2]) == Pose(1.0, 2.0)
    assert endpoint_pose("goal", (1.0, 2.0, 7.0)) == Pose(1.0, 2.0, 7.0)
    assert endpoint_pose("goal", (float("nan"), 1.0)) == "goal (nan, 1.0) is not a finite point"
    world = navfw.create("world", "movingai", file=str(DEN312D))
    planner = navfw.create("planner", "astar")
    both = planner.plan(world, (float("inf"), 1.0), (float("nan"), 1.0))
    assert both.status is PlanStatus.INVALID_START
    assert planner.plan(world, START, (float("nan"), 1.0)).status is PlanStatus.INVALID_GOAL


def test_compiled_results_carry_every_search_result_field():
    from navfw.grid.search import LazyClosedResult, SearchResult, SortedClosedResult

    path = np.array([[0, 0], [1, 1]], dtype=np.int64)
    order = np.array([0, 4], dtype=np.int32)
    plain = SearchResult("solved", path, 1.5, 2, np.array([[0, 0], [1, 1]], dtype=np.int64))
    for kind in (LazyClosedResult, SortedClosedResult):
        for made in (kind.solved(path, 1.5, 2, order, 3), kind("solved", path, 1.5, 2, order=order, nx=3)):
            assert isinstance(made, SearchResult)
            for field in dataclasses.fields(SearchResult):
                assert np.array_equal(getattr(made, field.name), getattr(plain, field.name)), field.name
