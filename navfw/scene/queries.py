"""A scene (FCL) world's pose and motion queries for one footprint, in their fastest exact form.

What the sampling planners call per state and per motion (navfw.ompl.callbacks), and what
FclWorld's `collision` / `motion_contact` answer with. Exact, with the world's planning
inflation as a margin (a pose collides when its footprint comes within `inflation` of an
obstacle: the obstacle grown by a disc, rounded corners):

- a Python lookup of the reference point's cell in a verdict raster (certainly free: every
  obstacle further than the footprint's reach plus the cell's half-diagonal from the cell
  centre; for a disc also certainly blocked) answers most poses from a `bytes` object;
- the rest, and every motion, go to the compiled exact tests of navfw.scene.shape_kernel
  (bucket-grid broad phase; exact distances, separating axes and conservative advancement).

The `reference_*` functions are the readable references of those kernels, built on the
shapes' own numpy geometry (navfw/scene/shapes.py, contact.py); NAVFW_PURE_PYTHON=1 or no
numba uses them.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from navfw.footprint import Footprint, NonConvexPolygon, Polygon as FootprintPolygon, pieces_of
from navfw.pose import Pose
from navfw.scene.contact import CONTACT, footprint_gap, leaves_bounds, polygon_motion_contact
from navfw.scene.shapes import Circle, Polygon, Shape

#: pose_hit / motion_hit code for the reference point outside the world's bounds.
OUTSIDE = -2
_EPS = 1e-9
FREE, BLOCKED, ASK = 0, 1, 2


# ------------------------------------------------------------------- readable references

def reference_disc_hit(shapes: Sequence[Shape], x: float, y: float, r: float) -> int:
    """The lowest-numbered shape within distance < r of (x, y), or -1."""
    p = np.array([[x, y]])
    for i, shape in enumerate(shapes):
        if float(shape.signed_distance(p)[0]) < r:
            return i
    return -1


def reference_disc_contact(shapes: Sequence[Shape], a: tuple[float, float],
                           b: tuple[float, float], r: float) -> tuple[float, int]:
    """(first t a disc of radius r moving a -> b overlaps a shape, the shape) or (-1, -1)."""
    best = (-1.0, -1)
    for i, shape in enumerate(shapes):
        t = shape.contact_time(a, b, r)
        if t is not None and (best[1] < 0 or t < best[0]):
            best = (float(t), i)
    return best


def reference_polygon_hit(shapes: Sequence[Shape], vertices: np.ndarray, margin: float) -> int:
    """The lowest-numbered shape the placed footprint comes within `margin` of, or -1."""
    for i, shape in enumerate(shapes):
        if footprint_gap(vertices, shape) < margin - CONTACT:
            return i
    return -1


def reference_polygon_contact(shapes: Sequence[Shape], a: Pose, b: Pose,
                              footprint: FootprintPolygon, margin: float) -> tuple[float, int]:
    """(first t the moving footprint comes within `margin` of a shape, the shape) or (-1, -1)."""
    best = (-1.0, -1)
    for i, shape in enumerate(shapes):
        t = polygon_motion_contact(a, b, footprint, shape, margin)
        if t is not None and (best[1] < 0 or t < best[0]):
            best = (float(t), i)
    return best


# ------------------------------------------------------------------------- the index

def pack_index(shapes: Sequence[Shape], bounds: Any,
               footprint: FootprintPolygon | NonConvexPolygon | None = None
               ) -> tuple[np.ndarray, np.ndarray]:
    """(F, I): the shapes, a bucket grid over `bounds` and the footprint's robot-frame vertices
    (a non-convex one's convex pieces), packed as navfw.scene.shape_kernel reads them."""
    S = len(shapes)
    circ = np.zeros((S, 3))
    span = np.zeros((S, 3), dtype=np.int64)
    box = np.zeros((S, 4))
    pts, nrm = [], []
    rows = 0
    for i, shape in enumerate(shapes):
        box[i] = shape.bbox()
        if isinstance(shape, Circle):
            circ[i] = (shape.cx, shape.cy, shape.radius)
            span[i] = (0, 0, 0)
        elif isinstance(shape, Polygon):
            _, n, _ = shape.edges
            span[i] = (1, rows, len(shape.points))
            pts.append(np.asarray(shape.points, dtype=float))
            nrm.append(n)
            rows += len(shape.points)
        else:
            raise TypeError(f"no compiled geometry for {type(shape).__name__}")
    pts_a = np.concatenate(pts) if pts else np.zeros((0, 2))
    nrm_a = np.concatenate(nrm) if nrm else np.zeros((0, 2))
    width, height = max(bounds.xmax - bounds.xmin, 1e-9), max(bounds.ymax - bounds.ymin, 1e-9)
    size = max(math.sqrt(width * height / max(4 * S, 1)), max(width, height) / 1024, 1e-6)
    nx, ny = max(1, int(math.ceil(width / size))), max(1, int(math.ceil(height / size)))
    lists: list[list[int]] = [[] for _ in range(nx * ny)]

    def bucket(v: float, lo: float, n: int) -> int:
        return min(max(int(math.floor((v - lo) / size)), 0), n - 1)

    for i in range(S):
        x0, x1 = bucket(box[i, 0], bounds.xmin, nx), bucket(box[i, 1], bounds.xmin, nx)
        y0, y1 = bucket(box[i, 2], bounds.ymin, ny), bucket(box[i, 3], bounds.ymin, ny)
        for by in range(y0, y1 + 1):
            for bx in range(x0, x1 + 1):
                lists[by * nx + bx].append(i)
    start = np.zeros(nx * ny + 1, dtype=np.int64)
    start[1:] = np.cumsum([len(b) for b in lists])
    items = np.array([i for b in lists for i in b], dtype=np.int64)
    pieces = () if footprint is None else pieces_of(footprint)
    local = np.concatenate([p.array for p in pieces]) if pieces else np.zeros((0, 2))
    rows = np.cumsum([0] + [len(p.vertices) for p in pieces], dtype=np.int64)
    grid = [bounds.xmin, bounds.ymin, size, nx, ny, bounds.xmin, bounds.xmax, bounds.ymin,
            bounds.ymax]
    F = np.concatenate((np.array(grid, dtype=float), circ.ravel(), box.ravel(), pts_a.ravel(),
                        nrm_a.ravel(), local.ravel()))
    I = np.concatenate((np.array([S, len(pts_a), nx * ny, len(local)], dtype=np.int64),
                        span.ravel(), start, items, rows))
    return np.ascontiguousarray(F), np.ascontiguousarray(I)


def verdict_raster(shapes: Sequence[Shape], bounds: Any, resolution: float, reach: float,
                   disc: bool) -> tuple[np.ndarray, Any]:
    """(ny, nx) uint8 FREE / BLOCKED / ASK per cell of `resolution` over `bounds`: FREE when
    every shape is at least `reach` + the half-diagonal from the cell centre (no footprint
    within `reach` of a point of the cell touches one); BLOCKED (discs, reach = the disc's
    radius with the margin) when a shape is closer than `reach` - half-diagonal; else ASK."""
    nx = max(1, int(math.ceil((bounds.xmax - bounds.xmin) / resolution - 1e-9)))
    ny = max(1, int(math.ceil((bounds.ymax - bounds.ymin) / resolution - 1e-9)))
    half = resolution * math.sqrt(0.5)
    free_at = reach + half + _EPS
    nearest = np.full((ny, nx), np.inf)
    xs = bounds.xmin + (np.arange(nx) + 0.5) * resolution
    ys = bounds.ymin + (np.arange(ny) + 0.5) * resolution
    for shape in shapes:
        x0, x1, y0, y1 = shape.bbox()
        i0 = max(0, int(math.floor((x0 - free_at - bounds.xmin) / resolution - 0.5)))
        i1 = min(nx, int(math.ceil((x1 + free_at - bounds.xmin) / resolution - 0.5)) + 1)
        j0 = max(0, int(math.floor((y0 - free_at - bounds.ymin) / resolution - 0.5)))
        j1 = min(ny, int(math.ceil((y1 + free_at - bounds.ymin) / resolution - 0.5)) + 1)
        if i0 >= i1 or j0 >= j1:
            continue
        gx, gy = np.meshgrid(xs[i0:i1], ys[j0:j1])
        sd = shape.signed_distance(np.column_stack((gx.ravel(), gy.ravel()))).reshape(gx.shape)
        np.minimum(nearest[j0:j1, i0:i1], sd, out=nearest[j0:j1, i0:i1])
    out = np.full((ny, nx), ASK, dtype=np.uint8)
    out[nearest >= free_at] = FREE
    if disc:
        out[nearest < reach - half - _EPS] = BLOCKED
    return out, (bounds.xmin, bounds.ymin, resolution, nx, ny)


class SceneQueries:
    """Pose and motion queries of one footprint on an FclWorld (see the module docstring); a
    non-convex footprint is tested piece by piece inside each compiled call."""

    def __init__(self, world: Any, footprint: Footprint) -> None:
        from navfw.grid import compiled_search

        self.world = world
        self.footprint = footprint
        self.shapes = tuple(world.obstacles)
        b = world.bounds
        self.bounds = (b.xmin, b.xmax, b.ymin, b.ymax)
        self.margin = float(world.planning_inflation)
        self.polygon = isinstance(footprint, (FootprintPolygon, NonConvexPolygon))
        if self.polygon:
            self.reach = footprint.bounding_radius
            self.radius = 0.0
        else:
            self.radius = footprint.radius + self.margin     # the disc planning checks
            self.reach = self.radius
        self.kernel = compiled_search.load("navfw.scene.shape_kernel")
        if self.kernel is not None:
            self.F, self.I = pack_index(self.shapes, b, footprint if self.polygon else None)
        raster, self.raster_geo = verdict_raster(
            self.shapes, b, float(world.default_resolution),
            self.reach + (self.margin if self.polygon else 0.0), disc=not self.polygon)
        self._verdict = raster.ravel().tobytes()
        self.pose_free = self._pose_free()
        self.verdict = self._verdict_of()
        self.motion_free = self._motion_free()

    def pose_test_arrays(self) -> tuple[np.ndarray, np.ndarray, float] | None:
        """(F, I, margin): this polygon footprint's exact pose test in packed form, for compiled
        callers (navfw.se2's grid planners): free when the reference point is inside F[5:9]
        (xmin, xmax, ymin, ymax) and shape_kernel.polygon_hit(F, I, x, y, theta, margin) is -1,
        as `pose_free` answers; None for a disc or without the compiled kernels."""
        if not self.polygon or self.kernel is None:
            return None
        return self.F, self.I, self.margin

    def exact_free(self, x: float, y: float, theta: float = 0.0) -> bool:
        """The exact pose test, for poses `verdict` leaves open (ASK)."""
        return self.pose_hit(x, y, theta) == -1

    def verdict_raster(self) -> tuple[np.ndarray, tuple[float, ...]]:
        """(codes, geo): `verdict`'s FREE / BLOCKED / ASK per cell as a flat uint8 array and its
        cells' (xmin, ymin, resolution, nx, ny, rounding eps 0), for compiled callers
        (navfw.ompl.curve_kernel; the exact test is shape_kernel's on F, I)."""
        return np.frombuffer(self._verdict, dtype=np.uint8).copy(), (*self.raster_geo, 0.0)

    def _verdict_of(self):
        """(x, y) -> FREE at every heading, BLOCKED, or ASK `exact_free` (the heading decides)."""
        bx0, bx1, by0, by1 = self.bounds
        xmin, ymin, res, nx, ny = self.raster_geo
        verdict, floor = self._verdict, math.floor

        def verdict_at(x: float, y: float) -> int:
            if not (bx0 <= x <= bx1 and by0 <= y <= by1):
                return BLOCKED
            ix = floor((x - xmin) / res)
            iy = floor((y - ymin) / res)
            ix = 0 if ix < 0 else (nx - 1 if ix >= nx else ix)
            iy = 0 if iy < 0 else (ny - 1 if iy >= ny else iy)
            return verdict[iy * nx + ix]

        return verdict_at

    def _pose_free(self):
        bx0, bx1, by0, by1 = self.bounds
        xmin, ymin, res, nx, ny = self.raster_geo
        verdict, exact, floor = self._verdict, self._exact_pose, math.floor

        def pose_free(x: float, y: float, theta: float = 0.0) -> bool:
            if not (bx0 <= x <= bx1 and by0 <= y <= by1):
                return False
            ix = floor((x - xmin) / res)
            iy = floor((y - ymin) / res)
            ix = 0 if ix < 0 else (nx - 1 if ix >= nx else ix)
            iy = 0 if iy < 0 else (ny - 1 if iy >= ny else iy)
            v = verdict[iy * nx + ix]
            if v == ASK:
                return exact(x, y, theta) == -1
            return v == FREE

        return pose_free

    def _exact_pose(self, x: float, y: float, theta: float | None) -> int:
        k = self.kernel
        if self.polygon:
            if k is not None:
                return int(k.polygon_hit(self.F, self.I, x, y, theta or 0.0, self.margin))
            return next((hit for hit in (reference_polygon_hit(self.shapes, p.at(x, y, theta),
                                                               self.margin)
                                         for p in pieces_of(self.footprint)) if hit >= 0), -1)
        if k is not None:
            return int(k.disc_hit(self.F, self.I, x, y, self.radius))
        return reference_disc_hit(self.shapes, x, y, self.radius)

    def pose_hit(self, x: float, y: float, theta: float | None = 0.0) -> int:
        """-1 free, OUTSIDE, or the lowest-numbered obstacle the footprint comes too close to."""
        bx0, bx1, by0, by1 = self.bounds
        if not (bx0 <= x <= bx1 and by0 <= y <= by1):
            return OUTSIDE
        return self._exact_pose(x, y, theta)

    def _motion_free(self):
        bx0, bx1, by0, by1 = self.bounds
        k = self.kernel
        if k is None:
            def reference(ax, ay, at, bx, by, bt) -> bool:
                return self.motion_hit(ax, ay, at, bx, by, bt)[0] < 0.0
            return reference
        F, I = self.F, self.I
        if not self.polygon:
            contact, r = k.disc_contact, self.radius

            def disc_motion_free(ax: float, ay: float, at: float, bx: float, by: float,
                                 bt: float) -> bool:
                return (bx0 <= ax <= bx1 and by0 <= ay <= by1 and bx0 <= bx <= bx1
                        and by0 <= by <= by1 and contact(F, I, ax, ay, bx, by, r)[1] < 0)

            return disc_motion_free
        pcontact, reach, margin = k.polygon_contact, self.reach, self.margin

        def polygon_motion_free(ax: float, ay: float, at: float, bx: float, by: float,
                                bt: float) -> bool:
            return (bx0 <= ax <= bx1 and by0 <= ay <= by1 and bx0 <= bx <= bx1
                    and by0 <= by <= by1
                    and pcontact(F, I, reach, ax, ay, at, bx, by, bt, margin)[1] < 0)

        return polygon_motion_free

    def motion_hit(self, ax: float, ay: float, at: float | None, bx: float, by: float,
                   bt: float | None) -> tuple[float, int]:
        """(t, code) of the first contact of the straight motion (code as pose_hit's; the
        reference point leaving the bounds is OUTSIDE at the time it leaves), t < 0 when free."""

        t_out = leaves_bounds(self.world.bounds, (ax, ay), (bx, by))
        k = self.kernel
        if self.polygon:
            ta = at if at is not None else (bt or 0.0)
            tb = bt if bt is not None else ta
            if k is not None:
                t, s = k.polygon_contact(self.F, self.I, self.reach, ax, ay, ta, bx, by, tb,
                                         self.margin)
            else:
                t, s = min((reference_polygon_contact(self.shapes, Pose(ax, ay, at),
                                                      Pose(bx, by, bt), p, self.margin)
                            for p in pieces_of(self.footprint)),
                           key=lambda c: (c[1] < 0, c[0], c[1]))
        elif k is not None:
            t, s = k.disc_contact(self.F, self.I, ax, ay, bx, by, self.radius)
        else:
            t, s = reference_disc_contact(self.shapes, (ax, ay), (bx, by), self.radius)
        if s >= 0 and (t_out is None or t <= t_out):
            return float(t), int(s)
        if t_out is not None:
            return float(t_out), OUTSIDE
        return -1.0, -1
