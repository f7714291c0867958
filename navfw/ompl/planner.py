"""OMPL's geometric planners as navfw planners: RRT*, PRM and every other one the wheel exposes.

Each named planner (rrtstar, prm, ...) declares its important OMPL parameters; every other
scalar setter the installed OMPL class has (found by introspection, see navfw.ompl.discovery.tunables)
is accepted too, so `--set planner.<name>=...` reaches all of OMPL's knobs. The generic `ompl`
planner reaches any geometric planner class of the installed OMPL by `--set planner.algorithm=...`.
OMPL itself is imported only when a planner is built or run.
"""

from __future__ import annotations

import contextlib
import math
import time
from dataclasses import dataclass, fields
from typing import Any, ClassVar

import numpy as np

from navfw import errors, interrupts, terrain_integral
from navfw.interfaces import Planner, PlannerParams
from navfw.sessions import PathSession, PlanSession
from navfw.params import ParamSpec, as_dict, build, param, specs, unknown_message
from navfw.pose import Pose
from navfw.types import Plan, PlanDrawing, PlanStats, PlanStatus, Point, Problem
from navfw.ompl import callbacks, discovery, logbridge, progress, readout, roadmap, seeding, spaces
from navfw.ompl import query as omplquery


@dataclass(frozen=True)
class OmplParams(PlannerParams):
    """Budget and behaviour shared by every OMPL planner."""

    time_limit: float = param(10.0, "wall-clock safety cap in seconds, well above the default "
                              "iteration budget's time (a run it ends is not reproducible: "
                              "stopped_by says which budget ended it)", low=1e-6)
    iterations: int | None = param(None, "stop after this many iterations (deterministic with "
                                   "--seed; none = the time limit only)", type=int, low=1)
    simplify: bool = param(False, "run OMPL's path simplifier (deterministic simplifyMax) and "
                           "use the simplified path; both costs are reported")
    allow_approximate: bool = param(False, "accept a path that ends short of the goal as solved")
    resolution: float | None = param(None, "motion-check step in metres on worlds without a "
                                     "motion query (none = half the world's resolution)",
                                     type=float, low=1e-6)
    space: str = param("r2", "state space: r2 (position only), se2 (position + heading, turns "
                       "on the spot), dubins (forward arcs of turning_radius), reeds-shepp "
                       "(forward and reverse arcs); see docs/se2.md", choices=spaces.SPACES)
    turning_radius: float | None = param(None, "minimum turning radius in metres for dubins and "
                                         "reeds-shepp (none = the robot's)", type=float, low=0.0)


#: Parameters navfw handles itself (never handed to an OMPL setter).
_COMMON = frozenset(f.name for f in fields(OmplParams)) | {"milestones"}

_RANGE = "maximum length of one extension in metres (none = OMPL: 20% of the world's extent)"
_GOAL_BIAS = "probability of sampling the goal (none = OMPL: 0.05)"
_REWIRE = "scale of the rewiring radius / k (none = OMPL: 1.1)"


def _opt(help_text: str, kind: type, low: float | None = 0.0, high: float | None = None) -> Any:
    return param(None, help_text, type=kind, low=low, high=high)


def iterations(default: int) -> Any:
    """The `iterations` parameter with a planner's own default budget: about as many iterations
    as 1 s allows on a quiet 2-core machine (docs/planners.md has the rates), so a default run
    is reproducible from its seed and time_limit is only the safety cap."""
    return param(default, "stop after this many iterations (deterministic with --seed; the "
                 "default takes about 1 s on a quiet machine; none = the time limit only, not "
                 "reproducible)", type=int, low=1, optional=True)


