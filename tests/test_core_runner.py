"""The runner: interleaved runs reach the goal, perturbations force replans, runs are bounded."""

from __future__ import annotations

import json

import numpy as np
import pytest

import navfw
from navfw.runner import Perturb, PluginChoice, RunConfig, run

ONLINE = PluginChoice("astar-online")
P = PluginChoice("p")


@pytest.mark.parametrize("case", ["fine-a", "fine-b", "fine-c"])
@pytest.mark.parametrize("seed", [0, 1])
def test_interleaved_runs_reach_the_fine_goals_with_noise(case, seed):
    result = run(RunConfig(planner=ONLINE, controller=P, case=case, seed=seed))
    assert result.status == "reached", result.message
    assert result.goal_error <= 0.005
    assert result.inputs["robot"]["params"]["noise"] == 0.1


@pytest.mark.parametrize("case", ["coarse-a", "coarse-b", "coarse-c"])
def test_coarse_cases_reach_the_goal_with_their_threshold(case):
    result = run(RunConfig(planner=ONLINE, controller=P, case=case))
    assert result.status == "reached", result.message
    assert result.inputs["goal_threshold"] == 0.08 and result.goal_error <= 0.08


def test_homework_gains_still_work():
    result = run(RunConfig(planner=ONLINE, controller=PluginChoice("p", {"pv": 0.02, "pw": 0.6}), case="fine-b"))
    assert result.status == "reached"
    assert result.steps > 10 * run(RunConfig(planner=ONLINE, controller=P, case="fine-b")).steps


@pytest.mark.parametrize("planner", ["astar-online", "astar"])
def test_perturbed_run_replans_from_where_the_robot_is_and_still_arrives(planner):
    result = run(RunConfig(planner=PluginChoice(planner), controller=P, case="fine-b",
                           perturb=Perturb(15, 0.0, -1.2)))
    assert result.status == "reached", result.message
    assert result.replans >= 1
    event = [e for e in result.events if e["kind"] == "perturb"]
    assert len(event) == 1
    # The trajectory jumps by the perturbation once.
    jumps = np.hypot(*np.diff(result.trajectory[:, 1:3], axis=0).T)
    assert np.isclose(jumps.max(), 1.2, atol=0.05)


def test_follow_mode_drives_the_offline_plan():
    result = run(RunConfig(planner=PluginChoice("astar"), controller=P, mode="follow", case="fine-c"))
    assert result.status == "reached" and result.waypoints_reached == len(result.plan.path) - 1


def test_same_seed_same_run_and_result_dict_round_trips():
    cfg = RunConfig(planner=ONLINE, controller=P, case="fine-a", seed=11)
    a, b = run(cfg), run(cfg)
    assert np.array_equal(a.trajectory, b.trajectory)
    assert not np.array_equal(a.trajectory, run(RunConfig(planner=ONLINE, controller=P, case="fine-a", seed=12)).trajectory)
    d = a.to_dict()
    assert json.loads(json.dumps(d)) == d
    for key in ("schema_version", "navfw_version", "inputs", "status", "plan", "replans", "trajectory", "goal_error"):
        assert key in d
    assert set(d["plan"]) >= {"path", "cost", "expanded", "time_s"}
    assert d["inputs"]["world"]["name"] == "hw0"
    assert d["inputs"]["world"]["params"].items() >= {"cell_size": 0.1, "inflation": 0.3,
                                                      "inflation_shape": "square", "landmark_radius": 0.1}.items()


def test_a_robot_that_never_converges_ends_stuck_not_hanging():
    # A zero angular gain can never turn towards a waypoint behind it.
    result = run(RunConfig(planner=PluginChoice("astar"), controller=PluginChoice("p", {"pw": 0.0}),
                           case="fine-a", stall_time=20.0, max_time=300.0))
    assert result.status in ("stuck", "collision")
    assert result.sim_time <= 300.0 + 1e-9


def test_driving_into_an_obstacle_is_a_collision_with_time_and_obstacle():
    # Teleporting the robot into a landmark is detected as a collision.
    result = run(RunConfig(planner=PluginChoice("astar"), controller=P, case="fine-a",
                           perturb=Perturb(1, 1.776 - 2.45, -2.444 + 3.45)))
    assert result.status == "collision"
    assert "landmark 7" in result.collision["obstacle"]


def test_plan_mode_and_invalid_endpoints():
    assert run(RunConfig(case="fine-a")).status == "planned"
    bad = run(RunConfig(start=(1.78, -2.44), goal=(0.95, -1.55)))
    assert bad.status == "invalid_start" and "landmark 7" in bad.message
    assert run(RunConfig(start=(2.45, -3.55), goal=(9.0, 0.0))).status == "invalid_goal"


def test_bad_configuration_is_reported_before_any_work():
    with pytest.raises(navfw.errors.UnknownCase, match="fine-a"):
        run(RunConfig(case="fine-z"))
    with pytest.raises(navfw.errors.ParameterError, match="heuristic"):
        run(RunConfig(planner=PluginChoice("astar", {"heuristik": "zero"})))
    with pytest.raises(navfw.errors.BadInput):
        run(RunConfig(case="fine-a", start=(0, 0), goal=(1, 1)))
    # Seeds feed numpy's SeedSequence, which refuses negatives: one clear BadInput, not a crash.
    with pytest.raises(navfw.errors.BadInput, match="seed"):
        run(RunConfig(case="fine-a", controller=P, seed=-1))


def test_displaced_into_the_inflation_zone_is_a_failed_run_not_bad_input():
    # After the first waypoint (2.45, -3.45) the robot is pushed to 0.25 m right of landmark 7:
    # inside the planning inflation (so no replan can start there) but clear of the post.
    result = run(RunConfig(planner=PluginChoice("astar"), controller=P, case="fine-a",
                           perturb=Perturb(1, 1.776 + 0.25 - 2.45, -2.444 + 3.45)))
    assert result.status == "no_path", result.message
    assert "cannot replan from the robot's position" in result.message
    assert result.exit_code == 1


def test_a_grid_session_starting_on_the_far_bounds_does_not_replan():
    # (10, 10) lies on the closed bounds; its cell is the last one, where the plan starts.
    from tests._grid_oracle import ArrayWorld

    world = ArrayWorld(np.zeros((10, 10), dtype=bool))
    problem = navfw.types.Problem(world, (10.0, 10.0), (0.5, 0.5), 0.0, 0)
    planner = navfw.create("planner", "astar")
    session = planner.session(problem, planner.plan_problem(problem))
    assert session.next_waypoint((10.0, 10.0)) == (8.5, 8.5)
    assert session.replans == 0
