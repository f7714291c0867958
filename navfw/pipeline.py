"""Run configuration and building: what a run is made of (RunConfig) and the plugins built from it.

`build` turns a RunConfig into a Pipeline of validated plugin instances and the resolved query
(all bad input is reported here, before any planning); navfw.simulation drives it and
navfw.runner ties the two together.
"""

from __future__ import annotations

import math

from dataclasses import dataclass, field, replace
from typing import Any

from navfw import errors, registry
from navfw.interfaces import Controller, Estimator, Planner, Robot, Smoother, World
from navfw.kinds import DEFAULT_PLUGINS, RUN_KINDS
from navfw.pose import Pose
from navfw.types import Point, Problem

MODES = ("plan", "follow", "interleave")


@dataclass(frozen=True)
class PluginChoice:
    """A plugin picked by name, with the parameters the user set (defaults fill the rest).

    `name` may also be a plugin class (registered under its name if no name refers to it yet,
    see navfw.register) or a configured instance (its parameters under the given ones); the
    choice then holds the name, so `result.json` records a name as for any plugin. The kind is
    the base class's (a class is resolved when the choice is made)."""

    name: str
    params: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if isinstance(self.name, str):
            return
        plugin = self.name
        kind = getattr(plugin, "kind", None)
        if kind not in registry.GROUPS:
            raise errors.BadInput(f"a plugin choice takes a plugin name, class or instance, not "
                                  f"{plugin!r}")
        object.__setattr__(self, "name", registry.name_of(kind, plugin))
        if not isinstance(plugin, type):
            object.__setattr__(self, "params", {**plugin.get_params(), **self.params})

    @classmethod
    def of(cls, choice: Any) -> "PluginChoice | None":
        """A choice from a PluginChoice, a name, a plugin class or instance (None stays None)."""
        if choice is None or isinstance(choice, PluginChoice):
            return choice
        return cls(choice)


@dataclass(frozen=True)
class Perturb:
    """Displace the robot by (dx, dy) right after it reaches its `after`-th waypoint."""

    after: int
    dx: float
    dy: float


