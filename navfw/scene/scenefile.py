"""TOML scene files: bounds, obstacle shapes and terrain regions, validated all at once.

A malformed file raises one BadInput naming the file, the table and its index, and the field;
the scene is built only when every entry is valid, so nothing is ever half-loaded. The
format is documented in docs/worlds.md ("Scene files").
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from navfw.errors import BadInput
from navfw.files import read_text
from navfw.occupancy import Bounds
from navfw.scene.outline import outline_shapes
from navfw.scene.shapes import Circle, Shape, box

SHAPES = ("circle", "box", "polygon")
_FIELDS = {"circle": ("center", "radius"), "box": ("center", "size"), "polygon": ("points",)}
_OPTIONAL = {"circle": (), "box": ("angle",), "polygon": ("holes",)}
_TOP_LEVEL = ("bounds", "resolution", "inflation", "arrival_threshold", "name", "obstacle", "terrain",
              "case")


@dataclass(frozen=True)
class TerrainRegion:
    """An area that costs `cost` (>= 1) times more to cross than normal ground."""

    shape: Shape
    cost: float


@dataclass(frozen=True)
class Scene:
    """A validated scene: what an FCL world is made of."""

    bounds: Bounds
    obstacles: tuple[Shape, ...]
    terrain: tuple[TerrainRegion, ...] = ()
    resolution: float | None = None
    name: str = ""
    source: str = ""
    #: Named queries the file ships ([[case]] tables: name, start, goal as [x, y(, theta)]).
    cases: tuple[tuple[str, tuple[float, ...], tuple[float, ...]], ...] = ()
    #: The planning inflation the scene asks for when the world's parameter is not given.
    inflation: float | None = None
    #: The waypoint and goal reach distance the scene asks for when the world's is not given.
    arrival_threshold: float | None = None


class _Invalid(Exception):
    """A field-level problem; `scene_from_dict` adds the file and the entry to the message."""


def load_scene(path: str | Path) -> Scene:
    """Read and validate a TOML scene file (BadInput on any problem)."""
    import tomllib

    path = Path(path)
    source = read_text(path, "scene file")
    try:
        data = tomllib.loads(source)
    except tomllib.TOMLDecodeError as exc:
        try:   # the one-line form `shape = "circle"; radius = 0.5` (';' ends a statement)
            data = tomllib.loads(split_statements(source))
        except tomllib.TOMLDecodeError:
            raise BadInput(f"scene file {str(path)!r}: malformed TOML: {exc}") from None
    return scene_from_dict(data, source=str(path))


def split_statements(text: str) -> str:
    """`text` with every ';' outside strings, comments and brackets turned into a line break.

    Plain TOML has one key = value per line; scene files also accept several on one line
    separated by ';', so that a whole obstacle fits on one line.
    """
    out = []
    i, n, depth = 0, len(text), 0
    while i < n:
        ch = text[i]
        if ch in "\"'":
            quote = text[i:i + 3] if text[i:i + 3] in ('"""', "'''") else ch
            end = i + len(quote)
            while end < n and text[end:end + len(quote)] != quote:
                end += 2 if (ch == '"' and text[end] == "\\") else 1
            end = min(n, end + len(quote))
            out.append(text[i:end])
            i = end
            continue
        if ch == "#":
            end = text.find("\n", i)
            end = n if end < 0 else end
            out.append(text[i:end])
            i = end
            continue
        if ch in "[{":
            depth += 1
        elif ch in "]}":
            depth = max(0, depth - 1)
        out.append("\n" if ch == ";" and depth == 0 else ch)
        i += 1
    return "".join(out)


