"""The base of continuous-collision worlds: geometric obstacles checked with FCL.

A disc robot is an FCL cylinder of the query's radius; a polygon footprint is an FCL Convex
prism, checked continuously in translation and rotation by conservative advancement on the exact
2-D gap (see `_polygon_motion`). Point queries go through an FCL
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
from typing import Any, ClassVar

import numpy as np

from navfw.footprint import Footprint, NonConvexPolygon, Polygon
from navfw.grid import Bounds, OccupancyGrid
from navfw.defaults import queries_per_footprint
from navfw.interfaces import POINT, World
from navfw.pose import Pose
from navfw.params import param
from navfw.types import Contact, Point, TerrainPieces, WorldDrawing
from navfw.fcl.index import FclIndex
from navfw.scene.contact import CONTACT, footprint_gap, leaves_bounds, polygon_motion_contact
from navfw.fcl.raster import GRID_RULES, rasterise, terrain_layer
from navfw.scene.outline import drawn_once
from navfw.scene.scenefile import Scene
from navfw.scene.shapes import Shape



@dataclass(frozen=True)
class FclWorldParams:
    resolution: float | None = param(None, "default grid cell size in metres for grid planners "
                                     "(none = the scene's, else 0.1)", type=float, low=1e-3)
    inflation: float = param(0.0, "grow every obstacle by this many metres for planning (a pose "
                             "collides when the footprint comes closer than this to an obstacle; "
                             "driven trajectories are checked against the true shapes)",
                             low=0.0, high=100.0)
    clearance: float | None = param(None, "navfw 0.2's name of inflation (used instead of it when "
                                    "given)", type=float, low=0.0, high=100.0)
    grid: str = param("moves", "grid rasterisation: moves = every move between neighbouring free "
                      "cell centres is collision-free; centre = bare test at the cell centre; "
                      "cell = every point of a free cell is free (for any-angle grid planners)",
                      choices=GRID_RULES)
    max_cells: int = param(50_000_000, "refuse a planning grid with more cells than this (bounds / "
                           "resolution), before allocating it", low=1)
    arrival_threshold: float | None = param(None, "how close in metres a driven robot must come to "
                                            "each waypoint and the goal (none = the scene file's, "
                                            "else 0.005)", type=float, low=1e-6, high=10.0)


class FclWorld(World):
    """A world of geometric obstacles answered exactly with FCL. Subclasses build the Scene."""

    Params: ClassVar[type] = FclWorldParams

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

    @property
    def planning_inflation(self) -> float:
        """How far planning keeps from every obstacle: `inflation` (or its old name `clearance`)."""
        old = self.params.clearance
        return float(self.params.inflation if old is None else old)

    def planning_radius(self, radius: float) -> float:
        """The radius planning queries use: the robot's plus the world's inflation."""
        return float(radius) + self.planning_inflation

    def _compiled_queries(self, footprint: Footprint) -> Any:
        """The compiled exact pose and motion queries for `footprint` (navfw.scene.queries),
        built once per footprint; None when a subclass answers collisions its own way."""
        kind = type(self)
        if kind.collision is not FclWorld.collision or kind.motion_contact is not FclWorld.motion_contact:
            return None
        return queries_per_footprint(self, footprint, lambda fp: _scene_queries(self, fp))

    def _compiled_outline_queries(self, footprint: NonConvexPolygon) -> Any:
        """The compiled queries of a non-convex footprint, every piece tested inside one
        compiled call (navfw.scene.queries), once per footprint; None as `_compiled_queries`."""
        if type(self).queries is not FclWorld.queries:
            return None
        return self._compiled_queries(footprint)

    # ----------------------------------------------------------------------- point queries

    def collision(self, pose: Pose, footprint: Footprint = POINT) -> str | None:
        queries = self._compiled_queries(footprint)
        if queries is not None and queries.verdict(pose[0], pose[1]) == 0:
            return None                        # the common case first: one lookup
        x, y = float(pose[0]), float(pose[1])
        if not self.bounds.contains(x, y):
            return self._outside()
        if isinstance(footprint, Polygon):
            if queries is None:
                return self._polygon_collision(pose, footprint)
            hit = queries.pose_hit(x, y, pose.theta)
            return None if hit < 0 else self._polygon_message(self.obstacles[hit].name,
                                                              self.planning_inflation)
        radius = footprint.radius
        r = self.planning_radius(radius)
        hit = self.fcl.point_hit(x, y, r) if queries is None else queries.pose_hit(x, y)
        if hit is None or hit < 0:
            return None
        what = self.obstacles[hit].name
        if r <= 0:
            return f"inside {what}"
        inflation = self.planning_inflation
        parts = f" (robot {radius:g} + inflation {inflation:g})" if inflation > 0 else ""
        return f"too close to {what}: a footprint of radius {r:g} m{parts} overlaps it"

    # ---------------------------------------------------------------------- motion queries

    def motion_contact(self, a: Pose, b: Pose, footprint: Footprint = POINT) -> Contact | None:
        queries = self._compiled_queries(footprint)
        if queries is not None:
            t, code = queries.motion_hit(float(a[0]), float(a[1]), a.theta, float(b[0]),
                                         float(b[1]), b.theta)
            if t < 0:
                return None
            return Contact(t, "the bounds" if code < 0 else self.obstacles[code].name)
        if isinstance(footprint, Polygon):
            return self._polygon_motion(a, b, footprint, self.planning_inflation)
        radius = footprint.radius
        a = (float(a[0]), float(a[1]))
        b = (float(b[0]), float(b[1]))
        t_out = leaves_bounds(self.bounds, a, b)
        hit = self.fcl.first_contact(a, b, self.planning_radius(radius))
        if hit is not None and (t_out is None or hit[0] <= t_out):
            return Contact(hit[0], self.obstacles[hit[1]].name)
        if t_out is not None:
            return Contact(float(t_out), "the bounds")
        return None

    def clearance(self, pose: Pose, footprint: Footprint = POINT) -> float:
        """Exact distance from the placed footprint to the nearest true shape (no clearance margin)."""
        from navfw.scene.clearance import shape_clearance
        return shape_clearance(self.obstacles, Pose.of(pose), footprint)

    def clearances(self, rows: np.ndarray, footprint: Footprint = POINT) -> np.ndarray:
        """`clearance` at every row of a path, in one compiled call (the same exact values)."""
        from navfw.scene.clearance import path_clearances
        return path_clearances(self, rows, footprint)

    def trajectory_collision(self, points: np.ndarray, footprint: Footprint = POINT) -> tuple[int, str] | None:
        if isinstance(footprint, Polygon):
            return self._polygon_trajectory(np.asarray(points, dtype=float), footprint)
        return self._disc_trajectory(points, footprint.radius)

    def _disc_trajectory(self, points: np.ndarray, radius: float) -> tuple[int, str] | None:
        """First collision of a driven polyline with the true shapes (no clearance).

        The broad phase picks the obstacles near the polyline, the exact segment distances
        find the first segment that reaches one, and the motion query confirms it.
        """
        points = np.asarray(points, dtype=float)
        points = points[:, :2] if points.ndim == 2 else points.reshape(-1, 2)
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

    def occupancy(self, resolution: float | None = None, footprint: Footprint = POINT) -> OccupancyGrid:
        """The configuration-space grid for `footprint` at any heading (its bounding disc)."""
        res = float(resolution) if resolution is not None else self.default_resolution
        radius = footprint.bounding_radius
        return self._occupancy(round(res, 12), round(self.planning_radius(radius), 12))

    @functools.lru_cache(maxsize=16)
    def _occupancy(self, resolution: float, radius: float) -> OccupancyGrid:
        from navfw.scene.scenefile import check_grid_size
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

    def terrain_segment_cost(self, a: Point, b: Point) -> float:
        """The exact integral of the terrain regions' cost along a->b: region entries and exits
        as breakpoints, each piece costed by `terrain_costs` (navfw.terrain_integral)."""
        from navfw import terrain_integral
        if not self._clippable():
            return super().terrain_segment_cost(a, b)   # shapes or a rule it cannot clip
        return terrain_integral.scene_segment_cost(self._terrain_geometry, self.terrain_costs, a, b)

    def _clippable(self) -> bool:
        """Whether the regions are shapes navfw clips exactly and points cost by their rule."""
        kind = type(self)
        return (self._terrain_geometry is not None and kind.terrain_cost is FclWorld.terrain_cost
                and kind.terrain_costs is FclWorld.terrain_costs)

    def terrain_pieces(self) -> TerrainPieces | None:
        """The scene's terrain regions, when their clipped integral is this world's own."""
        if (not self.has_exact_terrain
                or type(self).terrain_segment_cost is not FclWorld.terrain_segment_cost):
            return None
        return TerrainPieces("regions", regions=tuple(self.scene.terrain))

    @property
    def has_exact_terrain(self) -> bool:
        """Exact unless the regions cannot be clipped or a subclass costs points its own way
        (then the midpoint fallback runs), or it integrates segments itself."""
        if type(self).terrain_segment_cost is not FclWorld.terrain_segment_cost:
            return True
        return self._clippable()

    @functools.cached_property
    def _terrain_geometry(self) -> Any:
        from navfw.terrain_integral import region_geometry
        return region_geometry(self.scene.terrain)

    @property
    def has_terrain(self) -> bool:
        return any(region.cost != 1.0 for region in self.scene.terrain)

    def drawing(self) -> WorldDrawing:
        """True shapes (with the inflation band), plus a light grid carrying bounds and terrain."""
        shapes = drawn_once(self.obstacles)      # a non-convex obstacle's outline, not its pieces
        inflation = self.planning_inflation
        if inflation > 0:
            for entry in shapes:
                entry["clearance"] = inflation
        res = self.default_resolution
        b = self.bounds
        nx = max(1, int(math.ceil(b.width / res - 1e-9)))
        ny = max(1, int(math.ceil(b.height / res - 1e-9)))
        cost = terrain_layer(self.scene, res, nx, ny) if self.has_terrain else None
        grid = OccupancyGrid(np.zeros((ny, nx), dtype=bool), b.xmin, b.ymin, res, cost)
        return WorldDrawing(grid=grid, shapes=shapes, landmarks=self.landmarks())

    # ------------------------------------------------------------- polygon footprints

    def _outside(self) -> str:
        b = self.bounds
        return f"outside the bounds x in [{b.xmin:g}, {b.xmax:g}], y in [{b.ymin:g}, {b.ymax:g}]"

    def _polygon_collision(self, pose: Pose, footprint: Polygon, margin: float | None = None) -> str | None:
        """FCL (the footprint's Convex prism, broad and narrow phase) finds the candidates, the
        exact 2-D gap decides (touching is free)."""
        margin = self.planning_inflation if margin is None else margin
        if not self.bounds.contains(pose[0], pose[1]):   # the reference point, as for a disc
            return self._outside()
        vertices = footprint.at(pose[0], pose[1], pose.theta)
        for i in self.fcl.polygon_candidates(vertices, margin):
            if footprint_gap(vertices, self.obstacles[i]) < margin - CONTACT:
                return self._polygon_message(self.obstacles[i].name, margin)
        return None

    @staticmethod
    def _polygon_message(what: str, margin: float) -> str:
        return (f"too close to {what}: the footprint comes within the inflation {margin:g} m"
                if margin > 0 else f"overlapping {what} (footprint)")

    def _polygon_motion(self, a: Pose, b: Pose, footprint: Polygon, margin: float) -> Contact | None:
        """Continuous in translation and rotation: the FCL broad phase picks the obstacles near
        the swept footprint (a box covering its bounding disc's sweep), conservative advancement
        on the exact 2-D gap gives each one's time of contact (navfw/scene/contact.py)."""
        a, b = Pose.of(a), Pose.of(b)
        reach = footprint.bounding_radius + margin
        best: tuple[float, str] | None = None
        t_out = leaves_bounds(self.bounds, a.point, b.point)     # the reference point
        for i in self.fcl.swept_candidates(a.point, b.point, reach):
            t = polygon_motion_contact(a, b, footprint, self.obstacles[i], margin)
            if t is not None and (best is None or t < best[0]):
                best = (t, self.obstacles[i].name)
        if best is not None and (t_out is None or best[0] <= t_out):
            return Contact(float(best[0]), best[1])
        if t_out is not None:
            return Contact(float(t_out), "the bounds")
        return None

    def _polygon_trajectory(self, points: np.ndarray, footprint: Polygon) -> tuple[int, str] | None:
        """A driven path of poses [x, y, theta] against the true shapes (no clearance): each
        step's exact contact in one compiled call (navfw.scene.shape_kernel.polygon_contact, the
        same conservative advancement as _polygon_motion), or _polygon_motion without numba."""
        from navfw.grid import compiled_search
        from navfw.scene.clearance import packed_index

        rows = points.reshape(len(points), -1)
        poses = [Pose(r[0], r[1], r[2] if len(r) > 2 else None) for r in rows]
        kernel = compiled_search.load("navfw.scene.shape_kernel")
        F, I = packed_index(self, footprint) if kernel is not None else (None, None)
        reach = footprint.bounding_radius
        for i, pose in enumerate(poses):
            if i == 0:
                hit = self._polygon_collision(pose, footprint, margin=0.0)
                if hit is not None:
                    return 0, hit
                continue
            a = poses[i - 1]
            if kernel is None:
                contact = self._polygon_motion(a, pose, footprint, 0.0)
                if contact is not None:
                    return i, contact.obstacle
                continue
            ta = a.theta if a.theta is not None else (pose.theta or 0.0)
            tb = pose.theta if pose.theta is not None else ta
            t, s = kernel.polygon_contact(F, I, reach, float(a[0]), float(a[1]), float(ta),
                                          float(pose[0]), float(pose[1]), float(tb), 0.0)
            t_out = leaves_bounds(self.bounds, a.point, pose.point)
            if s >= 0 and (t_out is None or t <= t_out):
                return i, self.obstacles[s].name
            if t_out is not None:
                return i, "the bounds"
        return None


def _scene_queries(world: FclWorld, footprint: Footprint) -> Any:
    """The compiled queries of `world` for `footprint`, or None for a shape kind they lack."""
    from navfw.scene.queries import SceneQueries

    try:
        return SceneQueries(world, footprint)
    except TypeError:
        return None
