"""A base for worlds defined by an occupancy grid (hw0, MovingAI maps, ROS maps, images).

A subclass only says how to build its layers: the true obstacle cells, the inflated cells
planners must avoid, and optionally which named obstacle each cell belongs to. The base
answers every World query from them: discs and their straight motions checked exactly against
the blocked cells' squares (navfw.grid.disc_cells; radius 0 by the point's cell and the exact
cell walk), polygon footprints checked exactly against the squares too (their motions sampled
at a quarter cell), the grid view at any resolution (grown so that moves between neighbouring
free centres pass those exact checks, `moves_reach`), and collision checks of driven
trajectories against the true, uninflated obstacles.
"""

from __future__ import annotations

import functools
import math
from abc import abstractmethod
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from navfw.footprint import Footprint, NonConvexPolygon, Polygon
from navfw.grid import Bounds, OccupancyGrid, inflate
from navfw.limits import check_resolution
from navfw.grid.disc_cells import disc_hit, first_capsule_hit, verdict_codes
from navfw.grid.footprint_cells import first_polygon_hit
from navfw.grid.segment_walk import first_blocked_on_segment  # noqa: F401  (0.2 import path)
from navfw.defaults import interpolate_pose, queries_per_footprint, sampled_motion_contact
from navfw.interfaces import POINT, World
from navfw.params import param
from navfw.pose import Pose, wrap_angle
from navfw.types import Contact, Point, TerrainPieces, WorldDrawing

_EPS = 1e-12


@dataclass(frozen=True, eq=False)
class GridLayers:
    """What a grid world is made of. `labels[iy, ix]` indexes `names` (-1: no obstacle)."""

    raw: OccupancyGrid
    planning: OccupancyGrid
    labels: np.ndarray | None = None
    names: tuple[str, ...] = ()
    landmarks: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))


@dataclass(frozen=True)
class InflationParams:
    """The inflation parameter every grid world built from a file shares (inherit from it)."""

    inflation: float = param(0.0, "grow obstacles by a disc of this radius in metres for planning "
                             "(e.g. the robot's radius; the driven path is checked against the "
                             "uninflated map)", low=0.0, high=100.0)
    max_cells: int = param(50_000_000, "refuse maps with more cells than this, before reading them "
                           "(raise it for a map that really is that large)", low=1)


def inflate_disc(raw: OccupancyGrid, radius: float) -> OccupancyGrid:
    """`raw` with its blocked cells grown by a disc of `radius` metres (a new grid, same cost).

    A cell becomes blocked when its centre is closer than `radius` to a blocked cell's square.
    """
    if radius <= 0:
        return OccupancyGrid(raw.blocked.copy(), raw.xmin, raw.ymin, raw.resolution, raw.cost)
    return OccupancyGrid(inflate(raw.blocked, radius / raw.resolution), raw.xmin, raw.ymin,
                         raw.resolution, raw.cost)


def moves_reach(radius: float, resolution: float) -> float:
    """How far from every blocked square a free cell's centre must be so that a disc of
    `radius` moving straight between two neighbouring free centres (diagonals included) never
    overlaps a square: sqrt(radius^2 + resolution^2 / 2), 0 for a point (whose cell walk is
    exact). Half a diagonal move is resolution / sqrt(2); the disc is deepest at its middle."""
    return math.sqrt(radius * radius + resolution * resolution / 2.0) if radius > 0 else 0.0


