"""The glue between navfw and OMPL: discovery, the state space, validity, seeding and logging.

OMPL is imported only inside functions, so importing this module (as `navfw list` does) costs
nothing. Everything here works with any World through its interface: validity is
`world.collision(pose, footprint) is None`, motion validity is the world's own `motion_free`
(a Python `ob.MotionValidator`) when the world has an exact motion query (`has_exact_motion`),
else OMPL's discretised checking at the planner's resolution or the world's `motion_resolution`.
"""

from __future__ import annotations

import atexit
import functools
import logging
import math
import os
import re
import tempfile
import time
from dataclasses import dataclass
from typing import Any, Callable

from navfw import errors
from navfw.pose import Pose
from navfw.params import ParamSpec
from navfw.types import Problem

log = logging.getLogger("navfw.ompl")

_SCALAR_TYPES = {"bool": bool, "int": int, "float": float}
_GETTER_RETURN = re.compile(r"->\s*(bool|int|float)\s*$")


# ------------------------------------------------------------------------------ import, discovery

def modules() -> tuple[Any, Any, Any]:
    """(ompl.base, ompl.geometric, ompl.util), imported now; PluginLoadError when OMPL is missing."""
    try:
        from ompl import base as ob, geometric as og, util as ou
    except ImportError as exc:
        raise errors.PluginLoadError(
            f"the OMPL planners need the 'ompl' package (pip install 'ompl>=2.0,<2.1'): {exc}") from exc
    _install_log_bridge(ou)
    return ob, og, ou


@functools.lru_cache(maxsize=None)
def geometric_planners() -> dict[str, type]:
    """Every geometric planner class the installed OMPL exposes, by OMPL class name.

    Found by introspection (subclasses of ob.Planner in ompl.geometric), so a newer wheel's
    planners appear without a code change.
    """
    ob, og, _ = modules()
    found = {}
    for name in dir(og):
        obj = getattr(og, name)
        if isinstance(obj, type) and issubclass(obj, ob.Planner) and obj is not ob.Planner:
            found[name] = obj
    return dict(sorted(found.items()))


#: OMPL planners that poll their termination condition (and the objective) from a helper
#: thread. The binding keeps the GIL during solve(), so a Python condition or objective would
#: deadlock there: these run with OMPL's own C++ time condition and the path-length objective.
_THREADED_BASES = ("PRM",)


def polls_from_helper_thread(ompl_cls: type) -> bool:
    """Whether `ompl_cls` evaluates its termination condition on a second thread (PRM family)."""
    return any(base.__name__ in _THREADED_BASES for base in ompl_cls.__mro__)


def planner_class(ompl_name: str, owner: str) -> type:
    """The OMPL class `ompl_name`, or a PluginLoadError naming what the installed OMPL offers."""
    classes = geometric_planners()
    if ompl_name not in classes:
        from navfw.params import suggest

        raise errors.PluginLoadError(
            f"{owner}: the installed OMPL has no geometric planner {ompl_name!r}"
            f"{suggest(ompl_name, list(classes))} (it offers: {', '.join(classes)})")
    return classes[ompl_name]


@dataclass(frozen=True)
class Tunable:
    """One OMPL planner parameter, reached through its setX/getX methods."""

    name: str        # navfw spelling: goal_bias
    setter: str      # setGoalBias
    getter: str      # getGoalBias
    type: type

    def spec(self, help_text: str | None = None) -> ParamSpec:
        """The ParamSpec `navfw show` lists (default none = OMPL's own default)."""
        text = help_text or f"OMPL {self.setter}() (none = OMPL's default)"
        low = 0.0 if self.type in (int, float) else None   # no OMPL 2.0 geometric planner
        # parameter may be negative
        return ParamSpec(self.name, self.type, None, text, low=low, optional=True)


