"""plot.png shows the run: framed on it with a margin when it uses a small part of the world
(the whole world with --view whole), the drive above the plan and its marks, every layer drawn
named in the legend, start and goal never clipped."""

from __future__ import annotations

import numpy as np
import pytest

from navfw.grid import OccupancyGrid
from navfw.types import Plan, PlanStatus, WorldDrawing
from navfw.viz.framing import frame
from navfw.viz.plotting import ARROW_COLOUR, TRAJ_COLOUR, plot_run

BLOCKED = np.zeros((120, 70), dtype=bool)
BLOCKED[60:67, 30:37] = True
GRID = OccupancyGrid(BLOCKED, -2.0, -6.0, 0.1)        # hw0's 7 x 12 m
LANDMARKS = np.array([[1.35, 0.35]])
# a short drive near the edge of the map (fine-b's start is 0.05 m from it)
PATH = np.array([[4.95, -0.05], [4.0, -0.15], [3.0, -0.15], [2.45, 0.25]])


def drive() -> np.ndarray:
    t = np.linspace(0.0, 10.0, 60)
    x = np.interp(t, [0, 3.3, 6.6, 10], PATH[:, 0])
    y = np.interp(t, [0, 3.3, 6.6, 10], PATH[:, 1])
    return np.column_stack([t, x, y, np.full_like(t, np.pi)])


def draw(view: str = "auto"):
    plan = Plan(PlanStatus.SOLVED, PATH, 3.0)
    return plot_run(WorldDrawing(grid=GRID, landmarks=LANDMARKS), plan, PATH[0], PATH[-1],
                    trajectory=drive(), title="t", view=view)


def test_a_small_run_is_framed_with_a_margin_inside_the_world():
    ax = draw().axes[0]
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert -2.0 <= x0 and x1 <= 5.0 and -6.0 <= y0 and y1 <= 6.0          # inside the world
    assert (x1 - x0) * (y1 - y0) < 0.5 * 7 * 12                           # a part of it
    assert x0 < PATH[:, 0].min() - 0.2 and y0 < PATH[:, 1].min() - 0.2 and y1 > PATH[:, 1].max() + 0.2
    assert "zoomed" in ax.get_legend().get_title().get_text()
    (image,) = ax.images              # one image: the map, faded away from the run
    rgb = image.get_array()[..., :3].astype(int)
    free = np.array([0xcf, 0xe3, 0xf7])
    corner, near = rgb[0, 0], rgb[rgb.shape[0] // 2, -3]                 # far from / at the drive
    assert (255 - corner).sum() < 0.6 * (255 - free).sum() and np.abs(near - free).max() <= 2


def test_view_whole_shows_the_world():
    ax = draw("whole").axes[0]
    assert ax.get_xlim() == pytest.approx((-2.0, 5.0)) and ax.get_ylim() == pytest.approx((-6.0, 6.0))
    assert not ax.get_legend().get_title().get_text()


def test_a_run_over_most_of_the_world_shows_the_world():
    from navfw.grid.occupancy import Bounds

    limits = frame(Bounds(0, 10, 0, 10), np.array([[0.5, 0.5], [9.5, 9.0]]))
    assert not limits.zoomed and (limits.xmin, limits.xmax) == (0, 10)


def test_the_drive_is_drawn_above_the_plan_and_its_arrows_and_every_layer_is_named():
    ax = draw().axes[0]
    lines = {line.get_label(): line for line in ax.lines}
    collections = {c.get_label(): c for c in ax.collections}
    drive_z = lines["robot trajectory"].get_zorder()
    assert drive_z > lines["planned path"].get_zorder()
    assert drive_z > collections["heading along the drive"].get_zorder()
    assert lines["robot trajectory"].get_color() == TRAJ_COLOUR
    assert collections["heading along the drive"].get_edgecolor()[0][:3] == pytest.approx(
        tuple(int(ARROW_COLOUR[i:i + 2], 16) / 255 for i in (1, 3, 5)))
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    for name in ("blocked cells (the landmarks inflated)", "landmarks (truth)", "planned path",
                 "robot trajectory", "heading along the drive", "start", "goal"):
        assert name in legend
    assert not lines["start"].get_clip_on() and not lines["goal"].get_clip_on()


def test_the_start_marker_at_the_map_edge_is_drawn_whole(tmp_path):
    from PIL import Image

    fig = draw("whole")
    fig.savefig(tmp_path / "p.png")
    ax = fig.axes[0]
    # the start (4.95, -0.05) is 0.05 m from the right edge: its marker reaches past the axes
    right = ax.transData.transform([(5.0, -0.05)])[0]
    px = np.asarray(Image.open(tmp_path / "p.png").convert("RGB")).astype(int)
    col, row = int(right[0]) + 3, int(px.shape[0] - right[1])
    green = np.array([0x1b, 0x9e, 0x3e])
    assert (np.abs(px[row - 4:row + 5, col - 1:col + 2] - green).sum(axis=2) < 40).any()


@pytest.mark.slow
def test_run_and_plot_take_the_view_flags(tmp_path):
    from tests.cli_helpers import navfw

    out = tmp_path / "r"
    proc = navfw("run", "--world", "hw0", "--case", "fine-b", "--planner", "astar", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    from PIL import Image

    framed = Image.open(out / "plot.png").size
    for flags in (["--view", "whole"], ["--whole-world"]):
        proc = navfw("plot", str(out / "result.json"), "--out", str(tmp_path / "w.png"), *flags)
        assert proc.returncode == 0, proc.stderr
        whole = Image.open(tmp_path / "w.png").size
        assert whole[1] / whole[0] > framed[1] / framed[0] + 0.2        # hw0 is tall, fine-b wide
    proc = navfw("plot", str(out / "result.json"), "--view", "auto", "--whole-world")
    assert proc.returncode == 2 and "--whole-world" in proc.stderr and "Traceback" not in proc.stderr
