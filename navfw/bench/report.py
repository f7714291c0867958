"""The benchmark summary (terminal tables, DIR/report/summary.json) and plots (DIR/report/*.png).

Per world and planner: success rate, median and IQR of planning time (over all runs, failures
included) and of path length (solved runs). Per query: the best known cost (the optimum when a
.scen file gives it, else the cheapest solved run of any planner) and each planner's median gap
to it (and, when the optimum is known, the gap to the optimum, which differs when a planner
with another motion model, e.g. corner cutting, finds a shorter path). Quantiles are linear-interpolated (numpy's default).
"""

from __future__ import annotations

import math
import re
import textwrap
from collections import defaultdict
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from navfw.bench import kinematics
from navfw.bench.log_axis import plain_log_ticks
from navfw.bench.shown import picture_name, shown_runs  # noqa: F401  (public here too)
from navfw.bench.store import write_json
from navfw.files import save_figure, write_text_atomic


def quartiles(values: Iterable[float]) -> tuple[float, float, float] | None:
    """(q1, median, q3), or None for no values."""
    v = [float(x) for x in values if x is not None]
    if not v:
        return None
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    return float(q1), float(med), float(q3)


def _ordered(records: list[dict[str, Any]], key: str) -> list[str]:
    seen: dict[str, None] = {}
    for r in records:
        seen.setdefault(r[key], None)
    return list(seen)


def query_class(record: dict[str, Any]) -> str:
    """Which queries are alike enough to pool: a world's built-in cases lettered after a dash by
    the name before it (hw0's coarse-a, -b, -c are "coarse", 1 m cells; fine-a.. "fine", 0.1 m
    cells; other case names, such as a scene's entry-to-A4 or u-turn, stay alone), random
    queries by their generator ("random1"), a .scen file's by its bucket, else the query alone."""
    given = record.get("query_class")
    if given:
        return str(given)
    name = str(record["query"])
    lettered = re.fullmatch(r"(.+)-[a-z]", name)
    if record.get("case") and lettered:
        return lettered.group(1)
    m = re.fullmatch(r"(random\d*)-\d+", name)
    if m:
        return m.group(1)
    m = re.fullmatch(r"(.+)-b(\d+)-\d+", name)        # MovingAI scenarios: bucket b<k>
    if m:
        return f"{m.group(1)}-b{m.group(2)}"
    return name


def best_known(runs: list[dict[str, Any]]) -> float | None:
    """A query's best known cost: the lowest solved cost of its runs, or its optimum if lower."""
    costs = [r["path_cost"] for r in runs if r["solved"] and r.get("path_cost") is not None]
    optimal = next((r["optimal"] for r in runs if r.get("optimal") is not None), None)
    candidates = costs + ([optimal] if optimal is not None else [])
    return min(candidates) if candidates else None


def gaps_to_best(runs: list[dict[str, Any]], best: dict[tuple[str, str], float | None]) -> list[float]:
    """Each solved run's path cost over its query's best known cost, minus 1."""
    out = []
    for r in runs:
        b = best.get((r["world"], r["query"]))
        if r["solved"] and r.get("path_cost") is not None and b:
            out.append(r["path_cost"] / b - 1.0)
    return out


