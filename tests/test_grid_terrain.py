"""Terrain costs: declaration and validation, and every grid planner minimising them."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import navfw
from navfw.errors import ParameterError
from navfw.grid import OccupancyGrid
from navfw.grid.lineofsight import segment_cost
from navfw.scene.terrain import cost_layer, load_cost_file, parse_regions
from tests._grid_oracle import SQRT2, ArrayWorld, oracle_cost, path_cost_cells, random_problem


def _plan(name, world, start, goal, **params):
    return navfw.create("planner", name, **params).plan(world, world.centre(start), world.centre(goal))


@pytest.mark.parametrize("text,match", [
    ("1,2,3:4", "x0,y0,x1,y1:cost"),
    ("1,2,3,4", "x0,y0,x1,y1:cost"),
    ("1,2,a,4:3", "must be a number"),
    ("3,2,1,4:3", "x1 > x0"),
    ("1,2,3,4:0.5", "below 1"),
    ("1,2,3,4:inf", "finite"),
    ("0,0,1,1:2;1,2,3,4:nan", "region 2"),
])
def test_bad_regions_are_rejected_with_one_clear_message(text, match):
    with pytest.raises(ParameterError, match=match):
        parse_regions(text)


def test_regions_paint_cell_centres_later_wins():
    grid = OccupancyGrid(np.zeros((4, 6), dtype=bool), 0.0, 0.0, 1.0)
    cost = cost_layer(grid, parse_regions("0,0,2,2:3; 1.5,0,2.5,1:5"))
    expected = np.ones((4, 6))
    expected[0:2, 0:2] = 3.0
    expected[0, 1:3] = 5.0
    np.testing.assert_array_equal(cost, expected)
    with pytest.raises(ParameterError, match="covers no cell centre"):
        cost_layer(grid, parse_regions("10,10,11,11:2"))


def test_cost_files(tmp_path):
    grid = OccupancyGrid(np.zeros((4, 4), dtype=bool), 0.0, 0.0, 0.5)
    coarse = np.array([[1.0, 2.0], [3.0, 4.0]])           # row 0 = bottom
    np.save(tmp_path / "c.npy", coarse)
    (tmp_path / "c.csv").write_text("1,2\n3,4\n")
    for name in ("c.npy", "c.csv"):
        cost = cost_layer(grid, [], load_cost_file(str(tmp_path / name)))
        np.testing.assert_array_equal(cost, np.kron(coarse, np.ones((2, 2))))
    (tmp_path / "bad.txt").write_text("1 2\n0.5 1\n")
    with pytest.raises(ParameterError, match="row 1 column 0"):
        load_cost_file(str(tmp_path / "bad.txt"))
    with pytest.raises(ParameterError, match="no such file"):
        load_cost_file(str(tmp_path / "missing.npy"))


def test_hw0_terrain_parameter_builds_the_cost_layer():
    world = navfw.create("world", "hw0", terrain="1,-3,2,-1.5:5")
    assert world.has_terrain
    assert world.terrain_cost((1.5, -2.0)) == 5.0 and world.terrain_cost((3.0, 3.0)) == 1.0
    assert world.occupancy(0.2).cost is not None          # resampling keeps the layer
    assert not navfw.create("world", "hw0").has_terrain
    with pytest.raises(ParameterError, match="hw0.*terrain"):
        navfw.create("world", "hw0", terrain="1,-3,2,-1.5:0")


def _detour_world(price: float):
    """A 9-row corridor; a band of terrain across the middle, except a gap at the top row.
    (With diagonal_cost 1 the detour would cost no more than the straight line.)"""
    blocked = np.zeros((9, 21), dtype=bool)
    cost = np.ones((9, 21))
    cost[:8, 9:12] = price
    return ArrayWorld(blocked, cost), (1, 1), (19, 1)


@pytest.mark.parametrize("name,params", [
    ("astar", {"diagonal_cost": SQRT2}), ("dijkstra", {"diagonal_cost": SQRT2}),
    ("weighted-astar", {"epsilon": 1.0, "diagonal_cost": SQRT2}), ("theta-star", {}),
    ("dstar-lite", {"sensor_range": 100.0, "diagonal_cost": SQRT2}),
])
def test_planners_detour_only_when_it_is_cheaper(name, params):
    expensive, start, goal = _detour_world(10.0)
    plan = _plan(name, expensive, start, goal, **params)
    cells = expensive.layers.planning.cells_of(plan.path)
    assert plan.solved and cells[:, 1].max() == 8            # went round through the top row
    cheap, start, goal = _detour_world(1.2)
    plan = _plan(name, cheap, start, goal, **params)
    assert cheap.layers.planning.cells_of(plan.path)[:, 1].max() <= 2   # straight through


@pytest.mark.parametrize("name", ["astar", "dijkstra", "dstar-lite"])
def test_terrain_cost_equals_the_weighted_oracle(name):
    rng = np.random.default_rng(17)
    params = {"diagonal_cost": SQRT2, **({"sensor_range": 100.0} if name == "dstar-lite" else {})}
    for _ in range(60):
        blocked, start, goal = random_problem(rng, max_size=24)
        cost = np.where(rng.random(blocked.shape) < 0.4, rng.uniform(1, 6, blocked.shape), 1.0)
        world = ArrayWorld(blocked, cost)
        plan = _plan(name, world, start, goal, **params)
        best = oracle_cost(blocked, start, goal, diagonal_cost=SQRT2, cost=cost)
        if math.isinf(best):
            assert not plan.solved
            continue
        assert plan.cost == pytest.approx(best, abs=1e-9)
        cells = world.layers.planning.cells_of(plan.path)
        assert path_cost_cells(cells, SQRT2, cost) == pytest.approx(best, abs=1e-9)


def test_theta_star_terrain_cost_is_the_integral_along_its_path():
    rng = np.random.default_rng(23)
    for _ in range(40):
        blocked, start, goal = random_problem(rng, max_size=24)
        cost = np.where(rng.random(blocked.shape) < 0.4, rng.uniform(1, 6, blocked.shape), 1.0)
        world = ArrayWorld(blocked, cost)
        plan = _plan("theta-star", world, start, goal)
        if not plan.solved:
            continue
        cells = world.layers.planning.cells_of(plan.path)
        total = sum(segment_cost(blocked, tuple(a), tuple(b), cost) for a, b in zip(cells[:-1], cells[1:]))
        assert plan.cost == pytest.approx(total, rel=1e-9)
        # Every grid step is a candidate too, so it is never worse than the best 8-connected
        # path under the same integral cost (scipy oracle with mean-of-ends edge costs).
        grid_best = oracle_cost(blocked, start, goal, diagonal_cost=SQRT2, cost=cost, mean_of_ends=True)
        assert plan.cost <= grid_best + 1e-9
        assert plan.cost >= plan.length - 1e-9


def test_record_path_cost_is_the_exact_integral_for_every_grid_planner():
    """bench's `path_cost` is the exact terrain integral of the path (checked by fine sampling);
    theta-star's own cost is that integral too (the same cell walk), astar's is not: its move
    costs its length times the destination cell's cost, by definition."""
    from navfw.bench.metrics import path_length, terrain_path_cost

    world = navfw.create("world", "hw0", terrain="-0.5,2,1,3:3;0.5,3,2,3.5:1.5")
    differ = 0
    for (start, goal), name in itertools.product((((1.0, 3.25), (1.9, 3.25)), ((0.6, 3.1), (1.9, 3.4))),
                                                 ("astar", "dijkstra", "theta-star", "dstar-lite")):
        plan = navfw.create("planner", name).plan(world, start, goal)
        assert plan.solved, name
        record = terrain_path_cost(world, plan.path)
        total = bound = 0.0
        for a, b in zip(plan.path[:-1], plan.path[1:]):
            n = 4000
            costs = world.terrain_costs(a + (b - a) * ((np.arange(n) + 0.5) / n)[:, None])
            h = math.dist(a, b) / n
            total += float(costs.sum()) * h
            bound += h * (float(np.abs(np.diff(costs)).sum()) + 2.0 * float(costs.max()))
        assert abs(record - total) <= bound + 1e-12, name
        assert record > path_length(plan.path) * 1.1          # the path does cross terrain
        if name == "theta-star":
            assert plan.cost == pytest.approx(record, rel=1e-9)
        else:
            differ += abs(plan.cost - record) > 1e-6 * record
    assert differ > 0            # the destination-cell rule is not the integral
