"""Robot footprints as values: a `Disc`, a convex `Polygon` or a `NonConvexPolygon` (an L, a
U, a car with mirrors: the union of its exact convex pieces) in the robot's own frame.

Worlds receive the footprint with every collision and motion query; a polygon is placed at a
pose by rotating it by the pose's heading (a free heading counts as 0 for the shape). Worlds
see a non-convex footprint piece by piece (navfw.compat splits it before a world's own query).
The text form (`robot.footprint=...`) is `disc:R`, `box:LxW` (centred, length along x),
`polygon:x1,y1;x2,y2;...` (counter-clockwise or clockwise, simple, non-zero area; convex or
not) or `svg:FILE.svg[@SCALE]` (one filled shape drawn in an SVG, see `svg_footprint`).
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from typing import Any, Sequence, Union

import numpy as np

from navfw import errors


@dataclass(frozen=True)
class Disc:
    """A disc of `radius` metres centred on the robot's reference point."""

    radius: float = 0.0

    def __post_init__(self) -> None:
        r = float(self.radius)
        if not math.isfinite(r) or r < 0.0:
            raise errors.BadInput(f"a disc footprint needs a finite radius >= 0, got {self.radius}")
        object.__setattr__(self, "radius", r)

    @property
    def bounding_radius(self) -> float:
        """The radius of the smallest disc about the reference point that contains the footprint."""
        return self.radius

    @property
    def inscribed_radius(self) -> float:
        """The radius of the largest disc about the reference point inside the footprint."""
        return self.radius

    @property
    def smallest_dimension(self) -> float:
        """The footprint's smallest width (a diameter for a disc)."""
        return 2.0 * self.radius

    def describe(self) -> str:
        return f"disc:{self.radius:g}"


class _Vertices:
    """What polygon footprints share: their vertices as an array, placed at a pose, and reach."""

    vertices: tuple[tuple[float, float], ...]

    @property
    def array(self) -> np.ndarray:
        """The (K, 2) vertices (a non-convex polygon's outline) in the robot frame."""
        return np.asarray(self.vertices, dtype=float)

    def at(self, x: float, y: float, theta: float | None) -> np.ndarray:
        """The (K, 2) vertices in the world frame at pose (x, y, theta) (None counts as 0)."""
        c, s = (1.0, 0.0) if not theta else (math.cos(theta), math.sin(theta))
        v = self.array
        return np.column_stack((x + c * v[:, 0] - s * v[:, 1], y + s * v[:, 0] + c * v[:, 1]))

    @property
    def bounding_radius(self) -> float:
        """The radius of the smallest disc about the reference point that contains the footprint."""
        return float(max(math.hypot(x, y) for x, y in self.vertices))


@dataclass(frozen=True)
class Polygon(_Vertices):
    """A convex polygon, vertices in the robot frame (x forward), stored counter-clockwise."""

    vertices: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        pts = tuple((float(x), float(y)) for x, y in self.vertices)
        if len(pts) < 3:
            raise errors.BadInput(f"a polygon footprint needs at least 3 vertices, got {len(pts)}")
        if not all(math.isfinite(c) for p in pts for c in p):
            raise errors.BadInput("a polygon footprint's vertices must be finite numbers")
        area = _signed_area(pts)
        if abs(area) <= 1e-12 and len(set(pts)) >= 3 and not _collinear(pts):
            raise errors.BadInput(f"a polygon footprint must not cross itself: {_fmt(pts)}")
        if abs(area) <= 1e-12:
            raise errors.BadInput(f"a polygon footprint must have a non-zero area: {_fmt(pts)}")
        if area < 0:
            pts = pts[::-1]
        if not _is_convex_ccw(pts):
            raise errors.BadInput("a polygon footprint must be convex and not self-crossing: "
                                  f"{_fmt(pts)}")
        object.__setattr__(self, "vertices", pts)

    @classmethod
    def box(cls, length: float, width: float, center_x: float = 0.0) -> "Polygon":
        """A `length` (along x) by `width` rectangle centred at (center_x, 0)."""
        if not (math.isfinite(length) and math.isfinite(width)) or length <= 0 or width <= 0:
            raise errors.BadInput(f"a box footprint needs a length and width > 0, got {length}x{width}")
        hl, hw = length / 2.0, width / 2.0
        return cls(((center_x - hl, -hw), (center_x + hl, -hw), (center_x + hl, hw),
                    (center_x - hl, hw)))

    @property
    def inscribed_radius(self) -> float:
        """Distance from the reference point to the nearest edge (0 when it lies outside)."""
        pts = self.vertices
        best = math.inf
        for (x1, y1), (x2, y2) in zip(pts, pts[1:] + pts[:1]):
            ex, ey = x2 - x1, y2 - y1
            # Signed distance of the origin to the edge's line, positive inside (CCW polygon).
            best = min(best, (ex * (0 - y1) - ey * (0 - x1)) / math.hypot(ex, ey))
        return max(0.0, best)

    @property
    def smallest_dimension(self) -> float:
        """The minimum width over all directions (rotating calipers over the edge normals)."""
        v = self.array
        best = math.inf
        for i in range(len(v)):
            e = v[(i + 1) % len(v)] - v[i]
            n = np.array([-e[1], e[0]]) / math.hypot(*e)
            proj = v @ n
            best = min(best, float(proj.max() - proj.min()))
        return best

    def describe(self) -> str:
        """The text form: `box:LxW` for a rectangle centred on the robot, else `polygon:...`."""
        (x0, y0), (x1, _), (_, y2) = self.vertices[0], self.vertices[1], self.vertices[2]
        if len(self.vertices) == 4 and x0 == -x1 and y0 == -y2:
            length, width = x1 - x0, y2 - y0
            if self == Polygon.box(length, width):
                return f"box:{length:g}x{width:g}"
        return "polygon:" + ";".join(f"{x:g},{y:g}" for x, y in self.vertices)


