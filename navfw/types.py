"""The values that pass between plugins: problems, plans, robot states, commands, drawings."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

import numpy as np

from navfw import errors
from navfw.footprint import Disc, Footprint, as_footprint
from navfw.pose import Pose

Point = tuple[float, float]


class PlanStatus(str, Enum):
    """How a planning call ended."""

    SOLVED = "solved"
    """A path from the start to the goal (the only status `ok` and `Plan.solved` accept)."""
    APPROXIMATE = "approximate"
    """The budget ended with a path that stops short of the goal; `plan.message` says how far
    (raises PlannerTimedOut)."""
    NO_PATH = "no_path"
    """The planner proved, or concluded, that no path exists (raises NoPathFound)."""
    TIMEOUT = "timeout"
    """The time or iteration budget ran out without a path (raises PlannerTimedOut)."""
    STUCK = "stuck"
    """An online planner walked into a dead end; the partial path is kept (raises PlannerStuck)."""
    INVALID_START = "invalid_start"
    """The start is outside the bounds or its footprint collides (bad input, exit code 2)."""
    INVALID_GOAL = "invalid_goal"
    """The goal is outside the bounds or its footprint collides (bad input, exit code 2)."""

    @property
    def ok(self) -> bool:
        """Whether the plan is usable: SOLVED only."""
        return self is PlanStatus.SOLVED


_STATUS_ERRORS = {
    PlanStatus.NO_PATH: errors.NoPathFound,
    PlanStatus.APPROXIMATE: errors.PlannerTimedOut,   # the budget ended short of the goal
    PlanStatus.TIMEOUT: errors.PlannerTimedOut,
    PlanStatus.STUCK: errors.PlannerStuck,
    PlanStatus.INVALID_START: errors.InvalidStart,
    PlanStatus.INVALID_GOAL: errors.InvalidGoal,
}


@dataclass
class Problem:
    """One planning query: where from, where to, on which world, for which robot footprint.

    `start` and `goal` become `Pose`s (a Pose is an (x, y) tuple with `.theta`; None = any
    heading). `footprint` defaults to `Disc(radius)`; when a footprint is given, `radius` is set
    to its bounding radius, so planners written for navfw 0.1 that read `problem.radius` keep
    planning for a disc that covers the footprint.
    """

    world: Any              # the navfw.interfaces.World queried (types sits below interfaces)
    start: Pose
    goal: Pose
    radius: float = 0.0
    seed: int = 0
    footprint: Footprint | None = None

    def __post_init__(self) -> None:
        if type(self.start) is not Pose:          # Planner.plan hands over Poses already
            self.start = Pose.of(self.start)
        if type(self.goal) is not Pose:
            self.goal = Pose.of(self.goal)
        if self.footprint is None:
            self.footprint = _POINT if self.radius == 0.0 else Disc(float(self.radius))
        else:
            self.footprint = as_footprint(self.footprint)
            self.radius = self.footprint.bounding_radius
        self.radius = float(self.radius)

    @property
    def planar_footprint(self) -> Footprint:
        """What a planner that ignores headings must check: the footprint at every heading, i.e.
        a disc as it is and a polygon as its bounding disc (a Pose without a heading places a
        polygon at heading 0, which is not enough for a robot that will turn)."""
        fp = self.footprint
        return fp if isinstance(fp, Disc) else Disc(fp.bounding_radius)


_POINT = Disc(0.0)


@dataclass
class PlanStats:
    """What a planner measured while planning (zero where it does not apply)."""

    expanded: int = 0
    time_s: float = 0.0
    collision_checks: int = 0
    motion_checks: int = 0
    graph_states: int = 0
    iterations: int = 0
    # Seconds of time_s spent inside world queries (pose and motion checks, occupancy/mask
    # building): Bench-MR's collision-checking time, for grid and sampling planners alike.
    collision_time_s: float = 0.0
    # Anytime progress: (seconds since the plan started, best path cost so far) at each
    # improvement; empty for planners that return one path.
    cost_curve: list[tuple[float, float]] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {k: getattr(self, k) for k in _STAT_FIELDS}
        d["cost_curve"] = [list(point) for point in self.cost_curve]
        d.update(self.extra)
        return d


_STAT_FIELDS = ("expanded", "time_s", "collision_checks", "motion_checks", "graph_states",
                "iterations", "collision_time_s")


@dataclass
class PlanDrawing:
    """What a plot shows of the search: expanded nodes (world points) and tree/roadmap edges."""

    expanded: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))
    edges: np.ndarray = field(default_factory=lambda: np.empty((0, 2, 2)))
    vertices: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))

    def as_dict(self) -> dict[str, Any]:
        """The JSON form (packed float32 arrays, see navfw.arrays)."""
        from navfw.arrays import pack
        return {"expanded": pack(np.reshape(self.expanded, (-1, 2)), "float32"),
                "edges": pack(np.reshape(self.edges, (-1, 2, 2)), "float32"),
                "vertices": pack(np.reshape(self.vertices, (-1, 2)), "float32")}

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> "PlanDrawing":
        from navfw.arrays import unpack
        d = d or {}
        return cls(unpack(d.get("expanded"), dtype=float).reshape(-1, 2),
                   unpack(d.get("edges"), dtype=float).reshape(-1, 2, 2),
                   unpack(d.get("vertices"), dtype=float).reshape(-1, 2))


@dataclass
class Plan:
    """The answer to a Problem: waypoints in world coordinates, cost and status."""

    status: PlanStatus
    path: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))
    cost: float = math.inf
    stats: PlanStats = field(default_factory=PlanStats)
    drawing: PlanDrawing = field(default_factory=PlanDrawing)
    message: str = ""

    @property
    def solved(self) -> bool:
        return self.status.ok

    @property
    def length(self) -> float:
        """Euclidean length of the waypoint polyline."""
        if len(self.path) < 2:
            return 0.0
        return float(np.sum(np.hypot(*np.diff(self.path[:, :2], axis=0).T)))

    def raise_for_status(self) -> "Plan":
        """Return self when solved; otherwise raise the typed error matching the status."""
        if not self.solved:
            raise _STATUS_ERRORS[self.status](self.message or self.status.value)
        return self

    def as_dict(self, include_drawing: bool = False) -> dict[str, Any]:
        d: dict[str, Any] = {
            "status": self.status.value,
            "path": [[float(v) for v in row] for row in self.path],   # [x, y] or [x, y, theta]
            "cost": _finite_or_none(self.cost),
            "length": self.length,
            "expanded": self.stats.expanded,
            "time_s": self.stats.time_s,
            "stats": self.stats.as_dict(),
            "message": self.message,
        }
        if include_drawing:
            d["drawing"] = self.drawing.as_dict()
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "Plan":
        """A Plan from its result.json form (path, status, cost, message, drawing when kept)."""
        cost = d.get("cost")
        stats = d.get("stats") or {}
        known: dict[str, Any] = {k: stats[k] for k in _STAT_FIELDS if k in stats}
        if "cost_curve" in stats:
            known["cost_curve"] = [(float(t), float(c)) for t, c in stats["cost_curve"]]
        extra = {k: v for k, v in stats.items() if k not in known}
        path = np.asarray(d.get("path") or [], dtype=float)
        return cls(PlanStatus(d["status"]), path.reshape(len(path), -1) if len(path) else
                   np.empty((0, 2)), float(cost) if cost is not None else math.inf,
                   PlanStats(**known, extra=extra), PlanDrawing.from_dict(d.get("drawing")),
                   d.get("message", ""))


@dataclass
class RobotState:
    """Pose and velocities of a robot; `extra` holds model-specific state (wheel speeds...)."""

    x: float
    y: float
    theta: float
    v: float = 0.0
    w: float = 0.0
    extra: dict[str, float] = field(default_factory=dict)

    @property
    def position(self) -> Point:
        return (self.x, self.y)

    def copy(self) -> "RobotState":
        return RobotState(self.x, self.y, self.theta, self.v, self.w, dict(self.extra))


@dataclass(frozen=True)
class Command:
    """A velocity command: linear v (m/s) and angular w (rad/s)."""

    v: float
    w: float


@dataclass
class Target:
    """What a controller steers to: the current waypoint, plus the rest of the path for look-ahead."""

    point: Point
    path: np.ndarray | None = None
    final: bool = False
    #: The rest of an SE(2) plan as rows [x, y, theta] (`path` keeps its (x, y) points, so
    #: point-tracking controllers are unchanged); None for plans without headings.
    poses: np.ndarray | None = None
    #: The heading wanted at `point`: the plan's there, or the goal's on the final leg (None = any).
    heading: float | None = None


@dataclass(frozen=True)
class DriveSetup:
    """What the runner tells a controller once before a drive (`Controller.begin_drive`): the
    world and robot it drives, the robot's footprint, the goal and the reach thresholds. A
    controller may use it to check a manoeuvre against the world (a forward-only car's
    re-approach loop); controllers driven without a runner never get one."""

    world: Any              # the navfw.interfaces.World (types sits below interfaces)
    robot: Any              # the navfw.interfaces.Robot
    footprint: Footprint
    goal: Pose
    goal_threshold: float
    waypoint_threshold: float

    def threshold(self, target: "Target") -> float:
        """The reach distance the runner applies to `target` (the goal's on the final leg)."""
        return self.goal_threshold if target.final else self.waypoint_threshold


@dataclass
class WorldDrawing:
    """What a plot shows of a world: its grid, true obstacle shapes and landmarks.

    shapes: list of dicts, {"shape": "circle", "center": [x, y], "radius": r} or
    {"shape": "polygon", "points": [[x, y], ...]}; an optional "clearance": c makes plots draw a
    dashed outline of the shape grown by c plus the robot's footprint radius.
    """

    grid: Any = None
    shapes: list[dict[str, Any]] = field(default_factory=list)
    landmarks: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))

    def as_dict(self) -> dict[str, Any]:
        """The JSON form a result.json carries, so a saved run redraws without its world."""
        from navfw.arrays import pack
        grid = None
        if self.grid is not None:
            g = self.grid
            grid = {"xmin": float(g.xmin), "ymin": float(g.ymin), "resolution": float(g.resolution),
                    "blocked": pack(g.blocked, "bool"),
                    "cost": None if g.cost is None else pack(g.cost, "float32")}
        return {"grid": grid, "shapes": list(self.shapes),
                "landmarks": pack(np.reshape(self.landmarks, (-1, 2)), "float64")}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "WorldDrawing":
        from navfw.arrays import unpack
        from navfw.occupancy import OccupancyGrid
        grid = None
        g = d.get("grid")
        if g is not None:
            cost = None if g.get("cost") is None else unpack(g["cost"], dtype=float)
            grid = OccupancyGrid(unpack(g["blocked"], dtype=bool), float(g["xmin"]), float(g["ymin"]),
                                 float(g["resolution"]), cost)
        return cls(grid, list(d.get("shapes") or []),
                   unpack(d.get("landmarks"), dtype=float).reshape(-1, 2))


