"""Animations: the headline run renders, frames differ, and the robot marker sits on the
trajectory in every driving frame; the tree of a sampling planner grows; formats are checked."""

from __future__ import annotations

import numpy as np
import pytest

from navfw.viz import animation
from navfw.viz.animation import ROBOT_COLOUR, AnimationOptions, RunView, animate, view_of_result


@pytest.fixture(scope="module")
def headline():
    from navfw.runner import Perturb, PluginChoice, RunConfig, run
    result = run(RunConfig(planner=PluginChoice("astar-online"), controller=PluginChoice("p"),
                           perturb=Perturb(15, 0.0, -1.2)))
    assert result.status == "reached" and result.replan_log
    return result


def read_frames(path):
    from PIL import Image
    frames = []
    with Image.open(path) as im:
        for k in range(im.n_frames):
            im.seek(k)
            frames.append(np.asarray(im.convert("RGB")).astype(np.int16))
    return frames


def marker_centre(frame, legend=None):
    close = np.abs(frame - np.array(ROBOT_COLOUR)).sum(axis=2) < 60
    if legend is not None:                 # the legend's robot entry has the robot's colour too
        x0, y0, x1, y1 = legend
        close[y0:y1, x0:x1] = False
    rows, cols = np.nonzero(close)
    return None if len(rows) == 0 else np.array([cols.mean(), rows.mean()])


@pytest.mark.slow
def test_headline_animation_shows_the_robot_driving(headline, tmp_path):
    info = animate(view_of_result(headline), tmp_path / "run.gif", progress=False)
    frames = read_frames(tmp_path / "run.gif")
    assert len(frames) == len(info.frames) <= AnimationOptions().max_frames + 2
    assert frames[0].shape[:2] == (info.size[1], info.size[0])
    # Frames differ from one another.
    changed = sum(not np.array_equal(a, b) for a, b in zip(frames[:-1], frames[1:]))
    assert changed >= 0.8 * (len(frames) - 1)
    # The marker is where the trajectory says the robot is, frame after frame.
    traj = headline.trajectory
    steps = [f.step for f in info.frames]
    expected = info.to_pixel(traj[steps, 1:3])
    found = np.array([marker_centre(f, info.legend) for f in frames])
    error = np.hypot(*(found - expected).T)
    assert np.all(error < 4.0), error.max()
    travelled = np.hypot(*(found[-1] - found[0]))
    assert travelled > 50, "the marker must move across the picture"
    # The replan is a frame of its own.
    assert {e["step"] for e in headline.replan_log} <= set(steps)


def test_stride_and_dpi_bound_the_size(headline, tmp_path):
    info = animate(view_of_result(headline), tmp_path / "small.gif",
                   AnimationOptions(stride=200, dpi=40), progress=False)
    n = len(headline.trajectory)
    assert len(info.frames) == len(set(range(0, n, 200)) | {n - 1} | {e["step"] for e in headline.replan_log})
    big = animate(view_of_result(headline), tmp_path / "big.gif", AnimationOptions(stride=200, dpi=80),
                  progress=False)
    assert big.size[0] == pytest.approx(2 * info.size[0], rel=0.06)
    assert big.size[1] == pytest.approx(2 * info.size[1], rel=0.06)


def test_a_sampling_tree_grows_edge_by_edge(hw0, tmp_path):
    rng = np.random.default_rng(0)
    a = rng.uniform((-1.5, -5.5), (4.5, 5.5), size=(60, 2))
    edges = np.stack([a, a + rng.normal(0, 0.4, size=(60, 2))], axis=1)
    view = RunView(world=hw0.drawing(), start=(2.45, -3.55), goal=(0.95, -1.55),
                   plan_path=np.array([[2.45, -3.55], [0.95, -1.55]]), trajectory=np.empty((0, 4)),
                   tree_edges=edges)
    # the whole world: the tree's 60 random edges spread over all of hw0 (the framing would
    # show the two-point plan's neighbourhood only)
    info = animate(view, tmp_path / "tree.gif", AnimationOptions(tree_frames=10, view="whole"),
                   progress=False)
    assert [f.edges for f in info.frames[:10]] == [6 * k for k in range(1, 11)]
    frames = read_frames(tmp_path / "tree.gif")
    drawn = [int((f != frames[0]).any(axis=2).sum()) for f in frames[:10]]
    assert all(b >= a for a, b in zip(drawn, drawn[1:])) and drawn[-1] > 500, drawn


def test_cli_animation_and_formats(tmp_path, capsys, monkeypatch):
    from navfw.cli import main
    code = main(["run", "--controller", "p", "--no-save", "--animate", str(tmp_path / "a.gif"),
                 "--animate-max-frames", "10"])
    captured = capsys.readouterr()
    assert code == 0 and (tmp_path / "a.gif").is_file()
    assert "frames (100%)" in captured.err        # the progress, as plain lines (not a TTY)
    code = main(["run", "--no-save", "--animate", str(tmp_path / "a.avi")])
    assert code == 2 and ".gif or .mp4" in capsys.readouterr().err
    monkeypatch.setattr(animation, "ffmpeg_path", lambda: None)
    code = main(["run", "--no-save", "--animate", str(tmp_path / "a.mp4")])
    err = capsys.readouterr().err
    assert code == 2 and "ffmpeg" in err and not (tmp_path / "a.mp4").exists()


