"""Drive a whole benchmark: expand, skip what is done, execute, stream, report, OMPL log."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from navfw.bench import config as config_mod
from navfw.bench import executors, ompl_log, report, store, tasks as tasks_mod
from navfw.bench.progress import Progress


@dataclass
class Outcome:
    """What a benchmark session did."""

    records: list[dict[str, Any]]
    summary: dict[str, Any]
    ran: int
    skipped: int
    seconds: float


def run_benchmark(exp: config_mod.Experiment, out: str | Path, *, jobs: int = 1,
                  executor: str = "local", scheduler: str | None = None, resume: bool = False,
                  ompl_log_path: str | None = None, progress_stream: TextIO | None = None,
                  live: bool | None = None, write_plots: bool = True) -> Outcome:
    """Run every task of `exp` not yet in OUT/runs.jsonl, then write the report."""
    started = time.monotonic()
    out = Path(out)
    plan = tasks_mod.expand(exp)
    with store.RunStore(out, resume=resume) as runs:
        if resume:
            store.check_same_experiment(out, exp.name, exp.raw)
        store.write_json(out / "experiment.json", {"name": exp.name, "config": exp.raw,
                                                   "runs": len(plan.tasks),
                                                   "run_timeout": exp.budget.run_timeout,
                                                   "planner_time": exp.budget.planner_time,
                                                   "order": [t["id"] for t in plan.tasks]})
        todo = store.pending(plan.tasks, runs)
        skipped = len(plan.tasks) - len(todo)
        progress = Progress(len(plan.tasks), skipped, progress_stream, live)
        if todo:
            runner = executors.make_executor(executor, jobs, scheduler)
            try:
                for record in runner.run(todo):
                    runs.append(record)
                    progress.update(record)
            finally:
                runner.close()
                progress.close()
        wanted = {t["id"] for t in plan.tasks}
        records = [r for r in store.read_runs(runs.path) if r["id"] in wanted]
        order = {t["id"]: i for i, t in enumerate(plan.tasks)}
        records.sort(key=lambda r: order[r["id"]])
        # Still under the folder's lock: the report and log are this writer's too.
        if write_plots:
            summary = report.write_report(out, records, exp.budget.run_timeout)
        else:
            summary = report.summarize(records)
        if ompl_log_path:
            write_ompl_log(ompl_log_path, records, exp.name, exp.budget.memory_mb,
                           exp.budget.planner_time, f"navfw benchmark {exp.name}: {len(exp.worlds)} worlds, {len(exp.planners)} planners")
    return Outcome(records, summary, len(todo), skipped, time.monotonic() - started)


def write_ompl_log(path: str, records: list[dict[str, Any]], name: str, memory_mb: float = 0.0,
                   planner_time: float | None = None, setup: str = "") -> None:
    """OMPL's benchmark log: one file, or one per problem when `path` is a folder (ends in / or
    exists as one); used by a benchmark and by --report-only alike."""
    target = Path(path)
    if path.endswith("/") or target.is_dir():
        ompl_log.write_logs(target, records, name, planner_time, memory_mb, setup)
    else:
        ompl_log.write_log(target, records, name, planner_time, memory_mb, setup)
