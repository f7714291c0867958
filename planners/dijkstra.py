"""Dijkstra: uniform-cost search over the grid, i.e. the A* core with the zero heuristic.

Useful as a reference (it is optimal for any non-negative terrain cost, with no heuristic to
get wrong) and to see how much a heuristic saves: it expands every cell cheaper than the goal.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from navfw.grid import OccupancyGrid
from navfw.grid.search import SearchResult, astar
from navfw.params import param
from navfw.grid.planner import GridPlanner, GridPlannerParams


@dataclass(frozen=True)
class DijkstraParams(GridPlannerParams):
    heuristic: str = param("zero", "Dijkstra uses no heuristic (fixed)", choices=("zero",))


class Dijkstra(GridPlanner):
    """Dijkstra's uniform-cost grid search (A* with h = 0): optimal, expands the most."""

    Params: ClassVar[type] = DijkstraParams
    fused_core: ClassVar[str | None] = "astar"

    def warm_up(self, world) -> None:
        """Load the compiled A* kernel (and size its buffers) before the timed plan."""
        self.warm_up_compiled_astar(world)

    def search(self, grid: OccupancyGrid, start: tuple[int, int], goal: tuple[int, int]) -> SearchResult:
        return astar(grid.blocked, start, goal, self.options(), grid.cost)
