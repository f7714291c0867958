"""SVG drawings as scenes: every filled shape an obstacle, non-convex ones as exact convex pieces.

What is read (format and mapping: docs/worlds.md, "SVG worlds"): `path`, `rect` (rx/ry),
`circle`, `ellipse`, `polygon`, `polyline` (filled as if closed), inside `g`/`a` groups, with
nested `transform`s, `style`/presentation attributes (`fill`, `fill-rule`, `display`,
`visibility`, inherited as SVG does) and the root `viewBox` (else width/height) as the page.
A shape is an obstacle unless `fill:none`, `display:none` or `visibility:hidden`; strokes,
`line`s, colours and opacity are ignored. The page maps to the world: x right, y up (the SVG's
y, which points down, flipped about the page), `scale` metres per user unit, the page's
bottom-left corner at `origin`. Anything the reader cannot honour exactly (text, images,
`use`, CSS style sheets, clip paths, masks, percentages, sub-paths crossing one another) is
one BadInput line naming the file, the element and its line.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np

from navfw.errors import BadInput
from navfw.files import check_regular_file
from navfw.grid import Bounds
from navfw.scene.decompose import DecompositionError, check_rings, clean_ring, inside_ring, signed_area
from navfw.scene.outline import outline_shapes
from navfw.scene.scenefile import Scene
from navfw.scene.shapes import Circle, Shape
from navfw.scene.svgpath import (SvgValueError, apply, ellipse_points, length, numbers,
                                 parse_path, parse_transform, stretch)
from navfw.scene.svgxml import Element, SvgSyntaxError, parse_xml

#: Largest file read by default (bytes).
MAX_BYTES = 20_000_000
#: Largest |coordinate| in metres a drawing may reach (beyond: refused as huge).
MAX_COORDINATE = 1e6
#: Most outline vertices, over all shapes, after flattening.
MAX_VERTICES = 1_000_000

_INKSCAPE = "http://www.inkscape.org/namespaces/inkscape"
_SHAPES = ("path", "rect", "circle", "ellipse", "polygon", "polyline", "line")
_CONTAINERS = ("g", "a")
#: Elements that draw nothing by themselves (or only through references): skipped whole.
_SKIPPED = ("defs", "title", "desc", "metadata", "symbol", "clipPath", "mask", "marker", "pattern",
            "linearGradient", "radialGradient", "filter", "script", "font", "font-face",
            "color-profile", "cursor", "view", "style")
_ADVICE = {
    "text": "convert it to a path (Inkscape: Path > Object to Path)",
    "use": "unlink the clone (Inkscape: Edit > Clone > Unlink Clone)",
    "image": "trace it or draw the obstacles as shapes",
    "svg": "ungroup the nested drawing into the page",
    "switch": "keep only the shapes",
    "foreignObject": "keep only the shapes",
}


@dataclass(frozen=True)
class SvgMapping:
    """How the drawing becomes a world: metres per user unit, page corner, y flip, curve error."""

    scale: float = 1.0
    origin: tuple[float, float] = (0.0, 0.0)
    flip: bool = True
    tolerance: float = 0.01
    max_bytes: int = MAX_BYTES


@dataclass(frozen=True)
class _Style:
    fill: bool = True
    evenodd: bool = False
    visible: bool = True


class _Bad(Exception):
    """A problem with one element; load_svg adds the file name."""


def read_svg_bytes(path: str | Path, what: str, max_bytes: int) -> bytes:
    """The file's bytes, refusing a missing file, a directory or one over `max_bytes`."""
    path = Path(path)
    name = f"{what} {str(path)!r}"
    if not path.exists():
        raise BadInput(f"{name} does not exist")
    check_regular_file(path, what)
    size = path.stat().st_size
    if size > max_bytes:
        raise BadInput(f"{name} is {size} bytes, over the limit of {max_bytes} "
                       "(raise it with world.max_bytes)")
    try:
        return path.read_bytes()
    except OSError as exc:
        raise BadInput(f"{name} cannot be read ({exc.strerror or exc})") from None