def scene_from_dict(data: dict[str, Any], source: str = "<scene>") -> Scene:
    """Validate a parsed scene (the TOML document as a dict) into a Scene."""
    where = f"scene file {source!r}"
    unknown = [k for k in data if k not in _TOP_LEVEL]
    if unknown:
        raise BadInput(f"{where}: unknown top-level key {unknown[0]!r} "
                       f"(expected: {', '.join(_TOP_LEVEL)})")
    try:
        bounds = _bounds(data.get("bounds"))
        resolution = None
        if "resolution" in data:
            resolution = _number(data["resolution"], "resolution")
            if resolution <= 0:
                raise _Invalid("field 'resolution' must be positive")
        name = data.get("name", "")
        if not isinstance(name, str):
            raise _Invalid("field 'name' must be a string")
        inflation = None
        if "inflation" in data:
            inflation = _number(data["inflation"], "inflation")
            if not 0.0 <= inflation <= 100.0:
                raise _Invalid(f"field 'inflation' must be in [0, 100] metres, got {inflation:g}")
        arrival = None
        if "arrival_threshold" in data:
            arrival = _number(data["arrival_threshold"], "arrival_threshold")
            if not 0.0 < arrival <= 10.0:
                raise _Invalid(f"field 'arrival_threshold' must be in (0, 10] metres, got {arrival:g}")
    except _Invalid as exc:
        raise BadInput(f"{where}: {exc}") from None
    obstacles = tuple(_entries(data, "obstacle", where, bounds, terrain=False))
    terrain = tuple(_entries(data, "terrain", where, bounds, terrain=True))
    cases = _cases(data.get("case", []), where)
    return Scene(bounds, obstacles, terrain, resolution, name, source, cases,  # type: ignore[arg-type]
                 inflation, arrival)


def _cases(raw: Any, where: str) -> tuple[tuple[str, tuple[float, ...], tuple[float, ...]], ...]:
    """The [[case]] tables: a unique `name`, `start` and `goal` poses [x, y] or [x, y, theta]."""
    if not isinstance(raw, list) or not all(isinstance(e, dict) for e in raw):
        raise BadInput(f"{where}: 'case' must be an array of tables, written [[case]]")
    out, seen = [], set()
    for index, entry in enumerate(raw, start=1):
        try:
            unknown = [key for key in entry if key not in ("name", "start", "goal")]
            if unknown:
                raise _Invalid(f"unknown field {unknown[0]!r} (fields: name, start, goal)")
            name = entry.get("name")
            if not isinstance(name, str) or not name or name in seen:
                raise _Invalid(f"field 'name' must be a unique non-empty string, got {name!r}")
            seen.add(name)
            poses = []
            for key in ("start", "goal"):
                value = entry.get(key)
                if not isinstance(value, list) or len(value) not in (2, 3):
                    raise _Invalid(f"field {key!r} must be [x, y] or [x, y, theta], got {value!r}")
                poses.append(tuple(_number(v, key) for v in value))
            out.append((name, poses[0], poses[1]))
        except _Invalid as exc:
            raise BadInput(f"{where}: [[case]] #{index}: {exc}") from None
    return tuple(out)


def _entries(data: dict[str, Any], table: str, where: str, bounds: Bounds, terrain: bool) -> list[Any]:
    raw = data.get(table, [])
    if not isinstance(raw, list) or not all(isinstance(e, dict) for e in raw):
        raise BadInput(f"{where}: {table!r} must be an array of tables, written [[{table}]]")
    out = []
    for index, entry in enumerate(raw, start=1):
        label = f"[[{table}]] #{index}"
        try:
            shapes = _shapes(entry, index, table, terrain)
            for shape in shapes:
                _inside(shape, bounds, entry["shape"])
            if terrain:
                cost = _number(entry.get("cost"), "cost")
                if not cost >= 1.0:
                    raise _Invalid(f"field 'cost' must be >= 1 (1 = normal ground), got {cost:g}")
                out.extend(TerrainRegion(shape, cost) for shape in shapes)
            else:
                out.extend(shapes)
        except _Invalid as exc:
            kind = entry.get("shape")
            shown = f" ({kind})" if isinstance(kind, str) and kind in SHAPES else ""
            raise BadInput(f"{where}: {label}{shown}: {exc}") from None
    return out


