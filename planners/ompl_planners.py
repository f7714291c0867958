"""OMPL's geometric planners as navfw planners: RRT*, PRM and every other one the wheel exposes.

Each named planner (rrtstar, prm, ...) declares its important OMPL parameters; every other
scalar setter the installed OMPL class has (found by introspection, see ompl_bridge.tunables)
is accepted too, so `--set planner.<name>=...` reaches all of OMPL's knobs. The generic `ompl`
planner reaches any geometric planner class of the installed OMPL by `--set planner.algorithm=...`.
OMPL itself is imported only when a planner is built or run.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, fields
from typing import Any, ClassVar

import numpy as np

from navfw import errors
from navfw.interfaces import PathSession, Planner, PlannerParams, PlanSession
from navfw.params import ParamSpec, as_dict, build, param, specs, unknown_message
from navfw.pose import Pose
from navfw.types import Plan, PlanDrawing, PlanStats, PlanStatus, Point, Problem
from navfw.planners import ompl_bridge as bridge


@dataclass(frozen=True)
class OmplParams(PlannerParams):
    """Budget and behaviour shared by every OMPL planner."""

    time_limit: float = param(1.0, "wall-clock budget in seconds (not reproducible on its own; "
                              "add iterations for bit-identical runs)", low=1e-6)
    iterations: int | None = param(None, "stop after this many iterations (deterministic with "
                                   "--seed; none = the time limit only)", type=int, low=1)
    simplify: bool = param(False, "run OMPL's path simplifier (deterministic simplifyMax) and "
                           "use the simplified path; both costs are reported")
    allow_approximate: bool = param(False, "accept a path that ends short of the goal as solved")
    resolution: float | None = param(None, "motion-check step in metres on worlds without a "
                                     "motion query (none = half the world's resolution)",
                                     type=float, low=1e-6)


_COMMON = frozenset(f.name for f in fields(OmplParams))

_RANGE = "maximum length of one extension in metres (none = OMPL: 20% of the world's extent)"
_GOAL_BIAS = "probability of sampling the goal (none = OMPL: 0.05)"
_REWIRE = "scale of the rewiring radius / k (none = OMPL: 1.1)"


def _opt(help_text: str, kind: type, low: float | None = 0.0, high: float | None = None) -> Any:
    return param(None, help_text, type=kind, low=low, high=high)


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
        cls = bridge.planner_class(self.ompl_name, self.label())
        self.threaded = bridge.polls_from_helper_thread(cls)
        if self.threaded and self.params.iterations is not None:
            raise errors.ParameterError(
                f"{self.label()}.iterations: OMPL {self.ompl_name} polls its termination condition "
                "from a helper thread, where a Python iteration counter would deadlock; it stops "
                "on time_limit only (so its runs are not bit-reproducible)")
        tunables = bridge.tunables(cls)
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

    def resolve_class_name(self) -> str:
        """The OMPL class this planner runs."""
        return self.ompl_class

    @classmethod
    def param_specs(cls) -> tuple[ParamSpec, ...]:
        """Declared parameters, then every other scalar OMPL setter of the installed class."""
        declared = specs(cls.Params)
        if not cls.ompl_class:
            return declared
        try:
            tunables = bridge.tunables(bridge.planner_class(cls.ompl_class, cls.label()))
        except errors.PluginLoadError:
            return declared
        names = {s.name for s in declared}
        return declared + tuple(t.spec() for n, t in tunables.items() if n not in names)

    def get_params(self) -> dict[str, Any]:
        values = as_dict(self.params)
        values.update(self.ompl_settings)
        return values

    # ---------------------------------------------------------------------------- planning

    def solve(self, problem: Problem) -> Plan:
        started = time.perf_counter()
        cls = bridge.planner_class(self.ompl_name, self.label())
        if self.threaded and problem.world.has_terrain:
            raise errors.BadInput(
                f"{self.label()}: OMPL {self.ompl_name} evaluates the objective on a helper thread, "
                "where navfw's Python terrain-cost objective would deadlock; use rrtstar, "
                "bitstar or fmt on worlds with terrain costs")
        seed_info = bridge.seed_rng(problem.seed)
        query = bridge.build_query(problem, self.params.resolution)
        planner = cls(query.si)
        try:
            return self._run(planner, cls, query, problem, started, seed_info)
        finally:
            bridge.release(query, planner)

    def _run(self, planner: Any, cls: type, query: bridge.OmplQuery, problem: Problem,
             started: float, seed_info: dict[str, Any]) -> Plan:
        ob, _, _ = bridge.modules()
        self._configure(planner, cls)
        # time_limit bounds the whole call: OMPL gets what setup left, minus a reserve for
        # reading back the path and the tree (PlannerData of a big PRM roadmap takes ~0.1 s).
        limit = self.params.time_limit
        reserve = min(0.1 * limit, 0.2)
        budget = bridge.Budget(limit - reserve - (time.perf_counter() - started),
                               self.params.iterations, query.counters)
        try:
            planner.setProblemDefinition(query.pdef)
            planner.setup()
            if self.threaded:
                left = max(0.0, budget.deadline - time.perf_counter())
                condition = ob.timedPlannerTerminationCondition(left)
                budget.stopped_by = "time_limit_or_solution"
            else:
                condition = ob.PlannerTerminationCondition(budget)
            solve_started = time.perf_counter()
            status = planner.solve(condition)
            solve_s = time.perf_counter() - solve_started
        except Exception as exc:  # OMPL throws std::exception as RuntimeError etc.
            raise errors.PluginCrashed(
                f"{self.label()} (OMPL {self.ompl_name}) raised {type(exc).__name__}: {exc}") from exc
        finally:
            bridge.forward_log()
        exc = query.counters.error
        if isinstance(exc, KeyboardInterrupt):
            raise exc
        if exc is not None:
            raise errors.PluginCrashed(
                f"{problem.world.label()} raised {type(exc).__name__} in a collision query while "
                f"{self.label()} was planning: {exc}") from exc
        plan = self._to_plan(status.getStatus().name, query, planner, budget, problem)
        plan.stats.time_s = time.perf_counter() - started
        plan.stats.extra.update(seed_info, solve_s=solve_s)
        return plan

    def _configure(self, planner: Any, cls: type) -> None:
        tunables = bridge.tunables(cls)
        for name, value in self.ompl_settings.items():
            t = tunables[name]
            try:
                getattr(planner, t.setter)(t.type(value))
            except Exception as exc:
                raise errors.ParameterError(
                    f"{self.label()}.{name}={value!r}: OMPL {self.ompl_name}.{t.setter} refused it: "
                    f"{exc}") from exc

    def _to_plan(self, ompl_status: str, query: bridge.OmplQuery, planner: Any,
                 budget: bridge.Budget, problem: Problem) -> Plan:
        p = self.params
        pdef = query.pdef
        vertices, edges = bridge.planner_graph(query.si, planner)
        stats = PlanStats(expanded=len(vertices), collision_checks=query.counters.states,
                          motion_checks=query.checked_motions(), graph_states=len(vertices),
                          iterations=budget.iterations_run)
        stats.extra.update(ompl_planner=self.ompl_name, ompl_status=ompl_status,
                           stopped_by=budget.stopped_by, objective=query.objective_name,
                           motion_check=query.motion_check)
        drawing = _drawing(vertices, edges)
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
        raw = bridge.path_points(path)
        raw_cost = float(path.cost(query.objective).value())
        cost, points, used = raw_cost, raw, "raw"
        stats.extra["raw_cost"] = raw_cost
        if p.simplify:
            from ompl import geometric as og

            simplified = og.PathGeometric(path)
            og.PathSimplifier(query.si, pdef.getGoal(), query.objective).simplifyMax(simplified)
            simplified_cost = float(simplified.cost(query.objective).value())
            stats.extra["simplified_cost"] = simplified_cost
            stats.extra["raw_waypoints"] = len(raw)
            # OMPL's vertex reduction is geometric; under a terrain objective it can make the
            # cost worse, and then the raw path is kept.
            if simplified_cost <= raw_cost:
                points, cost, used = bridge.path_points(simplified), simplified_cost, "simplified"
        stats.extra["cost_used"] = used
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
        if approximate:
            gap = float(pdef.getSolutionDifference())
            stats.extra["approximate"] = True
            stats.extra["goal_gap"] = gap
            if p.allow_approximate:
                return Plan(PlanStatus.SOLVED, waypoints, cost, stats, drawing,
                            f"approximate solution accepted (ends {gap:.3g} m from the goal)")
            return Plan(PlanStatus.APPROXIMATE, waypoints, cost, stats, drawing,
                        f"OMPL {self.ompl_name} only reached {gap:.3g} m from the goal within "
                        f"{_budget_words(p, budget)}; set planner.allow_approximate=true to accept it")
        return Plan(PlanStatus.SOLVED, waypoints, cost, stats, drawing)

    def session(self, problem: Problem, initial: Plan) -> PlanSession:
        return SamplingSession(self, problem, initial)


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
    """The objective's cost of a polyline, computed in navfw (length, or the terrain integral)."""
    world = problem.world
    if world.has_terrain:
        step = world.default_resolution / 2
        return sum(bridge.segment_terrain_cost(world.terrain_cost, a, b, step)
                   for a, b in zip(points, points[1:]))
    return sum(math.dist(a, b) for a, b in zip(points, points[1:]))


