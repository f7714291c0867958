"""First plan vs second plan of the grid planners in a fresh process (issue 11, item 2).

For each planner, a fresh Python process creates hw0 (0.1 m grid), calls the planner's
`warm_up(world)` as the runner does, then times the first and a second plan of the fine-a
query (the plan's own `stats.time_s`, what results record). The ratio first/second must be
under 2. A second column runs without warm_up (what navfw 0.1 timed for dijkstra and
weighted-astar: the kernel loaded inside the first plan).

    python benchmarks/first_plan.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys

CHILD = """
import json, sys, time
import navfw
world = navfw.create("world", "hw0")
planner = navfw.create("planner", sys.argv[1])
case = world.cases["fine-a"]
started = time.perf_counter()
if sys.argv[2] == "1":
    planner.warm_up(world)
warm = time.perf_counter() - started
world.occupancy()
first = planner.plan(world, case.start, case.goal).stats.time_s
second = planner.plan(world, case.start, case.goal).stats.time_s
print(json.dumps({"warm_up": warm, "first": first, "second": second}))
"""

PLANNERS = ("astar", "dijkstra", "weighted-astar")


def measure(planner: str, warm: bool) -> dict[str, float]:
    out = subprocess.run([sys.executable, "-c", CHILD, planner, "1" if warm else "0"],
                         capture_output=True, text=True, check=True, timeout=600)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="fresh processes per planner")
    args = parser.parse_args()
    worst = 0.0
    print(f"{'planner':16} {'warm_up ms':>10} {'first ms':>9} {'second ms':>9} {'ratio':>6}"
          f" | {'no warm-up: first ms':>20} {'ratio':>7}")
    for planner in PLANNERS:
        warm = [measure(planner, True) for _ in range(args.repeat)]
        cold = [measure(planner, False) for _ in range(args.repeat)]
        med = {k: statistics.median(r[k] for r in warm) for k in warm[0]}
        ratio = statistics.median(r["first"] / r["second"] for r in warm)
        cold_first = statistics.median(r["first"] for r in cold)
        cold_ratio = statistics.median(r["first"] / r["second"] for r in cold)
        worst = max(worst, ratio)
        print(f"{planner:16} {med['warm_up'] * 1e3:10.1f} {med['first'] * 1e3:9.2f} "
              f"{med['second'] * 1e3:9.2f} {ratio:6.2f} | {cold_first * 1e3:20.1f} {cold_ratio:7.1f}")
    print(f"worst first/second ratio with warm_up: {worst:.2f} (target < 2): "
          + ("OK" if worst < 2 else "MISSED"))
    return 0 if worst < 2 else 1


if __name__ == "__main__":
    sys.exit(main())
