"""The occupancy-grid view of a world: a boolean array plus the cell <-> world mapping.

Convention used everywhere in navfw: `blocked[iy, ix]`, row iy along y, column ix along x,
row 0 at the world's ymin. Cell (ix, iy) covers
[xmin + ix*res, xmin + (ix+1)*res) x [ymin + iy*res, ymin + (iy+1)*res), centre at +0.5.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Bounds:
    """An axis-aligned rectangle in world coordinates (metres)."""

    xmin: float
    xmax: float
    ymin: float
    ymax: float

    def __post_init__(self) -> None:
        if not (self.xmax > self.xmin and self.ymax > self.ymin):
            raise ValueError(f"empty bounds {self.as_tuple()}")

    def contains(self, x: float, y: float) -> bool:
        """Whether (x, y) lies inside the closed rectangle."""
        return self.xmin <= x <= self.xmax and self.ymin <= y <= self.ymax

    def as_tuple(self) -> tuple[float, float, float, float]:
        return (self.xmin, self.xmax, self.ymin, self.ymax)

    @property
    def width(self) -> float:
        return self.xmax - self.xmin

    @property
    def height(self) -> float:
        return self.ymax - self.ymin


@dataclass(frozen=True, eq=False)
class OccupancyGrid:
    """A boolean occupancy grid anchored at (xmin, ymin) with square cells.

    `cost` is an optional per-cell traversal cost multiplier (1.0 = normal terrain).
    """

    blocked: np.ndarray
    xmin: float
    ymin: float
    resolution: float
    cost: np.ndarray | None = None
    _free_cache: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.blocked.ndim != 2 or self.blocked.dtype != np.bool_:
            raise ValueError("blocked must be a 2-D boolean array")
        if not self.resolution > 0:
            raise ValueError("resolution must be positive")
        if self.cost is not None and self.cost.shape != self.blocked.shape:
            raise ValueError("cost layer must have the grid's shape")

    @property
    def shape(self) -> tuple[int, int]:
        """(ny, nx)."""
        return self.blocked.shape  # type: ignore[return-value]

    @property
    def nx(self) -> int:
        return self.blocked.shape[1]

    @property
    def ny(self) -> int:
        return self.blocked.shape[0]

    @functools.cached_property
    def bounds(self) -> Bounds:
        """The world rectangle the grid covers (computed once: every endpoint check reads it)."""
        return Bounds(self.xmin, self.xmin + self.nx * self.resolution,
                      self.ymin, self.ymin + self.ny * self.resolution)

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """The (ix, iy) cell holding world point (x, y); may be outside the grid."""
        return (math.floor((x - self.xmin) / self.resolution + 1e-9),
                math.floor((y - self.ymin) / self.resolution + 1e-9))

    def clamped_cell_of(self, x: float, y: float) -> tuple[int, int]:
        """`cell_of`, clamped into the grid: a point on the far bounds (x = xmax) is in the last cell."""
        # cell_of's arithmetic inlined (every endpoint check and session step calls this)
        res = self.resolution
        ix = math.floor((x - self.xmin) / res + 1e-9)
        iy = math.floor((y - self.ymin) / res + 1e-9)
        ny, nx = self.blocked.shape
        return (0 if ix < 0 else nx - 1 if ix >= nx else ix,
                0 if iy < 0 else ny - 1 if iy >= ny else iy)

    def center(self, ix: int, iy: int) -> tuple[float, float]:
        """World coordinates of the centre of cell (ix, iy)."""
        return (self.xmin + (ix + 0.5) * self.resolution, self.ymin + (iy + 0.5) * self.resolution)

    def centers(self, cells: np.ndarray) -> np.ndarray:
        """World coordinates of an (N, 2) array of (ix, iy) cells, as an (N, 2) float array."""
        # In place in one (N, 2) array: the same arithmetic, xmin + (ix + 0.5) * resolution,
        # without a float copy, two temporaries per column and a stack (1 M cells: 3x faster).
        # Every plan's path passes here: an (N, 2) array takes astype, the cheapest float copy.
        if type(cells) is np.ndarray and cells.ndim == 2:
            out = cells.astype(np.float64)
        else:
            out = np.array(cells, dtype=float).reshape(-1, 2)
        out += 0.5
        out *= self.resolution
        out += self._origin
        return out

    @functools.cached_property
    def _origin(self) -> np.ndarray:
        """(xmin, ymin) as an array, made once (`centers` adds it to every point)."""
        return np.array((self.xmin, self.ymin), dtype=float)

    def in_grid(self, ix: int, iy: int) -> bool:
        return 0 <= ix < self.nx and 0 <= iy < self.ny

    def is_blocked_cell(self, ix: int, iy: int) -> bool:
        """True for a blocked cell or one outside the grid."""
        return not self.in_grid(ix, iy) or bool(self.blocked[iy, ix])

    def cells_of(self, points: np.ndarray) -> np.ndarray:
        """(N, 2) integer (ix, iy) cells of an (N, 2) array of world points."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        ix = np.floor((points[:, 0] - self.xmin) / self.resolution + 1e-9).astype(np.int64)
        iy = np.floor((points[:, 1] - self.ymin) / self.resolution + 1e-9).astype(np.int64)
        return np.column_stack((ix, iy))

    def blocked_at(self, points: np.ndarray) -> np.ndarray:
        """Boolean (N,) array: whether each world point falls in a blocked or outside cell."""
        cells = self.cells_of(points)
        inside = (cells[:, 0] >= 0) & (cells[:, 0] < self.nx) & (cells[:, 1] >= 0) & (cells[:, 1] < self.ny)
        out = np.ones(len(cells), dtype=bool)
        out[inside] = self.blocked[cells[inside, 1], cells[inside, 0]]
        return out

    def inflated(self, radius: float) -> "OccupancyGrid":
        """A grid whose blocked set is grown by a disc of `radius` (cached per radius).

        A cell becomes blocked when its centre is within `radius` of a blocked cell's square,
        i.e. a disc robot centred there would overlap the obstacle cell.
        """
        if radius <= 0:
            return self
        key = round(radius, 12)
        cached = self._free_cache.get(key)
        if cached is None:
            cached = OccupancyGrid(inflate(self.blocked, radius / self.resolution),
                                   self.xmin, self.ymin, self.resolution, self.cost)
            self._free_cache[key] = cached
        return cached