@pytest.mark.skipif(animation.ffmpeg_path() is None, reason="ffmpeg is not available")
def test_mp4_when_ffmpeg_is_available(headline, tmp_path):
    info = animate(view_of_result(headline), tmp_path / "run.mp4", AnimationOptions(max_frames=20),
                   progress=False)
    assert info.path.stat().st_size > 1000
    import subprocess
    decoded = subprocess.run([animation.ffmpeg_path(), "-v", "error", "-i", str(info.path), "-f", "null", "-"],
                             capture_output=True, text=True)
    assert decoded.returncode == 0 and not decoded.stderr.strip()


@pytest.mark.slow
def test_plot_command_animates_a_saved_run(headline, tmp_path, capsys):
    from navfw.cli import main
    headline.save(tmp_path / "result.json")
    code = main(["plot", str(tmp_path / "result.json"), "--animate", str(tmp_path / "saved.gif")])
    assert code == 0
    frames = read_frames(tmp_path / "saved.gif")
    assert marker_centre(frames[0]) is not None and len(frames) > 10


def test_rrtstar_tree_grows_in_the_animation(tmp_path):
    from navfw.runner import PluginChoice, RunConfig, run
    result = run(RunConfig(planner=PluginChoice("rrtstar"), seed=1))
    assert result.plan.solved and len(result.plan.drawing.edges) > 0
    info = animate(view_of_result(result), tmp_path / "rrt.gif", AnimationOptions(tree_frames=8),
                   progress=False)
    growing = [f.edges for f in info.frames if not f.path]
    assert growing == sorted(growing) and growing[-1] == len(result.plan.drawing.edges)
    frames = read_frames(tmp_path / "rrt.gif")
    assert not np.array_equal(frames[0], frames[len(growing) - 1])


def test_the_current_plan_follows_the_replans(hw0):
    a, b = np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([[2.0, 2.0], [3.0, 3.0]])
    view = RunView(world=hw0.drawing(), start=(0, 0), goal=(3, 3), plan_path=a,
                   trajectory=np.zeros((20, 4)), replan_paths=[b],
                   replan_log=[{"step": 5, "t": 0.5, "plan": 0}, {"step": 9, "t": 0.9, "plan": None}],
                   waypoint_log=[[0, 1.0, 1.0], [9, 4.0, 4.0], [12, 5.0, 5.0]])
    path, count, index = animation.current_path(view, 4)
    assert path is a and count == 0 and index is None
    path, count, index = animation.current_path(view, 5)
    assert path is b and count == 1 and index == 0
    path, count, index = animation.current_path(view, 10)
    assert path.tolist() == [[4.0, 4.0], [5.0, 5.0]] and count == 2 and index is None
    assert animation.current_waypoint(view, 11) == (4.0, 4.0)


@pytest.mark.slow
def test_each_frame_shows_the_status_of_that_moment_with_axes_in_metres_and_the_robot_named(headline):
    view = view_of_result(headline)
    canvas = animation._Canvas(view, AnimationOptions())
    try:
        frames = animation.schedule(view, AnimationOptions())
        texts = []
        for frame in frames:
            canvas.render(frame)
            texts.append(canvas.status.get_text())
        assert "reached" not in canvas.ax.get_title()            # the title names the run only
        assert all("reached" not in t for t in texts[:-1]), texts[:3]
        assert "driving" in texts[0] and texts[-1].endswith("replans 1") and " reached " in texts[-1]
        replan_step = int(view.replan_log[0]["step"])
        at_replan = [t for f, t in zip(frames, texts) if f.step == replan_step]
        assert at_replan and "REPLANNING" in at_replan[0]
        assert canvas.ax.get_xlabel() == "x (m)" and canvas.ax.get_ylabel() == "y (m)"
        legend = [t.get_text() for t in canvas.ax.get_legend().get_texts()]
        assert "robot" in legend and "robot heading" in legend
        # framed as plot.png: the drive uses a small part of hw0, so the frame is zoomed on it
        assert canvas.limits.zoomed and canvas.ax.get_xlim() == pytest.approx(
            (canvas.limits.xmin, canvas.limits.xmax))
    finally:
        canvas.close()


def test_view_whole_animates_the_whole_world(headline):
    view = view_of_result(headline)
    canvas = animation._Canvas(view, AnimationOptions(view="whole"))
    try:
        assert not canvas.limits.zoomed and canvas.ax.get_ylim() == pytest.approx((-6.0, 6.0))
    finally:
        canvas.close()