def _drawing(vertices: np.ndarray, edges: np.ndarray) -> PlanDrawing:
    return PlanDrawing(edges=vertices[edges] if len(edges) else np.empty((0, 2, 2)), vertices=vertices)


def _budget_words(p: OmplParams, budget: bridge.Budget) -> str:
    text = f"{p.time_limit:g} s"
    if p.iterations is not None:
        text += f" / {p.iterations} iterations"
    return text + f" (stopped by {budget.stopped_by.replace('_', ' ')})"


class SamplingSession(PathSession):
    """Interleaved mode for sampling planners: follow the path, and replan from the robot's
    actual position when it has been displaced or the rest of its path is no longer free."""

    def next_waypoint(self, position: Point) -> Point | None:
        expected = tuple(self.path[min(self.index, len(self.path)) - 1])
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


# ------------------------------------------------------------------------- the named planners

@dataclass(frozen=True)
class RRTParams(OmplParams):
    range: float | None = _opt(_RANGE, float)
    goal_bias: float | None = _opt(_GOAL_BIAS, float, 0.0, 1.0)
    intermediate_states: bool | None = param(None, "keep the intermediate states of each "
                                             "extension in the tree (none = OMPL: false)", type=bool)


@dataclass(frozen=True)
class RRTConnectParams(OmplParams):
    range: float | None = _opt(_RANGE, float)
    intermediate_states: bool | None = param(None, "keep intermediate states (none = OMPL: false)",
                                             type=bool)


