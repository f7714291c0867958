"""How much does the OMPL terrain objective cost against path length, for the same iterations?

Runs RRT* with an iteration budget on a terrain scene (examples/scenes/door.toml by default)
four ways, interleaved in one process (same seeds), and prints median wall and CPU times and
ratios:
  readable  the world's readable exact integral (FclWorld.terrain_segment_cost, navfw.terrain_integral)
  compiled  the compiled exact integral (navfw.grid.terrain_kernel via CompiledTerrain): the default
  py-length a Python motionCost that returns the Euclidean length: the same tree as `length`,
            so py-length / length is what any objective called back from C++ costs (floor)
  length    the same scene planned on path length (OMPL's C++ objective, terrain ignored)
The costs found must be identical in the two terrain variants (bit-identical objective).
Each run's motionCost calls (terrain variants) and motion checks are printed too.
Then compiled and length run once more with the planner's default time_limit (1 s)
and budgets of --check-iterations and --iterations, to show which budget stopped each
(`stopped_by`) and how many iterations it did.

    python benchmarks/ompl_terrain_objective.py [--iterations 1500] [--scene FILE] [--repeat 1]
                                                [--check-iterations 500] [--skip-readable]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import navfw
from navfw.ompl import callbacks

ROOT = Path(__file__).resolve().parents[1]
VARIANTS = ("readable", "compiled", "py-length", "length")
CALLS = [0]


def timed(world, iterations: int, seed: int, start, goal, time_limit: float | None = 600.0):
    settings = {"iterations": iterations}
    if time_limit is not None:
        settings["time_limit"] = time_limit
    planner = navfw.create("planner", "rrtstar", **settings)
    wall, cpu = time.perf_counter(), time.process_time()
    plan = planner.plan(world, start, goal, seed=seed)
    return time.perf_counter() - wall, time.process_time() - cpu, plan


class Variant:
    """Switch the objective's fast paths off for one run (monkeypatching the class lookups):
    the objective's motionCost is the closure `CompiledTerrain.cost_function` returns."""

    def __init__(self, name: str, count: bool = False) -> None:
        self.name = name
        self.count = count
        self.saved = (callbacks.CompiledTerrain.of, callbacks.CompiledTerrain.cost_function)

    def __enter__(self) -> None:
        real = callbacks.CompiledTerrain.cost_function
        if self.name == "readable":
            callbacks.CompiledTerrain.of = classmethod(lambda cls, w: None)
        if self.name == "py-length":
            hypot = math.hypot

            def length_function(compiled, read, wrap):
                return lambda a, b: wrap(hypot(read(b, 0) - read(a, 0), read(b, 1) - read(a, 1)))
            callbacks.CompiledTerrain.cost_function = length_function
        elif self.count and self.name != "length":
            def counting_function(compiled, read, wrap):
                motion_cost = real(compiled, read, wrap)

                def counted(a, b):
                    CALLS[0] += 1
                    return motion_cost(a, b)
                return counted
            callbacks.CompiledTerrain.cost_function = counting_function
        CALLS[0] = 0

    def __exit__(self, *exc) -> None:
        (callbacks.CompiledTerrain.of, callbacks.CompiledTerrain.cost_function) = self.saved


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=1500)
    parser.add_argument("--scene", default=str(ROOT / "examples/scenes/door.toml"))
    parser.add_argument("--start", default="1,1")
    parser.add_argument("--goal", default="9,7")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--skip-readable", action="store_true", help="leave out the readable run")
    parser.add_argument("--check-iterations", type=int, default=500,
                        help="a budget that fits the default time limit on path length")
    args = parser.parse_args()
    start = tuple(float(v) for v in args.start.split(","))
    goal = tuple(float(v) for v in args.goal.split(","))
    world = navfw.create("world", "scene", file=args.scene)
    plain_world = navfw.create("world", "scene", file=args.scene)
    plain_world.__class__ = type("NoTerrain", (type(world),), {"has_terrain": False})
    names = [v for v in VARIANTS if not (args.skip_readable and v == "readable")]
    timed(world, 50, 1, start, goal)             # load OMPL, build the mask, load the kernel
    timed(plain_world, 50, 1, start, goal)
    wall = {k: [] for k in names}
    cpu = {k: [] for k in names}
    costs: dict[str, list[float]] = {k: [] for k in names}
    checks: dict[str, list[int]] = {k: [] for k in names}
    for seed in range(1, args.repeat + 1):
        for name in names:
            with Variant(name):
                w, c, plan = timed(plain_world if name == "length" else world, args.iterations,
                                   seed, start, goal)
            wall[name].append(w)
            cpu[name].append(c)
            costs[name].append(plan.cost)
            checks[name].append(plan.stats.motion_checks)
    with Variant("compiled", count=True):     # untimed: the objective's calls on seed 1
        timed(world, args.iterations, 1, start, goal)
    calls = CALLS[0]
    med_wall = {k: statistics.median(v) for k, v in wall.items()}
    med_cpu = {k: statistics.median(v) for k, v in cpu.items()}
    print(f"RRT* {args.iterations} iterations on {Path(args.scene).name}, {args.repeat} seed(s), "
          f"interleaved; median times")
    print(f"  {'':9s} {'wall s':>8s} {'cpu s':>8s} {'cpu / length':>13s} {'motion checks':>14s}")
    for k in names:
        print(f"  {k:9s} {med_wall[k]:8.2f} {med_cpu[k]:8.2f} {med_cpu[k] / med_cpu['length']:12.2f}x "
              f"{statistics.median(checks[k]):14.0f}")
    print(f"  the terrain objective's motionCost ran {calls} times (seed 1); compiled - length = "
          f"{(med_cpu['compiled'] - med_cpu['length']) / max(calls, 1) * 1e6:.1f} us per call")
    if "readable" in names:
        print(f"  readable / compiled = {med_cpu['readable'] / med_cpu['compiled']:.1f}x (cpu)")
    print(f"  compiled / py-length = {med_cpu['compiled'] / med_cpu['py-length']:.2f}x; "
          f"compiled / length = {med_cpu['compiled'] / med_cpu['length']:.2f}x (cpu), "
          f"{med_wall['compiled'] / med_wall['length']:.2f}x (wall)")
    terrain = [k for k in names if k not in ("length", "py-length")]
    same = all(costs[k] == costs["compiled"] for k in terrain)
    print(f"  same costs in {', '.join(terrain)}: {same} ({costs['compiled']})")
    for budget in sorted({args.check_iterations, args.iterations}):
        print(f"With the planner's default time_limit and {budget} iterations, seed 1:")
        for name in ("compiled", "length"):
            with Variant(name):
                w, _, plan = timed(plain_world if name == "length" else world, budget, 1,
                                   start, goal, time_limit=None)
            print(f"  {name:9s} stopped by {plan.stats.extra.get('stopped_by')}, "
                  f"{plan.stats.iterations} iterations, {w:.2f} s wall")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
