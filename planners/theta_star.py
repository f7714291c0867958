"""Theta*: any-angle A* on the occupancy grid (Nash, Daniel, Koenig and Felner, 2007).

When a neighbour s' of the expanded cell s is seen from s's parent (exact line of sight, see
navfw.grid.lineofsight), s' may take that parent directly, so paths bend only at obstacle
corners instead of following the 8 grid directions. Without terrain a path is never longer
than 8-connected A*'s with diagonal_cost sqrt2 (every A* step is also a candidate). With a
cost layer a segment costs the integral of the cell cost along it, and each neighbour keeps
the cheaper of the grid step and the shortcut. The path's waypoints are the cell centres
where it turns.

`theta_star` runs the compiled core (navfw.grid.theta_kernel): the expansions, path and cost
of `theta_star_reference`, the readable version in navfw.grid.theta (used with NAVFW_PURE_PYTHON=1).
Memory per cell: the grid (1 byte, 8 with terrain) and the workspace's 20 bytes
(navfw.grid.compiled_search); the reference's SightChecker adds ~100 bytes per cell of lists and
prefix counts.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from navfw.grid import OccupancyGrid, compiled_search, fused, search
from navfw.grid.search import SQRT2, SearchResult
from navfw.params import param
from navfw.grid.planner import GridPlanner, GridPlannerParams
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
from navfw.grid.theta import theta_star, theta_star_reference  # noqa: F401


@dataclass(frozen=True)
class ThetaStarParams(GridPlannerParams):
    heuristic: str = param("euclidean", "straight-line distance (admissible for any-angle paths) "
                           "or zero", choices=("euclidean", "zero"))
    diagonal_cost: float = param(SQRT2, "segments cost their Euclidean length, so a diagonal "
                                 "step costs sqrt2 (fixed)", choices=(SQRT2,))


class ThetaStar(GridPlanner):
    """Theta*: any-angle grid search; shortcuts along exact lines of sight."""

    Params: ClassVar[type] = ThetaStarParams
    fused_core: ClassVar[str | None] = "theta"
    crosses_cells: ClassVar[bool] = True      # lines of sight: cells free at every point

    def warm_up(self, world=None) -> None:
        """Load the compiled core (disk cache or compile) so that timed searches exclude it."""
        if compiled_search.load("theta_kernel", self.grid_cells(world)) is not None:  # and the dispatcher's first-call work
            tiny = np.zeros((2, 2), dtype=bool)
            for cost in (None, np.ones((2, 2))):
                _ = theta_star(tiny, (0, 0), (1, 1), cost).closed
            search.warm_up_path()
            fused.warm_up(self, self.grid_cells(world))

    def search(self, grid: OccupancyGrid, start: tuple[int, int], goal: tuple[int, int]) -> SearchResult:
        o = self.options()
        return theta_star(grid.blocked, start, goal, grid.cost, corner_cutting=o.corner_cutting,
                          euclidean=o.heuristic == "euclidean", max_expansions=o.max_expansions,
                          deadline=o.deadline)


