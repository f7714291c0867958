"""The Python objects OMPL calls back: validity checker, motion validator, terrain objective."""

from __future__ import annotations

import functools
import math
import operator
import time
import weakref
from typing import TYPE_CHECKING, Any, Callable

from navfw import errors
from navfw.ompl.discovery import modules
# The count of live callbacks lives in navfw.ompl.liveness (live_callbacks re-exported).
from navfw.ompl.liveness import LIVE_CALLBACKS, live_callbacks  # noqa: F401
from navfw.types import Problem

if TYPE_CHECKING:
    from navfw.ompl.curve_check import CurveCheck


class Counters:
    """Validity and motion checks made, the time spent in them, and the first exception a
    world callback raised.

    Time in world queries (PlanStats.collision_time_s): every motion check is timed (one
    perf_counter pair, against checks of 1-100 us); validity checks, which cost about as much
    as reading the clock twice, are timed one in TIME_EVERY and the total is extrapolated from
    their mean (`query_time`).
    """

    __slots__ = ("states", "motions", "error", "stop", "motion_time", "state_time", "states_timed",
                 "motion_states")

    #: One validity check in this many is timed (a power of two: tested with a mask).
    TIME_EVERY = 16

    def __init__(self) -> None:
        self.states = 0
        self.motions = 0
        self.error: BaseException | None = None
        #: Stops the running solve() at once (a C++ condition's terminate, for planners whose
        #: own stop condition navfw cannot poll from Python, such as the PRM family).
        self.stop: Callable[[], None] | None = None
        self.motion_time = 0.0
        self.state_time = 0.0
        self.states_timed = 0
        #: Poses a motion check tested itself (their time is inside motion_time, so they are
        #: counted apart from `states`, whose sampled mean time is extrapolated).
        self.motion_states = 0

    @property
    def pose_checks(self) -> int:
        """Every pose checked: by the validity checker and inside motion checks."""
        return self.states + self.motion_states

    def query_time(self) -> float:
        """Seconds spent in world queries: the motion checks' measured time plus the sampled
        validity checks' mean times their count."""
        states = self.state_time * self.states / self.states_timed if self.states_timed else 0.0
        return self.motion_time + states

    def record(self, exc: BaseException) -> None:
        """Keep the first exception a callback raised (Ctrl-C included) and stop the solve."""
        if self.error is None:
            self.error = exc
        if self.stop is not None:
            self.stop()

    def raise_recorded(self, culprit: str, planner: str, where: str = "") -> None:
        """After solve(): re-raise what a callback recorded, Ctrl-C as itself, anything else as
        PluginCrashed naming the `culprit` plugin(s) and the planner (`where`: e.g. " in a
        collision query")."""
        exc = self.error
        if isinstance(exc, KeyboardInterrupt):
            raise exc
        if exc is not None:
            raise errors.PluginCrashed(f"{culprit} raised {type(exc).__name__}{where} while "
                                       f"{planner} was planning: {exc}") from exc


def validity_checker(problem: Problem, counters: Counters, space: Any) -> Callable[[Any], bool]:
    """state -> bool: the footprint at the state's position is collision-free.

    Returns a real Python bool (OMPL's nanobind binding rejects numpy.bool_). An exception
    in the world is recorded and the state reported invalid; the planner then stops and the
    exception is raised after solve() returns, naming the world. Coordinates are read through
    the space (navfw.ompl.spaces.reader says why); the world answers through its fast
    queries (World.queries: compiled for the built-in worlds).
    """
    free = problem.world.queries(problem.planar_footprint).pose_free
    value = space.getValueAddressAtIndex
    return timed_checker(counters, lambda state: free(value(state, 0), value(state, 1)))


def timed_checker(counters: Counters, check: Callable[[Any], bool]) -> Callable[[Any], bool]:
    """OMPL's validity callback around `check`: counted, one in TIME_EVERY calls timed,
    exceptions recorded (see Counters)."""
    clock, mask = time.perf_counter, Counters.TIME_EVERY - 1

    def is_valid(state: Any) -> bool:
        try:   # everything inside: a Ctrl-C escaping into OMPL's threads would abort the process
            counters.states += 1
            if counters.states & mask:
                return check(state)
            started = clock()
            ok = check(state)
            counters.state_time += clock() - started
            counters.states_timed += 1
            return ok
        except BaseException as exc:  # noqa: BLE001 - carried across the C++ boundary
            counters.record(exc)
            return False

    return is_valid


