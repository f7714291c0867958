"""The D* Lite robot: the Navigator that senses obstacles and repairs the search, the
interleaved session, and the walk's result.

The planner `dstar-lite` (navfw.planners.dstar_lite) registers the class and simulates the
walk with a Navigator; the search itself is navfw.grid.dstar.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from navfw.errors import NoPathFound
from navfw.grid import OccupancyGrid
from navfw.grid.dstar import make_core
from navfw.grid.planner import GridPlanner, endpoint_cells
from navfw.grid.search import SearchOptions
from navfw.sessions import PlanSession
from navfw.types import Plan, PlanStats, PlanStatus, Point, Problem
from navfw.compile_clock import planning_clock


@dataclass
class WalkResult:
    """The walk in SearchResult's shape (what to_plan reads), plus its navigator's statistics."""

    status: str
    path: np.ndarray = field(default_factory=lambda: np.empty((0, 2), dtype=np.int64))
    cost: float = math.inf
    expanded: int = 0
    closed: np.ndarray = field(default_factory=lambda: np.empty((0, 2), dtype=np.int64))
    nav: "Navigator | None" = None


class DStarLiteSession(PlanSession):
    """Interleaved D* Lite: sense around the robot's actual position, repair, step on."""

    def __init__(self, planner: GridPlanner, problem: Problem, initial: Plan) -> None:
        super().__init__(planner, problem, initial)
        self.grid = planner.grid_for(problem)
        cells = endpoint_cells(self.grid, problem)
        assert not isinstance(cells, Plan), "the runner only starts sessions for valid plans"
        self.goal_cell = cells[1]
        p = planner.params
        self.nav = Navigator(self.grid, cells[0], cells[1], planner.options(), p.sensor_range,
                             p.compare_from_scratch)
        self.nav.observe(problem.start)
        self.expanded = self.nav.core.expanded

    def next_waypoint(self, position: Point) -> Point | None:
        cell = self.grid.clamped_cell_of(*position)
        if cell == self.goal_cell:
            return None
        before = len(self.nav.replan_expansions)
        # Every repair gets the full time budget, like a plan: a budget counted from the
        # session's start would end long runs as timeouts depending on the machine's speed.
        self.nav.core.deadline = planning_clock() + self.planner.params.time_limit
        self.nav.observe(position)
        self.expanded = self.nav.core.expanded
        if len(self.nav.replan_expansions) > before:
            self.replans += 1
            self.plans.append(self._current_plan())
        nxt = self.nav.next_cell()
        if nxt is None:
            raise NoPathFound(self.nav.no_path_message())
        return self.grid.center(*nxt)

    def _current_plan(self) -> Plan:
        cells = np.array(self.nav.intended_path(), dtype=np.int64)
        stats = PlanStats(expanded=self.nav.replan_expansions[-1], extra={"replan": self.replans})
        return Plan(PlanStatus.SOLVED, self.grid.centers(cells), stats=stats,
                    message="D* Lite replan after discovering obstacles")


class Navigator:
    """What a D* Lite robot carries: the true grid it senses, its known map and the search."""

    def __init__(self, grid: OccupancyGrid, start: tuple[int, int], goal: tuple[int, int],
                 options: SearchOptions, sensor_range: float, compare_from_scratch: bool = False) -> None:
        self.grid = grid
        self.options = options
        self.sensor_range = float(sensor_range)
        self.compare = compare_from_scratch
        self.known = np.zeros(grid.shape, dtype=bool)
        self.core = make_core(grid.nx, grid.ny, start, goal, options, grid.cost)
        self.initial_expansions: int | None = None
        self.replan_expansions: list[int] = []
        self.scratch_expansions: list[int] = []
        self.discovered = 0

    def observe(self, position: Point) -> None:
        """Move the search start to the robot's cell, sense around `position`, repair the plan."""
        core = self.core
        cell = self.grid.clamped_cell_of(*position)
        core.move_start(cell)
        new = self.sense(position, cell)
        before = core.expanded
        if new:
            core.add_obstacles(new)
        core.compute()
        if self.initial_expansions is None:
            self.initial_expansions = core.expanded - before
        elif new:
            self.replan_expansions.append(core.expanded - before)
            if self.compare:
                self.scratch_expansions.append(self.scratch_search(cell))

    def sense(self, position: Point, cell: tuple[int, int]) -> list[tuple[int, int]]:
        """Obstacle cells newly within range: centres within sensor_range, plus the 8 around."""
        g = self.grid
        reach = int(math.ceil(self.sensor_range / g.resolution)) + 1
        x0, x1 = max(cell[0] - reach, 0), min(cell[0] + reach, g.nx - 1)
        y0, y1 = max(cell[1] - reach, 0), min(cell[1] + reach, g.ny - 1)
        xs = g.xmin + (np.arange(x0, x1 + 1) + 0.5) * g.resolution
        ys = g.ymin + (np.arange(y0, y1 + 1) + 0.5) * g.resolution
        near = np.hypot(xs[None, :] - position[0], ys[:, None] - position[1]) <= self.sensor_range
        ax, ay = cell[0] - x0, cell[1] - y0
        near[max(ay - 1, 0):ay + 2, max(ax - 1, 0):ax + 2] = True
        window = (slice(y0, y1 + 1), slice(x0, x1 + 1))
        fresh = near & g.blocked[window] & ~self.known[window]
        if not fresh.any():
            return []
        self.known[window] |= fresh
        iy, ix = np.nonzero(fresh)
        self.discovered += len(ix)
        return list(zip((ix + x0).tolist(), (iy + y0).tolist()))

    def next_cell(self) -> tuple[int, int] | None:
        return self.core.best_successor()

    def move_cost(self, a: tuple[int, int], b: tuple[int, int]) -> float:
        return self.core.step_cost(a, b)

    def intended_path(self) -> list[tuple[int, int]]:
        return self.core.greedy_path()

    def scratch_search(self, cell: tuple[int, int]) -> int:
        """Expansions of a fresh search from `cell` on the current knowledge."""
        fresh = make_core(self.grid.nx, self.grid.ny, cell, self.core.goal, self.options,
                              self.grid.cost)
        fresh.add_obstacles([tuple(c) for c in np.argwhere(self.known)[:, ::-1].tolist()],
                            expand=False)
        fresh.compute()
        return fresh.expanded

    def mean_replan(self) -> float:
        return float(np.mean(self.replan_expansions)) if self.replan_expansions else 0.0

    def no_path_message(self) -> str:
        return (f"the goal is unreachable: with the {self.discovered} obstacle cells discovered so "
                f"far no path leads from cell {self.core.start_cell} to the goal")

    def stats(self) -> dict:
        d = {"sensor_range": self.sensor_range, "initial_expansions": self.initial_expansions or 0,
             "replans": len(self.replan_expansions), "replan_expansions": list(self.replan_expansions),
             "mean_replan_expansions": self.mean_replan(), "discovered_cells": self.discovered}
        if self.compare:
            d["scratch_expansions"] = list(self.scratch_expansions)
            d["mean_scratch_expansions"] = (float(np.mean(self.scratch_expansions))
                                            if self.scratch_expansions else 0.0)
        return d
