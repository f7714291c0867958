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


@pytest.mark.parametrize("row,expected", [
    ("..x.", r"line 6: cell \(2, 1\) is 'x'"),
    ("..", r"line 6 \(map row 1\) has 2 cells, fewer than the header's width 4"),
    ("..é.", r"line 6: cell \(2, 1\) is 'é'")])
def test_parse_map_names_the_first_bad_cell(row, expected):
    with pytest.raises(BadInput, match=expected):
        parse_map("type octile\nheight 2\nwidth 4\nmap\n....\n" + row + "\n", "m.map")


def test_expanded_cells_are_one_translucent_raster_and_off_grid_nodes_stay_markers():
    grid = OccupancyGrid(np.zeros((300, 400), dtype=bool), 0.0, 0.0, 0.5)
    free = np.array(plotting._rgba8(plotting.FREE_COLOUR)[:3])
    for count, offset, on_grid in ((plotting.RASTER_ABOVE + 1, 0.0, True), (50, 0.0, True),
                                   (50, 0.2, False)):
        cells = np.argwhere(np.ones((300, 400), dtype=bool))[:count, ::-1]
        plan = Plan(PlanStatus.SOLVED, grid.centers(cells[:2]), 1.0,
                    drawing=PlanDrawing(expanded=grid.centers(cells) + offset))
        fig = plotting.plot_run(WorldDrawing(grid=grid), plan, (0.25, 0.25), (1.0, 1.0), title="t",
                                view="whole")
        ax = fig.axes[0]
        (image,) = ax.images       # the map's image, with the expanded cells blended in
        assert max(len(line.get_xdata()) for line in ax.lines) == (2 if on_grid else count)
        tinted = (np.abs(image.get_array()[..., :3].astype(int) - free).sum(axis=2) > 0)
        if on_grid:   # translucent: each expanded cell tinted, never a solid colour
            assert tinted.sum() == count
            cell = image.get_array()[0, 0, :3].astype(int)
            orange = np.array(plotting._rgba8(plotting.EXPANDED_COLOUR)[:3])
            assert np.abs(cell - free).sum() > 30 and np.abs(cell - orange).sum() > 30
        else:
            assert not tinted.any()
        legend = [t.get_text() for t in ax.legend_.get_texts()]
        assert f"expanded {'cells' if on_grid else 'nodes'} ({count})" in legend


def test_reduce_any_keeps_single_cells_visible():
    mask = np.zeros((4000, 3000), dtype=bool)
    mask[1234, 2999] = True
    small, k = plotting.reduce_any(mask, 1000)
    assert k == 4 and small.shape == (1000, 750) and small.sum() == 1 and small[308, 749]


def test_expanded_cells_of_the_map_share_its_pixels_and_others_find_their_lattice():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = OccupancyGrid(np.zeros((2500, 3000), dtype=bool), -1.0, 2.0, 0.5)   # k = 3
    cells = np.array([(0, 0), (4, 1), (2999, 2499), (1500, 7)])
    for points, extent, shape in (
            (grid.centers(cells).astype(np.float32).astype(float),   # as a result.json stores them
             (-1.0, -1.0 + 1000 * 1.5, 2.0, 2.0 + 834 * 1.5), (834, 1000)),
            (grid.centers(cells) + 0.25, None, None)):                 # not on the map's lattice
        fig, ax = plt.subplots()
        plotting.draw_expanded_raster(ax, points, label="e", grid=grid)
        image = ax.images[0]
        rgba = image.get_array()
        if extent is not None:
            assert rgba.shape[:2] == shape and tuple(image.get_extent()) == pytest.approx(extent)
            set_pixels = sorted(map(tuple, np.argwhere(rgba[..., 3] > 0)))
            assert set_pixels == sorted({(y // 3, x // 3) for x, y in cells})
        else:   # binned on their own extent, at most RASTER_PIXELS a side: the 4 stay apart
            assert (rgba[..., 3] > 0).sum() == 4 and max(rgba.shape[:2]) == plotting.RASTER_PIXELS
        plt.close(fig)


def test_lazy_grid_buffers_are_zeroed_and_writable():
    from navfw.grid.buffers import LARGE_GRID_CELLS, grid_buffer, is_lazy, lazy_zeros

    a = lazy_zeros(3_000_000, np.int32)
    assert a.dtype == np.int32 and a.shape == (3_000_000,) and not a.any()
    a[[0, 1_234_567, -1]] = 7
    assert a.sum() == 21
    assert is_lazy(a) and is_lazy(a[10:20]) and is_lazy(grid_buffer(10, np.float64, LARGE_GRID_CELLS + 1))
    small = grid_buffer(10, np.float64, 100)
    assert not is_lazy(small) and not small.any()
