"""Redraw a saved run from its result.json, without rerunning it (optionally as an animation).

Everything comes from the file (schema 2 records the world's drawing and the plans' search
drawings); only a schema-1 file has its world rebuilt from the recorded inputs. The picture is
drawn by the same code as a live run's (navfw.viz.view.view_of, plotting.plot_view).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("result", metavar="RESULT.json", help="a result.json written by `navfw run`")
    parser.add_argument("--out", metavar="FILE.png",
                        help="where to write the figure (default: RESULT.png next to the result)")
    from navfw.commands.plot_flags import add_arguments as add_plot_arguments
    add_plot_arguments(parser)
    from navfw.commands.animation_flags import add_arguments as add_animation_arguments
    add_animation_arguments(parser)


def main(args: argparse.Namespace) -> int:
    from navfw.errors import BadInput
    from navfw.results import load_result
    from navfw.commands.animation_flags import check_used, options_from_args
    from navfw.viz.plotting import plot_view
    from navfw.commands.plot_flags import options_from_args as plot_options_from_args
    from navfw.viz.view import view_of

    data = load_result(args.result)
    pictures = plot_options_from_args(args)
    check_used(args, args.animate)
    options = options_from_args(args, args.animate) if args.animate else None
    out = Path(args.out) if args.out else Path(args.result).with_suffix(".png")
    _check_picture(out)
    if not isinstance(data.get("inputs"), dict) or not isinstance(data.get("plan"), dict):
        raise BadInput(f"{args.result}: has no recorded `inputs` and `plan` to draw")
    view = view_of(data, args.result)     # everything read from the file, checked before drawing
    plot_view(view, out, pictures)
    print(f"wrote         {out}")
    if args.animate:
        from navfw.viz.animation import animate

        info = animate(view, args.animate, options)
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
