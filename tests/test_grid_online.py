"""Online A*: one neighbour step at a time, never loops, reports dead ends."""

from __future__ import annotations

import numpy as np
import pytest

import navfw
from navfw.grid.world import GridLayers, GridWorld
from navfw.grid import OccupancyGrid
from navfw.types import PlanStatus
from tests._grid_oracle import ArrayWorld as CostWorld  # with a terrain cost layer
from navfw.worlds.hw0 import Hw0World


class ArrayWorld(GridWorld):
    """A test world made from a boolean array (1 m cells from the origin)."""

    def __init__(self, blocked: np.ndarray) -> None:
        super().__init__()
        self._blocked = blocked

    def build_layers(self) -> GridLayers:
        grid = OccupancyGrid(self._blocked, 0.0, 0.0, 1.0)
        return GridLayers(grid, grid)


@pytest.mark.parametrize("case", list(Hw0World.cases))
def test_online_paths_step_to_adjacent_free_cells_and_reach_the_goal(case):
    c = Hw0World.cases[case]
    world = navfw.create("world", "hw0", **c.world_params)
    grid = world.occupancy()
    plan = navfw.create("planner", "astar-online").plan(world, c.start, c.goal)
    assert plan.status is PlanStatus.SOLVED
    cells = grid.cells_of(plan.path)
    assert (np.abs(np.diff(cells, axis=0)).max(axis=1) == 1).all()
    assert not grid.blocked[cells[:, 1], cells[:, 0]].any()
    assert tuple(cells[-1]) == grid.cell_of(*c.goal)
    assert len({tuple(c) for c in cells}) == len(cells)   # never revisits a cell


def test_dead_end_is_reported_in_bounded_time():
    # A blind corridor pointing at the goal: greedy steps enter it and find every neighbour
    # blocked or closed at its end; offline A* goes round the wall through the gap at the bottom.
    blocked = np.zeros((15, 15), dtype=bool)
    blocked[2:, 10] = True        # wall between start and goal, open at y = 0..1
    blocked[6, 3:10] = True       # corridor walls either side of row 7
    blocked[8, 3:10] = True
    world = ArrayWorld(blocked)
    online = navfw.create("planner", "astar-online").plan(world, (3.5, 7.5), (13.5, 7.5))
    assert online.status is PlanStatus.STUCK
    assert len(online.path) > 1 and "dead end" in online.message
    offline = navfw.create("planner", "astar").plan(world, (3.5, 7.5), (13.5, 7.5))
    assert offline.status is PlanStatus.SOLVED


def test_online_never_loops_on_random_maps():
    rng = np.random.default_rng(3)
    for _ in range(100):
        blocked = rng.random((12, 12)) < 0.35
        blocked[0, 0] = blocked[11, 11] = False
        plan = navfw.create("planner", "astar-online").plan(ArrayWorld(blocked), (0.5, 0.5), (11.5, 11.5))
        assert plan.status in (PlanStatus.SOLVED, PlanStatus.STUCK)
        assert len(plan.path) <= (~blocked).sum()


def test_a_stuck_walk_reports_the_cost_of_its_partial_path_with_terrain():
    blocked = np.zeros((15, 15), dtype=bool)
    blocked[2:, 10] = True
    blocked[6, 3:10] = True
    blocked[8, 3:10] = True
    cost = np.full(blocked.shape, 3.0)
    world = CostWorld(blocked, cost)
    plan = navfw.create("planner", "astar-online").plan(world, (3.5, 7.5), (13.5, 7.5))
    assert plan.status is PlanStatus.STUCK
    # diagonal_cost 1: every move costs one cell times the terrain cost (3) of the cell entered
    assert plan.cost == pytest.approx(3.0 * (len(plan.path) - 1))


def test_the_interleaved_walk_out_of_budget_is_a_timeout_not_a_dead_end():
    world = ArrayWorld(np.zeros((10, 10), dtype=bool))
    planner = navfw.create("planner", "astar-online", max_expansions=2)
    problem = navfw.types.Problem(world, (0.5, 0.5), (9.5, 9.5), 0.0, 0)
    session = planner.session(problem, navfw.types.Plan(PlanStatus.SOLVED))
    position = (0.5, 0.5)
    with pytest.raises(navfw.errors.PlannerTimedOut):
        for _ in range(3):
            position = session.next_waypoint(position)


def test_the_interleaved_walk_starts_from_a_position_on_the_far_bounds():
    # (10, 10) is inside the closed bounds but cell_of puts it one past the last cell.
    world = ArrayWorld(np.zeros((10, 10), dtype=bool))
    problem = navfw.types.Problem(world, (10.0, 10.0), (0.5, 0.5), 0.0, 0)
    planner = navfw.create("planner", "astar-online")
    session = planner.session(problem, planner.plan_problem(problem))
    assert session.next_waypoint((10.0, 10.0)) == (8.5, 8.5)
