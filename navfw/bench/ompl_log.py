"""Write benchmark records in OMPL's benchmark log format (ompl::tools::Benchmark::saveResultsToStream).

OMPL's `ompl_benchmark_statistics LOG -d DB.db` turns such a log into its SQLite database, which
Planner Arena reads. Every planner label of the experiment (grid planners included) is one
planner of the log; every record is one run. A log holds one experiment: `write_log` puts all
records in one (with world, query and seed columns to tell problems apart), `write_logs` writes
one log per (world, query), the way OMPL benchmarks one problem per experiment.
"""

from __future__ import annotations

import json
import platform
import socket
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

#: OMPL's PlannerStatus values, in enum order (the "status" ENUM of the log).
OMPL_STATUS = ("Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type",
               "Timeout", "Approximate solution", "Exact solution", "Crash", "Abort", "Infeasible")

_STATUS_CODE = {"solved": 6, "reached": 6, "approximate": 5, "timeout": 4, "invalid_start": 1,
                "invalid_goal": 2, "crash": 7, "stuck": 8, "no_path": 9}

#: (column as OMPL names it, SQL type, function of the record).
PROPERTIES: tuple[tuple[str, str, Any], ...] = (
    ("time", "REAL", lambda r: r["time_s"]),
    ("solved", "BOOLEAN", lambda r: int(bool(r["solved"]))),
    ("status", "ENUM", lambda r: _STATUS_CODE.get(r["status"], 0)),
    ("approximate solution", "BOOLEAN", lambda r: int(r["status"] == "approximate")),
    ("correct solution", "BOOLEAN", lambda r: int(bool(r["solved"]))),
    ("solution length", "REAL", lambda r: r["path_length"]),
    ("solution smoothness", "REAL", lambda r: r["smoothness"]),
    ("solution clearance", "REAL", lambda r: r["clearance"]),
    ("solution clearance min", "REAL", lambda r: r.get("clearance_min")),
    ("solution segments", "INTEGER", lambda r: max(0, r["waypoints"] - 1)),
    ("solution cost", "REAL", lambda r: r["path_cost"]),
    ("gap to best", "REAL", lambda r: r.get("_gap")),
    ("memory", "REAL", lambda r: r.get("memory_mb")),
    ("graph states", "INTEGER", lambda r: r["graph_states"]),
    ("expanded nodes", "INTEGER", lambda r: r["expanded"]),
    ("iterations", "INTEGER", lambda r: r["iterations"]),
    ("collision checks", "INTEGER", lambda r: r["collision_checks"]),
    ("motion checks", "INTEGER", lambda r: r["motion_checks"]),
    ("seed", "INTEGER", lambda r: r["seed"]),
    ("world", "VARCHAR(256)", lambda r: r["world"]),
    ("query", "VARCHAR(256)", lambda r: r["query"]),
    ("run id", "VARCHAR(32)", lambda r: r["id"]),
)


def properties() -> tuple[tuple[str, str, Any], ...]:
    """Every run property of a log: OMPL's own (PROPERTIES), then one per installed metric
    (its name; INTEGER for counts, REAL otherwise), read from the records' metric fields."""
    from navfw.pathmetrics.compute import metric_infos

    taken = {name for name, _, _ in PROPERTIES}
    extra = tuple((m.name, "INTEGER" if m.integer else "REAL", _metric_reader(m.name, m.integer))
                  for m in metric_infos() if m.name not in taken)
    return PROPERTIES + extra


def _metric_reader(name: str, integer: bool) -> Any:
    def read(record: dict[str, Any]) -> Any:
        value = record.get(name)
        return int(value) if integer and value is not None else value
    return read


def _value(x: Any) -> str:
    if x is None:
        return ""
    if isinstance(x, bool):
        return str(int(x))
    if isinstance(x, float):
        return repr(x) if x == x and abs(x) != float("inf") else ""
    return str(x).replace(";", ",").replace("\n", " ")


#: Seconds between progress samples: OMPL's Benchmark::Request::timeBetweenUpdates default.
PROGRESS_STEP = 0.05
#: Progress properties of a run, as OMPL's log names them (Planner Arena's `progress` table).
PROGRESS_PROPERTIES = ("time REAL", "best cost REAL")


def progress_samples(curve: list[list[float]], run_time: float,
                     step: float = PROGRESS_STEP) -> list[tuple[float, float]]:
    """(time, best cost) every `step` seconds of a run, as OMPL's Benchmark samples its
    planners' progress: the anytime curve as a step function carried forward (inf before the
    first solution), from `step` up to the first multiple of `step` at or after the run's end."""
    points = sorted((float(t), float(c)) for t, c in curve)
    out = []
    k, i, best = 1, 0, float("inf")
    end = max(run_time, points[-1][0] if points else 0.0)
    while True:
        t = round(k * step, 9)
        while i < len(points) and points[i][0] <= t:
            best = min(best, points[i][1])
            i += 1
        out.append((t, best))
        if t >= end:
            return out
        k += 1