def summarize(records: list[dict[str, Any]]) -> dict[str, Any]:
    """The summary numbers, recomputable from runs.jsonl alone: per world, query class and
    planner (never pooled across unlike queries), and per query."""
    worlds, planners = _ordered(records, "world"), _ordered(records, "planner")
    by_group: dict[tuple[str, str, str], list[dict[str, Any]]] = defaultdict(list)
    by_query: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    classes: dict[str, dict[str, None]] = defaultdict(dict)
    for r in records:
        c = query_class(r)
        classes[r["world"]].setdefault(c, None)
        by_group[(r["world"], c, r["planner"])].append(r)
        by_query[(r["world"], r["query"])].append(r)
    best = {key: best_known(runs) for key, runs in by_query.items()}
    groups = []
    for w, c, p in ((w, c, p) for w in worlds for c in classes[w] for p in planners):
        runs = by_group.get((w, c, p), [])
        if not runs:
            continue
        solved = [r for r in runs if r["solved"]]
        t = quartiles(r["time_s"] for r in runs)
        length = quartiles(r["path_length"] for r in solved)
        statuses: dict[str, int] = defaultdict(int)
        stops: dict[str, int] = defaultdict(int)
        for r in runs:
            statuses[r["status"]] += 1
            if stopped(r):
                stops[stopped(r)] += 1
        overhead = quartiles(overhead_s(r) for r in runs)
        invalid = [r for r in solved if r.get("valid") is False]
        groups.append({
            "world": w, "query_class": c, "queries": len(_ordered(runs, "query")),
            "planner": p, "runs": len(runs), "solved": len(solved),
            "success_rate": len(solved) / len(runs),
            # solved runs whose path the world's own check passes for the true footprint
            # (records without the check, from before it existed, count as unchecked)
            "valid": sum(1 for r in solved if r.get("valid") is True),
            "invalid": len(invalid),
            "valid_rate": sum(1 for r in solved if r.get("valid") is True) / len(runs),
            "time_median": t and t[1], "time_iqr": t and (t[2] - t[0]),
            "length_median": length and length[1], "length_iqr": length and (length[2] - length[0]),
            # each solved run's cost over its own query's best known: comparable across the
            # class's queries, where the pooled length above spans their different lengths
            "gap_median": _median(gaps_to_best(solved, best)),
            "statuses": dict(statuses),
            "crashed": sum(1 for r in runs if r["status"] == "crash"),
            "killed": sum(1 for r in runs if was_killed(r)),
            "overhead_median": overhead and overhead[1],
            "stopped_by": dict(stops),
        })
        kinematic = kinematics.summarize_group(runs)
        if kinematic is not None:
            groups[-1]["kinematics"] = kinematic
        groups[-1]["metrics"] = metric_medians(runs)
        smoothing = smoothing_summary(runs)
        if smoothing is not None:
            groups[-1]["smoothing"] = smoothing
    queries = []
    for (w, q), runs in by_query.items():
        optimal = next((r["optimal"] for r in runs if r.get("optimal") is not None), None)
        best_cost = best[(w, q)]
        per_planner = {}
        for p in planners:
            mine = [r for r in runs if r["planner"] == p]
            if not mine:
                continue
            ok = [r["path_cost"] for r in mine if r["solved"] and r.get("path_cost") is not None]
            gaps = [c / best_cost - 1.0 for c in ok] if best_cost else []
            opt_gaps = [c / optimal - 1.0 for c in ok] if optimal else []
            per_planner[p] = {"runs": len(mine), "solved": len(ok),
                              "crashed": sum(1 for r in mine if r["status"] == "crash"),
                              "cost_median": float(np.median(ok)) if ok else None,
                              "gap_median": float(np.median(gaps)) if gaps else None,
                              "optimal_gap_median": float(np.median(opt_gaps)) if opt_gaps else None}
        queries.append({"world": w, "query": q, "query_class": query_class(runs[0]),
                        "best_cost": best_cost, "optimal": optimal, "planners": per_planner})
    return {"runs": len(records), "worlds": worlds, "planners": planners, "groups": groups,
            "queries": queries}


def metric_names(records: list[dict[str, Any]]) -> list[str]:
    """The installed metrics that the records carry (the report's metric columns)."""
    from navfw.pathmetrics.compute import metric_names as installed

    return [name for name in installed() if any(name in r for r in records)]


def metric_medians(runs: list[dict[str, Any]]) -> dict[str, float | None]:
    """Each metric's median over the runs that have a value for it (solved runs for path
    metrics, driven runs for drive metrics)."""
    out: dict[str, float | None] = {}
    for name in metric_names(runs):
        values = [float(r[name]) for r in runs if r.get(name) is not None]
        out[name] = float(np.median(values)) if values else None
    return out


