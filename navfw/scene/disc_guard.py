"""Discs a grid's cells do not cover, checked beside the grid: hw0's landmarks on its coarse grid.

On hw0's 1.0 m grid (no inflation) a landmark's physical disc can poke out of its cell (landmark
13 by 2 cm). The cells stay what grid planners search (the homework's map); `DiscGuard` makes
the world's pose and motion queries also refuse the discs, so that sampling planners, which
plan on those queries, plan for the same true obstacles the plan check and the drive see.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

from navfw.footprint import Disc, Footprint, pieces_of
from navfw.occupancy import OccupancyGrid
from navfw.pose import Pose
from navfw.scene.contact import footprint_gap, polygon_motion_contact
from navfw.scene.shapes import Circle


def discs_outside_cells(grid: OccupancyGrid, centers: np.ndarray, radius: float) -> np.ndarray:
    """The indices of the discs (centres, one radius) not inside the blocked cells of `grid`
    (conservatively: every cell their bounding square meets must be blocked)."""
    out = []
    for k, (x, y) in enumerate(np.asarray(centers, dtype=float).reshape(-1, 2)):
        lo = grid.cells_of(np.array([[x - radius, y - radius]]))[0]
        hi = grid.cells_of(np.array([[x + radius, y + radius]]))[0]
        inside = (lo >= 0).all() and hi[0] < grid.nx and hi[1] < grid.ny
        if not inside or not grid.blocked[lo[1]:hi[1] + 1, lo[0]:hi[0] + 1].all():
            out.append(k)
    return np.asarray(out, dtype=np.int64)


class DiscGuard:
    """Exact pose and motion tests of a footprint against a few discs (circles)."""

    def __init__(self, centers: np.ndarray, radius: float, names: tuple[str, ...]) -> None:
        self.centers = np.asarray(centers, dtype=float).reshape(-1, 2)
        self.radius = float(radius)
        self.names = names
        self.circles = tuple(Circle(float(x), float(y), self.radius) for x, y in self.centers)

    def __bool__(self) -> bool:
        return len(self.centers) > 0

    def packed(self) -> np.ndarray:
        """The discs as one flat float64 array of (cx, cy, radius) rows, for compiled callers
        (navfw.ompl.curve_kernel tests them as pose_hit does)."""
        rows = np.column_stack((self.centers, np.full(len(self.centers), self.radius)))
        return np.ascontiguousarray(rows.ravel(), dtype=np.float64)

    def pose_hit(self, pose: Pose, footprint: Footprint) -> str | None:
        """The name of the first disc the footprint at `pose` overlaps (touching is free)."""
        k = self.pose_test(footprint)(float(pose[0]), float(pose[1]), pose.theta)
        return None if k < 0 else self.names[k]

    def near_test(self, footprint: Footprint) -> Callable[[float, float], bool]:
        """(x, y) -> whether a disc lies within reach of the footprint at (x, y), any heading
        (a few discs: a Python loop is cheaper than numpy's per-call overhead)."""
        reach = self.radius + footprint.bounding_radius
        xy = tuple((float(cx), float(cy)) for cx, cy in self.centers)
        hypot = math.hypot

        def near(x: float, y: float) -> bool:
            return any(hypot(cx - x, cy - y) < reach for cx, cy in xy)

        return near

    def pose_test(self, footprint: Footprint) -> Callable[[float, float, float | None], int]:
        """(x, y, theta) -> the index of the first disc the footprint overlaps, or -1: pose_hit
        for one footprint, its reach worked out once."""
        reach = self.radius + footprint.bounding_radius
        xy = tuple((float(cx), float(cy)) for cx, cy in self.centers)
        pieces, circles, hypot = pieces_of(footprint), self.circles, math.hypot
        disc = isinstance(footprint, Disc)

        def test(x: float, y: float, theta: float | None) -> int:
            near = [k for k, (cx, cy) in enumerate(xy) if hypot(cx - x, cy - y) < reach]
            if not near:
                return -1                  # the common case: no disc within reach
            if disc:
                return near[0]
            for piece in pieces:           # a non-convex footprint piece by piece
                vertices = piece.at(x, y, theta)
                for k in near:
                    if footprint_gap(vertices, circles[k]) < 0.0:
                        return k
            return -1

        return test

    def motion_hit(self, a: Pose, b: Pose, footprint: Footprint) -> tuple[float, str] | None:
        """(t, name) of the first disc the footprint moving straight a -> b enters, or None."""
        a0, b0 = np.array([a[0], a[1]], dtype=float), np.array([b[0], b[1]], dtype=float)
        d = b0 - a0
        rel = self.centers - a0
        along = np.clip(rel @ d / max(float(d @ d), 1e-300), 0.0, 1.0)
        gap = np.hypot(*(rel - along[:, None] * d).T)
        near = np.nonzero(gap < self.radius + footprint.bounding_radius)[0]
        best = None
        for k in near:
            if isinstance(footprint, Disc):
                t = _disc_entry(a0, d, self.centers[k], self.radius + footprint.radius)
            else:
                t = min((t for t in (polygon_motion_contact(Pose.of(a), Pose.of(b), piece,
                                                            self.circles[k])
                                     for piece in pieces_of(footprint)) if t is not None),
                        default=None)
            if t is not None and (best is None or t < best[0]):
                best = (float(t), self.names[int(k)])
        return best


def _disc_entry(a: np.ndarray, d: np.ndarray, c: np.ndarray, reach: float) -> float | None:
    """First t in [0, 1] with |a + t d - c| < reach, or None (a graze counts as free)."""
    f = a - c
    A, B, C = float(d @ d), 2.0 * float(f @ d), float(f @ f) - reach * reach
    if C < 0.0:
        return 0.0
    if A <= 0.0:
        return None
    disc = B * B - 4.0 * A * C
    if disc <= 0.0:
        return None
    t = (-B - math.sqrt(disc)) / (2.0 * A)
    return t if 0.0 <= t <= 1.0 else None


class GuardedQueries:
    """A world's compiled queries for one footprint with a DiscGuard's discs refused too:
    pose_free, motion_free, and the oriented checkers' verdict / exact_free pair (a position
    with a disc within reach is never "free at every heading"); the compiled queries' other
    attributes (pose_hit, motion_hit, grid, ...) are the inner ones."""

    def __init__(self, inner: Any, guard: DiscGuard, footprint: Footprint) -> None:
        self.inner = inner
        self.guard = guard
        inner_pose, inner_motion = inner.pose_free, inner.motion_free
        disc_at, near = guard.pose_test(footprint), guard.near_test(footprint)

        def pose_free(x: float, y: float, theta: float | None = None) -> bool:
            return inner_pose(x, y, theta) and disc_at(x, y, theta) < 0

        def motion_free(ax: float, ay: float, at: float | None, bx: float, by: float,
                        bt: float | None) -> bool:
            return inner_motion(ax, ay, at, bx, by, bt) and \
                guard.motion_hit(Pose(ax, ay, at), Pose(bx, by, bt), footprint) is None

        self.pose_free = pose_free
        self.motion_free = motion_free
        inner_verdict = getattr(inner, "verdict", None)
        if inner_verdict is not None:
            inner_exact = inner.exact_free

            def verdict(x: float, y: float) -> int:
                v = inner_verdict(x, y)
                return 2 if v == 0 and near(x, y) else v

            def exact_free(x: float, y: float, theta: float = 0.0) -> bool:
                return inner_exact(x, y, theta) and disc_at(x, y, theta) < 0

            self.verdict = verdict
            self.exact_free = exact_free

    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)
