"""Does the `bicycle` reach every kinematic problem from a plan, within 0.1 m and 0.15 rad?

Issue 12's number: the bicycle robot (noise 0.1, its default) reaches every hw0 case with
headings and both example scenes (parking, U-turn) from a `hybrid-astar` plan, within 0.1 m and
0.15 rad of the goal pose. This script drives each problem for a few seeds (mode follow) and
prints, per problem, the plan's kinematic numbers (max curvature against 1/r_min, direction
changes) and the drive's final position and heading errors, then the pass count. A second
planner (default: grid astar, a polyline) is driven side by side as the reference.

    python benchmarks/kinematic_drive.py                      # hybrid-astar vs astar
    python benchmarks/kinematic_drive.py --planner astar --controller pure-pursuit
    python benchmarks/kinematic_drive.py --set planner.space=dubins --seeds 5

Exit status 0 when every run of the first planner passes, else 1.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from typing import Any

POSITION_TOLERANCE = 0.1     # m
HEADING_TOLERANCE = 0.15     # rad
#: Controllers tried in order when --controller is not given: SE(2) trackers first.
CONTROLLER_PREFERENCE = ("pose-pursuit", "stanley", "rpp", "regulated-pure-pursuit", "stanley", "pure-pursuit-heading",
                         "pure-pursuit")


@dataclass
class Problem:
    label: str
    world: str
    params: dict[str, Any]
    start: Any
    goal: Any


def problems() -> list[Problem]:
    """The kinematic problem set (navfw.bench.kinematic_problems) as concrete poses."""
    from navfw import registry
    from navfw.bench import kinematic_problems
    from navfw.pose import Pose

    out = []
    for table in kinematic_problems.worlds():
        for query in table["queries"]:
            if "cases" in query:     # a scene's own [[case]] tables
                world = registry.create("world", table["name"], **table["params"])
                for name, case in world.cases.items():
                    out.append(Problem(f"{table['label']}/{name}", table["name"], table["params"],
                                       case.start, case.goal))
            else:
                out.append(Problem(f"{table['label']}/{query['name']}", table["name"], table["params"],
                                   Pose(*query["start"]), Pose(*query["goal"])))
    return out


def parse_sets(items: list[str]) -> dict[str, dict[str, Any]]:
    from navfw.commands.common import parse_sets as parse

    return parse(items)


def drive(problem: Problem, planner: str, planner_params: dict[str, Any], controller: str,
          controller_params: dict[str, Any], robot_params: dict[str, Any], seed: int,
          goal_threshold: float, waypoint_threshold: float | None = None) -> dict[str, Any]:
    """One driven run; its plan's kinematic numbers and its final errors."""
    from navfw.bench import kinematics
    from navfw.runner import PluginChoice, RunConfig, build, run_pipeline

    config = RunConfig(world=PluginChoice(problem.world, dict(problem.params)),
                       planner=PluginChoice(planner, dict(planner_params)),
                       robot=PluginChoice("bicycle", dict(robot_params)),
                       controller=PluginChoice(controller, dict(controller_params)),
                       start=problem.start, goal=problem.goal, mode="follow", seed=seed,
                       goal_threshold=goal_threshold, waypoint_threshold=waypoint_threshold,
                       max_time=600.0)
    pipeline = build(config)
    started = time.perf_counter()
    result = run_pipeline(pipeline)
    r_min = pipeline.robot.turning_radius
    path = result.plan.path if result.plan.solved else []
    metrics = kinematics.path_metrics(path, r_min)
    position = result.goal_error
    heading = result.heading_error
    passed = (result.plan.solved and position is not None and position <= POSITION_TOLERANCE
              and heading is not None and heading <= HEADING_TOLERANCE)
    return {"status": result.status, "plan": result.plan.status.value, "position": position,
            "heading": heading, "passed": passed, "r_min": r_min, **metrics,
            "plan_ms": result.plan.stats.time_s * 1000, "wall_s": time.perf_counter() - started,
            "tracking": (result.tracking_error or {}).get("mean")}


