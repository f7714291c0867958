"""The direct-OMPL terrain floor of benchmarks/ompl_floors.py (benchmarks/_terrain_floor.py)
reads the scene file on its own: its cost raster must be the world's terrain at the cell
centres, and its objective the midpoint rule on that raster."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import navfw

ROOT = Path(__file__).resolve().parents[1]
SCENES = [ROOT / "examples/scenes/door.toml", ROOT / "benchmarks/terrain_heldout.toml"]


def floor_module():
    spec = importlib.util.spec_from_file_location("_terrain_floor",
                                                  ROOT / "benchmarks/_terrain_floor.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("_terrain_floor", module)    # its dataclass looks its module up
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_floor_raster_is_the_worlds_terrain_at_cell_centres(path):
    floor = floor_module()
    raster = floor.scene_raster(path)
    world = navfw.create("world", "scene", file=str(path))
    ny, nx = raster.cost.shape
    xs = raster.xmin + (np.arange(nx) + 0.5) * raster.resolution
    ys = raster.ymin + (np.arange(ny) + 0.5) * raster.resolution
    centres = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    expected = world.terrain_costs(centres).reshape(ny, nx)
    assert raster.cost.tolist() == expected.tolist()
    assert (raster.cost > 1).sum() > 50


def test_floor_objective_is_the_midpoint_rule_and_the_plain_scene_has_no_terrain(tmp_path):
    from navfw.ompl import query as omplquery, spaces
    from navfw.types import Problem

    floor = floor_module()
    path = SCENES[1]
    world = navfw.create("world", "scene", file=str(path))
    raster = floor.scene_raster(path)
    si = omplquery.build_query(Problem(world, (0.8, 0.8), (11.2, 8.2)), None,
                               spaces.SpaceChoice("r2", 0.0), 0.0).si      # any R^2 si
    objective = floor.numpy_terrain_objective(raster)(si)
    space = si.getStateSpace()
    a, b = space.allocState(), space.allocState()
    rng = np.random.default_rng(0)
    for _ in range(200):
        p, q = rng.uniform((0, 0), (12, 9), 2), rng.uniform((0, 0), (12, 9), 2)
        a[0], a[1], b[0], b[1] = *p.tolist(), *q.tolist()
        n = max(1, math.ceil(math.dist(p, q) / raster.resolution))
        mids = p + (q - p) * ((np.arange(n) + 0.5) / n)[:, None]
        # each midpoint costs as its cell's centre: near the exact integral, nearer the same
        # rule on the world's point costs (they differ only in cells a region border crosses)
        got = objective.motionCost(a, b).value()
        exact = world.terrain_segment_cost(tuple(p), tuple(q))
        assert got == pytest.approx(exact, rel=0.25)
        assert got == pytest.approx(world.terrain_costs(mids).mean() * math.dist(p, q), rel=0.1)
    plain = tmp_path / "plain.toml"
    plain.write_text(floor.without_terrain(path.read_text()))
    bare = navfw.create("world", "scene", file=str(plain))
    assert not bare.has_terrain and len(bare.scene.obstacles) == len(world.scene.obstacles)
