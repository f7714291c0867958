"""Held-out inputs for benchmarks/heldout.py: scenes and rasters generated from a seed, never stored in the repo."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry import Point, Polygon, box


@dataclass
class SceneSpec:
    """A generated scene: its TOML text, its shapes as shapely geometry and its bounds."""

    name: str
    bounds: tuple[float, float, float, float]
    resolution: float
    shapes: list = field(default_factory=list)      # (kind, dict of TOML fields, shapely geometry)
    terrain: list = field(default_factory=list)     # (dict of TOML fields, cost)

    def toml(self) -> str:
        """The scene file text (docs/worlds.md#scene-files)."""
        lines = [f"bounds = [{', '.join(f'{v:.6f}' for v in self.bounds)}]",
                 f"resolution = {self.resolution}", f'name = "{self.name}"', ""]
        for i, (kind, fields, _) in enumerate(self.shapes):
            lines.append("[[obstacle]]")
            lines.append(f'shape = "{kind}"; name = "{self.name} {i}"; ' + _fields(fields))
        for fields, cost in self.terrain:
            lines.append("[[terrain]]")
            lines.append('shape = "box"; ' + _fields(fields) + f"; cost = {cost}")
        return "\n".join(lines) + "\n"

    def union(self):
        """Every obstacle as one shapely geometry (the oracle's view)."""
        return shapely.union_all([g for _, _, g in self.shapes])

    def write(self, folder: Path) -> Path:
        path = folder / f"{self.name}.toml"
        path.write_text(self.toml())
        return path


def _fields(fields: dict) -> str:
    def value(v):
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return f"{v:.6f}" if isinstance(v, float) else str(v)
    return "; ".join(f"{k} = {value(v)}" for k, v in fields.items())


def _box(spec: SceneSpec, cx: float, cy: float, w: float, h: float, angle: float = 0.0) -> None:
    geo = affinity.rotate(box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2), angle, origin=(cx, cy),
                          use_radians=True)
    spec.shapes.append(("box", {"center": [cx, cy], "size": [w, h], "angle": angle}, geo))


def _circle(spec: SceneSpec, cx: float, cy: float, r: float) -> None:
    spec.shapes.append(("circle", {"center": [cx, cy], "radius": r}, Point(cx, cy).buffer(r, 256)))


def _polygon(spec: SceneSpec, points: list[tuple[float, float]]) -> None:
    spec.shapes.append(("polygon", {"points": [[float(x), float(y)] for x, y in points]}, Polygon(points)))


def parking_lot(rng: np.random.Generator, slant_deg: float = 60.0, aisle: float = 9.0) -> SceneSpec:
    """Rows of slanted bays with parked cars (4.4 x 2.0 m boxes), aisles `aisle` m wide, a kerb island."""
    spec = SceneSpec(f"heldout-parking-{int(slant_deg)}", (0.0, 64.0, 0.0, 48.0), 0.1)
    slant = math.radians(slant_deg)
    row_depth = 4.4 * math.sin(slant) + 2.0 * math.cos(slant)
    y = 3.0
    while y + row_depth < 46.0:
        x = 6.0
        while x < 58.0:
            if rng.random() < 0.7:
                _box(spec, x, y + row_depth / 2, 4.4, 2.0, slant + rng.normal(0, 0.03))
            x += 2.9 / math.sin(slant)
        y += row_depth + aisle
    _polygon(spec, [(1.0, 20.0), (3.0, 19.0), (3.5, 26.0), (1.5, 27.0)])      # a kerb island, not a box
    return spec


def cluttered_room(rng: np.random.Generator) -> SceneSpec:
    """A 12 x 9 m room: walls, random chairs (circles), tables (rotated boxes), an L sofa, a terrain rug."""
    spec = SceneSpec("heldout-room", (0.0, 12.0, 0.0, 9.0), 0.05)
    for cx, cy, w, h in ((6, 0.05, 12, 0.1), (6, 8.95, 12, 0.1), (0.05, 4.5, 0.1, 9), (11.95, 4.5, 0.1, 9)):
        _box(spec, cx, cy, w, h)
    for _ in range(14):
        _circle(spec, rng.uniform(1, 11), rng.uniform(1, 8), rng.uniform(0.15, 0.35))
    for _ in range(6):
        _box(spec, rng.uniform(1.5, 10.5), rng.uniform(1.5, 7.5), rng.uniform(0.6, 1.6), rng.uniform(0.4, 0.9),
             rng.uniform(0, math.pi))
    _polygon(spec, [(8.0, 6.0), (10.5, 6.0), (10.5, 7.8), (9.9, 7.8), (9.9, 6.6), (8.0, 6.6)])  # non-convex
    spec.terrain.append(({"center": [4.0, 4.5], "size": [3.0, 2.0]}, 3.0))
    return spec


