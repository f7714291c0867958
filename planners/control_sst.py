"""control-sst: navfw's own Stable Sparse RRT on the robot model the OMPL control planners use.

OMPL 2.0.1's Python wheel declares `ompl.control.SST` but binds no constructor ("no
constructor defined!"), so this is SST itself (navfw/control/sst.py) with the control
planners' parameters, robot model, command box and goal region: the propagation is the robot's
own `step` with zero noise, a plan is a control sequence `stats.controls = [[v, w, steps], ...]`
whose open-loop replay reproduces `path` exactly. Unlike the OMPL control planners it keeps
improving its solution until the budget ends (set `iterations` for a reproducible run).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from navfw import errors
from navfw.params import param
from navfw.ompl.control_planner import ControlParams, ControlPlanner
from navfw.ompl import control as robot_model
from navfw.control.sst import SSTSettings, search
from navfw.types import Plan, PlanDrawing, PlanStats, PlanStatus, Problem, RobotState


@dataclass(frozen=True)
class SSTParams(ControlParams):
    """The control planners' parameters plus SST's two radii."""

    delta_bn: float = param(0.4, "best-near selection radius (m, heading counted as 0.5 m per "
                            "radian): the cheapest active node this close to a sample is extended",
                            low=1e-6)
    delta_s: float = param(0.1, "witness (pruning) radius: of the nodes this close to a witness "
                           "only the cheapest stays active", low=1e-6)
    goal_bias: float | None = param(0.05, "probability of sampling the goal pose", type=float,
                                    low=0.0, high=1.0)


class ControlSST(ControlPlanner):
    """Stable Sparse RRT (Li, Littlefield & Bekris 2016): robot-model propagations, improving plans.

    A sparse tree of robot-model propagations whose best solution improves with the budget."""

    Params = SSTParams
    ompl_class = ""                      # not an OMPL planner (the wheel cannot construct SST)

    def solve(self, problem: Problem) -> Plan:
        started = time.perf_counter()
        p = self.params
        robot, heading, tolerance, limits = self.query_terms(problem)
        settings = SSTSettings(
            delta_bn=p.delta_bn, delta_s=p.delta_s, goal_bias=float(p.goal_bias or 0.0),
            iterations=p.iterations, time_limit=p.time_limit - (time.perf_counter() - started),
            v_min=limits.v_min, v_max=limits.v_max, w_max=limits.w_max,
            min_steps=limits.min_steps, max_steps=limits.max_steps,
            goal_tolerance=tolerance, heading_tolerance=p.heading_tolerance)
        start = robot.initial_state(problem.start, heading)
        step = robot.step
        noise = robot_model.ZERO_NOISE
        collision = problem.world.collision
        footprint = problem.footprint
        from navfw.pose import Pose

        def propagate(state: RobotState, command: Any) -> RobotState:
            return step(state, command, noise)

        spent = [0.0]                   # seconds in world queries (PlanStats.collision_time_s)
        clock = time.perf_counter

        def collides(x: float, y: float, theta: float) -> Any:
            t = clock()
            try:
                return collision(Pose(x, y, theta), footprint)
            finally:
                spent[0] += clock() - t

        rng = np.random.default_rng(int(problem.seed))
        goal = (float(problem.goal[0]), float(problem.goal[1]), problem.goal.theta)
        searching = time.perf_counter() - started     # the curve counts from the plan's start
        try:
            found = search(start, propagate, collides, problem.world.bounds, goal, settings, rng,
                           robot_model.motion_blocked(problem))
        except (KeyboardInterrupt, errors.NavfwError):
            raise
        except Exception as exc:
            raise errors.PluginCrashed(f"{problem.world.label()} or robot {robot.name!r} raised "
                                       f"{type(exc).__name__} while {self.label()} was planning: "
                                       f"{exc}") from exc
        found.cost_curve = [(t + searching, c) for t, c in found.cost_curve]
        plan = self._sst_plan(found, robot, start, limits, problem)
        plan.stats.time_s = time.perf_counter() - started
        plan.stats.collision_time_s = spent[0]
        plan.stats.extra["seed"] = int(problem.seed)
        return plan

    def _sst_plan(self, found: Any, robot: Any, start: RobotState,
                  limits: robot_model.ControlLimits, problem: Problem) -> Plan:
        stats = PlanStats(expanded=found.nodes_added, collision_checks=found.collision_checks,
                          motion_checks=found.motion_checks, graph_states=len(found.vertices),
                          iterations=found.iterations, cost_curve=found.cost_curve)
        stats.extra.update(planner="navfw SST (Li, Littlefield & Bekris 2016)",
                           stopped_by=found.stopped_by, space="control", robot_model=robot.name,
                           control_dt=float(robot.dt), v_range=[limits.v_min, limits.v_max],
                           w_max=limits.w_max, delta_bn=self.params.delta_bn,
                           delta_s=self.params.delta_s, witnesses=found.witnesses,
                           nodes_pruned=found.nodes_pruned, cost_history=found.cost_history)
        v = found.vertices
        drawing = PlanDrawing(edges=np.stack([v[found.edges[:, 0]], v[found.edges[:, 1]]], axis=1)
                              if len(found.edges) else np.empty((0, 2, 2)), vertices=v)
        budget = f"{self.params.time_limit:g} s" + (
            f" / {self.params.iterations} iterations" if self.params.iterations else "") + \
            f" (stopped by {found.stopped_by.replace('_', ' ')})"
        if not found.controls:
            return Plan(PlanStatus.TIMEOUT if found.stopped_by == "time_limit" else PlanStatus.NO_PATH,
                        stats=stats, drawing=drawing,
                        message=f"{self.label()}: no motion came closer to the goal than the "
                                f"start within {budget}")
        states = robot_model.replay(robot, start, found.controls)
        rows = np.array([(s.x, s.y, s.theta) for s in states], dtype=float)
        stats.extra["controls"] = found.controls
        stats.extra["duration_s"] = sum(c[2] for c in found.controls) * float(robot.dt)
        length = float(np.sum(np.hypot(*np.diff(rows[:, :2], axis=0).T)))
        if not found.solved:
            stats.extra.update(approximate=True, goal_gap=found.goal_gap)
            return Plan(PlanStatus.APPROXIMATE, rows, length, stats, drawing,
                        f"{self.label()} only came within {found.goal_gap:.3g} m of the goal "
                        f"region within {budget}")
        if not math.isclose(length, found.cost, rel_tol=1e-9, abs_tol=1e-9):
            raise errors.PluginCrashed(f"{self.label()}: the replayed controls have length "
                                       f"{length:.9g}, the search's cost was {found.cost:.9g}")
        return Plan(PlanStatus.SOLVED, rows, length, stats, drawing)