class OmplPlanner(Planner):
    """Base of the OMPL planners: budget, seeding, validity, plan mapping, interleaved mode."""

    Params: ClassVar[type] = OmplParams
    #: The class name in ompl.geometric.
    ompl_class: ClassVar[str] = ""

    def __init__(self, **params: Any) -> None:
        declared = {s.name for s in specs(self.Params)}
        own = {k: v for k, v in params.items() if k in declared}
        extra = {k: v for k, v in params.items() if k not in declared}
        self.params = build(self.Params, own, owner=self.label())
        self.ompl_name = self.resolve_class_name()
        cls = discovery.planner_class(self.ompl_name, self.label())
        #: PRM and PRM*: driven from this thread (navfw.ompl.roadmap), never through their
        #: own solve(), whose helper thread deadlocks with Python callbacks.
        self.roadmap = discovery.polls_from_helper_thread(cls)
        tunables = discovery.tunables(cls)
        self.ompl_settings: dict[str, Any] = {}
        for name, value in as_dict(self.params).items():
            if name in _COMMON or name == "algorithm" or value is None:
                continue
            if name not in tunables:
                raise errors.ParameterError(
                    f"{self.label()}.{name}: the installed OMPL {self.ompl_name} has no "
                    f"set{''.join(w.title() for w in name.split('_'))}()")
            self.ompl_settings[name] = value
        for name, value in extra.items():
            if name not in tunables:
                valid = list(specs(self.Params)) + [t.spec() for n, t in tunables.items()
                                                    if n not in declared]
                raise errors.ParameterError(unknown_message(self.label(), name, valid))
            self.ompl_settings[name] = tunables[name].spec().convert(value, self.label())

        self.robot: Any = None
        spaces.check_planner_fits(spaces.SpaceChoice(self.params.space), self.ompl_name,
                                  self.label())

    def resolve_class_name(self) -> str:
        """The OMPL class this planner runs."""
        return self.ompl_class

    def use_robot(self, robot: Any) -> None:
        """The run's robot: its turning radius and initial heading serve the oriented spaces."""
        self.robot = robot
        self._run_start: tuple[float, float] | None = None

    def robot_params(self, robot: Any) -> dict[str, Any]:
        """The robot's turning radius when `turning_radius` is unset (the dubins spaces')."""
        if self.params.turning_radius or robot.turning_radius <= 0.0:
            return {}
        return {"turning_radius": robot.turning_radius}

    def cannot_plan_for(self, robot: Any) -> str | None:
        """A curved space (dubins, reeds-shepp) with no turning radius from the parameter or
        the robot (one that turns on the spot) cannot be searched."""
        return spaces.turning_radius_refusal(self.params.space, self.params.turning_radius, robot)

    def space_choice(self) -> spaces.SpaceChoice:
        """The state space to search, with its turning radius resolved (BadInput when none)."""
        kind = self.params.space
        return spaces.SpaceChoice(kind, spaces.resolve_turning_radius(
            kind, self.params.turning_radius, self.robot, self.label()))

    def start_heading(self, start: Any) -> float | None:
        """The heading the robot starts the run with, for the run's first plan from a start pose
        without one; None (any heading) for other starts, such as an interleaved run's replans
        from wherever the robot is (its heading there is not known to the planner)."""
        if self.robot is None:
            return None
        first = getattr(self, "_run_start", None)
        if first is None:
            self._run_start = first = (float(start[0]), float(start[1]))
        if (float(start[0]), float(start[1])) != first:
            return None
        return self.robot.heading

    @classmethod
    def conformance(cls) -> Any:
        """How `navfw check` runs it: on an iteration budget (a time limit that cannot bind), so
        a seed reproduces the path."""
        from navfw.conformance import CheckOptions

        budget = {"iterations": 400, "time_limit": 60.0}
        if "num_samples" in {s.name for s in specs(cls.Params)}:
            # FMT's batch: an iteration is polled per sample, so the budget covers the batch.
            budget.update(num_samples=300, iterations=1500)
        return CheckOptions(params=budget)

    @classmethod
    def param_specs(cls) -> tuple[ParamSpec, ...]:
        """Declared parameters, then every other scalar OMPL setter of the installed class."""
        declared = specs(cls.Params)
        if not cls.ompl_class:
            return declared
        try:
            tunables = discovery.tunables(discovery.planner_class(cls.ompl_class, cls.label()))
        except errors.PluginLoadError:
            return declared
        names = {s.name for s in declared}
        return declared + tuple(t.spec() for n, t in tunables.items() if n not in names)

    def get_params(self) -> dict[str, Any]:
        values = as_dict(self.params)
        values.update(self.ompl_settings)
        return values

    def warm_up(self, world: Any) -> None:
        """Build the terrain objective's per-world caches before the timed plan (a bench parent
        before forking; `solve` calls it before starting its clock): the known-cost cell mask
        and the compiled integral, whose numba kernel takes about half a second to load.
        Nothing for oriented spaces (they plan on length). The world's fast collision
        queries (World.queries) load their compiled kernels here too."""
        world.queries()
        if world.has_terrain and not spaces.SpaceChoice(self.params.space).oriented:
            callbacks.PlainTerrain.of(world)
            callbacks.CompiledTerrain.of(world)

    # ---------------------------------------------------------------------------- planning

    def solve(self, problem: Problem) -> Plan:
        self.warm_up(problem.world)      # before the clock: a no-op once the caches exist
        # the footprint's queries (a verdict raster, packed shapes), built once per world
        problem.world.queries(problem.footprint if self.space_choice().oriented
                              else problem.planar_footprint)
        started = time.perf_counter()
        cls = discovery.planner_class(self.ompl_name, self.label())
        choice = self.space_choice()
        seed_info = seeding.seed_rng(problem.seed)
        query = omplquery.build_query(problem, self.params.resolution, choice,
                                         self.start_heading(problem.start))
        planner = cls(query.si)
        try:
            return self._run(planner, cls, query, problem, started, seed_info)
        finally:
            readout.release(query, planner)

    def _run(self, planner: Any, cls: type, query: omplquery.OmplQuery, problem: Problem,
             started: float, seed_info: dict[str, Any]) -> Plan:
        ob, _, _ = discovery.modules()
        self._configure(planner, cls)
        # time_limit bounds the whole call: OMPL gets what setup left, minus a reserve for
        # reading back the path and the tree (PlannerData of a big PRM roadmap takes ~0.1 s).
        limit = self.params.time_limit
        reserve = min(0.1 * limit, 0.2)
        budget = omplquery.Budget(limit - reserve - (time.perf_counter() - started),
                               self.params.iterations, query.counters)
        try:
            planner.setProblemDefinition(query.pdef)
            planner.setup()
            curve = progress.CostCurve(planner, started) if progress.has_best_cost(planner) \
                else None
            budget.progress = curve
            solve_started = time.perf_counter()
            with _ctrl_c_stops(query.counters):
                if self.roadmap:
                    status_name = self._drive_roadmap(planner, query, budget, started)
                else:
                    status_name = planner.solve(ob.PlannerTerminationCondition(budget)) \
                        .getStatus().name
            solve_s = time.perf_counter() - solve_started
        except Exception as exc:  # OMPL throws std::exception as RuntimeError etc.
            raise errors.PluginCrashed(
                f"{self.label()} (OMPL {self.ompl_name}) raised {type(exc).__name__}: {exc}") from exc
        finally:
            logbridge.forward_log()
        query.counters.raise_recorded(problem.world.label(), self.label(), " in a collision query")
        if budget.stopped_by == "planner" and status_name == "EXACT_SOLUTION":
            budget.stopped_by = "solution"      # the planner ended itself on its solution
        plan = self._to_plan(status_name, query, planner, budget, problem)
        if curve is not None:
            plan.stats.cost_curve = curve.finish()
        elif self.roadmap:
            run = self._roadmap_run
            plan.stats.cost_curve = list(run.cost_curve)
            plan.stats.extra.update(roadmap_rounds=run.rounds, roadmap_checks=run.checks,
                                    roadmap_check_s=run.check_s)
        plan.stats.time_s = time.perf_counter() - started
        plan.stats.extra.update(seed_info, solve_s=solve_s)
        return plan

    def _drive_roadmap(self, planner: Any, query: omplquery.OmplQuery,
                       budget: omplquery.Budget, started: float) -> str:
        """PRM / PRM*: grown in this thread by navfw.ompl.roadmap; its status name."""
        read = spaces.reader(query.choice, query.si.getStateSpace()) \
            if query.choice.oriented else None
        run = roadmap.drive(planner, query, budget, milestones=getattr(self.params, "milestones", None),
                            started=started, read=read)
        self._roadmap_run = run
        return run.status

    def _configure(self, planner: Any, cls: type) -> None:
        tunables = discovery.tunables(cls)
        for name, value in self.ompl_settings.items():
            t = tunables[name]
            try:
                getattr(planner, t.setter)(t.type(value))
            except Exception as exc:
                raise errors.ParameterError(
                    f"{self.label()}.{name}={value!r}: OMPL {self.ompl_name}.{t.setter} refused it: "
                    f"{exc}") from exc

    def _to_plan(self, ompl_status: str, query: omplquery.OmplQuery, planner: Any,
                 budget: omplquery.Budget, problem: Problem) -> Plan:
        p = self.params
        pdef = query.pdef
        read = spaces.reader(query.choice, query.si.getStateSpace()) if query.choice.oriented else None
        curve_step = 0.25 * query.choice.turning_radius if query.choice.kind in spaces.CURVED else 0.0
        vertices, edges, *curves = readout.planner_graph(query.si, planner, read, curve_step)
        stats = PlanStats(expanded=len(vertices), collision_checks=query.counters.pose_checks,
                          motion_checks=query.checked_motions(), graph_states=len(vertices),
                          iterations=budget.iterations_run,
                          collision_time_s=query.counters.query_time())
        stats.extra.update(ompl_planner=self.ompl_name, ompl_status=ompl_status,
                           stopped_by=budget.stopped_by, objective=query.objective_name,
                           motion_check=query.motion_check, space=query.choice.kind)
        if query.choice.turning_radius:
            stats.extra["turning_radius"] = query.choice.turning_radius
        drawing = _drawing(vertices, edges, curves[0] if curves else None)
        if not pdef.hasSolution():
            status = PlanStatus.TIMEOUT if ompl_status in ("TIMEOUT", "APPROXIMATE_SOLUTION") \
                else PlanStatus.NO_PATH
            if ompl_status == "INVALID_START":
                status = PlanStatus.INVALID_START
            elif ompl_status == "INVALID_GOAL":
                status = PlanStatus.INVALID_GOAL
            return Plan(status, stats=stats, drawing=drawing,
                        message=f"OMPL {self.ompl_name} found no path ({ompl_status.lower()}) "
                                f"within {_budget_words(p, budget)}")
        path = pdef.getSolutionPath()
        if query.choice.oriented:
            return self._oriented_plan(path, query, stats, drawing, problem, budget)
        raw = readout.path_points(path, query.si.getStateSpace())
        chosen = self._chosen_path(path, query, stats)
        if p.simplify:
            stats.extra["raw_waypoints"] = len(raw)
        points = raw if chosen is path else readout.path_points(chosen, query.si.getStateSpace())
        cost = stats.extra["raw_cost" if chosen is path else "simplified_cost"]
        approximate = bool(pdef.hasApproximateSolution()) and not pdef.hasExactSolution()
        repaired = _repair_start(points, problem)
        if repaired is not None:
            points, cost = repaired, _path_cost(repaired, problem)
            stats.extra["path_repaired"] = ("OMPL's path did not begin at the start; the free "
                                            "straight motion from the start was prepended")
        if math.dist(points[0], problem.start) > 1e-9 and approximate:
            # AORRTC's best approximate path can be its goal tree's: no path from the start.
            return Plan(PlanStatus.TIMEOUT, stats=stats, drawing=drawing,
                        message=f"OMPL {self.ompl_name} found no path from the start within "
                                f"{_budget_words(p, budget)} (its closest approach grows from the goal)")
        if math.dist(points[0], problem.start) > 1e-9:
            return Plan(PlanStatus.NO_PATH, stats=stats, drawing=drawing,
                        message=f"OMPL {self.ompl_name} returned a path that does not begin at the "
                                f"start (it begins at {points[0]})")
        waypoints = np.array(points, dtype=float).reshape(-1, 2)
        return self._solution(waypoints, cost, stats, drawing, pdef, budget, approximate,
                              "m from the goal")

    def _chosen_path(self, path: Any, query: omplquery.OmplQuery, stats: PlanStats) -> Any:
        """The path to report: OMPL's, or with planner.simplify its simplifyMax'd copy unless
        that costs more (OMPL's vertex reduction is geometric: under a terrain objective it can
        make the cost worse); records raw_cost, simplified_cost and cost_used."""
        raw_cost = float(path.cost(query.objective).value())
        stats.extra["raw_cost"] = raw_cost
        chosen = path
        if self.params.simplify:
            from ompl import geometric as og

            simplified = og.PathGeometric(path)
            og.PathSimplifier(query.si, query.pdef.getGoal(), query.objective).simplifyMax(simplified)
            stats.extra["simplified_cost"] = float(simplified.cost(query.objective).value())
            if stats.extra["simplified_cost"] <= raw_cost:
                chosen = simplified
        stats.extra["cost_used"] = "simplified" if chosen is not path else "raw"
        return chosen

    def _oriented_plan(self, path: Any, query: omplquery.OmplQuery, stats: PlanStats,
                       drawing: PlanDrawing, problem: Problem, budget: omplquery.Budget) -> Plan:
        """An SE(2) / Dubins / Reeds-Shepp solution as rows [x, y, theta] along its curves."""
        pdef = query.pdef
        chosen = self._chosen_path(path, query, stats)
        rows = readout.pose_rows(chosen, query.si.getStateSpace(), spaces.reader(query.choice, query.si.getStateSpace()),
                                query.check_step,
                                query.choice.turning_radius if query.choice.kind == "reeds-shepp" else 0.0,
                                curve_radius=query.choice.turning_radius if query.choice.kind in ("dubins", "reeds-shepp") else 0.0)
        hit = _first_invalid_row(rows, problem)
        if hit is not None:
            stats.extra["invalid_row"] = hit
            return Plan(PlanStatus.NO_PATH, stats=stats, drawing=drawing,
                        message=f"OMPL {self.ompl_name}'s path passes a pose that collides "
                                f"(row {hit} at {tuple(np.round(rows[hit], 4))}) between its "
                                f"sampled motion checks; lower planner.resolution")
        stats.extra["readout_step"] = query.check_step
        cost = float(np.sum(np.hypot(*np.diff(rows[:, :2], axis=0).T))) if len(rows) > 1 else 0.0
        if math.dist(rows[0, :2], problem.start) > 1e-9:
            return Plan(PlanStatus.NO_PATH, stats=stats, drawing=drawing,
                        message=f"OMPL {self.ompl_name} returned a path that does not begin at the "
                                f"start (it begins at {tuple(rows[0, :2])})")
        approximate = bool(pdef.hasApproximateSolution()) and not pdef.hasExactSolution()
        return self._solution(rows, cost, stats, drawing, pdef, budget, approximate,
                              "from the goal pose")

    def _solution(self, path: np.ndarray, cost: float, stats: PlanStats, drawing: PlanDrawing,
                  pdef: Any, budget: omplquery.Budget, approximate: bool, gap_words: str) -> Plan:
        """The Plan of a path that begins at the start: solved, or for an approximate solution
        approximate (solved with allow_approximate), its gap to the goal recorded."""
        if not approximate:
            return Plan(PlanStatus.SOLVED, path, cost, stats, drawing)
        gap = float(pdef.getSolutionDifference())
        stats.extra.update(approximate=True, goal_gap=gap)
        if self.params.allow_approximate:
            return Plan(PlanStatus.SOLVED, path, cost, stats, drawing,
                        f"approximate solution accepted (ends {gap:.3g} {gap_words})")
        return Plan(PlanStatus.APPROXIMATE, path, cost, stats, drawing,
                    f"OMPL {self.ompl_name} only reached {gap:.3g} {gap_words} within "
                    f"{_budget_words(self.params, budget)}; set planner.allow_approximate=true "
                    "to accept it")

    def session(self, problem: Problem, initial: Plan) -> PlanSession:
        return SamplingSession(self, problem, initial)