def smoothing_summary(runs: list[dict[str, Any]]) -> dict[str, Any] | None:
    """For a planner + smoother entry: how many solved paths the smoother replaced, and the
    median raw and smoothed length; None for an entry without a smoother."""
    smoothed = [r for r in runs if r.get("smoother")]
    if not smoothed:
        return None
    solved = [r for r in smoothed if r["solved"]]
    applied = [r for r in solved if r.get("smoothed")]
    raw = [r["raw"]["length"] if r.get("raw") else r.get("length") for r in solved]
    return {"smoother": smoothed[0]["smoother"], "solved": len(solved), "applied": len(applied),
            "kept": len(solved) - len(applied),
            "raw_length_median": _median(raw), "length_median": _median([r.get("length") for r in solved])}


def _median(values: list[Any]) -> float | None:
    values = [float(v) for v in values if v is not None]
    return float(np.median(values)) if values else None


def format_metrics(summary: dict[str, Any]) -> list[str]:
    """The metrics table: one row per (world, query class, planner), one column per metric
    (medians)."""
    names: list[str] = []
    for g in summary["groups"]:
        for name, value in g.get("metrics", {}).items():
            if name not in names and value is not None:
                names.append(name)
    if not names:
        return []
    gw = max([5] + [len(g["world"]) for g in summary["groups"]])
    gc = max([7] + [len(_class_cell(g)) for g in summary["groups"]])
    gp = max([7] + [len(g["planner"]) for g in summary["groups"]])
    widths = [max(8, len(n)) for n in names]
    head = f"{'world':<{gw}} {'queries':<{gc}} {'planner':<{gp}} " + " ".join(
        f"{n:>{w}}" for n, w in zip(names, widths))
    out = ["", "metrics: medians (path metrics over solved runs, drive metrics over driven runs; "
           "docs/metrics.md defines each)", head, "-" * len(head)]
    for g in summary["groups"]:
        values = g.get("metrics", {})
        out.append(f"{g['world']:<{gw}} {_class_cell(g):<{gc}} {g['planner']:<{gp}} "
                   + " ".join(f"{_fmt(values.get(n), digits=4):>{w}}" for n, w in zip(names, widths)))
    smoothed = [g for g in summary["groups"] if g.get("smoothing")]
    if smoothed:
        out += ["", "smoothing: solved paths the smoother replaced (the rest failed its re-check and "
                "kept the planner's path), median length before -> after"]
        for g in smoothed:
            sm = g["smoothing"]
            out.append(f"  {g['world']}/{g.get('query_class', '')}/{g['planner']}: {sm['smoother']} replaced {sm['applied']} of "
                       f"{sm['solved']}, length {_fmt(sm['raw_length_median'])} -> "
                       f"{_fmt(sm['length_median'])} m")
    return out


def was_killed(record: dict[str, Any]) -> bool:
    """Whether the supervisor killed the run at its run_timeout."""
    return record["status"] == "timeout" and (
        record.get("stopped_by") == "run_timeout"
        or str(record.get("message", "")).startswith("killed after the run timeout"))


def stopped(record: dict[str, Any]) -> str | None:
    """Which budget stopped a run: what the planner reported (OMPL: `stopped_by`), or the
    supervisor's run_timeout kill; None when no budget did."""
    if record.get("stopped_by"):
        return str(record["stopped_by"])
    return "run_timeout" if was_killed(record) else None


def overhead_s(record: dict[str, Any]) -> float | None:
    """The framework's share of a run: wall time (fork to reap) minus the planner's own time."""
    wall, t = record.get("wall_s"), record.get("time_s")
    if wall is None or t is None or was_killed(record) or record["status"] == "crash":
        return None
    return max(0.0, float(wall) - float(t))


def failures(summary: dict[str, Any]) -> tuple[int, int]:
    """(runs that crashed, runs killed at their run_timeout) over the whole summary."""
    return (sum(g.get("crashed", 0) for g in summary["groups"]),
            sum(g.get("killed", 0) for g in summary["groups"]))


