"""The public base of grid planners: parameters, the world's grid, cells <-> world points.

Third-party grid planners subclass `GridPlanner` (and its `GridPlannerParams`) and implement
`search(grid, start_cell, goal_cell)`; see GridPlanner's docstring.
"""

from __future__ import annotations

import math
import time
from abc import abstractmethod
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from navfw.grid import OccupancyGrid
from navfw.grid import fused, search
from navfw.grid.buffers import LARGE_GRID_CELLS
# The Plan of a search moved to navfw.grid.grid_plans; re-exported (dstar_lite, benchmarks).
from navfw.grid.grid_plans import ExpandedCellsDrawing, to_plan  # noqa: F401
from navfw.grid.search import HEURISTICS, SHARED, SearchOptions, SearchResult
from navfw.grid.world import GridWorld
from navfw.defaults import validate_endpoints
from navfw.footprint import Disc, Footprint
from navfw.interfaces import Planner, PlannerParams, World
from navfw.pose import Pose
from navfw.sessions import PathSession
from navfw.params import param
from navfw.types import Plan, PlanStatus, Point, Problem
from navfw.compile_clock import planning_clock


#: Grids up to this many cells get a whole warm-up search in `warm_up`, and their search
#: buffers touched (see there); larger grids only load the kernel and reserve the buffers.
WARM_SEARCH_CELLS = LARGE_GRID_CELLS


@dataclass(frozen=True)
class GridPlannerParams(PlannerParams):
    """The parameters every grid planner shares (inherit from it to add your own)."""

    heuristic: str = param("auto", "auto = diagonal distance matching diagonal_cost (admissible); "
                           "octile/chebyshev use D2 = sqrt2 / 1", choices=HEURISTICS)
    diagonal_cost: float = param(1.0, "cost of a diagonal move in cells (homework: 1; sqrt2 = "
                                 "Euclidean)", low=1.0, high=2.0)
    corner_cutting: bool = param(True, "allow a diagonal move past a blocked orthogonal neighbour")
    resolution: float | None = param(None, "grid cell size in metres (none = the world's own)",
                                     type=float, low=1e-4)
    max_expansions: int = param(0, "stop after this many expansions (0 = no limit)", low=0)


