"""OMPL's control-based planners (ompl.control RRT, KPIECE1, EST) driving navfw's robot models.

A plan is a control sequence: (v, w) commands held for whole robot time steps, found by
propagating the run's robot (or `planner.robot`) through its own noise-free `step`. The plan's
path is the state after every step ([x, y, theta] rows) and `stats.controls` lists the commands
as [v, w, steps]: replayed open loop through the robot with zero noise they reach the goal
region. OMPL 2.0.1's Python wheel declares SST and PDST but binds no constructor for them, so
they cannot be created from Python and are not offered (docs/se2.md).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from navfw import errors
from navfw.interfaces import Planner, PlannerParams
from navfw.params import param
from navfw.ompl import control as ompl_control
from navfw.ompl import discovery, logbridge, readout, seeding
from navfw.ompl.query import Budget
from navfw.types import Plan, PlanDrawing, PlanStats, PlanStatus, Problem


@dataclass(frozen=True)
class ControlParams(PlannerParams):
    """Budget, robot model, command box and goal region of the control planners."""

    time_limit: float = param(30.0, "wall-clock safety cap in seconds, well above the default "
                              "iteration budget's time (a run it ends is not reproducible: "
                              "stopped_by says which budget ended it)", low=1e-6)
    iterations: int | None = param(15_000, "stop after this many iterations (deterministic with "
                                   "--seed; the default takes 2-4 s on a quiet machine, at "
                                   "4,200-6,900 iterations/s; none = the time limit only, not "
                                   "reproducible)", type=int, low=1, optional=True)
    robot: str | None = param(None, "robot model to propagate (a robot plugin name with its "
                              "default parameters; none = the run's robot, else unicycle)", type=str)
    v_max: float | None = param(None, "largest commanded speed in m/s (none = the robot's cap, "
                                "else 0.5)", type=float, low=1e-6)
    w_max: float | None = param(None, "largest commanded turn rate in rad/s (none = the robot's "
                                "cap, else v_max / turning radius, else 1.5)", type=float, low=1e-6)
    reverse: bool = param(False, "allow negative speeds (if the robot can reverse)")
    min_steps: int = param(1, "shortest control duration in robot time steps", low=1)
    max_steps: int = param(30, "longest control duration in robot time steps (slow robots such "
                           "as diffdrive need long controls to get anywhere)", low=1)
    goal_tolerance: float | None = param(None, "goal region radius in metres (none = 0.1 m, or "
                                         "the world's resolution when coarser)", type=float, low=1e-6)
    heading_tolerance: float = param(0.3, "goal heading tolerance in radians (goals with a "
                                     "heading only)", low=1e-6, high=math.pi)
    goal_bias: float | None = param(None, "probability of sampling the goal (none = OMPL: 0.05; "
                                    "control-rrt only: the wheel binds no setter for the others)",
                                    type=float, low=0.0, high=1.0)


class ControlPlanner(Planner):
    """Base of the control planners: robot model, control query, budget and plan readout."""

    Params: ClassVar[type] = ControlParams
    #: The class name in ompl.control.
    ompl_class: ClassVar[str] = ""

    def __init__(self, **params: Any) -> None:
        super().__init__(**params)
        if self.params.min_steps > self.params.max_steps:
            raise errors.ParameterError(f"{self.label()}.min_steps ({self.params.min_steps}) is "
                                        f"above max_steps ({self.params.max_steps})")
        self.run_robot: Any = None

    @classmethod
    def conformance(cls) -> Any:
        """How `navfw check` runs it: an iteration budget under a time limit that cannot bind
        (so a seed reproduces the plan); the kit's "solves" checks want the goal point itself."""
        from navfw.conformance import CheckOptions

        why = ("a control plan ends in the goal region (goal_tolerance), not on the goal point; "
               "tests/test_se2_ompl.py replays control plans open loop into the region instead")
        return CheckOptions(params={"iterations": 3000, "time_limit": 120.0, "goal_tolerance": 0.3},
                            skip={slug: why for slug in (
                                "solves-open", "solves-wall-gap", "solves-wall-gap-disc",
                                "solves-wall-gap-box")})

    def use_robot(self, robot: Any) -> None:
        """The run's robot: the model propagated unless planner.robot names another."""
        self.run_robot = robot

    def short_plan_advice(self) -> str:
        """A control plan ends in its goal region: a smaller one brings it closer."""
        return "a smaller planner.goal_tolerance"

    def query_terms(self, problem: Problem) -> tuple[Any, float, float, Any]:
        """(robot model, start heading, goal tolerance, command limits) of a query: the start's
        heading else the robot's, the parameter's tolerance else max(0.1 m, the world's cell)."""
        p = self.params
        robot = self.model()
        heading = problem.start.theta
        if heading is None:
            heading = robot.heading
        tolerance = p.goal_tolerance if p.goal_tolerance is not None else \
            max(0.1, problem.world.default_resolution)
        limits = ompl_control.limits_of(robot, p.v_max, p.w_max, p.reverse, p.min_steps, p.max_steps)
        return robot, heading, tolerance, limits

    def model(self) -> Any:
        """The noise-free robot model the plan is made for."""
        from navfw import registry

        if self.params.robot is not None:
            robot = registry.create("robot", self.params.robot)
        elif self.run_robot is not None:
            robot = self.run_robot
        else:
            robot = registry.create("robot", "unicycle")
        return ompl_control.noise_free(robot)

    def solve(self, problem: Problem) -> Plan:
        problem.world.queries(problem.footprint)   # compiled queries: loaded before the clock
        started = time.perf_counter()
        ob, _, _ = discovery.modules()
        from ompl import control as oc

        p = self.params
        robot, heading, tolerance, limits = self.query_terms(problem)
        seed_info = seeding.seed_rng(problem.seed)
        query = ompl_control.build_control_query(problem, robot, limits, heading, tolerance,
                                                 p.heading_tolerance)
        planner = getattr(oc, self.ompl_class)(query.si)
        try:
            if p.goal_bias is not None:
                if not hasattr(planner, "setGoalBias"):
                    raise errors.ParameterError(f"{self.label()}.goal_bias: the installed OMPL's "
                                                f"control {self.ompl_class} binds no setGoalBias()")
                planner.setGoalBias(p.goal_bias)
            reserve = min(0.1 * p.time_limit, 0.2)
            budget = Budget(p.time_limit - reserve - (time.perf_counter() - started),
                            p.iterations, query.counters)
            try:
                planner.setProblemDefinition(query.pdef)
                planner.setup()
                status = planner.solve(ob.PlannerTerminationCondition(budget))
            except Exception as exc:
                raise errors.PluginCrashed(f"{self.label()} (OMPL control {self.ompl_class}) raised "
                                           f"{type(exc).__name__}: {exc}") from exc
            finally:
                logbridge.forward_log()
            query.counters.raise_recorded(f"{problem.world.label()} or robot {robot.name!r}",
                                          self.label())
            if budget.stopped_by == "planner" and status.getStatus().name == "EXACT_SOLUTION":
                budget.stopped_by = "solution"      # the planner ended itself on its solution
            plan = self._to_plan(status.getStatus().name, query, planner, budget, robot, limits)
        finally:
            planner.clear()
            query.pdef.clearSolutionPaths()
            query.pdef.clearStartStates()
            query.pdef.clearGoal()
        plan.stats.time_s = time.perf_counter() - started
        plan.stats.extra.update(seed_info)
        return plan

    def _to_plan(self, ompl_status: str, query: ompl_control.ControlQuery, planner: Any,
                 budget: Budget, robot: Any, limits: ompl_control.ControlLimits) -> Plan:
        vertices, edges = readout.planner_graph(query.si, planner)   # read through the space
        stats = PlanStats(expanded=len(vertices), collision_checks=query.counters.pose_checks,
                          motion_checks=query.counters.motions, graph_states=len(vertices),
                          iterations=budget.iterations_run,
                          collision_time_s=query.counters.query_time())
        stats.extra.update(ompl_planner=f"control.{self.ompl_class}", ompl_status=ompl_status,
                           stopped_by=budget.stopped_by, space="control", robot_model=robot.name,
                           motion_check="world (every propagation step)",
                           control_dt=query.dt, v_range=[limits.v_min, limits.v_max],
                           w_max=limits.w_max)
        drawing = PlanDrawing(edges=vertices[edges] if len(edges) else np.empty((0, 2, 2)),
                              vertices=vertices)
        pdef = query.pdef
        words = f"{self.params.time_limit:g} s" + (
            f" / {self.params.iterations} iterations" if self.params.iterations else "") + \
            f" (stopped by {budget.stopped_by.replace('_', ' ')})"
        if not pdef.hasSolution():
            return Plan(PlanStatus.TIMEOUT if ompl_status == "TIMEOUT" else PlanStatus.NO_PATH,
                        stats=stats, drawing=drawing,
                        message=f"OMPL control {self.ompl_class} found no control sequence "
                                f"({ompl_status.lower()}) within {words}")
        controls, rows = ompl_control.solution_controls(query, pdef.getSolutionPath())
        stats.extra["controls"] = controls
        stats.extra["duration_s"] = sum(c[2] for c in controls) * query.dt
        cost = float(np.sum(np.hypot(*np.diff(rows[:, :2], axis=0).T))) if len(rows) > 1 else 0.0
        if not pdef.hasExactSolution():
            gap = float(pdef.getSolutionDifference())
            stats.extra.update(approximate=True, goal_gap=gap)
            return Plan(PlanStatus.APPROXIMATE, rows, cost, stats, drawing,
                        f"OMPL control {self.ompl_class} only came within {gap:.3g} m of the goal "
                        f"region within {words}")
        return Plan(PlanStatus.SOLVED, rows, cost, stats, drawing)