def _fmt(x: float | None, scale: float = 1.0, digits: int = 3) -> str:
    if x is None or not math.isfinite(x):
        return "-"
    # 1890.5 ms prints as 1891, not 1.89e+03 (which also lost the last digits)
    return f"{x * scale:.0f}" if abs(x * scale) >= 1000 else f"{x * scale:.{digits}f}"


def format_summary(summary: dict[str, Any], max_queries: int = 30) -> str:
    """The terminal tables."""
    out = [f"{summary['runs']} runs"]
    gw = max([5] + [len(g["world"]) for g in summary["groups"]])
    gc = max([7] + [len(_class_cell(g)) for g in summary["groups"]])
    gp = max([7] + [len(g["planner"]) for g in summary["groups"]])
    head = f"{'world':<{gw}} {'queries':<{gc}} {'planner':<{gp}} {'runs':>5} {'success':>8} {'valid':>7}  " \
           f"{'time ms: median':>15} {'IQR':>9}  " \
           f"{'overhead ms':>11}  {'length m: median':>16} {'IQR':>8}  stopped by"
    out += ["", "per world, query class (alike queries, their count) and planner", head, "-" * len(head)]
    for g in summary["groups"]:
        stops = ", ".join(f"{k} {v}" for k, v in sorted((g.get("stopped_by") or {}).items())) or "-"
        out.append(f"{g['world']:<{gw}} {_class_cell(g):<{gc}} {g['planner']:<{gp}} {g['runs']:>5} "
                   f"{100 * g['success_rate']:>7.1f}% {100 * g.get('valid_rate', 0.0):>6.1f}%  "
                   f"{_fmt(g['time_median'], 1000):>15} "
                   f"{_fmt(g['time_iqr'], 1000):>9}  {_fmt(g.get('overhead_median'), 1000, 1):>11}  "
                   f"{_fmt(g['length_median']):>16} {_fmt(g['length_iqr']):>8}  {stops}")
    crashed, killed = failures(summary)
    if crashed or killed:
        who = [f"{g['world']}/{g['planner']}: {g.get('crashed', 0)} crashed, {g.get('killed', 0)} killed"
               for g in summary["groups"] if g.get("crashed") or g.get("killed")]
        out += ["", f"FAILED RUNS: {crashed} crashed, {killed} killed at the run timeout "
                f"(messages in runs.jsonl) - " + "; ".join(who)]
    invalid = [f"{g['world']}/{g.get('query_class', '')}/{g['planner']}: {g['invalid']} of {g['solved']}"
               for g in summary["groups"] if g.get("invalid")]
    if invalid:
        out += ["", f"INVALID PATHS (solved, but the footprint along the path collides; counted in "
                f"success, not in valid): {'; '.join(invalid)}"]
    out.append("(valid = solved and the path is free for the true footprint by the world's own check; "
               "overhead = wall time of a run minus the planner's own time: fork, world queries, "
               "metrics, result transfer)")
    out += kinematics.format_groups(summary["groups"])
    out += format_metrics(summary)
    planners = summary["planners"]
    shown = summary["queries"][:max_queries]
    qw = max([5] + [len(q["query"]) for q in shown])
    ww = max([5] + [len(q["world"]) for q in shown])
    pw = max([9] + [len(p) for p in planners])
    out += ["", "gap of each planner's median path cost to the best known cost "
            "(* = the best known is the proven optimum)"]
    head = f"{'world':<{ww}} {'query':<{qw}} {'best':>9}  " + "  ".join(f"{p:>{pw}}" for p in planners)
    out += [head, "-" * len(head)]
    for q in shown:
        cells = []
        for p in planners:
            s = q["planners"].get(p)
            if s is None:
                cells.append(f"{'':>{pw}}")
            elif s["gap_median"] is None:
                cells.append(f"{'crashed' if s.get('crashed') else 'unsolved':>{pw}}")
            else:
                cells.append(f"{100 * s['gap_median']:>+{pw - 1}.1f}%")
        proven = q["optimal"] is not None and q["best_cost"] is not None and q["optimal"] <= q["best_cost"]
        best = _fmt(q["best_cost"]) + ("*" if proven else " ")
        out.append(f"{q['world']:<{ww}} {q['query']:<{qw}} {best:>9}  " + "  ".join(cells))
    if len(summary["queries"]) > max_queries:
        out.append(f"... {len(summary['queries']) - max_queries} more queries in report/summary.json")
    return "\n".join(out)


