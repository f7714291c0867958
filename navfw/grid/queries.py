"""A grid world's pose and motion queries for one footprint, in their fastest exact form.

What the sampling planners call per state and per motion (navfw.ompl.callbacks), and what
`GridWorld.collision` / `motion_contact` call for polygon footprints. The answers are the
world's own, bit for bit (tests/test_speed_collide.py):

- a disc: exact against the blocked cells' squares (navfw.grid.disc_cells). A verdict raster
  in a `bytes` copy (certainly free / certainly blocked / ask) answers most poses with one
  Python index (cheaper than any compiled call: 0.85 us against numba's 1.2 us dispatch); the
  others go to the compiled exact test over the nearby squares (collide_kernel.disc_hit).
  Motions: one compiled call walking the segment's cells, exact capsule-vs-square where the
  raster does not call a cell certainly free (collide_kernel.capsule_hit). Radius 0 is the
  point robot: the cell lookup and the exact cell walk (collide_kernel.segment_hit).
- a polygon: a Python lookup of the reference point's cell in a "certainly free" raster (no
  blocked cell within the footprint's bounding radius of any point of that cell) answers most
  poses; the others, and every motion (sampled at the world's motion resolution, as
  World.motion_contact), go to the compiled separating-axis test against the cells.

NAVFW_PURE_PYTHON=1 or no numba: the same queries by the readable references.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navfw.footprint import Footprint, NonConvexPolygon, Polygon, pieces_of
from navfw.grid.disc_cells import disc_hit, first_capsule_hit, verdict_codes
from navfw.grid.occupancy import OccupancyGrid

#: Reported by pose_hit/motion_hit for the reference point outside the world's bounds.
OUTSIDE = -2
_EPS = 1e-9


def certainly_free(grid: OccupancyGrid, reach: float) -> np.ndarray:
    """(ny, nx) bool: cells with no blocked cell's square within `reach` of any of their
    points (a footprint inside the disc of radius `reach` about a point of the cell overlaps
    no blocked cell). Conservative: a square window of blocked-cell counts (summed-area table)."""
    res = grid.resolution
    k = int(math.ceil((reach + res * math.sqrt(0.5) + _EPS) / res + 0.5))
    blocked = grid.blocked.astype(np.int64)
    ny, nx = blocked.shape
    csum = np.zeros((ny + 1, nx + 1), dtype=np.int64)
    csum[1:, 1:] = blocked.cumsum(0).cumsum(1)
    ix = np.arange(nx)
    iy = np.arange(ny)
    x0, x1 = np.clip(ix - k, 0, nx), np.clip(ix + k + 1, 0, nx)
    y0, y1 = np.clip(iy - k, 0, ny), np.clip(iy + k + 1, 0, ny)
    count = csum[y1][:, x1] - csum[y0][:, x1] - csum[y1][:, x0] + csum[y0][:, x0]
    return count == 0


def motion_step(world: Any, footprint: Footprint) -> float:
    """The sampled motion check's step for a polygon: the world's motion resolution, at most
    half the footprint's smallest width (World.motion_contact's rule)."""
    step = float(world.motion_resolution)
    if footprint.smallest_dimension > 0:
        step = min(step, footprint.smallest_dimension / 2.0)
    return step


def _packed_vertices(world: Any, footprint: Footprint) -> tuple[Any, Any]:
    """(vertices, piece table) of collide_kernel.pack_geo: a convex polygon's vertices; a
    non-convex one's pieces one after another, each sampled as its own footprint; (None, None)
    for a disc."""
    if isinstance(footprint, Polygon):
        return footprint.array, None
    if not isinstance(footprint, NonConvexPolygon):
        return None, None
    pieces = pieces_of(footprint)
    table = [(len(p.vertices), p.bounding_radius, motion_step(world, p)) for p in pieces]
    return np.concatenate([p.array for p in pieces]), table


class GridQueries:
    """Pose and motion queries of one footprint on a GridWorld (see the module docstring); a
    non-convex footprint is tested piece by piece inside each compiled call, every piece as
    the world tests it alone."""

    def __init__(self, world: Any, footprint: Footprint, cells: int | None = None) -> None:
        """`cells`: the grid's size, when a small grid should leave numba unloaded and run the
        readable references (navfw.grid.core_choice); None: compiled whenever numba is there."""
        from navfw.grid import compiled_search

        self.world = world
        self.footprint = footprint
        b = world.bounds
        self.bounds = (b.xmin, b.xmax, b.ymin, b.ymax)
        self.polygon = isinstance(footprint, (Polygon, NonConvexPolygon))
        self.kernel = compiled_search.load("collide_kernel", cells)
        if self.polygon:
            grid = world.layers.planning
            self.grid = grid
            self.step = motion_step(world, footprint)
            self.reach = footprint.bounding_radius
            lookup = certainly_free(grid, self.reach)
            self._free_cells = (~lookup).ravel().astype(np.uint8).tobytes()   # 0: certainly free
        else:
            grid = world.layers.planning
            self.grid = grid
            self.radius = float(footprint.radius)
            self.codes = verdict_codes(grid, self.radius).ravel()
            self._free_cells = self.codes.tobytes()      # 0 free, 1 blocked, 2 ask disc_hit
        self.flat = np.ascontiguousarray(grid.blocked.ravel())
        self.geo = (self.kernel.pack_geo(grid, b, *_packed_vertices(world, footprint))
                    if self.kernel is not None else None)
        self.pose_free = self._polygon_pose_free() if self.polygon else self._disc_pose_free()
        self.verdict = self._verdict()
        self.motion_free = self._motion_free()

    def exact_free(self, x: float, y: float, theta: float = 0.0) -> bool:
        """The exact pose test, for poses `verdict` leaves open (ASK)."""
        return self.pose_hit(x, y, theta) == -1

    def verdict_raster(self) -> tuple[np.ndarray, tuple[float, ...]]:
        """(codes, geo): `verdict`'s answer per cell as a flat uint8 array (0 free at every
        heading, 1 blocked, 2 ask the exact test) and its cells' (xmin, ymin, resolution, nx,
        ny, rounding eps added before flooring), for compiled callers (navfw.ompl.curve_kernel)."""
        g = self.grid
        codes = np.frombuffer(self._free_cells, dtype=np.uint8)    # a disc's are the codes
        codes = codes * 2 if self.polygon else codes.copy()
        return codes.astype(np.uint8), (g.xmin, g.ymin, g.resolution, g.nx, g.ny, 1e-9)

    def _verdict(self):
        """(x, y) -> 0 free at every heading, 1 blocked, 2 ask `exact_free` (the heading
        decides): lets an oriented checker skip reading the heading for most states."""
        bx0, bx1, by0, by1 = self.bounds
        cells, cell = self._free_cells, self._cell()

        if self.polygon:
            def verdict(x: float, y: float) -> int:
                if not (bx0 <= x <= bx1 and by0 <= y <= by1):
                    return 1
                return 2 if cells[cell(x, y)] else 0

            return verdict

        def verdict(x: float, y: float) -> int:       # the disc's raster holds the codes
            if not (bx0 <= x <= bx1 and by0 <= y <= by1):
                return 1
            return cells[cell(x, y)]

        return verdict

    # ------------------------------------------------------------------------ poses

    def _cell(self):
        """(x, y) -> flat index of the clamped cell (OccupancyGrid.clamped_cell_of)."""
        g = self.grid
        xmin, ymin, res, nx, ny = g.xmin, g.ymin, g.resolution, g.nx, g.ny
        floor = math.floor

        def cell(x: float, y: float) -> int:
            ix = floor((x - xmin) / res + 1e-9)
            iy = floor((y - ymin) / res + 1e-9)
            ix = 0 if ix < 0 else (nx - 1 if ix >= nx else ix)
            iy = 0 if iy < 0 else (ny - 1 if iy >= ny else iy)
            return iy * nx + ix

        return cell

    def _disc_pose_free(self):
        bx0, bx1, by0, by1 = self.bounds
        cells, cell = self._free_cells, self._cell()
        exact = self.pose_hit

        def pose_free(x: float, y: float, theta: float = 0.0) -> bool:
            if not (bx0 <= x <= bx1 and by0 <= y <= by1):
                return False
            code = cells[cell(x, y)]
            if code != 2:
                return not code
            return exact(x, y) == -1

        return pose_free

    def _polygon_pose_free(self):
        bx0, bx1, by0, by1 = self.bounds
        cells, cell = self._free_cells, self._cell()
        exact = self.pose_hit

        def pose_free(x: float, y: float, theta: float = 0.0) -> bool:
            if not (bx0 <= x <= bx1 and by0 <= y <= by1):
                return False
            if not cells[cell(x, y)]:
                return True
            return exact(x, y, theta) == -1

        return pose_free

    def pose_hit(self, x: float, y: float, theta: float | None = 0.0) -> int:
        """-1 free, OUTSIDE, or the flat index (iy * nx + ix) of a blocked cell the footprint hits."""
        bx0, bx1, by0, by1 = self.bounds
        if not (bx0 <= x <= bx1 and by0 <= y <= by1):
            return OUTSIDE
        if not self.polygon:
            if self.kernel is not None:
                return int(self.kernel.disc_hit(self.flat, self.geo, self.radius, x, y))
            hit = disc_hit(self.grid, x, y, self.radius)
            return -1 if hit is None else hit[1] * self.grid.nx + hit[0]
        if self.kernel is not None:
            return int(self.kernel.polygon_hit(self.flat, self.geo, x, y, theta or 0.0))
        return _reference_polygon_hit(self.grid, self.footprint, x, y, theta)

    # ---------------------------------------------------------------------- motions

    def _motion_free(self):
        kernel = self.kernel
        if kernel is None:
            def reference(ax, ay, at, bx, by, bt) -> bool:
                return self.motion_hit(ax, ay, at, bx, by, bt)[0] < 0.0
            return reference
        flat, geo = self.flat, self.geo
        if not self.polygon and self.radius <= 0.0:
            segment_free = kernel.segment_free

            def point_motion_free(ax: float, ay: float, at: float, bx: float, by: float,
                                  bt: float) -> bool:
                return segment_free(flat, geo, ax, ay, bx, by)

            return point_motion_free
        if not self.polygon:
            capsule_free, codes, radius = kernel.capsule_free, self.codes, self.radius

            def disc_motion_free(ax: float, ay: float, at: float, bx: float, by: float,
                                 bt: float) -> bool:
                return capsule_free(flat, codes, geo, radius, ax, ay, bx, by)

            return disc_motion_free
        motion, reach, step = kernel.polygon_motion_hit, self.reach, self.step

        def polygon_motion_free(ax: float, ay: float, at: float, bx: float, by: float,
                                bt: float) -> bool:
            return motion(flat, geo, reach, step, ax, ay, at, bx, by, bt, 3)[0] < 0.0

        return polygon_motion_free

    def motion_hit(self, ax: float, ay: float, at: float | None, bx: float, by: float,
                   bt: float | None) -> tuple[float, int]:
        """(t, code) of the first contact of the motion (code as pose_hit's), t < 0 when free.
        Headings may be None (a free heading), as in World.motion_contact."""
        bx0, bx1, by0, by1 = self.bounds
        if not self.polygon:
            for t, x, y in ((0.0, ax, ay), (1.0, bx, by)):
                if not (bx0 <= x <= bx1 and by0 <= y <= by1):
                    return t, OUTSIDE
            if self.kernel is not None:
                t, code = self.kernel.capsule_hit(self.flat, self.codes, self.geo, self.radius,
                                                  ax, ay, bx, by)
                return float(t), int(code)
            hit = first_capsule_hit(self.grid, (ax, ay), (bx, by), self.radius)
            t, ix, iy = (-1.0, 0, 0) if hit is None else hit
            return (float(t), -1) if t < 0 else (float(t), int(iy) * self.grid.nx + int(ix))
        headings = (at is not None) + 2 * (bt is not None)
        if self.kernel is not None:
            t, code = self.kernel.polygon_motion_hit(self.flat, self.geo, self.reach, self.step,
                                                     ax, ay, at or 0.0, bx, by, bt or 0.0,
                                                     headings)
            return float(t), int(code)
        from navfw.interfaces import sampled_motion_contact
        from navfw.pose import Pose
        contacts = [sampled_motion_contact(_ReferenceWorld(self), Pose(ax, ay, at),
                                           Pose(bx, by, bt), piece)
                    for piece in pieces_of(self.footprint)]        # each piece sampled alone
        contact = min((c for c in contacts if c is not None), key=lambda c: c.t, default=None)
        if contact is None:
            return -1.0, -1
        return float(contact.t), int(contact.obstacle)


    def path_hit(self, points: np.ndarray) -> tuple[int, int]:
        """A disc's driven path of (N, 2) points: (index of the first point outside the bounds
        (code OUTSIDE) or whose segment from the previous point collides (code: the cell's flat
        index)), (-1, -1) when free."""
        if self.kernel is not None:
            index, code = self.kernel.path_capsule_hit(self.flat, self.codes, self.geo,
                                                       self.radius, points)
            return int(index), int(code)
        for i, (x, y) in enumerate(points):
            if i == 0:
                code = self.pose_hit(x, y)
            else:
                code = self.motion_hit(points[i - 1][0], points[i - 1][1], None, x, y, None)[1]
            if code != -1:
                return i, code
        return -1, -1


def _reference_polygon_hit(grid: OccupancyGrid, footprint: Footprint, x: float, y: float,
                           theta: float | None) -> int:
    """The readable pose test: the flat index of a blocked cell the first piece that hits
    overlaps (navfw.grid.footprint_cells), or -1."""
    from navfw.grid.footprint_cells import first_polygon_hit

    for piece in pieces_of(footprint):
        hit = first_polygon_hit(grid, piece.at(x, y, theta))
        if hit is not None:
            return hit[1] * grid.nx + hit[0]
    return -1


class _ReferenceWorld:
    """The readable sampled motion check's view of a GridQueries: motion_resolution and a
    collision of one convex piece answering the flat cell index (as text) or None."""

    def __init__(self, queries: GridQueries) -> None:
        self.queries = queries
        self.motion_resolution = queries.world.motion_resolution

    def collision(self, pose: Any, footprint: Footprint) -> str | None:
        x, y = pose[0], pose[1]
        bx0, bx1, by0, by1 = self.queries.bounds
        if not (bx0 <= x <= bx1 and by0 <= y <= by1):
            return str(OUTSIDE)
        code = _reference_polygon_hit(self.queries.grid, footprint, x, y, pose.theta)
        return None if code == -1 else str(code)
