"""OMPL's control-based planning with a navfw robot model as the state propagator.

The state is the robot's whole simulated state: SE(2) pose plus its velocities (v, w) and
model-specific extras (the bicycle's steering angle, the differential drive's wheel speeds),
because the acceleration and steering-rate limits make the next step depend on them. A control
is a velocity command (v, w) held for a whole number of the robot's time steps, and propagating
it is calling the robot's own `step` with zero noise, so a plan's control sequence replayed
through `robot.step` (noise 0) reproduces the planned states exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

from navfw.noise import Noise
from navfw.planners.ompl.callbacks import Counters, footprint_collision
from navfw.planners.ompl.discovery import modules
from navfw.types import Command, Problem, RobotState

#: Weight of the velocity part in the state distance (the pose dominates nearest-neighbour search).
_VELOCITY_WEIGHT = 1e-3
#: Bound of the model-specific extras' sampling range (they are clamped by the model itself).
_EXTRA_BOUND = 100.0


class _NoNoise(Noise):
    """A noise stream that is always zero (propagation is the noise-free model)."""

    def __init__(self) -> None:  # no generator: nothing is ever drawn
        pass

    def normal(self, std: float = 1.0) -> float:
        return 0.0


ZERO_NOISE = _NoNoise()


@dataclass(frozen=True)
class ControlLimits:
    """The command box the planner samples: v in [v_min, v_max], w in [-w_max, w_max]."""

    v_min: float
    v_max: float
    w_max: float
    min_steps: int
    max_steps: int


def noise_free(robot: Any) -> Any:
    """A copy of `robot` with its noise parameter 0 (same limits, same dt)."""
    params = dict(robot.get_params())
    if "noise" in params:
        params["noise"] = 0.0
    copy = type(robot)(**params)
    copy.name = getattr(robot, "name", "")
    return copy


def extra_keys(robot: Any) -> tuple[str, ...]:
    """The model-specific state entries the robot carries (found by taking one step)."""
    state = robot.step(robot.initial_state((0.0, 0.0), 0.0), Command(0.0, 0.0), ZERO_NOISE)
    return tuple(sorted(state.extra))


def limits_of(robot: Any, v_max: float | None, w_max: float | None, reverse: bool,
              min_steps: int, max_steps: int) -> ControlLimits:
    """Command bounds: the planner's values, else the robot's own caps, else 0.5 m/s, 1.5 rad/s."""
    p = robot.params
    v = v_max if v_max is not None else getattr(p, "v_max", None)
    if v is None:
        v = 0.5
    w = w_max if w_max is not None else getattr(p, "w_max", None)
    turning = float(getattr(robot, "turning_radius", 0.0) or 0.0)
    if w is None:
        w = v / turning if turning > 0.0 else 1.5
    if hasattr(robot, "wheel_targets") and (v_max is None or w_max is None):
        # differential drive: the wheel cap bounds both (the wheel rim speed and its curvature)
        rim = p.wheel_speed_max * p.wheel_radius
        v = min(v, rim) if v_max is None else v
        w = min(w, 2.0 * rim / p.track) if w_max is None else w
    allowed_reverse = reverse and bool(getattr(p, "reverse", True))
    return ControlLimits(-v if allowed_reverse else 0.0, float(v), float(w), min_steps, max_steps)


@dataclass
class ControlQuery:
    """A Problem in OMPL's control framework, with what is needed to read a solution back."""

    si: Any
    pdef: Any
    space: Any
    counters: Counters
    keys: tuple[str, ...]
    dt: float
    #: Objects OMPL holds raw pointers to from Python (kept alive for the query's lifetime).
    keep: tuple[Any, ...]

    def robot_state(self, state: Any) -> RobotState:
        """The navfw RobotState of an OMPL compound state."""
        pose, vel = state[0], state[1]
        extra = {k: vel[2 + i] for i, k in enumerate(self.keys)}
        return RobotState(pose.getX(), pose.getY(), pose.getYaw(), vel[0], vel[1], extra)


def _write(state: Any, rs: RobotState, keys: tuple[str, ...]) -> None:
    pose, vel = state[0], state[1]
    pose.setXY(rs.x, rs.y)
    pose.setYaw(rs.theta)
    vel[0], vel[1] = rs.v, rs.w
    for i, k in enumerate(keys):
        vel[2 + i] = rs.extra.get(k, 0.0)


def propagator(robot: Any, keys: tuple[str, ...], dt: float, counters: Counters) -> Callable:
    """OMPL's propagate(state, control, duration, result): the robot's own noise-free steps."""
    step = robot.step

    def propagate(state: Any, control: Any, duration: float, result: Any) -> None:
        try:
            pose, vel = state[0], state[1]
            extra = {k: vel[2 + i] for i, k in enumerate(keys)}
            rs = RobotState(pose.getX(), pose.getY(), pose.getYaw(), vel[0], vel[1], extra)
            command = Command(control[0], control[1])
            for _ in range(max(1, int(round(duration / dt)))):
                rs = step(rs, command, ZERO_NOISE)
            _write(result, rs, keys)
        except BaseException as exc:  # noqa: BLE001 - carried across the C++ boundary
            counters.record(exc)
            result[0].setXY(state[0].getX(), state[0].getY())   # no motion; solve() then
            result[0].setYaw(state[0].getYaw())                  # stops and re-raises it

    return propagate


