"""Robot, controller and estimator checks: finite states and commands, steps that do not touch
their input, `step_batch` equal to `step` per state, bounded commands, reproducible runs."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navfw.footprint import Disc, Polygon
from navfw.interfaces import Robot
from navfw.noise import Noise
from navfw.testing.runner import Checks, fmt, require
from navfw.testing.worlds import kit_world
from navfw.types import Command, RobotState, Target

_POSE = ("x", "y", "theta", "v", "w")
#: Commands whose magnitude exceeds this (m/s, rad/s) on 10 m targets count as unbounded.
COMMAND_LIMIT = 1000.0


class ReplayNoise(Noise):
    """A Noise returning given standard normals in order, to replay step_batch's draws."""

    def __init__(self, normals: np.ndarray) -> None:
        super().__init__(np.random.default_rng(0))
        self.values = [float(v) for v in normals]

    def normal(self, std: float = 1.0) -> float:
        if not self.values:
            raise AssertionError("step drew more standard normals than the robot's noise_dims")
        value = self.values.pop(0)
        return std * value if std else 0.0


def _seeded(seed: int) -> Noise:
    return Noise(np.random.default_rng(seed))


def _finite_state(state: Any, what: str) -> None:
    require(isinstance(state, RobotState), f"{what} is {type(state).__name__}, not a RobotState")
    values = [state.x, state.y, state.theta, state.v, state.w, *state.extra.values()]
    require(all(isinstance(v, (int, float)) and math.isfinite(v) for v in values),
            f"{what} has non-finite values: {state}")


def _commands(rng: np.random.Generator, n: int) -> list[Command]:
    return [Command(float(rng.uniform(-0.5, 0.5)), float(rng.uniform(-2.0, 2.0))) for _ in range(n)]


def _drive(robot: Any, seed: int, steps: int = 40) -> list[RobotState]:
    rng = np.random.default_rng(seed)
    state = robot.initial_state((float(rng.uniform(1, 9)), float(rng.uniform(1, 9))))
    noise, states = _seeded(seed), [state]
    for command in _commands(rng, steps):
        state = robot.step(state, command, noise)
        states.append(state)
    return states


# --------------------------------------------------------------------------------- robots

def check_robot(checks: Checks, robot: Any) -> None:
    def properties() -> None:
        for name in ("radius", "dt", "turning_radius"):
            value = getattr(robot, name)
            require(isinstance(value, (int, float)) and math.isfinite(value) and value >= 0,
                    f"{name} is {value!r}, expected a finite number >= 0")
        require(robot.dt > 0, "dt must be > 0")
        footprint = robot.footprint
        require(isinstance(footprint, (Disc, Polygon)), f"footprint is {footprint!r}, not a Disc or Polygon")
        require(math.isfinite(footprint.bounding_radius), f"footprint {footprint.describe()} is unbounded")
        require(isinstance(robot.noise_dims, int) and robot.noise_dims >= 0,
                f"noise_dims is {robot.noise_dims!r}, expected an int >= 0")

    checks.run("radius, dt, turning radius, footprint and noise_dims are sane", properties, "robot-properties")

    def initial() -> None:
        state = robot.initial_state((1.0, 2.0))
        _finite_state(state, "initial_state((1, 2))")
        require((state.x, state.y) == (1.0, 2.0), f"initial_state((1, 2)) is at {fmt((state.x, state.y))}")
        turned = robot.initial_state((1.0, 2.0), 0.5)
        require(math.isclose(turned.theta, 0.5), f"initial_state(heading=0.5) has theta {turned.theta}")

    checks.run("initial_state is at the given point and heading", initial, "initial-state")

    def steps() -> None:
        rng = np.random.default_rng(3)
        state = robot.initial_state((5.0, 5.0))
        noise = _seeded(3)
        for i, command in enumerate(_commands(rng, 60)):
            before = state.copy()
            new = robot.step(state, command, noise)
            require(new is not state, "step returned its input state (estimators keep old states)")
            require(state == before, f"step {i} modified its input state")
            _finite_state(new, f"the state after step {i}")
            state = new

    checks.run("step gives finite new states and leaves its input alone", steps, "step-finite-pure")

    def reproducible() -> None:
        a, b = _drive(robot, 11), _drive(robot, 11)
        require(a == b, "two drives with the same seed and commands differ")

    checks.run("same noise seed, same motion", reproducible, "robot-same-seed")
    if type(robot).step_batch is Robot.step_batch:
        checks.skip.setdefault("step_batch equals step per state", "step_batch is not overridden")
    checks.run("step_batch equals step per state", lambda: _batch_matches(robot), "step-batch")


