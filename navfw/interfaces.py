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
from typing import Any, ClassVar

import numpy as np

from navfw import compat, contract, errors
from navfw.compile_clock import compile_seconds
from navfw.footprint import Disc, Footprint, NonConvexPolygon, as_footprint, parse_footprint
from navfw.occupancy import Bounds, OccupancyGrid
from navfw.noise import Noise
from navfw.params import NoParams, ParamSpec, as_dict, build, param, specs
from navfw.pose import Pose
from navfw.types import (Case, Command, Contact, DriveSetup, FinishedRun, Plan, PlanStatus, Point,
                         Problem, RobotState, Target, TerrainPieces, WorldDrawing)
# The default algorithms and the plan sessions live beside the interfaces (re-exported here,
# where navfw 0.2 had them).
from navfw.defaults import (FREE_HEADINGS, bad_endpoint, endpoint_pose, free_heading_at,  # noqa: F401
                            interpolate_pose, midpoint_segment_cost, nice_step,
                            rasterise_collision, same_heading, sampled_motion_contact,
                            validate_endpoints, WorldQueries)
from navfw.sessions import PathSession, PlanSession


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

#: The footprint of a point robot (the default of every world query).
POINT = Disc(0.0)


class World(Plugin):
    """Where the robot lives: its bounds and a collision query for a footprint at a pose.

    A world must define only `bounds` and `collision`; every other query has a correct default
    built on them, so every planner, controller and the runner work on it:

    - `motion_contact` samples the straight motion (not exact, like OMPL's
      DiscreteMotionValidator; see `motion_resolution`); worlds with an exact (continuous)
      query override it, and then `has_exact_motion` is True.
    - `occupancy` rasterises `collision` at cell centres (cached), so grid planners run.
    - `default_resolution` derives from the bounds; `terrain_cost` is 1 everywhere (override
      it, and `has_terrain` becomes True); `terrain_segment_cost` integrates `terrain_cost`
      along a segment by the midpoint rule (override it with the exact integral, and
      `has_exact_terrain` becomes True); `landmarks` is empty; `drawing` shows the grid.

    Capabilities come from what a class overrides, never from flags to keep in sync.
    Queries written for navfw 0.1 (`collision(point, radius)`) are adapted (navfw.compat).
    """

    kind: ClassVar[str] = "world"
    #: Named queries built into the world (the homework's cases for hw0).
    cases: ClassVar[dict[str, Case]] = {}
    #: The case used when the user gives neither --case nor --start/--goal.
    default_case: ClassVar[str | None] = None

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        compat.adapt_world_class(cls)

    @property
    @abstractmethod
    def bounds(self) -> Bounds:
        """The rectangle the robot must stay in."""

    @abstractmethod
    def collision(self, pose: Pose, footprint: Footprint = POINT) -> str | None:
        """What `footprint` placed at `pose` hits, or None when it is free.

        A polygon footprint is rotated by the pose's heading (a free heading counts as 0).
        Out of bounds counts as a collision ("outside the bounds ...").
        """

    # ------------------------------------------------------------------ defaults (override)

    @property
    def default_resolution(self) -> float:
        """The grid resolution grid planners use when given none (metres per cell).

        Default: 1/200 of the bounds' longer side, rounded down to 1, 2 or 5 times a power of
        ten (a 12 m world gets 0.05 m cells).
        """
        b = self.bounds
        return nice_step(max(b.width, b.height) / 200.0)

    @property
    def motion_resolution(self) -> float:
        """The step, in metres, of the default sampled motion check (half a grid cell).

        The sampled check is not exact: an obstacle thinner than the step (or than half the
        footprint's smallest width, which also bounds the step) can be missed between samples.
        """
        return self.default_resolution / 2.0

    @property
    def arrival_threshold(self) -> float:
        """How close (m) a driven robot must come to a waypoint or the goal to have reached it:
        the world's `arrival_threshold` parameter when it declares one, else 0.005 m (runs may
        override it with --waypoint-threshold / --goal-threshold)."""
        value = getattr(self.params, "arrival_threshold", None)
        return 0.005 if value is None else float(value)

    @property
    def has_exact_motion(self) -> bool:
        """Whether `motion_contact` is the world's own query (not the sampled default)."""
        return type(self).motion_contact is not World.motion_contact

    @property
    def has_terrain(self) -> bool:
        """Whether any part of the world costs more than 1.0 to cross (`terrain_cost` defined)."""
        return type(self).terrain_cost is not World.terrain_cost

    @property
    def has_exact_terrain(self) -> bool:
        """Whether `terrain_segment_cost` is the world's own (exact) integral, not the midpoint rule."""
        return type(self).terrain_segment_cost is not World.terrain_segment_cost

    @property
    def occupancy_covers_cells(self) -> bool:
        """Whether `occupancy` blocks every cell that overlaps a blocked part of the world (a
        free cell is free everywhere inside it), not only cells whose centre collides. The
        default grid is sampled at cell centres (False); grid worlds resample their own cells
        conservatively (True), so SE(2) planners use those cells as they are."""
        return False

    @property
    def has_motion_query(self) -> bool:
        """navfw 0.1 flag, kept for 0.1 planners that read it: every 0.2 world answers motion
        queries (see `has_exact_motion`)."""
        return True

    def terrain_cost(self, point: Point) -> float:
        """Traversal cost multiplier at `point` (1.0 = normal terrain; >= 1 where it is harder).

        Grid planners use the grid's `cost` layer; sampling planners integrate this along paths.
        """
        return 1.0

    def terrain_segment_cost(self, a: Point, b: Point) -> float:
        """The integral of `terrain_cost` along the straight segment a->b (metres x cost): what
        the OMPL terrain objective and every bench record's `path_cost` charge for it.

        Default: the midpoint rule with pieces of at most default_resolution / 4, approximate
        (it undercounts where a piece clips a costly corner). Worlds whose terrain is made of
        known pieces override it with the exact integral (navfw.terrain_integral), as the grid
        and FCL worlds do.
        """
        return midpoint_segment_cost(self.terrain_cost, a, b, self.default_resolution / 4)

    def terrain_pieces(self) -> TerrainPieces | None:
        """The terrain as pieces of constant cost that compiled integrators (the OMPL terrain
        objective) can integrate exactly, when `terrain_segment_cost` is exactly their
        integral; None (the default) where the terrain is known only point by point."""
        return None

    def landmarks(self) -> np.ndarray:
        """(N, 2) point landmarks (beacons) estimators may measure; none by default."""
        return np.empty((0, 2))

    def is_free(self, pose: Pose, footprint: Footprint = POINT) -> bool:
        """Whether `footprint` at `pose` is collision-free and inside the bounds."""
        return self.collision(pose, footprint) is None

    def motion_contact(self, a: Pose, b: Pose, footprint: Footprint = POINT) -> Contact | None:
        """First contact of the footprint moving straight from a to b, or None when free.

        Default: a SAMPLED check (not exact). The motion is cut into steps of at most
        `motion_resolution` (and at most half the footprint's smallest width, when it has one);
        the heading turns the short way from a's to b's (a free heading takes the other's).
        Returns the fraction t of the first colliding sample.
        """
        return sampled_motion_contact(self, a, b, footprint)

    def motion_free(self, a: Pose, b: Pose, footprint: Footprint = POINT) -> bool:
        """Whether the straight motion from a to b is free (by `motion_contact`)."""
        return self.motion_contact(a, b, footprint) is None

    def queries(self, footprint: Footprint = POINT) -> "WorldQueries":
        """The pose and motion queries a sampling planner calls per state and per motion, for
        one footprint: `pose_free(x, y, theta)` and `motion_free(ax, ay, at, bx, by, bt)`
        (bools, headings in radians), the same answers as `collision` / `motion_free`.
        Default: the world's compiled ones (`_compiled_queries`) where it has them, else
        those two queries."""
        compiled = self._compiled_queries(footprint)
        return compiled if compiled is not None else WorldQueries(self, footprint)

    def _compiled_queries(self, footprint: Footprint) -> Any:
        """Compiled exact queries for `footprint` (the built-in worlds build them once per
        footprint), or None: the generic ones. Default: None."""
        return None

    def _compiled_outline_queries(self, footprint: NonConvexPolygon) -> Any:
        """Compiled exact queries for a non-convex footprint taken whole (every convex piece
        tested inside each compiled call), or None: `queries` then combines its pieces' queries
        (navfw.compat.PieceQueries). Default: None."""
        return None

    def occupancy(self, resolution: float | None = None,
                  footprint: Footprint = POINT) -> OccupancyGrid:
        """The occupancy grid grid planners search, at `resolution` (None = default_resolution),
        blocked where `footprint` cannot be (at any heading: a polygon counts as its bounding
        disc). Default: `collision` asked at every cell centre for the footprint's disc grown by
        half a cell diagonal, so every move between neighbouring free cell centres is free
        (conservative: a passage narrower than the disc plus a cell closes). Cached per
        (resolution, footprint); cells whose centre lies outside the bounds are blocked."""
        res = float(resolution) if resolution is not None else float(self.default_resolution)
        shape = Disc(footprint.bounding_radius + res * math.sqrt(2.0) / 2.0)
        key = (round(res, 12), shape)
        cache = self.__dict__.setdefault("_occupancy_cache", {})
        if key not in cache:
            from navfw.limits import check_resolution

            check_resolution(self, res)                  # before the grid is allocated
            cache[key] = rasterise_collision(self, res, shape)
        return cache[key]

    def clearance(self, pose: Pose, footprint: Footprint = POINT) -> float:
        """Distance (m) from `footprint` placed at `pose` to the nearest true obstacle: 0 when
        it touches or overlaps one, inf when there is none (the bounds are no obstacle).
        Default: measured exactly against the blocked cells (squares) of `occupancy()` at the
        default resolution, so within about a cell of the true geometry; worlds with exact
        obstacles override it (grid worlds measure their raw cells, FCL worlds their shapes)."""
        from navfw.clearance import grid_clearance
        return grid_clearance(self.occupancy(), Pose.of(pose), footprint)

    def clearances(self, rows: np.ndarray, footprint: Footprint = POINT) -> np.ndarray:
        """`clearance` at every row [x, y] or [x, y, theta] of a path (what the clearance metrics
        ask); worlds may answer it vectorised. Default: one `clearance` per row."""
        rows = np.asarray(rows, dtype=float)
        return np.array([self.clearance(Pose(r[0], r[1], r[2]) if len(r) > 2 else Pose(r[0], r[1]), footprint)
                         for r in rows], dtype=float)

    def trajectory_collision(self, points: np.ndarray,
                             footprint: Footprint = POINT) -> tuple[int, str] | None:
        """First collision of a driven polyline (rows [x, y] or [x, y, theta]) with the world's
        true obstacles: (index of the first point whose incoming segment collides, what it hit)
        or None. Worlds whose planning obstacles are inflated check the uninflated ones here."""
        points = np.asarray(points, dtype=float)
        poses = [Pose(*row[:3]) if len(row) > 2 else Pose(row[0], row[1]) for row in points]
        for i, pose in enumerate(poses):
            hit = self.collision(pose, footprint)
            if hit is None and i > 0:
                contact = self.motion_contact(poses[i - 1], pose, footprint)
                hit = contact.obstacle if contact else None
            if hit is not None:
                return i, hit
        return None

    def drawing(self) -> WorldDrawing:
        """What plots draw of this world: its grid and landmarks."""
        return WorldDrawing(grid=self.occupancy(), landmarks=self.landmarks())


