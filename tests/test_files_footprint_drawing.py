"""Footprints in pictures: drawn for robots with an extent, never faked for a point robot."""

from __future__ import annotations

import numpy as np
import pytest

from navfw.footprint import Disc, Polygon
from navfw.grid import OccupancyGrid
from navfw.types import Plan, PlanStatus, WorldDrawing
from navfw.viz.plotting import plot_run

GRID = OccupancyGrid(np.zeros((60, 60), dtype=bool), 0.0, 0.0, 0.1)


def drive() -> np.ndarray:
    """A driven trajectory (t, x, y, theta) going right, then up."""
    t = np.arange(40) * 0.1
    x = np.where(t < 2.0, 0.5 + t, 2.5)
    y = np.where(t < 2.0, 0.5, 0.5 + (t - 2.0))
    theta = np.where(t < 2.0, 0.0, np.pi / 2)
    return np.column_stack([t, x, y, theta])


def labels_of(fig):
    return {c.get_label(): c for c in fig.axes[0].collections}


@pytest.mark.parametrize("path_columns", [2, 3])
def test_a_point_robot_gets_no_footprint_drawing(path_columns):
    import matplotlib.pyplot as plt

    path = np.array([[0.5, 0.5, 0.0], [2.5, 0.5, 0.0], [2.5, 2.5, np.pi / 2]])[:, :path_columns]
    plan = Plan(PlanStatus.SOLVED, path, 4.0)
    fig = plot_run(WorldDrawing(grid=GRID), plan, (0.5, 0.5), (2.5, 2.5), trajectory=drive(),
                   robot_footprint=Disc(0.0))
    found = labels_of(fig)
    assert not any("footprint" in label for label in found)
    if path_columns == 3:   # an SE(2) plan's own headings, called what they are
        arrows = found["heading along the plan"].get_segments()
        assert len(arrows) == 3 and all(len(a) == 5 for a in arrows)   # tail, tip, barb, tip, barb
        (x0, y0), (x1, y1), barb, tip, other = arrows[-1]
        assert x1 == pytest.approx(x0) and y1 > y0                   # pointing up, as the plan
        assert tuple(tip) == pytest.approx((x1, y1))
        assert barb[1] < y1 and other[1] < y1 and barb[0] != pytest.approx(other[0])  # a head
    else:
        assert "heading along the plan" not in found
    plt.close(fig)


def test_a_box_robot_keeps_its_outlines_along_plan_and_drive():
    import matplotlib.pyplot as plt

    plan = Plan(PlanStatus.SOLVED, np.array([[0.5, 0.5], [2.5, 0.5], [2.5, 2.5]]), 4.0)
    fig = plot_run(WorldDrawing(grid=GRID), plan, (0.5, 0.5), (2.5, 2.5), trajectory=drive(),
                   robot_footprint=Polygon.box(0.4, 0.2))
    found = labels_of(fig)
    for label in ("footprint along the plan", "footprint along the drive"):
        outlines = [s for s in found[label].get_segments() if len(s) == 5]   # closed boxes
        assert outlines and all(np.ptp(s[:, 0]) * np.ptp(s[:, 1]) == pytest.approx(0.08, rel=1e-6)
                                for s in outlines)
    plt.close(fig)


def test_the_animation_draws_a_box_robot_as_its_box(tmp_path):
    from navfw.viz.animation import ROBOT_COLOUR, AnimationOptions, RunView, animate

    traj = drive()
    counts = {}
    for name, footprint in (("box", Polygon.box(0.6, 0.2)), ("disc", Disc(Polygon.box(0.6, 0.2).bounding_radius))):
        view = RunView(world=WorldDrawing(grid=GRID), start=(0.5, 0.5), goal=(2.5, 2.5),
                       plan_path=traj[:, 1:3], trajectory=traj, robot_footprint=footprint,
                       footprint=footprint.bounding_radius)
        animate(view, tmp_path / f"{name}.gif", AnimationOptions(max_frames=3), progress=False)
        from PIL import Image
        with Image.open(tmp_path / f"{name}.gif") as im:
            frame = np.asarray(im.convert("RGB")).astype(np.int16)
        counts[name] = int((np.abs(frame - np.array(ROBOT_COLOUR)).sum(axis=2) < 60).sum())
    # box 0.6 x 0.2 = 0.12 m^2; the disc around it pi * 0.316^2 = 0.31 m^2
    assert 0.25 < counts["box"] / counts["disc"] < 0.55, counts