def _batch_matches(robot: Any) -> str:
    rng = np.random.default_rng(5)
    # States reached by stepping (an initial state may lack the model's extra keys).
    pool = [s for seed in range(8) for s in _drive(robot, 100 + seed, 8)[1:]]
    keys = list(_POSE) + sorted(pool[0].extra)
    require(all(sorted(s.extra) == keys[len(_POSE):] for s in pool),
            "states after a step carry different extra keys")
    states = {k: np.array([getattr(s, k) if k in _POSE else s.extra[k] for s in pool]) for k in keys}
    n = len(pool)
    for command in (Command(0.3, 1.2), Command(0.0, -2.0), Command(-0.1, 0.0)):
        normals = rng.standard_normal((n, robot.noise_dims))
        batch = robot.step_batch({k: v.copy() for k, v in states.items()}, command, normals)
        for i in range(n):
            one = robot.step(pool[i].copy(), command, ReplayNoise(normals[i]))
            for key in list(_POSE) + sorted(one.extra):
                want = getattr(one, key) if key in _POSE else one.extra[key]
                require(key in batch, f"step_batch returned no {key!r}")
                got = float(batch[key][i])
                require(math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-12),
                        f"{key} of state {i} after {command}: step_batch {got!r}, step {want!r}")
    return f"{n} states x 3 commands"


# ---------------------------------------------------------------------------- controllers

class _IdealUnicycle:
    """Exact unicycle integration without limits or noise: how far a controller gets by itself."""

    @staticmethod
    def step(state: RobotState, command: Command, dt: float) -> RobotState:
        theta = state.theta + command.w * dt
        return RobotState(state.x + command.v * dt * math.cos(state.theta),
                          state.y + command.v * dt * math.sin(state.theta),
                          (theta + math.pi) % (2 * math.pi) - math.pi, command.v, command.w)


def _finite_command(command: Any, what: str) -> None:
    require(hasattr(command, "v") and hasattr(command, "w"), f"{what} returned {command!r}, not a Command")
    require(math.isfinite(command.v) and math.isfinite(command.w), f"{what} is not finite: {command}")
    require(abs(command.v) <= COMMAND_LIMIT and abs(command.w) <= COMMAND_LIMIT,
            f"{what} is unbounded: {command}")


def check_controller(checks: Checks, controller: Any) -> None:
    def bounded() -> str:
        rng = np.random.default_rng(9)
        controller.reset()
        for i in range(300):
            state = RobotState(*rng.uniform(0, 10, 2), rng.uniform(-math.pi, math.pi),
                               rng.uniform(-0.5, 0.5), rng.uniform(-2, 2))
            point = tuple(float(c) for c in rng.uniform(0, 10, 2))
            path = np.array([point, tuple(rng.uniform(0, 10, 2)), tuple(rng.uniform(0, 10, 2))])
            target = Target(point, path if i % 2 else None, final=bool(i % 3 == 0))
            _finite_command(controller.command(state, target, 0.1), f"command {i}")
        return "300 random states and targets"

    checks.run("commands are finite and bounded", bounded, "commands-bounded")

    def degenerate() -> None:
        controller.reset()
        state = RobotState(2.0, 3.0, 0.3)
        for target in (Target((2.0, 3.0), None, final=True),
                       Target((2.0, 3.0), np.array([(2.0, 3.0), (2.0, 3.0)]), final=True),
                       Target((2.0, 3.0), np.array([(2.0, 3.0)]), final=False)):
            for dt in (0.1, 1e-6):
                _finite_command(controller.command(state, target, dt), f"command at the target (dt {dt:g})")

    checks.run("commands at the target itself are finite", degenerate, "command-at-target")

    def reaches() -> str:
        controller.reset()
        state, goal = RobotState(1.0, 1.0, 0.0), (4.0, 3.0)
        # As the runner hands the last waypoint over: the rest of the path starts at it.
        target = Target(goal, np.array([goal]), final=True)
        for step in range(3000):
            if math.dist((state.x, state.y), goal) <= 0.2:
                return f"within 0.2 m after {step} steps"
            command = controller.command(state, target, 0.05)
            _finite_command(command, f"command {step}")
            state = _IdealUnicycle.step(state, command, 0.05)
        raise AssertionError(f"an ideal unicycle it steers ends {math.dist((state.x, state.y), goal):.3g} m "
                             f"from a target 3.6 m away after 150 s")

    checks.run("steers an ideal unicycle to a target", reaches, "steers-to-target")

    def reproducible() -> None:
        runs = []
        for _ in range(2):
            controller.reset()
            state, seq = RobotState(1.0, 1.0, 0.0), []
            for _step in range(50):
                command = controller.command(state, Target((4.0, 3.0), None, final=True), 0.05)
                seq.append((command.v, command.w))
                state = _IdealUnicycle.step(state, command, 0.05)
            runs.append(seq)
        require(runs[0] == runs[1], "after reset() the same states give different commands")

    checks.run("reset() makes commands reproducible", reproducible, "reset-reproducible")