def load_svg(path: str | Path, mapping: SvgMapping = SvgMapping(), *, what: str = "svg file") -> Scene:
    """The scene an SVG drawing describes (BadInput, one line, on any problem)."""
    data = read_svg_bytes(path, what, mapping.max_bytes)
    where = f"{what} {str(path)!r}"
    try:
        root = parse_xml(data)
        page, shapes = _Reader(mapping).read(root)
    except (SvgSyntaxError, _Bad) as exc:
        raise BadInput(f"{where}: {exc}") from None
    if not shapes:
        raise BadInput(f"{where}: no filled shape, so no obstacle (shapes with fill:none, "
                       "lines and strokes are not obstacles)")
    for shape in shapes:
        x0, x1, y0, y1 = shape.bbox()
        tol = 1e-9 * max(page.width, page.height)
        if x0 < page.xmin - tol or x1 > page.xmax + tol or y0 < page.ymin - tol or y1 > page.ymax + tol:
            raise BadInput(f"{where}: {shape.name} lies (partly) outside the page (x "
                           f"[{page.xmin:g}, {page.xmax:g}], y [{page.ymin:g}, {page.ymax:g}] m): "
                           "enlarge the page (Inkscape: Document Properties > Resize to content)")
    return Scene(page, tuple(shapes), name=Path(path).stem, source=str(path))


@dataclass(frozen=True)
class Drawing:
    """An SVG read in its own frame (user origin at 0, y up, metres): for footprints."""

    shapes: tuple[Shape, ...]
    rings: tuple[tuple[str, tuple[np.ndarray, ...]], ...]   # each filled element's rings
    page: Bounds
    reference: np.ndarray | None                          # the reference mark's centre


def load_drawing(path: str | Path, scale: float, *, what: str, reference: str = "reference") -> Drawing:
    """The filled shapes of an SVG in its own frame, and the centre of the element with id
    `reference` (a circle or ellipse) when there is one."""
    mapping = SvgMapping(scale=scale)
    data = read_svg_bytes(path, what, mapping.max_bytes)
    try:
        reader = _Reader(mapping, page_frame=False, reference=reference)
        page, shapes = reader.read(parse_xml(data))
    except (SvgSyntaxError, _Bad) as exc:
        raise BadInput(f"{what} {str(path)!r}: {exc}") from None
    rings = tuple((name, tuple(r)) for name, r in reader.filled)
    return Drawing(tuple(shapes), rings, page, reader.marks.get(reference))


