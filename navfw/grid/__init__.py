"""Grid maps and grid search: the occupancy grid, the grid-world base, A* and its compiled kernels.

`navfw.grid` itself exports the occupancy-grid types (as in navfw 0.1) and the base classes
GridPlanner and GridWorld; the search lives in
`navfw.grid.search` (readable reference) and `navfw.grid.astar_kernel` (numba), the world base in
`navfw.grid.world`.
"""

from navfw.occupancy import Bounds, OccupancyGrid, inflate, inflate_square

__all__ = ["Bounds", "OccupancyGrid", "inflate", "inflate_square", "GridPlanner",
           "GridPlannerParams", "GridWorld", "InflationParams"]

from navfw.lazy import exports as _exports

#: The public base classes (the grid planner and grid world base classes),
#: loaded on first use so that importing the package stays cheap:
#: `from navfw.grid import GridPlanner`.
_BASES = {
    "GridPlanner": "navfw.grid.planner",
    "GridPlannerParams": "navfw.grid.planner",
    "GridWorld": "navfw.grid.world",
    "InflationParams": "navfw.grid.world",
}


__getattr__ = _exports(__name__, _BASES)