# ----------------------------------------------------------------------------- estimators

class KitRobot(Robot):
    """A noisy unicycle the kit drives estimators with (no limits; multiplicative noise)."""

    noise_dims = 2

    def step(self, state: RobotState, command: Command, noise: Noise) -> RobotState:
        v = command.v * (1.0 + noise.normal(0.05))
        w = command.w * (1.0 + noise.normal(0.05))
        return _IdealUnicycle.step(state, Command(v, w), self.dt)

    def step_batch(self, states: dict, command: Command, normals: np.ndarray) -> dict:
        v = command.v * (1.0 + 0.05 * normals[:, 0])
        w = command.w * (1.0 + 0.05 * normals[:, 1])
        theta = states["theta"] + w * self.dt
        return {"x": states["x"] + v * self.dt * np.cos(states["theta"]),
                "y": states["y"] + v * self.dt * np.sin(states["theta"]),
                "theta": (theta + np.pi) % (2 * np.pi) - np.pi, "v": v, "w": w}


def _estimate_run(estimator: Any, seed: int) -> list[tuple[RobotState, RobotState]]:
    """(estimate, truth) pairs of a 60-step drive on the kit's landmark square."""
    world, robot = kit_world("landmarks"), KitRobot()
    truth = RobotState(2.0, 2.0, 0.5)
    motion, sensing = _seeded(seed), _seeded(seed + 1)
    pairs = [(estimator.reset(world, robot, truth.copy(), sensing), truth)]
    for i in range(60):
        command = Command(0.5, 0.4 if i < 30 else -0.4)
        truth = robot.step(truth, command, motion)
        pairs.append((estimator.update(truth.copy(), command, sensing), truth))
    return pairs


def check_estimator(checks: Checks, estimator: Any) -> None:
    runs: list[list[tuple[RobotState, RobotState]]] = []

    def finite() -> str:
        runs.append(_estimate_run(estimator, 21))
        worst = 0.0
        for i, (estimate, truth) in enumerate(runs[0]):
            _finite_state(estimate, f"estimate {i}")
            worst = max(worst, math.dist((estimate.x, estimate.y), (truth.x, truth.y)))
        require(worst <= 1.0, f"the estimate strays {worst:.3g} m from the truth on the kit's "
                "landmark square (limit 1 m)")
        return f"largest error {worst:.3g} m"

    checks.run("estimates are finite and near the truth", finite, "estimates-near-truth")

    def reproducible() -> None:
        again = _estimate_run(estimator, 21)
        poses = [[(e.x, e.y, e.theta) for e, _ in run] for run in (runs[0] if runs else again, again)]
        require(poses[0] == poses[1],
                "two runs with the same seeds give different estimates")

    checks.run("same seed, same estimates", reproducible, "estimator-same-seed")
