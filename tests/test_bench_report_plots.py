"""The report's plots are readable: axis labels with units, a legend naming every planner and
the start/goal markers (beside the map), and the number of runs behind every box."""

from __future__ import annotations

import pytest


from navfw.bench import report


def _records():
    out = []
    for planner, length, time_s in (("astar", 2.0, 0.001), ("rrtstar", 1.5, 0.4)):
        for seed in range(3):
            out.append({"world": "hw0", "query": "q1", "planner": planner, "seed": seed,
                        "world_plugin": "hw0", "world_params": {}, "start": [0.5, -1.5],
                        "goal": [0.5, 0.5], "status": "solved", "solved": True,
                        "time_s": time_s * (1 + seed), "path_length": length + seed * 0.1,
                        "path": [[0.5, -1.5], [0.5, 0.5]]})
    return out


@pytest.fixture
def figures(monkeypatch):
    """Keep every figure the plot functions close, to inspect it."""
    kept = []
    monkeypatch.setattr(report, "_close", kept.append)
    yield kept


def test_boxes_name_planners_counts_and_units(tmp_path, figures):
    report.plot_boxes(_records(), tmp_path / "t.png", "time_s", "planning time (s, log scale)", log=True,
                      title="Planning time")
    (fig,) = figures
    ax = fig.axes[0]
    ticks = [t.get_text() for t in ax.get_xticklabels()]
    assert ticks == ["astar\n(n=3)", "rrtstar\n(n=3)"]
    assert "(s" in ax.get_ylabel() and ax.get_title() == "hw0: q1 (1 query)"
    assert "median" in fig._suptitle.get_text()


def test_boxes_are_per_query_or_query_class_never_pooled(tmp_path, figures):
    runs = _records() + [{**r, "query": "fine-a", "case": "fine-a"} for r in _records()] + \
        [{**r, "query": "fine-b", "case": "fine-b"} for r in _records()]
    report.plot_boxes(runs, tmp_path / "l.png", "path_length", "path length (m)", by="query")
    report.plot_boxes(runs, tmp_path / "t.png", "time_s", "time (s)", by="class")
    per_query, per_class = (f for f in figures)
    assert [a.get_title() for a in per_query.axes if a.get_visible()] == ["hw0: q1", "hw0: fine-a", "hw0: fine-b"]
    assert [a.get_title() for a in per_class.axes if a.get_visible()] == ["hw0: q1 (1 query)",
                                                                          "hw0: fine (2 queries)"]
    summary = report.summarize(runs)
    assert [(g["query_class"], g["planner"], g["runs"]) for g in summary["groups"]] == [
        ("q1", "astar", 3), ("q1", "rrtstar", 3), ("fine", "astar", 6), ("fine", "rrtstar", 6)]


def test_titles_are_never_clipped_and_the_time_axis_spans_the_runs(tmp_path, figures):
    from PIL import Image

    report.plot_success(_records(), tmp_path / "s.png", 30.0)
    (fig,) = figures
    ax = fig.axes[0]
    lo, hi = ax.get_xlim()
    times = [r["time_s"] for r in _records()]
    assert lo < min(times) and max(times) < hi < 4 * max(times)       # not out to the 30 s timeout
    # the saved picture holds the whole title: nothing drawn touches its edges
    picture = Image.open(tmp_path / "s.png").convert("L")
    import numpy as np
    px = np.asarray(picture)
    assert (px[:, :2] > 250).all() and (px[:, -2:] > 250).all() and (px[:2] > 250).all()


def test_success_curve_has_labelled_axes_and_a_legend(tmp_path, figures):
    report.plot_success(_records(), tmp_path / "s.png", 5.0)
    ax = figures[0].axes[0]
    assert "(s" in ax.get_xlabel() and "%" in ax.get_ylabel()
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["astar", "rrtstar"]


def test_paths_plot_labels_axes_and_keeps_the_legend_off_the_map(tmp_path, figures):
    report.plot_paths(_records(), tmp_path / "paths")
    (fig,) = figures
    ax = fig.axes[0]
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    # the two planners' paths are the same: the second is dashed over the first, and says so
    assert "astar (2.00 m)" in legend and "rrtstar (1.50 m; the same path as astar, dashed)" in legend
    lines = {line.get_label(): line for line in ax.lines}
    assert lines["astar (2.00 m)"].get_linestyle() == "-"
    assert lines["rrtstar (1.50 m; the same path as astar, dashed)"].get_linestyle() == "--"
    assert "start" in legend and "goal" in legend
    fig.canvas.draw()
    box, axes_box = ax.get_legend().get_window_extent(), ax.get_window_extent()
    assert box.x0 >= axes_box.x1, "the legend covers the map"
    assert (tmp_path / "paths" / "hw0__q1.png").is_file()


def test_summary_prints_large_times_in_full_not_in_scientific_notation():
    runs = [{"world": "w", "query": "q", "planner": "slow", "seed": s, "status": "solved", "solved": True,
             "time_s": 2.2735, "path_length": 1234.5678, "path_cost": 1234.5678, "optimal": None}
            for s in range(3)]
    row = next(line for line in report.format_summary(report.summarize(runs)).splitlines()
               if line.startswith("w ") and "slow" in line)
    cells = row.split()
    assert cells[7] == "2274" and cells[10] == "1235", row   # (class, its count, valid) ms, (overhead), m
