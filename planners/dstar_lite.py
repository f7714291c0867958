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

import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from navfw.errors import PlannerTimedOut
from navfw.grid import OccupancyGrid
from navfw.grid import compiled_search
from navfw.grid.dstar import DStarLiteCore, make_core
from navfw.sessions import PlanSession
from navfw.params import param
from navfw.types import Plan, Problem
from navfw.grid.planner import GridPlanner, GridPlannerParams, to_plan
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
from navfw.grid.dstar_navigator import DStarLiteSession, Navigator, WalkResult  # noqa: F401
from navfw.compile_clock import planning_clock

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
        if compiled_search.load("dstar_kernel", self.grid_cells(world)) is not None:   # and the dispatcher's first-call work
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
            if planning_clock() > nav.options.deadline:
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


