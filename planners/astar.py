"""Offline A*: the homework's best-first search over the whole grid before moving."""

from __future__ import annotations

from typing import ClassVar

from navfw.grid import OccupancyGrid
from navfw.grid.search import SearchResult, astar
from navfw.grid.planner import GridPlanner


class AStar(GridPlanner):
    """Offline 8-connected grid A* (optimal with an admissible heuristic)."""

    fused_core: ClassVar[str | None] = "astar"

    def warm_up(self, world) -> None:
        """Load the compiled A* kernel (and size its buffers) before the timed plan."""
        self.warm_up_compiled_astar(world)

    def search(self, grid: OccupancyGrid, start: tuple[int, int], goal: tuple[int, int]) -> SearchResult:
        return astar(grid.blocked, start, goal, self.options(), grid.cost)
