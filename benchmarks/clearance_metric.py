"""The clearance metrics' cost on the trust suite's car paths: the per-pose reference against
the compiled path query, side by side on the same paths.

    python benchmarks/clearance_metric.py [--repeat 3] [--cases N]

Plans every case of the suite's parking-rows and warehouse scenes with Hybrid-A* for its
Bench-MR-sized car (through navfw's run API, as the bench does), then measures the clearance of
the path's Bench-MR interpolation rows (what mean/min_clearance read) by
`navfw.scene.clearance.shape_clearance` once per row (what World.clearances did before) and by
FclWorld.clearances (one compiled call), checks they agree within 1e-12 m, and prints the
median times and their ratio per path. The compiled query is warmed first (numba's compile or
cache load is not counted).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from navfw import registry
from navfw.bench.suite import load
from navfw.files import read_toml
from navfw.footprint import parse_footprint
from navfw.pathmetrics import benchmr
from navfw.pose import Pose
from navfw.runner import PluginChoice, RunConfig, run
from navfw.scene.clearance import shape_clearance


def car_robot() -> tuple[dict, object]:
    """The car part's robot parameters and its footprint, read from the shipped car.toml."""
    suite = load("trust")
    robot = read_toml(suite.folder / "car.toml", "experiment")["robot"]["params"]
    return dict(robot), parse_footprint(robot["footprint"])


def median_time(fn, repeat: int) -> float:
    """Median seconds of `repeat` calls of fn()."""
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        fn()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--cases", type=int, default=0, help="at most this many cases per scene (0: all)")
    args = parser.parse_args()
    robot, footprint = car_robot()
    folder = load("trust").folder
    print(f"{'scene':<13} {'case':<22} {'rows':>5} {'reference ms':>13} {'compiled ms':>12} "
          f"{'ref/compiled':>13} {'min m':>7} {'mean m':>7}")
    ratios = []
    for scene in ("parking-rows", "warehouse"):
        file = str(folder / f"{scene}.toml")
        world = registry.create("world", "scene", file=file)
        cases = list(world.cases)[: args.cases or None]
        for case in cases:
            result = run(RunConfig(world=PluginChoice("scene", {"file": file}),
                                   planner=PluginChoice("hybrid-astar", {"time_limit": 15.0}),
                                   robot=PluginChoice("bicycle", robot), case=case, mode="plan"))
            if not result.plan.solved:
                print(f"{scene:<13} {case:<22} (hybrid-astar: {result.plan.status.value}; skipped)")
                continue
            rows = benchmr.interpolated(result.plan.path)
            world.clearances(rows[:2], footprint)                   # compiled and packed
            reference = lambda: [shape_clearance(world.obstacles, Pose(*r), footprint) for r in rows]  # noqa: E731
            compiled = lambda: world.clearances(rows, footprint)     # noqa: E731
            want, got = np.array(reference()), compiled()
            assert np.allclose(got, want, rtol=0.0, atol=1e-12), "the two clearance queries disagree"
            t_ref, t_new = median_time(reference, args.repeat), median_time(compiled, args.repeat)
            ratios.append(t_ref / t_new)
            print(f"{scene:<13} {case:<22} {len(rows):>5} {t_ref * 1e3:>13.1f} {t_new * 1e3:>12.3f} "
                  f"{t_ref / t_new:>13.0f} {got.min():>7.3f} {got.mean():>7.3f}")
    if ratios:
        print(f"median reference/compiled over {len(ratios)} paths: {statistics.median(ratios):.0f}x")


if __name__ == "__main__":
    main()