@functools.lru_cache(maxsize=None)
def tunables(ompl_cls: type) -> dict[str, Tunable]:
    """The scalar parameters of an OMPL planner class: every setX with a getX returning
    bool/int/float that the class adds to ob.Planner. Read from nanobind's signatures, so no
    planner (and no SpaceInformation, which would spoil seeding) is created."""
    ob, _, _ = modules()
    base = set(dir(ob.Planner))
    found: dict[str, Tunable] = {}
    for attr in dir(ompl_cls):
        if not attr.startswith("set") or attr in base or len(attr) < 4:
            continue
        getter = "get" + attr[3:]
        doc = (getattr(getattr(ompl_cls, getter, None), "__doc__", None) or "").strip()
        match = _GETTER_RETURN.search(doc.splitlines()[0]) if doc else None
        if match is None:
            continue
        name = _snake(attr[3:])
        found[name] = Tunable(name, attr, getter, _SCALAR_TYPES[match.group(1)])
    return dict(sorted(found.items()))


def _snake(camel: str) -> str:
    """GoalBias -> goal_bias, KNearest -> k_nearest, CacheCC -> cache_cc."""
    s = re.sub(r"([A-Z]+)([A-Z][a-z])", r"\1_\2", camel)
    return re.sub(r"([a-z0-9])([A-Z])", r"\1_\2", s).lower()


# ----------------------------------------------------------------------------------- seeding

@dataclass
class _SeedHistory:
    seeds: list[int]


_SEEDS = _SeedHistory([])


def seed_rng(seed: int) -> dict[str, Any]:
    """Seed OMPL's RNG for the next planner; returns what to record in the plan's stats.

    OMPL seeds every RNG it creates from one seed generator. `ou.RNG.setSeed` reseeds that
    generator; after the first RNG of the process exists OMPL logs "Changing seed now will not
    lead to deterministic sampling", but every planner navfw runs creates all its OMPL
    objects afresh right after this call, so the sequence of seeds it draws is the same as in a
    fresh process. tests/test_ompl_planners.py checks that claim (seed 1, 2, 1 in one process
    against a fresh process). The history is recorded so a result says when this happened.
    """
    _, _, ou = modules()
    ompl_seed = int(seed) % (2**32 - 1) + 1   # OMPL rejects 0
    reseeded = bool(_SEEDS.seeds)
    ou.RNG.setSeed(ompl_seed)
    _SEEDS.seeds.append(ompl_seed)
    return {"ompl_seed": ompl_seed, "ompl_rng_reseeded_in_process": reseeded,
            "ompl_plans_in_process": len(_SEEDS.seeds)}


# ------------------------------------------------------------------------------------ logging

#: OMPL's levels one step down: its warnings (e.g. "may slightly touch an invalid region")
#: are progress notes for a navfw user, shown with -v; its info and debug with --debug.
_LEVELS = {"Error": logging.INFO, "Warning": logging.INFO, "Info": logging.DEBUG,
           "Debug": logging.DEBUG, "DevMsg1": logging.DEBUG, "DevMsg2": logging.DEBUG}
_RECORD = re.compile(r"^(Error|Warning|Info|Debug|DevMsg1|DevMsg2):\s*(.*)$")
#: Messages navfw accounts for itself (see seed_rng); logged at DEBUG instead.
_EXPECTED = ("Random number generation already started",)


