"""Particle filter localisation from range-bearing measurements to the world's landmarks.

Prediction runs the robot's own motion model with its own noise on every particle
(`Robot.step_batch`, the vectorised form of `Robot.step`, or `step` per particle for robots
without one). Each update the robot measures range and bearing to every landmark within
`max_range` of its true pose, with Gaussian noise; particles are weighted by the likelihood of
those measurements and resampled with low-variance (systematic) resampling when the effective
sample size drops below a fraction of N. When even the best particle explains the measurements
badly (the robot was displaced, e.g. by --perturb), the cloud is redrawn from the measurements
themselves (sensor resetting: a measured landmark, its range and bearing and the cloud's
headings place each new particle). The estimate is the weighted mean pose. All randomness
(measurement noise, motion noise of the particles, resampling) comes from the run's estimator
noise stream.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from navfw import errors
from navfw.angles import wrap_angles
from navfw.interfaces import Estimator, Robot, World
from navfw.noise import Noise
from navfw.params import param
from navfw.types import Command, RobotState

_POSE = ("x", "y", "theta", "v", "w")


@dataclass(frozen=True)
class ParticleFilterParams:
    particles: int = param(300, "number of particles", low=1, high=1_000_000)
    range_noise: float = param(0.1, "std of the range measurement noise in metres", low=1e-6)
    bearing_noise: float = param(0.05, "std of the bearing measurement noise in radians", low=1e-6)
    max_range: float = param(3.0, "sensor range in metres: landmarks farther away are not seen",
                             low=0.0)
    init_spread: float = param(0.02, "std of the initial particle spread around the start, in "
                               "metres and radians", low=0.0)
    resample_threshold: float = param(0.5, "resample when the effective sample size falls below "
                                      "this fraction of the particles (1 = every update)",
                                      low=0.0, high=1.0)
    measure_every: int = param(1, "take measurements every this many steps", low=1)
    reset_threshold: float = param(9.0, "redraw the cloud from the measurements when the best "
                                   "particle's mean squared normalised residual exceeds this "
                                   "(0 = never)", low=0.0)


class ParticleFilter(Estimator):
    """Particle filter: robot motion model for prediction, landmark range-bearing updates, low-variance resampling."""

    Params = ParticleFilterParams

    def reset(self, world: World, robot: Robot, state: RobotState, noise: Noise) -> RobotState:
        landmarks = np.asarray(world.landmarks(), dtype=float).reshape(-1, 2)
        if len(landmarks) == 0:
            raise errors.BadInput(f"{self.label()} needs a world with landmarks; "
                                  f"world {world.name!r} has none")
        p = self.params
        n = p.particles
        self.robot = robot
        self.landmarks = landmarks
        self.rng = noise.generator
        self._stream = Noise(self.rng)  # for robots without step_batch
        self.steps = 0
        self.measurements = 0
        #: How many times the cloud was redrawn from the measurements.
        self.resets = 0
        spread = p.init_spread
        self.states: dict[str, np.ndarray] = {
            "x": state.x + spread * self.rng.standard_normal(n),
            "y": state.y + spread * self.rng.standard_normal(n),
            "theta": wrap_angles(state.theta + spread * self.rng.standard_normal(n)),
            "v": np.full(n, state.v), "w": np.full(n, state.w),
        }
        for key, value in state.extra.items():
            self.states[key] = np.full(n, float(value))
        self.weights = np.full(n, 1.0 / n)
        self._batch = True
        return self.estimate()

    def update(self, true_state: RobotState, command: Command, noise: Noise) -> RobotState:
        self.predict(command)
        self.steps += 1
        if self.steps % self.params.measure_every == 0:
            ranges, bearings, seen = self.measure(true_state)
            if len(seen):
                misfit = self.weigh(ranges, bearings, seen)
                if self.params.reset_threshold and misfit > self.params.reset_threshold:
                    self.sensor_reset(ranges, bearings, seen)
                    self.weigh(ranges, bearings, seen)
        estimate = self.estimate()
        if self.effective_size() < self.params.resample_threshold * len(self.weights):
            self.resample()
        return estimate

    # ------------------------------------------------------------------------------- steps

    def predict(self, command: Command) -> None:
        """Move every particle with the robot's model and its noise."""
        n = len(self.weights)
        if self._batch:
            normals = self.rng.standard_normal((n, self.robot.noise_dims))
            try:
                self.states = self.robot.step_batch(self.states, command, normals)
                return
            except NotImplementedError:
                self._batch = False
        stream = self._stream
        keys = [k for k in self.states if k not in _POSE]
        moved = [self.robot.step(RobotState(*(float(self.states[k][i]) for k in _POSE),
                                            {k: float(self.states[k][i]) for k in keys}), command, stream)
                 for i in range(n)]
        self.states = {k: np.array([getattr(s, k) for s in moved]) for k in _POSE}
        for k in moved[0].extra:
            self.states[k] = np.array([s.extra[k] for s in moved])

    def measure(self, true_state: RobotState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Noisy (ranges, bearings) to the landmarks within range of `true_state`, and their indices."""
        p = self.params
        dx = self.landmarks[:, 0] - true_state.x
        dy = self.landmarks[:, 1] - true_state.y
        dist = np.hypot(dx, dy)
        seen = np.nonzero(dist <= p.max_range)[0]
        self.measurements += len(seen)
        ranges = dist[seen] + p.range_noise * self.rng.standard_normal(len(seen))
        bearings = wrap_angles(np.arctan2(dy[seen], dx[seen]) - true_state.theta
                         + p.bearing_noise * self.rng.standard_normal(len(seen)))
        return ranges, bearings, seen

    def weigh(self, ranges: np.ndarray, bearings: np.ndarray, seen: np.ndarray) -> float:
        """Multiply the weights by the Gaussian likelihood of the measurements; returns the best
        particle's mean squared normalised residual (about 1 when the cloud holds the pose)."""
        p = self.params
        s = self.states
        dx = self.landmarks[seen, 0][None, :] - s["x"][:, None]
        dy = self.landmarks[seen, 1][None, :] - s["y"][:, None]
        r_err = (np.hypot(dx, dy) - ranges[None, :]) / p.range_noise
        b_err = wrap_angles(np.arctan2(dy, dx) - s["theta"][:, None] - bearings[None, :]) / p.bearing_noise
        chi2 = np.sum(r_err ** 2 + b_err ** 2, axis=1)
        log_w = np.log(np.maximum(self.weights, 1e-300)) - 0.5 * chi2
        log_w -= log_w.max()
        w = np.exp(log_w)
        self.weights = w / w.sum()
        return float(chi2.min()) / (2 * len(seen))

    def sensor_reset(self, ranges: np.ndarray, bearings: np.ndarray, seen: np.ndarray) -> None:
        """Redraw every particle from one measurement: heading from the cloud, position from a
        measured landmark's noisy range and bearing (sensor resetting localisation)."""
        p = self.params
        n = len(self.weights)
        rng = self.rng
        pick = rng.integers(0, n, n)
        self.states = {k: v[pick] for k, v in self.states.items()}
        theta = wrap_angles(self.states["theta"] + p.bearing_noise * rng.standard_normal(n))
        j = rng.integers(0, len(seen), n)
        r = ranges[j] + p.range_noise * rng.standard_normal(n)
        direction = theta + bearings[j] + p.bearing_noise * rng.standard_normal(n)
        self.states["x"] = self.landmarks[seen[j], 0] - r * np.cos(direction)
        self.states["y"] = self.landmarks[seen[j], 1] - r * np.sin(direction)
        self.states["theta"] = theta
        self.weights = np.full(n, 1.0 / n)
        self.resets += 1

    def effective_size(self) -> float:
        """1 / sum(w^2): how many particles effectively carry the weight."""
        return float(1.0 / np.sum(self.weights ** 2))

    def resample(self) -> None:
        """Low-variance resampling: one uniform offset, N evenly spaced pointers into the CDF."""
        n = len(self.weights)
        pointers = (self.rng.uniform(0.0, 1.0 / n) + np.arange(n) / n)
        cdf = np.cumsum(self.weights)
        cdf[-1] = 1.0
        index = np.searchsorted(cdf, pointers, side="right")
        self.states = {k: v[index] for k, v in self.states.items()}
        self.weights = np.full(n, 1.0 / n)

    def estimate(self) -> RobotState:
        """The weighted mean pose (circular mean for the heading)."""
        w, s = self.weights, self.states
        theta = math.atan2(float(w @ np.sin(s["theta"])), float(w @ np.cos(s["theta"])))
        extra = {k: float(w @ v) for k, v in s.items() if k not in _POSE}
        return RobotState(float(w @ s["x"]), float(w @ s["y"]), theta, float(w @ s["v"]),
                          float(w @ s["w"]), extra)

    def snapshot(self) -> np.ndarray | None:
        return np.column_stack([self.states["x"], self.states["y"]])
