"""The plugin interfaces: World, Planner, Robot, Controller and Estimator.

Each kind has one main verb (a world answers collision queries, a planner `plan`s, a robot
`step`s, a controller gives a `command`, an estimator `update`s) and constructors that take
parameters only, so every object of a kind is used the same way whoever wrote it.
"""

from __future__ import annotations

import math
import time
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, ClassVar, Sequence

import numpy as np

from navfw import errors
from navfw.grid import Bounds, OccupancyGrid
from navfw.noise import Noise
from navfw.params import NoParams, ParamSpec, as_dict, build, param, specs
from navfw.types import (Case, Command, Contact, Plan, PlanStatus, Point, Problem, RobotState,
                         Target, WorldDrawing)


class Plugin(ABC):
    """Common base: declared parameters, validated at construction; nothing else happens there."""

    kind: ClassVar[str] = "plugin"
    #: The registered name; the registry sets it when it loads the class.
    name: ClassVar[str] = ""
    #: A dataclass whose fields are made with navfw.params.param().
    Params: ClassVar[type] = NoParams

    def __init__(self, **params: Any) -> None:
        self.params = build(self.Params, params, owner=self.label())

    @classmethod
    def label(cls) -> str:
        """E.g. "planner 'astar'", used in error messages."""
        return f"{cls.kind} {cls.name or cls.__name__!r}"

    @classmethod
    def param_specs(cls) -> tuple[ParamSpec, ...]:
        return specs(cls.Params)

    @classmethod
    def summary(cls) -> str:
        """The first line of the class docstring: the one-line description `navfw list` shows."""
        doc = (cls.__doc__ or "").strip()
        return doc.splitlines()[0] if doc else ""

    def get_params(self) -> dict[str, Any]:
        """All parameter values after defaults (what result.json records)."""
        return as_dict(self.params)


# --------------------------------------------------------------------------------------- World

class World(Plugin):
    """Where the robot lives: bounds, obstacles, and the queries planners and the runner need."""

    kind: ClassVar[str] = "world"
    #: Named queries built into the world (the homework's cases for hw0).
    cases: ClassVar[dict[str, Case]] = {}
    #: The case used when the user gives neither --case nor --start/--goal.
    default_case: ClassVar[str | None] = None
    #: False for a world that cannot answer motion queries exactly; OMPL then discretises.
    has_motion_query: ClassVar[bool] = True

    @property
    @abstractmethod
    def bounds(self) -> Bounds:
        """The rectangle the robot must stay in."""

    @property
    @abstractmethod
    def default_resolution(self) -> float:
        """The grid resolution grid planners use when they are given none (metres per cell)."""

    @abstractmethod
    def collision(self, point: Point, radius: float = 0.0) -> str | None:
        """What a disc footprint of `radius` at `point` hits, or None when it is free.

        Out of bounds counts as a collision ("outside the bounds ...").
        """

    @abstractmethod
    def occupancy(self, resolution: float | None = None, radius: float = 0.0) -> OccupancyGrid:
        """The occupancy grid grid planners search, at `resolution` (None = the native one),
        with obstacles grown for a footprint of `radius`. Built once and cached."""

    def terrain_cost(self, point: Point) -> float:
        """Traversal cost multiplier at `point` (1.0 = normal terrain; >= 1 where it is harder).

        Grid planners use the grid's `cost` layer; sampling planners integrate this along paths.
        """
        return 1.0

    @property
    def has_terrain(self) -> bool:
        """Whether any part of the world costs more than 1.0 to cross."""
        return False

    def is_free(self, point: Point, radius: float = 0.0) -> bool:
        """Whether a footprint of `radius` at `point` is collision-free and inside the bounds."""
        return self.collision(point, radius) is None

    def motion_contact(self, a: Point, b: Point, radius: float = 0.0) -> Contact | None:
        """First contact of the footprint moving straight from a to b, or None when free."""
        raise NotImplementedError(f"{self.label()} has no motion query")

    def motion_free(self, a: Point, b: Point, radius: float = 0.0) -> bool:
        """Whether the straight motion from a to b is free (continuous, not sampled)."""
        return self.motion_contact(a, b, radius) is None

    def trajectory_collision(self, points: np.ndarray, radius: float = 0.0) -> tuple[int, str] | None:
        """First collision of a driven polyline with the world's true obstacles.

        Returns (index of the first point whose incoming segment collides, what it hit) or None.
        Worlds whose planning obstacles are inflated check the uninflated ones here.
        """
        points = np.asarray(points, dtype=float)
        for i in range(len(points)):
            hit = self.collision(tuple(points[i]), radius)
            if hit is None and i > 0 and self.has_motion_query:
                contact = self.motion_contact(tuple(points[i - 1]), tuple(points[i]), radius)
                hit = contact.obstacle if contact else None
            if hit is not None:
                return i, hit
        return None

    def drawing(self) -> WorldDrawing:
        """What plots draw of this world."""
        return WorldDrawing(grid=self.occupancy())


