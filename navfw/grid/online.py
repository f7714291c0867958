"""Online A*'s walk: the compiled whole walk, its readable reference, and the interleaved session.

The planner `astar-online` (navfw.planners.astar_online) registers the class; the steps are
navfw.grid.search.online_step, compiled in navfw.grid.online_kernel.
"""

from __future__ import annotations

import numpy as np

from navfw.errors import PlannerStuck, PlannerTimedOut
from navfw.grid import OccupancyGrid, compiled_search, core_choice
from navfw.grid.planner import GridPlanner, endpoint_cells
from navfw.grid.search import SearchOptions, SearchResult, _heuristic_code, online_step
from navfw.sessions import PlanSession
from navfw.types import Plan, Point, Problem

_EMPTY = np.empty(0, dtype=np.float64)


def online_walk(grid: OccupancyGrid, start: tuple[int, int], goal: tuple[int, int],
                options: SearchOptions) -> SearchResult:
    """Online A*'s whole walk from start to goal in the compiled core (the steps, cost,
    expansions and closed cells of `online_walk_reference`)."""
    kernel = compiled_search.load("online_kernel", grid.nx * grid.ny)
    if kernel is None:
        return core_choice.timed_reference(lambda: online_walk_reference(grid, start, goal, options))
    nx, ny = grid.nx, grid.ny
    blocked = np.ascontiguousarray(grid.blocked, dtype=np.bool_).reshape(-1)
    cost = _EMPTY if grid.cost is None else np.ascontiguousarray(grid.cost, dtype=np.float64).reshape(-1)
    closed = np.zeros(nx * ny, dtype=np.uint8)
    path = np.empty(nx * ny + 1, dtype=np.int64)
    out = np.zeros(3)
    code, d2 = _heuristic_code(options.heuristic, options.diagonal_cost)
    status = kernel.walk(blocked, cost, nx, ny, start[1] * nx + start[0], goal[1] * nx + goal[0],
                         float(options.diagonal_cost), code, d2, float(options.weight),
                         bool(options.corner_cutting), int(options.max_expansions), closed, path, out)
    flat = path[:int(out[1])]
    cells = np.column_stack((flat % nx, flat // nx)).astype(np.int64)
    shut = np.flatnonzero(closed)
    closed_cells = np.column_stack((shut % nx, shut // nx)).astype(np.int64)
    name = {kernel.SOLVED: "solved", kernel.STUCK: "stuck", kernel.BUDGET: "timeout"}[status]
    return SearchResult(name, cells, float(out[0]), int(out[2]), closed_cells)


def online_walk_reference(grid: OccupancyGrid, start: tuple[int, int], goal: tuple[int, int],
                          options: SearchOptions) -> SearchResult:
    """Online A*'s walk, one `online_step` at a time (the readable definition)."""
    walk = OnlineWalk(grid, goal, options)
    cells = [start]
    cell = start
    while cell != goal:
        nxt = walk.step(cell)
        if nxt is None:
            status = "timeout" if walk.out_of_budget else "stuck"
            # walk.g is the partial path's cost, terrain included
            return SearchResult(status, np.array(cells, dtype=np.int64), walk.g,
                                walk.expanded, np.argwhere(walk.closed)[:, ::-1])
        cells.append(nxt)
        cell = nxt
    path = np.array(cells, dtype=np.int64)
    return SearchResult("solved", path, walk.g, walk.expanded, np.argwhere(walk.closed)[:, ::-1])


class OnlineWalk:
    """The state online A* carries between steps: the closed mask and the g so far."""

    def __init__(self, grid: OccupancyGrid, goal: tuple[int, int], options: SearchOptions) -> None:
        self.grid = grid
        self.goal = goal
        self.options = options
        self.closed = np.zeros(grid.shape, dtype=bool)
        self.g = 0.0
        self.expanded = 0
        self.out_of_budget = False

    def step(self, current: tuple[int, int]) -> tuple[int, int] | None:
        """The next cell from `current`, or None at a dead end or when the budget is spent."""
        if self.options.max_expansions and self.expanded >= self.options.max_expansions:
            self.out_of_budget = True
            return None
        self.expanded += 1
        found = online_step(self.grid.blocked, current, self.goal, self.closed, self.g,
                            self.options, self.grid.cost)
        if found is None:
            return None
        cell, self.g = found
        return cell


class OnlineSession(PlanSession):
    """Interleaved online A*: each waypoint is one step from the robot's actual cell."""

    def __init__(self, planner: GridPlanner, problem: Problem, initial: Plan) -> None:
        super().__init__(planner, problem, initial)
        self.expanded = 0
        self.grid = planner.grid_for(problem)
        cells = endpoint_cells(self.grid, problem)
        assert not isinstance(cells, Plan), "the runner only starts sessions for valid plans"
        self.goal_cell = cells[1]
        self.walk = OnlineWalk(self.grid, self.goal_cell, planner.options())
        self.expected: tuple[int, int] | None = None

    def next_waypoint(self, position: Point) -> Point | None:
        cell = self.grid.clamped_cell_of(*position)
        if self.expected is not None and cell != self.expected:
            self.replans += 1   # the robot's actual cell replaces the planner's current node
        if cell == self.goal_cell:
            return None
        nxt = self.walk.step(cell)
        self.expanded = self.walk.expanded
        if nxt is None:
            if self.walk.out_of_budget:
                raise PlannerTimedOut(f"online A* used up max_expansions="
                                      f"{self.walk.options.max_expansions} at cell {cell}")
            raise PlannerStuck(f"online A* is stuck at cell {cell}: every neighbour is blocked "
                               "or already visited")
        self.expected = nxt
        return self.grid.center(*nxt)
