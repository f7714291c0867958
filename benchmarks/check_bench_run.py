"""Audit a finished `navfw bench` folder against its own raw data, independently of navfw.bench.

    python benchmarks/check_bench_run.py DIR [--ompl-log LOG] [--against OTHER_DIR]

Checks, and exits 1 on the first kind of failure it finds (printing every mismatch):
  1. DIR/runs.jsonl has exactly one parseable line per run of DIR/experiment.json (no
     duplicate, missing or foreign id);
  2. DIR/report/summary.json and the table of DIR/report/summary.txt agree with numbers
     recomputed here from runs.jsonl with the standard library only (success rate, median and
     IQR of time and length per world and planner; best known cost and median gap per query);
  3. with --ompl-log: OMPL's own converter (ompl._benchmark_statistics, what
     `ompl_benchmark_statistics` runs) turns the log into a database with one row per run, the
     same run ids, and each run's solved flag, time and length;
  4. with --against: the records of both folders are the same for every shared run id
     (machine-dependent fields aside); time-budgeted planners (OMPL's PRM family: prm, prmstar,
     lazyprm, lazyprmstar, spars, spars2) are compared by outcome only.
"""

from __future__ import annotations

import argparse
import json
import math
import sqlite3
import statistics
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

VOLATILE = {"time_s", "wall_s", "memory_mb"}
TIME_ONLY = {"prm", "prmstar", "lazyprm", "lazyprmstar", "spars", "spars2"}


def quartiles(values: list[float]) -> tuple[float, float, float] | None:
    """Linear-interpolated quartiles (numpy's default = statistics' 'inclusive' method)."""
    if not values:
        return None
    if len(values) == 1:
        return values[0], values[0], values[0]
    q1, med, q3 = statistics.quantiles(values, n=4, method="inclusive")
    return q1, med, q3


def close(a: float | None, b: float | None, rel: float = 1e-9) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return math.isclose(a, b, rel_tol=rel, abs_tol=1e-12)


def load_runs(folder: Path, problems: list[str]) -> list[dict]:
    lines = (folder / "runs.jsonl").read_bytes().split(b"\n")
    records = []
    for n, line in enumerate(lines, 1):
        if line.strip():
            try:
                records.append(json.loads(line))
            except ValueError:
                problems.append(f"runs.jsonl line {n} is not JSON")
    return records


def check_lines(folder: Path, records: list[dict], problems: list[str]) -> None:
    order = json.loads((folder / "experiment.json").read_text())["order"]
    ids = [r["id"] for r in records]
    dup = len(ids) - len(set(ids))
    missing = set(order) - set(ids)
    extra = set(ids) - set(order)
    if dup or missing or extra:
        problems.append(f"runs.jsonl: {dup} duplicate, {len(missing)} missing, {len(extra)} foreign ids")
    print(f"lines: {len(records)} records, {len(set(ids))} distinct ids, experiment has {len(order)} runs"
          f" -> {'OK' if not (dup or missing or extra) else 'FAIL'}")


def recompute(records: list[dict]) -> tuple[dict, dict]:
    groups: dict[tuple[str, str], list[dict]] = defaultdict(list)
    per_query: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for r in records:
        groups[(r["world"], r["planner"])].append(r)
        per_query[(r["world"], r["query"])].append(r)
    g_out = {}
    for key, runs in groups.items():
        solved = [r for r in runs if r["solved"]]
        t = quartiles([r["time_s"] for r in runs])
        length = quartiles([r["path_length"] for r in solved])
        g_out[key] = {"runs": len(runs), "solved": len(solved), "success_rate": len(solved) / len(runs),
                      "time_median": t[1] if t else None, "time_iqr": (t[2] - t[0]) if t else None,
                      "length_median": length[1] if length else None,
                      "length_iqr": (length[2] - length[0]) if length else None}
    q_out = {}
    for key, runs in per_query.items():
        optimal = next((r["optimal"] for r in runs if r.get("optimal") is not None), None)
        costs = [r["path_cost"] for r in runs if r["solved"] and r["path_cost"] is not None]
        best = min(costs + ([optimal] if optimal is not None else []), default=None)
        gaps = {}
        for p in {r["planner"] for r in runs}:
            mine = [r["path_cost"] for r in runs if r["planner"] == p and r["solved"] and r["path_cost"] is not None]
            gaps[p] = statistics.median([c / best - 1 for c in mine]) if mine and best else None
        q_out[key] = {"best_cost": best, "gaps": gaps}
    return g_out, q_out


