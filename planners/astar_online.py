"""Online A*: the homework's robot-bound search, one neighbour step at a time.

Of all the neighbours evaluated only the best (lowest f, then lowest h) is kept, so each
step goes to a neighbour of the current cell and obstacles are known only once they are
neighbours. The closed list persists, so the walk visits each cell at most once and always
ends: at the goal, or at a dead end (status "stuck", with the partial path).

A whole walk (plan mode) runs in the compiled core navfw.grid.online_kernel, which takes the
steps of `online_walk_reference` (navfw.grid.online; used with NAVFW_PURE_PYTHON=1). Interleaved sessions
take one Python step per waypoint. Memory per cell: a closed flag and an int64 path slot
(9 bytes) besides the grid.
"""

from __future__ import annotations

import numpy as np

from navfw.grid import OccupancyGrid, compiled_search
from navfw.grid.search import SearchResult
from navfw.sessions import PlanSession
from navfw.types import Plan, PlanStatus, Problem
from navfw.grid.planner import GridPlanner
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
from navfw.grid.online import (OnlineSession, OnlineWalk, online_walk,  # noqa: F401
                               online_walk_reference)


class OnlineAStar(GridPlanner):
    """The homework's online A*: greedy neighbour steps, closed list kept; may get stuck."""

    def warm_up(self, world=None) -> None:
        """Load the compiled walk (disk cache or compile) so that timing excludes it."""
        if compiled_search.load("online_kernel", self.grid_cells(world)) is not None:  # and the dispatcher's first-call work
            online_walk(OccupancyGrid(np.zeros((2, 2), dtype=bool), 0.0, 0.0, 1.0), (0, 0), (1, 1),
                        self.options())

    def search(self, grid: OccupancyGrid, start: tuple[int, int], goal: tuple[int, int]) -> SearchResult:
        return online_walk(grid, start, goal, self.options())

    def solve(self, problem: Problem) -> Plan:
        plan = super().solve(problem)
        if plan.status is PlanStatus.STUCK:
            plan.message = (f"online A* walked into a dead end after {len(plan.path)} cells; "
                            "every neighbour is blocked or already visited")
        return plan

    def session(self, problem: Problem, initial: Plan) -> PlanSession:
        return OnlineSession(self, problem, initial)


