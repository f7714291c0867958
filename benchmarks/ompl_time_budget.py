"""Does an OMPL planner given time_limit=0.5 s return within 0.6 s of wall time?

Measures the wall time of the whole `planner.plan(...)` call (seeding, OMPL setup, solve,
path and tree extraction) for each OMPL planner on hw0 (fine-a, and coarse-c), with no
iteration budget, so the time limit is what stops them. Usage:

    python benchmarks/ompl_time_budget.py [--limit 0.5] [--bound 0.6] [--repeat 3]
"""

from __future__ import annotations

import argparse
import statistics
import time

import navfw
from navfw.worlds.hw0 import Hw0World

PLANNERS = ("rrtstar", "prm", "prmstar", "informed-rrtstar", "sorrtstar", "bitstar", "fmt", "bfmt",
            "rrt", "rrtconnect", "kpiece1", "bkpiece1", "lbkpiece1", "aorrtc")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--limit", type=float, default=0.5)
    parser.add_argument("--bound", type=float, default=0.6)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    worst_all = 0.0
    print(f"{'planner':18s} {'case':9s} {'worst wall s':>12s} {'median':>8s} {'status':10s}")
    for name in PLANNERS:
        for case_name in ("fine-a", "coarse-c"):
            case = Hw0World.cases[case_name]
            world = navfw.create("world", "hw0", **case.world_params)
            walls, status = [], ""
            for seed in range(args.repeat):
                planner = navfw.create("planner", name, time_limit=args.limit)
                t = time.perf_counter()
                plan = planner.plan(world, case.start, case.goal, seed=seed)
                walls.append(time.perf_counter() - t)
                status = plan.status.value
            walls.sort()
            worst_all = max(worst_all, walls[-1])
            print(f"{name:18s} {case_name:9s} {walls[-1]:12.3f} {statistics.median(walls):8.3f} {status:10s}")
    verdict = "PASS" if worst_all <= args.bound else "FAIL"
    print(f"worst wall time {worst_all:.3f} s for time_limit={args.limit:g} s "
          f"(bound {args.bound:g} s): {verdict}")
    return 0 if verdict == "PASS" else 1


if __name__ == "__main__":
    raise SystemExit(main())