class _Reader:
    """Walks the element tree with the current transform and style, collecting obstacles."""

    def __init__(self, mapping: SvgMapping, page_frame: bool = True,
                 reference: str | None = None) -> None:
        self.mapping = mapping
        self.page_frame = page_frame
        self.reference = reference
        self.vertices = 0
        self.counter: dict[str, int] = {}
        self.filled: list[tuple[str, list[np.ndarray]]] = []
        self.marks: dict[str, np.ndarray] = {}
        self.viewbox: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)

    def read(self, root: Element) -> tuple[Bounds, list[Shape]]:
        if root.tag != "svg" or not root.is_svg:
            raise _Bad(f"not an SVG drawing: the root element is <{root.tag}>, not <svg>")
        vbx, vby, vbw, vbh = self._viewbox(root)
        self.viewbox = (vbx, vby, vbw, vbh)
        m = self.mapping
        if not (math.isfinite(m.scale) and m.scale > 0):
            raise _Bad(f"scale must be a positive number of metres per user unit, got {m.scale}")
        sy = -m.scale if m.flip else m.scale
        ty = (vby + vbh) if m.flip else vby
        if self.page_frame:
            self.world = np.array([[m.scale, 0, m.origin[0] - m.scale * vbx],
                                   [0, sy, m.origin[1] + m.scale * ty * (1 if m.flip else -1)],
                                   [0, 0, 1.0]])
        else:                       # the drawing's own frame: user origin at 0, y up
            self.world = np.array([[m.scale, 0, 0], [0, -m.scale, 0], [0, 0, 1.0]])
        corners = apply(self.world, np.array([[vbx, vby], [vbx + vbw, vby + vbh]]))
        self._check_size(corners, "the page (viewBox)")
        page = Bounds(float(corners[:, 0].min()), float(corners[:, 0].max()),
                      float(corners[:, 1].min()), float(corners[:, 1].max()))
        shapes: list[Shape] = []
        style = self._style(root, _Style())
        for child in root.children:
            shapes.extend(self._walk(child, self.world @ parse_transform(root.attrs.get("transform")), style))
        return page, shapes

    # -------------------------------------------------------------------- the tree

    def _walk(self, el: Element, ctm: np.ndarray, parent: _Style) -> Iterator[Shape]:
        if not el.is_svg:
            return                                    # Inkscape/Sodipodi metadata and the like
        label = self._label(el)
        try:
            if el.tag in _SKIPPED:
                if el.tag == "style" and el.text.strip():
                    raise _Bad(f"{label}: CSS style sheets are not supported; use inline styles "
                               "(Inkscape: Preferences > Input/Output > SVG output > Style: inline)")
                return
            if el.tag in _ADVICE:
                raise _Bad(f"{label}: <{el.tag}> is not supported: {_ADVICE[el.tag]}")
            if el.tag not in _SHAPES and el.tag not in _CONTAINERS:
                raise _Bad(f"{label}: <{el.tag}> is not supported (supported: "
                           f"{', '.join(_SHAPES + _CONTAINERS)})")
            decl = self._declarations(el)
            if decl.get("display", "").strip() == "none":
                return
            for key in ("clip-path", "mask", "filter"):
                value = decl.get(key, "none").strip()
                if value and value != "none":
                    raise _Bad(f"{label}: {key} is not supported (release the {key} first)")
            style = self._style(el, parent, decl)
            ctm = ctm @ parse_transform(el.attrs.get("transform"))
            if not np.all(np.isfinite(ctm)):
                raise _Bad(f"{label}: the transform is not finite")
            if el.tag in _CONTAINERS:
                for child in el.children:
                    yield from self._walk(child, ctm, style)
                return
            if self.reference is not None and el.attrs.get("id") == self.reference:
                self._mark(el, ctm, label)
                return
            if el.tag == "line" or not style.fill or not style.visible:
                return
            yield from self._shape(el, ctm, style, label)
        except SvgValueError as exc:
            raise _Bad(f"{label}: {exc}") from None

    def _label(self, el: Element) -> str:
        name = el.attrs.get("id") or el.attrs.get(f"{_INKSCAPE} label")
        return f"<{el.tag} id={name!r}> (line {el.line})" if name else f"<{el.tag}> (line {el.line})"

    def _name(self, el: Element) -> str:
        self.counter[el.tag] = self.counter.get(el.tag, 0) + 1
        name = el.attrs.get(f"{_INKSCAPE} label") or el.attrs.get("id")
        return f"{name} (svg {el.tag}, line {el.line})" if name else f"svg {el.tag} {self.counter[el.tag]} (line {el.line})"

    # -------------------------------------------------------------------- styles

    @staticmethod
    def _declarations(el: Element) -> dict[str, str]:
        """Presentation attributes, overridden by the `style` attribute's declarations."""
        decl = {k: el.attrs[k] for k in ("fill", "fill-rule", "display", "visibility", "clip-path",
                                         "mask", "filter") if k in el.attrs}
        for item in el.attrs.get("style", "").split(";"):
            key, sep, value = item.partition(":")
            if sep:
                decl[key.strip().lower()] = re.sub(r"\s*!important\s*$", "", value.strip())
        return decl

    def _style(self, el: Element, parent: _Style, decl: dict[str, str] | None = None) -> _Style:
        decl = self._declarations(el) if decl is None else decl
        fill, evenodd, visible = parent.fill, parent.evenodd, parent.visible
        value = decl.get("fill", "inherit").strip().lower()
        if value != "inherit":
            fill = value != "none"
        rule = decl.get("fill-rule", "inherit").strip().lower()
        if rule not in ("inherit", "nonzero", "evenodd"):
            raise SvgValueError(f"fill-rule must be nonzero or evenodd, got {rule!r}")
        if rule != "inherit":
            evenodd = rule == "evenodd"
        vis = decl.get("visibility", "inherit").strip().lower()
        if vis != "inherit":
            visible = vis == "visible"
        return _Style(fill, evenodd, visible)

    # -------------------------------------------------------------------- page

    def _viewbox(self, root: Element) -> tuple[float, float, float, float]:
        try:
            if root.attrs.get("viewBox", "").strip():
                v = numbers(root.attrs["viewBox"], "viewBox")
                if len(v) != 4 or v[2] <= 0 or v[3] <= 0:
                    raise _Bad(f"viewBox must be 'min-x min-y width height' with a positive width "
                               f"and height, got {root.attrs['viewBox']!r}")
                return (v[0], v[1], v[2], v[3])
            if "width" in root.attrs and "height" in root.attrs:
                w, h = length(root.attrs["width"], "width"), length(root.attrs["height"], "height")
                if w <= 0 or h <= 0:
                    raise _Bad("the <svg> width and height must be positive")
                return (0.0, 0.0, w, h)
        except SvgValueError as exc:
            raise _Bad(f"<svg> (line {root.line}): {exc}") from None
        raise _Bad("the <svg> element has no viewBox and no width/height: the page's size is unknown")

    def _check_size(self, points: np.ndarray, label: str) -> None:
        if not np.all(np.isfinite(points)) or np.abs(points).max(initial=0.0) > MAX_COORDINATE:
            raise _Bad(f"{label}: coordinates beyond {MAX_COORDINATE:g} m (huge or not finite; "
                       "check world.scale and the drawing's units)")

    # -------------------------------------------------------------------- shapes

    def _local_tol(self, ctm: np.ndarray) -> float:
        """The flattening tolerance in the element's user units."""
        s = stretch(ctm)
        if s <= 0:
            raise SvgValueError("the transform collapses the shape to a line or a point")
        return self.mapping.tolerance / s

    def _shape(self, el: Element, ctm: np.ndarray, style: _Style, label: str) -> Iterator[Shape]:
        a = el.attrs
        tol = self._local_tol(ctm)
        name = self._name(el)
        if el.tag == "circle" or el.tag == "ellipse":
            cx, cy = length(a.get("cx"), "cx", 0.0), length(a.get("cy"), "cy", 0.0)
            if el.tag == "circle":
                rx = ry = length(a.get("r"), "r", 0.0)
            else:
                rx, ry = length(a.get("rx"), "rx", 0.0), length(a.get("ry"), "ry", 0.0)
            if rx < 0 or ry < 0:
                raise SvgValueError("a radius must not be negative")
            if rx == 0 or ry == 0:
                return                               # SVG draws nothing
            lin = ctm[:2, :2]
            circle_like = math.isclose(rx, ry, rel_tol=1e-12) and _similarity(lin)
            if circle_like:
                centre = apply(ctm, np.array([[cx, cy]]))[0]
                radius = rx * math.sqrt(abs(np.linalg.det(lin)))
                self._check_size(np.array([centre + radius, centre - radius]), label)
                self._note_vertices(1, label)
                self.filled.append((name, []))
                yield Circle(float(centre[0]), float(centre[1]), float(radius), name=name)
                return
            ring = np.array(ellipse_points(cx, cy, rx, ry, 0.0, 0.0, 2 * math.pi, tol)[:-1])
            yield from self._region([ring], ctm, style, label, name)
            return
        if el.tag == "rect":
            yield from self._region(_rect(a, tol), ctm, style, label, name)
            return
        if el.tag in ("polygon", "polyline"):
            v = numbers(a.get("points", ""), "points")
            if len(v) % 2:
                raise SvgValueError("attribute 'points' has an odd count of numbers")
            ring = np.array(v, dtype=float).reshape(-1, 2)
            yield from self._region([ring], ctm, style, label, name)
            return
        rings = parse_path(a.get("d", ""), tol)
        yield from self._region(rings, ctm, style, label, name)

    def _region(self, rings: list[np.ndarray], ctm: np.ndarray, style: _Style, label: str,
                name: str) -> Iterator[Shape]:
        """The filled area of an element's rings (its sub-paths) under the fill rule."""
        placed = []
        for ring in rings:
            world = apply(ctm, ring)
            self._check_size(world, label)
            if len(world) < 3:
                continue
            scale = max(float(np.ptp(world[:, 0])), float(np.ptp(world[:, 1])))
            world = clean_ring(world, 1e-9 * max(scale, 1e-300))
            if len(world) >= 3 and not _flat(world, scale):   # a line draws no fill
                placed.append(world)
        if not placed:
            return
        self._note_vertices(sum(len(r) for r in placed), label)
        try:
            check_rings(placed)
        except DecompositionError as exc:
            raise _Bad(f"{label}: {exc}: the fill is ambiguous; split or union the outlines "
                       "(Inkscape: Path > Union, or Path > Break Apart)") from None
        self.filled.append((name, placed))
        for outer, holes in fill_regions(placed, style.evenodd):
            try:
                yield from outline_shapes(outer, holes, name=name)
            except ValueError as exc:
                raise _Bad(f"{label}: {exc}") from None

    def _note_vertices(self, n: int, label: str) -> None:
        self.vertices += n
        if self.vertices > MAX_VERTICES:
            raise _Bad(f"{label}: the drawing flattens to more than {MAX_VERTICES} vertices "
                       "(a coarser world.tolerance or a simpler drawing)")

    def _mark(self, el: Element, ctm: np.ndarray, label: str) -> None:
        """Remember the reference mark's centre (a circle or ellipse; never part of the shape)."""
        if el.tag not in ("circle", "ellipse"):
            raise _Bad(f"{label}: the reference mark must be a circle or an ellipse, not <{el.tag}>")
        a = el.attrs
        centre = np.array([[length(a.get("cx"), "cx", 0.0), length(a.get("cy"), "cy", 0.0)]])
        self.marks[el.attrs["id"]] = apply(ctm, centre)[0]