class GridWorld(World):
    """A world whose obstacles are grid cells. Subclasses implement `build_layers`."""

    @abstractmethod
    def build_layers(self) -> GridLayers:
        """Build the grid layers (called once, on first use)."""

    def planning_grid(self, raw: OccupancyGrid) -> OccupancyGrid:
        """The planning grid for `raw`: grown by the world's `inflation` parameter, when it has one."""
        return inflate_disc(raw, float(getattr(self.params, "inflation", 0.0) or 0.0))

    @functools.cached_property
    def layers(self) -> GridLayers:
        return self.build_layers()

    @property
    def bounds(self) -> Bounds:
        return self.layers.planning.bounds

    @property
    def default_resolution(self) -> float:
        return self.layers.planning.resolution

    @property
    def occupancy_covers_cells(self) -> bool:
        """True: another resolution resamples the native cells conservatively (see occupancy)."""
        return True

    def occupancy(self, resolution: float | None = None, footprint: Footprint = POINT) -> OccupancyGrid:
        """The grid grid planners search for the footprint's bounding disc, at `resolution`.

        Radius 0: the planning grid itself. A disc of radius r > 0: a cell is blocked when its
        centre is closer than sqrt(r^2 + res^2 / 2) to a blocked square (`moves_reach`), which
        makes every move between neighbouring free centres, diagonals past a corner included,
        free under the exact `motion_contact`. Another resolution resamples the native grid
        grown by that plus half a native cell's diagonal (a cell is blocked when it overlaps a
        blocked native cell), so the same holds there. For a polygon, whose every vertex must
        stay inside the bounds, cells closer to the bounds than its bounding radius are blocked
        as well.
        """
        grid = self.layers.planning
        radius = footprint.bounding_radius
        if resolution is not None and not math.isclose(resolution, grid.resolution):
            check_resolution(self, float(resolution))     # before the grid is allocated
            grid = self._resampled(float(resolution), round(radius, 12))
        else:
            grid = grid.inflated(moves_reach(radius, grid.resolution))
        if isinstance(footprint, Polygon) and radius > 0:
            grid = self._inside_bounds(grid, round(radius, 12))
        return grid

    def cell_occupancy(self, resolution: float | None = None,
                       footprint: Footprint = POINT) -> OccupancyGrid:
        """`occupancy` for planners whose segments cross cells anywhere (any-angle: theta-star):
        a cell is free only when the footprint's bounding disc is free at every point of it (its
        centre at least r + half a cell diagonal from every blocked square), so a line of sight
        through free cells passes the exact motion check. Radius 0: `occupancy`'s grid."""
        radius = footprint.bounding_radius
        if radius <= 0:
            return self.occupancy(resolution, footprint)
        grid = self.search_cells(round(radius, 12), any_angle=True)[0]
        if resolution is not None and not math.isclose(resolution, grid.resolution):
            check_resolution(self, float(resolution))
            grid = self._resampled_cells(float(resolution), round(radius, 12))
        if isinstance(footprint, Polygon):
            grid = self._inside_bounds(grid, round(radius, 12))
        return grid

    def search_cells(self, radius: float, any_angle: bool = False) -> tuple[OccupancyGrid, np.ndarray]:
        """(the grid planners search for a disc of `radius` at the world's resolution:
        `occupancy`'s, or `cell_occupancy`'s when `any_angle`; an (ny, nx) bool raster, True
        where every point of the cell is free for the disc under `collision`, and the cell
        free in both grids). Grid planners look their endpoints up in it (one index each) and
        ask `collision` only where it says False."""
        key = (radius, any_angle)
        cached = self.__dict__.setdefault("_search_cells", {}).get(key)
        if cached is None:
            planning = self.layers.planning
            sure = verdict_codes(planning, radius) == 0 if radius > 0 else ~planning.blocked
            if any_angle and radius > 0:
                grid = OccupancyGrid(~sure, planning.xmin, planning.ymin, planning.resolution,
                                     planning.cost)
            else:
                grid = planning.inflated(moves_reach(radius, planning.resolution))
            cached = self.__dict__["_search_cells"][key] = (grid, sure)
        return cached

    @functools.lru_cache(maxsize=16)
    def _resampled_cells(self, resolution: float, radius: float) -> OccupancyGrid:
        """cell_occupancy at another resolution: blocked when it overlaps a native cell that
        is not free at every point."""
        return resample(self.search_cells(radius, any_angle=True)[0], resolution)

    @functools.lru_cache(maxsize=16)
    def _resampled(self, resolution: float, radius: float) -> OccupancyGrid:
        planning = self.layers.planning
        reach = moves_reach(radius, resolution)
        if reach > 0:
            reach += planning.resolution * math.sqrt(0.5)   # the resampled centre's native cell
        return resample(planning.inflated(reach), resolution)

    @functools.lru_cache(maxsize=16)
    def _inside_bounds(self, grid: OccupancyGrid, radius: float) -> OccupancyGrid:
        b = self.bounds
        xs = grid.xmin + (np.arange(grid.nx) + 0.5) * grid.resolution
        ys = grid.ymin + (np.arange(grid.ny) + 0.5) * grid.resolution
        near_x = (xs - b.xmin < radius) | (b.xmax - xs < radius)
        near_y = (ys - b.ymin < radius) | (b.ymax - ys < radius)
        blocked = grid.blocked | near_x[None, :] | near_y[:, None]
        return OccupancyGrid(blocked, grid.xmin, grid.ymin, grid.resolution, grid.cost)

    def terrain_cost(self, point: Point) -> float:
        cost = self.layers.planning.cost
        if cost is None:
            return 1.0
        ix, iy = self.layers.planning.clamped_cell_of(*point)
        return float(cost[iy, ix])

    def terrain_costs(self, points: Any) -> np.ndarray:
        """`terrain_cost` of each of (N, 2) points in one vectorised lookup (for path integrals)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        grid = self.layers.planning
        if grid.cost is None:
            return np.ones(len(p))
        ix, iy = grid.cells_of(p).T
        return grid.cost[np.clip(iy, 0, grid.ny - 1), np.clip(ix, 0, grid.nx - 1)].astype(float)

    def terrain_segment_cost(self, a: Point, b: Point) -> float:
        """The exact integral of the planning grid's cost layer along a->b (the cell walk of
        navfw.grid.cellwalk, with `cells_of`'s rounding; see navfw.terrain_integral)."""
        if not self._grid_rule():
            return super().terrain_segment_cost(a, b)   # a point rule of its own
        from navfw.terrain_integral import grid_segment_cost
        return grid_segment_cost(self.layers.planning, a, b)

    def _grid_rule(self) -> bool:
        """Whether points cost as the planning grid's cost layer says (no rule of a subclass's)."""
        kind = type(self)
        return kind.terrain_cost is GridWorld.terrain_cost and kind.terrain_costs is GridWorld.terrain_costs

    def terrain_pieces(self) -> TerrainPieces | None:
        """The planning grid's cost layer, when the cell walk is this world's exact integral."""
        if (not self.has_exact_terrain
                or type(self).terrain_segment_cost is not GridWorld.terrain_segment_cost):
            return None
        grid = self.layers.planning
        return None if grid.cost is None else TerrainPieces("grid", grid=grid)

    @property
    def has_exact_terrain(self) -> bool:
        """The cell walk is exact unless a subclass costs points by a rule of its own (then the
        midpoint fallback runs), or it integrates segments itself."""
        if type(self).terrain_segment_cost is not GridWorld.terrain_segment_cost:
            return True
        return self._grid_rule()

    @property
    def has_terrain(self) -> bool:
        cost = self.layers.planning.cost
        return cost is not None and bool((cost != 1.0).any())

    @property
    def motion_resolution(self) -> float:
        """Step of the sampled motion check of polygon footprints: a quarter cell."""
        return self.layers.planning.resolution / 4.0

    def landmarks(self) -> np.ndarray:
        return self.layers.landmarks

    def _compiled_queries(self, footprint: Footprint) -> Any:
        """The compiled exact pose and motion queries for `footprint` (navfw.grid.queries),
        built once per footprint; None when a subclass answers collisions its own way."""
        return self._grid_queries(footprint) if self._answers_as(GridWorld) else None

    def _compiled_outline_queries(self, footprint: NonConvexPolygon) -> Any:
        """The compiled queries of a non-convex footprint, every piece tested inside one
        compiled call (navfw.grid.queries), as `_compiled_queries` gives them."""
        return self._compiled_queries(footprint) if type(self).queries is GridWorld.queries \
            else None

    def _answers_as(self, owner: type) -> bool:
        """Whether this world answers collision, motion_contact and occupancy with `owner`'s
        methods: a subclass overriding one answers its own way, which compiled queries of
        `owner`'s geometry would not reproduce."""
        kind = type(self)
        return all(getattr(kind, name) is getattr(owner, name)
                   for name in ("collision", "motion_contact", "occupancy"))

    def _grid_queries(self, footprint: Footprint) -> Any:
        """The grid's compiled queries for `footprint` (navfw.grid.queries), once per footprint."""
        from navfw.grid.queries import GridQueries

        return queries_per_footprint(self, footprint, lambda fp: GridQueries(self, fp))

    def collision(self, pose: Pose, footprint: Footprint = POINT) -> str | None:
        x, y = pose[0], pose[1]
        planning = self.layers.planning
        b = planning.bounds
        if not (b.xmin <= x <= b.xmax and b.ymin <= y <= b.ymax):
            return self._outside()
        if isinstance(footprint, Polygon):
            queries = self._compiled_queries(footprint)
            if queries is not None:
                if queries.pose_free(x, y, pose.theta or 0.0):
                    return None
                code = queries.pose_hit(x, y, pose.theta)
                if code < 0:
                    return None
                nx = self.layers.planning.nx
                return self.describe_cell(code % nx, code // nx, footprint=footprint)
            vertices = footprint.at(x, y, pose.theta)
            hit = first_polygon_hit(planning, vertices)
            return None if hit is None else self.describe_cell(*hit, footprint=footprint)
        radius = footprint.radius
        if radius <= 0:                                    # a point: its cell
            ix, iy = planning.clamped_cell_of(x, y)
            return self.describe_cell(ix, iy, footprint=footprint) if planning.blocked[iy, ix] else None
        # Exact against the squares, in Python (a one-off run's endpoint checks need no numba):
        # one lookup where every point of the cell is free, else the readable disc test.
        ix, iy = planning.clamped_cell_of(x, y)
        if self.search_cells(radius)[1][iy, ix]:
            return None
        hit = disc_hit(planning, x, y, radius)
        return None if hit is None else self.describe_cell(*hit, footprint=footprint)

    def _outside(self) -> str:
        b = self.bounds
        return f"outside the bounds x in [{b.xmin:g}, {b.xmax:g}], y in [{b.ymin:g}, {b.ymax:g}]"

    def describe_cell(self, ix: int, iy: int, radius: float = 0.0, *,
                      footprint: Footprint | None = None) -> str:
        """Human words for what blocks cell (ix, iy), e.g. 'inside landmark 7 at (1.78, -2.44)'."""
        labels = self.layers.labels
        if labels is not None and 0 <= iy < labels.shape[0] and 0 <= ix < labels.shape[1] \
                and labels[iy, ix] >= 0:
            what = f"inside {self.layers.names[labels[iy, ix]]}"
        else:
            what = "in an obstacle"
        if isinstance(footprint, Polygon):
            return f"{what} (the footprint overlaps blocked cell ({ix}, {iy}))"
        if footprint is not None:
            radius = footprint.radius
        if radius > 0:
            return f"{what} (the disc overlaps blocked cell ({ix}, {iy}))"
        return f"{what} (blocked cell ({ix}, {iy}))"

    def motion_contact(self, a: Pose, b: Pose, footprint: Footprint = POINT) -> Contact | None:
        queries = self._compiled_queries(footprint)
        if queries is not None:
            t, code = queries.motion_hit(a[0], a[1], a.theta, b[0], b[1], b.theta)
            if t < 0:
                return None
            if code < 0:
                return Contact(t, "the bounds" if not isinstance(footprint, Polygon) else self._outside())
            nx = queries.grid.nx
            return Contact(t, self.describe_cell(code % nx, code // nx, footprint=footprint))
        if isinstance(footprint, Polygon):
            return sampled_motion_contact(self, a, b, footprint)
        for point in (a, b):
            if not self.bounds.contains(point[0], point[1]):
                return Contact(0.0 if point is a else 1.0, "the bounds")
        hit = first_capsule_hit(self.layers.planning, a, b, footprint.radius)
        if hit is None:
            return None
        t, ix, iy = hit
        return Contact(t, self.describe_cell(ix, iy, footprint=footprint))

    def clearance(self, pose: Pose, footprint: Footprint = POINT) -> float:
        """Exact distance from the placed footprint to the nearest raw (uninflated) blocked cell."""
        from navfw.clearance import grid_clearance
        return grid_clearance(self.layers.raw, Pose.of(pose), footprint)

    def clearances(self, rows: np.ndarray, footprint: Footprint = POINT) -> np.ndarray:
        """`clearance` of every row, vectorised for discs."""
        from navfw.clearance import grid_clearances
        return grid_clearances(self.layers.raw, rows, footprint)

    def trajectory_collision(self, points: np.ndarray, footprint: Footprint = POINT) -> tuple[int, str] | None:
        points = np.asarray(points, dtype=float)
        if isinstance(footprint, Polygon):
            return self._polygon_trajectory_collision(points, footprint)
        points = points[:, :2].reshape(-1, 2) if points.ndim == 2 else points.reshape(-1, 2)
        if footprint.radius > 0:
            return self._disc_trajectory_collision(points, footprint)
        raw = self.layers.raw
        b = self.bounds
        outside = ((points[:, 0] < b.xmin) | (points[:, 0] > b.xmax)
                   | (points[:, 1] < b.ymin) | (points[:, 1] > b.ymax))
        # Clamped like `collision`: a point on the far bounds is in the last cell, not outside.
        cells = np.clip(raw.cells_of(points), 0, (raw.nx - 1, raw.ny - 1))
        bad = outside | raw.blocked[cells[:, 1], cells[:, 0]]
        first = int(np.argmax(bad)) if bad.any() else len(points)
        # A step between the same or edge-adjacent cells stays inside them (their union is a
        # rectangle); any other step may cross a third cell: traverse those exactly.
        jumps = np.abs(np.diff(cells[:first], axis=0)).sum(axis=1) if first > 1 else np.empty(0)
        for i in np.nonzero(jumps >= 2)[0]:
            hit = first_blocked_on_segment(raw, tuple(points[i]), tuple(points[i + 1]))
            if hit is not None:
                return int(i + 1), self._raw_description(hit[1], hit[2])
        if first < len(points):
            if outside[first]:
                return first, "outside the bounds"
            return first, self._raw_description(int(cells[first, 0]), int(cells[first, 1]))
        return None

    def _disc_trajectory_collision(self, points: np.ndarray,
                                   footprint: Footprint) -> tuple[int, str] | None:
        """A driven path of a disc against the raw cells, exactly: the first point outside the
        bounds, or whose straight segment from the previous point overlaps a blocked square."""
        from navfw.grid.queries import GridQueries

        raw = self.layers.raw
        queries = self.__dict__.setdefault("_raw_disc_queries", {}).get(footprint.radius)
        if queries is None:           # small grids: the readable test, numba left unloaded
            queries = GridQueries(_RawLayer(self), footprint, cells=raw.nx * raw.ny)
            self.__dict__["_raw_disc_queries"][footprint.radius] = queries
        index, code = queries.path_hit(np.ascontiguousarray(points, dtype=np.float64))
        if index < 0:
            return None
        if code < 0:
            return index, "outside the bounds"
        return index, self._raw_description(code % raw.nx, code // raw.nx)

    def _polygon_trajectory_collision(self, points: np.ndarray,
                                      footprint: Polygon) -> tuple[int, str] | None:
        """A driven path of poses [x, y, theta] against the raw cells, polygon checked exactly
        at each pose and at quarter-cell steps between them."""
        raw = self.layers.raw
        step = raw.resolution / 4.0
        previous = None
        for i, row in enumerate(points.reshape(len(points), -1)):
            pose = Pose(row[0], row[1], row[2] if len(row) > 2 else None)
            poses = [pose]
            if previous is not None:
                travel = (math.dist(previous, pose) + footprint.bounding_radius * abs(
                    wrap_angle((pose.theta or 0.0) - (previous.theta or 0.0))))
                n = max(1, int(math.ceil(travel / step)))
                poses = [interpolate_pose(previous, pose, k / n) for k in range(1, n + 1)]
            for q in poses:
                vertices = footprint.at(q[0], q[1], q.theta)
                if not self.bounds.contains(q[0], q[1]):
                    return i, "outside the bounds"
                hit = first_polygon_hit(raw, vertices)
                if hit is not None:
                    return i, self._raw_description(*hit)
            previous = pose
        return None

    def _raw_description(self, ix: int, iy: int) -> str:
        labels = self.layers.labels
        if labels is not None and 0 <= iy < labels.shape[0] and 0 <= ix < labels.shape[1] \
                and labels[iy, ix] >= 0:
            return f"{self.layers.names[labels[iy, ix]]} (cell ({ix}, {iy}))"
        return f"an obstacle (cell ({ix}, {iy}))"

    def drawing(self) -> WorldDrawing:
        return WorldDrawing(grid=self.layers.planning, landmarks=self.landmarks())


class _RawLayer:
    """A grid world seen through its raw (uninflated) cells, for the driven-path check's disc
    queries (GridQueries reads `bounds` and `layers.planning`)."""

    def __init__(self, world: GridWorld) -> None:
        self.bounds = world.bounds
        self.layers = GridLayers(raw=world.layers.raw, planning=world.layers.raw)


def resample(grid: OccupancyGrid, resolution: float) -> OccupancyGrid:
    """The grid at another resolution over the same bounds: a cell is blocked when it
    overlaps any blocked cell of the original (conservative)."""
    b = grid.bounds
    nx = max(1, int(math.ceil(b.width / resolution - 1e-9)))
    ny = max(1, int(math.ceil(b.height / resolution - 1e-9)))
    csum = np.zeros((grid.ny + 1, grid.nx + 1), dtype=np.int64)
    csum[1:, 1:] = np.cumsum(np.cumsum(grid.blocked, axis=0), axis=1)
    x0 = np.floor(np.arange(nx) * resolution / grid.resolution + 1e-9).astype(int)
    x1 = np.ceil(np.arange(1, nx + 1) * resolution / grid.resolution - 1e-9).astype(int)
    y0 = np.floor(np.arange(ny) * resolution / grid.resolution + 1e-9).astype(int)
    y1 = np.ceil(np.arange(1, ny + 1) * resolution / grid.resolution - 1e-9).astype(int)
    x0, x1 = np.clip(x0, 0, grid.nx), np.clip(x1, 0, grid.nx)
    y0, y1 = np.clip(y0, 0, grid.ny), np.clip(y1, 0, grid.ny)
    total = (csum[y1][:, x1] - csum[y0][:, x1] - csum[y1][:, x0] + csum[y0][:, x0])
    cost = None
    if grid.cost is not None:
        centres_x = np.clip(((np.arange(nx) + 0.5) * resolution / grid.resolution).astype(int), 0, grid.nx - 1)
        centres_y = np.clip(((np.arange(ny) + 0.5) * resolution / grid.resolution).astype(int), 0, grid.ny - 1)
        cost = grid.cost[np.ix_(centres_y, centres_x)]
    return OccupancyGrid(total > 0, grid.xmin, grid.ymin, resolution, cost)