@dataclass(frozen=True)
class NonConvexPolygon(_Vertices):
    """A simple polygon with a reflex corner, vertices in the robot frame (x forward), stored
    counter-clockwise; every query checks it as `pieces`, convex Polygons whose union is
    exactly the outline (never its hull). Holes are not supported."""

    vertices: tuple[tuple[float, float], ...]
    pieces: tuple[Polygon, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        from navfw.scene.decompose import DecompositionError, check_rings, clean_ring, convex_pieces

        pts = tuple((float(x), float(y)) for x, y in self.vertices)
        if len(pts) < 3 or not all(math.isfinite(c) for p in pts for c in p):
            raise errors.BadInput(f"a polygon footprint needs at least 3 finite vertices: {_fmt(pts)}")
        ring = np.asarray(pts, dtype=float)
        size = max(float(np.ptp(ring[:, 0])), float(np.ptp(ring[:, 1])), 1e-300)
        ring = clean_ring(ring, 1e-9 * size)
        try:
            if len(ring) >= 3:
                check_rings([ring])
        except DecompositionError as exc:
            raise errors.BadInput(f"a polygon footprint must not cross or touch itself ({exc}): "
                                  f"{_fmt(pts)}") from None
        if len(ring) < 3 or abs(_signed_area(ring.tolist())) <= 1e-12 * size * size:
            raise errors.BadInput(f"a polygon footprint must have a non-zero area: {_fmt(pts)}")
        if _signed_area(ring.tolist()) < 0:
            ring = ring[::-1]
        pts = tuple((float(x), float(y)) for x, y in ring)
        if _is_convex_ccw(pts):
            raise errors.BadInput(f"the polygon footprint {_fmt(pts)} is convex: use Polygon "
                                  "(polygon_footprint picks the right one)")
        object.__setattr__(self, "vertices", pts)
        object.__setattr__(self, "pieces", tuple(Polygon(tuple(map(tuple, piece)))
                                                 for piece in convex_pieces(ring)))

    @property
    def inscribed_radius(self) -> float:
        """Distance from the reference point to the outline (0 when it lies outside)."""
        from navfw.scene.decompose import inside_ring

        if not inside_ring(np.zeros(2), self.array):
            return 0.0
        v = self.array
        e = np.roll(v, -1, axis=0) - v
        t = np.clip(-(v * e).sum(axis=1) / (e * e).sum(axis=1), 0.0, 1.0)
        return float(np.hypot(*(v + t[:, None] * e).T).min())

    @property
    def smallest_dimension(self) -> float:
        """The smallest width of any piece (bounds the sampled checks' step, so no thin arm of
        the outline can step over a thin obstacle)."""
        return min(piece.smallest_dimension for piece in self.pieces)

    def describe(self) -> str:
        return "polygon:" + ";".join(f"{x:g},{y:g}" for x, y in self.vertices)


def polygon_footprint(vertices: Sequence[Sequence[float]]) -> "Polygon | NonConvexPolygon":
    """A Polygon when the vertices are convex, else a NonConvexPolygon (BadInput when they
    cross themselves or enclose no area)."""
    pts = tuple((float(x), float(y)) for x, y in vertices)
    try:
        return Polygon(pts)
    except errors.BadInput:
        if len(pts) < 3:
            raise
    return NonConvexPolygon(pts)


Footprint = Union[Disc, Polygon, NonConvexPolygon]

#: Every footprint type (what world queries accept as a footprint).
FOOTPRINT_TYPES = (Disc, Polygon, NonConvexPolygon)


def pieces_of(footprint: "Footprint") -> tuple["Disc | Polygon", ...]:
    """The convex parts a world checks for `footprint`: a NonConvexPolygon's pieces, else itself."""
    return footprint.pieces if isinstance(footprint, NonConvexPolygon) else (footprint,)


def as_footprint(value: "Footprint | float | int") -> Footprint:
    """A footprint from a footprint or a navfw 0.1 radius (a number means a disc)."""
    if isinstance(value, FOOTPRINT_TYPES):
        return value
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return Disc(float(value))
    raise errors.BadInput(f"a footprint is a Disc, a Polygon, a NonConvexPolygon or a radius, got {value!r}")


def parse_footprint(text: str) -> Footprint:
    """`disc:R`, `box:LxW`, `polygon:x,y;x,y;...` or `svg:F.svg[@S]` (see the module docstring)."""
    kind, sep, spec = text.strip().partition(":")
    kind = kind.strip().lower()
    try:
        if sep and kind == "disc":
            return Disc(float(spec))
        if sep and kind == "box":
            length, _, width = spec.lower().partition("x")
            return Polygon.box(float(length), float(width))
        if sep and kind == "polygon":
            pts = [tuple(float(c) for c in p.split(",")) for p in spec.split(";") if p.strip()]
            if any(len(p) != 2 for p in pts):
                raise ValueError("each vertex is x,y")
            return polygon_footprint(pts)
        if sep and kind == "svg":
            path, at, scale = spec.strip().rpartition("@") if "@" in spec else (spec.strip(), "", "1")
            return _text_form("svg")(path, float(scale))
    except ValueError as exc:
        raise errors.BadInput(f"footprint {text!r}: {exc}; use disc:R, box:LxW, "
                              "polygon:x1,y1;x2,y2;x3,y3 or svg:FILE.svg[@SCALE]") from None
    raise errors.BadInput(f"footprint {text!r} is not disc:R, box:LxW, polygon:x1,y1;x2,y2;... "
                          "or svg:FILE.svg[@SCALE]")


def _signed_area(pts: Sequence[tuple[float, float]]) -> float:
    return 0.5 * sum(x1 * y2 - x2 * y1 for (x1, y1), (x2, y2) in zip(pts, list(pts[1:]) + [pts[0]]))


def _is_convex_ccw(pts: Sequence[tuple[float, float]]) -> bool:
    """Every turn is left (or straight) and the boundary winds once (no self-crossing star)."""
    n = len(pts)
    total = 0.0
    for i in range(n):
        (ax, ay), (bx, by), (cx, cy) = pts[i], pts[(i + 1) % n], pts[(i + 2) % n]
        cross = (bx - ax) * (cy - by) - (by - ay) * (cx - bx)
        if cross < -1e-12:
            return False
        total += math.atan2(cross, (bx - ax) * (cx - bx) + (by - ay) * (cy - by))
    return abs(total - 2 * math.pi) < 1e-6


def _collinear(pts: Sequence[tuple[float, float]]) -> bool:
    (ax, ay), (bx, by) = pts[0], next((p for p in pts if p != pts[0]), pts[0])
    return all(abs((bx - ax) * (y - ay) - (by - ay) * (x - ax)) <= 1e-12 for x, y in pts)


def _fmt(pts: Sequence[tuple[float, float]]) -> str:
    return ";".join(f"{x:g},{y:g}" for x, y in pts)


#: Footprint text forms whose reader is an engine above this module, loaded by name when used
#: (as the registry loads plugins), so that footprint values import nothing above them.
TEXT_FORMS = {"svg": "navfw.scene.svgfootprint:svg_footprint"}


def _text_form(kind: str) -> Any:
    """The reader of a TEXT_FORMS form, imported on first use."""
    module, _, attr = TEXT_FORMS[kind].partition(":")
    return getattr(importlib.import_module(module), attr)


def __getattr__(name: str) -> Any:
    if name == "svg_footprint":          # its navfw 0.2 home
        return _text_form("svg")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
