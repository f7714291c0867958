"""Benchmark planners: every planner on every query of every world, isolated runs, resumable.

Reads a TOML experiment (`navfw bench --example` prints one), streams one record per run to
DIR/runs.jsonl, prints the summary and writes DIR/report/ (tables and plots).
"""

from __future__ import annotations

import argparse
import os


def add_executor_arguments(parser: argparse.ArgumentParser) -> None:
    """Options shared by `bench` and `compare`."""
    parser.add_argument("-j", "--jobs", type=int, default=max(1, (os.cpu_count() or 2) // 2),
                        help="runs in parallel (local processes, or Dask workers of a local cluster)")
    parser.add_argument("--executor", choices=("local", "dask"), default="local",
                        help="local process pool (default) or Dask distributed")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="Dask scheduler to connect to, e.g. tcp://10.0.0.5:8786 (implies --executor dask)")
    parser.add_argument("--ompl-log", metavar="FILE",
                        help="also write OMPL's benchmark log (FILE, or one log per problem if FILE is a directory/)")
    parser.add_argument("--no-plots", action="store_true", help="skip the plots of DIR/report/")


EXIT_CODES = """exit codes: 0 every run recorded, none crashed or killed; 1 some run crashed or was killed
at its run_timeout (all runs are still recorded; the summary counts them); 2 bad input (the
experiment, --out, a folder another navfw process is writing, --resume of another
experiment); 130 interrupted (Ctrl-C or SIGTERM: the runs finished so far are kept)"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("config", nargs="?", metavar="CONFIG.toml", help="the experiment")
    parser.add_argument("--out", metavar="DIR", help="output directory (default: bench-NAME)")
    parser.add_argument("--resume", action="store_true",
                        help="continue a benchmark in DIR: skip the runs already in runs.jsonl")
    parser.add_argument("--example", action="store_true", help="print a commented example experiment")
    parser.add_argument("--report-only", action="store_true",
                        help="run nothing: rebuild DIR/report/ (and --ompl-log) from DIR/runs.jsonl")
    add_executor_arguments(parser)


def execute(exp, args: argparse.Namespace, out: str) -> int:
    """Run `exp` with the executor options of `args`, print the summary; shared with `compare`."""
    from navfw.bench.driver import run_benchmark
    from navfw.bench.report import format_summary
    from navfw.errors import BadInput

    if args.jobs < 1:
        raise BadInput(f"-j/--jobs: {args.jobs} must be >= 1")
    from navfw.commands.common import prepare_out
    prepare_out(out)
    if args.ompl_log:
        check_ompl_log_target(args.ompl_log)
    outcome = run_benchmark(exp, out, jobs=args.jobs, executor=args.executor, scheduler=args.scheduler,
                            resume=getattr(args, "resume", False), ompl_log_path=args.ompl_log,
                            write_plots=not args.no_plots)
    print(format_summary(outcome.summary))
    print(f"\n{outcome.ran} runs in {outcome.seconds:.1f} s"
          + (f" ({outcome.skipped} already done)" if outcome.skipped else "")
          + f"; wrote {out}/runs.jsonl" + ("" if args.no_plots else f", {out}/report/")
          + (f", {args.ompl_log}" if args.ompl_log else ""))
    return exit_code(outcome.summary)


def exit_code(summary: dict) -> int:
    """0 when every run was recorded and none crashed or was killed at its run_timeout; 1 when
    some did (they are recorded, and counted in the summary's `crashed`/`killed` line)."""
    from navfw.bench.report import failures

    crashed, killed = failures(summary)
    return 1 if crashed or killed else 0


def check_ompl_log_target(path: str) -> None:
    """BadInput before any run unless the OMPL log (a FILE, or a DIR/ of logs) can be written."""
    from pathlib import Path

    from navfw.files import check_writable_file, check_writable_folder

    if path.endswith("/") or Path(path).is_dir():
        check_writable_folder(path, "--ompl-log")
    else:
        check_writable_file(path, "--ompl-log")


def main(args: argparse.Namespace) -> int:
    from navfw.bench import config
    from navfw.errors import BadInput

    if args.example:
        print(config.EXAMPLE, end="")
        return 0
    if args.report_only:
        return report_only(args)
    if not args.config:
        raise BadInput("give an experiment file (navfw bench CONFIG.toml --out DIR); "
                       "`navfw bench --example` prints one to start from")
    exp = config.load(args.config)
    return execute(exp, args, args.out or f"bench-{exp.name}")


def report_only(args: argparse.Namespace) -> int:
    """Summarise an existing DIR/runs.jsonl (e.g. of a killed benchmark) without running anything."""
    from navfw.bench import report, store
    from navfw.errors import BadInput

    if not args.out:
        raise BadInput("--report-only needs --out DIR (the folder holding runs.jsonl)")
    import json
    from pathlib import Path

    from navfw.bench.driver import write_ompl_log

    if args.ompl_log:
        check_ompl_log_target(args.ompl_log)
    records = store.read_runs(args.out)
    meta_path = Path(args.out) / "experiment.json"
    try:
        meta = json.loads(meta_path.read_text()) if meta_path.exists() else {}
    except ValueError:
        raise BadInput(f"{meta_path}: malformed JSON (not written by navfw bench)") from None
    order = {rid: i for i, rid in enumerate(meta.get("order", []))}
    records.sort(key=lambda r: order.get(r["id"], len(order)))     # the experiment's order
    timeout = meta.get("run_timeout")
    lock = store.FolderLock(args.out)      # a benchmark still writing this folder: refuse
    try:
        summary = report.summarize(records) if args.no_plots else report.write_report(args.out, records, timeout)
        print(report.format_summary(summary))
        if args.ompl_log:
            write_ompl_log(args.ompl_log, records, meta.get("name", "navfw"),
                           planner_time=meta.get("planner_time"))
    finally:
        lock.release()
    return exit_code(summary)
