"""Particle filter: fine-case goals reached on the estimate, error bound, resampling, likelihood."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import navfw
from navfw import errors
from navfw.noise import Noise
from navfw.runner import PluginChoice, RunConfig, run
from navfw.grid import Bounds
from navfw.types import Command, RobotState

#: The documented bound (docs/robots-controllers.md): mean position error of the particle filter on hw0's fine cases
#: with robot noise 0.1 and range noise 0.1 m.
MEAN_ERROR_BOUND = 0.03


def pf_run(case, controller="pure-pursuit", robot="unicycle", seed=0, **est):
    return run(RunConfig(case=case, seed=seed, robot=PluginChoice(robot, {"noise": 0.1}),
                         controller=PluginChoice(controller),
                         estimator=PluginChoice("particle-filter", {"range_noise": 0.1, **est})))


@pytest.mark.parametrize("case", ["fine-a", "fine-b", "fine-c"])
def test_fine_cases_reached_on_the_estimate(case, tmp_path):
    result = pf_run(case)
    assert result.status == "reached", result.message
    err = result.estimation_error
    assert err["mean"] < MEAN_ERROR_BOUND and err["max"] < 0.1
    true_xy, est_xy = result.trajectory[:, 1:3], result.estimates[:, 1:3]
    assert len(true_xy) == len(est_xy) and not np.allclose(true_xy, est_xy)
    assert err["mean"] == pytest.approx(np.hypot(*(true_xy - est_xy).T).mean())
    # The controller acted on the estimate: the estimate, not the truth, ended on the goal.
    assert math.dist(est_xy[-1], result.inputs["goal"]) <= 0.005
    assert result.goal_error <= 0.005 + err["final"] + 1e-9
    assert result.snapshots and result.snapshots[0][1].shape == (300, 2)
    result.save(tmp_path / "result.json")
    saved = json.loads((tmp_path / "result.json").read_text())
    assert saved["estimation_error"]["mean"] == pytest.approx(err["mean"])
    assert len(saved["snapshots"]) == len(result.snapshots)


def test_measurements_beat_dead_reckoning():
    with_sensor = [pf_run("fine-c", "pid", seed=s).estimation_error["mean"] for s in (0, 1)]
    blind = [pf_run("fine-c", "pid", seed=s, max_range=0.0).estimation_error["mean"] for s in (0, 1)]
    assert np.mean(with_sensor) < 0.6 * np.mean(blind)


@pytest.mark.parametrize("robot", ["diffdrive", "bicycle"])
def test_other_robots_with_the_filter(robot):
    result = pf_run("fine-b", robot=robot)
    assert result.status == "reached", result.message
    assert result.estimation_error["mean"] < MEAN_ERROR_BOUND


def make_filter(n=1000, **params):
    pf = navfw.create("estimator", "particle-filter", particles=n, **params)
    world = navfw.create("world", "hw0")
    robot = navfw.create("robot", "unicycle")
    pf.reset(world, robot, RobotState(1.0, 1.0, 0.0), Noise(np.random.default_rng(0)))
    return pf


def test_low_variance_resampling_copies_floor_or_ceil_of_n_w():
    pf = make_filter(n=100)
    pf.states["x"] = np.arange(100, dtype=float)
    w = np.random.default_rng(1).dirichlet(np.ones(100) * 0.3)
    pf.weights = w.copy()
    pf.resample()
    counts = np.bincount(pf.states["x"].astype(int), minlength=100)
    assert counts.sum() == 100
    assert np.all(counts >= np.floor(100 * w) - 1e-9) and np.all(counts <= np.ceil(100 * w) + 1e-9)
    assert np.allclose(pf.weights, 0.01)


def test_weights_are_the_gaussian_likelihood():
    pf = make_filter(n=3, range_noise=0.2, bearing_noise=0.1)
    pf.landmarks = np.array([[3.0, 1.0]])
    pf.states.update(x=np.array([1.0, 1.2, 0.8]), y=np.array([1.0, 1.0, 1.1]), theta=np.zeros(3))
    pf.weights = np.full(3, 1 / 3)
    pf.weigh(np.array([2.0]), np.array([0.0]), np.array([0]))
    expect = []
    for x, y in ((1.0, 1.0), (1.2, 1.0), (0.8, 1.1)):
        r = math.hypot(3 - x, 1 - y)
        b = math.atan2(1 - y, 3 - x)
        expect.append(math.exp(-0.5 * ((r - 2.0) / 0.2) ** 2 - 0.5 * (b / 0.1) ** 2))
    assert pf.weights == pytest.approx(np.array(expect) / sum(expect))


def test_prediction_uses_the_robot_model():
    """With no measurements the cloud's mean follows the robot's own (noisy) motion model."""
    pf = make_filter(n=4000, init_spread=0.0, max_range=0.0)
    robot = pf.robot
    for _ in range(30):
        pf.update(RobotState(0, 0, 0), Command(0.3, 0.5), None)
    state = RobotState(1.0, 1.0, 0.0)
    for _ in range(30):
        state = robot.step(state, Command(0.3, 0.5), _NoNoise())
    est = pf.estimate()
    assert (est.x, est.y) == pytest.approx((state.x, state.y), abs=0.01)
    assert np.std(pf.states["x"]) > 0.001  # the robot's noise spread the particles


class _NoNoise(Noise):
    def __init__(self):
        pass

    def normal(self, std=1.0):
        return 0.0


def test_robot_without_batch_step_falls_back_to_step():
    from navfw.robots.unicycle import Unicycle

    class Plain(Unicycle):
        def step_batch(self, states, command, normals):
            raise NotImplementedError

    pf = navfw.create("estimator", "particle-filter", particles=50)
    pf.reset(navfw.create("world", "hw0"), Plain(), RobotState(1.0, 1.0, 0.0),
             Noise(np.random.default_rng(0)))
    est = pf.update(RobotState(1.0, 1.0, 0.0), Command(0.2, 0.0), None)
    assert not pf._batch and math.isfinite(est.x) and pf.states["x"].shape == (50,)


def test_world_without_landmarks_is_bad_input():
    class Bare(navfw.World):
        """A world with the two required queries only: it has no landmarks."""

        @property
        def bounds(self):
            return Bounds(0.0, 10.0, 0.0, 10.0)

        def collision(self, pose, footprint=None):
            return None

    pf = navfw.create("estimator", "particle-filter")
    with pytest.raises(errors.BadInput, match="landmarks"):
        pf.reset(Bare(), navfw.create("robot", "unicycle"), RobotState(0, 0, 0),
                 Noise(np.random.default_rng(0)))


def test_displaced_robot_is_relocalised_by_sensor_resetting():
    """The homework's perturbation moves the robot 1.2 m: the filter must find it again."""
    def kidnapped(**est):
        return run(RunConfig(case="fine-a", controller=PluginChoice("p"), perturb=navfw.Perturb(15, 0.0, -1.2),
                             estimator=PluginChoice("particle-filter", est)))

    result = kidnapped()
    assert result.status == "reached", result.message
    assert result.goal_error < 0.05 and result.estimation_error["final"] < 0.05
    assert result.pipeline.estimator.resets >= 1
    lost = kidnapped(reset_threshold=0.0)
    assert lost.goal_error > 1.0  # without resetting it believes it never moved


def test_snapshots_are_thinned_on_long_runs():
    from navfw import runner

    result = run(RunConfig(case="fine-c", controller=PluginChoice("p"), snapshot_every=0.1,
                           estimator=PluginChoice("particle-filter", {"particles": 20})))
    times = [t for t, _ in result.snapshots]
    assert 50 <= len(times) <= runner.MAX_SNAPSHOTS + 1
    assert times[0] == 0.0 and times[-1] > 0.8 * result.sim_time
    gaps = np.diff(times)
    assert np.all(gaps > 0) and np.ptp(gaps[:-1]) < 0.2 + 1e-6  # evenly spaced after thinning
