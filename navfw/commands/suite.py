"""Run a shipped benchmark suite in one command: `navfw suite list`, `navfw suite run NAME --out DIR`.

A suite is a set of bench experiments shipped with navfw (maps, scenes and queries included);
`run` runs each part through the bench machinery into DIR/PART/ and writes the suite report,
DIR/suite.md: per scenario a table of success, valid, time (collision / other), length,
curvature, AOL, cusps and clearance, with anytime curves where planners record them.
"""

from __future__ import annotations

import argparse

EXIT_CODES = """exit codes: 0 every run of every part recorded, none crashed or killed; 1 some run
crashed or was killed (all recorded, counted in the part's summary); 2 bad input (an unknown
suite, --out); 130 interrupted"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from navfw.commands.bench import add_executor_arguments

    parser.add_argument("action", choices=("list", "run"), help="list the shipped suites, or run one")
    parser.add_argument("name", nargs="?", metavar="NAME", help="the suite to run (see `navfw suite list`)")
    parser.add_argument("--out", metavar="DIR", help="output directory (default: suite-NAME)")
    parser.add_argument("--quick", action="store_true",
                        help="each part cut to its quick set (fewer queries, seeds and planners, "
                             "shorter budgets): about a minute on 2 cores")
    parser.add_argument("--resume", action="store_true", help="continue a suite run in DIR")
    add_executor_arguments(parser)


def main(args: argparse.Namespace) -> int:
    from navfw.bench import suite as suites
    from navfw.errors import BadInput

    if args.action == "list":
        if args.name:
            raise BadInput("`navfw suite list` takes no suite name")
        for name in suites.names():
            s = suites.load(name)
            print(f"{name}  {s.description}")
            for part in s.parts:
                note = " (full runs only)" if part.full_only else ""
                note += "" if suites.available(part) else " (not available here: needs " \
                                                           f"{part.requires})"
                print(f"  {part.name:<16} {part.what}{note}")
        return 0
    if not args.name:
        raise BadInput("`navfw suite run` needs a suite name (see `navfw suite list`)")
    return run(suites.load(args.name), args)


def run(suite, args: argparse.Namespace) -> int:
    """Every available part of `suite` into DIR/PART, then DIR/suite.md; the worst exit code."""
    import time
    from pathlib import Path

    from navfw.bench import store
    from navfw.bench import suite as suites
    from navfw.commands.bench import execute
    from navfw.commands.common import prepare_out

    out = Path(args.out or f"suite-{suite.name}")
    prepare_out(str(out))
    chosen, skipped = [], []
    for part in suite.parts:
        if part.full_only and args.quick:
            continue
        if not suites.available(part):
            skipped.append(f"{part.name} (needs {part.requires})")
            continue
        chosen.append((part, suites.experiment(part, args.quick)))   # all bad input first
    code, results, seconds = 0, {}, {}
    for part, exp in chosen:
        print(f"\n== suite {suite.name}: part {part.name} ({part.what})", flush=True)
        started = time.perf_counter()
        code = max(code, execute(exp, args, str(out / part.name)))
        seconds[part.name] = round(time.perf_counter() - started, 1)
        results[part.name] = store.read_runs(out / part.name)
    text = suites.write_suite_report(out, suite, results, skipped, args.quick,
                                     plots=not args.no_plots, seconds=seconds)
    print("\n" + text)
    print("part wall times: " + ", ".join(f"{k} {v:.1f} s" for k, v in seconds.items()))
    print(f"wrote {out}/index.html (the suite's page), {out}/suite.md, {out}/suite.json and one "
          "bench folder per part")
    return code