@functools.lru_cache(maxsize=None)
def motion_validator_class() -> type:
    ob, _, _ = modules()

    class WorldMotionValidator(ob.MotionValidator):
        """OMPL motion validity = the world's own (exact or continuous) motion query."""

        def __init__(self, si: Any, problem: Problem, counters: Counters) -> None:
            super().__init__(si)
            LIVE_CALLBACKS[0] += 1
            self.motion_free = problem.world.queries(problem.planar_footprint).motion_free
            self.value = si.getStateSpace().getValueAddressAtIndex
            self.counters = counters
            self.clock = time.perf_counter

        def __del__(self) -> None:
            LIVE_CALLBACKS[0] -= 1

        def checkMotion(self, a: Any, b: Any, *last_valid: Any) -> bool:  # noqa: N802 - OMPL's name
            c = self.counters
            try:
                c.motions += 1
                v = self.value
                started = self.clock()
                ok = self.motion_free(v(a, 0), v(a, 1), None, v(b, 0), v(b, 1), None)
                c.motion_time += self.clock() - started
                return ok
            except BaseException as exc:  # noqa: BLE001
                c.record(exc)
                return False

    return WorldMotionValidator


@functools.lru_cache(maxsize=None)
def terrain_objective_class() -> type:
    ob, _, _ = modules()
    cost = ob.Cost

    class TerrainObjective(ob.OptimizationObjective):
        """Cost = the exact integral of the world's terrain cost along the motion
        (`world.terrain_segment_cost`; the midpoint-rule fallback for worlds that only define
        `terrain_cost(point)`).

        Terrain costs are >= 1, so the Euclidean distance is an admissible heuristic. With a
        `compiled` form of the world's terrain (CompiledTerrain) a call is a bounding-box test
        and, for motions near terrain, one compiled kernel call (CompiledTerrain.cost_function),
        equal to the world's readable integral (navfw.terrain_integral) bit for bit.
        """

        def __init__(self, si: Any, world: Any, compiled: "CompiledTerrain | None" = None) -> None:
            super().__init__(si)
            LIVE_CALLBACKS[0] += 1
            self.terrain = world.terrain_cost
            self.value = value = si.getStateSpace().getValueAddressAtIndex
            self.compiled = compiled
            self.point_kernel = compiled.point_kernel if compiled is not None else None
            self.packed = compiled.packed if compiled is not None else None
            if compiled is not None:     # the hot path: about 200 calls per RRT* iteration
                #: motionCost itself, an instance attribute (a closure: no `self.` lookups)
                self.motionCost = compiled.cost_function(value, cost)
            else:
                segment = world.terrain_segment_cost
                self.motionCost = lambda a, b: cost(float(segment((value(a, 0), value(a, 1)),
                                                                  (value(b, 0), value(b, 1)))))
            #: BIT*'s hot path (about 90 calls per motionCost on door.toml): a closure too
            self.motionCostHeuristic = euclidean_cost(value, cost)

        def __del__(self) -> None:
            LIVE_CALLBACKS[0] -= 1

        def stateCost(self, s: Any) -> Any:  # noqa: N802
            v = self.value
            if self.point_kernel is not None:
                return cost(self.point_kernel(v(s, 0), v(s, 1), self.packed))
            return cost(float(self.terrain((v(s, 0), v(s, 1)))))

        def motionCost(self, a: Any, b: Any) -> Any:  # noqa: N802
            """The cost of a->b (replaced in __init__ by the world's closure, which OMPL's
            trampoline finds first: this method only documents the signature)."""
            return self.__dict__["motionCost"](a, b)

        def motionCostHeuristic(self, a: Any, b: Any) -> Any:  # noqa: N802
            """The straight-line length of a->b (replaced in __init__ by `euclidean_cost`,
            as motionCost is)."""
            return self.__dict__["motionCostHeuristic"](a, b)

    return TerrainObjective


def euclidean_cost(read: Callable[[Any, int], float],
                   wrap: Callable[[float], Any]) -> Callable[[Any, Any], Any]:
    """(a, b) -> wrap(math.hypot of a->b), reading a[0], a[1] (read(a, i) for a point that
    cannot be indexed, as CompiledTerrain.cost_function does)."""
    hypot = math.hypot

    def length(a: Any, b: Any) -> Any:
        try:
            return wrap(hypot(b[0] - a[0], b[1] - a[1]))
        except TypeError:
            return wrap(hypot(read(b, 0) - read(a, 0), read(b, 1) - read(a, 1)))
    return length


