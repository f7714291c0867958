"""What `hybrid-astar` and `lattice` share: parameters, collision masks from the world's own
occupancy grids, the holonomic heuristic, the call into the compiled core, the dense path.

Why: the two planners differ only in their motion primitives; everything that turns a navfw
Problem into arrays for navfw.se2.kernel and its answer back into an SE(2) Plan lives here.
"""

from __future__ import annotations

import inspect
import math
import time
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from navfw import errors
from navfw.footprint import Disc, NonConvexPolygon, Polygon, pieces_of
from navfw.defaults import free_heading_at, validate_endpoints
from navfw.interfaces import Planner, PlannerParams
from navfw.params import param
from navfw.types import Plan, PlanDrawing, PlanStats, PlanStatus, Problem
from navfw.compile_clock import planning_clock_ns

SPACES = ("auto", "reeds-shepp", "dubins")
#: Turning radius of a plan-only call that names no robot and no `turning_radius` (documented
#: in docs/se2.md; a robot that is known and turns on the spot is refused instead).
PLAN_ONLY_TURNING_RADIUS = 0.5
#: How far (m) a dense path's last pose may lie from the goal before the plan is not `solved`.
GOAL_TOLERANCE = 1e-6
#: How far (in cell diagonals) a move out of a start or into a goal that the conservative grid
#: refuses may reach to get clear of the check margin (navfw.se2.endpoints).
END_MOVE_CELLS = 10


@dataclass(frozen=True)
class SE2GridParams(PlannerParams):
    turning_radius: float = param(0.0, "minimum turning radius in metres (0 = the run's robot's; "
                                  f"{PLAN_ONLY_TURNING_RADIUS:g} m when no robot is given)",
                                  low=0.0)
    space: str = param("auto", "reeds-shepp: forward and reverse motion; dubins: forward only; "
                       "auto: dubins when the run's robot cannot reverse, else reeds-shepp",
                       choices=SPACES)
    resolution: float | None = param(None, "grid cell size in metres (none = the world's own, "
                                     "at most a fifth of the turning radius)", type=float, low=1e-4)
    reverse_penalty: float = param(2.0, "cost multiplier of reverse motion", low=1.0)
    change_penalty: float = param(1.0, "cost in metres added per change of direction", low=0.0)
    turn_penalty: float = param(1.05, "cost multiplier of turning primitives", low=1.0)
    goal_heading_tolerance: float = param(0.0, "the path may end within this many radians of "
                                          "the goal heading", low=0.0, high=math.pi)
    analytic_ratio: float = param(3.5, "try the analytic shot to the goal about every "
                                  "h / (ratio * 4 steps) expansions (0 = every expansion)", low=0.0)
    heuristic_resolution: float = param(0.4, "cell size (m) of the holonomic Dijkstra grid, "
                                        "rounded to a multiple of the grid's", low=1e-4)
    nonholonomic_window: float = param(0.0, "evaluate the Dubins / Reeds-Shepp heuristic within "
                                       "this many metres of the goal (0 = 10 turning radii)",
                                       low=0.0)
    heuristic_weight: float = param(1.3, "f = g + weight * h: above 1 the search is greedier "
                                    "(faster, paths up to weight x longer in the worst case)",
                                    low=1.0)
    shortcut: bool = param(True, "replace runs of the found path by cheaper collision-free "
                           "Dubins / Reeds-Shepp curves (as OMPL's path simplifier does)")
    max_expansions: int = param(0, "stop after this many expansions (0 = no limit)", low=0)
    state_cell: float = param(0.0, "cell size (m) of the search's closed set (0 = hybrid-astar: "
                              "its primitives' length; lattice: 4 grid cells)", low=0.0)


@dataclass(frozen=True)
class Primitives:
    """Motion primitives per start heading: rows start[b]:start[b+1] of steer / lengths (m)."""

    start: np.ndarray      # (key_bins + 1,) int64
    steer: np.ndarray      # (P, S) int64, -1 right, 0 straight, +1 left
    lengths: np.ndarray    # (P, S) float64 metres, negative = reverse
    key_of_fine: np.ndarray  # (fine,) int64: the search's heading bin of each fine heading bin
    key_bins: int
    #: (key_bins,) each bin's nominal heading (radians), which its primitives' swept masks
    #: start from (navfw.se2.swept); None = no swept masks.
    key_headings: np.ndarray | None = None

    @property
    def row_headings(self) -> np.ndarray:
        """(P,) the nominal start heading of every primitive row."""
        return np.repeat(np.asarray(self.key_headings, dtype=float), np.diff(self.start))


