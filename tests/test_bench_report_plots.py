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
    plt = report._pyplot()
    real_close = plt.close
    kept = []
    monkeypatch.setattr(plt, "close", lambda fig=None: kept.append(fig))
    yield kept
    for fig in kept:
        if fig is not None:
            real_close(fig)


def test_boxes_name_planners_counts_and_units(tmp_path, figures):
    report.plot_boxes(_records(), tmp_path / "t.png", "time_s", "planning time (s, log scale)", log=True,
                      title="Planning time")
    (fig,) = figures
    ax = fig.axes[0]
    ticks = [t.get_text() for t in ax.get_xticklabels()]
    assert ticks == ["astar\n(n=3)", "rrtstar\n(n=3)"]
    assert "(s" in ax.get_ylabel() and ax.get_title() == "hw0"
    assert "median" in fig._suptitle.get_text()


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
    assert "astar (2.00 m)" in legend and "rrtstar (1.50 m)" in legend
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
    assert cells[5] == "2274" and cells[8] == "1235", row   # (success, valid) ms, (overhead), m
