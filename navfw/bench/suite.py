"""Shipped benchmark suites: named sets of bench experiments run in one command, one report.

A suite is a folder of package data (navfw/suites/NAME/) with a `suite.toml` listing its parts;
each part is an ordinary bench experiment file of that folder (its maps beside it), run by the
bench machinery into DIR/PART/ (runs.jsonl, report/), so `navfw bench --report-only --out
DIR/PART` and `--resume` work on it as on any bench folder. The suite report (DIR/suite.md and
DIR/suite.json) has, per scenario (part and world), one row per planner: success, valid, time
(collision / other), length, curvature, AOL, cusps, clearance, read from the records by the
column table below, so a metric the records gain fills its column.

`--quick` cuts every part to its `quick` table: fewer seeds, a smaller planner time, the first
`queries` queries of each world, the listed planners and smaller budgets in `params` (per
planner label, e.g. `{ rrtstar = { iterations = 500 } }`).
"""

from __future__ import annotations

import math
import os
import statistics
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Callable

from navfw.errors import BadInput

#: Where the shared MovingAI maps are looked for when NAVFW_MOVINGAI is not set.
DEFAULT_MOVINGAI = "/work/shared/movingai"


@dataclass(frozen=True)
class Part:
    """One experiment of a suite: its name, file, what it shows and its quick cut."""

    name: str
    experiment: Path
    what: str = ""
    quick: dict[str, Any] = field(default_factory=dict)
    requires: str = ""
    full_only: bool = False


@dataclass(frozen=True)
class Suite:
    """A shipped suite: its name, one-line description and parts."""

    name: str
    description: str
    folder: Path
    parts: tuple[Part, ...]


def suites_root() -> Path:
    """The folder holding the shipped suites (package data of navfw.suites)."""
    return Path(str(resources.files("navfw.suites")))


def names() -> list[str]:
    """The shipped suites, sorted."""
    root = suites_root()
    return sorted(p.name for p in root.iterdir() if (p / "suite.toml").is_file())


def load(name: str) -> Suite:
    """The suite `name` (BadInput naming the shipped ones when there is none)."""
    from navfw.files import read_toml
    from navfw.params import suggest

    known = names()
    if name not in known:
        raise BadInput(f"no suite {name!r}{suggest(name, known)} (suites: {', '.join(known) or 'none'})")
    folder = suites_root() / name
    data = read_toml(folder / "suite.toml", "suite")
    parts = []
    for i, entry in enumerate(data.get("part", [])):
        try:
            parts.append(Part(entry["name"], folder / entry["experiment"], entry.get("what", ""),
                              dict(entry.get("quick", {})), entry.get("requires", ""),
                              bool(entry.get("full_only", False))))
        except (KeyError, TypeError) as exc:
            raise BadInput(f"{folder / 'suite.toml'}: part {i}: missing or malformed {exc}") from None
    return Suite(name, str(data.get("description", "")), folder, tuple(parts))


def available(part: Part) -> bool:
    """Whether a part's `requires` file exists (NAVFW_MOVINGAI defaults to DEFAULT_MOVINGAI)."""
    if not part.requires:
        return True
    os.environ.setdefault("NAVFW_MOVINGAI", DEFAULT_MOVINGAI)
    return Path(os.path.expandvars(part.requires)).is_file()


def experiment(part: Part, quick: bool) -> Any:
    """The part's bench Experiment, cut to its quick table when `quick`."""
    from navfw.bench import config
    from navfw.files import read_toml

    os.environ.setdefault("NAVFW_MOVINGAI", DEFAULT_MOVINGAI)
    data = read_toml(part.experiment, "experiment")
    if quick and part.quick:
        data = quick_cut(data, part.quick, part.experiment)
    return config.parse(data, source=str(part.experiment), base_dir=part.experiment.parent)