# ------------------------------------------------------------------------------------- Planner

@dataclass(frozen=True)
class PlannerParams:
    """Budget every planner accepts."""

    time_limit: float = param(10.0, "wall-clock budget in seconds", low=1e-6)


class Planner(Plugin):
    """Finds a path from start to goal on any world. Subclasses implement `solve`."""

    kind: ClassVar[str] = "planner"
    Params: ClassVar[type] = PlannerParams

    def plan(self, world: World, start: Point, goal: Point, *, radius: float = 0.0,
             seed: int = 0) -> Plan:
        """Plan on `world`; never raises for a planning failure, the status says what happened."""
        problem = Problem(world, _point(start), _point(goal), float(radius), int(seed))
        return self.plan_problem(problem)

    def plan_problem(self, problem: Problem) -> Plan:
        """`plan` for a ready-made Problem: validation, timing and error mapping around solve()."""
        invalid = validate_endpoints(problem)
        if invalid is not None:
            return invalid
        if math.dist(problem.start, problem.goal) == 0.0:  # every planner gives the same answer: stay put
            return Plan(PlanStatus.SOLVED, np.array([problem.start], dtype=float), 0.0)
        started = time.perf_counter()
        try:
            plan = self.solve(problem)
        except errors.PlannerTimedOut as exc:
            plan = Plan(PlanStatus.TIMEOUT, message=str(exc))
        except errors.PlannerStuck as exc:
            plan = Plan(PlanStatus.STUCK, message=str(exc))
        except errors.NoPathFound as exc:
            plan = Plan(PlanStatus.NO_PATH, message=str(exc))
        if not plan.stats.time_s:
            plan.stats.time_s = time.perf_counter() - started
        return plan

    @abstractmethod
    def solve(self, problem: Problem) -> Plan:
        """Plan for a problem whose start and goal are known to be valid."""

    def session(self, problem: Problem, initial: Plan) -> "PlanSession":
        """Simultaneous planning and moving: yields waypoints from the robot's actual position."""
        return PathSession(self, problem, initial)


def validate_endpoints(problem: Problem) -> Plan | None:
    """A Plan with status invalid_start/invalid_goal when an endpoint is unusable, else None."""
    for which, point, status in (("start", problem.start, PlanStatus.INVALID_START),
                                 ("goal", problem.goal, PlanStatus.INVALID_GOAL)):
        if not all(math.isfinite(c) for c in point):
            return Plan(status, message=f"{which} {point} is not a finite point")
        hit = problem.world.collision(point, problem.radius)
        if hit is not None:
            return Plan(status, message=f"{which} ({point[0]:g}, {point[1]:g}) is {hit}")
    return None


class PlanSession(ABC):
    """One interleaved run: asked for the next waypoint each time the robot reaches one."""

    def __init__(self, planner: Planner, problem: Problem, initial: Plan) -> None:
        self.planner = planner
        self.problem = problem
        self.replans = 0
        self.expanded = initial.stats.expanded
        #: Every plan made after the initial one (replans), for the result and the plot.
        self.plans: list[Plan] = []

    @abstractmethod
    def next_waypoint(self, position: Point) -> Point | None:
        """The next point to drive to from `position`, or None when the goal has been reached.

        Raises a PlanningFailed subclass when it cannot continue (dead end, no path).
        """

    def remaining_path(self) -> np.ndarray | None:
        """The planned path from the waypoint last returned to the goal, (K, 2), when known.

        Path-tracking controllers look ahead along it; None (the default) when the session
        only knows the next waypoint (e.g. online A*).
        """
        return None


