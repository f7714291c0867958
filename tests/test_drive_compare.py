"""`navfw compare --kinematic` and kinematic bench records: problems, fields, report table."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from navfw import registry
from navfw.bench import config, kinematic_problems, kinematics
from tests.cli_helpers import ROOT, navfw


def test_hw0_goal_headings_face_from_start_to_goal_rounded_to_45_degrees():
    worlds = {w["label"]: w for w in kinematic_problems.hw0_worlds()}
    assert set(worlds) == {"hw0-coarse", "hw0-fine"}
    assert worlds["hw0-coarse"]["params"] == registry.load("world", "hw0").cases["coarse-a"].world_params
    goals = {q["name"]: q["goal"][2] for w in worlds.values() for q in w["queries"]}
    assert goals == pytest.approx({"coarse-a": math.pi / 2, "coarse-b": -math.pi / 2,
                                   "coarse-c": -math.pi / 2, "fine-a": 3 * math.pi / 4,
                                   "fine-b": -math.pi, "fine-c": math.pi / 4})
    starts = [q["start"][2] for w in worlds.values() for q in w["queries"]]
    assert starts == pytest.approx([-math.pi / 2] * 6)


@pytest.mark.parametrize("name,robot", [("kinematic.toml", "bicycle"),
                                        ("kinematic-unicycle.toml", "unicycle")])
def test_the_example_experiments_hold_the_same_problems_as_compare_kinematic(name, robot):
    shipped = config.load(ROOT / "examples" / name)
    built = config.parse({"name": "x", "worlds": kinematic_problems.worlds(),
                          "planners": [{"name": "astar"}]}, source="test")
    assert shipped.worlds == built.worlds
    assert shipped.robot["name"] == robot and shipped.mode == "follow"


@pytest.mark.slow
def test_compare_kinematic_records_and_report(tmp_path):
    out = tmp_path / "cmp"
    proc = navfw("compare", "--kinematic", "--robot", "bicycle", "--planners", "astar", "--seeds", "1",
                 "--drive", "pure-pursuit", "--out", str(out), timeout=600)
    assert proc.returncode in (0, 1), proc.stderr
    records = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    assert {(r["world"], r["query"]) for r in records} == {
        ("hw0-coarse", "coarse-a"), ("hw0-coarse", "coarse-b"), ("hw0-coarse", "coarse-c"),
        ("hw0-fine", "fine-a"), ("hw0-fine", "fine-b"), ("hw0-fine", "fine-c"),
        ("parking", "park"), ("uturn", "uturn")}
    for r in records:
        assert r["turning_radius"] == pytest.approx(0.2 / math.tan(0.6))
        assert len(r["start"]) == 3 and len(r["goal"]) == 3
        path = np.asarray(r["path"])
        # grid A* returns polylines: every corner is a kink no car can follow exactly
        assert r["se2_path"] is False
        assert r["respects_turning_radius"] is (kinematics.max_curvature(path) == 0.0)
        assert r["direction_changes"] == 0 and r["plan_heading_error"] is None
        assert r["final_heading_error"] == pytest.approx(
            kinematics.heading_error(r["final_heading"], r["goal"][2]))
        assert r["tracking_error_mean"] is not None and r["goal_error"] is not None
    assert "kinematics (medians" in proc.stdout
    summary = json.loads((out / "report" / "summary.json").read_text())
    group = next(g for g in summary["groups"] if g["world"] == "hw0-fine")
    assert group["kinematics"]["respects_rate"] == 0.0
    assert group["kinematics"]["reached_rate"] is not None


def test_compare_kinematic_bad_input_is_one_line():
    proc = navfw("compare", "--kinematic", "--robot", "bicycl")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    proc = navfw("compare", "--robot", "bicycle")
    assert proc.returncode == 2 and "--kinematic" in proc.stderr
    for sets, needle in ((["--set", "planner.range=1"], "robot. and controller."),
                         (["--set", "controller.lookahead_time=1"], "--drive"),
                         (["--set", "robot.reverse=maybe"], "'maybe' is not a valid bool")):
        proc = navfw("compare", "--kinematic", "--robot", "bicycle", *sets, "--out", "never")
        assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and needle in proc.stderr, sets
        assert not (ROOT / "never").exists()


@pytest.mark.slow
def test_compare_kinematic_hands_robot_and_controller_parameters_to_the_runs(tmp_path):
    out = tmp_path / "cmp"
    proc = navfw("compare", "--kinematic", "--robot", "bicycle", "--set", "robot.reverse=true",
                 "--drive", "pose-pursuit", "--set", "controller.goal_heading_tolerance=0.2",
                 "--planners", "hybrid-astar", "--seeds", "1", "--out", str(out), timeout=600)
    assert proc.returncode in (0, 1), proc.stderr
    exp = json.loads((out / "experiment.json").read_text())["config"]
    assert exp["robot"] == {"name": "bicycle", "params": {"reverse": "true"}}
    assert exp["controller"]["params"] == {"goal_heading_tolerance": "0.2"}
    records = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    # a bicycle that may reverse gets Reeds-Shepp plans (space=auto): fine-b needs a cusp
    fine_b = next(r for r in records if r["query"] == "fine-b")
    assert fine_b["solved"] and fine_b["direction_changes"] >= 1


def test_planners_with_a_turning_radius_parameter_get_the_robots():
    from navfw.bench.tasks import with_turning_radius

    bicycle = {"name": "bicycle", "params": {}}
    r_min = 0.2 / math.tan(0.6)
    given = with_turning_radius({"turning_radius": 0.0, "x": 1}, {"turning_radius", "x"}, bicycle)
    assert given == {"turning_radius": pytest.approx(r_min), "x": 1}
    assert with_turning_radius({"turning_radius": 0.5}, {"turning_radius"}, bicycle) == {"turning_radius": 0.5}
    assert with_turning_radius({"x": 1}, {"x"}, bicycle) == {"x": 1}                  # no such parameter
    assert with_turning_radius({"turning_radius": 0.0}, {"turning_radius"},
                               {"name": "unicycle", "params": {}}) == {"turning_radius": 0.0}
    assert with_turning_radius({"turning_radius": 0.0}, {"turning_radius"}, None) == {"turning_radius": 0.0}


def test_the_runner_gives_a_kinematic_planner_the_robots_turning_radius():
    from navfw.runner import PluginChoice, RunConfig, build

    pipeline = build(RunConfig(world=PluginChoice("hw0"), planner=PluginChoice("hybrid-astar"),
                               robot=PluginChoice("bicycle"), case="fine-a"))
    assert pipeline.planner.params.turning_radius == pytest.approx(0.2 / math.tan(0.6))
    assert pipeline.inputs()["planner"]["params"]["turning_radius"] == pytest.approx(0.2 / math.tan(0.6))
    ompl = build(RunConfig(world=PluginChoice("hw0"), planner=PluginChoice("rrtconnect", {"space": "dubins"}),
                           robot=PluginChoice("bicycle"), case="fine-a")).planner
    assert ompl.params.turning_radius == pytest.approx(0.2 / math.tan(0.6))
    assert ompl.robot is not None                                   # use_robot still bound
    kept = build(RunConfig(world=PluginChoice("hw0"),
                           planner=PluginChoice("hybrid-astar", {"turning_radius": 0.5}),
                           robot=PluginChoice("bicycle"), case="fine-a")).planner
    assert kept.params.turning_radius == 0.5


@pytest.mark.parametrize("robot, curved", [("unicycle", False), ("bicycle", True)])
def test_compare_kinematic_skips_curve_planners_for_a_robot_that_turns_on_the_spot(
        robot, curved, monkeypatch, capsys):
    import navfw.commands.bench as bench_command
    from navfw.cli import make_parser
    from navfw.commands import compare

    ran = {}
    monkeypatch.setattr(bench_command, "execute",
                        lambda exp, args, out: ran.setdefault("labels", [p.label for p in exp.planners]) and 0)
    args, _ = make_parser().parse_known_args(["compare", "--kinematic", "--robot", robot])
    compare._kinematic(args)
    said = capsys.readouterr().out
    curve_planners = ("hybrid-astar", "lattice", "rrtconnect-dubins", "rrtconnect-reeds-shepp",
                      "bitstar-reeds-shepp")
    for label in curve_planners:
        assert (label in ran["labels"]) is curved
        assert (f"{label} (" in said and "'unicycle' turns on the spot" in said) is not curved
    assert "astar" in ran["labels"] and "control-rrt" in ran["labels"]


def test_a_curve_planner_asked_for_with_a_robot_that_turns_on_the_spot_is_refused_up_front():
    from navfw.cli import make_parser
    from navfw.commands import compare
    from navfw.errors import BadInput

    args, _ = make_parser().parse_known_args(["compare", "--kinematic", "--robot", "unicycle",
                                              "--planners", "astar,hybrid-astar"])
    with pytest.raises(BadInput, match=r"^hybrid-astar: the robot 'unicycle' turns on the spot"):
        compare._kinematic(args)


@pytest.mark.parametrize("name, params", [("hybrid-astar", {}), ("lattice", {}),
                                          ("rrtconnect", {"space": "dubins"}),
                                          ("rrtconnect", {"space": "reeds-shepp"})])
def test_cannot_plan_for_says_why_a_curve_planner_has_no_turning_radius(name, params):
    from navfw import registry
    from navfw.params import as_dict, build

    cls = registry.load("planner", name)
    planner = cls(**as_dict(build(cls.Params, params, owner=name)))
    spinner, car = registry.load("robot", "unicycle")(), registry.load("robot", "bicycle")()
    assert "turns on the spot" in planner.cannot_plan_for(spinner)
    assert planner.cannot_plan_for(car) is None
    given = cls(**as_dict(build(cls.Params, {**params, "turning_radius": 0.7}, owner=name)))
    assert given.cannot_plan_for(spinner) is None            # the parameter gives the radius
    straight = registry.load("planner", "astar")()
    assert straight.cannot_plan_for(spinner) is None         # the default: any robot