class GridPlanner(Planner):
    """Base of planners that search the world's occupancy grid (public: subclass it).

    It declares once what every grid planner takes (`GridPlannerParams`: `resolution`,
    `max_expansions`, `corner_cutting`, `heuristic`, `diagonal_cost`, and the planner's
    `time_limit`), fetches the grid (`grid_for`: the world's `occupancy` at the chosen
    resolution for the problem's footprint), turns the start and goal into cells (blocked ones
    give invalid_start / invalid_goal), times `search` and converts its `SearchResult` to a
    Plan at cell centres (`to_plan`). A subclass implements only

        def search(self, grid, start, goal) -> navfw.grid.search.SearchResult

    over `grid.blocked` (and `grid.cost`, terrain multipliers >= 1) between two free (ix, iy)
    cells, honouring `self.options()` (its deadline and expansion budget). A planner using
    compiled code loads it in `warm_up(world)`, which the runner calls before the timed plan.
    Interleaved runs replan when the robot leaves the expected cell (`GridPathSession`).

    The built-in planners set `fused_core`: their `plan` and `plan_problem` then run a whole
    plan in one compiled call (navfw.grid.fused) wherever that gives the generic path's plan,
    and the generic path everywhere else. A subclass overriding a step of the plan
    (navfw.grid.fused.SAME_METHODS) plans through the generic path.
    """

    Params: ClassVar[type] = GridPlannerParams
    #: The fused compiled plan call (a key of navfw.grid.fused.CORES) that gives exactly the
    #: plans this class's `search` and `to_plan` give; None: plans take the generic path.
    fused_core: ClassVar[str | None] = None
    #: What `validate` found for the problem being planned (see `_known_endpoints`).
    _endpoints: tuple | None = None

    #: Whether this planner's segments cross cells anywhere (any-angle lines of sight) rather
    #: than join neighbouring cell centres: on a grid world it then searches
    #: `GridWorld.cell_occupancy`, whose free cells are free for the disc at every point.
    crosses_cells: ClassVar[bool] = False

    def grid_for(self, problem: Problem) -> OccupancyGrid:
        """The grid to search: the world's, at the chosen resolution, for the problem's footprint."""
        world = problem.world
        if self.crosses_cells and type(world).occupancy is GridWorld.occupancy \
                and problem.footprint.bounding_radius > 0:
            return world.cell_occupancy(self.params.resolution, problem.footprint)
        return world.occupancy(self.params.resolution, problem.footprint)

    def grid_cells(self, world: World | None) -> int | None:
        """Cells of the grid this planner searches on `world` (None without a world): what
        decides whether its compiled core is worth loading (navfw.grid.core_choice)."""
        if world is None:
            return None
        grid = world.occupancy(self.params.resolution)
        return grid.nx * grid.ny

    def warm_up_compiled_astar(self, world: World) -> None:
        """The `warm_up` of planners that search with navfw.grid.search.astar: load its
        compiled kernel and size its buffers for the world's grid at this planner's resolution
        (without a world, only load the kernel)."""
        if world is None:
            search.load_kernel()
            fused.warm_up(self, None)
            return
        grid = world.occupancy(self.params.resolution)
        cells = grid.nx * grid.ny
        if not search.load_kernel(cells):
            return              # the readable core will run: nothing to load or to warm
        fused.warm_up(self, cells)
        small = cells <= WARM_SEARCH_CELLS
        search.warm_up(cells)
        # One search of this planner across its grid: the grid's arrays and the buffers are
        # then in memory as they are for every later plan (results do not depend on it). Only on
        # grids up to WARM_SEARCH_CELLS: on larger ones that search, like touching every buffer
        # page, costs as much as a plan, and a single-query run would pay for it twice (on 16 M
        # cells ~0.6 s and ~400 MB of pages a corner-to-corner search partly never reaches).
        if not small:
            return
        free = np.flatnonzero(~grid.blocked.reshape(-1))
        if len(free) >= 2:
            a, b = int(free[0]), int(free[-1])
            to_plan(self.search(grid, (a % grid.nx, a // grid.nx), (b % grid.nx, b // grid.nx)), grid)

    def plan(self, world: World, start: Pose | Point, goal: Pose | Point, *, radius: float = 0.0,
             seed: int = 0, footprint: Footprint | None = None) -> Plan:
        """Planner.plan, in one compiled call where navfw.grid.fused gives its very plan."""
        if footprint is None or type(footprint) is Disc:
            disc = radius if footprint is None else footprint.radius
            plan = fused.answer(self, world, start, goal, disc)
            if plan is not None:
                return plan
        return super().plan(world, start, goal, radius=radius, seed=seed, footprint=footprint)

    def plan_problem(self, problem: Problem) -> Plan:
        """Planner.plan_problem, in one compiled call where navfw.grid.fused gives its very plan."""
        plan = fused.answer_problem(self, problem)
        return plan if plan is not None else super().plan_problem(problem)

    def annotate(self, plan: Plan, grid: OccupancyGrid) -> None:
        """Add what this planner says about a solved plan on `grid` (stats, message) to it;
        both the generic path and the fused call call it. Default: nothing."""

    def options(self) -> SearchOptions:
        """The search's options from the parameters, its deadline time_limit from now."""
        template = self.__dict__.get("_options")
        if template is None or template[0] is not self.params:
            p = self.params
            fields = dict(SearchOptions(diagonal_cost=p.diagonal_cost, heuristic=p.heuristic,
                                        corner_cutting=p.corner_cutting, max_expansions=p.max_expansions,
                                        **self.option_fields()).__dict__)
            fields[SHARED] = {}           # what the cores derive from these fields, made once
            template = self.__dict__["_options"] = (p, fields, float(p.time_limit))
        # SearchOptions(..., deadline=...) without its frozen __init__ (half of this call's
        # cost): the fields made once per parameters, the deadline set (tests compare the two)
        options = object.__new__(SearchOptions)
        options.__dict__.update(template[1])
        options.__dict__["deadline"] = planning_clock() + template[2]
        return options

    def option_fields(self) -> dict[str, Any]:
        """SearchOptions fields this planner sets beyond the shared parameters (e.g. weighted
        A*'s weight), read once per parameters by `options`. Default: none."""
        return {}

    def validate(self, problem: Problem) -> Plan | None:
        """The endpoint check, done once: on a grid world answering its own queries, with a disc
        footprint and the world's resolution, `collision` looks up the very cells of the grid
        this planner searches, so those two lookups are the check (and `solve` reuses the grid
        and cells, see `_known_endpoints`); anywhere else, or when an endpoint is not free,
        the generic check (`validate_endpoints`), which words the message."""
        known = native_endpoints(self, problem)
        if known is not None:
            if math.dist(problem.start, problem.goal) != 0.0:   # else plan_problem stays put
                self._endpoints = known
            return None
        return validate_endpoints(problem)

    def _known_endpoints(self, problem: Problem) -> tuple[OccupancyGrid, tuple[int, int], tuple[int, int]] | None:
        """(grid, start cell, goal cell) that `validate` found free for this very problem (the
        same world, endpoints and footprint objects), else None; taken once either way (another
        thread's plan then only checks its endpoints again)."""
        known = self._endpoints
        if known is None:
            return None
        self._endpoints = None
        if known[0] is not problem or known[1] is not problem.start or known[2] is not problem.goal \
                or known[3] is not problem.footprint or known[4] is not problem.world:
            return None
        return known[5], known[6], known[7]

    def solve(self, problem: Problem) -> Plan:
        # grid_and_cells written out: one clock read between the world queries and the search
        started = time.perf_counter()
        known = self._known_endpoints(problem)
        if known is not None:
            grid, start, goal = known
        else:
            grid = self.grid_for(problem)
            cells = endpoint_cells(grid, problem)
            if type(cells) is Plan:
                cells.stats.collision_time_s = cells.stats.time_s = time.perf_counter() - started
                return cells
            start, goal = cells
        queried_at = time.perf_counter()
        plan = to_plan(self.search(grid, start, goal), grid)
        stats = plan.stats
        stats.time_s = time.perf_counter() - started
        stats.collision_time_s = queried_at - started
        if plan.status is PlanStatus.SOLVED:
            self.annotate(plan, grid)
        return plan

    def grid_and_cells(self, problem: Problem) -> tuple[OccupancyGrid, Any, float]:
        """(grid, endpoint cells or an invalid_start/invalid_goal Plan, seconds): the world
        queries of a grid plan, timed (PlanStats.collision_time_s): the world's occupancy grid
        for the footprint (built on first use, cached after) and the endpoint cells (those
        `validate` already found, when it did). The search itself reads the grid's array, no
        world query."""
        started = time.perf_counter()
        known = self._known_endpoints(problem)
        if known is not None:
            return known[0], known[1:], time.perf_counter() - started
        grid = self.grid_for(problem)
        cells = endpoint_cells(grid, problem)
        seconds = time.perf_counter() - started
        if isinstance(cells, Plan):
            cells.stats.collision_time_s = seconds
            cells.stats.time_s = seconds
        return grid, cells, seconds

    @abstractmethod
    def search(self, grid: OccupancyGrid, start: tuple[int, int], goal: tuple[int, int]) -> SearchResult:
        """Search the grid between two free cells."""

    def session(self, problem: Problem, initial: Plan) -> PathSession:
        return GridPathSession(self, problem, initial)


class GridPathSession(PathSession):
    """Follow the planned cells; replan when the robot's actual cell is not the expected one."""

    def __init__(self, planner: GridPlanner, problem: Problem, initial: Plan) -> None:
        super().__init__(planner, problem, initial)
        self.grid = planner.grid_for(problem)

    def displaced(self, position: Point, expected: Point) -> bool:
        return self.grid.clamped_cell_of(*position) != self.grid.clamped_cell_of(*expected)


def native_endpoints(planner: GridPlanner, problem: Problem) -> tuple | None:
    """(problem, start, goal, footprint, world, grid, start cell, goal cell) when both endpoints
    are free on a grid the endpoint check and the search share, else None (ask `collision`).

    That is a GridWorld answering `collision` and `occupancy` itself, a disc footprint and the
    world's own resolution, and both endpoints in cells `GridWorld.search_cells` calls free
    for the disc everywhere (so `collision` is None there) and free in the searched grid
    (`occupancy(resolution, disc)`): then these lookups give `validate_endpoints`' answer.
    Elsewhere (an endpoint near an obstacle, where only the exact test decides) None."""
    world, footprint = problem.world, problem.footprint
    kind = type(world)
    if type(footprint) is not Disc or kind.collision is not GridWorld.collision \
            or kind.occupancy is not GridWorld.occupancy:
        return None
    planning = world.layers.planning
    resolution = planner.params.resolution
    if resolution is not None and not math.isclose(resolution, planning.resolution):
        return None
    grid, sure = world.search_cells(footprint.radius, planner.crosses_cells)
    b = planning.bounds
    start, goal = problem.start, problem.goal
    x, y, u, v = start[0], start[1], goal[0], goal[1]
    if not (b.xmin <= x <= b.xmax and b.ymin <= y <= b.ymax and b.xmin <= u <= b.xmax
            and b.ymin <= v <= b.ymax):
        return None
    s = grid.clamped_cell_of(x, y)
    g = grid.clamped_cell_of(u, v)
    if not (sure[s[1], s[0]] and sure[g[1], g[0]]):
        return None
    return problem, start, goal, footprint, world, grid, s, g


def endpoint_cells(grid: OccupancyGrid, problem: Problem) -> tuple[tuple[int, int], tuple[int, int]] | Plan:
    """The start and goal cells, or an invalid_start / invalid_goal Plan if either is blocked."""
    a, b = problem.start, problem.goal
    start = grid.clamped_cell_of(a[0], a[1])
    goal = grid.clamped_cell_of(b[0], b[1])
    blocked = grid.blocked
    if blocked[start[1], start[0]] or blocked[goal[1], goal[0]]:
        for which, point, (ix, iy), status in (
                ("start", problem.start, start, PlanStatus.INVALID_START),
                ("goal", problem.goal, goal, PlanStatus.INVALID_GOAL)):
            if blocked[iy, ix]:
                radius = problem.footprint.bounding_radius
                grown = (f" grown for the robot's {radius:g} m radius (a cell this near an "
                         "obstacle is blocked so that the planner's moves clear it)") if radius > 0 else ""
                return Plan(status, message=f"{which} ({point[0]:g}, {point[1]:g}) falls in "
                            f"blocked cell ({ix}, {iy}) of the {grid.resolution:g} m grid{grown}")
    return start, goal