# ------------------------------------------------------------------------------------- Planner

@dataclass(frozen=True)
class PlannerParams:
    """Budget every planner accepts."""

    time_limit: float = param(10.0, "wall-clock budget in seconds", low=1e-6)


class Planner(Plugin):
    """Finds a path from start to goal on any world. Subclasses implement `solve`."""

    kind: ClassVar[str] = "planner"
    Params: ClassVar[type] = PlannerParams

    def plan(self, world: World, start: Pose | Point, goal: Pose | Point, *, radius: float = 0.0,
             seed: int = 0, footprint: Footprint | None = None) -> Plan:
        """Plan on `world` for `footprint` (default: a disc of `radius`); never raises for a
        planning failure, the status says what happened. `start`/`goal` are Poses or (x, y)."""
        start = endpoint_pose("start", start)
        if type(start) is str:
            return Plan(PlanStatus.INVALID_START, message=start)
        goal = endpoint_pose("goal", goal)
        if type(goal) is str:
            return Plan(PlanStatus.INVALID_GOAL, message=goal)
        problem = Problem(world, start, goal, float(radius), int(seed),
                          None if footprint is None else as_footprint(footprint))
        return self.plan_problem(problem)

    def use_robot(self, robot: "Robot") -> None:
        """Model the run's robot (kinematic planners: its turning radius, start heading, limits).

        The runner and the bench hand every planner the run's robot before planning; the
        default ignores it. A planner models its robot when it overrides this (`models_robot`).
        """

    @property
    def models_robot(self) -> bool:
        """Whether this planner plans for the run's robot (it overrides `use_robot`)."""
        return type(self).use_robot is not Planner.use_robot

    def robot_params(self, robot: "Robot") -> dict[str, Any]:
        """Parameters this planner takes from the run's robot where the user set none (a
        kinematic planner's turning radius): the runner rebuilds the planner with them, so the
        result records what was planned with. Default: none."""
        return {}

    def cannot_plan_for(self, robot: "Robot") -> str | None:
        """Why this planner, as configured, cannot plan for `robot` (None: it can), asked before
        any run so that a comparison skips it with the reason instead of failing every run (a
        curve planner and a robot that turns on the spot). Default: None."""
        return None

    def short_plan_advice(self) -> str:
        """What to change in this planner when its plan ends short of the goal (e.g. a control
        planner stopping in its goal region); the runner's stall message adds it. Default: ""."""
        return ""

    def warm_up(self, world: World) -> None:
        """Load what the first plan would otherwise pay for (compiled kernels, caches).

        The runner and every bench child call it before the timed plan; the default does
        nothing. It must not change any result.
        """

    def warm_up_problem(self, problem: Problem) -> None:
        """Build what a plan of `problem` needs that stays valid for later plans on the same
        world and footprint (an SE(2) planner's footprint masks and heuristic grid), outside the
        timed plan, as a costmap is built before a nav2 planner runs. The runner and the bench's
        parent call it after `warm_up`; the default does nothing. It must not change any result.
        """

    def plan_problem(self, problem: Problem) -> Plan:
        """`plan` for a ready-made Problem: validation, timing and error mapping around solve()."""
        invalid = self.validate(problem)
        if invalid is not None:
            return invalid
        if math.dist(problem.start, problem.goal) == 0.0 and same_heading(problem):
            # every planner gives the same answer: stay put
            return Plan(PlanStatus.SOLVED, np.array([problem.start], dtype=float), 0.0)
        started, compiled_before = time.perf_counter(), compile_seconds()
        try:
            plan = contract.plan(self, self.solve(problem))
        except errors.PlannerTimedOut as exc:
            plan = Plan(PlanStatus.TIMEOUT, message=str(exc))
        except errors.PlannerStuck as exc:
            plan = Plan(PlanStatus.STUCK, message=str(exc))
        except errors.NoPathFound as exc:
            plan = Plan(PlanStatus.NO_PATH, message=str(exc))
        if not plan.stats.time_s:
            plan.stats.time_s = time.perf_counter() - started
        compiled = compile_seconds() - compiled_before
        if compiled > 0.0:      # a first run compiled kernels: planning time is the rest
            stats = plan.stats
            stats.extra["compile_s"] = round(compiled, 3)
            stats.time_s = max(stats.time_s - compiled, 0.0)
            if stats.collision_time_s >= compiled:  # compiled in a world query's first call
                stats.collision_time_s -= compiled
            stats.collision_time_s = min(stats.collision_time_s, stats.time_s)
        return plan

    def validate(self, problem: Problem) -> Plan | None:
        """invalid_start / invalid_goal when an endpoint is unusable, else None. A pose without a
        heading is checked with the footprint's bounding disc (free at every heading); planners
        that choose the heading themselves override this to accept a pose free at some heading."""
        return validate_endpoints(problem)

    @abstractmethod
    def solve(self, problem: Problem) -> Plan:
        """Plan for a problem whose start and goal are known to be valid."""

    def session(self, problem: Problem, initial: Plan) -> PlanSession:
        """Simultaneous planning and moving: yields waypoints from the robot's actual position."""
        return PathSession(self, problem, initial)