def build_control_query(problem: Problem, robot: Any, limits: ControlLimits,
                        start_heading: float, goal_tolerance: float,
                        heading_tolerance: float) -> ControlQuery:
    """State space, control space, propagator, validity and goal region for `problem`."""
    ob, _, _ = modules()
    from ompl import control as oc

    b = problem.world.bounds
    keys = extra_keys(robot)
    se2 = ob.SE2StateSpace()
    rv = ob.RealVectorBounds(2)
    rv.setLow(0, b.xmin)
    rv.setHigh(0, b.xmax)
    rv.setLow(1, b.ymin)
    rv.setHigh(1, b.ymax)
    se2.setBounds(rv)
    vel = ob.RealVectorStateSpace(2 + len(keys))
    vb = ob.RealVectorBounds(2 + len(keys))
    vb.setLow(0, min(limits.v_min, -limits.v_max))
    vb.setHigh(0, limits.v_max)
    vb.setLow(1, -limits.w_max)
    vb.setHigh(1, limits.w_max)
    for i in range(len(keys)):
        vb.setLow(2 + i, -_EXTRA_BOUND)
        vb.setHigh(2 + i, _EXTRA_BOUND)
    vel.setBounds(vb)
    space = ob.CompoundStateSpace()
    space.addSubspace(se2, 1.0)
    space.addSubspace(vel, _VELOCITY_WEIGHT)
    projection = _xy_projection(space, b)
    space.registerDefaultProjection(projection)
    controls = oc.RealVectorControlSpace(space, 2)
    cb = ob.RealVectorBounds(2)
    cb.setLow(0, limits.v_min)
    cb.setHigh(0, limits.v_max)
    cb.setLow(1, -limits.w_max)
    cb.setHigh(1, limits.w_max)
    controls.setBounds(cb)
    si = oc.SpaceInformation(space, controls)
    counters = Counters()
    collide = footprint_collision(problem)

    def is_valid(state: Any) -> bool:
        try:
            counters.states += 1
            pose = state[0]
            return collide(pose.getX(), pose.getY(), pose.getYaw()) is None
        except BaseException as exc:  # noqa: BLE001
            counters.record(exc)
            return False

    si.setStateValidityChecker(is_valid)
    dt = float(robot.dt)
    propagate = propagator(robot, keys, dt, counters)
    si.setStatePropagator(propagate)
    si.setPropagationStepSize(dt)
    si.setMinMaxControlDuration(limits.min_steps, limits.max_steps)
    si.setup()
    pdef = ob.ProblemDefinition(si)
    start = space.allocState()
    initial = robot.initial_state(problem.start, start_heading)
    _write(start, initial, keys)
    pdef.addStartState(start)
    goal = _goal_region_class()(si, problem.goal, problem.goal.theta,
                                goal_tolerance, heading_tolerance, keys)
    pdef.setGoal(goal)
    return ControlQuery(si, pdef, space, counters, keys, dt, (projection, propagate, is_valid, goal))


def _xy_projection(space: Any, bounds: Any) -> Any:
    """The (x, y) projection KPIECE1 and EST grid their exploration on (cells of 1/20 extent)."""
    ob, _, _ = modules()

    class XYProjection(ob.ProjectionEvaluator):
        def getDimension(self) -> int:  # noqa: N802 - OMPL's name
            return 2

        def project(self, state: Any, out: Any) -> None:
            out[0] = state[0].getX()
            out[1] = state[0].getY()

    projection = XYProjection(space)
    size = max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin) / 20.0
    projection.setCellSizes(0, size)
    projection.setCellSizes(1, size)
    return projection


_GOAL_CLASS: list[type] = []


def _goal_region_class() -> type:
    if _GOAL_CLASS:
        return _GOAL_CLASS[0]
    ob, _, _ = modules()

    class PoseGoalRegion(ob.GoalSampleableRegion):
        """Reached when the position is within `tolerance` and, for a goal with a heading, the
        heading within `heading_tolerance` (the heading error is scaled onto metres)."""

        def __init__(self, si: Any, point: Any, theta: float | None, tolerance: float,
                     heading_tolerance: float, keys: tuple[str, ...]) -> None:
            super().__init__(si)
            self.gx, self.gy = float(point[0]), float(point[1])
            self.theta = theta
            self.scale = tolerance / heading_tolerance
            self.keys = keys
            self.setThreshold(tolerance)

        def distanceGoal(self, state: Any) -> float:  # noqa: N802
            pose = state[0]
            d = math.hypot(pose.getX() - self.gx, pose.getY() - self.gy)
            if self.theta is None:
                return d
            err = abs((pose.getYaw() - self.theta + math.pi) % (2.0 * math.pi) - math.pi)
            return max(d, err * self.scale)

        def sampleGoal(self, state: Any) -> None:  # noqa: N802
            _write(state, RobotState(self.gx, self.gy, self.theta or 0.0), self.keys)

        def maxSampleCount(self) -> int:  # noqa: N802
            return 1

    _GOAL_CLASS.append(PoseGoalRegion)
    return PoseGoalRegion


def solution_controls(query: ControlQuery, path: Any) -> tuple[list[list[float]], Any]:
    """([[v, w, steps], ...], (N, 3) rows [x, y, theta] at every robot time step) of a PathControl."""
    import numpy as np

    controls = []
    for i in range(path.getControlCount()):
        c = path.getControl(i)
        steps = int(round(path.getControlDuration(i) / query.dt))
        controls.append([float(c[0]), float(c[1]), steps])
    path.interpolate()
    rows = []
    for i in range(path.getStateCount()):
        pose = path.getState(i)[0]
        rows.append((pose.getX(), pose.getY(), pose.getYaw()))
    return controls, np.array(rows, dtype=float).reshape(-1, 3)


def replay(robot: Any, start: RobotState, controls: list[list[float]]) -> list[RobotState]:
    """The states `robot` (noise-free) visits executing `controls` open loop from `start`."""
    states = [start]
    for v, w, steps in controls:
        for _ in range(int(steps)):
            states.append(robot.step(states[-1], Command(v, w), ZERO_NOISE))
    return states
