"""Run one navigation: plan on a world and (with a controller) drive a robot along the plan."""

from __future__ import annotations

import argparse
from pathlib import Path

from navfw.commands.common import parse_perturb, parse_point, parse_positive, parse_sets


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--world", default="hw0", help="world plugin (default: hw0)")
    parser.add_argument("--planner", default="astar", help="planner plugin (default: astar)")
    parser.add_argument("--robot", help="robot plugin (default: unicycle when driving)")
    parser.add_argument("--controller", help="controller plugin; giving one makes the robot drive")
    parser.add_argument("--estimator", help="estimator plugin (default: truth)")
    parser.add_argument("--case", help="a query built into the world (hw0: coarse-a..c, fine-a..c)")
    parser.add_argument("--start", metavar="X,Y", help="start point (with --goal, instead of --case)")
    parser.add_argument("--goal", metavar="X,Y", help="goal point")
    parser.add_argument("--mode", choices=("plan", "follow", "interleave"),
                        help="plan only, follow the whole plan, or plan while moving "
                             "(default: interleave with a controller, else plan)")
    parser.add_argument("--seed", type=int, default=0, help="seed of every random stream (default 0)")
    parser.add_argument("--set", action="append", metavar="KIND.KEY=VALUE", dest="sets",
                        help="set a plugin parameter, repeatable (e.g. planner.heuristic=zero)")
    parser.add_argument("--perturb", metavar="N:DX,DY", help="displace the robot by (DX, DY) after "
                        "its N-th waypoint to force a replan (the homework: 15:0,-1.2)")
    parser.add_argument("--waypoint-threshold", metavar="M", help="reach distance for waypoints "
                        "(default 0.005 m on fine grids, 0.08 m on grids of 0.5 m or more)")
    parser.add_argument("--goal-threshold", metavar="M", help="reach distance for the goal (same default)")
    parser.add_argument("--max-time", metavar="S", default="20000",
                        help="simulated-time bound in seconds; beyond it the run is 'stuck' (default 20000)")
    parser.add_argument("--out", metavar="DIR", default="navfw-out",
                        help="write DIR/result.json and DIR/plot.png (default: ./navfw-out)")
    parser.add_argument("--no-save", action="store_true", help="write nothing, print the summary only")


def config_from_args(args: argparse.Namespace):
    """A RunConfig from parsed arguments (all value errors are BadInput)."""
    from navfw.runner import Perturb, PluginChoice, RunConfig

    sets = parse_sets(args.sets)
    choice = lambda name, kind: None if name is None and not sets[kind] else \
        PluginChoice(name or {"robot": "unicycle", "controller": "p", "estimator": "truth"}[kind], sets[kind])
    return RunConfig(
        world=PluginChoice(args.world, sets["world"]),
        planner=PluginChoice(args.planner, sets["planner"]),
        robot=choice(args.robot, "robot"),
        controller=None if args.controller is None else PluginChoice(args.controller, sets["controller"]),
        estimator=choice(args.estimator, "estimator"),
        case=args.case,
        start=None if args.start is None else parse_point(args.start, "--start"),
        goal=None if args.goal is None else parse_point(args.goal, "--goal"),
        mode=args.mode,
        seed=args.seed,
        perturb=None if args.perturb is None else Perturb(*parse_perturb(args.perturb)),
        waypoint_threshold=None if args.waypoint_threshold is None
        else parse_positive(args.waypoint_threshold, "--waypoint-threshold"),
        goal_threshold=None if args.goal_threshold is None
        else parse_positive(args.goal_threshold, "--goal-threshold"),
        max_time=parse_positive(args.max_time, "--max-time"),
    )


def main(args: argparse.Namespace) -> int:
    from navfw.errors import BadInput
    from navfw.runner import build, run_pipeline

    config = config_from_args(args)
    if config.controller is None and (config.mode in ("follow", "interleave")):
        from dataclasses import replace
        from navfw.runner import PluginChoice
        config = replace(config, controller=PluginChoice("p"))
    pipeline = build(config)
    result = run_pipeline(pipeline)
    for line in result.summary_lines():
        print(line)
    if result.status in ("invalid_start", "invalid_goal"):
        raise BadInput(result.message)
    if not args.no_save:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        result.save(out / "result.json")
        from navfw.plotting import plot_result

        plot_result(result, out / "plot.png")
        print(f"wrote         {out / 'result.json'}, {out / 'plot.png'}")
    return result.exit_code
