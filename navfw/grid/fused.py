"""One compiled call per grid plan: what `GridPlanner.plan` and `plan_problem` run for the
built-in grid planners (astar, dijkstra, weighted-astar, jps, theta-star).

A grid plan used to pass through about thirty Python steps around its kernel (endpoints as
Poses, a Problem, the endpoint check, search options, the search wrapper, three compiled calls,
the Plan), ~25 us on a search of a few. Here a `FusedPlan`, made once per planner parameters,
world and disc radius, holds what every plan on that grid reuses (the flat grid, its cost
layer or JPS tables, the settings arrays), and a plan is one compiled call
(navfw.grid.astar_plan_kernel, jps_plan_kernel, theta_plan_kernel: endpoint check, search,
trace, world points) and the Plan built from its outputs.

Nothing a user relies on changes. The fused call searches with the very kernels `search()`
runs, so every plan is bit for bit the plan of `plan_problem` -> `solve` -> `search` ->
`to_plan` (tests and benchmarks/grid_core_ab.py compare them). Whenever an endpoint is outside
the bounds or blocked, the start equals the goal, an endpoint is not a pair of floats, or the
setting is not one the fused call reproduces (another world class or resolution, a polygon
footprint, a subclass overriding a step, terrain for JPS, NAVFW_GRID_CORE=python, a grid too
small for numba to pay), `answer` returns None and the generic path runs, with its messages.
A search longer than its first stretch is resumed between stretches as `search()` resumes
its own (navfw.grid.compiled_search.drive), checking the planner's deadline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from time import perf_counter
from typing import Any, Callable

import numpy as np

from navfw import contract
from navfw.compile_clock import compile_seconds
from navfw.footprint import Disc
from navfw.grid import compiled_search, core_choice, search
from navfw.grid.grid_plans import MESSAGES, STATUSES, ExpandedCellsDrawing, plan_of
from navfw.grid.world import GridWorld
from navfw.occupancy import OccupancyGrid
from navfw.pose import Pose
from navfw.types import Plan, PlanStatus

_SOLVED = PlanStatus.SOLVED
#: Kernel statuses (SOLVED, NO_PATH, BUDGET of every grid kernel) as Plan statuses and messages.
_OUTCOMES = tuple((STATUSES[word], MESSAGES.get(word, "")) for word in ("solved", "no_path", "timeout"))
_FLOATS = (float, np.float64)
_EMPTY_COST = np.empty(0, dtype=np.float64)


@dataclass(frozen=True)
class Core:
    """One planner family's fused call: its kernel module (with `plan`), the workspace it
    shares with the family's `search()`, the first stretch of expansions before a deadline
    check, whether the expanded cells are reported sorted, and its settings."""

    module: str
    workspace: str
    indexed: bool
    chunk: int
    sorted_closed: bool
    #: (planner, grid, kernel module) -> (the grid-sized array the call takes after the grid:
    #: cost layer or JPS tables, the family's int settings, its float settings), or None when
    #: the fused call does not reproduce `search()` there.
    settings: Callable[[Any, OccupancyGrid, Any], tuple | None]


def _astar_settings(planner: Any, grid: OccupancyGrid, kernel: Any) -> tuple | None:
    diag, code, d2, weight, corner, budget = search._astar_settings(planner.options())
    cost = _flat_cost(grid)
    return None if cost is None else (cost, (code, int(corner), budget), (diag, d2, weight))


def _jps_settings(planner: Any, grid: OccupancyGrid, kernel: Any) -> tuple | None:
    if grid.cost is not None and bool((grid.cost != 1.0).any()):
        return None                          # search() refuses terrain with its message
    from navfw.grid.jps import compiled_tables

    options = planner.options()
    code, d2 = search._heuristic_code(options.heuristic, options.diagonal_cost)
    tables = compiled_tables(grid, compiled_search.load("jps_kernel"))
    return tables.buffer, (code, int(options.max_expansions)), (d2,)


def _theta_settings(planner: Any, grid: OccupancyGrid, kernel: Any) -> tuple | None:
    options = planner.options()
    cost = _flat_cost(grid)
    if cost is None:
        return None
    return cost, (int(options.corner_cutting), int(options.heuristic == "euclidean"),
                  int(options.max_expansions)), ()


def _flat_cost(grid: OccupancyGrid) -> np.ndarray | None:
    """The cost layer as the flat float64 view the kernels take (empty: none), or None when
    it is not a C-contiguous float64 array (a flat copy would miss edits made in place)."""
    cost = grid.cost
    if cost is None:
        return _EMPTY_COST
    if cost.dtype != np.float64 or not cost.flags.c_contiguous:
        return None
    return cost.reshape(-1)


#: The fused cores by GridPlanner.fused_core.
CORES = {
    "astar": Core("astar_plan_kernel", "astar", True, search._CHUNK, False, _astar_settings),
    "jps": Core("jps_plan_kernel", "jps", False, compiled_search.CHUNK, True, _jps_settings),
    "theta": Core("theta_plan_kernel", "theta", False, compiled_search.CHUNK, True, _theta_settings),
}


class ExpandedOrder:
    """A fused plan's expanded cells, built from the kernel's flat expansion order when first
    read: the cells LazyClosedResult (A*) or SortedClosedResult (JPS, Theta*) would give."""

    __slots__ = ("order", "nx", "sort")

    def __init__(self, order: np.ndarray, nx: int, sort: bool) -> None:
        self.order, self.nx, self.sort = order, nx, sort

    @property
    def closed(self) -> np.ndarray:
        if self.sort:
            return search.sorted_cells(self.order, self.nx)
        from navfw.grid import astar_kernel      # loaded: the plan that made this ran it

        return astar_kernel.cells(self.order, self.nx)


class FusedPlan:
    """What every plan of one planner (its parameters) on one world's grid for one disc radius
    reuses, and the plan itself (`run`)."""

    __slots__ = ("params", "world", "radius", "grid", "sure", "kernel", "core", "blocked", "extra",
                 "ints", "floats", "resolution", "nx", "limit")

    def __init__(self, planner: Any, world: GridWorld | None, radius: float, grid: OccupancyGrid,
                 kernel: Any, core: Core, extra: np.ndarray, ints: tuple, floats: tuple) -> None:
        self.params, self.world, self.radius, self.grid = planner.params, world, radius, grid
        self.kernel, self.core, self.extra = kernel, core, extra
        self.sure = None             # a disc's cells free at every point (set by `prepare`)
        self.blocked = grid.blocked.reshape(-1)
        b = grid.bounds
        self.ints = np.array((grid.nx, grid.ny) + ints, dtype=np.int64)
        self.floats = np.array((grid.xmin, grid.ymin, grid.resolution, b.xmin, b.xmax, b.ymin,
                                b.ymax) + floats, dtype=np.float64)
        self.resolution, self.nx = grid.resolution, grid.nx
        self.limit = float(planner.params.time_limit)

    def serves(self, planner: Any, world: Any, radius: float) -> bool:
        """Whether this is still the planner's grid for `world` and `radius` (the same
        parameters, and the world's grid for the disc the same object)."""
        if self.world is not world or self.params is not planner.params or self.radius != radius:
            return False
        if radius == 0:
            return world.layers.planning is self.grid
        return world.search_cells(float(radius), planner.crosses_cells)[0] is self.grid

    def surely_free(self, x: float, y: float) -> bool:
        """For a disc of radius > 0: whether (x, y)'s cell is free for it at every point
        (GridWorld.search_cells), where the kernel's lookup in the searched grid is the exact
        `collision`'s answer; elsewhere the generic path asks `collision` (and words the
        message for a point that is not finite)."""
        if not (math.isfinite(x) and math.isfinite(y)):
            return False
        ix, iy = self.grid.clamped_cell_of(x, y)
        return bool(self.sure[iy * self.grid.nx + ix])

    def run(self, planner: Any, x: float, y: float, u: float, v: float) -> Plan | None:
        """The planner's plan from (x, y) to (u, v), or None when an endpoint is not free (the
        caller then takes the generic path, which words the message)."""
        started = perf_counter()
        if self.sure is not None and not (self.surely_free(x, y) and self.surely_free(u, v)):
            return None
        core = self.core
        ws = compiled_search.workspace(core.workspace, len(self.blocked), core.indexed)
        st = ws.st
        queried = perf_counter()
        path = self.kernel.plan(self.blocked, self.extra, self.ints, self.floats, x, y, u, v,
                                core.chunk, False, ws.ibuf, ws.g, ws.heap, st)
        status = st.item(_S_PLAN)
        if status < 0:
            return None
        if status > 2:
            status, path = self._resume(x, y, u, v, ws, status, started)
        expanded = st.item(_S_EXPANDED)
        order = ws.order[:expanded].copy()
        plan_status, message = _OUTCOMES[status]
        cost = ws.g.item(st.item(_S_GOAL)) * self.resolution if status == 0 else math.inf
        plan = plan_of(plan_status, path, cost, expanded,
                       ExpandedCellsDrawing(ExpandedOrder(order, self.nx, core.sorted_closed), self.grid),
                       message, perf_counter() - started, queried - started)
        if plan_status is _SOLVED:
            planner.annotate(plan, self.grid)
        return contract.plan(planner, plan)      # what plan_problem checks of every plan

    def _resume(self, x: float, y: float, u: float, v: float, ws: Any, status: int,
                started: float) -> tuple[int, np.ndarray]:
        """Go on with a search that paused after its first stretch (or filled its heap), as
        `search()` does (compiled_search.drive): the planner's deadline checked between
        stretches. Returns (final kernel status, path)."""
        kernel = self.kernel
        found = [np.empty((0, 2), dtype=np.float64)]

        def call(stop_at: int, resume: bool) -> int:
            found[0] = kernel.plan(self.blocked, self.extra, self.ints, self.floats, x, y, u, v,
                                   stop_at, resume, ws.ibuf, ws.g, ws.heap, ws.st)
            return ws.st.item(_S_PLAN)

        deadline = started - compile_seconds() + self.limit      # planning_clock() at the start
        final = compiled_search.drive(kernel, call, ws, deadline, self.core.chunk, status)
        return final, found[0]


