"""How much faster is the OMPL terrain objective with the known-cost cell mask?

Runs RRT* with an iteration budget on a terrain scene (examples/scenes/door.toml by default)
three ways, side by side in one process, and prints the wall times and ratios:
  before   the terrain integral asking the world at every midpoint (the mask disabled)
  after    the terrain integral with navfw.planners.ompl.callbacks.PlainTerrain
  length   the same scene planned on path length (terrain ignored): the floor
The costs found before and after must be identical (same seed, bit-identical objective).

    python benchmarks/ompl_terrain_objective.py [--iterations 1500] [--scene FILE] [--repeat 1]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import navfw
from navfw.planners.ompl import callbacks

ROOT = Path(__file__).resolve().parents[1]


def timed(world, iterations: int, seed: int, start, goal):
    planner = navfw.create("planner", "rrtstar", iterations=iterations, time_limit=600.0)
    t = time.perf_counter()
    plan = planner.plan(world, start, goal, seed=seed)
    return time.perf_counter() - t, plan


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=1500)
    parser.add_argument("--scene", default=str(ROOT / "examples/scenes/door.toml"))
    parser.add_argument("--start", default="1,1")
    parser.add_argument("--goal", default="9,7")
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args()
    start = tuple(float(v) for v in args.start.split(","))
    goal = tuple(float(v) for v in args.goal.split(","))
    world = navfw.create("world", "scene", file=args.scene)
    plain_world = navfw.create("world", "scene", file=args.scene)
    plain_world.__class__ = type("NoTerrain", (type(world),), {"has_terrain": False})
    real_of = callbacks.PlainTerrain.of
    times = {"before": [], "after": [], "length": []}
    costs = {}
    for seed in range(1, args.repeat + 1):
        callbacks.PlainTerrain.of = classmethod(lambda cls, w: None)
        try:
            t, plan = timed(world, args.iterations, seed, start, goal)
        finally:
            callbacks.PlainTerrain.of = real_of
        times["before"].append(t)
        costs.setdefault("before", []).append(plan.cost)
        t, plan = timed(world, args.iterations, seed, start, goal)
        times["after"].append(t)
        costs.setdefault("after", []).append(plan.cost)
        stopped = plan.stats.extra.get("stopped_by")
        t, _ = timed(plain_world, args.iterations, seed, start, goal)
        times["length"].append(t)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"RRT* {args.iterations} iterations on {Path(args.scene).name}, {args.repeat} seed(s); "
          f"median wall time, stopped by {stopped}")
    for k in ("before", "after", "length"):
        print(f"  {k:7s} {med[k]:8.2f} s")
    print(f"  before / after = {med['before'] / med['after']:.1f}x; "
          f"after / length = {med['after'] / med['length']:.1f}x")
    same = costs["before"] == costs["after"]
    print(f"  same costs before and after: {same} ({costs['after']})")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
