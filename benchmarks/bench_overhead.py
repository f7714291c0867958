"""Framework overhead of `navfw bench`: the six hw0 cases x 4 grid planners x 5 seeds (120 runs)
with -j 2, through the CLI as a user runs it.

Prints the wall time per run of the whole command (target: at most 30 ms on average), the
mean planning time and the mean per-run overhead (a record's wall_s - time_s: fork, world
queries, metrics, result transfer), and, side by side in the same process, the same 120 tasks
run in-process without isolation (the cost of the forked, bounded runs is the difference).

    python benchmarks/bench_overhead.py [--jobs 2] [--repeat 2]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PLANNERS = ("astar", "weighted-astar", "jps", "theta-star")
TARGET_MS = 30.0

CONFIG = """name = "overhead"
seeds = 5
[budget]
planner_time = 5.0
run_timeout = 60.0
[[worlds]]
name = "hw0"
queries = [{ cases = "all" }]
""" + "".join(f'[[planners]]\nname = "{p}"\n' for p in PLANNERS)


def cli_bench(folder: Path, jobs: int) -> float:
    """Seconds of one `navfw bench` (whole command: start-up, warm-up, 120 runs, summary)."""
    cfg = folder / "overhead.toml"
    cfg.write_text(CONFIG)
    out = folder / f"out-{time.monotonic_ns()}"
    started = time.perf_counter()
    subprocess.run([sys.executable, "-m", "navfw.cli", "bench", str(cfg), "--out", str(out),
                    "-j", str(jobs), "--no-plots"], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env={**os.environ, "MPLBACKEND": "Agg"})
    seconds = time.perf_counter() - started
    from navfw.bench import store
    cli_bench.records = store.read_runs(out)
    return seconds


def in_process(folder: Path) -> float:
    """Seconds to run the same tasks in this process, one after the other, without forking."""
    import tomllib

    from navfw.bench import config, execute, tasks

    plan = tasks.expand(config.parse(tomllib.loads(CONFIG)))
    for task in plan.tasks:
        execute.prepare(task)
    started = time.perf_counter()
    for task in plan.tasks:
        execute.run_task(task)
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    runs = 6 * len(PLANNERS) * 5
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        cli_bench(folder, args.jobs)                  # warm the numba cache and the page cache
        totals, inproc = [], []
        for _ in range(args.repeat):
            totals.append(cli_bench(folder, args.jobs))
            inproc.append(in_process(folder))
        records = cli_bench.records
    total = min(totals)
    per_run_ms = 1000 * total / runs
    plan_ms = 1000 * statistics.mean(r["time_s"] for r in records)
    wall_ms = 1000 * statistics.mean(r["wall_s"] for r in records)
    over_ms = 1000 * statistics.mean(r["wall_s"] - r["time_s"] for r in records)
    inproc_ms = 1000 * min(inproc) / runs
    print(f"navfw bench, {runs} runs (6 hw0 cases x {len(PLANNERS)} grid planners x 5 seeds), -j {args.jobs}")
    print(f"  whole command        {total:6.2f} s  = {per_run_ms:6.1f} ms wall per run "
          f"(target <= {TARGET_MS:g} ms: {'met' if per_run_ms <= TARGET_MS else 'NOT met'}); "
          f"best of {args.repeat}: {', '.join(f'{t:.2f}' for t in totals)} s")
    print(f"  per record           planning {plan_ms:6.2f} ms, wall {wall_ms:6.2f} ms, "
          f"overhead (wall - planning) {over_ms:6.2f} ms")
    print(f"  in-process, no fork  {inproc_ms:6.2f} ms per run (same tasks, serial)")
    print(f"  ratio whole command per run / in-process run: {per_run_ms / max(inproc_ms, 1e-9):.1f}x")


if __name__ == "__main__":
    main()
