"""The exact terrain integral along a segment (navfw.terrain_integral, readable; compiled in
navfw.grid.terrain_kernel): against a very dense midpoint rule, against Theta*'s cell walk,
readable against compiled, and the fallback for worlds that only define terrain_cost(point)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import navfw
from navfw.interfaces import World
from navfw.grid.lineofsight import segment_cost as theta_segment_cost
from navfw.ompl.callbacks import CompiledTerrain, euclidean_cost

SCENE = """bounds = [0.0, 10.0, 0.0, 8.0]
[[terrain]]
shape = "box"; center = [2.5, 1.5]; size = [3.0, 2.0]; cost = 4.0
[[terrain]]
shape = "circle"; center = [3.5, 2.0]; radius = 1.0; cost = 2.5
[[terrain]]
shape = "polygon"; points = [[6, 5], [9, 5], [7.5, 7.5]]; cost = 1.5
"""


def worlds(tmp_path):
    """A grid world with a cost layer (hw0) and an FCL scene of three terrain regions."""
    scene = tmp_path / "t.toml"
    scene.write_text(SCENE)
    return (navfw.create("world", "hw0", terrain="-0.5,2,1,3:3;0.5,3,2,3.5:1.5"),
            navfw.create("world", "scene", file=str(scene)))


def border_segments(world, rng, count):
    """Random segments, many of them on cell lines and region borders (where rounding decides):
    ends on cell lines, axis-parallel ones on cell lines, through cell corners (diagonals from
    a grid point), tangent to the circle, along the polygon's and the box's edges, and some of
    length zero or shorter than a cell."""
    b = world.bounds
    lo, hi = (b.xmin, b.ymin), (b.xmax, b.ymax)
    for k in range(count):
        a, c = rng.uniform(lo, hi), rng.uniform(lo, hi)
        kind = k % 8
        if kind == 1:
            a, c = np.round(a, 1), np.round(c, 1)          # ends on cell lines
        elif kind == 2:
            c = a + rng.normal(size=2) * 0.03               # shorter than a cell
        elif kind == 3:
            a = np.round(a, 1)                              # axis-parallel on a cell line
            c = np.array([a[0], np.round(c[1], 1)]) if k % 16 == 3 else np.array([np.round(c[0], 1), a[1]])
        elif kind == 4:
            a = np.round(a, 1)                              # through grid corners: slope +-1
            step = rng.uniform(-3, 3)
            c = a + np.array([step, step * rng.choice([-1.0, 1.0])])
        elif kind == 5:                                     # tangent to the circle
            angle = rng.uniform(0, 2 * np.pi)
            touch = np.array([3.5, 2.0]) + np.array([np.cos(angle), np.sin(angle)])
            along = np.array([-np.sin(angle), np.cos(angle)])
            a, c = touch - rng.uniform(0, 2) * along, touch + rng.uniform(0, 2) * along
        elif kind == 6:                                     # along a polygon edge / box edge
            if k % 16 == 6:     # (a slanted edge is inside or outside by rounding alone)
                a, c = np.array([rng.uniform(5, 10), 5.0]), np.array([rng.uniform(5, 10), 5.0])
            else:
                a, c = np.array([rng.uniform(0, 5), 2.5]), np.array([rng.uniform(0, 5), 2.5])
        if k % 50 == 0:
            c = a                                           # length zero
        yield tuple(np.clip(a, lo, hi).tolist()), tuple(np.clip(c, lo, hi).tolist())


def dense_midpoint(world, a, c, n=4000):
    """The midpoint rule with n pieces (-> the exact integral as n grows), and a bound on its
    error: each cost change between neighbouring samples misplaces at most one piece, and a
    short excursion into a region between two samples at most two."""
    length = math.dist(a, c)
    if length == 0.0:
        return 0.0, 0.0
    t = (np.arange(n) + 0.5) / n
    points = np.array(a) + (np.array(c) - np.array(a)) * t[:, None]
    costs = world.terrain_costs(points)
    h = length / n
    bound = h * (float(np.abs(np.diff(costs)).sum()) + 2.0 * float(costs.max())) + 1e-12
    return float(costs.sum()) * h, bound


def test_terrain_costs_match_terrain_cost_point_by_point(tmp_path):
    rng = np.random.default_rng(4)
    for world in worlds(tmp_path):
        b = world.bounds
        points = rng.uniform((b.xmin, b.ymin), (b.xmax, b.ymax), size=(2000, 2))
        # include points on cell and shape boundaries
        points[:200] = np.round(points[:200], 1)
        batch = world.terrain_costs(points)
        assert batch.tolist() == [world.terrain_cost(tuple(p)) for p in points]
        assert batch.max() > 1.0          # the sample does cross terrain


def test_exact_integral_converges_with_the_dense_midpoint_rule(tmp_path):
    rng = np.random.default_rng(5)
    for world in worlds(tmp_path):
        assert world.has_exact_terrain
        costly = 0
        for a, c in border_segments(world, rng, 400):
            exact = world.terrain_segment_cost(a, c)
            dense, bound = dense_midpoint(world, a, c)
            assert abs(exact - dense) <= bound, (type(world).__name__, a, c, exact, dense)
            costly += exact > math.dist(a, c) * (1 + 1e-9)
        assert costly > 50                # many segments do cross terrain


def test_exact_integral_of_known_segments(tmp_path):
    hw0, scene = worlds(tmp_path)
    # y = 2 through the box (x 1..4, cost 4), then the circle outside the box (x 4..4.5, 2.5)
    assert scene.terrain_segment_cost((0.5, 2.0), (5.5, 2.0)) == pytest.approx(
        0.5 + 3.0 * 4.0 + 0.5 * 2.5 + 1.0, rel=1e-12)
    # tangent to the circle's top (y = 3), along the box's top edge (y = 2.5): on a border is
    # outside (the point rule is strict), so these cost their length
    assert scene.terrain_segment_cost((2.0, 3.0), (5.0, 3.0)) == pytest.approx(3.0, rel=1e-12)
    assert scene.terrain_segment_cost((0.2, 2.5), (2.4, 2.5)) == pytest.approx(2.2, rel=1e-12)
    # along the polygon's slanted edge the point rule decides by rounding: the one midpoint's cost
    a, c = (6.3, 5.5), (7.2, 7.0)
    on_edge = scene.terrain_segment_cost(a, c)
    mid = scene.terrain_cost(((a[0] + c[0]) / 2, (a[1] + c[1]) / 2))
    assert on_edge == pytest.approx(math.dist(a, c) * mid, rel=1e-12) and mid in (1.0, 1.5)
    # the polygon's bottom edge from outside to outside, then just inside it
    assert scene.terrain_segment_cost((5.0, 5.0), (9.5, 5.0)) == pytest.approx(4.5, rel=1e-12)
    assert scene.terrain_segment_cost((5.0, 5.01), (9.5, 5.01)) > 4.5 + 2.9 * 0.5
    # a grid segment on a cell line costs as the cells above / to the right of it (cells_of)
    grid = hw0.layers.planning
    res = grid.resolution
    for iy in range(1, grid.ny - 1, 7):
        for ix in range(0, grid.nx - 3, 11):
            y = grid.ymin + iy * res
            x0, x1 = grid.xmin + ix * res, grid.xmin + (ix + 3) * res
            above = float(grid.cost[iy, ix:ix + 3].sum()) * res
            assert hw0.terrain_segment_cost((x0, y), (x1, y)) == pytest.approx(above, rel=1e-9)
            x = grid.xmin + (ix + 1) * res
            y0, y1 = grid.ymin + iy * res, grid.ymin + min(iy + 3, grid.ny) * res
            right = float(grid.cost[iy:iy + 3, ix + 1].sum()) * res
            assert hw0.terrain_segment_cost((x, y0), (x, y1)) == pytest.approx(right, rel=1e-9)


def test_grid_integral_is_theta_stars_cell_walk(tmp_path):
    """Between cell centres the terrain integral is Theta*'s segment cost (the same walk; the
    1e-9 shift of cells_of's rounding moves breakpoints by 1e-9 cell at most)."""
    world = worlds(tmp_path)[0]
    grid = world.layers.planning
    free = np.zeros_like(grid.blocked)
    rng = np.random.default_rng(8)
    res = grid.resolution
    checked = 0
    for _ in range(1500):
        a = (int(rng.integers(grid.nx)), int(rng.integers(grid.ny)))
        if rng.random() < 0.3:    # through corners: the diagonal
            d = int(rng.integers(-20, 21))
            b = (min(max(a[0] + d, 0), grid.nx - 1), min(max(a[1] + d, 0), grid.ny - 1))
        else:
            b = (int(rng.integers(grid.nx)), int(rng.integers(grid.ny)))
        theta = theta_segment_cost(free, a, b, grid.cost) * res
        centre = lambda c: (grid.xmin + (c[0] + 0.5) * res, grid.ymin + (c[1] + 0.5) * res)
        exact = world.terrain_segment_cost(centre(a), centre(b))
        assert exact == pytest.approx(theta, rel=1e-9, abs=1e-12), (a, b)
        checked += theta > math.dist(a, b) * res * (1 + 1e-9)
    assert checked > 100


