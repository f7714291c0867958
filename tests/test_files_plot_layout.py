"""plot.png layout: the figure follows the map's shape and the legend never covers the map."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from navfw.grid import OccupancyGrid
from navfw.viz.plotting import plot_run
from navfw.types import Plan, PlanStatus, WorldDrawing


def draw(tmp_path, nx: int, ny: int, cost: bool = False):
    grid = OccupancyGrid(np.zeros((ny, nx), dtype=bool), 0.0, 0.0, 0.1,
                         np.full((ny, nx), 2.0) if cost else None)
    # start and goal in the top-right corner, where the legend used to sit
    goal = (nx * 0.1 - 0.05, ny * 0.1 - 0.05)
    plan = Plan(PlanStatus.SOLVED, np.array([(0.05, 0.05), goal]), 1.0)
    fig = plot_run(WorldDrawing(grid=grid), plan, (0.05, 0.05), goal, title="t")
    fig.canvas.draw()
    return fig


def test_legend_is_outside_the_map_and_the_figure_follows_its_shape(tmp_path):
    for nx, ny in ((80, 50), (70, 120)):
        fig = draw(tmp_path, nx, ny)
        ax = fig.axes[0]
        renderer = fig.canvas.get_renderer()
        legend = ax.get_legend().get_window_extent(renderer)
        assert not legend.overlaps(ax.get_window_extent(renderer))
        box = ax.get_window_extent(renderer)
        assert (box.width > box.height) == (nx > ny)
        assert abs(box.width / box.height - nx / ny) < 0.05


def test_terrain_colour_bar_sits_below_the_map(tmp_path):
    fig = draw(tmp_path, 70, 120, cost=True)
    renderer = fig.canvas.get_renderer()
    ax, bar = fig.axes[0].get_window_extent(renderer), fig.axes[1].get_window_extent(renderer)
    assert bar.y1 < ax.y0
    assert not fig.axes[0].get_legend().get_window_extent(renderer).overlaps(bar)


def test_off_lattice_expansions_are_binned_not_rastered_at_their_tiniest_gap():
    """An SE(2) search expands continuous poses whose smallest coordinate gap may be 1e-7 m: the
    raster is binned (at the map's cells, at most RASTER_PIXELS a side), never sized by that gap
    (a no_path Hybrid-A* run on a scene once asked for 33 PiB)."""
    import matplotlib.pyplot as plt
    import numpy as np

    from navfw.grid import OccupancyGrid
    from navfw.viz.plotting import RASTER_PIXELS, draw_expanded_raster

    rng = np.random.default_rng(3)
    points = rng.uniform((0.2, 0.2), (9.8, 7.8), (40_000, 2)).astype(np.float32).astype(float)
    points[1] = points[0] + (1e-7, 0.0)
    for grid, most in ((None, RASTER_PIXELS), (OccupancyGrid(np.zeros((80, 100), bool), 0, 0, 0.1), 100)):
        fig, ax = plt.subplots()
        draw_expanded_raster(ax, points, label="expanded", grid=grid)
        image = ax.get_images()[0].get_array()
        assert max(image.shape[:2]) <= most + 1
        x0, x1, y0, y1 = ax.get_images()[0].get_extent()
        assert x0 <= 0.2 and x1 >= 9.8 and y0 <= 0.2 and y1 >= 7.8
        plt.close(fig)


@pytest.mark.slow      # 15 s idle, minutes under load; the raster test above covers the bug
def test_a_no_path_hybrid_astar_run_on_a_scene_writes_its_result_and_picture(tmp_path):
    from tests.cli_helpers import navfw

    root = Path(__file__).resolve().parents[1]
    proc = navfw("run", "--world", "scene", "--set", f"world.file={root}/examples/scenes/door.toml",
                 "--start", "1,1,0", "--goal", "9,7,0", "--planner", "hybrid-astar", "--robot",
                 "bicycle", "--set", "robot.footprint=box:0.9x0.8",   # wider than the 0.6 m door
                 "--set", "robot.reverse=false",
                 "--mode", "plan", "--out", str(tmp_path / "o"), timeout=300)
    assert proc.returncode == 1 and proc.stdout.startswith("status        no_path"), proc.stderr
    assert "out of memory" not in proc.stderr
    assert (tmp_path / "o" / "result.json").is_file() and (tmp_path / "o" / "plot.png").stat().st_size > 0
