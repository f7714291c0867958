"""Grid maps and grid search: the occupancy grid, the grid-world base, A* and its compiled kernels.

`navfw.grid` itself exports the occupancy-grid types (as in navfw 0.1); the search lives in
`navfw.grid.search` (readable reference) and `navfw.grid.kernels` (numba), the world base in
`navfw.grid.world`.
"""

from navfw.grid.occupancy import Bounds, OccupancyGrid, inflate, inflate_square

__all__ = ["Bounds", "OccupancyGrid", "inflate", "inflate_square"]
