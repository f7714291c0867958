"""How many disc-robot paths on grid worlds overlap a blocked planning cell (shapely as the judge).

    python benchmarks/grid_disc_paths.py [--queries 20] [--seed 0] [--planners astar jps ...]

Worlds: generated random-block rasters (image world, 0.1 m cells) and, when present, MovingAI
maps from /work/shared/movingai (1 m cells). For each (world, disc radius) it draws random
queries whose endpoints the world calls free, plans with each planner through Planner.plan, and
judges every solved path with shapely against the planning grid's blocked cells as closed
squares: a path overlaps when a segment between consecutive rows comes closer than the radius
(less 1e-9 m) to a blocked square. No navfw collision code judges. It also prints how many of
those paths the world's own check (navfw.check_path, the runner's plan check) flags.

Measured 09:26 UTC (15 queries per row; endpoints drawn where the world's pose_free says free):
before the exact disc test astar 66/137 solved paths overlapped, jps 0/136, theta-star 78/137,
rrtconnect 104/136, rrtstar 64/90 (up to 4.9 cm on 0.1 m cells, 50 cm on 1 m MovingAI cells),
check_path flagging none; after it 0 of 90, 89, 58, 132 and 75.
"""

from __future__ import annotations

import argparse
import os
import struct
import sys
import tempfile
import zlib

import numpy as np
import shapely
from shapely.geometry import LineString, Point

import navfw

MOVINGAI = "/work/shared/movingai"
DEFAULT_PLANNERS = ("astar", "jps", "theta-star", "rrtconnect", "rrtstar")


def write_png(path: str, dark: np.ndarray) -> None:
    """A greyscale PNG of `dark` (True = black), row 0 at the top."""
    rows = np.where(dark, 0, 255).astype(np.uint8)
    raw = b"".join(b"\x00" + row.tobytes() for row in rows)

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    head = struct.pack(">IIBBBBB", rows.shape[1], rows.shape[0], 8, 0, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", head) + chunk(b"IDAT", zlib.compress(raw))
                + chunk(b"IEND", b""))


def generated_raster(directory: str, seed: int, n: int = 80, blocks: int = 60) -> str:
    """A PNG with `blocks` random rectangles and single pixels on an n x n canvas."""
    rng = np.random.default_rng(seed)
    dark = np.zeros((n, n), dtype=bool)
    for _ in range(blocks):
        x, y = rng.integers(0, n, 2)
        w, h = rng.integers(1, 7, 2)
        dark[y:y + h, x:x + w] = True
    dark[rng.random((n, n)) < 0.01] = True
    path = os.path.join(directory, f"raster-{seed}.png")
    write_png(path, dark)
    return path


class SquaresOracle:
    """The planning grid's blocked cells as closed shapely squares (an STRtree)."""

    def __init__(self, grid) -> None:
        iy, ix = np.nonzero(grid.blocked)
        x0 = grid.xmin + ix * grid.resolution
        y0 = grid.ymin + iy * grid.resolution
        self.squares = shapely.box(x0, y0, x0 + grid.resolution, y0 + grid.resolution)
        self.tree = shapely.STRtree(self.squares)

    def path_overlap(self, path: np.ndarray, radius: float) -> float:
        """The deepest overlap (radius - distance, m) of the swept disc along the path, 0 if none."""
        pts = np.asarray(path, dtype=float)[:, :2]
        geom = Point(pts[0]) if len(pts) == 1 else LineString(pts)
        near = self.tree.query(geom, predicate="dwithin", distance=max(radius - 1e-9, 0.0))
        if not len(near):
            return 0.0
        gap = float(np.min(shapely.distance(self.squares[near], geom)))
        return radius - gap if gap < radius - 1e-9 else 0.0


def worlds(directory: str, seed: int, movingai: list[str]):
    """(label, world, disc radii) to measure."""
    for k in range(2):
        png = generated_raster(directory, seed + k)
        yield (f"raster-{seed + k} 0.1 m", navfw.create("world", "image", file=png, resolution=0.1),
               (0.15, 0.25, 0.4))
    for name in movingai:
        path = os.path.join(MOVINGAI, name)
        if os.path.exists(path):
            yield name, navfw.create("world", "movingai", file=path), (0.5, 1.3)


def free_endpoints(world, footprint, rng, n: int):
    """n (start, goal) pairs the world's own pose query calls free, on generous queries."""
    q = world.queries(footprint)
    b = world.bounds
    out = []
    while len(out) < n:
        pts = []
        while len(pts) < 2:
            x, y = rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax)
            if q.pose_free(x, y, 0.0):
                pts.append((float(x), float(y)))
        out.append(tuple(pts))
    return out


def planner_for(name: str):
    if name in ("rrtconnect", "rrtstar"):
        return navfw.create("planner", name, time_limit=2.0)
    return navfw.create("planner", name)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--queries", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--planners", nargs="+", default=list(DEFAULT_PLANNERS))
    ap.add_argument("--maps", nargs="*", default=["den312d.map", "random-32-32-10.map",
                                                  "maze-128-128-10.map"])
    args = ap.parse_args(argv)
    print(f"{'world':28} {'disc':>5} {'planner':11} {'solved':>6} {'overlap':>7} "
          f"{'deepest':>8} {'check_path flags':>16}")
    totals: dict[str, list[int]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for label, world, radii in worlds(tmp, args.seed, args.maps):
            oracle = SquaresOracle(world.layers.planning)
            for radius in radii:
                disc = navfw.parse_footprint(f"disc:{radius}")
                rng = np.random.default_rng(args.seed)
                queries = free_endpoints(world, disc, rng, args.queries)
                for name in args.planners:
                    planner = planner_for(name)
                    solved = bad = flagged = 0
                    deepest = 0.0
                    for i, (a, b) in enumerate(queries):
                        plan = planner.plan(world, a, b, footprint=disc, seed=i)
                        if plan.status.value != "solved":
                            continue
                        solved += 1
                        depth = oracle.path_overlap(plan.path, radius)
                        bad += depth > 0
                        deepest = max(deepest, depth)
                        flagged += navfw.check_path(world, plan.path, disc).valid is False
                    t = totals.setdefault(name, [0, 0])
                    t[0] += solved
                    t[1] += bad
                    print(f"{label:28} {radius:5g} {name:11} {solved:6d} {bad:7d} "
                          f"{deepest * 100:6.2f}cm {flagged:16d}", flush=True)
    print("totals: " + ", ".join(f"{k} {v[1]}/{v[0]} overlap" for k, v in totals.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