def _class_cell(group: dict[str, Any]) -> str:
    """A group's query class and how many queries it pools, e.g. "fine (3)"."""
    return f"{group.get('query_class', 'all')} ({group.get('queries', '?')})"


def write_report(out: str | Path, records: list[dict[str, Any]], run_timeout: float | None = None,
                 max_path_plots: int = 12, html: bool = True) -> dict[str, Any]:
    """Write DIR/report/: summary.json, summary.txt, the plots and index.html; returns the
    summary."""
    report = Path(out) / "report"
    report.mkdir(parents=True, exist_ok=True)
    summary = summarize(records)
    write_json(report / "summary.json", summary)
    write_text_atomic(report / "summary.txt", format_summary(summary, max_queries=10 ** 9) + "\n",
                      "summary")
    if records:
        plot_boxes(records, report / "time_box.png", "time_s", "planning time (s, log scale)", log=True,
                   title="Planning time per run (all runs, failures included), per query class",
                   by="class")
        plot_boxes([r for r in records if r["solved"]], report / "length_box.png", "path_length",
                   "path length (m)", title="Path length per solved run, per query", by="query")
        plot_boxes(with_gaps(records), report / "cost_gap_box.png", "cost_gap",
                   "cost above the best known (%)",
                   title="Path cost above the query's best known cost, per solved run, per query class",
                   by="class")
        plot_success(records, report / "success_vs_budget.png", run_timeout)
        plot_paths(records, report / "paths", max_path_plots)
        plot_anytime(records, report / "anytime")
    if html:
        from navfw.bench.html_report import write_html

        write_html(Path(out), records, summary)
    return summary