def quick_cut(data: dict[str, Any], quick: dict[str, Any], where: Path) -> dict[str, Any]:
    """An experiment's dict with the quick table applied (seeds, planner_time, queries, planners)."""
    data = dict(data, planners=[dict(p) for p in data["planners"]])
    if "seeds" in quick:
        data["seeds"] = int(quick["seeds"])
    if "planner_time" in quick:
        budget = dict(data.get("budget", {}))
        budget["planner_time"] = float(quick["planner_time"])
        budget["run_timeout"] = max(30.0, 4 * float(quick["planner_time"]))
        data["budget"] = budget
    if "planners" in quick:
        wanted = list(quick["planners"])
        planners = [p for p in data["planners"] if p.get("label", p["name"]) in wanted]
        missing = set(wanted) - {p.get("label", p["name"]) for p in planners}
        if missing:
            raise BadInput(f"{where}: quick planners {sorted(missing)} are not in the experiment")
        data["planners"] = planners
    for label, params in dict(quick.get("params", {})).items():
        entries = [p for p in data["planners"] if p.get("label", p["name"]) == label]
        if not entries:
            raise BadInput(f"{where}: quick params for {label!r}, which is not a planner of the experiment")
        for p in entries:
            p["params"] = {**p.get("params", {}), **params}
    if "queries" in quick:
        data["worlds"] = [dict(w, queries=[_first_queries(q, int(quick["queries"]), w, where.parent)
                                           for q in w.get("queries", [{"cases": "all"}])])
                          for w in data["worlds"]]
    return data


def _first_queries(query: dict[str, Any], count: int, world: dict[str, Any],
                   base: Path) -> dict[str, Any]:
    """A query table limited to its first `count` queries."""
    query = dict(query)
    if "scen" in query:
        query["limit"] = min(count, query.get("limit") or count)
    elif "random" in query:
        query["random"] = min(count, query["random"])
    elif query.get("cases") == "all":
        query["cases"] = case_names(world, base)[:count]
    elif isinstance(query.get("cases"), list):
        query["cases"] = query["cases"][:count]
    return query


def case_names(world: dict[str, Any], base: Path) -> list[str]:
    """The built-in cases of a [[worlds]] table: its class's, or those its file declares."""
    from navfw import registry

    cls = registry.load("world", world["name"])
    if cls.cases:
        return list(cls.cases)
    params = dict(world.get("params", {}))
    if isinstance(params.get("file"), str):
        params["file"] = str(base / params["file"])
    return list(getattr(cls(**params), "cases", None) or {})


# ------------------------------------------------------------------------------- the report

def _median(values: list[float]) -> float | None:
    values = [v for v in values if v is not None and math.isfinite(v)]
    return statistics.median(values) if values else None


def _collision_s(r: dict[str, Any]) -> float | None:
    value = r.get("collision_time_s")
    return None if value is None else float(value)


def _other_s(r: dict[str, Any]) -> float | None:
    c = _collision_s(r)
    return None if c is None else max(0.0, float(r["time_s"]) - c)


#: The suite table's columns after success/valid: (heading, record value, over solved runs
#: only, format). A record key another metric adds (e.g. "aol") fills its column by itself.
COLUMNS: tuple[tuple[str, Callable[[dict[str, Any]], Any], bool, str], ...] = (
    ("time ms", lambda r: r.get("time_s"), False, "ms"),
    ("collision ms", _collision_s, False, "ms"),
    ("other ms", _other_s, False, "ms"),
    ("length m", lambda r: r.get("path_length"), True, "f2"),
    ("max curv 1/m", lambda r: r.get("max_curvature"), True, "f2"),
    ("norm curv", lambda r: r.get("normalized_curvature"), True, "f2"),
    ("AOL", lambda r: r.get("aol"), True, "f3"),
    ("cusps", lambda r: r.get("cusps", r.get("direction_changes")), True, "f1"),
    ("clearance min m", lambda r: r.get("min_clearance", r.get("clearance_min")), True, "f3"),
    ("clearance mean m", lambda r: r.get("mean_clearance", r.get("clearance")), True, "f3"),
)