class _LogBridge:
    """OMPL writes its log to a private file (its OutputHandler cannot be subclassed in
    Python); `drain` forwards new records to the `navfw.ompl` logger after each call."""

    def __init__(self, ou: Any) -> None:
        self.ou = ou
        self.pid = os.getpid()
        fd, path = tempfile.mkstemp(prefix="navfw-ompl-", suffix=".log")
        self.reader = os.fdopen(fd, "r", errors="replace")
        self.handler = ou.OutputHandlerFile(path)
        ou.useOutputHandler(self.handler)
        os.unlink(path)   # both ends stay open; nothing is left behind, even after a crash
        self.sync_level()

    def sync_level(self) -> None:
        """Let OMPL produce only what the navfw.ompl logger would show."""
        level = log.getEffectiveLevel()
        ou = self.ou
        self.ou.setLogLevel(ou.LOG_DEBUG if level <= logging.DEBUG else ou.LOG_WARN
                            if level <= logging.INFO else ou.LOG_NONE)

    def drain(self) -> None:
        try:
            text = self.reader.read()
        except (OSError, ValueError):
            return
        level, lines = None, []
        for line in text.splitlines():
            m = _RECORD.match(line)
            if m:
                self._emit(level, lines)
                level, lines = _LEVELS[m.group(1)], [m.group(2)]
            elif line.strip() and lines:
                lines.append(line.strip())
        self._emit(level, lines)

    @staticmethod
    def _emit(level: int | None, lines: list[str]) -> None:
        if level is None or not lines:
            return
        message = " ".join(lines)
        if any(e in message for e in _EXPECTED):
            level = logging.DEBUG
        log.log(level, "%s", message)

    def close(self) -> None:
        """Give OMPL back a handler of its own and free ours (no nanobind leak at exit)."""
        if os.getpid() != self.pid:
            return
        try:
            self.ou.noOutputHandler()
        except Exception:  # interpreter shutting down
            pass
        self.handler = None
        self.reader.close()


_BRIDGE: list[_LogBridge] = []


def _install_log_bridge(ou: Any) -> None:
    if _BRIDGE and _BRIDGE[0].pid == os.getpid():
        _BRIDGE[0].sync_level()
        return
    if not _BRIDGE:
        atexit.register(_close_bridge)
    _BRIDGE[:] = [_LogBridge(ou)]   # a forked worker gets its own file


def _close_bridge() -> None:
    for bridge in _BRIDGE:
        bridge.drain()
        bridge.close()
    _BRIDGE.clear()
    _silence_leak_report()


def _silence_leak_report() -> None:
    """nanobind reports, at interpreter exit, Python objects C++ still holds. navfw drops all
    of its references after each plan, but some OMPL planners keep internal C++ reference
    cycles (BIT* after a trivial solve, for one) that pin a navfw motion validator. Only
    then, stderr is closed for the last moments of the interpreter so the report does not
    reach the user's console; NAVFW_SHOW_LEAKS=1 keeps it."""
    import gc

    gc.collect()
    if _LIVE_CALLBACKS[0] <= 0 or os.environ.get("NAVFW_SHOW_LEAKS"):
        return
    log.debug("OMPL still holds %d navfw callback(s); hiding nanobind's leak report at exit",
              _LIVE_CALLBACKS[0])
    try:
        import sys

        sys.stderr.flush()
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 2)
        os.close(devnull)
    except OSError:
        pass


def forward_log() -> None:
    """Forward what OMPL logged since the last call to Python logging."""
    if _BRIDGE:
        _BRIDGE[0].drain()
        _BRIDGE[0].sync_level()


# ------------------------------------------------------------------------- the problem in OMPL

class Counters:
    """Validity and motion checks made, and the first exception a world callback raised."""

    __slots__ = ("states", "motions", "error")

    def __init__(self) -> None:
        self.states = 0
        self.motions = 0
        self.error: BaseException | None = None


def validity_checker(problem: Problem, counters: Counters) -> Callable[[Any], bool]:
    """state -> bool: the footprint at the state's position is collision-free.

    Returns a real Python bool (OMPL's nanobind binding rejects numpy.bool_). An exception
    in the world is recorded and the state reported invalid; the planner then stops and the
    exception is raised after solve() returns, naming the world.
    """
    collision = problem.world.collision
    footprint = problem.planar_footprint

    def is_valid(state: Any) -> bool:
        counters.states += 1
        try:
            return collision(Pose(state[0], state[1]), footprint) is None
        except BaseException as exc:  # noqa: BLE001 - carried across the C++ boundary
            if counters.error is None:
                counters.error = exc
            return False

    return is_valid


#: Python objects handed to OMPL (motion validators, objectives) that are still alive.
_LIVE_CALLBACKS = [0]


