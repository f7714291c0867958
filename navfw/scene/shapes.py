"""Obstacle shapes in the plane (circles, boxes, convex polygons) and their exact 2-D geometry.

Every shape answers, exactly and vectorised with numpy: its signed distance at points
(negative inside), the first time a disc moving along a segment touches it, and the
distance from segments to it. FCL worlds use these to rasterise occupancy grids, to
refine FCL's time of contact and to check driven trajectories; tests use them as oracles.
No FCL here: this module is imported by `navfw list` through the world plugins.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

_EPS = 1e-12


@dataclass(frozen=True, eq=False)
class Shape:
    """Base of the obstacle shapes; `name` is what collision messages call it."""

    name: str = field(default="", kw_only=True)

    @property
    def kind(self) -> str:
        return type(self).__name__.lower()

    def bbox(self) -> tuple[float, float, float, float]:
        """(xmin, xmax, ymin, ymax) of the shape."""
        raise NotImplementedError

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """Distance from each (N, 2) point to the shape, negative inside; shape (N,)."""
        raise NotImplementedError

    def contact_time(self, a: tuple[float, float], b: tuple[float, float], radius: float) -> float | None:
        """First t in [0, 1] at which a disc of `radius` moving from a to b overlaps the shape.

        0 when it already overlaps at a; None when the whole motion is free. Touching without
        overlapping is free (the obstacle is met at distance exactly `radius`).
        """
        raise NotImplementedError

    def segment_distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Signed clearance of each segment a[i]-b[i]: its exact distance to the shape when they
        are disjoint, a negative value when it enters the shape's interior."""
        raise NotImplementedError

    def drawing(self) -> dict[str, Any]:
        """The shape as a WorldDrawing entry ({"shape": "circle" | "polygon", ...})."""
        raise NotImplementedError

    def curvature_radius(self) -> float:
        """Smallest radius of curvature of the boundary (0 for corners): used for grid margins."""
        return 0.0


@dataclass(frozen=True, eq=False)
class Circle(Shape):
    """A disc of `radius` centred at (cx, cy)."""

    cx: float
    cy: float
    radius: float

    def bbox(self) -> tuple[float, float, float, float]:
        r = self.radius
        return (self.cx - r, self.cx + r, self.cy - r, self.cy + r)

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        return np.hypot(p[:, 0] - self.cx, p[:, 1] - self.cy) - self.radius

    def contact_time(self, a, b, radius):
        return disc_circle_contact(a, b, (self.cx, self.cy), self.radius + radius)

    def segment_distance(self, a, b):
        return _segment_point_distance(a, b, np.array([self.cx, self.cy])) - self.radius

    def drawing(self) -> dict[str, Any]:
        return {"shape": "circle", "center": [self.cx, self.cy], "radius": self.radius}

    def curvature_radius(self) -> float:
        return self.radius