def main(argv: list[str] | None = None) -> int:
    from navfw import registry

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--planner", default="hybrid-astar")
    ap.add_argument("--reference", default="astar", help="second planner driven side by side ('' = none)")
    ap.add_argument("--controller", help="default: the first installed of " + ", ".join(CONTROLLER_PREFERENCE))
    ap.add_argument("--reference-controller", default="pure-pursuit")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--goal-threshold", type=float, default=0.02,
                    help="the runner's reach distance for the goal, m (default 0.02: the run ends "
                    "where the robot first comes this close, and 0.05 m before the end of a "
                    "full-lock arc the heading is 0.05 / r_min = 0.17 rad off on the plan itself)")
    ap.add_argument("--waypoint-threshold", type=float, default=None,
                    help="the runner's reach distance for waypoints, m (default: the goal threshold; "
                    "the plan's last pose is a waypoint too, so the world's own, e.g. hw0 coarse's "
                    "0.08 m, would end the run that far short of the goal)")
    ap.add_argument("--set", action="append", default=[], dest="sets", metavar="KIND.KEY=VALUE",
                    help="planner./controller./robot. parameters of the first planner's runs")
    args = ap.parse_args(argv)

    installed = set(registry.names("planner"))
    if args.planner not in installed:
        print(f"planner {args.planner!r} is not installed here (planners: {', '.join(sorted(installed))})")
        return 2
    controllers = set(registry.names("controller"))
    controller = args.controller or next(c for c in CONTROLLER_PREFERENCE if c in controllers)
    sets = parse_sets(args.sets)
    runs = [(args.planner, sets["planner"], controller, sets["controller"])]
    if args.reference:
        runs.append((args.reference, {}, args.reference_controller, {}))
    print(f"bicycle (noise {registry.create('robot', 'bicycle', **sets['robot']).params.noise:g}), "
          f"{args.seeds} seeds per problem, pass = within {POSITION_TOLERANCE} m and "
          f"{HEADING_TOLERANCE} rad of the goal pose; goal threshold {args.goal_threshold} m, waypoint "
          f"threshold {args.waypoint_threshold if args.waypoint_threshold is not None else args.goal_threshold} m")
    totals = {}
    for planner, pparams, ctrl, cparams in runs:
        print(f"\n{planner} {pparams or ''} driven by {ctrl} {cparams or ''}".rstrip())
        head = (f"{'problem':<20} {'plan':>8} {'ms':>8} {'max curv':>9} {'1/r':>6} {'dir':>4} "
                f"{'pos err m (per seed)':>26} {'dth rad (per seed)':>24} {'pass':>5}")
        print(head)
        print("-" * len(head))
        passed = total = 0
        for problem in problems():
            wp = args.waypoint_threshold if args.waypoint_threshold is not None else args.goal_threshold
            rows = [drive(problem, planner, pparams, ctrl, cparams, sets["robot"], seed,
                          args.goal_threshold, wp) for seed in range(args.seeds)]
            ok = sum(r["passed"] for r in rows)
            passed, total = passed + ok, total + len(rows)
            first = rows[0]
            curv = "-" if first["max_curvature"] is None else f"{first['max_curvature']:.2f}"
            if first["respects_turning_radius"] is False and first["max_curvature"] is None:
                curv = "inf"
            pos = " ".join("-" if r["position"] is None else f"{r['position']:.3f}" for r in rows)
            dth = " ".join("-" if r["heading"] is None else f"{r['heading']:.3f}" for r in rows)
            print(f"{problem.label:<20} {first['plan']:>8} {first['plan_ms']:>8.1f} {curv:>9} "
                  f"{1 / first['r_min']:>6.2f} {first['direction_changes'] if first['direction_changes'] is not None else '-':>4} "
                  f"{pos:>26} {dth:>24} {ok:>3}/{len(rows)}")
            for r in rows:
                if not r["passed"] and r["status"] not in ("reached",):
                    print(f"{'':<20} run status {r['status']}")
                    break
        totals[planner] = (passed, total)
        print(f"{planner}: {passed}/{total} runs within {POSITION_TOLERANCE} m and {HEADING_TOLERANCE} rad")
    first_passed, first_total = totals[args.planner]
    if args.reference:
        ref_passed, ref_total = totals[args.reference]
        print(f"\nside by side: {args.planner} {first_passed}/{first_total} vs {args.reference} "
              f"{ref_passed}/{ref_total} passing runs")
    return 0 if first_passed == first_total else 1


if __name__ == "__main__":
    sys.exit(main())
