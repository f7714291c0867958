"""Rasterising an FCL world's exact geometry into occupancy grids (configuration space).

No FCL here: the obstacles' exact signed distances decide each cell (see `rasterise`).
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid import Bounds, OccupancyGrid
from navfw.scene.scenefile import Scene
from navfw.scene.shapes import Shape

#: How `rasterise` decides that a cell is blocked.
GRID_RULES = ("moves", "centre", "cell")


def grid_margin(resolution: float, reach: float, curvature: float) -> float:
    """The extra reach that makes every move between 8-neighbour free cell centres free.

    A move of length L <= resolution*sqrt(2) between two points outside the obstacle grown by
    reach + margin cannot enter the obstacle grown by `reach` when that grown obstacle is a
    union of discs of radius rho = reach + curvature: the chord argument gives
    margin = sqrt(rho^2 + L^2/4) - rho.
    """
    half = resolution * math.sqrt(2.0) / 2.0
    rho = reach + curvature
    return math.sqrt(rho * rho + half * half) - rho


def rasterise(scene: Scene, resolution: float, radius: float, *, rule: str = "moves") -> OccupancyGrid:
    """Configuration-space grid: a cell is blocked when its centre is outside the bounds or a
    disc at its centre overlaps an obstacle. The disc's radius is `radius`, grown by
    `grid_margin` for rule "moves" and by the cell's half-diagonal for rule "cell" (then no
    point of a free cell is within `radius` of an obstacle; conservative near flat sides)."""
    if rule not in GRID_RULES:
        raise ValueError(f"unknown grid rule {rule!r}")
    b = scene.bounds
    nx = max(1, int(math.ceil(b.width / resolution - 1e-9)))
    ny = max(1, int(math.ceil(b.height / resolution - 1e-9)))
    blocked = np.zeros((ny, nx), dtype=bool)
    xs = b.xmin + (np.arange(nx) + 0.5) * resolution
    ys = b.ymin + (np.arange(ny) + 0.5) * resolution
    blocked[:, xs > b.xmax] = True
    blocked[ys > b.ymax, :] = True
    for shape in scene.obstacles:
        if rule == "moves":
            reach = radius + grid_margin(resolution, radius, shape.curvature_radius())
        elif rule == "cell":
            reach = radius + resolution / math.sqrt(2.0)
        else:
            reach = radius
        window = _window(shape, reach, b, resolution, nx, ny)
        if window is None:
            continue
        (i0, i1), (j0, j1) = window
        gx, gy = np.meshgrid(xs[i0:i1], ys[j0:j1])
        sd = shape.signed_distance(np.column_stack((gx.ravel(), gy.ravel())))
        blocked[j0:j1, i0:i1] |= (sd < reach).reshape(gx.shape)
    cost = terrain_layer(scene, resolution, nx, ny) if scene.terrain else None
    return OccupancyGrid(blocked, b.xmin, b.ymin, resolution, cost)


def terrain_layer(scene: Scene, resolution: float, nx: int, ny: int) -> np.ndarray:
    """Per-cell cost: the highest cost of the terrain regions holding the cell's centre (else 1)."""
    b = scene.bounds
    cost = np.ones((ny, nx))
    xs = b.xmin + (np.arange(nx) + 0.5) * resolution
    ys = b.ymin + (np.arange(ny) + 0.5) * resolution
    for region in scene.terrain:
        window = _window(region.shape, 0.0, b, resolution, nx, ny)
        if window is None:
            continue
        (i0, i1), (j0, j1) = window
        gx, gy = np.meshgrid(xs[i0:i1], ys[j0:j1])
        inside = (region.shape.signed_distance(np.column_stack((gx.ravel(), gy.ravel()))) < 0)
        sub = cost[j0:j1, i0:i1]
        sub[inside.reshape(gx.shape)] = np.maximum(sub[inside.reshape(gx.shape)], region.cost)
    return cost


def _window(shape: Shape, reach: float, b: Bounds, res: float, nx: int, ny: int):
    """Index ranges of the cells whose centres can lie within `reach` of the shape."""
    x0, x1, y0, y1 = shape.bbox()
    i0 = max(0, int(math.floor((x0 - reach - b.xmin) / res - 0.5)))
    i1 = min(nx, int(math.ceil((x1 + reach - b.xmin) / res - 0.5)) + 1)
    j0 = max(0, int(math.floor((y0 - reach - b.ymin) / res - 0.5)))
    j1 = min(ny, int(math.ceil((y1 + reach - b.ymin) / res - 0.5)) + 1)
    if i0 >= i1 or j0 >= j1:
        return None
    return (i0, i1), (j0, j1)


