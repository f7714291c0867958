"""The occupancy grid's navfw 0.2 home: the types live in navfw.occupancy (a lower layer, so the
plugin interfaces and values can use them without importing the grid search package)."""

from navfw.occupancy import Bounds, OccupancyGrid, inflate, inflate_square  # noqa: F401