@dataclass(frozen=True, eq=False)
class Polygon(Shape):
    """A convex polygon; `points` is (N, 2), counter-clockwise (use `convex_polygon` to build)."""

    points: np.ndarray

    def __post_init__(self) -> None:
        self.points.setflags(write=False)

    @functools.cached_property
    def edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(edge vectors, unit outward normals, squared lengths)."""
        e = np.roll(self.points, -1, axis=0) - self.points
        length2 = np.sum(e * e, axis=1)
        n = np.column_stack((e[:, 1], -e[:, 0])) / np.sqrt(length2)[:, None]
        return e, n, length2

    def bbox(self) -> tuple[float, float, float, float]:
        p = self.points
        return (float(p[:, 0].min()), float(p[:, 0].max()), float(p[:, 1].min()), float(p[:, 1].max()))

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        e, n, length2 = self.edges
        rel = p[:, None, :] - self.points[None, :, :]                    # (N, M, 2)
        side = np.einsum("nmk,mk->nm", rel, n)                           # outward offsets
        t = np.clip(np.einsum("nmk,mk->nm", rel, e) / length2, 0.0, 1.0)
        closest = rel - t[..., None] * e[None, :, :]
        outside = np.sqrt(np.min(np.sum(closest * closest, axis=2), axis=1))
        inside = np.all(side <= 0.0, axis=1)
        return np.where(inside, np.max(side, axis=1), outside)

    def contact_time(self, a, b, radius):
        return disc_polygon_contact(a, b, self, radius)

    def segment_distance(self, a, b):
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        b = np.asarray(b, dtype=float).reshape(-1, 2)
        _, n, _ = self.edges
        # Clip each segment against the edges' half-planes (Cyrus-Beck) to find interior chords.
        sa = np.einsum("nmk,mk->nm", a[:, None, :] - self.points[None], n)
        sb = np.einsum("nmk,mk->nm", b[:, None, :] - self.points[None], n)
        ds = sb - sa
        with np.errstate(divide="ignore", invalid="ignore"):
            cut = -sa / ds
        enter = np.max(np.where(ds < 0, cut, 0.0), axis=1, initial=0.0)
        leave = np.min(np.where(ds > 0, cut, 1.0), axis=1, initial=1.0)
        parallel_out = np.any((ds == 0) & (sa >= 0), axis=1)
        chord = (enter < leave) & ~parallel_out
        inside = np.zeros(len(a))
        if chord.any():
            mid = a[chord] + ((enter + leave) / 2)[chord, None] * (b[chord] - a[chord])
            inside[chord] = np.minimum(self.signed_distance(mid), -1e-300)
        # Disjoint (or touching) segment and polygon: the distance is reached at an endpoint
        # of one of them.
        d = np.minimum(self.signed_distance(a), self.signed_distance(b))
        d = np.minimum(d, np.min(_segment_point_distance(a, b, self.points), axis=1))
        return np.where(chord, inside, np.maximum(d, 0.0))

    def drawing(self) -> dict[str, Any]:
        return {"shape": "polygon", "points": self.points.tolist()}


@dataclass(frozen=True, eq=False)
class Box(Polygon):
    """A rectangle of `size` (width along its x, height along its y) rotated by `angle` (rad)."""

    center: tuple[float, float] = (0.0, 0.0)
    size: tuple[float, float] = (1.0, 1.0)
    angle: float = 0.0


def box(center: tuple[float, float], size: tuple[float, float], angle: float = 0.0, *,
        name: str = "") -> Box:
    """A Box shape; its corners are computed once here."""
    w, h = size
    c, s = math.cos(angle), math.sin(angle)
    local = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
    corners = local @ np.array([[c, s], [-s, c]]) + np.asarray(center, dtype=float)
    return Box(corners, center=(float(center[0]), float(center[1])),
               size=(float(w), float(h)), angle=float(angle), name=name)


def convex_polygon(points: Any, *, name: str = "") -> Polygon:
    """A Polygon from vertices in either winding; ValueError if not strictly convex.

    Rejected: fewer than 3 points, repeated points, collinear consecutive points,
    zero area, reflex corners and self-intersecting (star-shaped) outlines.
    """
    p = np.array(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError("points must be a list of [x, y] pairs")
    if len(p) < 3:
        raise ValueError(f"a polygon needs at least 3 points, got {len(p)}")
    if not np.all(np.isfinite(p)):
        raise ValueError("points must be finite numbers")
    scale = max(float(np.ptp(p[:, 0])), float(np.ptp(p[:, 1])), 1e-300)
    e = np.roll(p, -1, axis=0) - p
    lengths = np.hypot(e[:, 0], e[:, 1])
    if np.any(lengths <= 1e-9 * scale):
        k = int(np.argmax(lengths <= 1e-9 * scale))
        raise ValueError(f"degenerate polygon: points {k} and {(k + 1) % len(p)} coincide")
    cross = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
    area = 0.5 * float(np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]))
    if abs(area) <= 1e-9 * scale * scale:
        spread = np.linalg.svd(p - p.mean(axis=0), compute_uv=False)
        if spread[-1] > 1e-9 * scale:        # the points span an area: a bow-tie outline
            raise ValueError("non-convex polygon: the outline crosses itself (its signed area "
                             "is zero, as in a bow-tie)")
        raise ValueError("degenerate polygon: zero area (all points on a line)")
    sign = 1.0 if area > 0 else -1.0
    tol = 1e-9 * scale * scale
    flat = np.nonzero(np.abs(cross) <= tol)[0]
    if len(flat):
        k = (int(flat[0]) + 1) % len(p)
        raise ValueError(f"degenerate polygon: point {k} lies on the line through its neighbours")
    reflex = np.nonzero(cross * sign < 0)[0]
    if len(reflex):
        k = (int(reflex[0]) + 1) % len(p)
        raise ValueError(f"non-convex polygon: the corner at point {k} turns the other way")
    turning = np.sum(np.arctan2(np.abs(cross), np.sum(e * np.roll(e, -1, axis=0), axis=1)))
    if turning > 2 * math.pi + 1e-6:
        raise ValueError("non-convex polygon: the outline crosses itself")
    if sign < 0:
        p = p[::-1].copy()
    return Polygon(p, name=name)


# ---------------------------------------------------------------------- exact contact times

def disc_circle_contact(a, b, c, reach: float) -> float | None:
    """First t in [0, 1] with |a + t(b - a) - c| < reach (a moving point against a disc)."""
    ax, ay = a[0] - c[0], a[1] - c[1]
    dx, dy = b[0] - a[0], b[1] - a[1]
    cc = ax * ax + ay * ay - reach * reach
    if cc < 0.0:
        return 0.0
    aa = dx * dx + dy * dy
    bb = ax * dx + ay * dy
    if aa <= _EPS or bb >= 0.0:
        return None
    disc = bb * bb - aa * cc
    if disc <= 0.0:
        return None
    # Numerically stable smaller root of aa t^2 + 2 bb t + cc = 0 (bb < 0).
    t = cc / (-bb + math.sqrt(disc))
    return t if t <= 1.0 else None


def disc_polygon_contact(a, b, poly: Polygon, radius: float) -> float | None:
    """First t in [0, 1] at which a disc of `radius` moving a -> b overlaps the convex polygon.

    The region the disc's centre must avoid is the polygon grown by `radius`: its boundary is
    made of the edges pushed out by `radius` and arcs of radius `radius` around the corners,
    each of which lies inside the region, so the first crossing of any of them is the answer.
    """
    a = (float(a[0]), float(a[1]))
    if float(poly.signed_distance(np.array([a]))[0]) < radius:
        return 0.0
    dx, dy = b[0] - a[0], b[1] - a[1]
    if dx * dx + dy * dy <= _EPS:
        return None
    e, n, length2 = poly.edges
    best = math.inf
    for (px, py), (ex, ey), (nx, ny) in zip(poly.points, e, n):
        # Edge pushed out by `radius`: q(s) = p + r n + s e, s in [0, 1].
        qx, qy = px + radius * nx - a[0], py + radius * ny - a[1]
        den = dx * ey - dy * ex
        if abs(den) > _EPS:
            t = (qx * ey - qy * ex) / den
            s = (qx * dy - qy * dx) / den
            if 0.0 <= t <= 1.0 and -1e-12 <= s <= 1.0 + 1e-12 and t < best:
                best = t
        if radius > 0.0:
            t = disc_circle_contact(a, b, (px, py), radius)
            if t is not None and t < best:
                best = t
    return best if best <= 1.0 else None


# ---------------------------------------------------------------------- vectorised helpers

def _segment_point_distance(a: np.ndarray, b: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(N, M) distances from segments a[i]-b[i] to points[j] (or (N,) for one point)."""
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    single = np.ndim(points) == 1
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    ab = (b - a)[:, None, :]
    ap = p[None, :, :] - a[:, None, :]
    denom = np.sum(ab * ab, axis=2)
    t = np.clip(np.sum(ap * ab, axis=2) / np.where(denom > 0, denom, 1.0), 0.0, 1.0)
    d = np.hypot(*(ap - t[..., None] * ab).transpose(2, 0, 1))
    return d[:, 0] if single else d
