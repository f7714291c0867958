"""The base of continuous-collision worlds: geometric obstacles checked with FCL.

The robot is a disc (an FCL cylinder of the query's radius). Point queries go through an FCL
broad-phase manager (a dynamic AABB tree); motion queries cull candidates with the broad
phase (an oriented box covering the swept disc), run FCL's continuous collision
(translational motion, conservative advancement) on each, and refine the time of contact of
the hits with the exact 2-D solution (FCL stops up to ~1 mm early). A straight motion can
therefore never tunnel through a thin obstacle, however long. The occupancy grid is a
configuration-space rasterisation of the same exact geometry. FCL is imported on first use.
"""

from __future__ import annotations

import functools
import math
from abc import abstractmethod
from dataclasses import dataclass
from typing import Any, Callable, ClassVar

import numpy as np

from navfw.grid import Bounds, OccupancyGrid
from navfw.interfaces import World
from navfw.params import param
from navfw.types import Contact, Point, WorldDrawing
from navfw.worlds.scene import Scene
from navfw.worlds.shapes import Box, Circle, Polygon, Shape

#: The footprint FCL sees is this much larger than the query's, so FCL's own tolerance never
#: hides a contact; the exact 2-D check then decides at the true radius.
FCL_SLACK = 1e-7
_FOOT_HEIGHT = 1.0      # obstacles are taller (2.0) so no faces are coplanar
_OBSTACLE_HEIGHT = 2.0
#: How `occupancy` decides that a cell is blocked (see `rasterise`).
GRID_RULES = ("moves", "centre", "cell")


@dataclass(frozen=True)
class FclWorldParams:
    resolution: float | None = param(None, "default grid cell size in metres for grid planners "
                                     "(none = the scene's, else 0.1)", type=float, low=1e-3)
    clearance: float = param(0.0, "extra distance planning keeps from every obstacle (added to the "
                             "robot radius); driven trajectories are checked against the true "
                             "shapes", low=0.0, high=100.0)
    grid: str = param("moves", "grid rasterisation: moves = every move between neighbouring free "
                      "cell centres is collision-free; centre = bare test at the cell centre; "
                      "cell = every point of a free cell is free (for any-angle grid planners)",
                      choices=GRID_RULES)
    max_cells: int = param(50_000_000, "refuse a planning grid with more cells than this (bounds / "
                           "resolution), before allocating it", low=1)


