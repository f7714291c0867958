"""Layers a reader must see in plot.png and the animation: a replanned path that the drive
follows stays visible beside it, particle clouds are visible marks, and titles name the
algorithm that ran (the generic `ompl` planner's, not "ompl")."""

from __future__ import annotations

import numpy as np
import pytest

from navfw.grid import OccupancyGrid
from navfw.types import Plan, PlanDrawing, PlanStatus, WorldDrawing
from navfw.viz.plotting import (FREE_COLOUR, PARTICLE_ALPHA, PARTICLE_SIZE, REPLAN_COLOUR,
                                particle_colour, plot_run)
from navfw.viz.view import planner_name_of, title_of

GRID = OccupancyGrid(np.zeros((60, 60), dtype=bool), 0.0, 0.0, 0.1)
PLAN = np.array([[0.5, 0.5], [3.0, 0.5], [3.0, 3.0]])
# displaced at t = 5 to (3.0, 1.5), then replanned and driven exactly along the replan
REPLAN = np.array([[2.0, 1.5], [2.0, 5.0], [5.0, 5.0]])


def drive() -> np.ndarray:
    first = np.column_stack([np.linspace(0, 5, 30), np.linspace(0.5, 2.0, 30), np.full(30, 0.5)])
    t2 = np.linspace(5, 15, 60)
    second = np.column_stack([t2, np.interp(t2, [5, 10, 15], REPLAN[:, 0]),
                              np.interp(t2, [5, 10, 15], REPLAN[:, 1])])
    rows = np.vstack([first, second])
    return np.column_stack([rows, np.zeros(len(rows))])


def rgb_of(hex_colour: str) -> np.ndarray:
    return np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)])


def test_a_replanned_path_the_drive_follows_shows_beside_the_trajectory(tmp_path):
    from PIL import Image

    replan = Plan(PlanStatus.SOLVED, REPLAN, 6.5)
    fig = plot_run(WorldDrawing(grid=GRID), Plan(PlanStatus.SOLVED, PLAN, 5.0), PLAN[0], REPLAN[-1],
                   trajectory=drive(), replans=[replan], jumps=(5.0,), title="t",
                   out=tmp_path / "p.png")
    ax = fig.axes[0]
    band = next(line for line in ax.lines if line.get_label() == "replanned path")
    drive_line = next(line for line in ax.lines if line.get_label() == "robot trajectory")
    assert band.get_zorder() < drive_line.get_zorder()
    # wide enough that the trajectory's line over it leaves the band showing on both sides
    assert band.get_linewidth() >= 3 * drive_line.get_linewidth()
    px = np.asarray(Image.open(tmp_path / "p.png").convert("RGB")).astype(int)
    h = px.shape[0]
    # pixels across the vertical leg x = 2.0 at y = 3.0: orange-tinted ones beside the red line
    cx, cy = ax.transData.transform([(2.0, 3.0)])[0]
    row = px[int(h - cy), int(cx) - 12:int(cx) + 13]
    # the band's colour over the free cells, as the band's alpha blends it
    band_rgb = band.get_alpha() * rgb_of(REPLAN_COLOUR) + (1 - band.get_alpha()) * rgb_of(FREE_COLOUR)
    shows = np.abs(row - band_rgb).sum(axis=1) < 30
    assert shows[:12].sum() >= 2 and shows[13:].sum() >= 2, row      # both sides of the drive