_S_EXPANDED = 3          # navfw.grid.resumable.S_EXPANDED (that module loads numba)
_S_PLAN, _S_GOAL = 4, 5  # navfw.grid.plan_steps.S_PLAN, S_GOAL (likewise; tests compare)


#: The methods a planner class must share with the class that chose its fused core: a subclass
#: overriding one plans its own way, which the fused call would not reproduce (`annotate` may
#: differ: the fused call calls it too).
SAME_METHODS = ("search", "solve", "validate", "grid_for", "options", "option_fields", "plan",
                "plan_problem")
_CLASS_CORES: dict[type, Core | None] = {}


def core_of(kind: type) -> Core | None:
    """The fused core a planner class plans with, or None (decided once per class)."""
    if kind in _CLASS_CORES:
        return _CLASS_CORES[kind]
    owner = next((k for k in kind.__mro__ if "fused_core" in k.__dict__), None)
    name = owner.__dict__["fused_core"] if owner is not None else None
    core = CORES.get(name) if name is not None else None
    if core is not None and any(getattr(kind, m) is not getattr(owner, m) for m in SAME_METHODS):
        core = None
    _CLASS_CORES[kind] = core
    return core


def prepare(planner: Any, world: Any, radius: float) -> FusedPlan | None:
    """A FusedPlan for this planner, world and disc radius, or None where the fused call does
    not reproduce the generic path (see the module docstring)."""
    core = core_of(type(planner))
    if core is None:
        return None
    kind = type(world)       # a GridWorld answering collision and occupancy itself (no override)
    if kind.collision is not GridWorld.collision or kind.occupancy is not GridWorld.occupancy:
        return None
    planning = world.layers.planning
    resolution = planner.params.resolution
    if resolution is not None and not math.isclose(resolution, planning.resolution):
        return None
    grid, sure = world.search_cells(radius, planner.crosses_cells)
    cells = grid.nx * grid.ny
    if not grid.blocked.flags.c_contiguous or cells >= 2**31 - 1:
        return None
    kernel = compiled_search.load(core.module, cells)
    if kernel is None:
        return None
    found = core.settings(planner, grid, kernel)
    if found is None:
        return None
    fused = FusedPlan(planner, world, radius, grid, kernel, core, *found)
    fused.sure = sure.ravel().tobytes() if radius > 0 else None   # radius 0: the kernel's lookup
    return fused