# --------------------------------------------------------------------------------------- Robot

@dataclass(frozen=True)
class RobotParams:
    """What every robot declares (subclass it and add the model's own parameters): the time
    step, the start heading and the footprint (a disc of `radius`, or a `footprint` outline)."""

    dt: float = param(0.1, "simulation time step in seconds", low=1e-4, high=10.0)
    heading: float = param(-math.pi / 2, "initial heading in radians (the homework: -pi/2)")
    radius: float = param(0.0, "footprint radius in metres (0: a point, hw0's inflation covers "
                          "the body)", low=0.0, high=10.0)
    footprint: str | None = param(None, "footprint outline instead of the radius disc: disc:R, "
                                  "box:LxW (centred, L along the heading) or polygon:x,y;x,y;...",
                                  type=str)


class Robot(Plugin):
    """A simulated vehicle: state, one step from a command over dt with its limits and noise."""

    kind: ClassVar[str] = "robot"
    #: How many standard normals one `step` draws (in order); `step_batch` takes that many per state.
    noise_dims: ClassVar[int] = 0

    @property
    def radius(self) -> float:
        """Footprint radius in metres (a disc)."""
        return float(getattr(self.params, "radius", 0.0))

    def __init__(self, **params: Any) -> None:
        super().__init__(**params)
        try:
            self.footprint                      # a malformed footprint is bad input now
        except errors.BadInput as exc:
            raise errors.ParameterError(f"{self.label()}.footprint: {exc}") from None

    @property
    def footprint(self) -> Footprint:
        """The robot's outline in its own frame: a `footprint` parameter when the robot
        declares one (a Footprint or its text form, navfw.footprint.parse_footprint), else a
        disc of `radius`."""
        declared = getattr(self.params, "footprint", None)
        if declared is None or declared == "":
            return Disc(self.radius)
        if isinstance(declared, str):
            return parse_footprint(declared)
        return as_footprint(declared)

    @property
    def dt(self) -> float:
        """Simulation time step in seconds."""
        return float(getattr(self.params, "dt", 0.1))

    def initial_state(self, position: Point, heading: float | None = None) -> RobotState:
        """The state at the start of a run (heading defaults to the robot's declared one)."""
        if heading is None:
            heading = self.heading
        return RobotState(float(position[0]), float(position[1]), heading)

    @abstractmethod
    def step(self, state: RobotState, command: Command, noise: Noise) -> RobotState:
        """The state after applying `command` for one dt, with limits and noise."""

    @property
    def turning_radius(self) -> float:
        """The smallest turning radius in metres (0 for robots that turn on the spot)."""
        return 0.0

    @property
    def can_reverse(self) -> bool:
        """Whether the robot may drive backwards (planners then may plan cusps). Default: yes."""
        return True

    @property
    def heading(self) -> float:
        """The heading a run starts with when its start pose gives none (radians)."""
        return float(getattr(self.params, "heading", 0.0))

    def speed_caps(self) -> tuple[float | None, float | None]:
        """This robot's own body speed caps (|v| in m/s, |w| in rad/s; None = uncapped), which
        a control planner plans with where it sets none. Default: none."""
        return None, None

    def speed_limits(self, v: float, w: float) -> tuple[float, float]:
        """The body speed caps (|v| in m/s, |w| in rad/s) this robot can hold when a planner
        would cap them at v and w: the default keeps them; a robot with tighter hardware caps
        lowers them (differential drive: its wheels' rim speed and the turn rate it allows)."""
        return v, w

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

    def reset(self) -> None:
        """Forget internal state (integrators, filters) between targets or runs."""

    def passed(self, state: RobotState, target: Target) -> bool:
        """Whether the intermediate target counts as done though not within the threshold.

        Override it in controllers that follow Target.path and may pass a waypoint without
        reaching it (path tracking is detected from the override: see `tracks_path`). Asked
        only for targets that are not the goal.
        """
        return False

    @property
    def tracks_path(self) -> bool:
        """Whether this controller follows the path (it overrides `passed`)."""
        return type(self).passed is not Controller.passed

    def maneuvering(self) -> bool:
        """Whether the controller is in a manoeuvre that may cross the target before arriving
        properly (an SE(2) tracker backing up to approach the goal again with the right heading):
        the runner keeps driving while it is, even within the threshold. Default: never."""
        return False

    def begin_drive(self, setup: DriveSetup) -> None:
        """Called by the runner once before a drive (after `reset`) with the world, robot,
        footprint, goal and thresholds of the run; a controller that plans a manoeuvre checks it
        against them. Default: ignore it."""

    def stall_reason(self, state: RobotState, target: Target) -> str | None:
        """Why the robot stopped short of `target` under this controller, as far as it knows
        (what it was doing and how far off it is), as one short sentence for the run's message
        when it stalls. Default: None."""
        return None

    def stall_advice(self, state: RobotState, target: Target) -> list[str]:
        """What to change in this run so that this controller would get there (e.g.
        "--set robot.reverse=true"), most useful first; the runner's stall message keeps one or
        two. Default: none."""
        return []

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