@functools.lru_cache(maxsize=None)
def _motion_validator_class() -> type:
    ob, _, _ = modules()

    class WorldMotionValidator(ob.MotionValidator):
        """OMPL motion validity = the world's own (exact or continuous) motion query."""

        def __init__(self, si: Any, problem: Problem, counters: Counters) -> None:
            super().__init__(si)
            _LIVE_CALLBACKS[0] += 1
            self.motion_free = problem.world.motion_free
            self.footprint = problem.planar_footprint
            self.counters = counters

        def __del__(self) -> None:
            _LIVE_CALLBACKS[0] -= 1

        def checkMotion(self, a: Any, b: Any, *last_valid: Any) -> bool:  # noqa: N802 - OMPL's name
            c = self.counters
            c.motions += 1
            try:
                return bool(self.motion_free(Pose(a[0], a[1]), Pose(b[0], b[1]), self.footprint))
            except BaseException as exc:  # noqa: BLE001
                if c.error is None:
                    c.error = exc
                return False

    return WorldMotionValidator


@functools.lru_cache(maxsize=None)
def _terrain_objective_class() -> type:
    ob, _, _ = modules()

    class TerrainObjective(ob.OptimizationObjective):
        """Cost = integral of world.terrain_cost along the motion (midpoint rule at `step` m).

        Terrain costs are >= 1, so the Euclidean distance is an admissible heuristic.
        """

        def __init__(self, si: Any, terrain: Callable[[Any], float], step: float,
                     batch: Callable[[Any], Any] | None = None) -> None:
            super().__init__(si)
            _LIVE_CALLBACKS[0] += 1
            self.terrain = terrain
            self.step = step
            self.batch = batch

        def __del__(self) -> None:
            _LIVE_CALLBACKS[0] -= 1

        def stateCost(self, s: Any) -> Any:  # noqa: N802
            return ob.Cost(float(self.terrain((s[0], s[1]))))

        def motionCost(self, a: Any, b: Any) -> Any:  # noqa: N802
            return ob.Cost(segment_terrain_cost(self.terrain, (a[0], a[1]), (b[0], b[1]), self.step,
                                                self.batch))

        def motionCostHeuristic(self, a: Any, b: Any) -> Any:  # noqa: N802
            return ob.Cost(math.hypot(b[0] - a[0], b[1] - a[1]))

    return TerrainObjective


def segment_terrain_cost(terrain: Callable[[Any], float], a: tuple[float, float],
                         b: tuple[float, float], step: float,
                         batch: Callable[[Any], Any] | None = None) -> float:
    """The integral of terrain cost along a->b by the midpoint rule with pieces <= step.

    `batch` (a world's `terrain_costs(points)`, when it has one) evaluates every midpoint in
    one call; the midpoints and the summation order are the same, so the result is identical.
    """
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if length == 0.0:
        return 0.0
    n = max(1, int(math.ceil(length / step)))
    if batch is not None:
        import numpy as np

        t = (np.arange(n) + 0.5) / n
        points = np.column_stack((a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t))
        return sum(np.asarray(batch(points), dtype=float).tolist()) * length / n
    total = 0.0
    for k in range(n):
        t = (k + 0.5) / n
        total += float(terrain((a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)))
    return total * length / n


@dataclass
class OmplQuery:
    """A navfw Problem expressed in OMPL: R^2 over the world's bounds, checkers, objective."""

    si: Any
    pdef: Any
    objective: Any
    counters: Counters
    motion_check: str          # "world" or "discretised"
    objective_name: str        # "path_length" or "terrain_integral"

    def checked_motions(self) -> int:
        """Motion checks made (ours when the world answers them, else OMPL's count)."""
        if self.motion_check == "world":
            return self.counters.motions
        return int(self.si.getCheckedMotionCount())