def _flat(ring: np.ndarray, scale: float) -> bool:
    """Whether all the ring's points lie on one line (no area; a bow-tie is not flat)."""
    spread = np.linalg.svd(ring - ring.mean(axis=0), compute_uv=False)
    return bool(spread[-1] <= 1e-9 * max(scale, 1e-300))


def _similarity(lin: np.ndarray) -> bool:
    """Whether the 2x2 linear map is a rotation/reflection times a uniform scale."""
    (a, c), (b, d) = lin
    n1, n2 = math.hypot(a, b), math.hypot(c, d)
    return math.isclose(n1, n2, rel_tol=1e-9) and abs(a * c + b * d) <= 1e-9 * n1 * n2


def _rect(a: dict[str, str], tol: float) -> list[np.ndarray]:
    """A rect's outline (rounded corners from rx/ry, clamped as SVG does), curves within tol."""
    x, y = length(a.get("x"), "x", 0.0), length(a.get("y"), "y", 0.0)
    w, h = length(a.get("width"), "width", 0.0), length(a.get("height"), "height", 0.0)
    if w < 0 or h < 0:
        raise SvgValueError("a rect's width and height must not be negative")
    rx_text, ry_text = a.get("rx"), a.get("ry")
    rx = length(rx_text, "rx", 0.0) if rx_text not in (None, "auto") else None
    ry = length(ry_text, "ry", 0.0) if ry_text not in (None, "auto") else None
    if (rx is not None and rx < 0) or (ry is not None and ry < 0):
        raise SvgValueError("rx and ry must not be negative")
    rx = ry if rx is None else rx
    ry = rx if ry is None else ry
    rx, ry = min(rx or 0.0, w / 2), min(ry or 0.0, h / 2)
    if w == 0 or h == 0:
        return []                                   # SVG draws nothing
    if rx == 0 or ry == 0:
        return [np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]])]
    pts: list[tuple[float, float]] = []
    for (cx, cy), t0 in (((x + w - rx, y + ry), -math.pi / 2), ((x + w - rx, y + h - ry), 0.0),
                         ((x + rx, y + h - ry), math.pi / 2), ((x + rx, y + ry), math.pi)):
        pts.extend(ellipse_points(cx, cy, rx, ry, 0.0, t0, math.pi / 2, tol))
    return [np.array(pts)]


