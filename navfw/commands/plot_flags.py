"""The --view / --whole-world flags of `run` and `plot`: declared on the parser, read into
PlotOptions (navfw.viz receives the typed options, never the argparse namespace). Kept free of
numpy/matplotlib so that setting up the CLI parser (`navfw --help`) stays fast."""

from __future__ import annotations

import argparse

from navfw.viz.plot_options import PlotOptions


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The framing flags shared by `run` and `plot`."""
    parser.add_argument("--view", choices=("auto", "whole"), default=None,
                        help="what plot.png and the animation show: auto = the run (plan, drive, "
                             "start, goal) with a margin when it uses a small part of the world, "
                             "the rest of the world faded (default); whole = the whole world")
    parser.add_argument("--whole-world", action="store_true",
                        help="the same as --view whole")


def options_from_args(args: argparse.Namespace) -> PlotOptions:
    """PlotOptions from the parsed --view / --whole-world flags."""
    view = getattr(args, "view", None)
    if getattr(args, "whole_world", False):
        if view == "auto":
            from navfw.errors import BadInput

            raise BadInput("--whole-world contradicts --view auto: give one of them")
        view = "whole"
    return PlotOptions(view=view or "auto")