class PlainTerrain:
    """Cells whose terrain cost is one known constant at every point (closed border included),
    so the compiled point rule can skip asking the regions there: the bulk of most points.

    Built from what the world's terrain is made of: an FCL scene's terrain shapes (a cell is
    uniform when its centre is further than its half-diagonal from every shape's border, by
    the shapes' signed distance; its cost is then the one `terrain_cost` gives) or a grid
    world's cost layer (uniform when the cell and its 8 neighbours cost the same, so rounding
    at a border cannot reach another value). Mixed cells are NaN and asked of the world.
    Other worlds get no mask and every point is asked, as before.
    """

    def __init__(self, xmin: float, ymin: float, size: float, cost: Any) -> None:
        self.xmin, self.ymin, self.size = xmin, ymin, size
        self.ny, self.nx = cost.shape
        self.cost = cost

    @classmethod
    def of(cls, world: Any) -> "PlainTerrain | None":
        """The mask for `world` (built once per world), or None for terrain of an unknown kind."""
        try:
            return _MASKS[world]
        except (KeyError, TypeError):
            pass
        mask = cls._build(world)
        try:
            _MASKS[world] = mask
        except TypeError:   # not weakly referenceable: no cache
            pass
        return mask

    @classmethod
    def _build(cls, world: Any) -> "PlainTerrain | None":
        import numpy as np

        scene = getattr(world, "scene", None)
        regions = getattr(scene, "terrain", None)
        if regions is not None and all(hasattr(r.shape, "signed_distance") for r in regions):
            b = world.bounds
            # cells of half the resolution: a narrower band of mixed cells along each border
            # (finer cells cost more to build than they save on door.toml)
            size = world.default_resolution / 2
            nx = max(1, int(math.ceil((b.xmax - b.xmin) / size)))
            ny = max(1, int(math.ceil((b.ymax - b.ymin) / size)))
            xs = b.xmin + (np.arange(nx) + 0.5) * size
            ys = b.ymin + (np.arange(ny) + 0.5) * size
            centres = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
            margin = size * math.sqrt(0.5) * (1 + 1e-9) + 1e-9
            cost = np.ones(len(centres))
            mixed = np.zeros(len(centres), dtype=bool)
            for region in regions:
                sd = region.shape.signed_distance(centres)
                mixed |= np.abs(sd) <= margin
                inside = sd < -margin
                cost[inside] = np.maximum(cost[inside], region.cost)
            cost[mixed] = np.nan
            return cls(b.xmin, b.ymin, size, cost.reshape(ny, nx))
        layers = getattr(world, "layers", None)
        grid = getattr(layers, "planning", None)
        layer = getattr(grid, "cost", None)
        if grid is not None and layer is not None:
            layer = np.asarray(layer, dtype=float)
            padded = np.pad(layer, 1, constant_values=np.nan)
            ny, nx = layer.shape
            same = np.ones(layer.shape, dtype=bool)
            for dy in (0, 1, 2):
                for dx in (0, 1, 2):
                    same &= padded[dy:dy + ny, dx:dx + nx] == layer
            return cls(grid.xmin, grid.ymin, grid.resolution, np.where(same, layer, np.nan))
        return None


_MASKS: "weakref.WeakKeyDictionary[Any, PlainTerrain | None]" = weakref.WeakKeyDictionary()


