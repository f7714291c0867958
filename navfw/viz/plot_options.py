"""How plot.png (and an animation) frames a run: typed options, free of numpy/matplotlib and of
argparse (the flags are navfw.commands.plot_flags)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PlotOptions:
    """How plot.png (and an animation) frames a run."""

    view: str = "auto"     # "auto": frame the run when it uses a small part of the world; "whole"