# -------------------------------------------------------------------------------------- Metric

class Metric(Plugin):
    """A number computed once per finished run from what it recorded (navfw.pathmetrics).

    `compute` gets a FinishedRun and returns a finite float, or None where the metric does not
    apply (e.g. no path, no drive). Its value appears under the metric's name in result.json,
    every bench record, the bench report and the OMPL log.
    """

    kind: ClassVar[str] = "metric"
    #: The value's unit as reports print it ("m", "1/m", "s", "" for a count or ratio).
    unit: ClassVar[str] = ""
    #: Whether the value is a count (the OMPL log declares it INTEGER, not REAL).
    integer: ClassVar[bool] = False
    #: What the metric reads: "path" (computed for solved runs only), "drive" (driven runs
    #: only) or "run" (every run, e.g. planning statistics).
    needs: ClassVar[str] = "path"

    @abstractmethod
    def compute(self, run: FinishedRun) -> float | None:
        """The metric's value for `run`, or None where it does not apply."""


# ------------------------------------------------------------------------------------ Smoother

class Smoother(Plugin):
    """Post-processes a solved plan's path (navfw.smoothing re-checks what it returns).

    `smooth` may call the world's queries through `problem.world` with `problem.footprint`;
    navfw itself re-checks the answer against the world for the robot's footprint and, on
    paths with headings planned for a turning radius, against that radius, and keeps the
    input (saying why) when the answer fails either check.
    """

    kind: ClassVar[str] = "smoother"

    @abstractmethod
    def smooth(self, path: np.ndarray, problem: Problem, rng: np.random.Generator) -> np.ndarray:
        """A path from the same start to the same goal (rows like `path`'s), e.g. shorter or
        with gentler turns; `rng` is seeded from the run's seed."""


compat.adapt_world_class(World)   # the defaults accept 0.1-style arguments too

KINDS: dict[str, type[Plugin]] = {
    "world": World, "planner": Planner, "robot": Robot, "controller": Controller,
    "estimator": Estimator, "metric": Metric, "smoother": Smoother,
}

