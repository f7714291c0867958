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

With --per-call it instead prints where one motionCost call's time goes: objective bodies of
growing work called from OMPL's C++ (PathGeometric.cost calls motionCost once per pair of
consecutive states) on a random walk of 2.3 m steps (RRT*'s median motion on door.toml), CPU
time per call, the best of 7 rounds.

    python benchmarks/ompl_terrain_objective.py [--iterations 1500] [--scene FILE] [--repeat 1]
                                                [--check-iterations 500] [--skip-readable]
                                                [--per-call]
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


def per_call(world, states: int = 20000, rounds: int = 7) -> None:
    """Microseconds per motionCost called from C++ for objective bodies of growing work."""
    import numpy as np
    from ompl import base as ob, geometric as og

    from navfw.grid import terrain_kernel
    from navfw.ompl import query as omplquery, spaces
    from navfw.types import Problem

    b = world.bounds
    problem = Problem(world, (b.xmin, b.ymin), (b.xmax, b.ymax))
    query = omplquery.build_query(problem, None, spaces.SpaceChoice("r2", 0.0), 0.0)
    si, space = query.si, query.si.getStateSpace()
    rng = np.random.default_rng(0)
    path, state = og.PathGeometric(si), space.allocState()
    x, y = rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax)
    while path.getStateCount() < states:         # a random walk of 2.3 m steps in the bounds
        angle = rng.uniform(0, 2 * math.pi)
        nx, ny = x + 2.3 * math.cos(angle), y + 2.3 * math.sin(angle)
        if b.xmin <= nx <= b.xmax and b.ymin <= ny <= b.ymax:
            x, y = nx, ny
            state[0], state[1] = x, y
            path.append(state)
    cost, hypot, value = ob.Cost, math.hypot, space.getValueAddressAtIndex
    compiled = callbacks.CompiledTerrain.of(world)
    dispatcher, entry, packed = terrain_kernel.segment_cost, compiled.segment_kernel, compiled.packed
    made = cost(1.0)

    def objective(body):
        return type("Body", (ob.OptimizationObjective,), {"motionCost": body})(si)

    bodies = {
        "OMPL's C++ PathLengthOptimizationObjective": ob.PathLengthOptimizationObjective(si),
        "Python entry only (returns a made Cost)": objective(lambda o, a, c: made),
        "+ 4 reads space.getValueAddressAtIndex(s, i)": objective(
            lambda o, a, c: (value(a, 0), value(a, 1), value(c, 0), value(c, 1)) and made),
        "+ 4 reads s[i]": objective(lambda o, a, c: (a[0], a[1], c[0], c[1]) and made),
        "py-length: s[i], math.hypot, Cost": objective(
            lambda o, a, c: cost(hypot(c[0] - a[0], c[1] - a[1]))),
        "the kernel on every call, by numba's dispatcher": objective(lambda o, a, c: cost(dispatcher(
            a[0], a[1], c[0], c[1], hypot(c[0] - a[0], c[1] - a[1]), packed))),
        "the kernel on every call, by its compiled entry": objective(lambda o, a, c: cost(entry(
            a[0], a[1], c[0], c[1], hypot(c[0] - a[0], c[1] - a[1]), packed))),
        "navfw's TerrainObjective": query.objective,
    }
    times = {k: [] for k in bodies}
    for _ in range(rounds):
        for name, body in bodies.items():
            started = time.process_time()
            path.cost(body)
            times[name].append((time.process_time() - started) / (states - 1) * 1e6)
    print(f"motionCost called from C++ on {states - 1} motions of 2.3 m (CPU us per call, best of "
          f"{rounds})\n| objective body | us per call |\n|---|---|")
    for name in bodies:
        print(f"| {name} | {min(times[name]):.2f} |")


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
    parser.add_argument("--per-call", action="store_true",
                        help="only where one motionCost call's time goes (see above)")
    args = parser.parse_args()
    if args.per_call:
        per_call(navfw.create("world", "scene", file=args.scene))
        return 0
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
