"""Does a forward-only car reach the goal its plan reaches? (issue 21, item 5)

Drives hw0's cases with `hybrid-astar` plans and the default `bicycle` (noise 0.1, no reverse,
5 mm threshold) under each car-like follower, with the re-approach loops off
(`controller.loop_attempts=0`, the followers as they were) and on (the default), side by side
in one run, and prints per run the status, final goal error and simulated time, then the
reached counts.

    python benchmarks/car_goal_reach.py                         # fine-a, seeds 0-7
    python benchmarks/car_goal_reach.py --cases fine-a,fine-b,fine-c,coarse-a --seeds 4
    python benchmarks/car_goal_reach.py --set robot.reverse=true

Exit status 0 when every run with loops on reached the goal, else 1.
"""

from __future__ import annotations

import argparse
import sys

FOLLOWERS = ("pure-pursuit", "pose-pursuit", "stanley")


def drive(case: str, controller: str, seed: int, loops: bool, robot: dict, extra: dict):
    """One run through the public runner; (status, goal error, simulated time, message)."""
    from navfw.runner import PluginChoice, RunConfig, run

    params = dict(extra)
    if not loops:
        params["loop_attempts"] = 0
    result = run(RunConfig(world=PluginChoice("hw0"), case=case, planner=PluginChoice("hybrid-astar"),
                           robot=PluginChoice("bicycle", robot), controller=PluginChoice(controller, params),
                           mode="follow", seed=seed))
    return result.status, result.goal_error, result.sim_time, result.message


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="fine-a", help="hw0 cases, comma-separated")
    ap.add_argument("--controllers", default=",".join(FOLLOWERS))
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--set", action="append", default=[], dest="sets", metavar="KIND.KEY=VALUE",
                    help="robot.KEY=VALUE or controller.KEY=VALUE")
    args = ap.parse_args(argv)
    from navfw.commands.common import parse_sets

    sets = parse_sets(args.sets)            # strings: the parameters coerce them as the CLI does
    robot, extra = sets["robot"], sets["controller"]

    print(f"{'case':9} {'controller':13} {'seed':>4} | {'loops off':>28} | {'loops on (default)':>28}")
    counts: dict[tuple[str, bool], list[int]] = {}
    for case in args.cases.split(","):
        for controller in args.controllers.split(","):
            for seed in range(args.seeds):
                cells = []
                for loops in (False, True):
                    status, error, sim, message = drive(case, controller, seed, loops, robot, extra)
                    tally = counts.setdefault((controller, loops), [0, 0])
                    tally[0] += status == "reached"
                    tally[1] += 1
                    cells.append(f"{status:8} {error:7.4f} m {sim:6.1f} s")
                print(f"{case:9} {controller:13} {seed:4d} | {cells[0]:>28} | {cells[1]:>28}", flush=True)
    print("\nreached (loops off -> on):")
    ok = True
    for controller in args.controllers.split(","):
        off, on = counts[(controller, False)], counts[(controller, True)]
        print(f"  {controller:13} {off[0]}/{off[1]} -> {on[0]}/{on[1]}")
        ok = ok and on[0] == on[1]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