def check_summary(folder: Path, records: list[dict], problems: list[str]) -> None:
    groups, queries = recompute(records)
    summary = json.loads((folder / "report" / "summary.json").read_text())
    n = 0
    for g in summary["groups"]:
        mine = groups.pop((g["world"], g["planner"]), None)
        if mine is None:
            problems.append(f"summary.json has a group {g['world']}/{g['planner']} with no runs")
            continue
        for k, v in mine.items():
            n += 1
            if not (close(v, g[k]) if isinstance(v, float) or v is None else v == g[k]):
                problems.append(f"{g['world']}/{g['planner']} {k}: report {g[k]}, recomputed {v}")
    problems += [f"group {w}/{p} missing from summary.json" for (w, p) in groups]
    for q in summary["queries"]:
        mine = queries.pop((q["world"], q["query"]), None)
        if mine is None:
            problems.append(f"summary.json has a query {q['world']}/{q['query']} with no runs")
            continue
        n += 1
        if not close(mine["best_cost"], q["best_cost"]):
            problems.append(f"{q['world']}/{q['query']} best cost: report {q['best_cost']}, recomputed {mine['best_cost']}")
        for p, gap in mine["gaps"].items():
            n += 1
            if not close(gap, q["planners"][p]["gap_median"]):
                problems.append(f"{q['world']}/{q['query']}/{p} gap: report {q['planners'][p]['gap_median']}, recomputed {gap}")
    problems += [f"query {w}/{q} missing from summary.json" for (w, q) in queries]
    # the printed table: success % and medians, to the digits printed
    groups, _ = recompute(records)
    rows = 0
    for line in (folder / "report" / "summary.txt").read_text().splitlines():
        cells = line.split()
        if len(cells) == 8 and cells[3].endswith("%") and (cells[0], cells[1]) in groups:
            g = groups[(cells[0], cells[1])]
            rows += 1
            want = [f"{100 * g['success_rate']:.1f}%", g["time_median"] and g["time_median"] * 1000,
                    g["length_median"]]
            got = [cells[3], cells[4], cells[6]]
            ok = got[0] == want[0] and all(
                (w is None and s == "-") or (w is not None and s != "-" and abs(float(s) - w) <= 0.0005 * max(1, abs(w)))
                for s, w in zip(got[1:], want[1:]))
            if not ok:
                problems.append(f"summary.txt row {cells[0]}/{cells[1]}: printed {got}, recomputed {want}")
    if rows != len(groups):
        problems.append(f"summary.txt shows {rows} world/planner rows, expected {len(groups)}")
    print(f"report: {n} numbers of summary.json and {rows} rows of summary.txt checked against a recomputation")


def check_ompl(log: Path, records: list[dict], problems: list[str]) -> None:
    from ompl import _benchmark_statistics as stats

    with tempfile.TemporaryDirectory() as tmp:
        db = Path(tmp) / "b.db"
        stats.readBenchmarkLog(str(db), [str(log)], False)
        con = sqlite3.connect(db)
        rows = con.execute("SELECT p.name, r.run_id, r.solved, r.time, r.solution_length FROM runs r "
                           "JOIN plannerConfigs p ON r.plannerid = p.id").fetchall()
        con.close()
    by_id = {r["id"]: r for r in records}
    ids = [row[1] for row in rows]
    if len(rows) != len(records) or set(ids) != set(by_id):
        problems.append(f"OMPL database: {len(rows)} rows, {len(set(ids))} distinct ids, {len(records)} runs")
    for name, rid, solved, t, length in rows:
        r = by_id.get(rid)
        if r is None:
            continue
        if name != r["planner"] or bool(solved) != r["solved"] or not close(t, r["time_s"]) \
                or not close(length, r["path_length"]):
            problems.append(f"OMPL database row {rid} ({name}) differs from its record")
    print(f"OMPL database: {len(rows)} rows, {len(set(ids))} distinct run ids, {len(records)} runs")


def check_against(other: Path, records: list[dict], problems: list[str]) -> None:
    theirs = {r["id"]: r for r in load_runs(other, problems)}
    exact = outcome = 0
    for r in records:
        o = theirs.get(r["id"])
        if o is None:
            continue
        if r["planner_plugin"] in TIME_ONLY:
            outcome += 1
            if (r["status"], r["solved"]) != (o["status"], o["solved"]):
                problems.append(f"{r['id']} ({r['planner']}): outcome {r['status']} vs {o['status']}")
            continue
        exact += 1
        a = {k: v for k, v in r.items() if k not in VOLATILE}
        b = {k: v for k, v in o.items() if k not in VOLATILE}
        if a != b:
            problems.append(f"{r['id']} ({r['planner']}): fields {sorted(k for k in a if a[k] != b.get(k))} differ")
    print(f"against {other}: {exact} records identical field by field, {outcome} time-budgeted runs by outcome")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--ompl-log", type=Path)
    ap.add_argument("--against", type=Path, help="another run of (a subset of) the same experiment")
    args = ap.parse_args()
    problems: list[str] = []
    records = load_runs(args.dir, problems)
    check_lines(args.dir, records, problems)
    if (args.dir / "report" / "summary.json").exists():
        check_summary(args.dir, records, problems)
    if args.ompl_log:
        check_ompl(args.ompl_log, records, problems)
    if args.against:
        check_against(args.against, records, problems)
    for p in problems[:50]:
        print("  FAIL", p)
    print("all checks passed" if not problems else f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
