"""A robot footprint drawn in an SVG file (the `svg:FILE.svg[@SCALE]` text form of
navfw.footprint.parse_footprint, which loads this module by name: the SVG reader is an engine,
above the footprint values)."""

from __future__ import annotations

import math

import numpy as np

from navfw import errors
from navfw.footprint import Disc, Footprint, NonConvexPolygon, Polygon


def svg_footprint(path: str, scale: float = 1.0) -> Footprint:
    """The one filled shape of an SVG drawing as a footprint, `scale` metres per user unit.

    The robot's reference point is the centre of the circle or ellipse with id "reference"
    (never part of the shape), else the page's (viewBox's) centre; the robot's x (forward)
    is the drawing's rightward x, its y (left) the drawing's upward direction. A circle centred
    on the reference point is a disc; a convex shape is a Polygon, a non-convex one (a car
    outline with mirrors) a NonConvexPolygon, checked as its exact convex pieces; holes are
    refused.
    """
    from navfw.scene.shapes import Circle
    from navfw.scene.svgfile import load_drawing

    if not math.isfinite(scale) or scale <= 0:
        raise errors.BadInput(f"footprint svg:{path}@{scale:g}: the scale (metres per user unit) "
                              "must be positive")
    what = "footprint svg file"
    drawing = load_drawing(path, scale, what=what)
    where = f"{what} {path!r}"
    if len(drawing.rings) != 1:
        found = ", ".join(name for name, _ in drawing.rings) or "none"
        raise errors.BadInput(f"{where}: a footprint is one filled shape, found {len(drawing.rings)} "
                              f"({found}); unfilled shapes (fill:none) and a circle with id "
                              "'reference' may be added")
    if drawing.reference is not None:
        ref = drawing.reference
    else:
        b = drawing.page
        ref = np.array([(b.xmin + b.xmax) / 2, (b.ymin + b.ymax) / 2])
    shapes = drawing.shapes
    if len(shapes) == 1 and isinstance(shapes[0], Circle):
        c = shapes[0]
        if math.hypot(c.cx - ref[0], c.cy - ref[1]) <= 1e-9 * max(1.0, c.radius):
            return Disc(c.radius)
        from navfw.scene.svgpath import ellipse_points
        pts = ellipse_points(c.cx, c.cy, c.radius, c.radius, 0.0, 0.0, 2 * math.pi,
                             min(0.001, c.radius / 100))[:-1]
        return Polygon(tuple((x - ref[0], y - ref[1]) for x, y in pts))
    outline = getattr(shapes[0], "outline", None)
    if outline is not None:
        if len(outline.rings) > 1:
            raise errors.BadInput(f"{where}: the shape has a hole; a footprint is one outline "
                                  "without holes (fill the hole, or draw the outline around it)")
        return NonConvexPolygon(tuple((round(float(x - ref[0]), 12), round(float(y - ref[1]), 12))
                                      for x, y in outline.rings[0]))
    # Rounded to 1e-12 m, so that a drawing in round numbers gives round vertices.
    return Polygon(tuple((round(float(x - ref[0]), 12), round(float(y - ref[1]), 12))
                         for x, y in shapes[0].points))
