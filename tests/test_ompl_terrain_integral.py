"""The batched terrain integral (a world's `terrain_costs`) equals the per-point one exactly."""

from __future__ import annotations

import numpy as np

import navfw
from navfw.planners.ompl.callbacks import segment_terrain_cost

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
