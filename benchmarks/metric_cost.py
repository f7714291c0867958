"""What computing every metric costs per run, beside the plan it measures, and the grid
clearance query old (window search per point) against new (cached boundary cells, all points at once), side by side.

    python benchmarks/metric_cost.py [--repeat 5]

For each hw0 case and planner: the median time of Planner.plan and of compute_metrics on its
result (same process, interleaved, so load noise cancels in the ratio); then the clearance of
the same 500 interpolated points of each path by both grid queries (identical values checked).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from navfw import registry
from navfw.clearance import grid_point_clearances, point_clearance
from navfw.pathmetrics import benchmr
from navfw.pathmetrics.compute import compute_metrics
from navfw.footprint import Disc
from navfw.types import FinishedRun


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    cls = registry.load("world", "hw0")
    print(f"{'case':<9} {'planner':<11} {'plan ms':>9} {'metrics ms':>11} {'metrics/plan':>13} "
          f"{'old clr ms':>11} {'new clr ms':>11} {'old/new':>8}")
    for case_name, case in cls.cases.items():
        world = registry.create("world", "hw0", **case.world_params)
        for name, params in (("astar", {}), ("rrtconnect", {"iterations": 2000})):
            planner = registry.create("planner", name, **params)
            planner.warm_up(world)
            plans, metrics, old, new = [], [], [], []
            for k in range(args.repeat):
                t = time.perf_counter()
                plan = planner.plan(world, case.start, case.goal, seed=k)
                plans.append(time.perf_counter() - t)
                run = FinishedRun(world=world, path=plan.path, plan=plan, footprint=Disc(0.0), plans=[plan])
                t = time.perf_counter()
                compute_metrics(run)
                metrics.append(time.perf_counter() - t)
                pts = benchmr.interpolated(plan.path)[:, :2]
                raw = world.layers.raw
                t = time.perf_counter()
                a = [point_clearance(raw, x, y) for x, y in pts]
                old.append(time.perf_counter() - t)
                t = time.perf_counter()
                b = grid_point_clearances(raw, pts)
                new.append(time.perf_counter() - t)
                assert np.allclose(a, b, atol=1e-12), "the two clearance queries disagree"
            p, m = statistics.median(plans), statistics.median(metrics)
            o, n = statistics.median(old), statistics.median(new)
            print(f"{case_name:<9} {name:<11} {p * 1e3:>9.2f} {m * 1e3:>11.2f} {m / p:>13.1f} "
                  f"{o * 1e3:>11.2f} {n * 1e3:>11.2f} {o / n:>8.2f}")


if __name__ == "__main__":
    main()