def fill_regions(rings: list[np.ndarray], evenodd: bool) -> list[tuple[np.ndarray, list[np.ndarray]]]:
    """The filled area of non-crossing rings as (outer ring, holes) regions, by the fill rule.

    Each ring bounds a face (inside it, outside its children); the face's winding number is the
    sum of the orientations of the rings around it. Filled faces that touch across a ring merge
    (that ring is no boundary); an unfilled face inside a filled one is a hole.
    """
    n = len(rings)
    contains = [[j for j in range(n) if j != i and inside_ring(rings[i][0], rings[j])] for i in range(n)]
    depth = [len(c) for c in contains]
    parent = [max(c, key=lambda j: depth[j]) if c else -1 for c in contains]
    children: list[list[int]] = [[] for _ in range(n)]
    for i, p in enumerate(parent):
        if p >= 0:
            children[p].append(i)
    sign = [1 if signed_area(r) > 0 else -1 for r in rings]
    winding = [0] * n
    for i in sorted(range(n), key=lambda k: depth[k]):
        winding[i] = sign[i] + (winding[parent[i]] if parent[i] >= 0 else 0)
    filled = [(depth[i] % 2 == 0) if evenodd else winding[i] != 0 for i in range(n)]
    out = []
    for i in range(n):
        if not filled[i] or (parent[i] >= 0 and filled[parent[i]]):
            continue
        holes, todo = [], list(children[i])
        while todo:
            k = todo.pop()
            if filled[k]:
                todo.extend(children[k])
            else:
                holes.append(rings[k])
        out.append((rings[i], holes))
    return out