@contextlib.contextmanager
def _ctrl_c_stops(counters: Any) -> Any:
    """While OMPL solves, Ctrl-C is recorded instead of raised: a KeyboardInterrupt raised
    where no callback of ours catches it would cross OMPL's C++ frames. The budget sees the
    record at its next poll and stops the planner; it is raised once solve() has returned."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_sigint(signum: int, frame: Any) -> None:
        if counters.error is None:
            counters.error = KeyboardInterrupt()

    if interrupts.pending():           # one that native code swallowed before the solve
        on_sigint(signal.SIGINT, None)
    previous = signal.signal(signal.SIGINT, on_sigint)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _first_invalid_row(rows: np.ndarray, problem: Problem) -> int | None:
    """The index of the first returned pose whose footprint collides, or None: a last guard
    asked of the world directly (its fast queries, World.queries, which answer as `collision`;
    no OMPL state is allocated from Python for it)."""
    free = problem.world.queries(problem.footprint).pose_free
    for i, (x, y, theta) in enumerate(rows.tolist()):
        if not free(x, y, theta):
            return i
    return None


def _repair_start(points: list[tuple[float, float]], problem: Problem) -> list[tuple[float, float]] | None:
    """Work around OMPL 2.0.1 AORRTC, which returns [goal, goal] when the straight start-goal
    motion is free: a path that does not begin at the start gets the start prepended when the
    world says that motion is free (then consecutive duplicates are dropped). None: no repair."""
    if math.dist(points[0], problem.start) <= 1e-9:
        return None
    world = problem.world
    if not world.motion_free(problem.start, Pose(*points[0]), problem.planar_footprint):
        return None
    out = [problem.start]
    for p in points:
        if math.dist(p, out[-1]) > 1e-12:
            out.append(p)
    if len(out) == 1:
        out.append(problem.start)
    return out


def _path_cost(points: list[tuple[float, float]], problem: Problem) -> float:
    """The objective's cost of a polyline, computed in navfw (length, or the terrain integral:
    `world.terrain_segment_cost`, exact for grid and FCL worlds)."""
    world = problem.world
    if world.has_terrain:
        return terrain_integral.path_terrain_cost(world.terrain_segment_cost, points)
    return sum(math.dist(a, b) for a, b in zip(points, points[1:]))


def _drawing(vertices: np.ndarray, edges: np.ndarray, curves: np.ndarray | None = None) -> PlanDrawing:
    """The tree or roadmap to draw: straight edges, or `curves` (segments along each edge's
    Dubins / Reeds-Shepp curve) where the planner connected states by curves."""
    if curves is not None:
        return PlanDrawing(edges=curves, vertices=vertices)
    return PlanDrawing(edges=vertices[edges] if len(edges) else np.empty((0, 2, 2)), vertices=vertices)


def _budget_words(p: OmplParams, budget: omplquery.Budget) -> str:
    text = f"{p.time_limit:g} s"
    if p.iterations is not None:
        text += f" / {p.iterations} iterations"
    if getattr(p, "milestones", None) is not None:
        text += f" / {p.milestones} milestones"
    return text + f" (stopped by {budget.stopped_by.replace('_', ' ')})"


class SamplingSession(PathSession):
    """Interleaved mode for sampling planners: follow the path, and replan from the robot's
    actual position when it has been displaced or the rest of its path is no longer free."""

    def next_waypoint(self, position: Point) -> Point | None:
        expected = tuple(self.path[min(self.index, len(self.path)) - 1][:2])   # rows may carry theta
        if self.displaced(position, expected) or not self.remaining_free(position):
            if math.dist(position, self.problem.goal) <= self.tolerance:
                return None
            self.replan(position)
        if self.index >= len(self.path):
            return None
        waypoint = (float(self.path[self.index][0]), float(self.path[self.index][1]))
        self.index += 1
        return waypoint

    def remaining_free(self, position: Point) -> bool:
        """Whether the motions from `position` through the remaining waypoints are free."""
        world, footprint = self.problem.world, self.problem.planar_footprint
        points = ([Pose.of(position)] + [Pose(p[0], p[1]) for p in self.path[self.index:]]
                  + [self.problem.goal])
        return all(world.motion_free(a, b, footprint) for a, b in zip(points, points[1:]))


def named_planners() -> dict[str, type[OmplPlanner]]:
    """OMPL class name -> the named navfw planner class wrapping it (for tests and docs; the
    catalogue navfw.planners.ompl_geometric must be imported for its classes to be listed)."""
    return {cls.ompl_class: cls for cls in OmplPlanner.__subclasses__() if cls.ompl_class}
