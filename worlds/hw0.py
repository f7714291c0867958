"""The homework's world: the MR.CLAM landmarks as grid obstacles in [-2, 5] x [-6, 6]."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from typing import Any

from navfw.footprint import Footprint, Polygon
from navfw.grid import OccupancyGrid, inflate, inflate_square
from navfw.geometry import first_disc_hit, point_segment_distance
from navfw.grid.world import GridLayers, GridWorld
from navfw.interfaces import POINT
from navfw.params import param
from navfw.pose import Pose
from navfw.maps.hw0 import CASES
from navfw.maps.landmarks import HW0_BOUNDS, mrclam_landmarks
from navfw.scene.disc_guard import DiscGuard, GuardedQueries, discs_outside_cells
from navfw.scene.terrain import cost_layer, load_cost_file, parse_regions
from navfw.types import Contact


@dataclass(frozen=True)
class Hw0Params:
    cell_size: float = param(0.1, "grid cell size in metres (the homework uses 1.0 and 0.1)",
                             low=0.01, high=7.0)
    inflation: float = param(0.3, "grow each landmark's cell by this many metres "
                             "(0.3 on the 0.1 m grid = a 7x7 block)", low=0.0, high=3.0)
    inflation_shape: str = param("square", "square block (the homework) or disc around the cell",
                                 choices=("square", "disc"))
    landmark_radius: float = param(0.1, "physical radius of a landmark, for the runner's collision "
                                   "check of the driven trajectory (planning uses the grid)",
                                   low=0.0, high=2.0)
    arrival_threshold: float = param(0.005, "how close in metres a driven robot must come to a "
                                     "waypoint or the goal (the coarse cases use 0.08)",
                                     low=1e-6, high=10.0)
    max_cells: int = param(50_000_000, "refuse a planning grid (e.g. at a planner's resolution) "
                           "with more cells than this, before allocating it", low=1)
    terrain: str | None = param(None, "terrain cost regions 'x0,y0,x1,y1:cost;...' in metres "
                                "(cost >= 1 multiplies moves into those cells)", type=str)
    terrain_file: str | None = param(None, "terrain cost array (.npy or csv/txt, row 0 at ymin) "
                                     "covering the bounds; regions are painted over it", type=str)


class Hw0World(GridWorld):
    """The homework's landmark map: 15 MR.CLAM landmarks on a grid in [-2, 5] x [-6, 6]."""

    Params = Hw0Params
    cases = CASES
    default_case = "fine-a"

    def __init__(self, **params) -> None:
        super().__init__(**params)
        # Validate terrain declarations now, so bad input is reported before any planning.
        self._regions = parse_regions(self.params.terrain, f"{self.label()}.terrain")
        self._file_costs = (load_cost_file(self.params.terrain_file, f"{self.label()}.terrain_file")
                            if self.params.terrain_file else None)
        if self._regions or self._file_costs is not None:
            _ = self.layers

    def build_layers(self) -> GridLayers:
        xmin, xmax, ymin, ymax = HW0_BOUNDS
        size = self.params.cell_size
        nx = int(math.ceil((xmax - xmin) / size - 1e-9))
        ny = int(math.ceil((ymax - ymin) / size - 1e-9))
        ids, xy = mrclam_landmarks()
        raw = np.zeros((ny, nx), dtype=bool)
        labels = np.full((ny, nx), -1, dtype=np.int32)
        cells = np.floor((xy - (xmin, ymin)) / size).astype(int)
        raw[cells[:, 1], cells[:, 0]] = True
        planning = self._inflate(raw, size)
        # Label every blocked cell with a landmark whose block holds it (the first listed wins).
        for k in reversed(range(len(ids))):
            one = np.zeros_like(raw)
            one[cells[k, 1], cells[k, 0]] = True
            labels[self._inflate(one, size)] = k
        names = tuple(f"landmark {i} at ({x:.2f}, {y:.2f})" for i, (x, y) in zip(ids, xy))
        raw_grid = OccupancyGrid(raw, xmin, ymin, size)
        cost = cost_layer(raw_grid, self._regions, self._file_costs, f"{self.label()}.terrain")
        return GridLayers(raw_grid, OccupancyGrid(planning, xmin, ymin, size, cost),
                          labels, names, np.array(xy))

    @property
    def disc_guard(self) -> DiscGuard:
        """The landmark discs (landmark_radius) the planning cells do not cover: none on the
        fine grid (the 0.3 m blocks hold them), several on the coarse 1.0 m grid (landmark 13's
        disc pokes 2 cm out of its cell). The pose and motion queries refuse them too."""
        guard = self.__dict__.get("_disc_guard")
        if guard is None:
            layers, r = self.layers, self.params.landmark_radius
            poking = discs_outside_cells(layers.planning, layers.landmarks, r) if r > 0 else []
            guard = self.__dict__["_disc_guard"] = DiscGuard(
                layers.landmarks[poking], r, tuple(layers.names[k] for k in poking))
        return guard

    def _compiled_queries(self, footprint: Footprint) -> Any:
        """The grid's compiled queries, with the landmark discs the cells miss refused too; None
        when a subclass answers collisions its own way (as GridWorld's)."""
        if not self._answers_as(Hw0World):
            return None
        inner = self._grid_queries(footprint)
        guard = self.disc_guard
        if not guard:
            return inner
        cache = self.__dict__.setdefault("_guarded_queries", {})
        if cache.get(footprint, (None,))[0] is not inner:
            cache[footprint] = (inner, GuardedQueries(inner, guard, footprint))
        return cache[footprint][1]

    def collision(self, pose: Pose, footprint: Footprint = POINT) -> str | None:
        """The grid's answer; where its cells are free, the landmark discs they miss."""
        hit = super().collision(pose, footprint)
        guard = self.disc_guard
        if hit is None and guard:
            name = guard.pose_hit(pose, footprint)
            if name is not None:
                return f"inside {name} (its {guard.radius:g} m disc, outside its cell)"
        return hit

    def motion_contact(self, a: Pose, b: Pose, footprint: Footprint = POINT) -> Contact | None:
        """The grid's first contact, or an earlier one with a landmark disc the cells miss."""
        contact = super().motion_contact(a, b, footprint)
        guard = self.disc_guard
        if guard:
            hit = guard.motion_hit(a, b, footprint)
            if hit is not None and (contact is None or hit[0] < contact.t):
                return Contact(hit[0], f"{hit[1]} (its {guard.radius:g} m disc, outside its cell)")
        return contact

    def trajectory_collision(self, points: np.ndarray, footprint: Footprint = POINT) -> tuple[int, str] | None:
        """Collisions of a driven path with the landmarks as discs (and with the bounds); a
        polygon footprint (rows [x, y, theta]) continuously, exactly against those discs."""
        if isinstance(footprint, Polygon):
            return self._polygon_trajectory_collision_discs(np.asarray(points, dtype=float), footprint)
        radius = footprint.radius
        points = np.asarray(points, dtype=float)
        points = points[:, :2] if points.ndim == 2 else points.reshape(-1, 2)
        b = self.bounds
        outside = np.nonzero((points[:, 0] < b.xmin) | (points[:, 0] > b.xmax)
                             | (points[:, 1] < b.ymin) | (points[:, 1] > b.ymax))[0]
        hit = first_disc_hit(points, self.layers.landmarks, self.params.landmark_radius + radius)
        first_out = int(outside[0]) if len(outside) else None
        if hit is not None and (first_out is None or hit[0] <= first_out):
            return hit[0], self.layers.names[hit[1]]
        if first_out is not None:
            return first_out, "the bounds"
        return None

    def _polygon_trajectory_collision_discs(self, points: np.ndarray,
                                            footprint: Polygon) -> tuple[int, str] | None:
        from navfw.scene.contact import footprint_gap, polygon_motion_contact
        from navfw.scene.shapes import Circle

        r = self.params.landmark_radius
        discs = [Circle(float(x), float(y), r) for x, y in self.layers.landmarks]
        rows = points.reshape(len(points), -1)
        poses = [Pose(p[0], p[1], p[2] if len(p) > 2 else None) for p in rows]
        for i, pose in enumerate(poses):
            if i == 0:
                vertices = footprint.at(pose[0], pose[1], pose.theta)
                for k, disc in enumerate(discs):
                    if footprint_gap(vertices, disc) < 0.0:
                        return 0, self.layers.names[k]
                continue
            a, reach = poses[i - 1], footprint.bounding_radius + r
            best = None
            for k, disc in enumerate(discs):
                near = point_segment_distance(a, pose, (disc.cx, disc.cy)) <= reach
                t = polygon_motion_contact(a, pose, footprint, disc) if near else None
                if t is not None and (best is None or t < best[0]):
                    best = (t, self.layers.names[k])
            b = self.bounds
            t_out = None if b.contains(pose[0], pose[1]) else 1.0   # the reference point
            if best is not None and (t_out is None or best[0] <= t_out):
                return i, best[1]
            if t_out is not None:
                return i, "the bounds"
        return None

    def _inflate(self, raw: np.ndarray, size: float) -> np.ndarray:
        inflation = self.params.inflation
        if inflation <= 0:
            return raw.copy()
        if self.params.inflation_shape == "disc":
            return inflate(raw, inflation / size)
        k = int(round(inflation / size))
        return inflate_square(raw, k)