def warm_up(planner: Any, cells: int | None) -> None:
    """Load the planner's fused call (from the disk cache, or compile it) and make its first
    call, on a 2 x 2 grid in a workspace of its own, so that a timed plan on a grid of `cells`
    cells pays neither (the planners' `warm_up`); nothing when that plan will not be fused."""
    core = core_of(type(planner))
    kernel = compiled_search.load(core.module, cells) if core is not None else None
    if kernel is None:
        return
    tiny = OccupancyGrid(np.zeros((2, 2), dtype=bool), 0.0, 0.0, 1.0)
    fused = FusedPlan(planner, None, 0.0, tiny, kernel, core, *core.settings(planner, tiny, kernel))
    ws = compiled_search.Workspace(4, core.indexed)
    kernel.plan(fused.blocked, fused.extra, fused.ints, fused.floats, 0.5, 0.5, 1.5, 1.5,
                core.chunk, False, ws.ibuf, ws.g, ws.heap, ws.st)


def answer(planner: Any, world: Any, start: Any, goal: Any, radius: Any) -> Plan | None:
    """`planner.plan(world, start, goal, radius=radius)` in one compiled call, or None when the
    generic path must answer (it then gives the plan, or the message, as before)."""
    if type(start) is tuple or type(start) is Pose:
        if len(start) != 2 or (type(goal) is not tuple and type(goal) is not Pose) or len(goal) != 2:
            return None
        x, y = start
        u, v = goal
        if type(x) not in _FLOATS or type(y) not in _FLOATS or type(u) not in _FLOATS \
                or type(v) not in _FLOATS or (x == u and y == v):
            return None                      # ints, arrays, NaN checks, stay put: generic path
    else:
        return None
    fused = planner.__dict__.get("_fused")
    if fused is None or not fused.serves(planner, world, radius):
        if type(radius) not in (float, int) or not 0.0 <= radius < math.inf:
            return None
        compiled_before = compile_seconds()
        fused = prepare(planner, world, float(radius))
        planner.__dict__["_fused"] = fused
        if fused is None:
            return None
        compiled = compile_seconds() - compiled_before
        if compiled > 0.0:                   # the first plan loaded (compiled) the kernel
            plan = fused.run(planner, x, y, u, v) if core_choice.compiled_allowed() else None
            if plan is not None:
                plan.stats.extra["compile_s"] = round(compiled, 3)
            return plan
    if not core_choice.compiled_allowed():   # NAVFW_GRID_CORE=python set since
        return None
    return fused.run(planner, x, y, u, v)


def answer_problem(planner: Any, problem: Any) -> Plan | None:
    """`planner.plan_problem(problem)` in one compiled call, or None (see `answer`)."""
    footprint = problem.footprint
    if type(footprint) is not Disc:
        return None
    return answer(planner, problem.world, problem.start, problem.goal, footprint.radius)
