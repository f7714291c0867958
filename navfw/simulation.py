"""The simulation loop: drives the robot through a plan's waypoints (or a plan session's) and
records the drive in the run's result."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navfw import contract, errors, interrupts
from navfw.footprint import Disc
from navfw.interfaces import Estimator, PlanSession
from navfw.noise import streams
from navfw.pipeline import Pipeline, thresholds
from navfw.pose import Pose
from navfw.results import RunResult
from navfw.tracking.errors import heading_error
from navfw.types import Command, DriveSetup, Plan, Point, Problem, RobotState, Target

_INF = math.inf
#: At most this many estimator snapshots are kept per run (see Simulation._snapshot).
MAX_SNAPSHOTS = 100


class Simulation:
    """Drives the robot through the waypoints of a plan or a planning session."""

    def __init__(self, p: Pipeline, problem: Problem, plan: Plan, result: RunResult) -> None:
        assert p.robot is not None and p.controller is not None and p.estimator is not None
        self.p = p
        self.robot, self.controller, self.estimator = p.robot, p.controller, p.estimator
        self.problem = problem
        self.footprint = problem.footprint
        #: How many of x, y, theta the collision checks read (the heading turns a polygon).
        self._pose_width = 2 if isinstance(self.footprint, Disc) else 3
        self.plan = plan
        self.result = result
        self.noise = streams(p.config.seed, ("robot", "estimator"))
        self.dt = self.robot.dt
        self.max_steps = int(math.ceil(p.config.max_time / self.dt))
        self.stall_steps = max(1, int(math.ceil(p.config.stall_time / self.dt)))
        self.wp_threshold, self.goal_threshold = thresholds(p)
        # A start pose's heading wins over the robot's `heading` parameter (its default).
        start = Pose.of(p.start)
        self.state = contract.state(self.robot, "initial_state",
                                    self.robot.initial_state(start.point, start.theta))
        self.estimate = contract.state(self.estimator, "reset", self.estimator.reset(
            p.world, self.robot, self.state, self.noise["estimator"]))
        self.steps = 0
        self.t = 0.0
        self.trajectory: list[tuple[float, float, float, float]] = [(0.0, self.state.x, self.state.y, self.state.theta)]
        self.estimates: list[tuple[float, float, float, float]] = [(0.0, self.estimate.x, self.estimate.y, self.estimate.theta)]
        self.reached = 0
        # Snapshots only for estimators that draw something (0 = none, the truth estimator).
        self.snapshots: list[tuple[float, np.ndarray]] = []
        draws = type(self.estimator).snapshot is not Estimator.snapshot
        self.snapshot_steps = max(1, int(round(p.config.snapshot_every / self.dt))) if draws else 0
        self._snapshot_interval = self.snapshot_steps * self.dt
        self._next_snapshot = 0.0
        if draws:
            self._snapshot(0.0)

    def drive(self) -> None:
        """Run the mode's waypoint loop, then record the outcome in the result."""
        status, message = "reached", ""
        self.controller.reset()
        setup = DriveSetup(self.p.world, self.robot, self.footprint, Pose.of(self.p.goal),
                           self.goal_threshold, self.wp_threshold)
        call_plugin(self.controller, lambda: self.controller.begin_drive(setup))
        try:
            if self.p.mode == "follow":
                self._follow()
            else:
                self._interleave()
            status, message = self._final_leg()
        except _RunEnded as end:
            status, message = end.status, end.message
        except errors.PlanningFailed as exc:
            status = {errors.PlannerStuck: "stuck", errors.PlannerTimedOut: "timeout"}.get(type(exc), "no_path")
            message = str(exc)
        self._record(status, message)

    def _follow(self) -> None:
        path = self.plan.path
        for k in range(1, len(path)):
            self._leg(tuple(path[k]), path[k:], final=False)

    def _interleave(self) -> None:
        session: PlanSession = self.p.planner.session(self.problem, self.plan)
        self.session = session
        passed: Point | None = None
        while True:
            before = (session.replans, len(session.plans))
            # A waypoint the controller passed (tracking the path) counts as reached: the
            # session continues from it instead of replanning from the corner the robot cut.
            position = passed if passed is not None else self.estimate.position
            try:
                waypoint = call_plugin(self.p.planner, lambda: session.next_waypoint(position))
            finally:
                self._log_replans(session, before)
            if waypoint is None:
                return
            passed = waypoint if self._leg(waypoint, session.remaining_path(), final=False) else None

    def _log_replans(self, session: PlanSession, before: tuple[int, int]) -> None:
        """Note the trajectory index of every replan the last session call made (for animations)."""
        new_replans, new_plans = session.replans - before[0], len(session.plans) - before[1]
        for k in range(max(new_replans, new_plans)):
            self.result.replan_log.append({"step": len(self.trajectory) - 1, "t": self.t,
                                           "plan": before[1] + k if k < new_plans else None})

    def _final_leg(self) -> tuple[str, str]:
        goal = self.p.goal
        self._leg(goal, None, final=True)
        return "reached", ""

    def _leg(self, target_point: Point, rest: np.ndarray | None, final: bool) -> bool:
        """Drive until the estimate is within the threshold of `target_point`.

        Returns True when the controller declared the waypoint passed instead (and the robot
        was not perturbed afterwards)."""
        interrupts.raise_if_pending()      # a Ctrl-C that native code swallowed (navfw.interrupts)
        threshold = self.goal_threshold if final else self.wp_threshold
        target = _target(target_point, rest, final, self.p.goal)
        tx, ty = target.point
        robot, controller, estimator = self.robot, self.controller, self.estimator
        noise_robot, noise_est = self.noise["robot"], self.noise["estimator"]
        dt = self.dt
        state, estimate = self.state, self.estimate
        traj, ests = self.trajectory, self.estimates
        leg_start = len(traj) - 1
        self.result.waypoint_log.append([leg_start, tx, ty])
        # A path-tracking controller may declare an intermediate waypoint passed (cut corners).
        passes = controller.passed if controller.tracks_path and not final and rest is not None else None
        snap_steps = self.snapshot_steps
        d = best = math.hypot(tx - estimate.x, ty - estimate.y)
        since_best = 0
        steps, t = self.steps, self.t
        max_steps, stall_steps = self.max_steps, self.stall_steps
        append_traj, append_est, hypot = traj.append, ests.append, math.hypot
        command_of, step, update = controller.command, robot.step, estimator.update
        maneuvering = controller.maneuvering
        unchecked = True                      # the first step's answers are checked (navfw.contract)
        while d > threshold or maneuvering():
            if steps >= max_steps:
                self._sync(state, estimate, steps, t)
                self._check_collisions(leg_start)
                raise _RunEnded("stuck", self._stall_message(
                    f"no convergence within max_time={self.p.config.max_time:g} s of simulated time",
                    state, estimate, target, threshold, best))
            command = command_of(estimate, target, dt)
            if unchecked:
                contract.command(controller, command)
            state = step(state, command, noise_robot)
            if unchecked:
                contract.state(robot, "step", state)
            estimate = update(state, command, noise_est)
            if unchecked:
                contract.state(estimator, "update", estimate)
                unchecked = False
            steps += 1
            if not steps & 1023:
                interrupts.raise_if_pending()   # a Ctrl-C native code swallowed mid-leg
            t = steps * dt
            append_traj((t, state.x, state.y, state.theta))
            append_est((t, estimate.x, estimate.y, estimate.theta))
            d = hypot(tx - estimate.x, ty - estimate.y)
            if not d < _INF:                  # nan or inf: the state diverged
                traj.pop()
                ests.pop()
                self._sync(self._last_finite(), self._last_finite(estimates=True), steps - 1, t - dt)
                raise _RunEnded("diverged", f"the robot's state became non-finite at t={t:.1f} s "
                                f"(x={state.x}, y={state.y}, theta={state.theta}); check the robot's "
                                "and controller's gains and limits")
            if snap_steps and steps % snap_steps == 0:
                self._snapshot(t)
            if passes is not None and passes(estimate, target):
                break
            if d < best - 1e-9 or maneuvering():     # backing away on purpose is no stall
                best, since_best = d, 0
            else:
                since_best += 1
                if since_best >= stall_steps:
                    self._sync(state, estimate, steps, t)
                    self._check_collisions(leg_start)
                    where = "the goal" if self._at_goal(target) else "waypoint"
                    raise _RunEnded("stuck", self._stall_message(
                        f"the robot stopped converging on {where} ({tx:g}, {ty:g}), closest "
                        f"{best:.4f} m (threshold {threshold:g} m)",
                        state, estimate, target, threshold, best))
        self._sync(state, estimate, steps, t)
        self._check_collisions(leg_start)
        if not final:
            self.reached += 1
            return self._maybe_perturb() is False and d > threshold
        return False

    def _stall_message(self, what: str, state: RobotState, estimate: RobotState, target: Target,
                       threshold: float, closest: float) -> str:
        """A stuck run's message: what happened, why (the plan's short end, else the
        controller's reason, else the robot's), and the one or two remedies that apply."""
        controller = self.controller
        why = self._short_plan_note(target, threshold)
        if why is None:
            why = (call_plugin(controller, lambda: controller.stall_reason(estimate, target))
                   or self.robot.stall_reason(state, target.point))
        remedies = self._remedies(estimate, target, closest)
        return (what + (f": {why}" if why else "")
                + (f". Remedies: {'; or '.join(remedies)}" if remedies else ""))

    def _remedies(self, estimate: RobotState, target: Target, closest: float) -> list[str]:
        """At most two changes to this run that would let the robot arrive: for a car, a path
        follower (or the path ahead for one); the planner's own for a plan that ends short; else
        the controller's; and a threshold the robot met."""
        controller, planner = self.controller, self.p.planner
        car = self.robot.turning_radius > 0
        # A planner session that hands one waypoint at a time (astar-online): no path ahead.
        one_at_a_time = not self._at_goal(target) and (target.path is None or len(target.path) < 2)
        found: list[str] = []
        if car and not controller.tracks_path:
            se2 = self.plan.path.ndim == 2 and self.plan.path.shape[1] == 3
            found.append(f"a path follower, --controller {'pose-pursuit' if se2 else 'pure-pursuit'}"
                         + (" --mode follow" if one_at_a_time else "")
                         + " (a car cannot turn onto waypoints this close)")
        elif car and one_at_a_time:
            found.append("--mode follow (the follower then sees the path ahead, not one waypoint "
                         "at a time)")
        elif target.final and self._plan_gap() > self.goal_threshold and planner.short_plan_advice():
            found.append(planner.short_plan_advice())
        else:
            found += call_plugin(controller, lambda: controller.stall_advice(estimate, target))[:1]
        need = math.ceil(closest * 1000.0) / 1000.0
        if target.final:
            found.append(f"--goal-threshold {need:g} or more")
        elif self._at_goal(target):       # the plan's last point: both legs end on the goal
            found.append(f"--waypoint-threshold {need:g} --goal-threshold {need:g} or more")
        else:
            found.append(f"--waypoint-threshold {need:g} or more")
        return found[:2]

    def _at_goal(self, target: Target) -> bool:
        """Whether `target` is the goal (the final leg, or the plan's last point on it)."""
        return target.final or math.dist(target.point, tuple(self.p.goal[:2])) <= 1e-9

    def _plan_gap(self) -> float:
        """How far the plan's last point is from the goal (m; 0 without a path)."""
        path = self.plan.path
        return math.dist(tuple(path[-1][:2]), tuple(self.p.goal[:2])) if len(path) else 0.0

    def _short_plan_note(self, target: Target, threshold: float) -> str | None:
        """On the final leg of a plan that ends short of the goal (a control planner stops in
        its goal region), the reason; else None."""
        gap = self._plan_gap()
        if not target.final or gap <= threshold:
            return None
        return (f"the plan itself ends {gap:.4f} m from the goal ({self.p.planner.label()} stops "
                "within its goal region)")

    def _last_finite(self, estimates: bool = False) -> RobotState:
        """The last recorded pose (the state before it became non-finite)."""
        t, x, y, theta = (self.estimates if estimates else self.trajectory)[-1]
        return RobotState(x, y, theta, 0.0, 0.0, {})

    def _snapshot(self, t: float) -> None:
        """Keep the estimator's snapshot; past MAX_SNAPSHOTS, keep every other one and double the
        interval, so a long run's result stays small."""
        if t + 1e-9 < self._next_snapshot:
            return
        cloud = self.estimator.snapshot()
        if cloud is not None:
            self.snapshots.append((t, np.array(cloud, dtype=float)))
        if len(self.snapshots) > MAX_SNAPSHOTS:
            del self.snapshots[1::2]
            self._snapshot_interval *= 2
        self._next_snapshot = t + self._snapshot_interval

    def _sync(self, state: RobotState, estimate: RobotState, steps: int, t: float) -> None:
        self.state, self.estimate, self.steps, self.t = state, estimate, steps, t

    def _check_collisions(self, leg_start: int) -> None:
        points = np.array(self.trajectory[leg_start:])[:, 1:1 + self._pose_width]
        hit = self.p.world.trajectory_collision(points, self.footprint)
        if hit is not None:
            index, what = hit
            cut = leg_start + index
            del self.trajectory[cut + 1:]
            del self.estimates[cut + 1:]
            t, x, y, theta = self.trajectory[cut]
            self._stop_at(cut, x, y, theta, t)
            self.result.collision = {"t": t, "x": x, "y": y, "obstacle": what}
            raise _RunEnded("collision", f"the robot hit {what} at t={t:.1f} s, ({x:.3f}, {y:.3f})")

    def _stop_at(self, index: int, x: float, y: float, theta: float, t: float) -> None:
        """End the run at trajectory row `index` (a collision): time, steps and pose are the
        ones of that row, so summary, record and trajectory agree."""
        s = self.state
        self.state = RobotState(x, y, theta, s.v, s.w, dict(s.extra))
        self.t = t
        self.steps = sum(1 for k in range(1, index + 1) if self.trajectory[k][0] > self.trajectory[k - 1][0])

    def _maybe_perturb(self) -> bool:
        """Apply the configured perturbation if this is its waypoint; whether it did."""
        pert = self.p.config.perturb
        if pert is None or self.reached != pert.after:
            return False
        s = self.state
        moved = RobotState(s.x + pert.dx, s.y + pert.dy, s.theta, s.v, s.w, dict(s.extra))
        self.state = moved
        # One sensing update at the new pose, without motion: the truth estimator jumps with
        # the robot; a filter has to relocalise from its measurements.
        self.estimate = self.estimator.update(moved, Command(0.0, 0.0), self.noise["estimator"])
        self.trajectory.append((self.t, moved.x, moved.y, moved.theta))
        self.estimates.append((self.t, self.estimate.x, self.estimate.y, self.estimate.theta))
        self.result.events.append({"t": self.t, "kind": "perturb", "after_waypoint": pert.after,
                                   "dx": pert.dx, "dy": pert.dy})
        pose = np.array([[moved.x, moved.y, moved.theta][:self._pose_width]])
        hit = self.p.world.trajectory_collision(pose, self.footprint)
        if hit is not None:
            self.result.collision = {"t": self.t, "x": moved.x, "y": moved.y, "obstacle": hit[1]}
            raise _RunEnded("collision", f"the perturbation moved the robot to ({moved.x:.3f}, "
                                         f"{moved.y:.3f}), where it hits {hit[1]}")
        return True

    def _record(self, status: str, message: str) -> None:
        r = self.result
        session = getattr(self, "session", None)
        r.status = status
        r.message = message
        r.trajectory = np.array(self.trajectory)
        estimates = np.array(self.estimates)
        # Estimates identical to the truth (e.g. the truth estimator) are not recorded twice.
        if not np.array_equal(estimates[:, 1:4], r.trajectory[:, 1:4]):
            r.estimates = estimates
            errors_m = np.hypot(*(r.estimates[:, 1:3] - r.trajectory[:, 1:3]).T)
            r.estimation_error = {"mean": float(errors_m.mean()), "max": float(errors_m.max()),
                                  "final": float(errors_m[-1])}
        r.snapshots = list(self.snapshots)
        r.replans = session.replans if session is not None else 0
        if session is not None:
            r.replan_plans = list(session.plans)
            r.total_expanded = session.expanded
        r.waypoints_reached = self.reached
        r.sim_time = self.t
        r.steps = self.steps
        r.goal_error = math.dist((self.state.x, self.state.y), Pose.of(self.p.goal).point)
        r.final_heading = float(self.state.theta)
        goal_theta = getattr(self.p.goal, "theta", None)
        if goal_theta is not None:
            r.heading_error = heading_error(self.state.theta, goal_theta)