@dataclass(frozen=True)
class CollisionModel:
    """The arrays the core checks poses with (see navfw.se2.kernel)."""

    blocked: np.ndarray    # (ny, nx) bool
    xmin: float
    ymin: float
    resolution: float
    runs: np.ndarray       # (R, 3) int64 row runs (dy, dx0, dx1) of the masks
    mask_start: np.ndarray  # (mask_bins + 1,) int64: bin b's runs are mask_start[b]:[b + 1]
    mask_of_fine: np.ndarray  # (fine,) int64
    fine: int
    step: float            # sub-step (m) of every motion check
    #: Blocked cells per row left of each column, (ny, nx + 1) int32 (a run's test).
    rowsum: np.ndarray = None     # type: ignore[assignment]
    #: Chebyshev distance (cells) of every cell to the nearest blocked or outside cell, and the
    #: largest Chebyshev norm of a mask cell: a pose whose cell is clearer than `far` is free
    #: without reading its mask (navfw.se2.kernel.pose_free).
    clear: np.ndarray = None      # type: ignore[assignment]
    far: int = 0
    #: The world's own exact pose test where a mask refuses a pose (navfw.se2.kernel.
    #: checked_pose_free): packed shapes and footprint, and the distance a placed footprint must
    #: keep from them (the world's margin plus the sub-steps' slack; < 0 = no exact test).
    exact_f: np.ndarray = field(default_factory=lambda: np.zeros(9))
    exact_i: np.ndarray = field(default_factory=lambda: np.zeros(4, dtype=np.int64))
    exact_margin: float = -1.0
    #: Swept masks per primitive set (navfw.se2.swept), built on first use.
    swept: dict = field(default_factory=dict, compare=False, repr=False)

    def swept_for(self, prims: "Primitives", radius: float) -> tuple:
        """(row headings, swept runs, their starts, their reach) of `prims` on this model; empty
        arrays (no swept test) for primitives without nominal headings."""
        if prims.key_headings is None:
            none = np.zeros(1, dtype=np.int64)
            return (np.zeros(len(prims.steer)), np.zeros((0, 3), dtype=np.int64),
                    np.zeros(len(prims.steer) + 1, dtype=np.int64), none)
        key = (prims.steer.tobytes(), prims.lengths.tobytes(), prims.key_headings.tobytes(), radius)
        if key not in self.swept:
            from navfw.se2.swept import swept_masks
            headings = prims.row_headings
            self.swept[key] = (headings,) + swept_masks(
                prims.steer, prims.lengths, headings, radius, self.step, self.resolution,
                self.runs, self.mask_start, self.mask_of_fine, self.fine)
        return self.swept[key]

    @property
    def pose_args(self) -> tuple:
        """The arguments after the pose of navfw.se2.kernel.checked_pose_free (and of every
        kernel function that checks motions)."""
        return (self.blocked, self.rowsum, self.clear, self.far, self.xmin, self.ymin,
                self.resolution, self.runs, self.mask_start, self.mask_of_fine, self.fine,
                self.exact_f, self.exact_i, self.exact_margin)


@dataclass
class SearchEnds:
    """Where the search starts (roots, entered at root_g after driving root_dir) and the poses
    its analytic shot may end at (targets, costing target_g more); leave / enter hold, per root
    and per target, the checked move from the start or into the goal (None: the endpoint itself)."""

    roots: np.ndarray       # (R, 3)
    root_g: np.ndarray      # (R,)
    root_dir: np.ndarray    # (R,) int8
    leave: list
    targets: np.ndarray     # (T, 3)
    target_g: np.ndarray    # (T,)
    bearing_slot: bool      # target 0's heading is the bearing from the node (free heading)
    enter: list


def _takes_footprint(world: Any) -> bool:
    """Whether the world speaks the 0.2 contract (footprints) rather than 0.1 radii."""
    names = list(inspect.signature(world.occupancy).parameters)
    return len(names) >= 2 and names[1] != "radius"


def world_occupancy(world: Any, resolution: float, radius: float):
    """world.occupancy for a disc of `radius`, in the 0.2 (footprint) or 0.1 (radius) form."""
    if _takes_footprint(world):
        return world.occupancy(resolution, Disc(radius))
    return world.occupancy(resolution, radius)


def problem_footprint(problem: Problem):
    footprint = getattr(problem, "footprint", None)
    return footprint if footprint is not None else Disc(float(problem.radius))


