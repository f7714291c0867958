"""Redraw a saved run from its result.json, without rerunning it (optionally as an animation).

The world is rebuilt from the recorded inputs through the plugin registry; the plan, the
replans and the driven trajectory come from the file.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("result", metavar="RESULT.json", help="a result.json written by `navfw run`")
    parser.add_argument("--out", metavar="FILE.png",
                        help="where to write the figure (default: RESULT.png next to the result)")
    from navfw.viz.animation_options import add_arguments as add_animation_arguments
    add_animation_arguments(parser)


def saved_plan(d: dict[str, Any]):
    """A Plan from its result.json form (path, status, cost; no search drawing)."""
    import numpy as np

    from navfw.types import Plan, PlanStatus

    cost = d.get("cost")
    path = np.asarray(d.get("path") or [], dtype=float)
    path = path if path.ndim == 2 and path.shape[1] in (2, 3) else path.reshape(-1, 2)
    return Plan(PlanStatus(d["status"]), path,
                cost if cost is not None else float("inf"), message=d.get("message", ""))


def world_of(inputs: dict[str, Any], where: str):
    """The recorded world, rebuilt with every recorded parameter."""
    from navfw import registry
    from navfw.errors import BadInput

    try:
        world = inputs["world"]
        return registry.create("world", world["name"], **dict(world.get("params") or {}))
    except (KeyError, TypeError) as exc:
        raise BadInput(f"{where}: its inputs do not name a world ({exc})") from None


def main(args: argparse.Namespace) -> int:
    import numpy as np

    from navfw.viz.animation import options_from_args, title_of, view_of_saved
    from navfw.errors import BadInput
    from navfw.viz.plotting import plot_run
    from navfw.viz.poses import footprint_of_inputs
    from navfw.results import load_result

    data = load_result(args.result)
    from navfw.viz.animation_options import check_used
    check_used(args, args.animate)
    options = options_from_args(args, args.animate) if args.animate else None
    out = Path(args.out) if args.out else Path(args.result).with_suffix(".png")
    _check_picture(out)
    if not isinstance(data.get("inputs"), dict) or not isinstance(data.get("plan"), dict):
        raise BadInput(f"{args.result}: has no recorded `inputs` and `plan` to draw")
    inputs = data["inputs"]
    world = world_of(inputs, args.result)
    try:  # everything read from the file, checked before drawing
        trajectory = np.asarray(data.get("trajectory") or [], dtype=float).reshape(-1, 4)
        robot = inputs.get("robot") or {}
        plan = saved_plan(data["plan"])
        replans = [saved_plan(p) for p in data.get("replan_plans", [])]
        from navfw.scenario import recorded_pose
        start, goal = (recorded_pose(inputs[k]) for k in ("start", "goal"))
        footprint = float((robot.get("params") or {}).get("radius", 0.0) or 0.0)
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise BadInput(f"{args.result}: malformed result.json ({type(exc).__name__}: {exc})") from None
    plot_run(world.drawing(), plan, start, goal,
             trajectory=trajectory if len(trajectory) > 1 else None, replans=replans,
             title=title_of(inputs, data.get("status", "")), out=out, footprint=footprint,
             robot_footprint=footprint_of_inputs(inputs) if inputs.get("robot") else None)
    print(f"wrote         {out}")
    if args.animate:
        from navfw.viz.animation import animate

        info = animate(view_of_saved(data, world), args.animate, options)
        print(f"animated      {info.path} ({len(info.frames)} frames, {info.size[0]}x{info.size[1]} px)")
    return 0


#: Picture formats `--out` accepts (what matplotlib's Agg backend writes).
PICTURE_SUFFIXES = (".png", ".pdf", ".svg", ".jpg", ".jpeg", ".webp", ".tif", ".tiff", ".eps", ".ps")


def _check_picture(out: Path) -> None:
    """Reject an --out matplotlib cannot write before rebuilding the world."""
    from navfw.errors import BadInput

    if out.suffix.lower() not in PICTURE_SUFFIXES:
        raise BadInput(f"--out {str(out)!r}: the picture must end in {', '.join(PICTURE_SUFFIXES)}")
    if out.is_dir():
        raise BadInput(f"--out {str(out)!r}: is a directory; give a file name such as plot.png")
    from navfw.commands.common import prepare_out
    prepare_out(out.parent, f"--out {str(out)!r}: its folder")