def build_query(problem: Problem, resolution: float | None) -> OmplQuery:
    """Space, SpaceInformation and ProblemDefinition for `problem` (after seed_rng)."""
    ob, _, _ = modules()
    world = problem.world
    b = world.bounds
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, b.xmin)
    bounds.setHigh(0, b.xmax)
    bounds.setLow(1, b.ymin)
    bounds.setHigh(1, b.ymax)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    counters = Counters()
    si.setStateValidityChecker(validity_checker(problem, counters))
    if world.has_exact_motion:
        si.setMotionValidator(_motion_validator_class()(si, problem, counters))
        motion_check = "world"
    else:
        step = resolution if resolution is not None else world.motion_resolution
        si.setStateValidityCheckingResolution(min(1.0, step / space.getMaximumExtent()))
        motion_check = "discretised"
    si.setup()
    pdef = ob.ProblemDefinition(si)
    start, goal = space.allocState(), space.allocState()
    start[0], start[1] = problem.start
    goal[0], goal[1] = problem.goal
    pdef.setStartAndGoalStates(start, goal, _goal_tolerance(world))
    if world.has_terrain:
        step = world.default_resolution / 2
        objective = _terrain_objective_class()(si, world.terrain_cost, step,
                                               getattr(world, "terrain_costs", None))
        objective_name = "terrain_integral"
    else:
        objective = ob.PathLengthOptimizationObjective(si)
        objective_name = "path_length"
    pdef.setOptimizationObjective(objective)
    return OmplQuery(si, pdef, objective, counters, motion_check, objective_name)


def _goal_tolerance(world: Any) -> float:
    """How close a state must come to the goal to count (a small fraction of a cell)."""
    return max(1e-9, 1e-3 * world.default_resolution)


class Budget:
    """OMPL's termination condition: a time limit and an optional count of polls.

    Every planner polls its condition once per iteration of its main loop, so a count of
    polls stops it after the same work in every run (time limits do not).
    """

    def __init__(self, time_limit: float, iterations: int | None, counters: Counters) -> None:
        self.deadline = time.perf_counter() + time_limit
        self.iterations = iterations
        self.counters = counters
        self.calls = 0
        #: Polls answered "go on" (planners poll again after a stop; those are not counted).
        self.iterations_run = 0
        self.stopped_by = "planner"

    def __call__(self) -> bool:
        self.calls += 1
        if self.counters.error is not None:
            self.stopped_by = "error"
            return True
        if self.iterations is not None and self.calls > self.iterations:
            self.stopped_by = "iterations"
            return True
        if time.perf_counter() >= self.deadline:
            self.stopped_by = "time_limit"
            return True
        self.iterations_run += 1
        return False


def path_points(path: Any) -> list[tuple[float, float]]:
    """The states of an OMPL PathGeometric as (x, y) tuples."""
    out = []
    for i in range(path.getStateCount()):
        s = path.getState(i)
        out.append((float(s[0]), float(s[1])))
    return out


def planner_graph(si: Any, planner: Any) -> tuple[Any, Any]:
    """(vertices (N, 2), edges (E, 2) index pairs, each undirected edge once) of the planner's
    tree or roadmap, read from OMPL's PlannerData."""
    import numpy as np

    ob, _, _ = modules()
    data = ob.PlannerData(si)
    planner.getPlannerData(data)
    n = data.numVertices()
    coords: list[float] = []
    src: list[int] = []
    dst: list[int] = []
    get_vertex, get_edges = data.getVertex, data.getEdges
    for i in range(n):
        s = get_vertex(i).getState()
        coords += (s[0], s[1])
        out = get_edges(i)
        if out:
            dst += out
            src += [i] * len(out)
    vertices = np.array(coords, dtype=float).reshape(-1, 2)
    if not src:
        return vertices, np.empty((0, 2), dtype=np.int64)
    a, b = np.array(src, dtype=np.int64), np.array(dst, dtype=np.int64)
    keys = np.unique(np.minimum(a, b) * n + np.maximum(a, b))
    return vertices, np.stack([keys // n, keys % n], axis=1)


def release(query: OmplQuery, planner: Any) -> None:
    """Drop what OMPL holds of this query (solutions, tree) so no C++ <-> Python reference
    cycle survives the plan; nanobind would report such objects as leaked at exit."""
    planner.clear()
    query.pdef.clearSolutionPaths()
    query.pdef.clearStartStates()
    query.pdef.clearGoal()
