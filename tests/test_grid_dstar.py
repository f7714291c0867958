"""dstar-lite: complete where astar-online gets stuck, exact after every repair, cheap replans."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw import registry
from navfw.grid.search import SearchOptions
from navfw.runner import Pipeline, RunConfig, run_pipeline
from navfw.types import PlanStatus
from navfw.planners.dstar_lite import Navigator
from tests._grid_oracle import SQRT2, ArrayWorld, dead_end_blocked, oracle_cost, random_problem


def _run(world, planner, start, goal):
    pipeline = Pipeline(RunConfig(), world, planner, registry.create("robot", "unicycle"),
                        registry.create("controller", "p"), registry.create("estimator", "truth"),
                        world.centre(start), world.centre(goal), "interleave")
    return run_pipeline(pipeline)


def test_dead_end_stops_online_astar_but_not_dstar_lite():
    blocked, start, goal = dead_end_blocked()
    world = ArrayWorld(blocked)
    online = navfw.create("planner", "astar-online").plan(world, world.centre(start), world.centre(goal))
    assert online.status is PlanStatus.STUCK
    plan = navfw.create("planner", "dstar-lite", sensor_range=2.0).plan(
        world, world.centre(start), world.centre(goal))
    assert plan.solved, plan.message
    cells = world.layers.planning.cells_of(plan.path)
    assert tuple(cells[-1]) == goal and not blocked[cells[:, 1], cells[:, 0]].any()
    assert np.abs(np.diff(cells, axis=0)).max() == 1          # a walk of single moves
    assert (cells[:, 0] >= 19).any()                            # it did walk into the trap first
    assert plan.stats.extra["replans"] > 0 and plan.stats.extra["discovered_cells"] > 0


def test_dead_end_through_the_runner():
    blocked, start, goal = dead_end_blocked()
    world = ArrayWorld(blocked)
    stuck = _run(world, navfw.create("planner", "astar-online"), start, goal)
    assert stuck.status == "stuck"
    reached = _run(world, navfw.create("planner", "dstar-lite", sensor_range=2.0), start, goal)
    assert reached.status == "reached", reached.message
    assert reached.replans > 0 and reached.collision is None
    assert math.dist(reached.trajectory[-1, 1:3], world.centre(goal)) < 0.1


def test_replans_expand_fewer_nodes_than_planning_from_scratch():
    blocked, start, goal = dead_end_blocked()
    world = ArrayWorld(blocked)
    plan = navfw.create("planner", "dstar-lite", sensor_range=2.0, compare_from_scratch=True).plan(
        world, world.centre(start), world.centre(goal))
    extra = plan.stats.extra
    assert len(extra["replan_expansions"]) == len(extra["scratch_expansions"]) == extra["replans"]
    assert sum(extra["replan_expansions"]) < sum(extra["scratch_expansions"]) / 3
    rng = np.random.default_rng(2)
    incremental = scratch = 0
    for _ in range(6):
        blocked, start, goal = random_problem(rng, max_size=60, density=0.2)
        world = ArrayWorld(blocked)
        plan = navfw.create("planner", "dstar-lite", sensor_range=3.0, compare_from_scratch=True).plan(
            world, world.centre(start), world.centre(goal))
        incremental += sum(plan.stats.extra["replan_expansions"])
        scratch += sum(plan.stats.extra.get("scratch_expansions", []))
    assert incremental < scratch / 3


@pytest.mark.parametrize("corner_cutting,diagonal_cost", [(True, 1.0), (False, SQRT2)])
def test_repaired_distances_are_exact_after_every_discovery(corner_cutting, diagonal_cost):
    """After each step's repair, g(start) is the optimum on the map known so far (scipy oracle)."""
    rng = np.random.default_rng(int(corner_cutting))
    options = SearchOptions(diagonal_cost=diagonal_cost, corner_cutting=corner_cutting)
    checked = 0
    for _ in range(30):
        blocked, start, goal = random_problem(rng, max_size=24, density=0.3)
        cost = np.where(rng.random(blocked.shape) < 0.3, rng.uniform(1, 3, blocked.shape), 1.0)
        world = ArrayWorld(blocked, cost)
        grid = world.layers.planning
        nav = Navigator(grid, start, goal, options, sensor_range=1.5)
        cell = start
        for _ in range(400):
            nav.observe(world.centre(cell))
            best = oracle_cost(nav.known, cell, goal, diagonal_cost=diagonal_cost,
                               corner_cutting=corner_cutting, cost=cost)
            core = nav.core
            index = cell[1] * grid.nx + cell[0]
            assert min(core.g[index], core.rhs[index]) == pytest.approx(best, abs=1e-9)
            checked += 1
            if cell == goal or math.isinf(best):
                break
            cell = nav.next_cell()
        assert cell == goal or math.isinf(oracle_cost(blocked, start, goal, diagonal_cost=diagonal_cost,
                                                      corner_cutting=corner_cutting))
    assert checked > 200


def test_full_knowledge_gives_the_optimal_path():
    rng = np.random.default_rng(8)
    for _ in range(20):
        blocked, start, goal = random_problem(rng, max_size=25, density=0.25)
        world = ArrayWorld(blocked)
        d = navfw.create("planner", "dstar-lite", sensor_range=100.0).plan(
            world, world.centre(start), world.centre(goal))
        best = oracle_cost(blocked, start, goal)
        if math.isinf(best):
            assert d.status is PlanStatus.NO_PATH and "unreachable" in d.message
        else:
            assert d.cost == pytest.approx(best, abs=1e-9)
            assert d.stats.extra["replans"] == 0


def test_unreachable_goal_is_reported_after_exploring():
    blocked = np.zeros((12, 12), dtype=bool)
    blocked[3:9, 3] = blocked[3:9, 8] = blocked[3, 3:9] = blocked[8, 3:9] = True   # a closed box
    world = ArrayWorld(blocked)
    plan = navfw.create("planner", "dstar-lite", sensor_range=1.0).plan(
        world, world.centre((0, 0)), world.centre((5, 5)))
    assert plan.status is PlanStatus.NO_PATH
    assert "unreachable" in plan.message and plan.stats.extra["discovered_cells"] >= 20


def test_each_repair_gets_the_full_time_budget(monkeypatch):
    # A session that has been driving for longer than time_limit must not time out its next
    # repair: the budget is per repair, like a plan, not counted from the session's start.
    import navfw.planners.dstar_lite as dl
    from navfw.types import Problem
    from tests._grid_oracle import ArrayWorld, dead_end_blocked

    blocked, start, goal = dead_end_blocked()
    world = ArrayWorld(blocked)
    planner = navfw.create("planner", "dstar-lite", time_limit=0.5, sensor_range=2.0)
    problem = Problem(world, (start[0] + 0.5, start[1] + 0.5), (goal[0] + 0.5, goal[1] + 0.5))
    session = planner.session(problem, planner.plan_problem(problem))
    clock = [dl.time.perf_counter() + 3600.0]          # an hour of driving later
    monkeypatch.setattr(dl.time, "perf_counter", lambda: clock[0])
    session.next_waypoint(problem.start)
    assert session.nav.core.deadline > clock[0]
