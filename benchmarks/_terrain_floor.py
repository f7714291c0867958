"""Direct-OMPL terrain floors, set up without navfw's terrain code: a cost raster read from the
scene file itself (navfw only splits its one-line `a = 1; b = 2` statements), and minimal Python
OMPL objectives (the length; the midpoint rule on the raster).

Used by benchmarks/ompl_floors.py to ask what any Python objective called back from OMPL's C++
costs, and what the simplest correct terrain objective written with numpy costs.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np


@dataclass(frozen=True)
class CostRaster:
    """Terrain cost per cell (row 0 at ymin), cells of `resolution` from (xmin, ymin)."""

    cost: np.ndarray
    xmin: float
    ymin: float
    resolution: float


def inside_polygon(x: np.ndarray, y: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """Even-odd test of points (x, y) against the closed ring (N, 2)."""
    inside = np.zeros(x.shape, dtype=bool)
    for (x0, y0), (x1, y1) in zip(ring, np.roll(ring, -1, axis=0)):
        crosses = (y0 > y) != (y1 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            at = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
        inside ^= crosses & (x < at)
    return inside


def inside_shape(entry: dict[str, Any], x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Points of (x, y) inside one scene-file shape table (box with angle, circle, polygon)."""
    kind = entry["shape"]
    if kind == "circle":
        (cx, cy), r = entry["center"], entry["radius"]
        return np.hypot(x - cx, y - cy) < r
    if kind == "box":
        (cx, cy), (w, h) = entry["center"], entry["size"]
        c, s = math.cos(entry.get("angle", 0.0)), math.sin(entry.get("angle", 0.0))
        u, v = (x - cx) * c + (y - cy) * s, -(x - cx) * s + (y - cy) * c
        return (np.abs(u) < w / 2) & (np.abs(v) < h / 2)
    if kind == "polygon":
        inside = inside_polygon(x, y, np.asarray(entry["points"], dtype=float))
        for hole in entry.get("holes", []):
            inside &= ~inside_polygon(x, y, np.asarray(hole, dtype=float))
        return inside
    raise SystemExit(f"terrain floor: no raster rule for shape {kind!r}")


def scene_raster(path: Path) -> CostRaster:
    """The scene file's terrain costs at its cell centres: the highest cost of the regions
    holding a centre, at least 1 (the file's `resolution`, 0.1 m when it has none)."""
    from navfw.scene.scenefile import split_statements   # the file syntax only: ';' = newline

    data = tomllib.loads(split_statements(Path(path).read_text()))
    xmin, xmax, ymin, ymax = (float(v) for v in data["bounds"])
    res = float(data.get("resolution", 0.1))
    nx, ny = math.ceil((xmax - xmin) / res), math.ceil((ymax - ymin) / res)
    x, y = np.meshgrid(xmin + (np.arange(nx) + 0.5) * res, ymin + (np.arange(ny) + 0.5) * res)
    cost = np.ones((ny, nx))
    for entry in data.get("terrain", []):
        inside = inside_shape(entry, x, y)
        cost[inside] = np.maximum(cost[inside], float(entry["cost"]))
    return CostRaster(cost, xmin, ymin, res)


def without_terrain(text: str) -> str:
    """A scene file's text with its [[terrain]] tables left out."""
    out, skipping = [], False
    for line in text.splitlines():
        header = line.strip()
        if header.startswith("["):
            skipping = header == "[[terrain]]"
        if not skipping:
            out.append(line)
    return "\n".join(out) + "\n"


def python_length_objective(si: Any) -> Any:
    """The least a Python objective does: motionCost returns the Euclidean length."""
    from ompl import base as ob

    cost, hypot = ob.Cost, math.hypot

    class PythonLength(ob.OptimizationObjective):
        def motionCost(self, a: Any, b: Any) -> Any:  # noqa: N802 - OMPL's name
            return cost(hypot(b[0] - a[0], b[1] - a[1]))

    return PythonLength(si)


def numpy_terrain_objective(raster: CostRaster) -> Any:
    """si -> an objective whose motionCost is the midpoint rule on the raster with numpy:
    ceil(length / resolution) equal pieces, each costed by the cell holding its midpoint."""
    from ompl import base as ob

    cost_of, hypot = ob.Cost, math.hypot
    cells, res = raster.cost, raster.resolution
    ny, nx = cells.shape
    xmin, ymin = raster.xmin, raster.ymin

    class NumpyTerrain(ob.OptimizationObjective):
        def stateCost(self, s: Any) -> Any:  # noqa: N802
            ix = min(max(int((s[0] - xmin) / res), 0), nx - 1)
            iy = min(max(int((s[1] - ymin) / res), 0), ny - 1)
            return cost_of(float(cells[iy, ix]))

        def motionCost(self, a: Any, b: Any) -> Any:  # noqa: N802
            ax, ay, bx, by = a[0], a[1], b[0], b[1]
            length = hypot(bx - ax, by - ay)
            n = max(1, math.ceil(length / res))
            t = (np.arange(n) + 0.5) / n
            ix = np.clip(((ax + (bx - ax) * t - xmin) / res).astype(np.intp), 0, nx - 1)
            iy = np.clip(((ay + (by - ay) * t - ymin) / res).astype(np.intp), 0, ny - 1)
            return cost_of(float(cells[iy, ix].sum()) * length / n)

    return NumpyTerrain
