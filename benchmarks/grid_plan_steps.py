"""One trivial grid plan, step by step: what `Planner.plan` costs beyond its compiled kernel.

    python benchmarks/grid_plan_steps.py [--planner astar] [--map den312d] [--profile]

Plans between two neighbouring free cells of a MovingAI map (/work/shared/movingai, else
tests/data/den312d.map), so the search itself is a few microseconds and what remains is the
per-plan glue. Times each step of the chain on its own (the thread's CPU time, so other
processes' load does not count; the best of 40 batches of 250 calls), then the whole
`Planner.plan` and the kernel call it wraps (A*'s `astar_kernel.search` + `trace`; for the other
planners their `search(grid, start, goal)`), and prints plan - kernel: the overhead the
target (<= 20 us) is about. `--profile` adds cProfile's top entries over 10,000 plans.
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
from navfw import contract
from navfw.defaults import endpoint_pose, validate_endpoints
from navfw.grid import compiled_search, core_choice
from navfw.grid.planner import native_endpoints, to_plan
from navfw.grid.search import SQRT2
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


def kernel_call(planner, grid, s, g):
    """The compiled call(s) a plan cannot avoid: A*'s kernel search and path trace."""
    if planner.search.__func__.__qualname__.split(".")[0] not in ("AStar", "Dijkstra", "WeightedAStar"):
        return lambda: planner.search(grid, s, g)
    kernel = compiled_search.load("astar_kernel")
    o = planner.options()
    nx, ny = grid.nx, grid.ny
    ws = compiled_search.workspace("astar", nx * ny, indexed=True)
    flat, goal = grid.blocked.reshape(-1), g[1] * nx + g[0]
    code, d2 = o.heuristic_code()
    no_cost = np.empty(0, dtype=np.float64)

    def call() -> None:
        kernel.search(flat, no_cost, nx, ny, s[1] * nx + s[0], goal, o.diagonal_cost, code, d2,
                      o.weight, o.corner_cutting, 0, compiled_search.NO_STOP, False, ws.ibuf,
                      ws.g, ws.heap, ws.st)
        kernel.trace(ws.parent, goal, nx)

    return call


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
    steps = {
        "endpoints as Poses (x2)": lambda: (endpoint_pose("start", ps), endpoint_pose("goal", pg)),
        "Problem": lambda: Problem(world, start, goal, 0.0, 0, None),
        "endpoint check (validate)": lambda: native_endpoints(planner, problem),
        "  the generic check it replaces": lambda: validate_endpoints(problem),
        "search options (deadline)": planner.options,
        "planner.search(grid, cells)": lambda: planner.search(grid, s, g),
        "  of it the kernel call(s)": kernel_call(planner, grid, s, g),
        "to_plan (path, stats, drawing)": lambda: to_plan(result, grid),
        "contract check": lambda: contract.plan(planner, plan),
        "solve (validated problem)": lambda: (planner.validate(problem), planner.solve(problem)),
        "plan_problem": lambda: planner.plan_problem(problem),
    }
    print(f"{args.planner} on {path.stem}, cells {s} -> {g}; thread CPU time per call")
    for name, fn in steps.items():
        print(f"  {name:34s} {per_call_us(fn):7.2f} us")
    whole = per_call_us(lambda: planner.plan(world, ps, pg))
    kernel = per_call_us(steps["  of it the kernel call(s)"])
    print(f"  {'Planner.plan':34s} {whole:7.2f} us")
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