def with_gaps(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Solved records with `cost_gap`: their path cost above the query's best known cost, in %
    (alike across unlike queries, unlike a length)."""
    by_query: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        by_query[(r["world"], r["query"])].append(r)
    best = {key: best_known(runs) for key, runs in by_query.items()}
    return [{**r, "cost_gap": 100.0 * (float(r["path_cost"]) / best[(r["world"], r["query"])] - 1.0)}
            for r in records if r["solved"] and r.get("path_cost") is not None
            and best[(r["world"], r["query"])]]


def _figure(figsize: tuple[float, float]) -> Any:
    from navfw.viz.plotting import new_figure

    return new_figure(figsize, dpi=110)


def _save(fig: Any, path: Path, dpi: int = 110) -> None:
    """Save a report picture cropped to everything drawn (no title or label is ever cut)."""
    from navfw.viz.plotting import png_speed

    save_figure(fig, path, "report plot", dpi=dpi, bbox_inches="tight", pad_inches=0.08,
                **png_speed(path))
    _close(fig)


def _close(fig: Any) -> None:
    """Release a report figure (a hook the tests use to keep it for inspection)."""
    fig.clear()


def _colours(planners: list[str]) -> dict[str, Any]:
    from matplotlib import colormaps

    cmap = colormaps["tab10"]
    return {p: cmap(i % 10) for i, p in enumerate(planners)}


def _count(n: int, one: str, many: str) -> str:
    return f"{n} {one if n == 1 else many}"


def _title(fig: Any, text: str, width_in: float, fontsize: float = 9) -> None:
    """A figure title wrapped to the figure's width (never wider than the picture), with the
    room its lines need kept above the panels' own titles."""
    chars = max(30, int(width_in * 72 / (0.55 * fontsize)))
    lines = textwrap.wrap(text, chars)
    fig.suptitle("\n".join(lines), fontsize=fontsize, y=1.0, va="top")
    height = fig.get_figheight()
    fig.subplots_adjust(top=1.0 - (len(lines) * fontsize * 1.35 / 72 + 0.35) / height)


#: At most this many panels in a per-query picture (the rest is in summary.json / index.html).
MAX_PANELS = 24


def panels_of(records: list[dict[str, Any]], by: str) -> list[tuple[str, str]]:
    """(world, query or query class) panels in first-seen order."""
    seen: dict[tuple[str, str], None] = {}
    for r in records:
        seen.setdefault((r["world"], r["query"] if by == "query" else query_class(r)), None)
    return list(seen)


def plot_boxes(records: list[dict[str, Any]], path: Path, key: str, label: str, log: bool = False,
               title: str = "", by: str = "class") -> None:
    """One box per planner (in its colour, with its number of runs), one panel per world and
    query (`by` "query") or query class ("class"): unlike queries are never pooled."""
    planners = _ordered(records, "planner")
    panels = panels_of(records, by)
    if not panels:
        return
    more = len(panels) - MAX_PANELS
    panels = panels[:MAX_PANELS]
    colours = _colours(planners)
    ncols = min(len(panels), 4)
    nrows = -(-len(panels) // ncols)
    pw, ph = max(3.0, 0.9 + 0.55 * len(planners)), 3.4
    fig = _figure((pw * ncols, ph * nrows + 0.6))
    axes = fig.subplots(nrows, ncols, squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (w, q) in zip(axes.flat, panels):
        data, names = [], []
        for p in planners:
            values = [r[key] for r in records if r["world"] == w and r["planner"] == p
                      and (r["query"] if by == "query" else query_class(r)) == q and r.get(key) is not None]
            if log:
                values = [max(v, 1e-6) for v in values]
            if values:
                data.append(values)
                names.append(p)
        if data:
            boxes = ax.boxplot(data, showfliers=True, patch_artist=True,
                               medianprops={"color": "black", "linewidth": 1.5},
                               flierprops={"markersize": 3, "markeredgecolor": "0.4"})
            for patch, p in zip(boxes["boxes"], names):
                patch.set(facecolor=colours[p], alpha=0.55)
            ticks = [f"{p}\n(n={len(v)})" for p, v in zip(names, data)]
            ax.set_xticks(range(1, len(names) + 1), ticks, rotation=30, ha="right", fontsize=7)
        else:
            ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
        if log:
            ax.set_yscale("log")
            plain_log_ticks(ax.yaxis)
        queries = len({r["query"] for r in records if r["world"] == w and query_class(r) == q})
        ax.set_title(f"{w}: {q}" + (f" ({_count(queries, 'query', 'queries')})" if by == "class" else ""),
                     fontsize=9)
        ax.set_ylabel(label, fontsize=8)
        ax.tick_params(axis="y", labelsize=7)
        ax.grid(alpha=0.3)
    note = f" First {MAX_PANELS} panels; {more} more in summary.json and index.html." if more > 0 else ""
    fig.subplots_adjust(hspace=0.75, wspace=0.35)
    _title(fig, (title + ". " if title else "") + "Box: quartiles, black line: median, "
           "whiskers: 1.5 IQR, circles: outliers." + note, pw * ncols)
    _save(fig, path)


def success_curve(records: list[dict[str, Any]], budgets: np.ndarray) -> np.ndarray:
    """Fraction of `records` solved within each time budget."""
    times = np.array([r["time_s"] for r in records if r["solved"]])
    n = max(1, len(records))
    return np.array([np.count_nonzero(times <= b) / n for b in budgets])


def plot_success(records: list[dict[str, Any]], path: Path, run_timeout: float | None) -> None:
    """Success rate against the time budget, per planner, one panel per world and query class.
    The time axis spans the runs' planning times (not the run timeout)."""
    planners = _ordered(records, "planner")
    panels = panels_of(records, "class")[:MAX_PANELS]
    colours = _colours(planners)
    times = [r["time_s"] for r in records if r["time_s"] and r["time_s"] > 0]
    lo = max(min(times) if times else 1e-4, 1e-6) / 1.5
    hi = max(max(times) if times else 1.0, lo * 10) * 1.5
    budgets = np.geomspace(lo, hi, 200)
    ncols = min(len(panels), 3)
    nrows = -(-len(panels) // ncols)
    fig = _figure((4.4 * ncols, 3.6 * nrows + 0.6))
    axes = fig.subplots(nrows, ncols, squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (w, c) in zip(axes.flat, panels):
        for p in planners:
            mine = [r for r in records if r["world"] == w and r["planner"] == p and query_class(r) == c]
            if mine:
                ax.step(budgets, 100 * success_curve(mine, budgets), where="post", label=p,
                        color=colours[p])
        ax.set_xscale("log")
        plain_log_ticks(ax.xaxis)
        ax.set_xlim(lo, hi)
        ax.set_ylim(-2, 102)
        ax.set_xlabel("time budget (s, log scale)", fontsize=8)
        ax.set_ylabel("runs solved within it (%)", fontsize=8)
        ax.tick_params(labelsize=7)
        queries = len({r["query"] for r in records if r["world"] == w and query_class(r) == c})
        ax.set_title(f"{w}: {c} ({_count(queries, 'query', 'queries')})", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    fig.subplots_adjust(hspace=0.6, wspace=0.3)
    _title(fig, "Success rate against the planning-time budget, from each run's planning time"
           + (f" (runs were killed at {run_timeout:g} s)" if run_timeout else ""), 4.4 * ncols)
    _save(fig, path)


def plot_anytime(records: list[dict[str, Any]], folder: Path) -> list[Path]:
    """For each world and query with anytime planners, their best cost against time
    (DIR/report/anytime/WORLD__QUERY.png): per planner the median over its seeds (a step
    function carried forward) with the interquartile band, on a log time axis, and the
    median time to the first solution marked. Nothing when no run recorded a curve."""
    from navfw.bench.anytime import bands

    found = bands(records)
    if not found:
        return []
    folder.mkdir(parents=True, exist_ok=True)
    colours = _colours(_ordered(records, "planner"))
    written = []
    for (w, q), planner_bands in found.items():
        fig = _figure((7.5, 4.5))
        ax = fig.add_subplot()
        for band in planner_bands:
            colour = colours[band.planner]
            finite = lambda a: np.where(np.isfinite(a), a, np.nan)   # noqa: E731 - no solution yet
            first = band.median_first_solution
            label = f"{band.planner} ({len(band.first_solutions)}/{band.runs} runs solved"
            label += f", first solution {first:.3g} s)" if first is not None else ")"
            if np.isfinite(band.median).any():
                ax.step(band.times, finite(band.median), where="post", color=colour, label=label,
                        linewidth=1.6)
            else:     # fewer than half the runs solved: the median is inf, draw the solved runs
                label += "; median unsolved, each solved run drawn thin"
                for run in band.solved_curves:
                    ax.step(band.times, finite(run), where="post", color=colour, linewidth=0.8,
                            alpha=0.7, label=label)
                    label = None
            if band.runs > 1:
                ax.fill_between(band.times, finite(band.q1), finite(band.q3), step="post",
                                color=colour, alpha=0.18, linewidth=0)
            if first is not None:
                at = float(band.median[min(len(band.times) - 1,
                                           int(np.searchsorted(band.times, first)))])
                ax.axvline(first, color=colour, linestyle=":", linewidth=1.0)
                if np.isfinite(at):
                    ax.plot([first], [at], "o", color=colour, markersize=5)
        ax.set_xscale("log")
        times = planner_bands[0].times     # the query's shared grid, positive by construction
        ax.set_xlim(float(times[0]), float(times[-1]))   # even where no curve has a finite point
        plain_log_ticks(ax.xaxis, labelsize=8)
        ax.set_xlabel("time since the plan started (s, log scale)")
        ax.set_ylabel("best cost so far (planner's objective)")
        ax.set_title(f"{w}: {q}\nmedian over seeds (line), interquartile range (band), "
                     "median first solution (dotted)", fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
        path = folder / picture_name(w, q)
        _save(fig, path, dpi=100)
        written.append(path)
    return written


#: Points between the drawn paths of consecutive planners in report/paths/ (overlaps stay visible).
PATH_SHIFT_PT = 1.3


def plot_paths(records: list[dict[str, Any]], folder: Path, max_per_world: int = 12) -> list[Path]:
    """For each world and query, the world with the path of every planner (its lowest-seed
    solved run) in its own colour, framed as a run's plot is; a path identical to one drawn
    before it is dashed over it (and the legend says so). Returns the pictures written."""
    from navfw import registry
    from navfw.viz.framing import frame
    from navfw.viz.plotting import draw_frame, draw_world, new_figure

    folder.mkdir(parents=True, exist_ok=True)
    planners = _ordered(records, "planner")
    colours = _colours(planners)
    count: dict[str, int] = defaultdict(int)
    written = []
    for (w, q), runs in shown_runs(records).items():
        if count[w] >= max_per_world:
            continue
        count[w] += 1
        first = next(iter(runs.values()))
        try:
            world = registry.create("world", first["world_plugin"], **first["world_params"])
            drawing = world.drawing()
        except Exception:  # a world that cannot be rebuilt here is skipped, not fatal
            continue
        paths = [np.asarray(r["path"], dtype=float)[:, :2] for r in runs.values() if r.get("path")]
        limits = frame(world.bounds, np.vstack(paths + [np.array([first["start"][:2], first["goal"][:2]])]))
        scale = 6.5 / max(limits.width, limits.height)
        fig = new_figure((limits.width * scale + 0.9, limits.height * scale + 0.9), dpi=100)
        ax = fig.add_subplot()
        draw_world(ax, drawing, limits=limits)
        drawn: list[tuple[str, np.ndarray]] = []
        from matplotlib.transforms import offset_copy

        for k, p in enumerate(planners):
            # each planner's path shifted by its own fraction of a line width, so paths along
            # the same cells (astar and astar-online) stay visible side by side
            shift = PATH_SHIFT_PT * (k - (len(planners) - 1) / 2)
            moved = offset_copy(ax.transData, fig=fig, x=shift, y=shift, units="points")
            r = runs.get(p)
            if r is None or not r.get("path"):
                continue
            pts = np.asarray(r["path"], dtype=float)[:, :2]
            same = next((name for name, other in drawn if other.shape == pts.shape
                         and np.allclose(other, pts, atol=1e-6)), None)
            what = f"{r['path_length']:.2f} m" if r["solved"] and r.get("path_length") is not None \
                else r["status"]
            if same is not None:   # dashed over the same path, so both colours show
                ax.plot(pts[:, 0], pts[:, 1], color=colours[p], linewidth=2.0, zorder=4 + 0.01 * k,
                        linestyle=(0, (3, 3)), transform=moved,
                        label=f"{p} ({what}; the same path as {same}, dashed)")
            else:
                ax.plot(pts[:, 0], pts[:, 1], "-" if r["solved"] else "--", color=colours[p],
                        linewidth=2.0 if r["solved"] else 1.4, zorder=4 + 0.01 * k,
                        label=f"{p} ({what})", transform=moved)
            drawn.append((p, pts))
        draw_frame(ax, first["start"], first["goal"], world.bounds,
                   f"{w}: {q}\n(each planner's lowest-seed solved run; path length in brackets;\n"
                   f"paths shifted {PATH_SHIFT_PT:g} pt apart so that overlapping ones stay visible)",
                   limits)
        # beside the map, not over it: a legend inside would hide obstacles and paths
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
        target = folder / picture_name(w, q)
        _save(fig, target, dpi=100)
        written.append(target)
    return written
