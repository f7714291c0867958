"""The benchmark summary (terminal tables, DIR/report/summary.json) and plots (DIR/report/*.png).

Per world and planner: success rate, median and IQR of planning time (over all runs, failures
included) and of path length (solved runs). Per query: the best known cost (the optimum when a
.scen file gives it, else the cheapest solved run of any planner) and each planner's median gap
to it (and, when the optimum is known, the gap to the optimum, which differs when a planner
with another motion model, e.g. corner cutting, finds a shorter path). Quantiles are linear-interpolated (numpy's default).
"""

from __future__ import annotations

import math
from collections import defaultdict
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from navfw.bench import kinematics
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


def summarize(records: list[dict[str, Any]]) -> dict[str, Any]:
    """The summary numbers, recomputable from runs.jsonl alone."""
    worlds, planners = _ordered(records, "world"), _ordered(records, "planner")
    by_group: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    by_query: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        by_group[(r["world"], r["planner"])].append(r)
        by_query[(r["world"], r["query"])].append(r)
    groups = []
    for w in worlds:
        for p in planners:
            runs = by_group.get((w, p), [])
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
            groups.append({
                "world": w, "planner": p, "runs": len(runs), "solved": len(solved),
                "success_rate": len(solved) / len(runs),
                "time_median": t and t[1], "time_iqr": t and (t[2] - t[0]),
                "length_median": length and length[1], "length_iqr": length and (length[2] - length[0]),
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
        costs = [r["path_cost"] for r in runs if r["solved"] and r["path_cost"] is not None]
        optimal = next((r["optimal"] for r in runs if r.get("optimal") is not None), None)
        candidates = costs + ([optimal] if optimal is not None else [])
        best = min(candidates) if candidates else None
        per_planner = {}
        for p in planners:
            mine = [r for r in runs if r["planner"] == p]
            if not mine:
                continue
            ok = [r["path_cost"] for r in mine if r["solved"] and r["path_cost"] is not None]
            gaps = [c / best - 1.0 for c in ok] if best else []
            opt_gaps = [c / optimal - 1.0 for c in ok] if optimal else []
            per_planner[p] = {"runs": len(mine), "solved": len(ok),
                              "crashed": sum(1 for r in mine if r["status"] == "crash"),
                              "cost_median": float(np.median(ok)) if ok else None,
                              "gap_median": float(np.median(gaps)) if gaps else None,
                              "optimal_gap_median": float(np.median(opt_gaps)) if opt_gaps else None}
        queries.append({"world": w, "query": q, "best_cost": best, "optimal": optimal,
                        "planners": per_planner})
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
    """The metrics table: one row per (world, planner), one column per metric (medians)."""
    names: list[str] = []
    for g in summary["groups"]:
        for name, value in g.get("metrics", {}).items():
            if name not in names and value is not None:
                names.append(name)
    if not names:
        return []
    gw = max([5] + [len(g["world"]) for g in summary["groups"]])
    gp = max([7] + [len(g["planner"]) for g in summary["groups"]])
    widths = [max(8, len(n)) for n in names]
    head = f"{'world':<{gw}} {'planner':<{gp}} " + " ".join(f"{n:>{w}}" for n, w in zip(names, widths))
    out = ["", "metrics: medians (path metrics over solved runs, drive metrics over driven runs; "
           "docs/metrics.md defines each)", head, "-" * len(head)]
    for g in summary["groups"]:
        values = g.get("metrics", {})
        out.append(f"{g['world']:<{gw}} {g['planner']:<{gp}} "
                   + " ".join(f"{_fmt(values.get(n), digits=4):>{w}}" for n, w in zip(names, widths)))
    smoothed = [g for g in summary["groups"] if g.get("smoothing")]
    if smoothed:
        out += ["", "smoothing: solved paths the smoother replaced (the rest failed its re-check and "
                "kept the planner's path), median length before -> after"]
        for g in smoothed:
            sm = g["smoothing"]
            out.append(f"  {g['world']}/{g['planner']}: {sm['smoother']} replaced {sm['applied']} of "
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
    gp = max([7] + [len(g["planner"]) for g in summary["groups"]])
    head = f"{'world':<{gw}} {'planner':<{gp}} {'runs':>5} {'success':>8}  {'time ms: median':>15} {'IQR':>9}  " \
           f"{'overhead ms':>11}  {'length m: median':>16} {'IQR':>8}  stopped by"
    out += ["", head, "-" * len(head)]
    for g in summary["groups"]:
        stops = ", ".join(f"{k} {v}" for k, v in sorted((g.get("stopped_by") or {}).items())) or "-"
        out.append(f"{g['world']:<{gw}} {g['planner']:<{gp}} {g['runs']:>5} "
                   f"{100 * g['success_rate']:>7.1f}%  {_fmt(g['time_median'], 1000):>15} "
                   f"{_fmt(g['time_iqr'], 1000):>9}  {_fmt(g.get('overhead_median'), 1000, 1):>11}  "
                   f"{_fmt(g['length_median']):>16} {_fmt(g['length_iqr']):>8}  {stops}")
    crashed, killed = failures(summary)
    if crashed or killed:
        who = [f"{g['world']}/{g['planner']}: {g.get('crashed', 0)} crashed, {g.get('killed', 0)} killed"
               for g in summary["groups"] if g.get("crashed") or g.get("killed")]
        out += ["", f"FAILED RUNS: {crashed} crashed, {killed} killed at the run timeout "
                f"(messages in runs.jsonl) - " + "; ".join(who)]
    out.append("(overhead = wall time of a run minus the planner's own time: fork, world queries, "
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


def write_report(out: str | Path, records: list[dict[str, Any]], run_timeout: float | None = None,
                 max_path_plots: int = 12) -> dict[str, Any]:
    """Write DIR/report/: summary.json, summary.txt and the plots; returns the summary."""
    report = Path(out) / "report"
    report.mkdir(parents=True, exist_ok=True)
    summary = summarize(records)
    write_json(report / "summary.json", summary)
    write_text_atomic(report / "summary.txt", format_summary(summary, max_queries=10 ** 9) + "\n",
                      "summary")
    if records:
        plot_boxes(records, report / "time_box.png", "time_s", "planning time (s, log scale)", log=True,
                   title="Planning time per run (all runs, failures included)")
        plot_boxes([r for r in records if r["solved"]], report / "length_box.png", "path_length",
                   "path length (m)", title="Path length per solved run (all queries of the world pooled)")
        plot_success(records, report / "success_vs_budget.png", run_timeout)
        plot_paths(records, report / "paths", max_path_plots)
        plot_anytime(records, report / "anytime")
    return summary


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _colours(planners: list[str]) -> dict[str, Any]:
    plt = _pyplot()
    cmap = plt.get_cmap("tab10")
    return {p: cmap(i % 10) for i, p in enumerate(planners)}


def plot_boxes(records: list[dict[str, Any]], path: Path, key: str, label: str, log: bool = False,
               title: str = "") -> None:
    """One box per planner (in its colour, with its number of runs), one panel per world."""
    plt = _pyplot()
    worlds, planners = _ordered(records, "world"), _ordered(records, "planner")
    if not worlds:
        return
    colours = _colours(planners)
    fig, axes = plt.subplots(1, len(worlds), figsize=(max(4.0, 1.0 + 1.1 * len(planners)) * len(worlds), 4.6),
                             squeeze=False)
    for ax, w in zip(axes[0], worlds):
        data, names = [], []
        for p in planners:
            values = [r[key] for r in records if r["world"] == w and r["planner"] == p and r[key] is not None]
            if log:
                values = [max(v, 1e-6) for v in values]
            if values:
                data.append(values)
                names.append(p)
        if data:
            boxes = ax.boxplot(data, showfliers=True, patch_artist=True,
                               medianprops={"color": "black", "linewidth": 1.5},
                               flierprops={"markersize": 4, "markeredgecolor": "0.4"})
            for patch, p in zip(boxes["boxes"], names):
                patch.set(facecolor=colours[p], alpha=0.55)
            ticks = [f"{p}\n(n={len(v)})" for p, v in zip(names, data)]
            ax.set_xticks(range(1, len(names) + 1), ticks, rotation=30, ha="right", fontsize=8)
        else:
            ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
        if log:
            ax.set_yscale("log")
        ax.set_title(w, fontsize=10)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    fig.suptitle((title + "\n" if title else "") + "box: quartiles, black line: median, "
                 "whiskers: 1.5 IQR, circles: outliers", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path, "report plot", dpi=110)
    plt.close(fig)


def success_curve(records: list[dict[str, Any]], budgets: np.ndarray) -> np.ndarray:
    """Fraction of `records` solved within each time budget."""
    times = np.array([r["time_s"] for r in records if r["solved"]])
    n = max(1, len(records))
    return np.array([np.count_nonzero(times <= b) / n for b in budgets])


def plot_success(records: list[dict[str, Any]], path: Path, run_timeout: float | None) -> None:
    """Success rate against the time budget, per planner, one panel per world."""
    plt = _pyplot()
    worlds, planners = _ordered(records, "world"), _ordered(records, "planner")
    colours = _colours(planners)
    times = [r["time_s"] for r in records if r["time_s"]]
    lo = max(min(times) if times else 1e-4, 1e-6) / 2
    hi = max(max(times) if times else 1.0, run_timeout or 0.0) * 1.1
    budgets = np.geomspace(lo, hi, 200)
    fig, axes = plt.subplots(1, len(worlds), figsize=(4.6 * len(worlds), 4.0), squeeze=False)
    for ax, w in zip(axes[0], worlds):
        for p in planners:
            mine = [r for r in records if r["world"] == w and r["planner"] == p]
            if mine:
                ax.step(budgets, 100 * success_curve(mine, budgets), where="post", label=p,
                        color=colours[p])
        ax.set_xscale("log")
        ax.set_ylim(-2, 102)
        ax.set_xlabel("time budget (s, log scale)")
        ax.set_ylabel("runs solved within the budget (%)")
        ax.set_title(w, fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    fig.suptitle("Success rate against the planning-time budget (from each run's planning time)",
                 fontsize=9)
    fig.tight_layout()
    save_figure(fig, path, "report plot", dpi=110)
    plt.close(fig)


def plot_anytime(records: list[dict[str, Any]], folder: Path) -> list[Path]:
    """For each world and query with anytime planners, their best cost against time
    (DIR/report/anytime/WORLD__QUERY.png): per planner the median over its seeds (a step
    function carried forward) with the interquartile band, on a log time axis, and the
    median time to the first solution marked. Nothing when no run recorded a curve."""
    from navfw.bench.anytime import bands

    found = bands(records)
    if not found:
        return []
    plt = _pyplot()
    folder.mkdir(parents=True, exist_ok=True)
    colours = _colours(_ordered(records, "planner"))
    written = []
    for (w, q), planner_bands in found.items():
        fig, ax = plt.subplots(figsize=(7.5, 4.5))
        for band in planner_bands:
            colour = colours[band.planner]
            finite = lambda a: np.where(np.isfinite(a), a, np.nan)   # noqa: E731 - no solution yet
            first = band.median_first_solution
            label = f"{band.planner} ({len(band.first_solutions)}/{band.runs} runs solved"
            label += f", first solution {first:.3g} s)" if first is not None else ")"
            ax.step(band.times, finite(band.median), where="post", color=colour, label=label,
                    linewidth=1.6)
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
        ax.set_xlabel("time since the plan started (s, log scale)")
        ax.set_ylabel("best cost so far (planner's objective)")
        ax.set_title(f"{w}: {q}\nmedian over seeds (line), interquartile range (band), "
                     "median first solution (dotted)", fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
        fig.tight_layout()
        safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in f"{w}__{q}")
        path = folder / f"{safe}.png"
        save_figure(fig, path, "report plot", dpi=100, bbox_inches="tight")
        plt.close(fig)
        written.append(path)
    return written


def plot_paths(records: list[dict[str, Any]], folder: Path, max_per_world: int = 12) -> None:
    """For each world and query, the world with the path of every planner (its lowest-seed
    solved run) in its own colour."""
    from navfw import registry
    from navfw.viz.plotting import draw_frame, draw_world

    plt = _pyplot()
    folder.mkdir(parents=True, exist_ok=True)
    planners = _ordered(records, "planner")
    colours = _colours(planners)
    shown: dict[str, int] = defaultdict(int)
    by_query: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        by_query[(r["world"], r["query"])].append(r)
    for (w, q), runs in by_query.items():
        if shown[w] >= max_per_world:
            continue
        shown[w] += 1
        first = runs[0]
        try:
            world = registry.create("world", first["world_plugin"], **first["world_params"])
            drawing = world.drawing()
        except Exception:  # a world that cannot be rebuilt here is skipped, not fatal
            continue
        fig, ax = plt.subplots(figsize=(8.0, 6.0))
        draw_world(ax, drawing)
        for p in planners:
            solved = sorted((r for r in runs if r["planner"] == p and r["solved"] and r["path"]),
                            key=lambda r: r["seed"])
            if solved:
                pts = np.asarray(solved[0]["path"])
                ax.plot(pts[:, 0], pts[:, 1], "-", color=colours[p], linewidth=1.5,
                        label=f"{p} ({solved[0]['path_length']:.2f} m)", zorder=4)
                continue
            partial = sorted((r for r in runs if r["planner"] == p and r["path"]), key=lambda r: r["seed"])
            if partial:   # e.g. online A* stuck in a dead end: where it got to, dashed
                pts = np.asarray(partial[0]["path"])
                ax.plot(pts[:, 0], pts[:, 1], "--", color=colours[p], linewidth=1.2,
                        label=f"{p} ({partial[0]['status']})", zorder=4)
        draw_frame(ax, first["start"], first["goal"], world.bounds,
                   f"{w}: {q}\n(each planner's lowest-seed solved run; path length in brackets)")
        # beside the map, not over it: a legend inside would hide obstacles and paths
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
        fig.tight_layout()
        safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in f"{w}__{q}")
        save_figure(fig, folder / f"{safe}.png", "report plot", dpi=100, bbox_inches="tight")
        plt.close(fig)
