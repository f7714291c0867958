"""Offline A*: optimal against an independent Dijkstra oracle, exact homework semantics."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.grid import OccupancyGrid
from navfw.grid.search import SearchOptions, astar, path_cost
from navfw.types import PlanStatus
from tests.oracles import optimal_cost, random_grid
from navfw.worlds.hw0 import Hw0World

SQRT2 = math.sqrt(2)


def _free_pair(rng, blocked):
    free = np.argwhere(~blocked)
    a, b = free[rng.choice(len(free), 2, replace=False)]
    return (int(a[1]), int(a[0])), (int(b[1]), int(b[0]))


@pytest.mark.parametrize("diagonal_cost,heuristic", [(1.0, "chebyshev"), (1.0, "auto"),
                                                     (SQRT2, "octile"), (SQRT2, "auto"),
                                                     (SQRT2, "zero"), (SQRT2, "euclidean")])
@pytest.mark.parametrize("corner_cutting", [True, False])
def test_astar_cost_equals_dijkstra_on_random_grids(diagonal_cost, heuristic, corner_cutting):
    rng = np.random.default_rng(int(diagonal_cost * 100) + corner_cutting)
    opts = SearchOptions(diagonal_cost=diagonal_cost, heuristic=heuristic, corner_cutting=corner_cutting)
    checked = 0
    for _ in range(60):
        blocked = random_grid(rng, (int(rng.integers(5, 30)), int(rng.integers(5, 30))), rng.uniform(0.05, 0.4))
        if (~blocked).sum() < 2:
            continue
        start, goal = _free_pair(rng, blocked)
        want = optimal_cost(blocked, start, goal, diagonal_cost, corner_cutting)
        got = astar(blocked, start, goal, opts)
        if math.isinf(want):
            assert got.status == "no_path"
            continue
        assert got.status == "solved"
        assert got.cost == pytest.approx(want, abs=1e-9)
        # The returned path is a real 8-connected path of free cells with that cost.
        steps = np.abs(np.diff(got.path, axis=0))
        assert steps.max() <= 1 and (steps.sum(axis=1) >= 1).all()
        assert not blocked[got.path[:, 1], got.path[:, 0]].any()
        assert path_cost(got.path, diagonal_cost) == pytest.approx(got.cost)
        if not corner_cutting:
            for (x0, y0), (x1, y1) in zip(got.path[:-1], got.path[1:]):
                if x0 != x1 and y0 != y1:
                    assert not blocked[y0, x1] and not blocked[y1, x0]
        checked += 1
    assert checked > 30


def test_terrain_cost_layer_is_minimised():
    rng = np.random.default_rng(7)
    for _ in range(40):
        blocked = random_grid(rng, (15, 18), 0.2)
        cost = rng.choice([1.0, 1.0, 3.0, 10.0], size=blocked.shape)
        start, goal = _free_pair(rng, blocked)
        want = optimal_cost(blocked, start, goal, SQRT2, True, cost)
        got = astar(blocked, start, goal, SearchOptions(diagonal_cost=SQRT2, heuristic="octile"), cost)
        assert (got.status == "no_path") if math.isinf(want) else got.cost == pytest.approx(want)


@pytest.mark.parametrize("case", list(Hw0World.cases))
@pytest.mark.parametrize("diagonal_cost", [1.0, SQRT2])
def test_astar_on_the_homework_cases_is_optimal(case, diagonal_cost):
    c = Hw0World.cases[case]
    world = navfw.create("world", "hw0", **c.world_params)
    grid = world.occupancy()
    plan = navfw.create("planner", "astar", diagonal_cost=diagonal_cost).plan(world, c.start, c.goal)
    assert plan.status is PlanStatus.SOLVED
    want = optimal_cost(grid.blocked, grid.cell_of(*c.start), grid.cell_of(*c.goal), diagonal_cost, True)
    assert plan.cost == pytest.approx(want * grid.resolution)
    assert plan.path[0] == pytest.approx(c.start) and plan.path[-1] == pytest.approx(c.goal)
    assert len(plan.drawing.expanded) == plan.stats.expanded > 0


def test_tie_breaking_prefers_lowest_h():
    # On an empty grid the diagonal-distance heuristic is exact, so every cell of the optimal
    # "cone" has the same f; breaking ties by lowest h expands only the cells of one path.
    blocked = np.zeros((20, 20), dtype=bool)
    for diagonal_cost, heuristic in ((SQRT2, "octile"), (1.0, "chebyshev")):
        got = astar(blocked, (0, 0), (15, 7), SearchOptions(heuristic=heuristic, diagonal_cost=diagonal_cost))
        assert got.expanded == len(got.path) == 16


def test_no_path_and_expansion_budget():
    blocked = np.zeros((9, 9), dtype=bool)
    blocked[:, 4] = True
    assert astar(blocked, (0, 0), (8, 8)).status == "no_path"
    blocked[4, 4] = False
    assert astar(blocked, (0, 0), (8, 8), SearchOptions(max_expansions=3)).status == "timeout"


def test_grid_planner_reports_blocked_start_at_other_resolution():
    world = navfw.create("world", "hw0")
    plan = navfw.create("planner", "astar").plan(world, (1.77, -2.44), (0.95, -1.55))
    assert plan.status is PlanStatus.INVALID_START
    assert "landmark 7" in plan.message


def test_resampled_grid_is_conservative():
    world = navfw.create("world", "hw0")
    coarse = world.occupancy(resolution=0.5)
    fine = world.occupancy()
    # every blocked fine cell lies inside a blocked coarse cell
    cells = np.argwhere(fine.blocked)
    pts = fine.centers(cells[:, ::-1])
    assert coarse.blocked_at(pts).all()
    assert isinstance(coarse, OccupancyGrid) and coarse.resolution == 0.5
