"""Costs that grow gently: vectorised .map parsing and raster drawing of many expanded cells."""

from __future__ import annotations

import numpy as np
import pytest

from navfw.errors import BadInput
from navfw.grid import OccupancyGrid
from navfw.types import Plan, PlanDrawing, PlanStatus, WorldDrawing
from navfw.viz import plotting
from navfw.worlds.movingai import parse_map


def map_text(rows: list[str]) -> str:
    return f"type octile\nheight {len(rows)}\nwidth {len(rows[0])}\nmap\n" + "\n".join(rows) + "\n"


def test_parse_map_classifies_every_character_like_the_format_says():
    rng = np.random.default_rng(0)
    chars = np.array(list(".GS@OTW"))[rng.integers(0, 7, (37, 53))]
    text = map_text(["".join(r) for r in chars])
    np.testing.assert_array_equal(parse_map(text), np.isin(chars, list("@OTW")))


@pytest.mark.parametrize("row,where", [("..x.", "(2, 1)"), ("..", "(2, 1)"), ("..é.", "(2, 1)")])
def test_parse_map_names_the_first_bad_cell(row, where):
    with pytest.raises(BadInput, match=r"cell \(2, 1\)"):
        parse_map("type octile\nheight 2\nwidth 4\nmap\n....\n" + row + "\n", "m.map")


def test_many_expanded_cells_are_one_raster_and_few_stay_markers():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = OccupancyGrid(np.zeros((300, 400), dtype=bool), 0.0, 0.0, 0.5)
    for count, images in ((plotting.RASTER_ABOVE + 1, 2), (50, 1)):
        cells = np.argwhere(np.ones((300, 400), dtype=bool))[:count, ::-1]
        plan = Plan(PlanStatus.SOLVED, grid.centers(cells[:2]), 1.0,
                    drawing=PlanDrawing(expanded=grid.centers(cells)))
        fig = plotting.plot_run(WorldDrawing(grid=grid), plan, (0.25, 0.25), (1.0, 1.0), title="t")
        ax = fig.axes[0]
        assert len(ax.images) == images           # the map, plus the raster of expanded cells
        assert max(len(line.get_xdata()) for line in ax.lines) <= max(count if images == 1 else 2, 2)
        plt.close(fig)


def test_reduce_any_keeps_single_cells_visible():
    mask = np.zeros((4000, 3000), dtype=bool)
    mask[1234, 2999] = True
    small, k = plotting.reduce_any(mask, 1000)
    assert k == 4 and small.shape == (1000, 750) and small.sum() == 1 and small[308, 749]