def progress_lines(runs: list[dict[str, Any]]) -> list[str]:
    """A planner's progress block of an OMPL log: the property names, then one line per run
    (in the runs' order, empty for a run without a curve) of `time,best cost,;` samples."""
    lines = [f"{len(PROGRESS_PROPERTIES)} progress properties for each run", *PROGRESS_PROPERTIES,
             f"{len(runs)} runs"]
    for r in runs:
        curve = r.get("cost_curve") or []
        samples = progress_samples(curve, float(r.get("time_s") or 0.0)) if curve else []
        lines.append("".join(f"{t!r},{_value(c) or 'inf'},;" for t, c in samples))
    return lines


def one_token(name: str) -> str:
    """`name` as one whitespace-free word: OMPL's log parser keeps only the last word of the
    `Experiment NAME` line, so "hw0 fine-a" and "hw0-fcl fine-a" would become one problem."""
    return "_".join(str(name).split()) or "navfw"


def planner_time_limit(records: list[dict[str, Any]], default: float | None = None) -> float:
    """The planners' time limit (what Planner Arena's `timelimit` column means): the largest
    `time_limit` parameter of the runs' planners, else `default` (the experiment's
    budget.planner_time), else the longest run."""
    limits = [float(r["planner_params"]["time_limit"]) for r in records
              if isinstance(r.get("planner_params"), dict)
              and isinstance(r["planner_params"].get("time_limit"), (int, float))]
    if limits:
        return max(limits)
    if default is not None:
        return float(default)
    return max((float(r.get("time_s") or 0.0) for r in records), default=0.0)


def format_log(records: list[dict[str, Any]], experiment: str, time_limit: float,
               memory_limit: float = 0.0, setup: str = "", total_time: float | None = None) -> str:
    """The text of one OMPL benchmark log holding `records` (`time_limit`: the planners')."""
    from navfw import __version__
    from navfw.bench.report import summarize

    best = {(q["world"], q["query"]): q["best_cost"] for q in summarize(records)["queries"]}
    planners: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        b = best.get((r["world"], r["query"]))
        gap = (r["path_cost"] / b - 1.0) if r["solved"] and b and r["path_cost"] is not None else None
        planners[r["planner"]].append({**r, "_gap": gap})
    seeds = sorted({r["seed"] for r in records})
    props = properties()
    lines = [
        f"navfw version {__version__}",
        f"Experiment {one_token(experiment)}",
        "0 experiment properties",
        f"Running on {socket.gethostname()}",
        f"Starting at {time.strftime('%Y-%m-%d %H:%M:%S')}",
        "<<<|",
        (setup or "navfw benchmark").rstrip("\n"),
        "|>>>",
        "<<<|",
        f"{platform.processor() or platform.machine()}",
        "|>>>",
        f"{seeds[0] if seeds else 0} is the random seed",
        f"{time_limit!r} seconds per run",
        f"{memory_limit!r} MB per run",
        f"{max((len(v) for v in planners.values()), default=0)} runs per planner",
        f"{total_time if total_time is not None else sum(r.get('wall_s') or 0 for r in records)!r} "
        "seconds spent to collect the data",
        "1 enum types",
        "status|" + "|".join(OMPL_STATUS),
        f"{len(planners)} planners",
    ]
    for label, runs in planners.items():
        first = runs[0]
        settings = {"plugin": first["planner_plugin"], **first["planner_params"]}
        lines.append(label)
        lines.append(f"{len(settings)} common properties")
        lines += [f"{k} = {json.dumps(v) if not isinstance(v, str) else v}" for k, v in settings.items()]
        lines.append(f"{len(props)} properties for each run")
        lines += [f"{name} {typ}" for name, typ, _ in props]
        lines.append(f"{len(runs)} runs")
        for r in runs:
            lines.append("".join(f"{_value(fn(r))}; " for _, _, fn in props))
        if any(r.get("cost_curve") for r in runs):
            lines += progress_lines(runs)
        lines.append(".")
    return "\n".join(lines) + "\n"


def write_log(path: str | Path, records: list[dict[str, Any]], experiment: str,
              planner_time: float | None = None, memory_limit: float = 0.0, setup: str = "") -> Path:
    """Write all records as one OMPL log file (atomically); `planner_time` is the experiment's
    budget.planner_time, used when no planner records a time_limit parameter."""
    from navfw.files import write_text_atomic

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = format_log(records, experiment, planner_time_limit(records, planner_time), memory_limit, setup)
    return write_text_atomic(path, text, "OMPL log")


def write_logs(folder: str | Path, records: list[dict[str, Any]], experiment: str,
               planner_time: float | None = None, memory_limit: float = 0.0, setup: str = "") -> list[Path]:
    """One OMPL log per (world, query) problem in `folder`."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    groups: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        groups[(r["world"], r["query"])].append(r)
    out = []
    for (w, q), runs in groups.items():
        safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in f"{w}__{q}")
        out.append(write_log(folder / f"{safe}.log", runs, f"{experiment}/{w}/{q}",
                             planner_time, memory_limit, setup))
    return out
