"""How an animation is sampled and sized (AnimationOptions), kept free of numpy/matplotlib so
that setting up the CLI parser (`navfw --help`) stays fast; the --animate flags that fill it are
navfw.commands.animation_flags."""

from __future__ import annotations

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
