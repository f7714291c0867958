"""One trivial grid plan, step by step: what `Planner.plan` costs beyond its compiled kernel.

    python benchmarks/grid_plan_steps.py [--planner astar] [--map den312d] [--profile]

Plans between two neighbouring free cells of a MovingAI map (/work/shared/movingai, else
tests/data/den312d.map), so the search itself is a few microseconds and what remains is the
per-plan glue. Times each step of the generic chain (plan_problem -> validate -> solve ->
search -> to_plan, what a plan takes where the fused call does not apply) on its own, then
the fused path (navfw.grid.fused: one compiled call per plan) and that call alone, then the
whole `Planner.plan` and the bare kernel (the family's compiled search and path trace,
benchmarks/_grid_kernels.py), and prints plan - kernel: the overhead the target (<= 20 us) is
about. Times are the thread's CPU time (other processes' load does not count), the best of 40
batches of 250 calls. `--profile` adds cProfile's top entries over 10,000 plans.
"""

from __future__ import annotations

import argparse
import cProfile
import math
import pstats
import time
from pathlib import Path

import numpy as np

import navfw
from _grid_kernels import kernel_call
from navfw import contract
from navfw.defaults import endpoint_pose, validate_endpoints
from navfw.grid import compiled_search, core_choice
from navfw.grid.planner import native_endpoints, to_plan
from navfw.grid.search import SQRT2
from navfw.interfaces import Planner
from navfw.types import Problem

TARGET_US = 20.0


def per_call_us(fn, batches: int = 40, per: int = 250) -> float:
    """The fastest batch's thread CPU time per call, in microseconds."""
    best = math.inf
    for _ in range(batches):
        t0 = time.thread_time()
        for _ in range(per):
            fn()
        best = min(best, (time.thread_time() - t0) / per)
    return best * 1e6


def neighbours(grid) -> tuple[tuple[int, int], tuple[int, int]]:
    """The first two horizontally adjacent free cells."""
    free = ~grid.blocked
    iy, ix = np.argwhere(free[:, :-1] & free[:, 1:])[0]
    return (int(ix), int(iy)), (int(ix) + 1, int(iy))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--planner", default="astar")
    parser.add_argument("--map", default="den312d")
    parser.add_argument("--profile", action="store_true")
    args = parser.parse_args()
    core_choice.set_mode("compiled")
    path = Path("/work/shared/movingai") / f"{args.map}.map"
    if not path.is_file():
        path = Path(__file__).resolve().parents[1] / "tests" / "data" / "den312d.map"
    world = navfw.create("world", "movingai", file=str(path))
    grid = world.occupancy(None)
    planner = navfw.create("planner", args.planner, diagonal_cost=SQRT2, corner_cutting=False)
    planner.warm_up(world)
    s, g = neighbours(grid)
    ps, pg = grid.center(*s), grid.center(*g)
    start, goal = endpoint_pose("start", ps), endpoint_pose("goal", pg)
    problem = Problem(world, start, goal, 0.0, 0, None)
    result = planner.search(grid, s, g)
    plan = to_plan(result, grid)
    fused = planner.__dict__.get("_fused") if planner.plan(world, ps, pg).solved else None
    steps = {
        "the generic path, step by step:": None,
        "  endpoints as Poses (x2)": lambda: (endpoint_pose("start", ps), endpoint_pose("goal", pg)),
        "  Problem": lambda: Problem(world, start, goal, 0.0, 0, None),
        "  endpoint check (validate)": lambda: native_endpoints(planner, problem),
        "    the generic check it replaces": lambda: validate_endpoints(problem),
        "  search options (deadline)": planner.options,
        "  planner.search(grid, cells)": lambda: planner.search(grid, s, g),
        "  to_plan (path, stats, drawing)": lambda: to_plan(result, grid),
        "  contract check": lambda: contract.plan(planner, plan),
        "  solve (validated problem)": lambda: (planner.validate(problem), planner.solve(problem)),
        "  Planner.plan_problem": lambda: Planner.plan_problem(planner, problem),
        "the fused path (navfw.grid.fused):": None,
        "  plan_problem": lambda: planner.plan_problem(problem),
    }
    if fused is not None:
        ws = compiled_search.workspace(fused.core.workspace, len(fused.blocked), fused.core.indexed)
        steps["  of it the one compiled call"] = lambda: fused.kernel.plan(
            fused.blocked, fused.extra, fused.ints, fused.floats, ps[0], ps[1], pg[0], pg[1],
            fused.core.chunk, False, ws.ibuf, ws.g, ws.heap, ws.st)
    print(f"{args.planner} on {path.stem}, cells {s} -> {g}; thread CPU time per call"
          f"{'' if fused is not None else ' (no fused call here: plan takes the generic path)'}")
    for name, fn in steps.items():
        print(f"  {name:36s} {per_call_us(fn):7.2f} us" if fn is not None else f"  {name}")
    whole = per_call_us(lambda: planner.plan(world, ps, pg))
    kernel = per_call_us(kernel_call(planner, grid, s, g))
    print(f"  {'Planner.plan':36s} {whole:7.2f} us")
    print(f"  {'the kernel: search + trace':36s} {kernel:7.2f} us")
    print(f"overhead over the kernel: {whole - kernel:.1f} us per plan (target <= {TARGET_US:g}: "
          f"{'met' if whole - kernel <= TARGET_US else 'NOT met'})")
    if args.profile:
        profile = cProfile.Profile()
        profile.enable()
        for _ in range(10_000):
            planner.plan(world, ps, pg)
        profile.disable()
        pstats.Stats(profile).sort_stats("tottime").print_stats(25)


if __name__ == "__main__":
    main()
