"""The batched terrain integral (a world's `terrain_costs`), the masked one and the compiled one
(navfw.grid.terrain_kernel) all equal the per-point one exactly."""

from __future__ import annotations

import numpy as np

import navfw
from navfw.planners.ompl.callbacks import CompiledTerrain, PlainTerrain, segment_terrain_cost

SCENE = """bounds = [0.0, 10.0, 0.0, 8.0]
[[terrain]]
shape = "box"; center = [2.5, 1.5]; size = [3.0, 2.0]; cost = 4.0
[[terrain]]
shape = "circle"; center = [3.5, 2.0]; radius = 1.0; cost = 2.5
[[terrain]]
shape = "polygon"; points = [[6, 5], [9, 5], [7.5, 7.5]]; cost = 1.5
"""


def worlds(tmp_path):
    scene = tmp_path / "t.toml"
    scene.write_text(SCENE)
    yield navfw.create("world", "hw0", terrain="-0.5,2,1,3:3;0.5,3,2,3.5:1.5")
    yield navfw.create("world", "scene", file=str(scene))


def border_segments(world, rng, count):
    """Random segments, many of them starting, ending or running on cell lines and region
    borders (where rounding decides), and some of length zero or shorter than a step."""
    b = world.bounds
    lo, hi = (b.xmin, b.ymin), (b.xmax, b.ymax)
    for k in range(count):
        a, c = rng.uniform(lo, hi), rng.uniform(lo, hi)
        if k % 4 == 1:
            a, c = np.round(a, 1), np.round(c, 1)          # on cell lines
        elif k % 4 == 2:
            c = a + rng.normal(size=2) * 0.03               # shorter than a step
        elif k % 4 == 3:
            c = np.array([a[0], np.round(c[1], 1)])         # axis-parallel
        if k % 50 == 0:
            c = a                                           # length zero
        yield tuple(a.tolist()), tuple(np.clip(c, lo, hi).tolist())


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


def test_batched_segment_integral_is_bit_identical(tmp_path):
    rng = np.random.default_rng(5)
    for world in worlds(tmp_path):
        b = world.bounds
        for _ in range(300):
            a, c = (tuple(rng.uniform((b.xmin, b.ymin), (b.xmax, b.ymax))) for _ in range(2))
            step = world.default_resolution / 2
            one = segment_terrain_cost(world.terrain_cost, a, c, step)
            assert segment_terrain_cost(world.terrain_cost, a, c, step, world.terrain_costs) == one


def test_compiled_integral_is_bit_identical(tmp_path):
    rng = np.random.default_rng(6)
    for world in worlds(tmp_path):
        compiled = CompiledTerrain.of(world)
        assert compiled is not None, type(world).__name__
        step = world.default_resolution / 2
        plain, costly = PlainTerrain.of(world), 0
        for a, c in border_segments(world, rng, 2000):
            one = segment_terrain_cost(world.terrain_cost, a, c, step)
            assert compiled.segment_cost(a, c, step) == one, (a, c)
            assert segment_terrain_cost(world.terrain_cost, a, c, step, world.terrain_costs,
                                        plain) == one, (a, c)
            costly += one > np.hypot(c[0] - a[0], c[1] - a[1]) * (1 + 1e-9)
        assert costly > 100               # many segments do cross terrain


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
    world = next(worlds(tmp_path))

    class Odd(type(world)):
        def terrain_cost(self, point):
            return 2.0

    world.__class__ = Odd        # a world defining its own terrain: the readable integral
    assert CompiledTerrain.of(world) is None


def test_pure_python_switch_turns_the_kernel_off(tmp_path, monkeypatch):
    monkeypatch.setenv("NAVFW_PURE_PYTHON", "1")
    assert CompiledTerrain.of(next(worlds(tmp_path))) is None


def test_planning_with_the_compiled_objective_changes_nothing(monkeypatch):
    """RRT* on examples/scenes/door.toml (a box of costly ground near the start): the same
    seed and iterations give the same path and cost with the compiled and the readable
    objective, and the run ends on its iteration budget."""
    from pathlib import Path

    from navfw.planners.ompl import callbacks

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
