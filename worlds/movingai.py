"""MovingAI grid benchmark maps (.map files) as navfw worlds.

Cell (x, y) of the file (column x, line y below the header) is the world point (x + 0.5, y + 0.5):
one metre per cell, so world y grows with the file's line number. `.`, `G` and `S` are
passable; `@`, `O`, `T` and `W` are blocked (N. Sturtevant, "Benchmarks for Grid-Based
Pathfinding", IEEE TCIAIG 4(2), 2012).
"""

from __future__ import annotations

from dataclasses import dataclass

from navfw.errors import BadInput
from navfw.grid import OccupancyGrid
from navfw.grid.world import GridLayers, GridWorld, InflationParams
from navfw.params import param
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
from navfw.maps.movingai import BLOCKED, PASSABLE, parse_map, read_map  # noqa: F401


@dataclass(frozen=True)
class MovingAIParams(InflationParams):
    file: str = param("", "path to a MovingAI .map file")


class MovingAIWorld(GridWorld):
    """A MovingAI benchmark grid map (.map), one metre per cell."""

    Params = MovingAIParams

    def build_layers(self) -> GridLayers:
        if not self.params.file:
            raise BadInput("world 'movingai' needs a map: --set world.file=PATH.map")
        from navfw.limits import check_movingai_header
        check_movingai_header(self.params.file, self.params.max_cells)
        blocked = read_map(self.params.file)
        grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
        return GridLayers(grid, self.planning_grid(grid))