class CompiledTerrain:
    """A world's terrain in the form the compiled integral (navfw.grid.terrain_kernel) reads.

    For an FCL scene (FclWorld's own terrain_cost/terrain_costs, regions that are circles or
    convex polygons/boxes): PlainTerrain's cell mask plus the region shapes, asked exactly where
    the mask has no answer. For a grid world (GridWorld's own terrain_costs): its planning cost
    layer. Any other world (or one overriding `terrain_segment_cost`), NAVFW_PURE_PYTHON=1 or
    no numba: None, and the objective calls the world's `terrain_segment_cost`. Either way the
    costs are the same (bit for bit on grids, within 1e-12 relative on scenes; see the tests).
    """

    def __init__(self, mode: int, raster: Any, xmin: float, ymin: float, size: float,
                 regions: Any, geom: Any,
                 boxes: "tuple[tuple[float, float, float, float], ...] | None" = None) -> None:
        from navfw.grid import compiled_search

        kernel = compiled_search.load("terrain_kernel")
        #: the one array the kernels read (navfw.grid.terrain_kernel.pack)
        self.packed = packed = kernel.pack(mode, raster, xmin, ymin, size, regions, geom)
        # the compiled overloads' own entries (terrain_kernel.direct_entry: no argument typing)
        self.segment_kernel = kernel.direct_entry(kernel.segment_cost, 0.0, 0.0, 1.0, 1.0, 1.0,
                                                  packed)
        self.point_kernel = kernel.direct_entry(kernel.point_cost, 0.0, 0.0, packed)
        #: scenes: each region's bounding box (x0, x1, y0, y1), grown by BOX_MARGIN; a motion
        #: whose own box misses them all costs its length (see cost_function); grids: None
        self.boxes = boxes
        self._segment = self.cost_function(operator.getitem, float)

    #: How far the region boxes of the length shortcut are grown (metres): far above the
    #: rounding of the kernel's inside tests and crossings (~1e-15 m at scene scales).
    BOX_MARGIN = 1e-6

    def cost_function(self, read: Callable[[Any, int], float],
                      wrap: Callable[[float], Any]) -> Callable[[Any, Any], Any]:
        """(a, b) -> wrap(the exact terrain integral of a->b): the OMPL objective's motionCost
        (OMPL states, wrap = ompl Cost) and `segment_cost` (tuples, float) are this function.

        Coordinates are read as a[0], a[1] (an R^2 state's cheapest read, 0.1 us against the
        space's 0.14), or as read(a, 0), read(a, 1) for a point that cannot be indexed (the
        binding can hand over a stale SE(2) wrapper: see navfw.ompl.spaces.reader).

        On a scene a motion whose bounding box misses every region's box (most motions) costs
        `math.hypot` of its sides with no kernel call: with no region near, the readable
        integral has no breakpoint, one piece, a midpoint of cost 1 outside every region, and
        computes (1.0 - 0.0) * 1.0 * length, which is `length` exactly; the kernel likewise.
        The boxes' union is tested first; a scene of one region stops there."""
        kernel, packed, hypot, boxes = self.segment_kernel, self.packed, math.hypot, self.boxes

        def ends(a: Any, b: Any) -> tuple[float, float, float, float]:
            return read(a, 0), read(a, 1), read(b, 0), read(b, 1)

        if boxes is None:
            def grid_cost(a: Any, b: Any) -> Any:
                try:
                    ax, ay, bx, by = a[0], a[1], b[0], b[1]
                except TypeError:
                    ax, ay, bx, by = ends(a, b)
                return wrap(kernel(ax, ay, bx, by, hypot(bx - ax, by - ay), packed))
            return grid_cost

        # the union of the boxes (of none: empty, which every motion misses)
        inf = math.inf
        ux0, ux1 = min((b[0] for b in boxes), default=inf), max((b[1] for b in boxes), default=-inf)
        uy0, uy1 = min((b[2] for b in boxes), default=inf), max((b[3] for b in boxes), default=-inf)
        several = boxes if len(boxes) > 1 else ()

        def scene_cost(a: Any, b: Any) -> Any:
            try:
                ax, ay, bx, by = a[0], a[1], b[0], b[1]
            except TypeError:
                ax, ay, bx, by = ends(a, b)
            # (chained: both ends right of the box, or left of it, or above, or below)
            if ax > ux1 < bx or ax < ux0 > bx or ay > uy1 < by or ay < uy0 > by:
                return wrap(hypot(bx - ax, by - ay))
            if several:
                for x0, x1, y0, y1 in several:
                    if not (ax > x1 < bx or ax < x0 > bx or ay > y1 < by or ay < y0 > by):
                        break
                else:
                    return wrap(hypot(bx - ax, by - ay))
            return wrap(kernel(ax, ay, bx, by, hypot(bx - ax, by - ay), packed))
        return scene_cost

    def segment_cost(self, a: tuple[float, float], b: tuple[float, float]) -> float:
        """The world's `terrain_segment_cost` of a->b (the exact integral), compiled."""
        return self._segment(a, b)

    def point_cost(self, x: float, y: float) -> float:
        """The world's `terrain_cost` at (x, y), compiled."""
        return self.point_kernel(x, y, self.packed)

    @classmethod
    def of(cls, world: Any) -> "CompiledTerrain | None":
        """The compiled form for `world` (built once per world), or None (see the class doc)."""
        from navfw.grid import compiled_search

        if compiled_search.pure_python():
            return None
        try:
            return _COMPILED[world]
        except (KeyError, TypeError):
            pass
        compiled = cls._build(world) if compiled_search.load("terrain_kernel") is not None else None
        try:
            _COMPILED[world] = compiled
        except TypeError:
            pass
        return compiled

    @classmethod
    def _build(cls, world: Any) -> "CompiledTerrain | None":
        from navfw.grid import terrain_kernel as tk
        from navfw.terrain_integral import region_geometry

        pieces = world.terrain_pieces()        # None where the world integrates point by point
        if pieces is not None and pieces.kind == "regions":
            geometry = region_geometry(pieces.regions)
            if geometry is None:
                return None          # a shape kind the kernel does not know
            rows, geom, boxes, grow = [], [], [], cls.BOX_MARGIN
            for region, (shape_kind, shape) in zip(pieces.regions, geometry):
                if shape_kind == "circle":
                    rows.append((tk.KIND_CIRCLE, region.cost, len(geom), 1))
                    geom.append((*shape, 0.0))
                    cx, cy, r = shape
                    boxes.append((cx - r - grow, cx + r + grow, cy - r - grow, cy + r + grow))
                else:
                    points, normals = shape
                    rows.append((tk.KIND_POLYGON, region.cost, len(geom), len(points)))
                    geom.extend((p[0], p[1], n[0], n[1]) for p, n in zip(points, normals))
                    xs, ys = [p[0] for p in points], [p[1] for p in points]
                    boxes.append((min(xs) - grow, max(xs) + grow, min(ys) - grow, max(ys) + grow))
            mask = PlainTerrain.of(world)
            if mask is None:
                return None
            return cls(tk.MODE_SCENE, mask.cost, mask.xmin, mask.ymin, mask.size, rows, geom,
                       tuple(boxes))
        if pieces is not None and pieces.kind == "grid":
            grid = pieces.grid
            return cls(tk.MODE_GRID, grid.cost, grid.xmin, grid.ymin, grid.resolution, [], [])
        return None