@dataclass(frozen=True)
class RRTstarParams(OmplParams):
    range: float | None = _opt(_RANGE, float)
    goal_bias: float | None = _opt(_GOAL_BIAS, float, 0.0, 1.0)
    rewire_factor: float | None = _opt(_REWIRE, float)
    k_nearest: bool | None = param(None, "rewire the k nearest instead of a radius (none = OMPL: "
                                   "true)", type=bool)
    delay_cc: bool | None = param(None, "delay collision checks of rewiring candidates (none = "
                                  "OMPL: true)", type=bool)
    tree_pruning: bool | None = param(None, "prune the tree by the best cost (none = OMPL: false)",
                                      type=bool)


_THREAD_ONLY = ("not available: OMPL's PRM family polls its stop condition from a helper thread, "
                "where a Python counter would deadlock; it stops on time_limit")


@dataclass(frozen=True)
class PRMstarParams(OmplParams):
    time_limit: float = param(1.0, "wall-clock budget in seconds; the PRM family grows its roadmap "
                              "for all of it (runs are not bit-reproducible)", low=1e-6)
    iterations: int | None = param(None, _THREAD_ONLY, type=int, low=1)


@dataclass(frozen=True)
class PRMParams(PRMstarParams):
    max_nearest_neighbors: int | None = _opt("neighbours each new milestone tries to connect "
                                             "to (none = OMPL: 10)", int, 1)


@dataclass(frozen=True)
class FMTParams(OmplParams):
    num_samples: int | None = _opt("samples drawn up front (none = OMPL: 1000)", int, 1)
    radius_multiplier: float | None = _opt("scale of the connection radius (none = OMPL: 1.1)", float)
    nearest_k: bool | None = param(None, "connect k nearest instead of a radius (none = OMPL: "
                                   "true)", type=bool)
    heuristics: bool | None = param(None, "use a cost-to-go heuristic (none = OMPL: false)", type=bool)
    extended_fmt: bool | None = param(None, "add samples when the first batch fails (none = "
                                      "OMPL: true)", type=bool)


@dataclass(frozen=True)
class BITstarParams(OmplParams):
    rewire_factor: float | None = _opt(_REWIRE, float)
    samples_per_batch: int | None = _opt("samples per batch (none = OMPL: 100)", int, 1)
    use_k_nearest: bool | None = param(None, "k-nearest instead of radius (none = OMPL: true)",
                                       type=bool)
    pruning: bool | None = param(None, "prune by the best cost (none = OMPL: true)", type=bool)


@dataclass(frozen=True)
class KPIECEParams(OmplParams):
    range: float | None = _opt(_RANGE, float)
    goal_bias: float | None = _opt(_GOAL_BIAS, float, 0.0, 1.0)
    border_fraction: float | None = _opt("fraction of expansions from border cells (none = "
                                         "OMPL: 0.9)", float, 0.0, 1.0)


