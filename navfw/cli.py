"""The `navfw` command line: a thin dispatcher over navfw.commands.*.

Only argparse is imported up front; each command imports what it needs when it runs, so
`navfw --help` and `navfw list` never pay for OMPL, FCL, matplotlib or a JIT.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import re
import sys

#: Sub-commands, each a module navfw.commands.<name> with `add_arguments` and `main`.
COMMANDS = ("run", "list", "show", "plot", "bench", "compare", "check", "new")

EPILOG = """exit codes: 0 success, 1 the run failed (no path, stuck, timeout, collision),
2 bad input, 3 a plugin could not be loaded, 130 interrupted"""


class _Parser(argparse.ArgumentParser):
    """argparse that takes `--start -0.5,5.5` as a value, not an option (hw0's cases need it).

    argparse only treats plain negative numbers ('-2', '-.5') as values; coordinates such as
    '-2,-6' and perturbations such as '-1:0,1' start with '-' too. Any word starting with '-'
    and a digit is a value (the rule Python 3.13's argparse adopted); no navfw option looks so.
    Sub-command parsers inherit it (add_subparsers uses the parent's class).
    """

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-\.?\d")


def make_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="navfw", description="Plugin framework for 2D robot navigation.", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"navfw {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        module = importlib.import_module(f"navfw.commands.{name.replace('-', '_')}")
        doc = (module.__doc__ or "").strip().splitlines()[0]
        cmd = sub.add_parser(name, help=doc, description=module.__doc__, epilog=EPILOG,
                             formatter_class=argparse.RawDescriptionHelpFormatter)
        cmd.add_argument("--debug", action="store_true", help="show tracebacks and debug logs")
        cmd.add_argument("-v", "--verbose", action="store_true", help="log progress (and OMPL's log)")
        module.add_arguments(cmd)
        cmd.set_defaults(_module=module)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    parser = make_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    debug = getattr(args, "debug", False)
    logging.basicConfig(level=logging.DEBUG if debug else logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    from navfw.errors import NavfwError

    try:
        return int(args._module.main(args) or 0)
    except NavfwError as exc:
        if debug:
            raise
        print(f"navfw: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print("navfw: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug: one line, unless --debug
        if debug:
            raise
        print(f"navfw: internal error: {type(exc).__name__}: {exc} (rerun with --debug for the "
              "traceback)", file=sys.stderr)
        return 1


def _version() -> str:
    from navfw import __version__

    return __version__


if __name__ == "__main__":
    sys.exit(main())
