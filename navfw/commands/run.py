"""Run one navigation: plan on a world and (with a controller) drive a robot along the plan.

The run can come from flags, from a scenario file (`navfw run scenario.toml`, flags override
it), or from a recorded result (`navfw run --replay result.json` repeats it exactly and says
whether the outcome matched: exit 0 if it did, 1 if not).
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
from typing import Any

from navfw.commands.common import (metric_params, parse_perturb, parse_pose, parse_positive, parse_sets,
                                   prepare_out)

#: Flags that define a run (so they cannot be combined with --replay).
RUN_FLAGS = ("world", "planner", "robot", "controller", "estimator", "smoother", "case", "start", "goal",
             "mode", "seed", "sets", "perturb", "waypoint_threshold", "goal_threshold", "max_time")
from navfw.kinds import DEFAULT_PLUGINS as DEFAULT_PLUGIN
DEFAULT_OUT = "navfw-out"
#: Default wall-clock limit of `navfw run` (seconds): generous for any homework run, but a
#: planner that never returns cannot hold the terminal forever.
DEFAULT_TIMEOUT = 600.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", nargs="?", metavar="SCENARIO.toml",
                        help="read the run from a scenario file; flags given too override it")
    parser.add_argument("--replay", metavar="RESULT.json",
                        help="repeat the run recorded in a result.json and compare the outcome")
    parser.add_argument("--world", help=f"world plugin (default: {DEFAULT_PLUGIN['world']})")
    parser.add_argument("--planner", help=f"planner plugin (default: {DEFAULT_PLUGIN['planner']})")
    parser.add_argument("--robot", help=f"robot plugin (default: {DEFAULT_PLUGIN['robot']} when driving)")
    parser.add_argument("--controller", help="controller plugin; giving one makes the robot drive")
    parser.add_argument("--estimator", help=f"estimator plugin (default: {DEFAULT_PLUGIN['estimator']})")
    parser.add_argument("--smoother", help="smooth the plan before the drive with this smoother "
                        "plugin (shortcut, bspline, ompl-simplify; --set smoother.KEY=V)")
    parser.add_argument("--case", help="a query built into the world (hw0: coarse-a..c, fine-a..c)")
    parser.add_argument("--start", metavar="X,Y[,THETA]", help="start pose, heading THETA in radians "
                        "(omitted: the robot's own); with --goal, instead of --case")
    parser.add_argument("--goal", metavar="X,Y[,THETA]", help="goal pose (THETA omitted: any heading)")
    parser.add_argument("--mode", choices=("plan", "follow", "interleave"),
                        help="plan only, follow the whole plan, or plan while moving "
                             "(default: interleave with a controller, else plan)")
    parser.add_argument("--seed", type=int, help="seed of every random stream (default 0)")
    parser.add_argument("--set", action="append", metavar="KIND.KEY=VALUE", dest="sets",
                        help="set a plugin parameter, repeatable (e.g. planner.heuristic=zero, "
                             "smoother.iterations=50, metric.cusps.angle=45)")
    parser.add_argument("--perturb", metavar="N:DX,DY", help="displace the robot by (DX, DY) after "
                        "its N-th waypoint to force a replan (the homework: 15:0,-1.2)")
    parser.add_argument("--waypoint-threshold", metavar="M", help="reach distance for waypoints "
                        "(default: the world's arrival_threshold, 0.005 m unless it sets one; "
                        "hw0's coarse cases 0.08 m)")
    parser.add_argument("--goal-threshold", metavar="M", help="reach distance for the goal (same default)")
    parser.add_argument("--max-time", metavar="S",
                        help="simulated-time bound in seconds; beyond it the run is 'stuck' (default 20000)")
    parser.add_argument("--timeout", metavar="S", default=None,
                        help=f"wall-clock limit of the whole run in seconds; beyond it the run ends "
                             f"with status timeout, exit 1 (default {DEFAULT_TIMEOUT:g}; 0 = none)")
    parser.add_argument("--out", metavar="DIR",
                        help=f"write DIR/result.json and DIR/plot.png (default: ./{DEFAULT_OUT}; "
                             "with --replay nothing is written unless --out is given)")
    parser.add_argument("--no-save", action="store_true", help="write nothing, print the summary only")
    from navfw.commands.plot_flags import add_arguments as add_plot_arguments
    add_plot_arguments(parser)
    from navfw.commands.animation_flags import add_arguments as add_animation_arguments
    add_animation_arguments(parser)


def config_from_args(args: argparse.Namespace, scenario: dict[str, Any] | None = None):
    """A RunConfig from parsed arguments laid over a scenario (all value errors are BadInput)."""
    from navfw.errors import BadInput
    from navfw.runner import Perturb, PluginChoice, RunConfig

    scenario = scenario or {}
    sets = parse_sets(args.sets)

    def choice(kind: str, required: bool) -> PluginChoice | None:
        flag = getattr(args, kind)
        from_file = scenario.get(kind)
        name = flag or (from_file["name"] if from_file else None)
        params: dict[str, Any] = {}
        if from_file and from_file["name"] == (name or DEFAULT_PLUGIN[kind]):
            params.update(from_file["params"])
        params.update(sets[kind])
        if name is None and not params and not required:
            return None
        if name is None and kind not in DEFAULT_PLUGIN:
            raise BadInput(f"--set {kind}.KEY=VALUE needs --{kind} NAME (e.g. --{kind} shortcut)")
        return PluginChoice(name or DEFAULT_PLUGIN[kind], params)

    if args.start is not None or args.goal is not None:
        if args.case is not None:
            raise BadInput("give either --case or --start/--goal, not both")
        case = None
        start = None if args.start is None else parse_pose(args.start, "--start")
        goal = None if args.goal is None else parse_pose(args.goal, "--goal")
    elif args.case is not None:
        case, start, goal = args.case, None, None
    else:
        case, start, goal = scenario.get("case"), scenario.get("start"), scenario.get("goal")
    perturb = parse_perturb(args.perturb) if args.perturb is not None else scenario.get("perturb")
    controller = choice("controller", False)
    return RunConfig(
        world=choice("world", True),
        planner=choice("planner", True),
        robot=choice("robot", False),
        controller=controller,
        estimator=choice("estimator", False),
        smoother=choice("smoother", False),
        metric_params={**(scenario.get("metrics") or {}), **metric_params(sets["metric"])},
        case=case, start=start, goal=goal,
        mode=args.mode if args.mode is not None else scenario.get("mode"),
        seed=args.seed if args.seed is not None else scenario.get("seed", 0),
        perturb=None if perturb is None else Perturb(*perturb),
        waypoint_threshold=_number(args.waypoint_threshold, "--waypoint-threshold",
                                   scenario.get("waypoint_threshold")),
        goal_threshold=_number(args.goal_threshold, "--goal-threshold", scenario.get("goal_threshold")),
        max_time=_number(args.max_time, "--max-time", scenario.get("max_time", 20000.0)),
        stall_time=scenario.get("stall_time", 120.0),
    )


def _number(flag: str | None, what: str, fallback: float | None) -> float | None:
    return fallback if flag is None else parse_positive(flag, what)


def main(args: argparse.Namespace) -> int:
    from navfw.errors import BadInput

    if args.no_save and args.out is not None:
        raise BadInput("--no-save writes nothing, --out says where to write: give one of them")
    if args.replay is not None:
        return replay(args)
    # Forked first (matplotlib's import then overlaps everything below); a run that turns
    # out to write nothing lets it go unused.
    with _plot_worker(not args.no_save) as worker:
        return _run(args, worker)


def _run(args: argparse.Namespace, worker: Any) -> int:
    """`navfw run` from a scenario and flags, plot.png drawn by `worker`."""
    from navfw.errors import BadInput
    from navfw.runner import build

    scenario: dict[str, Any] = {}
    if args.scenario is not None:
        from navfw.scenario import load_scenario
        scenario = load_scenario(args.scenario)
    config = config_from_args(args, scenario)
    driving = [f for f in ("perturb", "waypoint_threshold", "goal_threshold", "max_time")
               if getattr(args, f) is not None]
    if driving and config.controller is None and config.mode in (None, "plan"):
        flags = ", ".join("--" + f.replace("_", "-") for f in driving)
        verb, them = ("matter", "them") if len(driving) > 1 else ("matters", "it")
        raise BadInput(f"{flags} only {verb} when the robot drives: add --controller NAME "
                       f"(e.g. p), or drop {them}")
    if config.controller is None and (config.mode in ("follow", "interleave")):
        from dataclasses import replace
        from navfw.runner import PluginChoice
        config = replace(config, controller=PluginChoice(DEFAULT_PLUGIN["controller"]))
    animate = args.animate or scenario.get("animate")
    options = _animation_options(args, animate)
    pictures = _plot_options(args)
    out = None if args.no_save else Path(args.out or scenario.get("out") or DEFAULT_OUT)
    limit = _timeout(args)
    if animate:
        from navfw.files import check_writable_file
        check_writable_file(animate, "--animate")
    pipeline = build(config)
    if out is not None:
        prepare_out(out)
    result = run_bounded(pipeline, limit)
    if result is None:
        return _timed_out(limit)
    if result.status in ("invalid_start", "invalid_goal"):   # bad input: its one line only
        raise BadInput(result.message)
    # Files first: a closed stdout (`| head`) must not lose them.
    data = result.to_dict() if out is not None or animate else None   # packed once for all outputs
    wrote = _write(result, out, data, pictures, worker)
    if animate:
        _animate(data, animate, options)
    _print(result.summary_lines() + _compiled_line() + wrote)
    return result.exit_code


def _compiled_line() -> list[str]:
    """The summary's line on kernels this run compiled (first use on a machine), if any."""
    from navfw.compile_clock import compile_seconds

    seconds = compile_seconds()
    return [f"compiled      {seconds:.1f} s of navfw kernels (first use on this machine, cached "
            "now; not planning time)"] if seconds > 0.05 else []