@dataclass(frozen=True)
class BKPIECEParams(OmplParams):
    range: float | None = _opt(_RANGE, float)
    border_fraction: float | None = _opt("fraction of expansions from border cells (none = "
                                         "OMPL: 0.9)", float, 0.0, 1.0)


@dataclass(frozen=True)
class AORRTCParams(OmplParams):
    range: float | None = _opt(_RANGE, float)


class RRT(OmplPlanner):
    """OMPL RRT: rapidly-exploring random tree; stops at the first path (not optimal)."""

    Params = RRTParams
    ompl_class = "RRT"


class RRTConnect(OmplPlanner):
    """OMPL RRT-Connect: two trees grown towards each other; fast first path (not optimal)."""

    Params = RRTConnectParams
    ompl_class = "RRTConnect"


class RRTstar(OmplPlanner):
    """OMPL RRT*: asymptotically optimal RRT that rewires its tree for the whole budget."""

    Params = RRTstarParams
    ompl_class = "RRTstar"


class InformedRRTstar(OmplPlanner):
    """OMPL Informed RRT*: RRT* that samples only where a better path can lie once one is found."""

    Params = RRTstarParams
    ompl_class = "InformedRRTstar"


class SORRTstar(OmplPlanner):
    """OMPL SORRT*: sorted informed RRT*, a batch-ordered informed RRT*."""

    Params = RRTstarParams
    ompl_class = "SORRTstar"


class PRM(OmplPlanner):
    """OMPL PRM: probabilistic roadmap grown for the whole budget, then searched."""

    Params = PRMParams
    ompl_class = "PRM"


class PRMstar(OmplPlanner):
    """OMPL PRM*: asymptotically optimal PRM (connection count grows with the roadmap)."""

    Params = PRMstarParams
    ompl_class = "PRMstar"


class FMT(OmplPlanner):
    """OMPL FMT*: fast marching tree over a batch of samples (asymptotically optimal)."""

    Params = FMTParams
    ompl_class = "FMT"


class BFMT(OmplPlanner):
    """OMPL BFMT*: bidirectional fast marching tree."""

    Params = FMTParams
    ompl_class = "BFMT"


class BITstar(OmplPlanner):
    """OMPL BIT*: batch informed trees, an asymptotically optimal heuristic search of samples."""

    Params = BITstarParams
    ompl_class = "BITstar"


class KPIECE1(OmplPlanner):
    """OMPL KPIECE1: projection-grid exploration, good in high dimensions (not optimal)."""

    Params = KPIECEParams
    ompl_class = "KPIECE1"


class BKPIECE1(OmplPlanner):
    """OMPL BKPIECE1: bidirectional KPIECE (not optimal)."""

    Params = BKPIECEParams
    ompl_class = "BKPIECE1"


class LBKPIECE1(OmplPlanner):
    """OMPL LBKPIECE1: lazy bidirectional KPIECE, checks motions only on the found path."""

    Params = BKPIECEParams
    ompl_class = "LBKPIECE1"


class AORRTC(OmplPlanner):
    """OMPL AORRTC: asymptotically optimal RRT-Connect."""

    Params = AORRTCParams
    ompl_class = "AORRTC"


# ------------------------------------------------------------------------- any OMPL planner

@dataclass(frozen=True)
class GenericParams(OmplParams):
    algorithm: str = param("RRTstar", "class name in ompl.geometric (e.g. PRM, BITstar); any "
                      "geometric planner of the installed OMPL; its setX() parameters are "
                      "accepted as --set planner.x=...")


class AnyOmpl(OmplPlanner):
    """Any geometric planner of the installed OMPL by class name (--set planner.algorithm=BITstar)."""

    Params = GenericParams

    def resolve_class_name(self) -> str:
        classes = bridge.geometric_planners()
        if self.params.algorithm not in classes:  # the user's value, not a broken plugin: exit 2
            from navfw.params import suggest

            raise errors.ParameterError(
                f"{self.label()}.algorithm: the installed OMPL has no geometric planner "
                f"{self.params.algorithm!r}{suggest(self.params.algorithm, list(classes))} "
                f"(it offers: {', '.join(classes)})")
        return self.params.algorithm


def named_planners() -> dict[str, type[OmplPlanner]]:
    """OMPL class name -> the named navfw planner class wrapping it (for tests and docs)."""
    return {cls.ompl_class: cls for cls in OmplPlanner.__subclasses__() if cls.ompl_class}
