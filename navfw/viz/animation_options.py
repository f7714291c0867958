"""The animation options and their --animate flags, kept free of numpy/matplotlib so that
setting up the CLI parser (`navfw --help`) stays fast."""

from __future__ import annotations

import argparse
from dataclasses import dataclass


@dataclass(frozen=True)
class AnimationOptions:
    """How an animation is sampled and sized."""

    stride: int | None = None      # trajectory steps per frame; None = as needed for max_frames
    max_frames: int = 120          # bound on the driving frames (tree growth adds tree_frames)
    dpi: int = 100
    fps: int = 15
    tree_frames: int = 30          # frames spent growing a sampling planner's tree (0 = none)
    hold: float = 1.5              # seconds the last frame stays up
    view: str = "auto"             # framing, as plot.png's (navfw.viz.framing): "auto" or "whole"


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


#: The flags that only shape an animation (meaningless without --animate).
SHAPING_FLAGS = ("animate_stride", "animate_max_frames", "animate_dpi", "animate_fps", "animate_tree_frames")


def check_used(args: argparse.Namespace, animate: str | None) -> None:
    """Refuse --animate-fps and friends when no animation is written (they would be ignored)."""
    given = ["--" + n.replace("_", "-") for n in SHAPING_FLAGS if getattr(args, n, None) is not None]
    if given and not animate:
        from navfw.errors import BadInput

        verb, them = ("shapes", "it") if len(given) == 1 else ("shape", "them")
        raise BadInput(f"{', '.join(given)} {verb} an animation: add --animate FILE.gif, or drop {them}")