def _plot_worker(saving: bool):
    """A PlotWorker standing by to draw plot.png when the run saves one (navfw.viz.plot_worker)."""
    from navfw.viz.plot_worker import PlotWorker

    return PlotWorker.start() if saving else PlotWorker()


class _WallClockExpired(KeyboardInterrupt):
    """Raised by the SIGALRM handler. Like Ctrl-C (a KeyboardInterrupt, so a plugin's
    `except Exception` cannot swallow it and the OMPL bridge stops its planner and re-raises
    it); run_bounded turns it into status timeout."""


def _timeout(args: argparse.Namespace) -> float:
    """The --timeout value in seconds (0 = no limit)."""
    from navfw.errors import BadInput

    if args.timeout is None:
        return DEFAULT_TIMEOUT
    try:
        value = float(args.timeout)
        if not (value >= 0 and math.isfinite(value)):
            raise ValueError
    except ValueError:
        raise BadInput(f"--timeout: {args.timeout!r} is not a number of seconds >= 0 (0 = no limit)") from None
    return value


def run_bounded(pipeline: Any, limit: float):
    """run_pipeline(pipeline), or None when it used up `limit` wall-clock seconds.

    SIGALRM interrupts Python code; a plugin stuck in native code that never returns to Python
    gets a grace of 5 s, then a watchdog thread ends the process (exit 1, status timeout).
    """
    import signal
    import threading

    from navfw.runner import run_pipeline

    if limit <= 0 or threading.current_thread() is not threading.main_thread():
        return run_pipeline(pipeline)

    armed = [True]

    def expire(signum, frame):
        if armed[0]:
            raise _WallClockExpired

    done = threading.Event()

    def watchdog() -> None:
        if not done.wait(limit + 5.0):
            _print_timeout(limit, native=True)
            os._exit(1)

    previous = signal.signal(signal.SIGALRM, expire)
    try:
        threading.Thread(target=watchdog, name="navfw-run-timeout", daemon=True).start()
        signal.setitimer(signal.ITIMER_REAL, limit)
        return run_pipeline(pipeline)
    except _WallClockExpired:
        return None
    finally:
        armed[0] = False
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        done.set()


