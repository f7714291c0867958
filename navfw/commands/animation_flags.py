"""The --animate flags of `run` and `plot`: declared on the parser, read into AnimationOptions.

The argparse namespace stops here: navfw.viz receives the typed AnimationOptions. Kept free of
numpy/matplotlib so that setting up the CLI parser (`navfw --help`) stays fast.
"""

from __future__ import annotations

import argparse

from navfw.errors import BadInput
from navfw.viz.animation_options import AnimationOptions

#: The flags that only shape an animation (meaningless without --animate), with their ranges.
SHAPING_FLAGS = {"animate_stride": (1, 10**9), "animate_max_frames": (2, 100000),
                 "animate_dpi": (10, 600), "animate_fps": (1, 120), "animate_tree_frames": (0, 10000)}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The --animate flags shared by `run` and `plot`."""
    d = AnimationOptions()
    parser.add_argument("--animate", metavar="FILE.gif|FILE.mp4",
                        help="also write an animation of the run (MP4 needs ffmpeg)")
    parser.add_argument("--animate-stride", metavar="N", type=int,
                        help="trajectory steps per frame (default: enough to fit --animate-max-frames)")
    parser.add_argument("--animate-max-frames", metavar="N", type=int,
                        help=f"at most N frames of driving (default {d.max_frames})")
    parser.add_argument("--animate-dpi", metavar="N", type=int,
                        help=f"resolution in dots per inch; the figure is about 6 inches (default {d.dpi})")
    parser.add_argument("--animate-fps", metavar="N", type=int,
                        help=f"frames per second (default {d.fps})")
    parser.add_argument("--animate-tree-frames", metavar="N", type=int,
                        help=f"frames showing a sampling planner's tree grow (default {d.tree_frames}, 0 = off)")


def check_used(args: argparse.Namespace, animate: str | None) -> None:
    """Refuse --animate-fps and friends when no animation is written (they would be ignored)."""
    given = ["--" + n.replace("_", "-") for n in SHAPING_FLAGS if getattr(args, n, None) is not None]
    if given and not animate:
        verb, them = ("shapes", "it") if len(given) == 1 else ("shape", "them")
        raise BadInput(f"{', '.join(given)} {verb} an animation: add --animate FILE.gif, or drop {them}")


def options_from_args(args: argparse.Namespace, path: str) -> AnimationOptions:
    """Validated AnimationOptions from the flags, checking the output format first."""
    from navfw.viz.animation import check_target

    check_target(path)
    for name, (low, high) in SHAPING_FLAGS.items():
        value = getattr(args, name, None)
        if value is not None and not low <= value <= high:
            flag = "--" + name.replace("_", "-")
            raise BadInput(f"{flag}: {value} is out of range [{low}, {high}]")
    d = AnimationOptions()

    def given(name: str, default: int) -> int:
        value = getattr(args, name, None)
        return default if value is None else value

    from navfw.commands.plot_flags import options_from_args as plot_options_from_args

    return AnimationOptions(stride=getattr(args, "animate_stride", None),
                            view=plot_options_from_args(args).view,
                            max_frames=given("animate_max_frames", d.max_frames),
                            dpi=given("animate_dpi", d.dpi),
                            fps=given("animate_fps", d.fps),
                            tree_frames=given("animate_tree_frames", d.tree_frames))
