"""Oriented queries end to end: --start/--goal with headings, result schema 2, old results,
scene cases and plots with footprints."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from navfw.commands.common import parse_pose
from navfw.errors import BadInput
from navfw.runner import PluginChoice, RunConfig, build, run_pipeline
from tests.cli_helpers import ROOT, navfw

SCENES = ROOT / "examples" / "scenes"


def test_parse_pose_wraps_and_leaves_a_missing_heading_free():
    assert parse_pose("1,2", "--start").theta is None
    assert parse_pose("1,2,3.1416", "--goal").theta == pytest.approx(3.1416 - 2 * math.pi)
    assert parse_pose(" 1, 2, -7", "--goal").theta == pytest.approx(-7 + 2 * math.pi)
    for bad in ("1,2,nan", "1,2,inf", "1,2,3,4", "1", "a,b,c"):
        with pytest.raises(BadInput, match="--start"):
            parse_pose(bad, "--start")


@pytest.mark.parametrize("pose", ["2.45,-3.55,nan", "2.45,-3.55,-inf", "2.45,-3.55,1,2"])
def test_non_finite_or_malformed_heading_is_one_line_exit_2(pose, tmp_path):
    proc = navfw("run", "--start", pose, "--goal", "0.95,-1.55", "--out", str(tmp_path / "o"))
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "--start" in proc.stderr
    assert not (tmp_path / "o" / "result.json").exists()


@pytest.mark.slow
def test_start_heading_sets_the_robot_and_the_goal_heading_is_measured(tmp_path):
    out = tmp_path / "run"
    proc = navfw("run", "--start", "2.45,-3.55,3.1416", "--goal", "0.95,-1.55,1.5708",
                 "--controller", "p", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    data = json.loads((out / "result.json").read_text())
    assert data["schema_version"] == 2
    assert data["inputs"]["start"][2] == pytest.approx(3.1416 - 2 * math.pi)   # wrapped on input
    assert data["inputs"]["goal"][2] == pytest.approx(1.5708)
    assert data["trajectory"][0][3] == pytest.approx(3.1416 - 2 * math.pi)      # starts facing it
    final = data["trajectory"][-1][3]
    assert data["final_heading"] == pytest.approx(final)
    expected = abs((final - 1.5708 + math.pi) % (2 * math.pi) - math.pi)
    assert data["heading_error"] == pytest.approx(expected)
    assert set(data["tracking_error"]) == {"mean", "max"}
    assert "heading" in proc.stdout and "tracking" in proc.stdout
    replay = navfw("run", "--replay", str(out / "result.json"))
    assert replay.returncode == 0, replay.stdout + replay.stderr


def test_a_free_goal_heading_has_no_heading_error():
    config = RunConfig(world=PluginChoice("hw0"), planner=PluginChoice("astar"),
                       controller=PluginChoice("p"), case="fine-b")
    pipeline = build(config)
    assert pipeline.start.theta == pytest.approx(-math.pi / 2)     # hw0: the seed's heading
    assert pipeline.goal.theta is None
    result = run_pipeline(pipeline)
    assert result.status == "reached"
    assert result.heading_error is None and result.final_heading is not None
    assert result.to_dict()["inputs"]["start"] == [4.95, -0.05, -math.pi / 2]


def test_every_hw0_case_starts_at_minus_half_pi():
    from navfw import registry

    for name, case in registry.load("world", "hw0").cases.items():
        assert case.start.theta == pytest.approx(-math.pi / 2), name


@pytest.mark.slow
def test_schema_1_result_still_replays_and_plots(tmp_path):
    out = tmp_path / "run"
    assert navfw("run", "--case", "fine-a", "--controller", "p", "--out", str(out)).returncode == 0
    data = json.loads((out / "result.json").read_text())
    # what navfw 0.1 wrote: schema 1, points without headings, no heading fields
    data["schema_version"] = 1
    data["inputs"]["start"] = data["inputs"]["start"][:2]
    data["inputs"]["goal"] = data["inputs"]["goal"][:2]
    for key in ("final_heading", "heading_error", "tracking_error"):
        data.pop(key)
    old = tmp_path / "old.json"
    old.write_text(json.dumps(data))
    replay = navfw("run", "--replay", str(old))
    assert replay.returncode == 0, replay.stdout + replay.stderr
    assert "matched" in replay.stdout
    plot = navfw("plot", str(old), "--out", str(tmp_path / "old.png"))
    assert plot.returncode == 0, plot.stderr
    assert (tmp_path / "old.png").stat().st_size > 10_000


def test_se2_plan_rows_keep_their_headings_in_result_and_replay_checks():
    from navfw.replay import compare
    from navfw.results import RunResult
    from navfw.types import Plan, PlanStatus

    s = np.linspace(0.0, 1.0, 5)
    path = np.column_stack([np.sin(s), 1 - np.cos(s), s])
    result = RunResult(inputs={}, plan=Plan(PlanStatus.SOLVED, path, cost=1.0))
    d = result.to_dict()
    assert d["plan"]["path"][2] == pytest.approx(list(path[2]))
    assert d["plan"]["length"] == pytest.approx(float(np.sum(np.hypot(*np.diff(path[:, :2], axis=0).T))))
    same = {c.what: c.ok for c in compare(d, result)}
    assert same["plan path"]
    changed = json.loads(json.dumps(d))
    changed["plan"]["path"][2][2] += 0.1                           # only a heading differs
    assert not {c.what: c.ok for c in compare(changed, result)}["plan path"]


@pytest.mark.parametrize("scene,case", [("parking", "park"), ("uturn", "uturn")])
def test_example_scenes_load_with_the_scene_world_and_their_cases_are_free(scene, case):
    from navfw import registry

    world = registry.create("world", "scene", file=str(SCENES / f"{scene}.toml"))
    found = world.cases[case]
    assert found.start.theta is not None and found.goal.theta is not None
    for pose in (found.start, found.goal):
        assert world.is_free(pose.point, 0.1), (scene, pose)
    config = RunConfig(world=PluginChoice("scene", {"file": str(SCENES / f"{scene}.toml")}),
                       planner=PluginChoice("astar"), case=case)
    result = run_pipeline(build(config))
    assert result.status == "planned"


def test_scene_case_tables_are_validated(tmp_path):
    from navfw.scene.scenefile import load_scene

    bad = tmp_path / "bad.toml"
    bad.write_text('bounds = [0, 1, 0, 1]\n[[case]]\nname = "a"; start = [0.1, 0.1, 0]; goal = [0.5]\n')
    with pytest.raises(BadInput, match=r"\[\[case\]\] #1: field 'goal'"):
        load_scene(bad)
    proc = navfw("run", "--world", "scene", "--set", f"world.file={SCENES / 'parking.toml'}",
                 "--case", "parc", "--no-save")
    assert proc.returncode == 2 and "park" in proc.stderr


def test_plot_draws_footprints_and_the_goal_arrow(tmp_path):
    from navfw.viz.plotting import plot_run

    config = RunConfig(world=PluginChoice("scene", {"file": str(SCENES / "parking.toml")}),
                       planner=PluginChoice("astar"), robot=PluginChoice("unicycle", {"radius": 0.1}),
                       controller=PluginChoice("pure-pursuit"), case="park", mode="follow")
    p = build(config)
    result = run_pipeline(p)
    from navfw.viz.poses import footprint_of_robot
    fig = plot_run(p.world.drawing(), result.plan, p.start, p.goal, trajectory=result.trajectory,
                   robot_footprint=footprint_of_robot(p.robot))
    ax = fig.axes[0]
    labels = [c.get_label() for c in ax.collections]
    assert "footprint along the plan" in labels and "footprint along the drive" in labels
    plan_outlines = ax.collections[labels.index("footprint along the plan")].get_segments()
    # 10 outlines of the 0.1 m disc (radius 0.1 around each pose) plus 10 heading ticks
    assert len(plan_outlines) == 20
    ring = plan_outlines[0]
    centre = ring[:-1].mean(axis=0)
    assert np.hypot(*(ring - centre).T) == pytest.approx(np.full(len(ring), 0.1), rel=1e-6)
    arrows = [t for t in ax.texts if getattr(t, "arrow_patch", None) is not None]
    assert len(arrows) == 1                                         # the goal heading
    x0, y0 = arrows[0].xyann
    x1, y1 = arrows[0].xy
    assert math.atan2(y1 - y0, x1 - x0) == pytest.approx(p.goal.theta, abs=1e-9)


def test_controllers_get_se2_plans_as_points_plus_poses_and_the_goal_heading():
    from navfw.runner import _target
    from navfw.pose import Pose

    rest = np.array([[1.0, 2.0, 0.5], [2.0, 2.5, 0.7]])
    t = _target((1.0, 2.0, 0.5), rest, False, Pose(3.0, 3.0, 1.0))
    assert t.path.shape == (2, 2) and t.poses is rest and t.heading == 0.5
    final = _target(Pose(3.0, 3.0, 1.0), None, True, Pose(3.0, 3.0, 1.0))
    assert final.point == (3.0, 3.0) and final.heading == 1.0 and final.poses is None
    plain = _target((1.0, 2.0), rest[:, :2], False, Pose(3.0, 3.0))
    assert plain.poses is None and plain.heading is None and plain.path.shape == (2, 2)
