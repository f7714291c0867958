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

from navfw import compile_clock, interrupts

#: Sub-commands, each a module navfw.commands.<name> with `add_arguments` and `main`.
COMMANDS = ("run", "list", "show", "plot", "bench", "compare", "suite", "check", "new")

EPILOG = """exit codes: 0 success, 1 the run failed (no path, stuck, timeout, collision, a plugin
raised, an output could not be written; bench: a run crashed or was killed), 2 bad input,
3 a plugin could not be loaded, 130 interrupted (Ctrl-C or SIGTERM); see docs/reliability.md"""

#: Exit code of an interrupted command (Ctrl-C, and SIGTERM, which navfw treats the same way).
EXIT_INTERRUPTED = 130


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

    def error(self, message: str):
        """Bad command-line input is one line (exit 2), like every other bad input; argparse
        would print the whole usage block first (12 lines for `navfw run --seed x`)."""
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def make_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="navfw", description="Plugin framework for 2D robot navigation.", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"navfw {_version()}")
    # Also accepted before the sub-command (`navfw --debug show ...`); SUPPRESS keeps the
    # sub-command's own --debug from resetting it.
    parser.add_argument("--debug", action="store_true", default=False, help="show tracebacks and debug logs")
    parser.add_argument("-v", "--verbose", action="store_true", default=False,
                        help="log progress (and OMPL's log)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    parser.set_defaults(_parser=parser)
    for name in COMMANDS:
        module = importlib.import_module(f"navfw.commands.{name.replace('-', '_')}")
        doc = (module.__doc__ or "").strip().splitlines()[0]
        cmd = sub.add_parser(name, help=doc, description=module.__doc__,
                             epilog=getattr(module, "EXIT_CODES", EPILOG),
                             formatter_class=argparse.RawDescriptionHelpFormatter)
        cmd.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                         help="show tracebacks and debug logs")
        cmd.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS,
                         help="log progress (and OMPL's log)")
        module.add_arguments(cmd)
        cmd.set_defaults(_module=module, _parser=cmd)
    return parser


def _say_compiling() -> None:
    print("navfw: compiling navfw's kernels for their first use on this machine (cached for "
          "later runs; not counted as planning time)", file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    parser = make_parser()
    args, unknown = parser.parse_known_args(argv)
    if unknown:   # the sub-command's own error, so its line points to `navfw COMMAND --help`
        args._parser.error(f"unrecognized arguments: {' '.join(unknown)}")
    if args.command is None:
        parser.print_help()
        return 2
    debug = getattr(args, "debug", False)
    logging.basicConfig(level=logging.DEBUG if debug else logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    from navfw.blame import DEBUG_HINT
    from navfw.errors import NavfwError, PluginCrashed
    from navfw.files import remove_created_empty_folders

    code = 1
    previous = interrupts.install()
    compile_clock.on_first_compile(_say_compiling)
    try:
        code = int(args._module.main(args) or 0)
        if code != EXIT_INTERRUPTED:
            interrupts.raise_if_pending()  # a Ctrl-C swallowed after the run's last checkpoint
        return code
    except NavfwError as exc:
        code = exc.exit_code
        if debug:
            raise
        hint = f" ({DEBUG_HINT})" if isinstance(exc, PluginCrashed) else ""
        print(f"navfw: error: {exc}{hint}", file=sys.stderr)
        return exc.exit_code
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stderr.close()
        code = 0
        return 0
    except KeyboardInterrupt:
        code = EXIT_INTERRUPTED
        print("navfw: interrupted", file=sys.stderr)
        _forget_unhandled_interrupt()
        return EXIT_INTERRUPTED
    except MemoryError as exc:
        if debug:
            raise
        print(f"navfw: error: out of memory{': ' + str(exc) if str(exc) else ''} (an input is too "
              "large for this machine; see docs/reliability.md for the size limits)", file=sys.stderr)
        return 1
    except Exception as exc:  # a bug: one line, unless --debug
        if debug:
            raise
        print(f"navfw: internal error: {type(exc).__name__}: {exc} (rerun with --debug for the "
              "traceback)", file=sys.stderr)
        return 1
    finally:
        if code != 0:                      # no empty --out folders left by a failed command
            remove_created_empty_folders()
        interrupts.restore(previous)


def _forget_unhandled_interrupt() -> None:
    """Exit 130, not "killed by SIGINT", after a Ctrl-C that landed inside an `eval` of a string.

    CPython (3.11) marks a KeyboardInterrupt leaving any string `eval` (the standard library's
    namedtuple builds its classes so, e.g. while numba imports) as unhandled and, at exit, kills
    the process with SIGINT, although navfw caught it. A successful string eval clears the mark.
    Measured: 2 runs in 100 ended -2 after printing "navfw: interrupted" before this.
    """
    eval("None")  # a constant: the point is the string eval's bookkeeping


def _version() -> str:
    from navfw import __version__

    return __version__


if __name__ == "__main__":
    sys.exit(main())