def inflate(blocked: np.ndarray, radius_cells: float) -> np.ndarray:
    """Grow blocked cells by a disc of `radius_cells` (cell units), measured from the cell square.

    A free cell is marked when the distance from its centre to the nearest point of a blocked
    cell's square is strictly less than the radius.
    """
    ny, nx = blocked.shape
    if radius_cells > math.hypot(nx, ny) and blocked.any():
        return np.ones_like(blocked)       # every centre is closer than that to any square
    r = min(int(math.ceil(radius_cells + 0.5)), max(nx, ny))   # longer shifts leave the grid
    out = blocked.copy()
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            gap_x = max(abs(dx) - 0.5, 0.0)
            gap_y = max(abs(dy) - 0.5, 0.0)
            if (dx or dy) and math.hypot(gap_x, gap_y) < radius_cells:
                _or_shifted(out, blocked, dx, dy)
    return out


def inflate_square(blocked: np.ndarray, k: int) -> np.ndarray:
    """Mark the (2k+1) x (2k+1) block of cells around every blocked cell (the homework's rule)."""
    out = blocked.copy()
    for dy in range(-k, k + 1):
        for dx in range(-k, k + 1):
            _or_shifted(out, blocked, dx, dy)
    return out


def _or_shifted(out: np.ndarray, blocked: np.ndarray, dx: int, dy: int) -> None:
    """out[iy + dy, ix + dx] |= blocked[iy, ix] wherever both are inside the array."""
    ny, nx = blocked.shape
    if abs(dx) >= nx or abs(dy) >= ny:
        return                             # every shifted cell lands outside the array
    src = blocked[max(0, -dy):ny - max(0, dy), max(0, -dx):nx - max(0, dx)]
    out[max(0, dy):ny - max(0, -dy), max(0, dx):nx - max(0, -dx)] |= src