def footprint_cells(world: Any, resolution: float, disc: Disc):
    """The cells a disc robot's reference point must avoid at `resolution`, as the world itself
    decides. Where the world's occupancy covers cells (`World.occupancy_covers_cells`, grid
    worlds): its own grid for the disc, resampled conservatively (a cell is blocked when it
    overlaps a blocked world cell), with cells reaching past the bounds blocked too. Elsewhere:
    the world's occupancy (rasterised at cell centres)."""
    from navfw.grid import OccupancyGrid
    grid = world_occupancy(world, resolution, disc.radius)
    if not world.occupancy_covers_cells:
        return grid
    b = world.bounds
    xs = grid.xmin + np.arange(1, grid.nx + 1) * grid.resolution
    ys = grid.ymin + np.arange(1, grid.ny + 1) * grid.resolution
    beyond = (xs > b.xmax + 1e-9)[None, :] | (ys > b.ymax + 1e-9)[:, None]
    if not beyond.any():
        return grid
    return OccupancyGrid(grid.blocked | beyond, grid.xmin, grid.ymin, grid.resolution, grid.cost)


def disc_grid(world: Any, resolution: float, radius: float, margin: float):
    """A grid at `resolution` whose free cells keep a disc of `radius` at any point within
    `margin` of the cell's centre free under the world's own queries.

    On a world whose occupancy covers cells (grid worlds) the world's cells for the disc are
    resampled and then grown by the margin at
    the planner's resolution: growing the world's coarse cells by a sub-cell margin would be a
    no-op (a world cell is marked only when its centre is that close), which let the chord
    between two sub-steps cut an obstacle's corner. Elsewhere the world's occupancy for the
    disc grown by the margin (free at a cell centre = free within the margin of it).
    """
    if world.occupancy_covers_cells:
        return footprint_cells(world, resolution, Disc(radius)).inflated(margin)
    return world_occupancy(world, resolution, radius + margin)


def exact_pose_test(world: Any, footprint: Polygon | NonConvexPolygon, step: float,
                    radius: float) -> dict:
    """The CollisionModel fields of the world's own exact pose test for a polygon footprint
    (a non-convex one's pieces all tested in one call), when its queries offer one in packed
    form (`pose_test_arrays`, the scene worlds); {} when
    not. The margin keeps every pose between two checked sub-steps (half a step away, turned
    by at most half a step's arc) as free as the world's margin: the footprint's points move
    at most step/2 + bounding radius x step / (2 r_min) between them."""
    arrays = getattr(world.queries(footprint), "pose_test_arrays", None)
    packed = arrays() if arrays is not None else None
    if packed is None:
        return {}
    f, i, world_margin = packed
    slack = step / 2.0 + footprint.bounding_radius * step / (2.0 * radius) + 2.0 * GOAL_TOLERANCE
    return {"exact_f": f, "exact_i": i, "exact_margin": float(world_margin) + slack}


