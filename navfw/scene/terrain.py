"""Terrain costs for grid worlds: declared as rectangles ("x0,y0,x1,y1:cost;...") or a file.

A terrain cost is a per-cell multiplier of the cost of moving into the cell (1 = normal
ground, 3 = three times as expensive, e.g. sand or cobbles). Costs must be finite and >= 1:
cheaper-than-normal cells would make the grid planners' distance heuristics overestimate.
Obstacles stay obstacles; terrain only changes what free cells cost.

Regions: cells whose centre lies in the closed rectangle [x0, x1] x [y0, y1] (metres) get the
cost; when regions overlap the later one wins. Files: .npy, or text (.csv with commas, or
whitespace-separated) holding a 2-D array of costs that covers the world's bounds at any
resolution; row 0 is the bottom edge (y = ymin), the navfw grid convention (flip image-ordered
data with numpy.flipud); each grid cell takes the value at its centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from navfw.errors import ParameterError
from navfw.occupancy import OccupancyGrid


@dataclass(frozen=True)
class TerrainRegion:
    """A rectangle of terrain with one cost multiplier."""

    x0: float
    y0: float
    x1: float
    y1: float
    cost: float

    def describe(self) -> str:
        return f"{self.x0:g},{self.y0:g},{self.x1:g},{self.y1:g}:{self.cost:g}"


def parse_regions(text: str | None, where: str = "terrain") -> list[TerrainRegion]:
    """Parse "x0,y0,x1,y1:cost;..." (empty or None: no regions); ParameterError when malformed."""
    regions: list[TerrainRegion] = []
    if text is None or not text.strip():
        return regions
    for k, item in enumerate(part.strip() for part in text.split(";")):
        if not item:
            continue
        label = f"{where}: region {k + 1} {item!r}"
        rect, sep, cost_text = item.partition(":")
        numbers = [c.strip() for c in rect.split(",")]
        if not sep or len(numbers) != 4:
            raise ParameterError(f"{label} is not of the form x0,y0,x1,y1:cost "
                                 "(e.g. '1,-2,3,0:4;0,2,1,3:2.5')")
        try:
            x0, y0, x1, y1, cost = (float(v) for v in (*numbers, cost_text.strip()))
        except ValueError:
            raise ParameterError(f"{label}: every coordinate and the cost must be a number") from None
        if not all(math.isfinite(v) for v in (x0, y0, x1, y1)):
            raise ParameterError(f"{label}: coordinates must be finite")
        if not (x1 > x0 and y1 > y0):
            raise ParameterError(f"{label}: needs x1 > x0 and y1 > y0")
        check_cost(cost, label)
        regions.append(TerrainRegion(x0, y0, x1, y1, cost))
    return regions


def check_cost(cost: float, label: str) -> None:
    """ParameterError unless `cost` is a valid terrain cost (finite, >= 1)."""
    if not math.isfinite(cost):
        raise ParameterError(f"{label}: the cost must be finite (mark impassable cells as obstacles)")
    if cost < 1.0:
        raise ParameterError(f"{label}: the cost {cost:g} is below 1; terrain costs are multipliers "
                             ">= 1 (1 = normal ground), cheaper cells would break the A* heuristics")


def load_cost_file(path: str, where: str = "terrain_file") -> np.ndarray:
    """A 2-D float array of terrain costs read from .npy or text (csv / whitespace)."""
    p = Path(path)
    if not p.is_file():
        raise ParameterError(f"{where}: no such file {path!r}")
    try:
        if p.suffix.lower() == ".npy":
            array = np.load(p, allow_pickle=False)
        else:
            text = p.read_text()
            array = np.loadtxt(p, delimiter="," if "," in text else None, ndmin=2)
    except (OSError, ValueError) as exc:
        raise ParameterError(f"{where}: cannot read {path!r} as a cost array ({exc})") from None
    array = np.asarray(array, dtype=float)
    if array.ndim != 2 or array.size == 0:
        raise ParameterError(f"{where}: {path!r} must hold a non-empty 2-D array, got shape {array.shape}")
    bad = ~np.isfinite(array) | (array < 1.0)
    if bad.any():
        iy, ix = (int(v) for v in np.argwhere(bad)[0])
        check_cost(float(array[iy, ix]), f"{where}: {path!r} row {iy} column {ix}")
    return array


def cost_layer(grid: OccupancyGrid, regions: list[TerrainRegion] = (),
               file_costs: np.ndarray | None = None, where: str = "terrain") -> np.ndarray | None:
    """The (ny, nx) cost layer for `grid`: the file's values (else 1), then the regions painted
    over in order. None when neither is given. A region that covers no cell centre is an error."""
    if not regions and file_costs is None:
        return None
    xs = grid.xmin + (np.arange(grid.nx) + 0.5) * grid.resolution
    ys = grid.ymin + (np.arange(grid.ny) + 0.5) * grid.resolution
    if file_costs is None:
        cost = np.ones(grid.shape, dtype=float)
    else:
        b = grid.bounds
        my, mx = file_costs.shape
        cols = np.clip(((xs - b.xmin) / b.width * mx).astype(int), 0, mx - 1)
        rows = np.clip(((ys - b.ymin) / b.height * my).astype(int), 0, my - 1)
        cost = file_costs[np.ix_(rows, cols)].astype(float)
    for region in regions:
        in_x = (xs >= region.x0) & (xs <= region.x1)
        in_y = (ys >= region.y0) & (ys <= region.y1)
        if not (in_x.any() and in_y.any()):
            b = grid.bounds
            raise ParameterError(
                f"{where}: region {region.describe()} covers no cell centre of the "
                f"{grid.resolution:g} m grid in x [{b.xmin:g}, {b.xmax:g}], y [{b.ymin:g}, {b.ymax:g}]")
        cost[np.ix_(in_y, in_x)] = region.cost
    return cost
