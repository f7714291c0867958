"""The FCL layer of continuous-collision worlds: FCL objects, broad phase and queries.

FCL (python-fcl) is imported when an index is first built, never at module import.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

from navfw.interrupts import import_held
from navfw.types import Point
from navfw.scene.shapes import Box, Circle, Polygon, Shape

#: The footprint FCL sees is this much larger than the query's, so FCL's own tolerance never
#: hides a contact; the exact 2-D check then decides at the true radius.
FCL_SLACK = 1e-7
_FOOT_HEIGHT = 1.0      # obstacles are taller (2.0) so no faces are coplanar
_OBSTACLE_HEIGHT = 2.0


class FclIndex:
    """FCL objects for a list of shapes, their broad-phase manager, and the queries on them."""

    def __init__(self, shapes: tuple[Shape, ...]) -> None:
        fcl = import_held("fcl")       # Cython module set-up: a Ctrl-C waits for its end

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

    def polygon_object(self, vertices: np.ndarray):
        """An FCL Convex prism (FCL_SLACK larger) of a placed convex footprint (world vertices)."""
        fcl = self._fcl
        v = np.asarray(vertices, dtype=float)
        centre = v.mean(axis=0)
        grown = centre + (v - centre) * (1.0 + FCL_SLACK / max(1e-12, float(
            np.hypot(*(v - centre).T).max())))
        return fcl.CollisionObject(*prism(fcl, grown, _FOOT_HEIGHT))

    def polygon_candidates(self, vertices: np.ndarray, margin: float) -> list[int]:
        """Obstacles FCL finds near a placed footprint: overlapping its Convex prism (margin 0)
        or the box around it grown by `margin`."""
        v = np.asarray(vertices, dtype=float)
        if margin <= 0.0:
            return sorted(set(self.overlapping(self.polygon_object(v))))
        return self.box_candidates(v.min(axis=0) - margin, v.max(axis=0) + margin)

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
        return prism(fcl, shape.points, h)
    raise TypeError(f"no FCL geometry for {type(shape).__name__}")


def prism(fcl: Any, points: np.ndarray, height: float) -> tuple[Any, Any]:
    """An FCL Convex: the CCW convex polygon `points` extruded to `height` about z = 0."""
    p = np.asarray(points, dtype=float)
    n = len(p)
    vertices = np.array([(x, y, -height / 2) for x, y in p] + [(x, y, height / 2) for x, y in p])
    faces = [n, *range(n - 1, -1, -1), n, *range(n, 2 * n)]
    for i in range(n):
        j = (i + 1) % n
        faces += [4, i, j, n + j, n + i]
    return fcl.Convex(vertices, n + 2, np.array(faces)), fcl.Transform()
