"""What recording the anytime curve costs: the same planner, query, seed and iteration budget
with the curve recorded (navfw's default: `bestCost()` read at every poll of the stop
condition) and without it, side by side through `Planner.plan`, interleaved so machine load
cancels; prints per-run medians and their ratio, and the share of the plan the polls take by
count (iterations x the measured cost of one poll), which load does not blur. Usage:

    python benchmarks/anytime_overhead.py [--repeat 5] [--iterations 1500]
"""

from __future__ import annotations

import argparse
import statistics
import time

import navfw
from navfw.ompl import progress
from navfw.worlds.hw0 import Hw0World

PLANNERS = ("rrtstar", "informed-rrtstar", "bitstar", "aorrtc")


def plan_once(name: str, iterations: int, record: bool) -> tuple[float, int, int]:
    """(seconds of Planner.plan, curve points, iterations) for one hw0 fine-a plan, seed 1."""
    original = progress.has_best_cost
    if not record:
        progress.has_best_cost = lambda planner: False
    try:
        world = navfw.create("world", "hw0")
        case = Hw0World.cases["fine-a"]
        budget = iterations if name != "bitstar" else max(1, iterations // 5)
        planner = navfw.create("planner", name, iterations=budget, time_limit=1e6)
        started = time.perf_counter()
        plan = planner.plan(world, case.start, case.goal, seed=1)
        return time.perf_counter() - started, len(plan.stats.cost_curve), plan.stats.iterations
    finally:
        progress.has_best_cost = original


def poll_cost(calls: int = 200_000) -> float:
    """Seconds per `bestCost().value()` call on a planner of the wheel (no solve needed)."""
    from ompl import base as ob, geometric as og

    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(ob.AllValidStateValidityChecker(si))
    si.setup()
    planner = og.RRTstar(si)
    best = planner.bestCost
    started = time.perf_counter()
    for _ in range(calls):
        best().value()
    return (time.perf_counter() - started) / calls


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--iterations", type=int, default=1500)
    args = parser.parse_args()
    poll = poll_cost()
    print(f"one bestCost() poll: {poll * 1e6:.3f} us")
    print(f"{'planner':18s} {'with curve ms':>14s} {'without ms':>11s} {'ratio':>7s} {'points':>7s} "
          f"{'poll share':>10s}")
    for name in PLANNERS:
        plan_once(name, 50, True)                  # warm-up: imports, caches
        on, off, points, iterations = [], [], 0, 0
        for _ in range(args.repeat):
            t, points, iterations = plan_once(name, args.iterations, True)
            on.append(t)
            off.append(plan_once(name, args.iterations, False)[0])
        a, b = statistics.median(on), statistics.median(off)
        share = iterations * poll / a
        print(f"{name:18s} {a * 1e3:14.1f} {b * 1e3:11.1f} {a / b:7.3f} {points:7d} "
              f"{100 * share:9.3f}%", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