def _print_timeout(limit: float, native: bool = False) -> None:
    print(f"status        timeout  (the run exceeded its wall-clock limit of {limit:g} s"
          + (", inside a plugin's native code" if native else "")
          + "; raise it with --timeout S, 0 = no limit)", flush=True)


def _timed_out(limit: float) -> int:
    """What `navfw run` does when the wall-clock limit ended the run: say so, exit 1."""
    from navfw.errors import EXIT_FAILED

    _print_timeout(limit)
    return EXIT_FAILED


def _print(lines: list[str]) -> None:
    for line in lines:
        print(line)


def replay(args: argparse.Namespace) -> int:
    """`--replay result.json`: rebuild the recorded run, repeat it, compare, exit 0 / 1."""
    from navfw import __version__
    from navfw.errors import BadInput
    from navfw.replay import compare
    from navfw.results import load_result
    from navfw.runner import build
    from navfw.scenario import config_from_inputs

    given = [name for name in RUN_FLAGS if getattr(args, name) is not None]
    if args.scenario is not None or given:
        extra = ["SCENARIO"] if args.scenario is not None else []
        flags = extra + ["--" + g.replace("_", "-").replace("sets", "set") for g in given]
        raise BadInput(f"--replay repeats the recorded run exactly; drop {', '.join(flags)} "
                       "(to change a recorded run, write a scenario file)")
    recorded = load_result(args.replay)
    options = _animation_options(args, args.animate)
    pictures = _plot_options(args)
    if not args.no_save and args.out is not None:
        prepare_out(args.out)
    if "inputs" not in recorded:
        raise BadInput(f"{args.replay}: has no `inputs` to replay")
    config = config_from_inputs(recorded["inputs"], args.replay)
    limit = _timeout(args)
    if args.animate:
        from navfw.files import check_writable_file
        check_writable_file(args.animate, "--animate")
    result = run_bounded(build(config), limit)
    if result is None:
        return _timed_out(limit)
    for line in result.summary_lines():
        print(line)
    if recorded.get("navfw_version") not in (None, __version__):
        print(f"note          recorded with navfw {recorded['navfw_version']}, replayed with {__version__}")
    checks = compare(recorded, result)
    for check in checks:
        print(f"{'same' if check.ok else 'DIFFERS':13} {check.what}" + (f": {check.detail}" if check.detail else ""))
    save = not args.no_save and args.out is not None
    data = result.to_dict() if save or args.animate else None   # packed once for all outputs
    if save:
        _print(_write(result, Path(args.out), data, pictures))
    if args.animate:
        _animate(data, args.animate, options)
    bad = [c.what for c in checks if not c.ok]
    if bad:
        print(f"replay        the outcome DIFFERS from {args.replay} ({', '.join(bad)})")
        stopped = ((recorded.get("plan") or {}).get("stats") or {}).get("stopped_by")
        if stopped in ("time_limit", "time_limit_or_solution"):
            print("why           the recorded plan stopped on its time limit, which depends on the "
                  "machine's speed; for runs that replay exactly give the planner an iteration "
                  "budget, --set planner.iterations=N, where it has one (navfw show planner NAME)")
        return 1
    print(f"replay        the outcome matched {args.replay} exactly")
    return 0