def scenario_rows(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per planner of one scenario: runs, success and valid rates, and the medians of COLUMNS."""
    by: dict[str, list[dict[str, Any]]] = {}
    for r in records:
        by.setdefault(r["planner"], []).append(r)
    rows = []
    for planner, runs in by.items():
        solved = [r for r in runs if r["solved"]]
        row: dict[str, Any] = {"planner": planner, "runs": len(runs),
                               "success": len(solved) / len(runs),
                               "valid": sum(1 for r in solved if r.get("valid") is True) / len(runs),
                               "invalid": sum(1 for r in solved if r.get("valid") is False)}
        for heading, value, solved_only, _ in COLUMNS:
            values = [value(r) for r in (solved if solved_only else runs)]
            row[heading] = None if all(v is None for v in values) else _median(values)
        rows.append(row)
    return rows


def _cell(value: Any, fmt: str) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "inf" if isinstance(value, float) and value == math.inf else "-"
    if fmt == "ms":
        ms = value * 1000.0
        return f"{ms:.0f}" if ms >= 100 else f"{ms:.1f}" if ms >= 1 else f"{ms:.2f}"
    return f"{value:.{fmt[1:]}f}"


def table(rows: list[dict[str, Any]]) -> str:
    """A markdown table of scenario_rows."""
    head = ["planner", "runs", "success", "valid"] + [c[0] for c in COLUMNS]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in rows:
        cells = [row["planner"], str(row["runs"]), f"{100 * row['success']:.0f}%",
                 f"{100 * row['valid']:.0f}%" + (f" ({row['invalid']} invalid)" if row["invalid"] else "")]
        cells += [_cell(row[c[0]], c[3]) for c in COLUMNS]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def anytime_curves(records: list[dict[str, Any]], max_queries: int = 3) -> dict[str, list[list[float]]]:
    """Per planner and query ("planner / query", the first `max_queries` queries with curves),
    the median best cost over the seeds at log-spaced times, from the runs that record a cost
    curve ((seconds, best cost) at each improvement; PlanStats.cost_curve)."""
    out: dict[str, list[list[float]]] = {}
    by: dict[tuple[str, str], list[list[list[float]]]] = {}
    for r in records:
        curve = r.get("cost_curve")
        if curve:
            by.setdefault((r["planner"], r["query"]), []).append(curve)
    queries = list(dict.fromkeys(q for _, q in by))[:max_queries]
    for (planner, query), curves in by.items():
        if query not in queries:
            continue
        t_max = max(c[-1][0] for c in curves)
        t_min = max(1e-4, min(c[0][0] for c in curves))
        grid = [t_min * (t_max / t_min) ** (k / 24) for k in range(25)] if t_max > t_min else [t_min]
        points = []
        for t in grid:
            best = [next((cost for (s, cost) in reversed(c) if s <= t), None) for c in curves]
            known = [b for b in best if b is not None]
            if len(known) * 2 > len(curves):            # a median over most of the seeds
                points.append([t, statistics.median(known)])
        out[f"{planner} / {query}"] = points
    return out


def log_span(times: list[float], factor: float = 3.0) -> tuple[float, float]:
    """Log-axis limits over `times` with a 15 % margin, at least `factor` wide (a range inside a
    sliver of one decade would get no tick labels)."""
    lo, hi = min(times) / 1.15, max(times) * 1.15
    if hi / lo < factor:
        middle = math.sqrt(lo * hi)
        lo, hi = middle / math.sqrt(factor), middle * math.sqrt(factor)
    return lo, hi


def plot_anytime(curves: dict[str, list[list[float]]], path: Path, title: str) -> bool:
    """Draw the anytime curves, one panel per query (costs of unlike queries never share an
    axis): each planner's median best cost against time (log time axis, plain-number ticks),
    in one colour per planner across panels; False if there are none."""
    by_query: dict[str, dict[str, list[list[float]]]] = {}
    for key, pts in curves.items():
        if pts:
            planner, query = key.split(" / ", 1)
            by_query.setdefault(query, {})[planner] = pts
    if not by_query:
        return False
    from matplotlib import colormaps
    from matplotlib.lines import Line2D

    from navfw.bench.log_axis import plain_log_ticks
    from navfw.files import save_figure
    from navfw.viz.plotting import new_figure

    planners = list(dict.fromkeys(p for q in by_query.values() for p in q))
    colour = {p: colormaps["tab10"](i % 10) for i, p in enumerate(planners)}
    fig = new_figure((4.2 * len(by_query), 3.8), dpi=110)
    axes = fig.subplots(1, len(by_query), squeeze=False)[0]
    for ax, (query, lines) in zip(axes, by_query.items()):
        for planner, pts in lines.items():
            ax.step([p[0] for p in pts], [p[1] for p in pts], where="post", label=planner,
                    color=colour[planner], linewidth=1.6)
            ax.plot([pts[0][0]], [pts[0][1]], "o", color=colour[planner], markersize=4)
            ax.plot([pts[-1][0]], [pts[-1][1]], "|", color=colour[planner], markersize=7)
        ax.set_xscale("log")
        ax.set_xlim(*log_span([p[0] for pts in lines.values() for p in pts]))
        plain_log_ticks(ax.xaxis)
        ax.set_title(query, fontsize=9)
        ax.set_xlabel("planning time (s, log scale)", fontsize=8)
        ax.tick_params(axis="y", labelsize=7)
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("best path cost, median over seeds", fontsize=8)
    # one legend for all the panels (a planner has one colour in all), below them: inside a
    # panel it covered the curves, which start at its top
    handles = [Line2D([], [], color=colour[p], linewidth=1.6, label=p) for p in planners]
    fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), fontsize=7,
               ncol=min(len(planners), 4), frameon=False)
    fig.suptitle(f"{title}: best cost found so far against time\n"
                 "(dot: median first solution; bar: the longest run's end)", fontsize=9)
    fig.subplots_adjust(wspace=0.3, top=0.84)
    save_figure(fig, path, "anytime curves", bbox_inches="tight", pad_inches=0.08)
    return True


def _class_title(cls: str, names: list[str]) -> str:
    """A query class's heading: the class, and its queries when they are not just the class."""
    if names == [cls]:
        return f"query {cls}"
    shown = ", ".join(names[:6]) + (f", ... ({len(names)} queries)" if len(names) > 6 else "")
    return f"query class {cls}: {shown}"


def write_suite_report(out: Path, suite: Suite, results: dict[str, list[dict[str, Any]]],
                       skipped: list[str], quick: bool, plots: bool = True,
                       seconds: dict[str, float] | None = None) -> str:
    """DIR/suite.md, suite.json and index.html: per scenario (part and world) one table per
    query class (navfw.bench.report.query_class: never pooled across unlike queries), and the
    anytime curves where recorded; `seconds` is each part's wall time, shown when given."""
    from navfw.bench.store import write_json
    from navfw.bench.suite_html import write_suite_html
    from navfw.files import write_text_atomic

    parts = {p.name: p for p in suite.parts}
    lines = [f"# Suite `{suite.name}`{' (quick)' if quick else ''}", "", suite.description, ""]
    summary: dict[str, Any] = {"suite": suite.name, "description": suite.description, "quick": quick,
                               "scenarios": [], "skipped": skipped, "seconds": dict(seconds or {})}
    from navfw.bench.report import query_class

    for part_name, records in results.items():
        for world in dict.fromkeys(r["world"] for r in records):
            mine = [r for r in records if r["world"] == world]
            title = f"{part_name} / {world}"
            lines += [f"## {title}", "", parts[part_name].what, "",
                      f"{len(mine)} runs, {len({r['query'] for r in mine})} queries; one table per "
                      "query class (alike queries only: medians of unlike ones mean little)", ""]
            curves = anytime_curves(mine)
            picture = out / f"anytime-{part_name}-{world}.png"
            drawn = plots and plot_anytime(curves, picture, f"anytime: {title}")
            classes = list(dict.fromkeys(query_class(r) for r in mine))
            for k, cls in enumerate(classes):
                alike = [r for r in mine if query_class(r) == cls]
                names = list(dict.fromkeys(str(r["query"]) for r in alike))
                rows = scenario_rows(alike)
                lines += [f"### {_class_title(cls, names)}", "", table(rows), ""]
                last = k == len(classes) - 1
                summary["scenarios"].append({
                    "part": part_name, "world": world, "class": cls, "query_names": names,
                    "rows": rows, "queries": len(names), "world_queries": len({r["query"] for r in mine}),
                    "anytime": anytime_curves(alike),
                    # the world's picture (a panel per query) after its last class's table
                    "anytime_picture": picture.name if drawn and last else None})
            if drawn:
                lines += [f"![anytime curves, {title}]({picture.name})", ""]
    if skipped:
        lines += ["Skipped: " + "; ".join(skipped), ""]
    lines += ["success = solved; valid = solved and the world's own check of the true footprint "
              "along the path passes; time columns are medians over all runs, the others over "
              "solved runs; '-' = not measured by these records.", ""]
    text = "\n".join(lines)
    write_text_atomic(out / "suite.md", text, "suite report")
    write_json(out / "suite.json", summary)
    write_suite_html(out, summary, {name: part.what for name, part in parts.items()}, COLUMNS)
    return text