@dataclass(frozen=True)
class RunConfig:
    """Everything that determines a run; with the same config and seed, the same result."""

    world: PluginChoice = PluginChoice(DEFAULT_PLUGINS["world"])
    planner: PluginChoice = PluginChoice(DEFAULT_PLUGINS["planner"])
    robot: PluginChoice | None = None
    controller: PluginChoice | None = None
    estimator: PluginChoice | None = None
    case: str | None = None
    start: Point | None = None
    goal: Point | None = None
    mode: str | None = None
    seed: int = 0
    perturb: Perturb | None = None
    waypoint_threshold: float | None = None
    goal_threshold: float | None = None
    max_time: float = 20000.0
    stall_time: float = 120.0
    #: Simulated seconds between estimator snapshots (e.g. particle clouds) kept for the plot.
    snapshot_every: float = 5.0
    #: The disc planned for in a plan-only run without a robot (a robot plans for its own
    #: footprint: give it `radius` or `footprint` parameters instead).
    radius: float = 0.0
    #: A path smoother applied to the plan before the drive (navfw.smoothing), or None.
    smoother: PluginChoice | None = None
    #: Parameters of metric plugins by metric name (the others keep their defaults).
    metric_params: dict[str, dict[str, Any]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        # A plugin may be given as a name, a class or an instance where a PluginChoice goes.
        for kind in (*RUN_KINDS, "smoother"):
            given = getattr(self, kind, None)
            choice = PluginChoice.of(given)
            if choice is not given:
                object.__setattr__(self, kind, choice)


@dataclass
class Pipeline:
    """The configured plugin instances of one run, and the resolved query."""

    config: RunConfig
    world: World
    planner: Planner
    robot: Robot | None
    controller: Controller | None
    estimator: Estimator | None
    start: Point
    goal: Point
    mode: str
    smoother: Smoother | None = None

    def inputs(self) -> dict[str, Any]:
        """Every input after defaults, enough to repeat the run."""
        c = self.config
        chosen = {kind: getattr(self, kind) for kind in RUN_KINDS}
        d: dict[str, Any] = {kind: (None if obj is None else {"name": obj.name, "params": obj.get_params()})
                             for kind, obj in chosen.items()}
        waypoint_threshold, goal_threshold = thresholds(self)
        d.update(case=c.case, start=Pose.of(self.start).as_list(), goal=Pose.of(self.goal).as_list(),
                 mode=self.mode,
                 seed=c.seed,
                 perturb=None if c.perturb is None else [c.perturb.after, c.perturb.dx, c.perturb.dy],
                 waypoint_threshold=waypoint_threshold, goal_threshold=goal_threshold,
                 max_time=c.max_time, stall_time=c.stall_time, snapshot_every=c.snapshot_every)
        if c.radius:        # a plan-only run's disc (absent otherwise: older results lack it)
            d["radius"] = c.radius
        if self.smoother is not None:
            d["smoother"] = {"name": self.smoother.name, "params": self.smoother.get_params()}
        if c.metric_params:
            d["metrics"] = {name: dict(values) for name, values in c.metric_params.items()}
        return d

    @property
    def turning_radius(self) -> float:
        """The turning radius the plan is held to: the planner's `turning_radius` parameter when
        set, else the robot's (0: no bound)."""
        planned = float(getattr(self.planner.params, "turning_radius", 0.0) or 0.0)
        if planned > 0.0:
            return planned
        return float(self.robot.turning_radius) if self.robot is not None else 0.0


def build(config: RunConfig, *, world: World | None = None) -> Pipeline:
    """Create and validate every plugin of a run (all bad input is reported before any work).

    `world` is an already-built instance of `config.world` (the bench reuses one per process,
    with its cached grids); it is used as it is for explicit start/goal queries."""
    if config.mode is not None and config.mode not in MODES:
        raise errors.BadInput(f"unknown mode {config.mode!r}; modes: {', '.join(MODES)}")
    if isinstance(config.seed, bool) or not isinstance(config.seed, int) or config.seed < 0:
        raise errors.BadInput(f"seed must be a non-negative integer, got {config.seed!r}")
    if not (isinstance(config.radius, (int, float)) and math.isfinite(config.radius)
            and config.radius >= 0):
        raise errors.BadInput(f"radius must be a non-negative number, got {config.radius!r}")
    if config.radius and (config.robot is not None or config.mode not in (None, "plan")
                          or config.controller is not None):
        raise errors.BadInput("radius is the disc of a plan-only run without a robot; a robot "
                              "plans for its own footprint: set robot.radius or robot.footprint")
    world_cls = registry.load("world", config.world.name)
    world_params = dict(config.world.params)
    start, goal = config.start, config.goal
    case_name = config.case
    if (start is None) != (goal is None):
        raise errors.BadInput("give both --start and --goal, or neither")
    if start is None:
        case_name = case_name or world_cls.default_case
        if case_name is None:
            raise errors.BadInput(f"world {config.world.name!r} has no built-in cases; "
                                  "give --start X,Y and --goal X,Y")
    elif case_name is not None:
        raise errors.BadInput("give either --case or --start/--goal, not both")
    given_world, world = world, None
    if case_name is not None:
        cases = world_cls.cases
        if not cases:   # cases a world reads from its file (a scene's [[case]] tables)
            world = world_cls(**world_params)
            cases = getattr(world, "cases", None) or {}
        if not cases:
            raise errors.UnknownCase(f"world {config.world.name!r} has no built-in cases (so no "
                                     f"case {case_name!r}); give --start X,Y and --goal X,Y")
        if case_name not in cases:
            raise errors.UnknownCase(
                f"world {config.world.name!r} has no case {case_name!r}"
                f"{_suggest(case_name, cases)} (cases: {', '.join(cases)})")
        case = cases[case_name]
        start, goal = case.start, case.goal
        if case.world_params:
            world_params = {**case.world_params, **world_params}
            world = None
    if world is None:
        world = given_world if given_world is not None and case_name is None else world_cls(**world_params)
    planner = registry.create("planner", config.planner.name, **config.planner.params)
    mode = config.mode or ("interleave" if config.controller is not None else "plan")
    if mode == "plan" and (config.controller is not None or config.estimator is not None):
        unused = [f"{kind} {c.name!r}" for kind, c in (("controller", config.controller),
                                                        ("estimator", config.estimator)) if c is not None]
        raise errors.BadInput(f"mode 'plan' drives no robot, so the {' and '.join(unused)} would be "
                              "ignored: drop it (and its --set), or use --mode follow or interleave")
    robot = controller = estimator = None
    if mode != "plan" or config.robot is not None:
        rc = config.robot or PluginChoice(DEFAULT_PLUGINS["robot"])
        robot = registry.create("robot", rc.name, **rc.params)
        planner.use_robot(robot)            # kinematic planners model the run's robot
    if mode != "plan":
        cc = config.controller or PluginChoice(DEFAULT_PLUGINS["controller"])
        controller = registry.create("controller", cc.name, **cc.params)
        ec = config.estimator or PluginChoice(DEFAULT_PLUGINS["estimator"])
        estimator = registry.create("estimator", ec.name, **ec.params)
    planner = _with_robot_params(planner, robot, config.planner)
    config = replace(config, case=case_name)
    start, goal = Pose.of(start), Pose.of(goal)
    for name, values in config.metric_params.items():    # unknown metric or parameter: bad input now
        registry.create("metric", name, **values)
    pipeline = Pipeline(config, world, planner, robot, controller, estimator, start, goal, mode)
    if config.smoother is not None:
        pipeline.smoother = build_smoother(config.smoother, pipeline.turning_radius)
    return pipeline


def build_smoother(choice: PluginChoice, turning_radius: float) -> Smoother:
    """The smoother of `choice`, with the run's turning radius where it declares a
    `turning_radius` parameter left at 0 (= "the robot's"), as planners get it."""
    params = dict(choice.params)
    declared = {s.name for s in registry.load("smoother", choice.name).param_specs()}
    if turning_radius > 0.0 and "turning_radius" in declared and not float(params.get("turning_radius", 0) or 0):
        params["turning_radius"] = turning_radius
    return registry.create("smoother", choice.name, **params)


def _with_robot_params(planner: Planner, robot: Robot | None, choice: PluginChoice) -> Planner:
    """The planner, rebuilt with the parameters it takes from the robot (`Planner.robot_params`,
    e.g. a kinematic planner's turning radius) that the user did not set, so the result records
    what it planned with."""
    if robot is None:
        return planner
    taken = {k: v for k, v in planner.robot_params(robot).items() if k not in choice.params}
    if not taken:
        return planner
    rebuilt = registry.create("planner", choice.name, **{**choice.params, **taken})
    rebuilt.use_robot(robot)                # as build() did for the planner it replaces
    return rebuilt


def problem_of(p: Pipeline) -> Problem:
    """The planning query of a pipeline: its start, goal and seed, and the footprint it plans
    and is judged for (the robot's; without a robot the config's disc). `navfw run`, bench,
    compare, suites and the Python API all build their Problem here."""
    footprint = p.robot.footprint if p.robot is not None else None
    return Problem(p.world, Pose.of(p.start), Pose.of(p.goal), float(p.config.radius),
                   p.config.seed, footprint)


def thresholds(p: Pipeline) -> tuple[float, float]:
    """(waypoint, goal) reach distances: the run's own, else the world's `arrival_threshold`."""
    auto = float(p.world.arrival_threshold)
    wp = p.config.waypoint_threshold if p.config.waypoint_threshold is not None else auto
    goal = p.config.goal_threshold if p.config.goal_threshold is not None else auto
    return wp, goal


def _suggest(word: str, options: Any) -> str:
    from navfw.params import suggest
    return suggest(word, list(options))
