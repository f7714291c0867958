"""Jump point search (Harabor and Grastien, 2011) on 8-connected grids without corner cutting.

JPS returns the same optimal cost as A* with `corner_cutting=false` and `diagonal_cost=sqrt2`
but expands only "jump points": from each expanded cell it scans straight and diagonal rays
and stops only where a forced neighbour appears (an obstacle ends beside the ray) or at the
goal, skipping the many symmetric equal-cost paths A* would expand one by one.

What it requires: uniform cost (no terrain layer; it refuses a world with terrain, use astar,
dijkstra or theta-star there), diagonal moves that never cut a blocked corner
(`corner_cutting` is fixed to false) and diagonal_cost sqrt2 (fixed). Straight scans are O(1)
lookups in per-direction "next stop" tables built once per grid.

`jump_point_search` (navfw.grid.jps) runs the compiled core (navfw.grid.jps_kernel) which expands exactly the
jump points of `jump_point_search_reference`, the readable Python version (kept, and used when
NAVFW_PURE_PYTHON=1). Memory per cell: 1 byte blocked, 16 bytes of int32 jump tables (kept
while the grid lives) and 20 bytes of search workspace (navfw.grid.compiled_search), 37 in all,
about 0.6 GB on a 4000 x 4000 map; the reference's list-based tables need ~100 bytes per cell.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from navfw import errors
from navfw.grid import OccupancyGrid, compiled_search, fused, search
from navfw.grid.search import SQRT2, SearchResult
from navfw.params import param
from navfw.grid.planner import GridPlanner, GridPlannerParams
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
from navfw.grid.jps import (CompiledTables, JumpTables, jump_point_search,  # noqa: F401
                            jump_point_search_reference, tables_for)


@dataclass(frozen=True)
class JPSParams(GridPlannerParams):
    diagonal_cost: float = param(SQRT2, "JPS's pruning rules assume diagonal moves cost sqrt2 "
                                 "(fixed)", choices=(SQRT2,))
    corner_cutting: bool = param(False, "JPS here never cuts a blocked corner (fixed: false)",
                                 choices=(False,))


class JumpPointSearch(GridPlanner):
    """Jump point search: astar's optimal cost (no corner cutting, sqrt2) with far fewer expansions."""

    Params: ClassVar[type] = JPSParams
    fused_core: ClassVar[str | None] = "jps"

    def warm_up(self, world=None) -> None:
        """Load the compiled core (disk cache or compile) so that timed searches exclude it."""
        if compiled_search.load("jps_kernel", self.grid_cells(world)) is not None:  # and the dispatcher's first-call work
            tiny = np.zeros((2, 2), dtype=bool)
            _ = jump_point_search(tiny, (0, 0), (1, 1), self.options()).closed
            search.warm_up_path()
            fused.warm_up(self, self.grid_cells(world))

    def search(self, grid: OccupancyGrid, start: tuple[int, int], goal: tuple[int, int]) -> SearchResult:
        if grid.cost is not None and bool((grid.cost != 1.0).any()):
            raise errors.BadInput("planner 'jps' assumes uniform cost, but this world has terrain "
                                  "costs; use astar, dijkstra or theta-star")
        return jump_point_search(grid.blocked, start, goal, self.options(), grid=grid)