def _target(point: Any, rest: np.ndarray | None, final: bool, goal: Any) -> Target:
    """The controller's target: (x, y) points in `path` as in 0.1, an SE(2) plan's rows in
    `poses`, and the heading wanted at the point (the plan's, or the goal's on the final leg)."""
    poses = None
    heading = getattr(goal, "theta", None) if final else None
    if rest is not None:
        rest = np.asarray(rest, dtype=float)
        if rest.ndim == 2 and rest.shape[1] == 3:
            poses, rest = rest, rest[:, :2]
    if not final and len(point) == 3:
        heading = float(point[2])
    return Target((float(point[0]), float(point[1])), rest, final, poses, heading)


class _RunEnded(Exception):
    def __init__(self, status: str, message: str) -> None:
        super().__init__(message)
        self.status, self.message = status, message


def call_plugin(plugin: Any, fn):
    """Call into a plugin; an unexpected exception becomes PluginCrashed naming the plugin."""
    try:
        return fn()
    except errors.NavfwError:
        raise
    except Exception as exc:
        raise errors.PluginCrashed(crash_text(exc, plugin)) from exc


def crash_text(exc: Exception, default: Any) -> str:
    """"world 'hw0' raised ValueError: ..." (the plugin whose method raised, see navfw.blame)."""
    from navfw.blame import crash_message

    return crash_message(exc, default)[0]
