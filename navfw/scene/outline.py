"""Non-convex obstacles: the outline as drawn, planned against as exact convex pieces.

`outline_shapes` turns a polygon with holes into shapes the collision queries take (convex
`Polygon`s, which FCL and the compiled tests handle): one Polygon when it is convex, otherwise
`Piece`s from `navfw.scene.decompose`, each carrying the `Outline` it came from, so plots draw
the original outline once and messages name the obstacle, not a piece.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from navfw.scene.decompose import (DecompositionError, check_rings, clean_ring, convex_pieces,
                                   inside_ring, signed_area)
from navfw.scene.shapes import Polygon, Shape


@dataclass(frozen=True, eq=False)
class Outline:
    """A filled region as drawn: its outer ring and holes, in world coordinates."""

    rings: tuple[np.ndarray, ...]
    name: str = ""

    def drawing(self) -> dict[str, Any]:
        """A WorldDrawing entry: {"shape": "outline", "rings": [outer, hole, ...]} (even-odd)."""
        return {"shape": "outline", "rings": [ring.tolist() for ring in self.rings]}

    @property
    def area(self) -> float:
        return abs(signed_area(self.rings[0])) - sum(abs(signed_area(r)) for r in self.rings[1:])


@dataclass(frozen=True, eq=False)
class Piece(Polygon):
    """One convex piece of a non-convex `outline` (collision queries see the pieces)."""

    outline: Outline | None = field(default=None, kw_only=True)

    def drawing(self) -> dict[str, Any]:
        return self.outline.drawing() if self.outline is not None else super().drawing()


def outline_shapes(outer: Sequence[Sequence[float]], holes: Sequence[Sequence[Sequence[float]]] = (),
                   *, name: str = "") -> tuple[Polygon, ...]:
    """Convex shapes whose union is exactly `outer` minus `holes` (ValueError if the rings cross
    themselves or each other, a hole lies outside, or the region has no area)."""
    outer_ring = _ring(outer, "the outline")
    scale = max(float(np.ptp(outer_ring[:, 0])), float(np.ptp(outer_ring[:, 1])), 1e-300)
    tol = 1e-9 * scale
    outer_ring = clean_ring(outer_ring, tol)
    hole_rings = [clean_ring(_ring(h, f"hole {k + 1}"), tol) for k, h in enumerate(holes)]
    rings = [outer_ring, *hole_rings]

    def no_area(k: int) -> ValueError:
        what = "the outline" if k == 0 else f"hole {k}"
        return ValueError(f"{what} has no area (fewer than 3 distinct points, or all on a line)")

    if any(len(ring) < 3 for ring in rings):
        raise no_area(next(k for k, ring in enumerate(rings) if len(ring) < 3))
    try:
        check_rings(rings)
        for k, ring in enumerate(rings):
            if abs(signed_area(ring)) <= 1e-12 * scale * scale:
                raise no_area(k)
        for k, hole in enumerate(hole_rings, start=1):
            if not inside_ring(hole[0], outer_ring):
                raise DecompositionError(f"hole {k} is not inside the outline")
        pieces = convex_pieces(outer_ring, hole_rings)
    except DecompositionError as exc:
        raise ValueError(str(exc)) from None
    if len(pieces) == 1 and not hole_rings:
        return (Polygon(pieces[0], name=name),)
    ccw = outer_ring if signed_area(outer_ring) > 0 else outer_ring[::-1]
    drawn = Outline((ccw, *[h if signed_area(h) < 0 else h[::-1] for h in hole_rings]), name)
    return tuple(Piece(p, name=name, outline=drawn) for p in pieces)


def drawn_once(shapes: Sequence[Shape]) -> list[dict[str, Any]]:
    """Each shape's drawing, an outline shared by several pieces drawn once."""
    out, seen = [], set()
    for shape in shapes:
        outline = getattr(shape, "outline", None)
        if outline is not None:
            if id(outline) in seen:
                continue
            seen.add(id(outline))
        out.append(shape.drawing())
    return out


def _ring(points: Any, what: str) -> np.ndarray:
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"{what} must be a list of [x, y] pairs")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"{what}: points must be finite numbers")
    return p
