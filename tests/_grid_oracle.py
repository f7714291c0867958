"""Test helpers for the grid planners: an independent shortest-path oracle and test worlds.

The oracle builds the 8-connected grid graph explicitly and runs scipy's Dijkstra, sharing no
code with navfw's searches.
"""

from __future__ import annotations

import math

import numpy as np

from tests.oracles import optimal_cost

from navfw.grid import OccupancyGrid
from navfw.grid.world import GridLayers, GridWorld


def oracle_cost(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int], *,
                diagonal_cost: float = 1.0, corner_cutting: bool = True,
                cost: np.ndarray | None = None, mean_of_ends: bool = False) -> float:
    """Optimal cost (cell units) from start to goal cell; a move costs base * cost[destination]
    (or base * the mean cost of its two cells, the integral along it, with `mean_of_ends`)."""
    return optimal_cost(blocked, start, goal, diagonal_cost, corner_cutting, cost, mean_of_ends)


def random_problem(rng: np.random.Generator, max_size: int = 24, density: float | None = None):
    """(blocked, start, goal): a random grid and two distinct free cells."""
    while True:
        ny, nx = (int(v) for v in rng.integers(3, max_size, 2))
        p = rng.uniform(0.0, 0.4) if density is None else density
        blocked = rng.random((ny, nx)) < p
        free = np.argwhere(~blocked)
        if len(free) >= 2:
            i, j = rng.choice(len(free), 2, replace=False)
            return blocked, (int(free[i][1]), int(free[i][0])), (int(free[j][1]), int(free[j][0]))


class ArrayWorld(GridWorld):
    """A grid world made from a boolean array (and optional cost layer), 1 m cells at (0, 0)."""

    def __init__(self, blocked: np.ndarray, cost: np.ndarray | None = None,
                 resolution: float = 1.0) -> None:
        super().__init__()
        self._blocked, self._cost, self._res = blocked, cost, resolution

    def build_layers(self) -> GridLayers:
        raw = OccupancyGrid(self._blocked, 0.0, 0.0, self._res)
        return GridLayers(raw, OccupancyGrid(self._blocked, 0.0, 0.0, self._res, self._cost))

    def centre(self, cell: tuple[int, int]) -> tuple[float, float]:
        return ((cell[0] + 0.5) * self._res, (cell[1] + 0.5) * self._res)


def dead_end_blocked() -> tuple[np.ndarray, tuple[int, int], tuple[int, int]]:
    """A 1-cell-wide corridor aimed at the goal and closed at its far end (a trap for greedy search)."""
    blocked = np.zeros((20, 30), dtype=bool)
    blocked[9, 5:21] = True
    blocked[11, 5:21] = True
    blocked[9:12, 20] = True
    return blocked, (2, 10), (27, 10)


def path_cost_cells(path: np.ndarray, diagonal_cost: float, cost: np.ndarray | None = None) -> float:
    """Cost of a cell path whose steps are single 8-connected moves."""
    total = 0.0
    for (x0, y0), (x1, y1) in zip(path[:-1], path[1:]):
        assert max(abs(x1 - x0), abs(y1 - y0)) == 1, "not a single grid move"
        base = diagonal_cost if x0 != x1 and y0 != y1 else 1.0
        total += base * (1.0 if cost is None else float(cost[y1, x1]))
    return total


SQRT2 = math.sqrt(2.0)
