"""D* Lite (Koenig and Likhachev, 2002): incremental replanning while obstacles are discovered.

The robot knows the grid's extent and the terrain costs but no obstacle until it is within
`sensor_range`: a cell is sensed when its centre lies within that distance of the robot, and
the robot's 8 neighbouring cells are always sensed. Unknown cells are assumed free. D* Lite
searches backwards from the goal, so when new obstacles appear only the goal distances they
invalidate are repaired (far fewer expansions than a new search) and the robot continues from
wherever it is. It is complete: if the goal is reachable the robot gets there (it backs out of
dead ends that online A* gets stuck in); if the known map proves it unreachable it says so.

Plan mode simulates that walk along its own path (the plan is the driven cell path, cost the
driven cost); interleave mode senses around the robot's actual position at every waypoint.
Stats: `initial_expansions`, `replan_expansions` (one entry per replan triggered by a
discovery), `mean_replan_expansions`, `discovered_cells`; with `compare_from_scratch`, also
`scratch_expansions` (a fresh search on the same knowledge at each replan).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from navfw.errors import NoPathFound, PlannerTimedOut
from navfw.grid import OccupancyGrid
from navfw.grid import anysearch
from navfw.grid.dstar import DStarLiteCore, make_core
from navfw.grid.search import SearchOptions
from navfw.interfaces import PlanSession
from navfw.params import param
from navfw.types import Plan, PlanStats, PlanStatus, Point, Problem
from navfw.grid.planner import GridPlanner, GridPlannerParams, endpoint_cells, to_plan

__all__ = ["DStarLite", "DStarLiteCore", "Navigator"]


@dataclass(frozen=True)
class DStarLiteParams(GridPlannerParams):
    heuristic: str = param("auto", "auto = diagonal distance matching diagonal_cost (consistent, "
                           "which D* Lite's key bound needs) or zero", choices=("auto", "zero"))
    sensor_range: float = param(1.0, "metres: obstacle cells whose centre is this close to the robot "
                                "become known (the 8 neighbouring cells always are)", low=0.0)
    compare_from_scratch: bool = param(False, "also run a fresh search at every replan and report "
                                       "its expansions (scratch_expansions) for comparison")


class DStarLite(GridPlanner):
    """D* Lite: replans incrementally as obstacles come within sensor range; never stuck."""

    Params: ClassVar[type] = DStarLiteParams

    def warm_up(self, world=None) -> None:
        """Load the compiled D* Lite core (disk cache or compile) so that timing excludes it."""
        if anysearch.load("dstar_kernel") is not None:   # and the dispatcher's first-call work
            core = make_core(2, 2, (0, 0), (1, 1), self.options())
            core.add_obstacles([(1, 0)])
            core.compute()
            core.best_successor()
            core.step_cost((0, 0), (0, 1))

    def search(self, grid: OccupancyGrid, start: tuple[int, int], goal: tuple[int, int]) -> "WalkResult":
        """Simulate the discovery walk from start to goal along D* Lite's own moves."""
        nav = Navigator(grid, start, goal, self.options(), self.params.sensor_range,
                        self.params.compare_from_scratch)
        nav.observe(grid.center(*start))
        path = [start]
        walked = 0.0
        limit = 4 * grid.nx * grid.ny + 16
        status = "solved"
        while path[-1] != goal:
            nxt = nav.next_cell()
            if nxt is None:
                status = "no_path"
                break
            walked += nav.move_cost(path[-1], nxt)
            path.append(nxt)
            if len(path) > limit:     # cannot happen in a static world; a guard, not a rule
                raise PlannerTimedOut(f"D* Lite walked {limit} cells without reaching the goal")
            if time.perf_counter() > nav.options.deadline:
                raise PlannerTimedOut(f"D* Lite used up its time budget after walking {len(path) - 1} cells")
            nav.observe(grid.center(*nxt))
        cells = np.array(path, dtype=np.int64)
        if status != "solved":
            return WalkResult(status, expanded=nav.core.expanded, closed=nav.core.expanded_cells(),
                              nav=nav)
        return WalkResult(status, cells, walked, nav.core.expanded, nav.core.expanded_cells(), nav)

    def solve(self, problem: Problem) -> Plan:
        """The walk as a Plan: the driven cells, their cost, and the replanning statistics."""
        self.warm_up(problem.world)
        started = time.perf_counter()
        grid, cells, queried = self.grid_and_cells(problem)
        if isinstance(cells, Plan):
            return cells
        result = self.search(grid, cells[0], cells[1])
        plan = to_plan(result, grid)
        nav = result.nav
        plan.stats.time_s = time.perf_counter() - started
        plan.stats.collision_time_s = queried
        plan.stats.iterations = len(nav.replan_expansions)
        plan.stats.extra.update(nav.stats())
        if plan.solved:
            plan.message = (f"walked {len(result.path) - 1} cells, discovered {nav.discovered} "
                            f"obstacle cells, {len(nav.replan_expansions)} replans, "
                            f"{nav.mean_replan():.1f} expansions per replan "
                            f"(initial search {nav.initial_expansions})")
        else:
            plan.message = nav.no_path_message()
        return plan

    def session(self, problem: Problem, initial: Plan) -> PlanSession:
        return DStarLiteSession(self, problem, initial)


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

    def __init__(self, planner: DStarLite, problem: Problem, initial: Plan) -> None:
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
        self.nav.core.deadline = time.perf_counter() + self.planner.params.time_limit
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