def test_particle_clouds_are_visible_marks_in_their_own_colour():
    t = np.linspace(0, 10, 20)
    traj = np.column_stack([t, np.linspace(0.5, 5, 20), np.full(20, 0.5), np.zeros(20)])
    rng = np.random.default_rng(0)
    snapshots = [(0.0, rng.normal((0.5, 0.5), 0.05, (100, 2))), (10.0, rng.normal((5, 0.5), 0.05, (100, 2)))]
    fig = plot_run(WorldDrawing(grid=GRID), Plan(PlanStatus.SOLVED, traj[:, 1:3], 4.5), (0.5, 0.5),
                   (5.0, 0.5), trajectory=traj, snapshots=snapshots, title="t")
    clouds = [c for c in fig.axes[0].collections if len(c.get_offsets()) == 100]
    assert len(clouds) == 2
    for cloud in clouds:
        assert cloud.get_sizes()[0] == PARTICLE_SIZE >= 8 and cloud.get_alpha() == PARTICLE_ALPHA >= 0.5
        assert cloud.get_zorder() > 6        # above the driven trajectory
    early, late = (np.asarray(c.get_facecolor()[0][:3]) for c in clouds)
    assert np.abs(early - late).sum() > 0.3       # early and late clouds told apart
    free = rgb_of(FREE_COLOUR) / 255
    for colour in (early, late):
        assert colour.sum() < free.sum() - 0.6          # darker than the free cells they sit on
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any(text.startswith("particles (2 snapshots of 100") for text in legend)
    assert particle_colour(-1.0) == particle_colour(0.0)


def test_titles_name_the_generic_ompl_planners_algorithm_and_a_curved_space():
    ompl = {"name": "ompl", "params": {"algorithm": "BITstar", "space": "r2"}}
    assert planner_name_of(ompl) == "BITstar (ompl)"
    inputs = {"planner": ompl, "world": {"name": "hw0"}, "case": "fine-c"}
    assert title_of(inputs, "planned") == "BITstar (ompl) on hw0 (fine-c) - planned"
    assert planner_name_of({"name": "rrtstar", "params": {"space": "reeds-shepp"}}) == "rrtstar, reeds-shepp"
    assert planner_name_of({"name": "astar", "params": {}}) == "astar"
    assert planner_name_of({"name": "hybrid-astar", "params": {"space": "auto"}}) == "hybrid-astar"
    scene = {"planner": {"name": "astar"}, "case": None,
             "world": {"name": "scene", "params": {"file": "/x/examples/scenes/door.toml"}}}
    assert title_of(scene, "reached") == "astar on scene door.toml - reached"


@pytest.mark.slow     # an OMPL run and a redraw: a few seconds, minutes under load
def test_a_generic_ompl_run_is_titled_by_its_algorithm(tmp_path):
    from tests.cli_helpers import navfw

    proc = navfw("run", "--planner", "ompl", "--set", "planner.algorithm=RRTConnect", "--set",
                 "planner.time_limit=0.5", "--case", "fine-c", "--out", str(tmp_path / "o"), timeout=300)
    assert proc.returncode == 0, proc.stderr
    from navfw.viz.view import view_of
    import json

    view = view_of(json.loads((tmp_path / "o" / "result.json").read_text()))
    assert view.title.startswith("RRTConnect (ompl) on hw0 (fine-c)")


def test_the_animation_shows_the_particle_cloud_of_that_moment():
    from navfw.viz import animation
    from navfw.viz.animation import AnimationOptions, RunView

    t = np.linspace(0, 10, 21)
    traj = np.column_stack([t, np.linspace(0.5, 5, 21), np.full(21, 0.5), np.zeros(21)])
    clouds = [(0.0, np.full((50, 2), (0.5, 0.5))), (5.0, np.full((50, 2), (2.75, 0.6)))]
    view = RunView(world=WorldDrawing(grid=GRID), start=(0.5, 0.5), goal=(5.0, 0.5),
                   plan_path=traj[:, 1:3], trajectory=traj, estimates=traj.copy(),
                   snapshots=clouds, status="reached", title="t - reached")
    canvas = animation._Canvas(view, AnimationOptions())
    try:
        canvas.render(animation.Frame(4))                   # t = 2 s: the first cloud
        assert canvas.particles.get_offsets()[0].tolist() == [0.5, 0.5]
        assert len(canvas.estimate.get_xdata()) == 5
        canvas.render(animation.Frame(15))                  # t = 7.5 s: the second
        assert canvas.particles.get_offsets()[0].tolist() == [2.75, 0.6]
        legend = [t.get_text() for t in canvas.ax.get_legend().get_texts()]
        assert "particles (latest)" in legend and "estimate" in legend
        assert canvas.particles.get_zorder() > canvas.robot.get_zorder()
    finally:
        canvas.close()