class PathSession(PlanSession):
    """Follow a planned path; replan from the robot's position when it has been displaced."""

    def __init__(self, planner: Planner, problem: Problem, initial: Plan,
                 tolerance: float | None = None) -> None:
        super().__init__(planner, problem, initial)
        self.path = initial.path
        self.index = 1
        self.tolerance = tolerance if tolerance is not None else problem.world.default_resolution / 2

    def displaced(self, position: Point, expected: Point) -> bool:
        """Whether the robot is not where the last waypoint was (so the plan is stale)."""
        return math.dist(position, expected) > self.tolerance

    def next_waypoint(self, position: Point) -> Point | None:
        if self.index >= len(self.path):
            return None
        if self.displaced(position, tuple(self.path[self.index - 1])):
            self.replan(position)
            if self.index >= len(self.path):
                return None
        waypoint = tuple(float(c) for c in self.path[self.index])
        self.index += 1
        return waypoint  # type: ignore[return-value]

    def remaining_path(self) -> np.ndarray | None:
        if not 0 < self.index <= len(self.path):
            return None
        return self.path[self.index - 1:]

    def replan(self, position: Point) -> None:
        problem = Problem(self.problem.world, position, self.problem.goal, self.problem.radius,
                          self.problem.seed + self.replans + 1)
        plan = self.planner.plan_problem(problem)
        self.replans += 1
        self.plans.append(plan)
        self.expanded += plan.stats.expanded
        if plan.status is PlanStatus.INVALID_START:
            # The robot was displaced somewhere unplannable: the run fails, the input was fine.
            raise errors.NoPathFound(f"cannot replan from the robot's position: {plan.message}")
        plan.raise_for_status()
        self.path = plan.path
        self.index = 1


# --------------------------------------------------------------------------------------- Robot

class Robot(Plugin):
    """A simulated vehicle: state, one step from a command over dt with its limits and noise."""

    kind: ClassVar[str] = "robot"
    #: How many standard normals one `step` draws (in order); `step_batch` takes that many per state.
    noise_dims: ClassVar[int] = 0

    @property
    def radius(self) -> float:
        """Footprint radius in metres (a disc)."""
        return float(getattr(self.params, "radius", 0.0))

    @property
    def dt(self) -> float:
        """Simulation time step in seconds."""
        return float(getattr(self.params, "dt", 0.1))

    def initial_state(self, position: Point, heading: float | None = None) -> RobotState:
        """The state at the start of a run (heading defaults to the robot's declared one)."""
        if heading is None:
            heading = float(getattr(self.params, "heading", 0.0))
        return RobotState(float(position[0]), float(position[1]), heading)

    @abstractmethod
    def step(self, state: RobotState, command: Command, noise: Noise) -> RobotState:
        """The state after applying `command` for one dt, with limits and noise."""

    @property
    def turning_radius(self) -> float:
        """The smallest turning radius in metres (0 for robots that turn on the spot)."""
        return 0.0

    def step_batch(self, states: dict[str, np.ndarray], command: Command,
                   normals: np.ndarray) -> dict[str, np.ndarray]:
        """`step` for N states at once (particle filters): the same model, vectorised.

        `states` maps "x", "y", "theta", "v", "w" and each `extra` key to (N,) arrays;
        `normals` is (N, noise_dims) standard normals used where `step` would draw them, in
        the same order. Optional: estimators fall back to calling `step` per state.
        """
        raise NotImplementedError(f"{self.label()} has no vectorised step")

    def stall_reason(self, state: RobotState, point: Point) -> str | None:
        """Why this robot may be unable to reach `point` from `state` (for the run's message)."""
        return None


# ---------------------------------------------------------------------------------- Controller

class Controller(Plugin):
    """Turns the (estimated) robot state and a target into a velocity command."""

    kind: ClassVar[str] = "controller"
    #: True for controllers that follow Target.path and may pass a waypoint without reaching it.
    tracks_path: ClassVar[bool] = False

    def reset(self) -> None:
        """Forget internal state (integrators, filters) between targets or runs."""

    def passed(self, state: RobotState, target: Target) -> bool:
        """Whether the (intermediate) target counts as done though not within the threshold.

        Only asked when `tracks_path` is True and the target is not the goal.
        """
        return False

    @abstractmethod
    def command(self, state: RobotState, target: Target, dt: float) -> Command:
        """The (v, w) command steering `state` towards `target`."""


# ----------------------------------------------------------------------------------- Estimator

class Estimator(Plugin):
    """Estimates the robot's pose from what it can sense; the controller acts on the estimate."""

    kind: ClassVar[str] = "estimator"

    @abstractmethod
    def reset(self, world: World, robot: Robot, state: RobotState, noise: Noise) -> RobotState:
        """Start estimating from a known initial state; returns the first estimate."""

    @abstractmethod
    def update(self, true_state: RobotState, command: Command, noise: Noise) -> RobotState:
        """Incorporate one step (the command applied, measurements taken at `true_state`)."""

    def snapshot(self) -> np.ndarray | None:
        """Something to draw at this instant (e.g. the (N, 2) particle positions), or None."""
        return None


KINDS: dict[str, type[Plugin]] = {
    "world": World, "planner": Planner, "robot": Robot, "controller": Controller,
    "estimator": Estimator,
}


def _point(p: Sequence[float]) -> Point:
    if len(p) != 2:
        raise errors.BadInput(f"a point needs two coordinates, got {tuple(p)}")
    return (float(p[0]), float(p[1]))
