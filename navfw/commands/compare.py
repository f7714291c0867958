"""Compare the grid and sampling planners on a world's built-in cases, in one command.

Runs astar, astar-online, rrtstar and prm (those installed, or --planners) on every case of the
world with a few seeds, prints the comparison table and writes the report. Sampling planners
that can count iterations get an iteration budget, so that their runs are reproducible.
"""

from __future__ import annotations

import argparse

DEFAULT_PLANNERS = ("astar", "astar-online", "rrtstar", "prm")
#: `--kinematic`: (label, planner, params); those installed (and accepting the params) run.
KINEMATIC_PLANNERS = (
    ("hybrid-astar", "hybrid-astar", {}),
    ("lattice", "lattice", {}),
    ("rrtconnect-dubins", "rrtconnect", {"space": "dubins"}),
    ("rrtconnect-reeds-shepp", "rrtconnect", {"space": "reeds-shepp"}),
    ("bitstar-reeds-shepp", "bitstar", {"space": "reeds-shepp"}),
    ("control-rrt", "control-rrt", {}),
    ("control-sst", "control-sst", {}),
    ("astar", "astar", {}),
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from navfw.commands.bench import add_executor_arguments

    from navfw.kinds import DEFAULT_PLUGINS

    world = DEFAULT_PLUGINS["world"]
    parser.add_argument("--world", default=world, help=f"world whose built-in cases to run (default {world})")
    parser.add_argument("--planners", metavar="A,B,...",
                        help=f"planners to compare (default: those of {', '.join(DEFAULT_PLANNERS)} installed)")
    parser.add_argument("--seeds", type=int, default=3, help="runs per case and planner (default 3)")
    parser.add_argument("--time", type=float, default=1.0, metavar="S",
                        help="each planner's time limit in seconds (default 1)")
    parser.add_argument("--iterations", type=int, default=2000, metavar="N",
                        help="iteration budget of the sampling planners that support one, e.g. "
                             "rrtstar, for reproducible runs (default 2000; 0 = the time limit only)")
    parser.add_argument("--smoothers", metavar="A,B,...",
                        help="also run every planner with each of these smoothers (labels "
                             "PLANNER+SMOOTHER beside the raw planner), e.g. shortcut,bspline")
    parser.add_argument("--out", metavar="DIR", help="output directory (default: compare-WORLD)")
    parser.add_argument("--resume", action="store_true", help="continue a comparison in DIR")
    parser.add_argument("--kinematic", action="store_true",
                        help="the kinematic problems instead of the world's cases: hw0's cases with "
                             "headings and the example scenes (parking, U-turn), for --robot; records "
                             "add curvature, turning-radius respect, direction changes, heading errors")
    parser.add_argument("--robot", metavar="NAME",
                        help="robot whose turning radius the plans must respect (with --kinematic; "
                             "default unicycle; e.g. bicycle)")
    parser.add_argument("--drive", metavar="CONTROLLER",
                        help="also drive each plan with this controller (mode follow), recording "
                             "tracking error and final position and heading errors")
    parser.add_argument("--set", action="append", metavar="KIND.KEY=VALUE", dest="sets",
                        help="with --kinematic: a robot or controller parameter, repeatable "
                             "(e.g. robot.reverse=true for a car that may back up)")
    parser.add_argument("--scenes", metavar="A.toml,B.toml",
                        help="scene files with [[case]] queries for --kinematic "
                             "(default: examples/scenes/parking.toml and uturn.toml)")
    add_executor_arguments(parser)


def main(args: argparse.Namespace) -> int:
    from navfw import registry
    from navfw.bench import config
    from navfw.commands.bench import execute
    from navfw.errors import BadInput

    if args.kinematic:
        return _kinematic(args)
    if args.robot or args.drive or args.scenes or args.sets:
        raise BadInput("--robot, --drive, --set and --scenes go with --kinematic")
    world_cls = registry.load("world", args.world)
    if not getattr(world_cls, "cases", None):
        with_cases = [n for n in registry.names("world") if _has_cases(registry, n)]
        raise BadInput(f"navfw compare runs a world's built-in cases and world {args.world!r} has "
                       f"none (worlds with cases: {', '.join(with_cases)}); for other worlds write "
                       "an experiment file (`navfw bench --example`)")
    installed = registry.names("planner")
    if args.planners:
        planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    else:
        planners = [p for p in DEFAULT_PLANNERS if p in installed]
    if args.seeds < 1:
        raise BadInput(f"--seeds: {args.seeds} must be >= 1")
    if args.iterations < 0:
        raise BadInput(f"--iterations: {args.iterations} must be >= 0")
    if args.time <= 0:
        raise BadInput(f"--time: {args.time:g} must be > 0")
    entries, budgets = [], []
    for name in planners:
        entry, budget = _planner_entry(name, args.time, args.iterations)
        entries.append(entry)
        budgets.append(f"{name}: {budget}")
    entries = with_smoothers(entries, args.smoothers)
    data = {
        "name": f"compare-{args.world}",
        "seeds": args.seeds,
        "budget": {"planner_time": args.time, "run_timeout": max(30.0, 4 * args.time)},
        "worlds": [{"name": args.world, "queries": [{"cases": "all"}]}],
        "planners": entries,
    }
    exp = config.parse(data, source="navfw compare")
    missing = [p for p in DEFAULT_PLANNERS if p not in installed and not args.planners]
    if missing:
        print(f"(not installed, skipped: {', '.join(missing)})")
    seeds = f"{args.seeds} seed{'s' if args.seeds != 1 else ''} per case"
    print(f"{seeds}; budgets: " + "; ".join(budgets), flush=True)
    code = execute(exp, args, args.out or f"compare-{args.world}")
    print("path cost = path length in metres (terrain-weighted where the world has terrain); "
          "astar is optimal for its grid's moves (by default the homework's: diagonal cost 1), "
          "the sampling planners are any-angle")
    return code


def _kinematic(args: argparse.Namespace) -> int:
    """`navfw compare --kinematic`: the kinematic problem set for one robot."""
    from navfw import registry
    from navfw.bench import config, kinematic_problems
    from navfw.commands.bench import execute
    from navfw.commands.common import parse_sets
    from navfw.errors import BadInput, NavfwError
    from navfw.params import as_dict, build

    if args.world != "hw0":
        raise BadInput("--kinematic runs its own problem set (hw0 and the example scenes): drop --world")
    if args.seeds < 1 or args.iterations < 0 or args.time <= 0:
        raise BadInput("--seeds must be >= 1, --iterations >= 0 and --time > 0")
    robot = args.robot or "unicycle"
    sets = parse_sets(args.sets)
    if any(values for kind, values in sets.items() if kind not in ("robot", "controller")):
        raise BadInput("--set: compare --kinematic takes robot. and controller. parameters "
                       "(each planner keeps its own)")
    if sets["controller"] and not args.drive:
        raise BadInput("--set controller.*: give --drive CONTROLLER too")
    robot_cls = registry.load("robot", robot)
    robot_model = robot_cls(**as_dict(build(robot_cls.Params, sets["robot"], owner=robot_cls.label())))
    installed = registry.names("planner")
    chosen = ([(p, p, {}) for p in (n.strip() for n in args.planners.split(",")) if p]
              if args.planners else KINEMATIC_PLANNERS)
    entries, budgets, skipped = [], [], []
    for label, name, params in chosen:
        if name not in installed:
            if args.planners:
                registry.load("planner", name)      # the one-line unknown-plugin error
            skipped.append(label)
            continue
        try:
            entry, budget = _planner_entry(name, args.time, args.iterations)
            cls = registry.load("planner", name)
            declared = {s.name for s in cls.param_specs()}
            values = {**entry.get("params", {}), **{k: v for k, v in params.items() if k in declared}}
            # what the bench will do with it: a planner that cannot be built, or cannot plan for
            # the robot, is skipped with the reason (a default one) or refused (one asked for)
            refusal = cls(**as_dict(build(cls.Params, values, owner=cls.label()))).cannot_plan_for(robot_model)
        except NavfwError as exc:
            if args.planners:
                raise
            skipped.append(f"{label} (cannot be built: {exc})")
            continue
        if refusal is not None:
            if args.planners:
                raise BadInput(f"{label}: {refusal}; leave it out of --planners or choose another --robot")
            skipped.append(f"{label} ({refusal})")
            continue
        if any(key not in declared for key in params):
            skipped.append(f"{label} (no {', '.join(k for k in params if k not in declared)} parameter)")
            continue
        entry = {**entry, "label": label, "params": {**entry.get("params", {}), **params}}
        entries.append(entry)
        budgets.append(f"{label}: {budget}")
    if not entries:
        raise BadInput("none of the kinematic planners is installed (" + ", ".join(skipped) + ")")
    entries = with_smoothers(entries, args.smoothers)
    scenes = [s.strip() for s in args.scenes.split(",") if s.strip()] if args.scenes else None
    data = {
        "name": f"compare-kinematic-{robot}",
        "seeds": args.seeds,
        "budget": {"planner_time": args.time, "run_timeout": max(60.0, 4 * args.time)},
        "worlds": kinematic_problems.worlds(scenes),
        "planners": entries,
        "robot": {"name": robot, "params": sets["robot"]},
        "mode": "follow" if args.drive else "plan",
    }
    if args.drive:
        data["controller"] = {"name": args.drive, "params": sets["controller"]}
    exp = config.parse(data, source="navfw compare --kinematic")
    if skipped:
        print(f"(not available, skipped: {', '.join(skipped)})")
    print(f"{args.seeds} seed{'s' if args.seeds != 1 else ''} per problem, robot {robot}"
          + (f" driven by {args.drive}" if args.drive else "") + "; budgets: " + "; ".join(budgets),
          flush=True)
    return execute(exp, args, args.out or f"compare-kinematic-{robot}")


def with_smoothers(entries: list[dict], smoothers: str | None) -> list[dict]:
    """The entries, each followed by a copy per smoother of `smoothers` ("a,b"), labelled
    PLANNER+SMOOTHER: planner + smoother pairs beside the raw planner in every table."""
    from navfw import registry

    names = [n.strip() for n in (smoothers or "").split(",") if n.strip()]
    for name in names:
        registry.load("smoother", name)             # an unknown name: one line, exit 2
    out = []
    for entry in entries:
        out.append(entry)
        label = entry.get("label", entry["name"])
        out += [{**entry, "label": f"{label}+{name}", "smoother": name} for name in names]
    return out


def _planner_entry(name: str, seconds: float, iterations: int) -> tuple[dict, str]:
    """The [[planners]] table of one compared planner, and its budget in words."""
    from navfw import registry
    from navfw.errors import ParameterError

    cls = registry.load("planner", name)
    declared = {s.name for s in cls.param_specs()}
    entry: dict = {"name": name}
    if iterations and "iterations" in declared:
        try:
            cls(iterations=iterations)          # a plugin may refuse an iteration budget
        except ParameterError:
            return entry, f"{seconds:g} s (stops on time only: not bit-reproducible)"
        backstop = max(10.0, seconds)    # never the stop that ends a run: that would not be reproducible
        entry["params"] = {"iterations": iterations, "time_limit": backstop}
        return entry, f"{iterations} iterations (reproducible; {backstop:g} s time limit as a backstop)"
    if "time_limit" in declared:
        if "iterations" in declared and getattr(cls.Params, "iterations", None) is not None:
            entry["params"] = {"iterations": "none"}   # its own default budget counts iterations
            return entry, f"{seconds:g} s time limit only (not bit-reproducible)"
        return entry, f"{seconds:g} s time limit"
    return entry, "runs to completion"


def _has_cases(registry, name: str) -> bool:
    """Whether world `name` has built-in cases (False for a plugin that does not load)."""
    from navfw.errors import NavfwError

    try:
        return bool(getattr(registry.load("world", name), "cases", None))
    except NavfwError:
        return False
