"""The queries of a benchmark world: built-in cases, explicit pairs, seeded random pairs, .scen.

Random pairs are drawn from their own seed (not the run seed), so every planner and every seed
sees the same pairs; a pair is valid when both ends are free and in one connected free region.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from navfw.errors import BadInput
from navfw.pose import Pose


@dataclass(frozen=True)
class QuerySpec:
    """One entry of a world's `queries` list (exactly one of its kinds is set)."""

    kind: str                       # "cases", "pair", "random", "scen"
    cases: tuple[str, ...] = ()     # kind "cases": () means every built-in case
    name: str = ""                  # kind "pair"
    start: tuple[float, ...] | None = None      # a Pose: (x, y) with an optional heading
    goal: tuple[float, ...] | None = None
    count: int = 0                  # kind "random"
    seed: int = 0
    min_distance: float = 0.0
    scen: str = ""                  # kind "scen"
    limit: int = 0
    buckets: tuple[int, ...] = ()


@dataclass(frozen=True)
class Query:
    """One (start, goal) of a world, under a name unique within the world (poses: a heading
    is kept when the case or the pair gives one)."""

    name: str
    start: tuple[float, ...]
    goal: tuple[float, ...]
    case: str | None = None                 # a built-in case (its world parameters apply)
    optimal: float | None = None            # the known optimal length (.scen files)
    world_params: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class ScenEntry:
    """One line of a MovingAI .scen file."""

    bucket: int
    map_name: str
    width: int
    height: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal: float


def read_scen(path: str | Path) -> list[ScenEntry]:
    """Parse a MovingAI .scen file (version 1): tab-separated lines after the version line."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except OSError as exc:
        raise BadInput(f"{path}: cannot read the scenario file ({exc.strerror})") from None
    if not lines or not lines[0].lower().startswith("version"):
        raise BadInput(f"{path}: not a MovingAI .scen file (no 'version' line)")
    entries = []
    for n, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        parts = line.split("\t") if "\t" in line else line.split()
        if len(parts) != 9:
            raise BadInput(f"{path}: line {n}: expected 9 fields (bucket map width height "
                           f"sx sy gx gy optimal), got {len(parts)}")
        try:
            b, w, h, sx, sy, gx, gy = (int(parts[i]) for i in (0, 2, 3, 4, 5, 6, 7))
            opt = float(parts[8])
        except ValueError:
            raise BadInput(f"{path}: line {n}: malformed number in {line!r}") from None
        entries.append(ScenEntry(b, parts[1], w, h, (sx, sy), (gx, gy), opt))
    return entries


def scen_map_path(scen: str | Path) -> Path:
    """The .map file a .scen refers to, looked up next to the .scen file."""
    entries = read_scen(scen)
    if not entries:
        raise BadInput(f"{scen}: the scenario file lists no queries")
    return Path(scen).parent / Path(entries[0].map_name).name


def expand(spec: QuerySpec, world_cls: type, world: Any, radius: float = 0.0) -> list[Query]:
    """The concrete queries of one query spec on a built world."""
    if spec.kind == "cases":
        # the class's cases, or those a world reads from its file (a scene's [[case]] tables)
        cases = world_cls.cases or getattr(world, "cases", None) or {}
        names = spec.cases or tuple(cases)
        if not names:
            raise BadInput(f"world {world_cls.name!r} has no built-in cases; give start/goal, "
                           "random or scen queries")
        out = []
        for name in names:
            if name not in cases:
                raise BadInput(f"world {world_cls.name!r} has no case {name!r} "
                               f"(cases: {', '.join(cases)})")
            case = cases[name]
            out.append(Query(name, Pose.of(case.start), Pose.of(case.goal), case=name,
                             world_params=dict(case.world_params)))
        return out
    if spec.kind == "pair":
        return [Query(spec.name, spec.start, spec.goal)]
    if spec.kind == "random":
        return random_pairs(world, spec.count, spec.seed, spec.min_distance, radius)
    return scen_queries(spec.scen, spec.limit, spec.buckets)


def scen_queries(path: str | Path, limit: int = 0, buckets: tuple[int, ...] = ()) -> list[Query]:
    """Queries of a .scen file: cell (x, y) is the point (x + 0.5, y + 0.5); optimum recorded."""
    out = []
    stem = Path(path).stem
    for i, e in enumerate(read_scen(path)):
        if buckets and e.bucket not in buckets:
            continue
        out.append(Query(f"{stem}#{i}", (e.start[0] + 0.5, e.start[1] + 0.5),
                         (e.goal[0] + 0.5, e.goal[1] + 0.5), optimal=e.optimal))
        if limit and len(out) >= limit:
            break
    return out


def random_pairs(world: Any, count: int, seed: int, min_distance: float = 0.0,
                 radius: float = 0.0, max_tries: int = 100000) -> list[Query]:
    """`count` pairs of free points, connected in the world's grid, at least `min_distance` apart."""
    rng = np.random.default_rng(seed)
    grid = world.occupancy(None, radius)
    region = _components(grid.blocked)
    b = world.bounds
    out: list[Query] = []
    tries = 0
    while len(out) < count:
        tries += 1
        if tries > max_tries:
            raise BadInput(f"found only {len(out)} of {count} random valid pairs in {max_tries} tries "
                           f"(min_distance {min_distance:g} too large, or too few free cells?)")
        xs = rng.uniform(b.xmin, b.xmax, 2)
        ys = rng.uniform(b.ymin, b.ymax, 2)
        start, goal = (float(xs[0]), float(ys[0])), (float(xs[1]), float(ys[1]))
        if math.dist(start, goal) < min_distance:
            continue
        if not (world.is_free(start, radius) and world.is_free(goal, radius)):
            continue
        cs, cg = grid.cell_of(*start), grid.cell_of(*goal)
        if not (grid.in_grid(*cs) and grid.in_grid(*cg)):
            continue
        rs, rg = region[cs[1], cs[0]], region[cg[1], cg[0]]
        if rs < 0 or rs != rg:
            continue
        out.append(Query(f"random{seed}-{len(out)}", start, goal))
    return out


def _components(blocked: np.ndarray) -> np.ndarray:
    """8-connected component label of every free cell (-1 for blocked cells)."""
    try:
        from scipy import ndimage
    except ImportError:
        return _components_bfs(blocked)
    labels, _ = ndimage.label(~blocked, structure=np.ones((3, 3), dtype=int))
    return np.where(blocked, -1, labels).astype(np.int64)


def _components_bfs(blocked: np.ndarray) -> np.ndarray:
    ny, nx = blocked.shape
    labels = np.full(blocked.shape, -1, dtype=np.int64)
    current = 0
    for y0, x0 in np.argwhere(~blocked):
        if labels[y0, x0] >= 0:
            continue
        labels[y0, x0] = current
        queue = deque([(y0, x0)])
        while queue:
            y, x = queue.popleft()
            for dy in (-1, 0, 1):
                for dx in (-1, 0, 1):
                    yy, xx = y + dy, x + dx
                    if 0 <= yy < ny and 0 <= xx < nx and not blocked[yy, xx] and labels[yy, xx] < 0:
                        labels[yy, xx] = current
                        queue.append((yy, xx))
        current += 1
    return labels