def _shapes(entry: dict[str, Any], index: int, table: str, terrain: bool) -> tuple[Shape, ...]:
    """The entry's shape; a non-convex polygon (or one with holes) as its exact convex pieces."""
    kind = entry.get("shape")
    if kind is None:
        raise _Invalid(f"missing field 'shape' (one of {', '.join(SHAPES)})")
    if kind not in SHAPES:
        raise _Invalid(f"unknown shape {kind!r} (expected one of {', '.join(SHAPES)})")
    allowed = set(_FIELDS[kind]) | set(_OPTIONAL[kind]) | {"shape", "name"} | ({"cost"} if terrain else set())
    for key in entry:
        if key not in allowed:
            raise _Invalid(f"unknown field {key!r} for a {kind} (fields: {', '.join(sorted(allowed))})")
    for key in _FIELDS[kind] + (("cost",) if terrain else ()):
        if key not in entry:
            raise _Invalid(f"missing field {key!r}")
    name = entry.get("name", "")
    if not isinstance(name, str):
        raise _Invalid("field 'name' must be a string")
    default = f"{table} {index} ({kind})"
    label = f"{name} ({table} {index}, {kind})" if name else default
    if kind == "circle":
        cx, cy = _pair(entry["center"], "center")
        radius = _number(entry["radius"], "radius")
        if radius <= 0:
            raise _Invalid(f"field 'radius' must be positive, got {radius:g}")
        return (Circle(cx, cy, radius, name=label),)
    if kind == "box":
        center = _pair(entry["center"], "center")
        w, h = _pair(entry["size"], "size")
        if w <= 0 or h <= 0:
            raise _Invalid(f"field 'size' must be two positive numbers, got [{w:g}, {h:g}]")
        angle = _number(entry.get("angle", 0.0), "angle")
        return (box(center, (w, h), angle, name=label),)
    points = entry["points"]
    if not isinstance(points, list):
        raise _Invalid("field 'points' must be a list of [x, y] pairs")
    pts = [_pair(p, f"points[{k}]") for k, p in enumerate(points)]
    if len(pts) < 3:
        raise _Invalid(f"field 'points': a polygon needs at least 3 points, got {len(pts)}")
    holes = entry.get("holes", [])
    if not isinstance(holes, list) or not all(isinstance(h, list) for h in holes):
        raise _Invalid("field 'holes' must be a list of rings, each a list of [x, y] pairs")
    rings = [[_pair(p, f"holes[{k}][{j}]") for j, p in enumerate(h)] for k, h in enumerate(holes)]
    try:
        return outline_shapes(pts, rings, name=label)
    except ValueError as exc:
        raise _Invalid(f"field {'points' if not rings else 'points/holes'!r}: {exc}") from None


def _inside(shape: Shape, bounds: Bounds, kind: str) -> None:
    xmin, xmax, ymin, ymax = shape.bbox()
    tol = 1e-9 * max(bounds.width, bounds.height)
    if xmin < bounds.xmin - tol or xmax > bounds.xmax + tol or ymin < bounds.ymin - tol \
            or ymax > bounds.ymax + tol:
        fields = "/".join(_FIELDS[kind] + _OPTIONAL[kind])
        raise _Invalid(f"fields {fields}: the shape lies (partly) outside the bounds: it spans x [{xmin:g}, {xmax:g}], "
                       f"y [{ymin:g}, {ymax:g}]; the bounds are x [{bounds.xmin:g}, {bounds.xmax:g}], "
                       f"y [{bounds.ymin:g}, {bounds.ymax:g}]")


def _bounds(value: Any) -> Bounds:
    if value is None:
        raise _Invalid("missing field 'bounds' = [xmin, xmax, ymin, ymax]")
    if not isinstance(value, list) or len(value) != 4:
        raise _Invalid("field 'bounds' must be [xmin, xmax, ymin, ymax]")
    xmin, xmax, ymin, ymax = (_number(v, "bounds") for v in value)
    if not (xmax > xmin and ymax > ymin):
        raise _Invalid(f"field 'bounds' is empty: need xmax > xmin and ymax > ymin, got {value}")
    return Bounds(xmin, xmax, ymin, ymax)


def _number(value: Any, name: str) -> float:
    if value is None:
        raise _Invalid(f"missing field {name!r}")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _Invalid(f"field {name!r} must be a number, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise _Invalid(f"field {name!r} must be finite, got {value!r}")
    return x


def _pair(value: Any, name: str) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise _Invalid(f"field {name!r} must be [x, y], got {value!r}")
    return (_number(value[0], name), _number(value[1], name))


def check_grid_size(scene: Scene, resolution: float, max_cells: int | None = None) -> None:
    """BadInput naming the scene, its bounds and the resolution when the planning grid they
    imply has more cells than the limit (before the grid is allocated)."""
    import math

    from navfw.limits import check_cells

    b = scene.bounds
    nx = max(1, int(math.ceil(b.width / resolution - 1e-9)))
    ny = max(1, int(math.ceil(b.height / resolution - 1e-9)))
    check_cells(nx, ny, max_cells, f"scene {scene.source or scene.name!r}: bounds "
                f"{b.width:g} m x {b.height:g} m at resolution {resolution:g} m",
                "use a coarser planner.resolution (or scene resolution), or raise the limit with "
                "--set world.max_cells=N")