def test_many_off_grid_expansions_are_a_translucent_raster_not_a_blob_of_markers():
    from navfw.viz.plotting import EXPANDED_ALPHA, RASTER_ABOVE

    rng = np.random.default_rng(1)
    poses = rng.uniform((0.2, 0.2), (3.0, 0.7), (5000, 2))      # a search filling a lane
    assert len(poses) > RASTER_ABOVE
    plan = Plan(PlanStatus.SOLVED, PLAN, 5.0, drawing=PlanDrawing(expanded=poses))
    fig = plot_run(WorldDrawing(grid=GRID), plan, PLAN[0], PLAN[-1], title="t", view="whole")
    ax = fig.axes[0]
    assert not any(len(line.get_xdata()) == len(poses) for line in ax.lines)   # no markers
    raster = ax.images[-1].get_array()
    shown = raster[..., 3] > 0
    assert shown.any() and (raster[shown, 3] == round(EXPANDED_ALPHA * 255)).all()   # see-through
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "expanded nodes (5000)" in legend


def test_the_animation_legend_sits_whole_beside_the_map_and_names_start_and_goal():
    from navfw.viz import animation
    from navfw.viz.animation import AnimationOptions, RunView

    blocked = np.zeros((60, 60), dtype=bool)
    blocked[20:30, 20:30] = True
    world = WorldDrawing(grid=OccupancyGrid(blocked, 0.0, 0.0, 0.1), landmarks=np.array([[2.5, 2.5]]))
    t = np.linspace(0, 10, 21)
    traj = np.column_stack([t, np.linspace(0.5, 5, 21), np.full(21, 0.5), np.zeros(21)])
    view = RunView(world=world, start=(0.5, 0.5), goal=(5.0, 0.5), plan_path=traj[:, 1:3],
                   trajectory=traj, status="reached", title="t - reached")
    canvas = animation._Canvas(view, AnimationOptions(view="whole"))
    try:
        renderer = canvas.fig.canvas.get_renderer()
        legend = canvas.ax.get_legend().get_window_extent(renderer)
        assert not legend.overlaps(canvas.ax.get_window_extent(renderer))
        assert legend.x0 >= 0 and legend.x1 <= canvas.fig.bbox.width        # not cut off
        labels = [t.get_text() for t in canvas.ax.get_legend().get_texts()]
        for name in ("blocked cells (the landmarks inflated)", "landmarks (truth)", "start", "goal",
                     "robot", "driven", "current plan"):
            assert name in labels
    finally:
        canvas.close()


def test_the_animation_trail_breaks_at_a_perturbation_and_dots_the_displacement():
    from navfw.viz.animation import jump_cuts, trail_until

    t = np.array([0.0, 1.0, 2.0, 2.0, 3.0])          # displaced at t = 2: a second sample then
    traj = np.column_stack([t, [0, 1, 2, 2, 3], [0, 0, 0, -1, -1], np.zeros(5)])
    cuts = jump_cuts(traj, (2.0,))
    assert cuts == [3]
    trail, jumped = trail_until(traj, cuts, 2)        # before the jump: the plain trail
    assert trail.tolist() == [[0, 0], [1, 0], [2, 0]] and not len(jumped)
    trail, jumped = trail_until(traj, cuts, 4)
    rows = [r.tolist() if np.isfinite(r).all() else None for r in trail]
    assert rows == [[0, 0], [1, 0], [2, 0], None, [2, -1], [3, -1]]   # no line drawn across the jump
    assert jumped[:2].tolist() == [[2, 0], [2, -1]]
