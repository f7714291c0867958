"""Independent answers for tests: scipy's Dijkstra on the same 8-connected graph, exact checks."""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra


def grid_graph(blocked: np.ndarray, diagonal_cost: float, corner_cutting: bool,
               cost: np.ndarray | None = None, mean_of_ends: bool = False):
    """Sparse adjacency of the 8-connected free cells; node id = iy * nx + ix.

    A move costs base * cost[destination], or base * the mean cost of its two cells (the
    integral along it) with `mean_of_ends`."""
    ny, nx = blocked.shape
    rows, cols, weights = [], [], []
    iy, ix = np.nonzero(~blocked)
    for dx, dy in ((1, 0), (0, 1), (-1, 0), (0, -1), (1, 1), (-1, 1), (-1, -1), (1, -1)):
        x, y = ix + dx, iy + dy
        ok = (x >= 0) & (x < nx) & (y >= 0) & (y < ny)
        ok[ok] &= ~blocked[y[ok], x[ok]]
        if dx and dy and not corner_cutting:
            ok[ok] &= ~blocked[iy[ok], x[ok]] & ~blocked[y[ok], ix[ok]]
        step = diagonal_cost if dx and dy else 1.0
        w = np.full(ok.sum(), step)
        if cost is not None and mean_of_ends:
            w = w * 0.5 * (cost[y[ok], x[ok]] + cost[iy[ok], ix[ok]])
        elif cost is not None:
            w = w * cost[y[ok], x[ok]]
        rows.append(iy[ok] * nx + ix[ok])
        cols.append(y[ok] * nx + x[ok])
        weights.append(w)
    n = nx * ny
    return coo_matrix((np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n, n)).tocsr()


def distances(blocked, start, diagonal_cost, corner_cutting, cost=None, mean_of_ends=False) -> np.ndarray:
    """Optimal costs in cell units from the (ix, iy) cell `start` to every cell, as [iy, ix]."""
    ny, nx = blocked.shape
    graph = grid_graph(blocked, diagonal_cost, corner_cutting, cost, mean_of_ends)
    return dijkstra(graph, indices=start[1] * nx + start[0]).reshape(ny, nx)


def optimal_cost(blocked, start, goal, diagonal_cost, corner_cutting, cost=None, mean_of_ends=False) -> float:
    """Optimal path cost in cell units between (ix, iy) cells (inf when unreachable)."""
    return float(distances(blocked, start, diagonal_cost, corner_cutting, cost, mean_of_ends)[goal[1], goal[0]])


def random_grid(rng: np.random.Generator, shape=(24, 31), density=0.3) -> np.ndarray:
    return rng.random(shape) < density


def segment_cells_dense(grid, a, b, step_fraction=0.02):
    """Cells visited by dense sampling of a segment (an approximate, independent check)."""
    n = max(2, int(math.ceil(math.dist(a, b) / (grid.resolution * step_fraction))) + 1)
    t = np.linspace(0.0, 1.0, n)
    pts = np.outer(1 - t, a) + np.outer(t, b)
    return grid.cells_of(pts)