def corridor_maze(rng: np.random.Generator, cells: int = 7, pitch: float = 1.6) -> SceneSpec:
    """A perfect maze of thin walls (0.08 m) on a `cells` x `cells` lattice, corridors `pitch` m wide."""
    size = cells * pitch
    spec = SceneSpec("heldout-maze", (-0.2, size + 0.2, -0.2, size + 0.2), 0.05)
    for cx, cy, w, h in ((size / 2, 0, size + 0.08, 0.08), (size / 2, size, size + 0.08, 0.08),
                         (0, size / 2, 0.08, size + 0.08), (size, size / 2, 0.08, size + 0.08)):
        _box(spec, cx, cy, w, h)
    seen = np.zeros((cells, cells), bool)
    open_walls = set()
    stack = [(0, 0)]
    seen[0, 0] = True
    while stack:
        cx, cy = stack[-1]
        nbrs = [(cx + dx, cy + dy) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
                if 0 <= cx + dx < cells and 0 <= cy + dy < cells and not seen[cx + dx, cy + dy]]
        if not nbrs:
            stack.pop()
            continue
        nx, ny = nbrs[rng.integers(len(nbrs))]
        open_walls.add(frozenset(((cx, cy), (nx, ny))))
        seen[nx, ny] = True
        stack.append((nx, ny))
    t = 0.08
    for i in range(cells):
        for j in range(cells):
            if i + 1 < cells and frozenset(((i, j), (i + 1, j))) not in open_walls:
                _box(spec, (i + 1) * pitch, (j + 0.5) * pitch, t, pitch + t)
            if j + 1 < cells and frozenset(((i, j), (i, j + 1))) not in open_walls:
                _box(spec, (i + 0.5) * pitch, (j + 1) * pitch, pitch + t, t)
    return spec


def warehouse(rng: np.random.Generator, rack: tuple[float, float] = (14.0, 1.6), aisle: float = 3.4) -> SceneSpec:
    """Racks of `rack` size in columns, aisles `aisle` m wide, a few pallets, a terrain patch (a wet floor)."""
    spec = SceneSpec("heldout-warehouse", (0.0, 50.0, 0.0, 40.0), 0.1)
    y = 4.0
    while y + rack[1] < 36.0:
        for x0 in (4.0, 4.0 + rack[0] + 5.0):
            if x0 + rack[0] < 47.0:
                _box(spec, x0 + rack[0] / 2, y + rack[1] / 2, rack[0], rack[1])
        y += rack[1] + aisle
    for _ in range(5):
        _box(spec, rng.uniform(3, 47), rng.uniform(1.0, 2.5), 1.2, 1.0, rng.uniform(0, math.pi / 2))
    spec.terrain.append(({"center": [25.0, 38.0], "size": [10.0, 2.5]}, 4.0))
    return spec


def raster_warehouse(rng: np.random.Generator, shape: tuple[int, int] = (1200, 1600), res: float = 0.05,
                     ) -> np.ndarray:
    """A raster warehouse (True = blocked, row 0 at the bottom): racks of other sizes than the project's."""
    rows, cols = shape
    blocked = np.zeros(shape, bool)
    blocked[:4, :] = blocked[-4:, :] = blocked[:, :4] = blocked[:, -4:] = True
    rack_w, rack_h, gap = int(9.0 / res), int(1.1 / res), int(2.6 / res)
    y = int(4.0 / res)
    while y + rack_h < rows - int(4.0 / res):
        x = int(4.0 / res)
        while x + rack_w < cols - int(4.0 / res):
            blocked[y:y + rack_h, x:x + rack_w] = True
            x += rack_w + int(3.5 / res)
        y += rack_h + gap
    for _ in range(12):                                    # loose pallets in the cross aisles
        cy, cx = rng.integers(0, rows - 30), rng.integers(0, cols - 30)
        blocked[cy:cy + 20, cx:cx + 20] = True
    return blocked


def raster_rooms(rng: np.random.Generator, shape: tuple[int, int] = (300, 420)) -> np.ndarray:
    """A raster office: rooms by walls with door gaps and random blobs (True = blocked, row 0 bottom)."""
    rows, cols = shape
    blocked = np.zeros(shape, bool)
    blocked[:3, :] = blocked[-3:, :] = blocked[:, :3] = blocked[:, -3:] = True
    for x in range(70, cols - 20, 70):
        blocked[:, x:x + 3] = True
        for _ in range(2):
            d = rng.integers(10, rows - 30)
            blocked[d:d + 18, x:x + 3] = False
    for y in (100, 200):
        blocked[y:y + 3, :] = True
        for x0 in range(10, cols - 30, 70):
            d = x0 + rng.integers(5, 45)
            blocked[y:y + 3, d:d + 18] = False
    for _ in range(25):
        cy, cx, r = rng.integers(10, rows - 10), rng.integers(10, cols - 10), rng.integers(2, 7)
        yy, xx = np.ogrid[:rows, :cols]
        blocked |= (yy - cy) ** 2 + (xx - cx) ** 2 <= r * r
    return blocked


def write_image(blocked: np.ndarray, path: Path) -> Path:
    """Write a raster as PNG or PGM (dark = blocked, image row 0 = the top of the map)."""
    from PIL import Image

    pixels = np.where(blocked[::-1], 0, 255).astype(np.uint8)
    Image.fromarray(pixels, mode="L").save(path)
    return path