class FclWorld(World):
    """A world of geometric obstacles answered exactly with FCL. Subclasses build the Scene."""

    Params: ClassVar[type] = FclWorldParams
    has_motion_query: ClassVar[bool] = True

    @abstractmethod
    def build_scene(self) -> Scene:
        """The bounds, obstacles and terrain (called once)."""

    @functools.cached_property
    def scene(self) -> Scene:
        return self.build_scene()

    @functools.cached_property
    def fcl(self) -> "FclIndex":
        """The FCL objects and broad-phase manager (built on first query)."""
        return FclIndex(self.scene.obstacles)

    @property
    def obstacles(self) -> tuple[Shape, ...]:
        return self.scene.obstacles

    @property
    def bounds(self) -> Bounds:
        return self.scene.bounds

    @property
    def default_resolution(self) -> float:
        if self.params.resolution is not None:
            return float(self.params.resolution)
        return float(self.scene.resolution or 0.1)

    def planning_radius(self, radius: float) -> float:
        """The radius planning queries use: the robot's plus the world's clearance."""
        return float(radius) + float(self.params.clearance)

    # ----------------------------------------------------------------------- point queries

    def collision(self, point: Point, radius: float = 0.0) -> str | None:
        x, y = float(point[0]), float(point[1])
        if not self.bounds.contains(x, y):
            b = self.bounds
            return (f"outside the bounds x in [{b.xmin:g}, {b.xmax:g}], "
                    f"y in [{b.ymin:g}, {b.ymax:g}]")
        r = self.planning_radius(radius)
        hit = self.fcl.point_hit(x, y, r)
        if hit is None:
            return None
        what = self.obstacles[hit].name
        if r <= 0:
            return f"inside {what}"
        parts = f" (robot {radius:g} + clearance {self.params.clearance:g})" if self.params.clearance > 0 else ""
        return f"too close to {what}: a footprint of radius {r:g} m{parts} overlaps it"

    # ---------------------------------------------------------------------- motion queries

    def motion_contact(self, a: Point, b: Point, radius: float = 0.0) -> Contact | None:
        a = (float(a[0]), float(a[1]))
        b = (float(b[0]), float(b[1]))
        t_out = leaves_bounds(self.bounds, a, b)
        hit = self.fcl.first_contact(a, b, self.planning_radius(radius))
        if hit is not None and (t_out is None or hit[0] <= t_out):
            return Contact(hit[0], self.obstacles[hit[1]].name)
        if t_out is not None:
            return Contact(float(t_out), "the bounds")
        return None

    def trajectory_collision(self, points: np.ndarray, radius: float = 0.0) -> tuple[int, str] | None:
        """First collision of a driven polyline with the true shapes (no clearance).

        The broad phase picks the obstacles near the polyline, the exact segment distances
        find the first segment that reaches one, and the motion query confirms it.
        """
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(points) == 0:
            return None
        b = self.bounds
        outside = np.nonzero((points[:, 0] < b.xmin) | (points[:, 0] > b.xmax)
                             | (points[:, 1] < b.ymin) | (points[:, 1] > b.ymax))[0]
        first_out = int(outside[0]) if len(outside) else len(points)
        r = float(radius)
        lo, hi = points.min(axis=0) - r, points.max(axis=0) + r
        first, what = first_out, None
        for i in self.fcl.box_candidates(lo, hi):
            shape = self.obstacles[i]
            if float(shape.signed_distance(points[:1])[0]) < r:
                k = 0
            elif len(points) > 1:
                reach = shape.segment_distance(points[:-1], points[1:]) < r
                if not reach.any():
                    continue
                k = int(np.argmax(reach)) + 1
            else:
                continue
            if k < first or (k == first and what is None):
                first, what = k, shape.name
        if what is not None:
            if first > 0:   # the motion query says exactly what the segment meets first
                hit = self.fcl.first_contact(tuple(points[first - 1]), tuple(points[first]), r)
                if hit is not None:
                    what = self.obstacles[hit[1]].name
            return first, what
        if first_out < len(points):
            return first_out, "the bounds"
        return None

    # --------------------------------------------------------------------------- the grid

    def occupancy(self, resolution: float | None = None, radius: float = 0.0) -> OccupancyGrid:
        res = float(resolution) if resolution is not None else self.default_resolution
        return self._occupancy(round(res, 12), round(self.planning_radius(radius), 12))

    @functools.lru_cache(maxsize=16)
    def _occupancy(self, resolution: float, radius: float) -> OccupancyGrid:
        from navfw.worlds.scene import check_grid_size
        check_grid_size(self.scene, resolution, self.params.max_cells)
        return rasterise(self.scene, resolution, radius, rule=self.params.grid)

    def terrain_cost(self, point: Point) -> float:
        p = np.array([[float(point[0]), float(point[1])]])
        cost = 1.0
        for region in self.scene.terrain:
            if float(region.shape.signed_distance(p)[0]) < 0.0:
                cost = max(cost, region.cost)
        return cost

    def terrain_costs(self, points: Any) -> np.ndarray:
        """`terrain_cost` of each of (N, 2) points in one vectorised pass (for path integrals)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        cost = np.ones(len(p))
        for region in self.scene.terrain:
            inside = region.shape.signed_distance(p) < 0.0
            cost[inside] = np.maximum(cost[inside], region.cost)
        return cost

    @property
    def has_terrain(self) -> bool:
        return any(region.cost != 1.0 for region in self.scene.terrain)

    def drawing(self) -> WorldDrawing:
        """True shapes (with the clearance band), plus a light grid carrying bounds and terrain."""
        shapes = []
        for shape in self.obstacles:
            entry = shape.drawing()
            if self.params.clearance > 0:
                entry["clearance"] = float(self.params.clearance)
            shapes.append(entry)
        res = self.default_resolution
        b = self.bounds
        nx = max(1, int(math.ceil(b.width / res - 1e-9)))
        ny = max(1, int(math.ceil(b.height / res - 1e-9)))
        cost = terrain_layer(self.scene, res, nx, ny) if self.has_terrain else None
        grid = OccupancyGrid(np.zeros((ny, nx), dtype=bool), b.xmin, b.ymin, res, cost)
        return WorldDrawing(grid=grid, shapes=shapes, landmarks=self.landmarks())

    def landmarks(self) -> np.ndarray:
        """Point landmarks to draw (none by default)."""
        return np.empty((0, 2))


# ---------------------------------------------------------------------------- rasterising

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


def leaves_bounds(b: Bounds, a: Point, c: Point) -> float | None:
    """First t in [0, 1] at which the segment a -> c is outside the bounds, or None."""
    if not b.contains(*a):
        return 0.0
    if b.contains(*c):
        return None
    t = 1.0
    for p0, d, lo, hi in ((a[0], c[0] - a[0], b.xmin, b.xmax), (a[1], c[1] - a[1], b.ymin, b.ymax)):
        if d > 0 and p0 + d > hi:
            t = min(t, (hi - p0) / d)
        elif d < 0 and p0 + d < lo:
            t = min(t, (lo - p0) / d)
    return t


# ------------------------------------------------------------------------------ FCL layer

class FclIndex:
    """FCL objects for a list of shapes, their broad-phase manager, and the queries on them."""

    def __init__(self, shapes: tuple[Shape, ...]) -> None:
        import fcl

        self._fcl = fcl
        self.shapes = shapes
        self.geometries = []
        self.objects = []
        self._index: dict[int, int] = {}
        for i, shape in enumerate(shapes):
            geometry, transform = fcl_geometry(fcl, shape)
            self.geometries.append(geometry)
            self.objects.append(fcl.CollisionObject(geometry, transform))
            self._index[id(geometry)] = i
        self.manager = fcl.DynamicAABBTreeCollisionManager()
        if self.objects:
            self.manager.registerObjects(self.objects)
        self.manager.setup()
        # GST_INDEP: with libccd, conservative advancement misses contacts (measured).
        solver = fcl.GJKSolverType.GST_INDEP
        self.request = fcl.CollisionRequest(num_max_contacts=1, enable_contact=False,
                                            gjk_solver_type=solver)
        self.ccd_request = fcl.ContinuousCollisionRequest(
            num_max_iterations=100, toc_err=1e-8, ccd_motion_type=fcl.CCDMotionType.CCDM_TRANS,
            gjk_solver_type=solver, ccd_solver_type=fcl.CCDSolverType.CCDC_CONSERVATIVE_ADVANCEMENT)
        self._feet: dict[float, Any] = {}
        #: Counters for benchmarks: narrow-phase and continuous checks run.
        self.narrow_checks = 0
        self.ccd_checks = 0

    def footprint(self, radius: float, x: float, y: float):
        """The cached FCL cylinder of `radius` (plus FCL_SLACK), moved to (x, y)."""
        obj = self._feet.get(radius)
        if obj is None:
            fcl = self._fcl
            obj = fcl.CollisionObject(fcl.Cylinder(radius + FCL_SLACK, _FOOT_HEIGHT), fcl.Transform())
            self._feet[radius] = obj
        obj.setTranslation(np.array([x, y, 0.0]))
        return obj

    def overlapping(self, query: Any, stop_at_first: bool = False,
                    accept: Callable[[int], bool] | None = None) -> list[int]:
        """Indices of the obstacles FCL finds overlapping `query` (broad then narrow phase),
        keeping only those `accept` confirms when given."""
        fcl, request, index, found = self._fcl, self.request, self._index, []

        def callback(o1: Any, o2: Any, _: Any) -> bool:
            result = fcl.CollisionResult()
            self.narrow_checks += 1
            if fcl.collide(o1, o2, request, result):
                for c in result.contacts:
                    i = index.get(id(c.o1), index.get(id(c.o2)))
                    if i is not None and (accept is None or accept(i)):
                        found.append(i)
                        return stop_at_first
            return False

        self.manager.collide(query, None, callback)
        return found

    def point_hit(self, x: float, y: float, radius: float) -> int | None:
        """The obstacle a disc of `radius` at (x, y) overlaps (FCL, confirmed exactly), or None."""
        shapes, point = self.shapes, np.array([[x, y]])
        hit = self.overlapping(self.footprint(radius, x, y), stop_at_first=True,
                               accept=lambda i: float(shapes[i].signed_distance(point)[0]) < radius)
        return min(hit) if hit else None

    def box_candidates(self, lo: np.ndarray, hi: np.ndarray) -> list[int]:
        """Obstacles overlapping the axis-aligned box [lo, hi] (grown by FCL_SLACK)."""
        fcl = self._fcl
        size = np.maximum(hi - lo, 0.0) + 2 * FCL_SLACK
        centre = (lo + hi) / 2
        query = fcl.CollisionObject(fcl.Box(size[0], size[1], _FOOT_HEIGHT),
                                    fcl.Transform(np.array([centre[0], centre[1], 0.0])))
        return sorted(set(self.overlapping(query)))

    def swept_candidates(self, a: Point, b: Point, radius: float) -> list[int]:
        """Obstacles overlapping the oriented box that covers a disc swept from a to b."""
        fcl = self._fcl
        dx, dy = b[0] - a[0], b[1] - a[1]
        length = math.hypot(dx, dy)
        reach = radius + 2 * FCL_SLACK
        angle = math.atan2(dy, dx)
        c, s = math.cos(angle), math.sin(angle)
        rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        query = fcl.CollisionObject(
            fcl.Box(length + 2 * reach, 2 * reach, _FOOT_HEIGHT),
            fcl.Transform(rotation, np.array([(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, 0.0])))
        return sorted(set(self.overlapping(query)))

    def fcl_contacts(self, a: Point, b: Point, radius: float) -> list[tuple[float, int]]:
        """FCL's raw answer: (time of contact, obstacle) for every candidate its continuous
        collision (translational, conservative advancement) reports hit."""
        fcl = self._fcl
        out = []
        end = fcl.Transform(np.array([b[0], b[1], 0.0]))
        for i in self.swept_candidates(a, b, radius):
            obj = self.objects[i]
            result = fcl.ContinuousCollisionResult()
            self.ccd_checks += 1
            fcl.continuousCollide(self.footprint(radius, a[0], a[1]), end, obj, obj.getTransform(),
                                  self.ccd_request, result)
            if result.is_collide:
                out.append((float(result.time_of_contact), i))
        return out

    def first_contact(self, a: Point, b: Point, radius: float) -> tuple[float, int] | None:
        """(exact time of contact, obstacle) of a disc of `radius` moving a -> b, or None."""
        best: tuple[float, int] | None = None
        for _, i in self.fcl_contacts(a, b, radius):
            t = self.shapes[i].contact_time(a, b, radius)
            if t is not None and (best is None or t < best[0]):
                best = (float(t), i)
        return best


def fcl_geometry(fcl: Any, shape: Shape) -> tuple[Any, Any]:
    """The FCL geometry and pose of a shape: cylinder, box, or an extruded convex prism."""
    h = _OBSTACLE_HEIGHT
    if isinstance(shape, Circle):
        return fcl.Cylinder(shape.radius, h), fcl.Transform(np.array([shape.cx, shape.cy, 0.0]))
    if isinstance(shape, Box):
        c, s = math.cos(shape.angle), math.sin(shape.angle)
        rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return (fcl.Box(shape.size[0], shape.size[1], h),
                fcl.Transform(rotation, np.array([shape.center[0], shape.center[1], 0.0])))
    if isinstance(shape, Polygon):
        p = shape.points
        n = len(p)
        vertices = np.array([(x, y, -h / 2) for x, y in p] + [(x, y, h / 2) for x, y in p])
        faces = [n, *range(n - 1, -1, -1), n, *range(n, 2 * n)]
        for i in range(n):
            j = (i + 1) % n
            faces += [4, i, j, n + j, n + i]
        return fcl.Convex(vertices, n + 2, np.array(faces)), fcl.Transform()
    raise TypeError(f"no FCL geometry for {type(shape).__name__}")
