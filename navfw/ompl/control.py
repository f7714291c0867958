"""OMPL's control-based planning with a navfw robot model as the state propagator.

The state is the robot's whole simulated state: pose (x, y, theta) plus its velocities (v, w) and
model-specific extras (the bicycle's steering angle, the differential drive's wheel speeds),
because the acceleration and steering-rate limits make the next step depend on them. A control
is a velocity command (v, w) held for a whole number of the robot's time steps, and propagating
it is calling the robot's own `step` with zero noise, so a plan's control sequence replayed
through `robot.step` (noise 0) reproduces the planned states exactly.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Callable

from navfw.noise import Noise
from navfw.ompl.callbacks import Counters, timed_checker
from navfw.ompl.discovery import modules
from navfw.types import Command, Problem, RobotState

#: Weight of the velocity part in the state distance (the pose dominates nearest-neighbour search).
_VELOCITY_WEIGHT = 1e-3
#: Weight of the heading (as in OMPL's SE(2) space: half a radian counts as a quarter metre).
_HEADING_WEIGHT = 0.5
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
    own_v, own_w = robot.speed_caps()
    v = v_max if v_max is not None else own_v
    if v is None:
        v = 0.5
    w = w_max if w_max is not None else own_w
    turning = float(robot.turning_radius)
    if w is None:
        w = v / turning if turning > 0.0 else 1.5
    capped_v, capped_w = robot.speed_limits(v, w)     # the robot's hardware caps (wheels)
    v = capped_v if v_max is None else v
    w = capped_w if w_max is None else w
    allowed_reverse = reverse and robot.can_reverse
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
    io: "StateIO | None" = None

    def robot_state(self, state: Any) -> RobotState:
        """The navfw RobotState of an OMPL state."""
        io = self.io if self.io is not None else StateIO(self.space, self.keys)
        return io.read(state)


#: States whose Python wrapper came back of the wrong type, kept so their memory is not reused.
_MISWRAPPED: list[Any] = []


def alloc_flat_state(space: Any) -> Any:
    """A state of the flat real vector `space` whose Python wrapper is a RealVectorStateType.

    The nanobind binding may wrap a fresh state in a stale wrapper of another state type (it
    did so after many plans in one process, see navfw.ompl.spaces.reader); such a
    state is set aside (never freed, so its address is not handed out again) and another one
    allocated, as `spaces.alloc_state` does for the geometric planners."""
    for _ in range(16):
        state = space.allocState()
        if type(state).__name__ == "RealVectorStateType":
            return state
        _MISWRAPPED.append(state)
    raise RuntimeError("the OMPL binding keeps returning states of the wrong type")


class StateIO:
    """Reads and writes the flat state [x, y, theta, v, w, extras...] (all but x, y scaled)
    without trusting the Python wrapper OMPL hands a callback: values are read through the
    space (`getValueAddressAtIndex`), and a state is written by filling a scratch state of the
    checked type and `copyState`-ing it over (C++ copies by the space, whatever the wrapper;
    the wheel's `copyFromReals` segfaults)."""

    def __init__(self, space: Any, keys: tuple[str, ...]) -> None:
        self.space = space
        self.keys = keys
        self.dim = 5 + len(keys)
        self.value = space.getValueAddressAtIndex
        self.copy = space.copyState
        self.scratch = alloc_flat_state(space)

    def read(self, state: Any) -> RobotState:
        """The RobotState of an OMPL state."""
        value = self.value
        extra = {k: value(state, 5 + i) / _VELOCITY_WEIGHT for i, k in enumerate(self.keys)}
        return RobotState(value(state, 0), value(state, 1), value(state, 2) / _HEADING_WEIGHT,
                          value(state, 3) / _VELOCITY_WEIGHT, value(state, 4) / _VELOCITY_WEIGHT,
                          extra)

    def pose(self, state: Any) -> tuple[float, float, float]:
        """(x, y, theta) of an OMPL state."""
        value = self.value
        return value(state, 0), value(state, 1), value(state, 2) / _HEADING_WEIGHT

    def write(self, state: Any, rs: RobotState) -> None:
        """Set an OMPL state to `rs`."""
        scratch = self.scratch
        scratch[0], scratch[1], scratch[2] = rs.x, rs.y, rs.theta * _HEADING_WEIGHT
        scratch[3], scratch[4] = rs.v * _VELOCITY_WEIGHT, rs.w * _VELOCITY_WEIGHT
        for i, k in enumerate(self.keys):
            scratch[5 + i] = rs.extra.get(k, 0.0) * _VELOCITY_WEIGHT
        self.copy(state, scratch)

    def copy_pose(self, result: Any, state: Any) -> None:
        """`result` := `state` (no motion)."""
        self.copy(result, state)


def motion_blocked(problem: Problem) -> Callable[[RobotState, RobotState], bool]:
    """(a, b) -> whether the footprint's straight motion from pose a to pose b (heading turning
    the short way) touches an obstacle: the world's fast motion query (World.queries), exact
    where the world's is."""
    motion_free = problem.world.queries(problem.footprint).motion_free

    def blocked(a: RobotState, b: RobotState) -> bool:
        return not motion_free(a.x, a.y, a.theta, b.x, b.y, b.theta)

    return blocked


def propagator(robot: Any, io: StateIO, controls: Any, dt: float, counters: Counters,
               blocked: Callable[[RobotState, RobotState], bool] | None = None) -> Callable:
    """OMPL's propagate(state, control, duration, result): the robot's own noise-free steps
    (states and controls read through their spaces, the result written through `io`).

    With `blocked`, the motion of every step is checked too (OMPL checks only the state each
    step ends in, so a motion between two free states could cut an obstacle corner): a step
    whose motion is blocked ends the propagation in a state marked invalid (x = NaN), which
    the validity checker rejects, so OMPL keeps only the steps before it."""
    step = robot.step
    control_value = controls.getValueAddressAtIndex
    clock = time.perf_counter

    def propagate(state: Any, control: Any, duration: float, result: Any) -> None:
        try:
            rs = io.read(state)
            command = Command(control_value(control, 0), control_value(control, 1))
            for _ in range(max(1, int(round(duration / dt)))):
                nxt = step(rs, command, ZERO_NOISE)
                if blocked is not None:
                    counters.motions += 1
                    started = clock()
                    hit = blocked(rs, nxt)
                    counters.motion_time += clock() - started
                    if hit:
                        nxt = RobotState(math.nan, nxt.y, nxt.theta, nxt.v, nxt.w, nxt.extra)
                        rs = nxt
                        break
                rs = nxt
            io.write(result, rs)
        except BaseException as exc:  # noqa: BLE001 - carried across the C++ boundary
            counters.record(exc)
            try:                        # no motion; solve() then stops and re-raises it
                io.copy_pose(result, state)
            except BaseException:  # noqa: BLE001
                pass

    return propagate


def build_control_query(problem: Problem, robot: Any, limits: ControlLimits,
                        start_heading: float, goal_tolerance: float,
                        heading_tolerance: float) -> ControlQuery:
    """State space, control space, propagator, validity and goal region for `problem`."""
    ob, _, _ = modules()
    from ompl import control as oc

    b = problem.world.bounds
    keys = extra_keys(robot)
    # One flat real vector [x, y, theta, v, w, extras...] (heading and velocities scaled by
    # _HEADING_WEIGHT and _VELOCITY_WEIGHT so the position dominates distances): a compound SE(2) + R^n state's
    # sub-states came back from the nanobind binding with a stale wrapper type
    # ('SE2StateType' for the R^n part) after other OMPL objects had been freed.
    w = _VELOCITY_WEIGHT
    lows = [b.xmin, b.ymin, -math.pi * _HEADING_WEIGHT, min(limits.v_min, -limits.v_max) * w, -limits.w_max * w]
    highs = [b.xmax, b.ymax, math.pi * _HEADING_WEIGHT, limits.v_max * w, limits.w_max * w]
    lows += [-_EXTRA_BOUND * w] * len(keys)
    highs += [_EXTRA_BOUND * w] * len(keys)
    space = ob.RealVectorStateSpace(len(lows))
    rv = ob.RealVectorBounds(len(lows))
    for k, (lo, hi) in enumerate(zip(lows, highs)):
        rv.setLow(k, lo)
        rv.setHigh(k, hi)
    space.setBounds(rv)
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
    free = problem.world.queries(problem.footprint).pose_free

    io = StateIO(space, keys)
    pose = io.pose

    def check(state: Any) -> bool:
        x, y, theta = pose(state)
        # NaN: the propagator found the motion into this state blocked
        return x == x and free(x, y, theta)

    is_valid = timed_checker(counters, check)
    si.setStateValidityChecker(is_valid)
    dt = float(robot.dt)
    propagate = propagator(robot, io, controls, dt, counters, motion_blocked(problem))
    si.setStatePropagator(propagate)
    si.setPropagationStepSize(dt)
    si.setMinMaxControlDuration(limits.min_steps, limits.max_steps)
    si.setup()
    pdef = ob.ProblemDefinition(si)
    start = alloc_flat_state(space)
    io.write(start, robot.initial_state(problem.start, start_heading))
    pdef.addStartState(start)
    goal = _goal_region_class()(si, problem.goal, problem.goal.theta,
                                goal_tolerance, heading_tolerance, io)
    pdef.setGoal(goal)
    return ControlQuery(si, pdef, space, counters, keys, dt,
                        (projection, propagate, is_valid, goal, start, io), io)


def _xy_projection(space: Any, bounds: Any) -> Any:
    """The (x, y) projection KPIECE1 and EST grid their exploration on (cells of 1/20 extent)."""
    ob, _, _ = modules()
    value = space.getValueAddressAtIndex

    class XYProjection(ob.ProjectionEvaluator):
        def getDimension(self) -> int:  # noqa: N802 - OMPL's name
            return 2

        def project(self, state: Any, out: Any) -> None:
            out[0] = value(state, 0)
            out[1] = value(state, 1)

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
                     heading_tolerance: float, io: StateIO) -> None:
            super().__init__(si)
            self.gx, self.gy = float(point[0]), float(point[1])
            self.theta = theta
            self.scale = tolerance / heading_tolerance
            self.io = io
            self.setThreshold(tolerance)

        def distanceGoal(self, state: Any) -> float:  # noqa: N802
            x, y, theta = self.io.pose(state)
            d = math.hypot(x - self.gx, y - self.gy)
            if self.theta is None:
                return d
            err = abs((theta - self.theta + math.pi) % (2.0 * math.pi) - math.pi)
            return max(d, err * self.scale)

        def sampleGoal(self, state: Any) -> None:  # noqa: N802
            self.io.write(state, RobotState(self.gx, self.gy, self.theta or 0.0))

        def maxSampleCount(self) -> int:  # noqa: N802
            return 1

    _GOAL_CLASS.append(PoseGoalRegion)
    return PoseGoalRegion


def solution_controls(query: ControlQuery, path: Any) -> tuple[list[list[float]], Any]:
    """([[v, w, steps], ...], (N, 3) rows [x, y, theta] at every robot time step) of a PathControl."""
    import numpy as np

    control_value = query.si.getControlSpace().getValueAddressAtIndex
    controls = []
    for i in range(path.getControlCount()):
        c = path.getControl(i)
        steps = int(round(path.getControlDuration(i) / query.dt))
        controls.append([float(control_value(c, 0)), float(control_value(c, 1)), steps])
    path.interpolate()
    pose = (query.io or StateIO(query.space, query.keys)).pose
    rows = [pose(path.getState(i)) for i in range(path.getStateCount())]
    return controls, np.array(rows, dtype=float).reshape(-1, 3)


def replay(robot: Any, start: RobotState, controls: list[list[float]]) -> list[RobotState]:
    """The states `robot` (noise-free) visits executing `controls` open loop from `start`."""
    states = [start]
    for v, w, steps in controls:
        for _ in range(int(steps)):
            states.append(robot.step(states[-1], Command(v, w), ZERO_NOISE))
    return states