def _write(result: Any, out: Path | None, data: dict[str, Any], pictures: Any = None,
           worker: Any = None) -> list[str]:
    """Write DIR/result.json and DIR/plot.png from the result's `data` (its to_dict(): the file
    and the picture are drawn from the same form), the picture by `worker` (a PlotWorker)
    when given; returns the summary line saying so."""
    if out is None:
        return []
    out.mkdir(parents=True, exist_ok=True)
    result.save(out / "result.json", data)
    if worker is None:
        from navfw.viz.plot_worker import draw_here
        draw_here(data, out / "plot.png", pictures)
    else:
        worker.draw(data, out / "plot.png", pictures)
    return [f"wrote         {out / 'result.json'}, {out / 'plot.png'}"]


def _plot_options(args: argparse.Namespace):
    """The framing of plot.png and the animation (--view, --whole-world)."""
    from navfw.commands.plot_flags import options_from_args
    return options_from_args(args)


def _animation_options(args: argparse.Namespace, animate: str | None):
    """Validate the animation flags before the run (a bad file type should not cost a run)."""
    from navfw.commands.animation_flags import check_used, options_from_args
    check_used(args, animate)
    if not animate:
        return None
    return options_from_args(args, animate)


def _animate(data: dict[str, Any], path: str, options: Any) -> None:
    """Animate the run whose result.json form is `data`."""
    from navfw.viz.animation import animate
    from navfw.viz.view import view_of

    written = animate(view_of(data), path, options)
    print(f"animated      {written.path} ({len(written.frames)} frames, {written.size[0]}x{written.size[1]} px)")
