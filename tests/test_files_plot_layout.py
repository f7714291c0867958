"""plot.png layout: the figure follows the map's shape and the legend never covers the map."""

from __future__ import annotations

import numpy as np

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