@dataclass(frozen=True)
class TerrainPieces:
    """A world's terrain as pieces of constant cost, what compiled integrators (the OMPL terrain
    objective) integrate exactly: a grid's cost layer (`kind` "grid", `grid` an OccupancyGrid
    with `cost`), or scene regions (`kind` "regions", `regions` with `.shape` and `.cost`, the
    highest cost winning where they overlap, 1 outside them)."""

    kind: str
    grid: Any = None
    regions: tuple[Any, ...] = ()


@dataclass(frozen=True)
class Contact:
    """Where a motion first touches an obstacle: fraction t in [0, 1] of the segment, and what."""

    t: float
    obstacle: str


@dataclass(frozen=True)
class Case:
    """A named query built into a world, with the world parameters it implies."""

    start: Point
    goal: Point
    world_params: dict[str, Any] = field(default_factory=dict)
    description: str = ""


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


@dataclass
class FinishedRun:
    """What a metric reads of one finished run: the evaluated path (the smoothed one when a
    smoother ran), every plan, the drive, the world and the robot's footprint."""

    world: Any
    path: np.ndarray
    plan: "Plan"
    footprint: Footprint
    #: The initial plan and every replan (a drive's plans), in order.
    plans: list["Plan"] = field(default_factory=list)
    #: The driven trajectory, rows [t, x, y, theta]; None for a plan-only run.
    trajectory: np.ndarray | None = None
    goal: Pose | None = None
    #: The robot's smallest turning radius (0 for robots that turn on the spot or no robot).
    turning_radius: float = 0.0
    _memo: dict[str, Any] = field(default_factory=dict, repr=False)

    def memo(self, key: str, compute: Any) -> Any:
        """`compute()` once per run and key (metrics share e.g. the interpolated path)."""
        if key not in self._memo:
            self._memo[key] = compute()
        return self._memo[key]

    @property
    def solved(self) -> bool:
        """Whether the run has a path to measure (a solved plan with at least one row)."""
        return bool(self.plan.solved and len(self.path))


@dataclass
class Smoothed:
    """A smoother's answer: the path to use, and what happened (`kept`: the input was kept,
    `message` says why or what changed)."""

    path: np.ndarray
    kept: bool = False
    message: str = ""
    #: Seconds spent smoothing, and of it in world queries (motion and pose checks).
    time_s: float = 0.0
    collision_time_s: float = 0.0