def test_compiled_integral_is_bit_identical(tmp_path):
    rng = np.random.default_rng(6)
    for world in worlds(tmp_path):
        compiled = CompiledTerrain.of(world)
        assert compiled is not None, type(world).__name__
        costly = 0
        for a, c in border_segments(world, rng, 3000):
            one = world.terrain_segment_cost(a, c)
            assert compiled.segment_cost(a, c) == one, (a, c)
            costly += one > math.dist(a, c) * (1 + 1e-9)
        assert costly > 300               # many segments do cross terrain


def near_box_segments(compiled, rng, count):
    """Segments whose bounding box just misses, touches or just meets a region's box (grown by
    BOX_MARGIN): where the length shortcut of CompiledTerrain.cost_function decides."""
    for k in range(count):
        x0, x1, y0, y1 = compiled.boxes[k % len(compiled.boxes)]
        gap = [-1e-3, -1e-6, -1e-9, 0.0, 1e-12, 1e-9, 1e-6, 1e-3][k % 8]   # > 0: outside
        side = (k // 8) % 4
        u = rng.uniform(-1.0, 1.0, 2)
        w = rng.uniform(0.0, 2.0, 2)
        if side == 0:      # both ends right of the box's right side (by `gap` at least)
            a, c = (x1 + gap + w[0], y0 + u[0] * 3), (x1 + gap, y0 + u[1] * 3)
        elif side == 1:    # left
            a, c = (x0 - gap - w[0], y1 + u[0] * 3), (x0 - gap - w[1], y1 + u[1] * 3)
        elif side == 2:    # above
            a, c = (x0 + u[0] * 3, y1 + gap), (x1 + u[1] * 3, y1 + gap + w[1])
        else:              # below
            a, c = (x0 + u[0] * 3, y0 - gap - w[0]), (x1 + u[1] * 3, y0 - gap)
        yield a, c


def counting_cost_function(compiled):
    """compiled.cost_function over tuples, and the count of its kernel calls."""
    import operator

    calls = [0]
    kernel = compiled.segment_kernel

    def counted(*args):
        calls[0] += 1
        return kernel(*args)

    compiled.segment_kernel = counted
    try:
        return compiled.cost_function(operator.getitem, float), calls
    finally:
        compiled.segment_kernel = kernel


DOOR = Path(__file__).resolve().parents[1] / "examples" / "scenes" / "door.toml"


@pytest.mark.parametrize("which", ["three regions", "door.toml"])
def test_length_shortcut_is_bit_identical_near_the_region_boxes(tmp_path, which):
    """A motion whose box misses every grown region box costs math.hypot of its sides without
    the kernel: bit for bit the readable integral, on segments at the boxes' borders (a box,
    a circle and a triangle; door.toml's one box, where the union test alone decides) and on
    random ones; the shortcut does skip the kernel, and only for such motions."""
    scene = worlds(tmp_path)[1] if which == "three regions" else navfw.create(
        "world", "scene", file=str(DOOR))
    compiled = CompiledTerrain.of(scene)
    assert len(compiled.boxes) == (3 if which == "three regions" else 1)
    cost, calls = counting_cost_function(compiled)
    rng = np.random.default_rng(9)
    segments = list(near_box_segments(compiled, rng, 2400)) + list(border_segments(scene, rng, 600))
    for a, c in segments:
        assert cost(a, c) == scene.terrain_segment_cost(a, c), (a, c)
    assert 300 < calls[0] < len(segments) - 300     # both ways taken, many times
    far = [((9.5, 0.2), (9.9, 3.9)), ((0.1, 7.9), (4.9, 7.6)), ((7.0, 0.2), (7.0, 0.2))]
    before = calls[0]
    assert [cost(a, c) for a, c in far] == [math.dist(a, c) for a, c in far]
    assert calls[0] == before


def test_points_that_cannot_be_indexed_are_read_through_the_reader(tmp_path):
    """The objective reads a state as s[0], s[1], and through the space's reader when the
    binding hands over a wrapper that cannot be indexed (a stale SE(2) one): same costs."""

    class Stale:
        def __init__(self, x, y):
            self.xy = (x, y)

    read = lambda s, i: s.xy[i]
    rng = np.random.default_rng(11)
    for world in worlds(tmp_path):
        compiled = CompiledTerrain.of(world)
        cost = compiled.cost_function(read, float)
        for a, c in border_segments(world, rng, 300):
            assert cost(Stale(*a), Stale(*c)) == cost(a, c) == world.terrain_segment_cost(a, c)
            assert euclidean_cost(read, float)(Stale(*a), Stale(*c)) == math.dist(a, c)


def test_objective_motion_cost_reads_ompl_states_as_the_readable_integral(tmp_path):
    """TerrainObjective.motionCost on OMPL states (what RRT* calls) equals the world's readable
    integral bit for bit, on a scene (the shortcut and the kernel) and on a grid world."""
    from navfw.ompl import query as omplquery, spaces
    from navfw.types import Problem

    rng = np.random.default_rng(10)
    for world in worlds(tmp_path):
        b = world.bounds
        problem = Problem(world, (b.xmin + 0.5, b.ymin + 0.5), (b.xmax - 0.5, b.ymax - 0.5))
        query = omplquery.build_query(problem, None, spaces.SpaceChoice("r2", 0.0), 0.0)
        space = query.si.getStateSpace()
        s, t = space.allocState(), space.allocState()
        for a, c in border_segments(world, rng, 600):
            s[0], s[1], t[0], t[1] = a[0], a[1], c[0], c[1]
            assert query.objective.motionCost(s, t).value() == world.terrain_segment_cost(a, c)
            assert query.objective.motionCostHeuristic(s, t).value() == math.dist(a, c)


class _PointTerrainWorld(World):
    """A third-party world that only defines terrain_cost(point): cost 3 for x > 5."""

    from navfw.grid import Bounds as _Bounds
    Params = None

    @property
    def bounds(self):
        return self._Bounds(0.0, 10.0, 0.0, 10.0)

    def collision(self, pose, footprint=None):
        return None

    def terrain_cost(self, point):
        return 3.0 if point[0] > 5.0 else 1.0


def test_worlds_with_only_a_point_rule_get_the_midpoint_fallback():
    from navfw.terrain_integral import midpoint_segment_cost

    world = _PointTerrainWorld.__new__(_PointTerrainWorld)
    assert world.has_terrain and not world.has_exact_terrain
    a, b = (0.3, 1.0), (9.1, 7.0)
    step = world.default_resolution / 4
    assert world.terrain_segment_cost(a, b) == midpoint_segment_cost(world.terrain_cost, a, b, step)
    assert CompiledTerrain.of(world) is None

    class Exact(_PointTerrainWorld):
        def terrain_segment_cost(self, a, b):
            length = math.dist(a, b)
            inside = max(0.0, max(a[0], b[0]) - max(5.0, min(a[0], b[0])))
            return length + 2.0 * inside / abs(b[0] - a[0]) * length if b[0] != a[0] else length

    exact = Exact.__new__(Exact)
    assert exact.has_exact_terrain
    assert exact.terrain_segment_cost(a, b) == pytest.approx(
        math.dist(a, b) * (1 + 2.0 * 4.1 / 8.8), rel=1e-12)


def test_compiled_point_cost_matches_the_world(tmp_path):
    rng = np.random.default_rng(7)
    for world in worlds(tmp_path):
        compiled = CompiledTerrain.of(world)
        b = world.bounds
        points = rng.uniform((b.xmin, b.ymin), (b.xmax, b.ymax), size=(3000, 2))
        points[:1000] = np.round(points[:1000], 1)      # on cell lines and box edges
        # exactly on the circle's border and the polygon's edges (scene) where rounding decides
        angle = rng.uniform(0, 2 * np.pi, 500)
        points[1000:1500] = np.column_stack((3.5 + np.cos(angle), 2.0 + np.sin(angle)))
        t = rng.uniform(0, 1, (500, 1))
        points[1500:2000] = np.array([6.0, 5.0]) + t * np.array([1.5, 2.5])
        expected = world.terrain_costs(points)
        assert [compiled.point_cost(x, y) for x, y in points.tolist()] == expected.tolist()


def test_compiled_form_only_for_terrain_it_knows(tmp_path):
    world = worlds(tmp_path)[0]

    class Odd(type(world)):
        def terrain_cost(self, point):
            return 2.0

    world.__class__ = Odd        # a world defining its own terrain: the readable integral
    assert CompiledTerrain.of(world) is None


def test_pure_python_switch_turns_the_kernel_off(tmp_path, monkeypatch):
    monkeypatch.setenv("NAVFW_PURE_PYTHON", "1")
    assert CompiledTerrain.of(worlds(tmp_path)[0]) is None


@pytest.mark.slow
def test_planning_with_the_compiled_objective_changes_nothing(monkeypatch):
    """RRT* on examples/scenes/door.toml (a box of costly ground near the start): the same
    seed and iterations give the same path and cost with the compiled and the readable
    objective, and the run ends on its iteration budget."""
    from navfw.ompl import callbacks

    scene = Path(__file__).resolve().parents[1] / "examples" / "scenes" / "door.toml"
    world = navfw.create("world", "scene", file=str(scene))
    planner = navfw.create("planner", "rrtstar", iterations=300, time_limit=600.0)
    fast = planner.plan(world, (1.0, 1.0), (9.0, 7.0), seed=3)
    assert CompiledTerrain.of(world) is not None
    monkeypatch.setattr(callbacks.CompiledTerrain, "of", classmethod(lambda cls, w: None))
    readable = planner.plan(world, (1.0, 1.0), (9.0, 7.0), seed=3)
    assert fast.solved and fast.stats.extra["objective"] == "terrain_integral"
    assert fast.stats.extra["stopped_by"] == readable.stats.extra["stopped_by"] == "iterations"
    assert fast.cost == readable.cost
    assert fast.path.tolist() == readable.path.tolist()


def test_a_grid_world_with_its_own_point_rule_says_its_terrain_is_not_exact():
    # Its terrain_segment_cost falls back to the midpoint rule; the capability must say so.
    import numpy as np

    from tests._grid_oracle import ArrayWorld

    plain = ArrayWorld(np.zeros((10, 10), dtype=bool), cost=np.full((10, 10), 2.0))
    assert plain.has_terrain and plain.has_exact_terrain

    class OwnRule(ArrayWorld):
        def terrain_cost(self, point):
            return 1.0 + point[0]

    own = OwnRule(np.zeros((10, 10), dtype=bool), cost=np.full((10, 10), 2.0))
    assert own.has_terrain and not own.has_exact_terrain


def test_direct_entry_skips_the_dispatcher_and_falls_back_to_it(tmp_path):
    """CompiledTerrain calls the kernels' compiled entries (no argument typing per call),
    which give the dispatcher's answers; a kernel numba offers no entry for is kept as is."""
    from navfw.grid import terrain_kernel as tk

    compiled = CompiledTerrain.of(worlds(tmp_path)[1])
    assert compiled.segment_kernel is not tk.segment_cost
    args = (0.5, 2.0, 5.5, 2.0, 5.0, compiled.packed)
    assert compiled.segment_kernel(*args) == tk.segment_cost(*args) == pytest.approx(
        0.5 + 3.0 * 4.0 + 0.5 * 2.5 + 1.0, rel=1e-12)

    def plain(x):
        return x + 1.0

    assert tk.direct_entry(plain, 1.0) is plain


def test_a_scene_without_terrain_costs_every_motion_its_length():
    """A scene with no terrain region (no boxes at all) still gets its compiled form, and
    every motion costs its length, as the readable integral says."""
    world = navfw.create("world", "scene", file=str(DOOR.parent / "parking.toml"))
    assert not world.scene.terrain
    compiled = CompiledTerrain.of(world)
    assert compiled is not None and compiled.boxes == ()
    for a, c in (((1.0, 1.0), (2.0, 3.0)), ((0.5, 0.5), (0.5, 0.5)), ((3.1, 0.2), (0.4, 2.9))):
        assert compiled.segment_cost(a, c) == world.terrain_segment_cost(a, c) == math.dist(a, c)
