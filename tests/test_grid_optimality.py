"""dijkstra, jps, weighted-astar and theta-star against astar and an independent scipy oracle."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.grid import OccupancyGrid
from navfw.grid.world import first_blocked_on_segment
from navfw.types import PlanStatus
from tests._grid_oracle import SQRT2, ArrayWorld, oracle_cost, path_cost_cells, random_problem


def _plan(name, world, start, goal, **params):
    return navfw.create("planner", name, **params).plan(world, world.centre(start), world.centre(goal))


def _cells(world, plan):
    return world.layers.planning.cells_of(plan.path)


@pytest.mark.parametrize("diagonal_cost,corner_cutting", [(1.0, True), (SQRT2, False), (SQRT2, True)])
def test_dijkstra_equals_astar_and_oracle(diagonal_cost, corner_cutting):
    rng = np.random.default_rng(11)
    params = dict(diagonal_cost=diagonal_cost, corner_cutting=corner_cutting)
    for _ in range(120):
        blocked, start, goal = random_problem(rng)
        world = ArrayWorld(blocked)
        d = _plan("dijkstra", world, start, goal, **params)
        a = _plan("astar", world, start, goal, **params)
        best = oracle_cost(blocked, start, goal, **params)
        if math.isinf(best):
            assert d.status is PlanStatus.NO_PATH and a.status is PlanStatus.NO_PATH
            continue
        assert d.solved and a.solved
        assert d.cost == pytest.approx(best, abs=1e-9)
        assert a.cost == pytest.approx(best, abs=1e-9)
        assert path_cost_cells(_cells(world, d), diagonal_cost) == pytest.approx(best, abs=1e-9)
        assert d.stats.expanded >= a.stats.expanded


def test_jps_equals_astar_without_corner_cutting_and_oracle():
    rng = np.random.default_rng(5)
    jps_expanded = astar_expanded = 0
    for k in range(300):
        blocked, start, goal = random_problem(rng, max_size=32)
        world = ArrayWorld(blocked)
        j = _plan("jps", world, start, goal)
        a = _plan("astar", world, start, goal, diagonal_cost=SQRT2, corner_cutting=False)
        best = oracle_cost(blocked, start, goal, diagonal_cost=SQRT2, corner_cutting=False)
        if math.isinf(best):
            assert j.status is PlanStatus.NO_PATH and a.status is PlanStatus.NO_PATH
            continue
        assert j.solved, (k, j.message)
        assert j.cost == pytest.approx(best, abs=1e-9) and a.cost == pytest.approx(best, abs=1e-9)
        cells = _cells(world, j)
        assert tuple(cells[0]) == start and tuple(cells[-1]) == goal
        assert not blocked[cells[:, 1], cells[:, 0]].any()
        for (x0, y0), (x1, y1) in zip(cells[:-1], cells[1:]):   # no corner is cut
            if x0 != x1 and y0 != y1:
                assert not blocked[y0, x1] and not blocked[y1, x0]
        assert path_cost_cells(cells, SQRT2) == pytest.approx(best, abs=1e-9)
        jps_expanded += j.stats.expanded
        astar_expanded += a.stats.expanded
    assert jps_expanded < astar_expanded


def test_jps_expands_far_fewer_on_open_maps():
    blocked = np.zeros((120, 160), dtype=bool)
    blocked[20:100, 60] = True
    blocked[60, 80:150] = True
    world = ArrayWorld(blocked)
    j = _plan("jps", world, (2, 3), (150, 110))
    a = _plan("astar", world, (2, 3), (150, 110), diagonal_cost=SQRT2, corner_cutting=False)
    assert j.cost == pytest.approx(a.cost, abs=1e-9)
    assert j.stats.expanded * 20 < a.stats.expanded


def test_jps_fixed_parameters_and_terrain_are_refused():
    with pytest.raises(navfw.errors.ParameterError, match="corner_cutting"):
        navfw.create("planner", "jps", corner_cutting=True)
    with pytest.raises(navfw.errors.ParameterError, match="diagonal_cost"):
        navfw.create("planner", "jps", diagonal_cost=1.0)
    blocked = np.zeros((5, 5), dtype=bool)
    cost = np.ones((5, 5))
    cost[2, 2] = 3.0
    with pytest.raises(navfw.errors.BadInput, match="uniform cost"):
        _plan("jps", ArrayWorld(blocked, cost), (0, 0), (4, 4))


@pytest.mark.parametrize("epsilon", [1.0, 1.5, 3.0])
def test_weighted_astar_within_its_bound(epsilon):
    rng = np.random.default_rng(int(epsilon * 10))
    for _ in range(80):
        blocked, start, goal = random_problem(rng, max_size=40)
        cost = np.where(rng.random(blocked.shape) < 0.3, rng.uniform(1, 4, blocked.shape), 1.0)
        world = ArrayWorld(blocked, cost)
        w = _plan("weighted-astar", world, start, goal, epsilon=epsilon, diagonal_cost=SQRT2)
        best = oracle_cost(blocked, start, goal, diagonal_cost=SQRT2, cost=cost)
        if math.isinf(best):
            assert w.status is PlanStatus.NO_PATH
            continue
        assert best - 1e-9 <= w.cost <= epsilon * best + 1e-9
        assert path_cost_cells(_cells(world, w), SQRT2, cost) == pytest.approx(w.cost, abs=1e-9)
        assert w.stats.extra["suboptimality_bound"] == epsilon
        assert f"within {epsilon:g}x" in w.message
        if epsilon == 1.0:
            assert w.cost == pytest.approx(best, abs=1e-9)


def test_weighted_astar_saves_expansions_and_reports_no_bound_when_inadmissible():
    blocked = np.zeros((80, 80), dtype=bool)
    blocked[10:70, 40] = True
    world = ArrayWorld(blocked)
    a = _plan("astar", world, (5, 40), (75, 40), diagonal_cost=SQRT2)
    w = _plan("weighted-astar", world, (5, 40), (75, 40), diagonal_cost=SQRT2, epsilon=3.0)
    assert w.stats.expanded < a.stats.expanded / 2
    bad = _plan("weighted-astar", world, (5, 40), (75, 40), heuristic="manhattan")
    assert bad.stats.extra["suboptimality_bound"] is None and "no suboptimality bound" in bad.message


@pytest.mark.parametrize("corner_cutting", [True, False])
def test_theta_star_collision_free_and_no_longer_than_astar(corner_cutting):
    rng = np.random.default_rng(3 + corner_cutting)
    shorter = 0
    for _ in range(200):
        blocked, start, goal = random_problem(rng, max_size=30)
        world = ArrayWorld(blocked)
        t = _plan("theta-star", world, start, goal, corner_cutting=corner_cutting)
        a = _plan("astar", world, start, goal, diagonal_cost=SQRT2, corner_cutting=corner_cutting)
        if not a.solved:
            assert t.status is PlanStatus.NO_PATH
            continue
        assert t.solved
        assert t.length == pytest.approx(t.cost, abs=1e-9)
        assert t.length <= a.cost + 1e-9
        shorter += t.length < a.cost - 1e-6
        grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
        for p, q in zip(t.path[:-1], t.path[1:]):
            assert first_blocked_on_segment(grid, tuple(p), tuple(q)) is None
            if not corner_cutting:   # no segment passes exactly through a corner of a blocked cell
                _assert_no_blocked_corner_touch(blocked, p, q)
    assert shorter > 50


def _assert_no_blocked_corner_touch(blocked, p, q):
    """Sample the segment densely plus exact corner points: none lies on a blocked cell's closure."""
    (x0, y0), (x1, y1) = p, q
    n = max(abs(x1 - x0), abs(y1 - y0))
    for k in range(1, int(2 * n) + 1):
        t = k / (2 * n)
        x, y = x0 + t * (x1 - x0), y0 + t * (y1 - y0)
        if abs(x - round(x)) < 1e-9 and abs(y - round(y)) < 1e-9:   # exactly on a grid corner
            cx, cy = round(x), round(y)
            around = blocked[max(cy - 1, 0):cy + 1, max(cx - 1, 0):cx + 1]
            assert not around.any(), f"segment {p}->{q} touches a blocked corner at ({cx}, {cy})"


def test_theta_star_takes_the_straight_line_in_open_space():
    world = ArrayWorld(np.zeros((30, 40), dtype=bool))
    t = _plan("theta-star", world, (1, 2), (37, 25))
    assert len(t.path) == 2
    assert t.cost == pytest.approx(math.hypot(36, 23))


@pytest.mark.parametrize("case", ["fine-a", "fine-b", "fine-c", "coarse-a", "coarse-b", "coarse-c"])
def test_theta_star_on_hw0_passes_the_worlds_motion_check(case):
    from navfw import registry

    spec = registry.load("world", "hw0").cases[case]
    world = navfw.create("world", "hw0", **spec.world_params)
    t = navfw.create("planner", "theta-star").plan(world, spec.start, spec.goal)
    a = navfw.create("planner", "astar", diagonal_cost=SQRT2).plan(world, spec.start, spec.goal)
    assert t.solved and a.solved
    assert all(world.motion_free(tuple(p), tuple(q)) for p, q in zip(t.path[:-1], t.path[1:]))
    assert t.length <= a.cost + 1e-9
