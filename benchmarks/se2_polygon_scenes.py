"""Hybrid-A* and the lattice on polygon scenes against the raster warehouse, side by side.

    python benchmarks/se2_polygon_scenes.py [--repeats 3] [--queries 12] [--planners lattice]

Polygon scenes: the `trust` suite's parking rows and warehouse (scene TOML, FCL world) with a
Bench-MR-sized car polygon (4.2 x 2.4 m, chamfered corners) and a 4 m turning radius, every
case of both files. Raster warehouse: benchmarks/hybrid_astar.py's seeded 75 m warehouse at
0.05 m (a grid world) with its 0.3 m disc robot and 0.73 m turning radius, the reference the
speed issue quotes (8-30 ms a plan). Every plan goes through the public API
(`Planner.plan`) on one planner per world; the first plan of a world and footprint builds
and caches its grids and masks (printed apart: "first"), the others reuse them (median of
--repeats, timed in rounds over every query of both sides, so that a change of the machine's
load falls on both alike). Prints per query time and path length, then for each planner the median time per
metre of path on each side and their ratio (polygon / raster; the target is <= 3), and the
cost of the first plan on the same world before and after the cache.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import navfw
from navfw.footprint import parse_footprint

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
SUITE = ROOT / "navfw" / "suites" / "trust"
CAR = parse_footprint("polygon:2.1,-0.9;2.1,0.9;1.8,1.2;-1.8,1.2;-2.1,0.9;-2.1,-0.9;"
                      "-1.8,-1.2;1.8,-1.2")
CAR_TURNING_RADIUS = 4.0


def timed(planner, world, start, goal, footprint) -> tuple[float, object]:
    """(seconds, plan) of one plan through the public API."""
    t = time.perf_counter()
    plan = planner.plan(world, start, goal, footprint=footprint)
    return time.perf_counter() - t, plan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--queries", type=int, default=12, help="raster warehouse queries")
    parser.add_argument("--planners", default="hybrid-astar,lattice")
    args = parser.parse_args()
    from hybrid_astar import RES, ROBOT_RADIUS, TURNING_RADIUS, Warehouse, queries
    from navfw.footprint import Disc

    names = args.planners.split(",")
    tasks = []      # (side, planner name, query label, planner, world, start, goal, footprint)
    raster = Warehouse(0)
    raster_queries = queries(raster, args.queries, 0)
    for name in names:
        for scene in ("parking-rows", "warehouse"):
            world = navfw.create("world", "scene", file=str(SUITE / f"{scene}.toml"))
            planner = navfw.create("planner", name, turning_radius=CAR_TURNING_RADIUS, time_limit=60.0)
            planner.warm_up(world)
            tasks += [("polygon", name, f"{scene}/{case}", planner, world, c.start, c.goal, CAR)
                      for case, c in world.cases.items()]
        planner = navfw.create("planner", name, turning_radius=TURNING_RADIUS, resolution=RES,
                               time_limit=60.0)
        planner.warm_up(raster)
        tasks += [("raster", name, f"warehouse75/q{i}", planner, raster, s, g, Disc(ROBOT_RADIUS))
                  for i, (s, g) in enumerate(raster_queries)]
    # The first plan of each task (building what its world and footprint cache), then
    # --repeats rounds over every task in turn, so that a change of the machine's load
    # falls on both sides alike.
    firsts = [timed(*t[3:]) for t in tasks]
    times: list[list[float]] = [[] for _ in tasks]
    plans = [plan for _, plan in firsts]
    for _ in range(args.repeats):
        for i, t in enumerate(tasks):
            el, plans[i] = timed(*t[3:])
            times[i].append(el)
    rows = [(t[0], t[1], t[2], first, statistics.median(ts), plan)
            for t, (first, _), ts, plan in zip(tasks, firsts, times, plans)]
    print(f"{'side':<8} {'planner':<13} {'query':<28} {'status':<8} {'length m':>9} "
          f"{'first ms':>9} {'cached ms':>10} {'ms/m':>7}")
    for side, name, q, first, med, plan in rows:
        length = plan.length if plan.solved else math.nan
        print(f"{side:<8} {name:<13} {q:<28} {plan.status.value:<8} {length:>9.1f} "
              f"{first * 1e3:>9.1f} {med * 1e3:>10.1f} {med * 1e3 / length if plan.solved else math.nan:>7.2f}")
    print()
    for name in names:
        per_m = {side: [med / plan.length for s, n, _, _, med, plan in rows
                        if s == side and n == name and plan.solved and plan.length > 0]
                 for side in ("polygon", "raster")}
        if not per_m["polygon"] or not per_m["raster"]:
            print(f"{name}: no solved plans on one side")
            continue
        poly, rast = statistics.median(per_m["polygon"]), statistics.median(per_m["raster"])
        firsts = [first for s, n, _, first, _, _ in rows if s == "polygon" and n == name]
        print(f"{name:<13} median ms per metre: polygon scenes {poly * 1e3:.3f}, raster warehouse "
              f"{rast * 1e3:.3f}; ratio {poly / rast:.2f} (target <= 3); polygon first plans "
              f"(building masks) median {statistics.median(firsts) * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