class SE2GridPlanner(Planner):
    """Base of the grid SE(2) planners: subclasses say which primitives to search with."""

    Params: ClassVar[type] = SE2GridParams
    #: Heading bins of the collision masks (and of Hybrid-A*'s closed set).
    mask_bins: ClassVar[int] = 72

    def __init__(self, **params: Any) -> None:
        super().__init__(**params)
        self._cache: dict = {}
        self._world_cache: dict = {}
        self._cached_world: Any = None
        self.robot: Any = None

    def use_robot(self, robot: Any) -> None:
        """The run's robot (the runner hands it over, as to the OMPL SE(2) planners): its
        turning radius serves when the `turning_radius` parameter is 0."""
        self.robot = robot

    def robot_params(self, robot: Any) -> dict[str, Any]:
        """The robot's turning radius when `turning_radius` is left at 0 (= the robot's)."""
        if self.params.turning_radius or robot.turning_radius <= 0.0:
            return {}
        return {"turning_radius": robot.turning_radius}

    # -- inputs -------------------------------------------------------------------------------
    def turning_radius(self, problem: Problem) -> float:
        """The parameter, else the run's robot's (one line, BadInput, when that robot turns on
        the spot), else PLAN_ONLY_TURNING_RADIUS for a plan-only call with no robot."""
        if self.params.turning_radius > 0:
            return float(self.params.turning_radius)
        if self.robot is not None:
            refusal = self.cannot_plan_for(self.robot)
            if refusal is not None:
                raise errors.BadInput(f"{self.label()}: {refusal}; set planner.turning_radius=R "
                                      "(metres) or use --robot bicycle")
            return float(self.robot.turning_radius)
        return PLAN_ONLY_TURNING_RADIUS

    def cannot_plan_for(self, robot: Any) -> str | None:
        """A robot that turns on the spot gives no turning radius, so unless the parameter
        sets one there are no curves to plan with."""
        if self.params.turning_radius > 0 or float(robot.turning_radius) > 0:
            return None
        name = getattr(robot, "name", "") or type(robot).__name__
        return f"the robot {name!r} turns on the spot, so it gives no turning radius"

    def world_cache(self, world: Any) -> dict:
        """Grids and masks of `world`, kept on the world object itself, so every planner on the
        same world shares them (a new planner per bench run or API call, children forked
        after the bench's warm-up) and they go with the world (an id() key could be reused by
        a new world after the old one is freed). A world without a __dict__ gets a cache kept
        on this planner for the last world only."""
        store = getattr(world, "__dict__", None)
        if isinstance(store, dict):
            return store.setdefault("_se2_grid_cache", {})
        if self._cached_world is not world:
            self._cached_world = world
            self._world_cache = {}
        return self._world_cache

    def space(self) -> str:
        """The `space` parameter; `auto` is dubins for a robot that cannot reverse (the
        bicycle's default `reverse=false`: a Reeds-Shepp plan's cusps would leave it stuck)."""
        if self.params.space != "auto":
            return self.params.space
        reverses = self.robot is None or self.robot.can_reverse
        return "reeds-shepp" if reverses else "dubins"

    def resolution(self, problem: Problem, radius: float) -> float:
        """The search grid: on a coarse world grid (hw0's 1 m cases) one-cell primitives and
        the cell-sized check margin would not fit a car, so cells are at most r_min / 5."""
        if self.params.resolution:
            return float(self.params.resolution)
        return float(min(problem.world.default_resolution, radius / 5.0))

    def primitives(self, radius: float, resolution: float, reverse: bool) -> Primitives:
        raise NotImplementedError

    def default_state_cell(self, prims: Primitives, resolution: float) -> float:
        """The closed set's cell size when `state_cell` is 0: the grid's (lattice poses lie on
        grid points, so states that meet share a cell anyway)."""
        return resolution

    def collision_model(self, problem: Problem, resolution: float, fine: int) -> CollisionModel:
        """Masks per heading bin; for a disc one offset on a grid that blocks every cell closer
        than the check margin to a cell the world blocks for the disc."""
        footprint = problem_footprint(problem)
        step = resolution / 2.0
        cache = self.world_cache(problem.world)
        # what the model depends on besides the world: the footprint, the grid, the heading
        # bins, and (for a polygon) the turning radius in the sub-step's heading slack
        turns = isinstance(footprint, (Polygon, NonConvexPolygon))
        key = ("collision", resolution, footprint, fine, self.mask_bins,
               self.turning_radius(problem) if turns else None)
        cached = cache.get(key)
        if cached is not None:
            return cached
        world = problem.world
        if turns:
            from navfw.se2.cells import footprint_masks
            grid = footprint_cells(world, resolution, Disc(0.0))
            # Headings between two sub-steps are within half a step's turn of one of them; when
            # the fine heading bins are not the masks' own, rounding a fine bin to a mask bin
            # adds up to half a fine bin.
            turn_slack = step / self.turning_radius(problem) / 2.0
            if fine != self.mask_bins:
                turn_slack += math.pi / fine
            offsets, starts = footprint_masks(pieces_of(footprint), resolution, self.mask_bins,
                                              step / 2.0, turn_slack)
            mask_of_fine = np.round(np.arange(fine) * self.mask_bins / fine).astype(np.int64) \
                % self.mask_bins
        else:
            # The reference point may be anywhere in its cell (half a diagonal from the centre)
            # and the straight chord between two sub-steps half a step from one of them.
            margin = resolution * math.sqrt(0.5) + step / 2.0 + 2.0 * GOAL_TOLERANCE
            grid = disc_grid(world, resolution, footprint.radius, margin)
            offsets = np.zeros((1, 2), dtype=np.int64)
            starts = np.array([0, 1], dtype=np.int64)
            mask_of_fine = np.zeros(fine, dtype=np.int64)
        from navfw.se2.cells import row_runs
        from navfw.se2.kernel import chebyshev_clearance, row_prefix_sums
        blocked = np.ascontiguousarray(grid.blocked)
        runs, starts = row_runs(offsets, starts)
        far = int(np.abs(runs).max()) if len(runs) else 0
        exact = {}
        if isinstance(footprint, (Polygon, NonConvexPolygon)):
            exact = exact_pose_test(world, footprint, step, self.turning_radius(problem))
        model = CollisionModel(blocked, grid.xmin, grid.ymin, grid.resolution, runs, starts,
                               mask_of_fine, fine, step, row_prefix_sums(blocked),
                               chebyshev_clearance(blocked), far, **exact)
        cache[key] = model
        return model

    def holonomic(self, problem: Problem, resolution: float, goal: tuple[float, float]):
        """The 2-D Dijkstra distances from the goal on a coarser grid (optimistic: a coarse
        cell is blocked only when all its cells are), grown by the footprint's inscribed radius."""
        from navfw.se2.kernel import dijkstra_from
        footprint = problem_footprint(problem)
        factor = max(1, int(round(self.params.heuristic_resolution / resolution)))
        cache = self.world_cache(problem.world)
        key = ("coarse", resolution, footprint, factor)
        coarse = cache.get(key)
        if coarse is None:
            grid = world_occupancy(problem.world, resolution, footprint.inscribed_radius)
            b = grid.blocked
            ny, nx = (b.shape[0] + factor - 1) // factor, (b.shape[1] + factor - 1) // factor
            padded = np.ones((ny * factor, nx * factor), dtype=bool)
            padded[:b.shape[0], :b.shape[1]] = b
            coarse = (padded.reshape(ny, factor, nx, factor).all(axis=(1, 3)), grid.xmin, grid.ymin,
                      resolution * factor)
            cache[key] = coarse
        blocked, xmin, ymin, cres = coarse
        gx = min(max(int((goal[0] - xmin) // cres), 0), blocked.shape[1] - 1)
        gy = min(max(int((goal[1] - ymin) // cres), 0), blocked.shape[0] - 1)
        return dijkstra_from(blocked, gx, gy, cres), xmin, ymin, cres

    def warm_up_problem(self, problem: Problem) -> None:
        """Build the collision model (masks, grid, clearance) and the coarse heuristic grid a
        plan of `problem` needs, cached on its world, outside any timed plan: the bench's
        parent calls it per task, so its forked runs inherit them (as they inherit the
        world's occupancy grids); a plan afterwards on the same world and footprint reuses
        them."""
        radius = self.turning_radius(problem)
        res = self.resolution(problem, radius)
        prims = self.primitives(radius, res, self.space() == "reeds-shepp")
        self.collision_model(problem, res, len(prims.key_of_fine)).swept_for(prims, radius)
        self.holonomic(problem, res, (problem.goal[0], problem.goal[1]))

    def warm_up(self, world: Any = None) -> None:
        """Load (or compile) every compiled function a plan calls, outside any timed plan, by
        planning once on a small empty grid with this planner's own settings."""
        from navfw.grid import OccupancyGrid
        from navfw.grid.world import GridLayers, GridWorld
        from navfw.pose import Pose

        if world is not None and self.params.resolution is not None:
            from navfw.limits import check_resolution

            check_resolution(world, float(self.params.resolution))   # named for the real world
        class _Empty(GridWorld):
            def build_layers(self) -> GridLayers:
                grid = OccupancyGrid(np.zeros((40, 40), dtype=bool), 0.0, 0.0, 0.1)
                return GridLayers(grid, grid)

        scratch = _Empty()
        # The compiled code is the same for any radius: a robot that would be refused (it turns
        # on the spot) is refused by the plan, not by its warm-up; the real world's grids stay.
        saved = self._cache, self._world_cache, self._cached_world, self.robot
        self._cache, self.robot = {}, None
        try:
            for goal in (Pose(3.0, 3.0, 1.0), Pose(3.0, 3.0)):
                self.solve(Problem(scratch, Pose(1.0, 1.0, 0.0), goal, 0.0, 0))
        finally:
            self._cache, self._world_cache, self._cached_world, self.robot = saved

    # -- the search ---------------------------------------------------------------------------
    def validate(self, problem: Problem) -> Plan | None:
        """A pose without a heading is usable when the footprint is free at some heading: the
        search picks the heading (a start's facing the goal if free, a goal's among its own)."""
        return validate_endpoints(problem, any_heading=True)

    def solve(self, problem: Problem) -> Plan:
        from navfw.se2 import kernel
        p = self.params
        started = time.perf_counter()
        radius = self.turning_radius(problem)
        res = self.resolution(problem, radius)
        reverse = self.space() == "reeds-shepp"
        prims = self.primitives(radius, res, reverse)
        fine = len(prims.key_of_fine)
        queried = time.perf_counter()
        model = self.collision_model(problem, res, fine)
        queries = time.perf_counter() - queried     # world queries: masks, then the endpoints
        start_theta = getattr(problem.start, "theta", None)
        goal_theta = getattr(problem.goal, "theta", None)
        robot_heading = self.robot.heading if self.robot is not None else None
        if start_theta is None and robot_heading is not None:
            start_theta = float(robot_heading)    # where the run's robot starts (runner, control planners)
        elif start_theta is None:   # plan only: leave facing the goal (or as near as is free)
            bearing = math.atan2(problem.goal[1] - problem.start[1], problem.goal[0] - problem.start[0])
            start_theta = free_heading_at(problem, problem.start, bearing)
            if start_theta is None:
                start_theta = bearing
        start = np.array([problem.start[0], problem.start[1], start_theta])
        goal = np.array([problem.goal[0], problem.goal[1]])
        free_heading = goal_theta is None
        goal_headings = self.goal_headings(goal_theta)
        queried = time.perf_counter()
        ends = self.endpoints(problem, model, start, goal, goal_headings, free_heading, radius,
                              res, reverse)
        queries += time.perf_counter() - queried
        if isinstance(ends, Plan):
            ends.stats.collision_time_s = queries
            return ends
        hol = self.holonomic(problem, res, (goal[0], goal[1]))
        space = kernel.SPACE_REEDS_SHEPP if reverse else kernel.SPACE_DUBINS
        goal_pose = np.array([goal[0], goal[1], goal_headings[0]])
        out = self.run_search(model, prims, ends, goal_pose, free_heading, radius, space, hol)
        status, chain, shot_steer, shot_len, expanded, nx_, ny_, nt_, nprim, ng, target, closed = out
        stats = PlanStats(expanded=int(expanded), graph_states=len(nx_), collision_time_s=queries)
        # Expanded nodes as such (the plot's "expanded (N)" is the run's count), the poses only
        # generated as the search's other vertices.
        drawing = PlanDrawing(expanded=np.column_stack((nx_[closed], ny_[closed])),
                              vertices=np.column_stack((nx_[~closed], ny_[~closed])))
        if status != kernel.SOLVED:
            message = {kernel.NO_PATH: "the search exhausted every reachable pose without "
                       "reaching the goal", kernel.BUDGET: "the search used up its time or "
                       "expansion budget", kernel.FULL: "the search ran out of node storage"}[status]
            kind = PlanStatus.NO_PATH if status == kernel.NO_PATH else PlanStatus.TIMEOUT
            return Plan(kind, np.empty((0, 3)), math.inf, stats, drawing, message)
        path = None
        for shortcut in ((True, False) if p.shortcut else (False,)):
            pieces = self.dense_path(start, ends, chain, target, nprim, ng, nx_, ny_, nt_,
                                     shot_steer, shot_len, prims, model, radius, space, shortcut)
            path = np.concatenate([piece for piece in pieces if len(piece)])
            miss = math.hypot(path[-1, 0] - goal[0], path[-1, 1] - goal[1])
            if miss <= GOAL_TOLERANCE:
                break
        path[:, 2] = wrap_headings(path[:, 2])
        if miss > GOAL_TOLERANCE:
            # Not expected (every curve ends on its target pose); never reported as solved.
            return Plan(PlanStatus.APPROXIMATE, path, math.inf, stats, drawing,
                        f"the dense path ends {miss:.3g} m from the goal (at ({path[-1, 0]:g}, "
                        f"{path[-1, 1]:g}))")
        path[-1, :2] = goal      # rounding only (<= GOAL_TOLERANCE): the path ends on the goal
        if goal_theta is not None and p.goal_heading_tolerance == 0.0:
            path[-1, 2] = goal_theta
        cost = float(np.sum(np.hypot(*np.diff(path[:, :2], axis=0).T)))  # metres driven
        stats.time_s = time.perf_counter() - started
        stats.extra["direction_changes"] = direction_changes(path)
        stats.extra["turning_radius"] = radius
        stats.extra["space"] = self.space()
        return Plan(PlanStatus.SOLVED, path, cost, stats, drawing, "")

    def endpoints(self, problem: Problem, model: CollisionModel, start, goal, goal_headings,
                  free_heading: bool, radius: float, res: float, reverse: bool
                  ) -> "SearchEnds | Plan":
        """Where the search starts and what its analytic shot may end at. An endpoint the
        planner's conservative check refuses although the world calls it free is left (entered)
        by short moves checked with the world's own queries (navfw.se2.endpoints); with none,
        invalid_start / invalid_goal."""
        from navfw.se2 import kernel
        from navfw.se2.endpoints import end_moves
        args = model.pose_args

        def grid_free(x: float, y: float, th: float) -> bool:
            return bool(kernel.checked_pose_free(x, y, th, *args))

        p = self.params
        footprint = problem_footprint(problem)
        unit = math.sqrt(2.0) * res
        move_args = dict(radius=radius, step=model.step, unit=unit, reverse=reverse,
                         grid_free=grid_free, penalties=(p.reverse_penalty, p.turn_penalty),
                         longest=END_MOVE_CELLS * unit)

        def refused(which: str, pose, status: PlanStatus) -> Plan:
            return Plan(status, message=f"{which} pose ({pose[0]:g}, {pose[1]:g}, {pose[2]:.3g}) "
                        f"leaves the footprint less than the planner's {model.step:g} m check "
                        f"margin from a blocked cell of the {res:g} m grid, and no short move "
                        "the world calls free leads out of that margin"
                        + _overhang_note(problem.world.bounds, footprint, pose, model.step))

        start_pose = (float(start[0]), float(start[1]), float(start[2]))
        if grid_free(*start_pose):
            roots, root_g, root_dir, leave = [start_pose], [0.0], [0], [None]
        else:
            moves = end_moves(problem.world, footprint, start_pose, entering=False, **move_args)
            if not moves:
                return refused("start", start_pose, PlanStatus.INVALID_START)
            roots = [m.pose for m in moves]
            root_g = [m.cost for m in moves]
            root_dir = [m.direction for m in moves]
            leave = list(moves)
        # a free heading: the goal by every other of its 16 headings (moves in are checked by
        # the world in Python, so fewer of them)
        headings = goal_headings[1::2] if free_heading else goal_headings
        goal_poses = [(float(goal[0]), float(goal[1]), float(h)) for h in headings]
        bearing_slot = free_heading
        if any(grid_free(float(goal[0]), float(goal[1]), float(h)) for h in goal_headings):
            targets = [(float(goal[0]), float(goal[1]), float(h)) for h in goal_headings]
            target_g, enter = [0.0] * len(targets), [None] * len(targets)
        else:
            moves = [m for pose in goal_poses
                     for m in end_moves(problem.world, footprint, pose, entering=True, **move_args)]
            if not moves:
                return refused("goal", goal_poses[0], PlanStatus.INVALID_GOAL)
            targets = [m.pose for m in moves]
            target_g = [m.cost for m in moves]
            enter = list(moves)
            bearing_slot = False
        return SearchEnds(np.array(roots, dtype=float), np.array(root_g, dtype=float),
                          np.array(root_dir, dtype=np.int8), leave,
                          np.array(targets, dtype=float), np.array(target_g, dtype=float),
                          bearing_slot, enter)

    def run_search(self, model: CollisionModel, prims: Primitives, ends: "SearchEnds",
                   goal_pose, free_heading: bool, radius: float, space: int, hol) -> tuple:
        """The compiled search, restarted with 8x the node storage when it fills up."""
        from navfw.se2 import kernel
        p = self.params
        hol_dist, hxmin, hymin, hres = hol
        deadline = planning_clock_ns() + int(p.time_limit * 1e9)
        window = p.nonholonomic_window or 10.0 * radius
        capacity = 1 << 16
        swept = model.swept_for(prims, radius)
        while True:
            out = kernel.search(
                model.blocked, model.rowsum, model.clear, model.far, model.xmin, model.ymin,
                model.resolution, model.runs, model.mask_start, model.mask_of_fine,
                prims.key_of_fine, model.fine,
                prims.key_bins, ends.roots, ends.root_g, ends.root_dir, goal_pose, free_heading,
                ends.targets, ends.target_g, ends.bearing_slot, radius, space, window,
                p.heuristic_weight, prims.start, prims.steer, prims.lengths, model.step,
                hol_dist, hxmin, hymin, hres, p.reverse_penalty, p.change_penalty,
                p.turn_penalty, p.analytic_ratio, p.max_expansions, deadline, capacity,
                p.state_cell or self.default_state_cell(prims, model.resolution),
                model.exact_f, model.exact_i, model.exact_margin, *swept)
            if out[0] != kernel.FULL or capacity >= 1 << 25:
                return out
            capacity *= 8

    def dense_path(self, start, ends: "SearchEnds", chain, target, nprim, ng, nx_, ny_, nt_,
                   shot_steer, shot_len, prims, model, radius, space, shortcut: bool
                   ) -> list[np.ndarray]:
        """The solved path sampled every sub-step: the move out of the start (when the search
        began at such a move's end), each node's primitive from its parent, the analytic shot,
        the move into the goal (when the shot ended at one); with `shortcut`, runs of the
        search's own poses replaced by cheaper free curves (from the start itself when the move
        out of it is `loose`)."""
        from navfw.se2 import kernel
        from navfw.se2.curves import walk
        p = self.params
        leave = ends.leave[-1 - int(nprim[chain[0]])]
        enter = ends.enter[int(target)]
        # Poses along the search's answer: the chain's nodes, then where the shot ends.
        shot_end = walk(nx_[chain[-1]], ny_[chain[-1]], nt_[chain[-1]], shot_steer, shot_len,
                        radius, 1e9)[-1]
        xs = np.append(nx_[chain], shot_end[0])
        ys = np.append(ny_[chain], shot_end[1])
        ts = np.append(nt_[chain], shot_end[2])
        shot_cost = kernel._shot_cost(shot_steer, shot_len, radius, p.reverse_penalty,
                                      p.change_penalty, 0)
        gs = np.append(ng[chain], ng[chain[-1]] + shot_cost)
        if leave is None:
            xs[0], ys[0], ts[0] = start
        lead = int(leave is not None and leave.loose)   # the start, then the move, may be cut
        if lead:
            xs, ys, ts = (np.insert(v, 0, s) for v, s in zip((xs, ys, ts), start))
            gs = np.insert(gs, 0, gs[0] - leave.cost)
        n = len(xs)
        jump = np.full(n, -1, dtype=np.int64)
        if shortcut and n > 2:
            jump, cut_steer, cut_len = kernel.shortcut(
                xs, ys, ts, gs, radius, space, model.step, p.reverse_penalty, p.change_penalty,
                *model.pose_args)
        pieces = [start[None, :]]
        if leave is not None and not lead:
            pieces.append(leave.poses[1:])
        i = 0
        while i < n - 1:
            x, y, th = pieces[-1][-1]
            if jump[i] >= 0:
                pieces.append(walk(x, y, th, cut_steer[i], cut_len[i], radius, model.step)[1:])
                i = int(jump[i])
            elif lead and i == 0:
                pieces.append(leave.poses[1:])
                i += 1
            elif i + 1 < n - 1:
                k = nprim[chain[i + 1 - lead]]
                pieces.append(walk(x, y, th, prims.steer[k], prims.lengths[k] / radius, radius,
                                   model.step)[1:])
                i += 1
            else:
                pieces.append(walk(x, y, th, shot_steer, shot_len, radius, model.step)[1:])
                i += 1
        if enter is not None:
            pieces.append(enter.poses[1:])
        return pieces

    def goal_headings(self, goal_theta: float | None) -> np.ndarray:
        """The headings an analytic shot may end at: the goal's (and within its tolerance), or
        for a free heading the bearing from the node (slot 0, filled in the core) and 16 more."""
        if goal_theta is None:
            return np.linspace(-math.pi, math.pi, 17)
        tol = self.params.goal_heading_tolerance
        if tol <= 0:
            return np.array([goal_theta])
        return goal_theta + np.array([0.0, -tol / 2, tol / 2, -tol, tol])


def wrap_headings(theta: np.ndarray) -> np.ndarray:
    """navfw.pose.wrap_angle of every heading at once, bit for bit (the same fmod and steps):
    a per-pose Python call cost 4-7 ms on a 1,500-pose raster-warehouse path."""
    wrapped = np.fmod(theta + math.pi, 2.0 * math.pi)
    wrapped = np.where(wrapped < 0.0, wrapped + 2.0 * math.pi, wrapped)
    result = wrapped - math.pi
    return np.where(result >= math.pi, -math.pi, result)


def direction_changes(path: np.ndarray) -> int:
    """How many times an SE(2) path switches between forward and reverse."""
    if len(path) < 3:
        return 0
    d = np.diff(path[:, :2], axis=0)
    forward = d[:, 0] * np.cos(path[:-1, 2]) + d[:, 1] * np.sin(path[:-1, 2])
    signs = np.sign(forward[np.abs(forward) > 1e-9])
    return int(np.count_nonzero(np.diff(signs)))


def _overhang_note(bounds: Any, footprint: Any, pose: tuple[float, float, float],
                   margin: float) -> str:
    """Why a pose the world calls free may still be refused: its footprint (plus the margin)
    reaches past the map's edge, which the planner's grid treats as blocked ("" otherwise)."""
    if hasattr(footprint, "at"):
        pts = footprint.at(*pose)
        lo, hi = pts.min(axis=0) - margin, pts.max(axis=0) + margin
    else:
        r = float(footprint.bounding_radius) + margin
        lo, hi = (pose[0] - r, pose[1] - r), (pose[0] + r, pose[1] + r)
    if lo[0] >= bounds.xmin and lo[1] >= bounds.ymin and hi[0] <= bounds.xmax and hi[1] <= bounds.ymax:
        return ""
    return (f" (the footprint and margin reach past the map's edge, x in [{bounds.xmin:g}, "
            f"{bounds.xmax:g}], y in [{bounds.ymin:g}, {bounds.ymax:g}], which the planner "
            "treats as blocked; the world bounds only the robot's reference point)")