_COMPILED: "weakref.WeakKeyDictionary[Any, CompiledTerrain | None]" = weakref.WeakKeyDictionary()


def pose_validity_checker(problem: Problem, counters: Counters,
                          read: Callable[[Any], tuple[float, float, float]],
                          space: Any = None) -> Callable[[Any], bool]:
    """state -> bool for an oriented space: the footprint at (x, y, heading) is free.

    Same contract as `validity_checker`: a real bool, world exceptions recorded and re-raised
    after solve(). With the `space` and a world query that has a `verdict` (the compiled
    ones), the heading is read only for the states whose position leaves the answer open.
    """
    queries = problem.world.queries(problem.footprint)
    verdict = getattr(queries, "verdict", None)
    if verdict is None or space is None:
        free = queries.pose_free
        return timed_checker(counters, lambda state: free(*read(state)))
    value, exact = space.getValueAddressAtIndex, queries.exact_free

    def check(state: Any) -> bool:
        x, y = value(state, 0), value(state, 1)
        v = verdict(x, y)
        if v == 2:
            return exact(x, y, value(state, 2))
        return v == 0

    return timed_checker(counters, check)


@functools.lru_cache(maxsize=None)
def curve_motion_validator_class() -> type:
    ob, _, _ = modules()

    class CurveMotionValidator(ob.MotionValidator):
        """Motion validity on SE(2) / Dubins / Reeds-Shepp: the end state by the world's pose
        query, the curve between by navfw.ompl.curve_check (sample poses at most `step` of
        footprint travel apart, each tested with the footprint grown by step / 2: exact, see
        navfw.ompl.curve_reference), in one compiled call where the world's queries allow."""

        def __init__(self, si: Any, check: "CurveCheck", pose_free: Callable[..., bool],
                     counters: Counters) -> None:
            super().__init__(si)
            LIVE_CALLBACKS[0] += 1
            self.check = check
            self.motion_free = check.motion_free
            self.pose_free = pose_free
            self.value = si.getStateSpace().getValueAddressAtIndex
            self.counters = counters
            self.clock = time.perf_counter

        def __del__(self) -> None:
            LIVE_CALLBACKS[0] -= 1

        def checkMotion(self, a: Any, b: Any, *last_valid: Any) -> bool:  # noqa: N802 - OMPL's name
            c = self.counters
            try:
                c.motions += 1
                started = self.clock()
                v = self.value
                bx, by, bt = v(b, 0), v(b, 1), v(b, 2)
                c.motion_states += 1
                ok = self.pose_free(bx, by, bt)
                if ok:
                    ok, tested = self.motion_free(v(a, 0), v(a, 1), v(a, 2), bx, by, bt)
                    c.motion_states += tested
                c.motion_time += self.clock() - started
                return bool(ok)
            except BaseException as exc:  # noqa: BLE001
                c.record(exc)
                return False

    return CurveMotionValidator
