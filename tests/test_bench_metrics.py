"""OMPL-defined path metrics against analytic answers and brute force."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navfw.bench import metrics
from navfw.grid import OccupancyGrid


def test_smoothness_is_zero_for_a_straight_path():
    assert metrics.smoothness(np.array([[0, 0], [1, 0], [3, 0], [4, 0]])) == 0.0


def test_smoothness_of_a_right_angle_matches_ompls_formula():
    # a = b = 1, turning angle pi/2: k = 2 (pi/2) / (a + b) = pi/2, s = k^2.
    assert metrics.smoothness(np.array([[0, 0], [1, 0], [1, 1]])) == pytest.approx(math.pi ** 2 / 4)
    # two turns of 45 degrees with segment lengths 2, 2, 2: 2 * (2 (pi/4) / 4)^2
    s = math.sqrt(2)
    path = np.array([[0, 0], [2, 0], [2 + s, s], [2 + s, s + 2]])
    assert metrics.smoothness(path) == pytest.approx(2 * (math.pi / 8) ** 2)


def test_smoothness_ignores_degenerate_triples():
    assert metrics.smoothness(np.array([[0, 0], [0, 0], [1, 0]])) == 0.0
    assert metrics.smoothness(np.array([[0, 0], [1, 1]])) == 0.0


def test_point_clearance_matches_brute_force():
    rng = np.random.default_rng(0)
    blocked = rng.random((30, 40)) < 0.05
    grid = OccupancyGrid(blocked, -2.0, 1.0, 0.25)
    cells = np.argwhere(blocked)
    for x, y in rng.uniform([-2, 1], [8, 8.5], size=(200, 2)):
        x0 = -2.0 + cells[:, 1] * 0.25
        y0 = 1.0 + cells[:, 0] * 0.25
        dx = np.maximum(np.maximum(x0 - x, x - x0 - 0.25), 0)
        dy = np.maximum(np.maximum(y0 - y, y - y0 - 0.25), 0)
        assert metrics.point_clearance(grid, x, y) == pytest.approx(float(np.min(np.hypot(dx, dy))))


def test_path_clearance_is_ompls_mean_over_waypoints(hw0):
    path = np.array([[2.45, -3.55], [0.95, -1.55], [1.05, -1.35]])
    grid = hw0.occupancy()
    each = [metrics.point_clearance(grid, *p) for p in path]
    assert len(set(each)) > 1
    assert metrics.clearance(hw0, path) == pytest.approx(sum(each) / 3)
    assert metrics.clearance_min(hw0, path) == pytest.approx(min(each)) and min(each) > 0
    assert metrics.clearance(hw0, np.empty((0, 2))) == math.inf


def test_tracking_error_of_a_parallel_offset_is_the_offset():
    path = np.array([[0.0, 0.0], [10.0, 0.0]])
    traj = np.column_stack([np.arange(11.0), np.arange(11.0), np.full(11, 0.3), np.zeros(11)])
    mean, worst = metrics.tracking_error(traj, [path])
    assert mean == pytest.approx(0.3) and worst == pytest.approx(0.3)


def test_terrain_cost_is_the_length_without_terrain(hw0):
    path = np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]])
    assert metrics.terrain_path_cost(hw0, path) == pytest.approx(6.0)


def test_vectorised_grid_clearances_equal_the_point_query_on_paths_and_scattered_points():
    from navfw.clearance import grid_point_clearances, point_clearance

    rng = np.random.default_rng(5)
    blocked = rng.random((60, 80)) < 0.08
    grid = OccupancyGrid(blocked, xmin=-2.0, ymin=1.0, resolution=0.25)
    walk = np.cumsum(rng.normal(0.0, 0.05, (300, 2)), axis=0) + (8.0, 8.0)       # a dense path
    scattered = rng.uniform((-2.0, 1.0), (18.0, 16.0), (100, 2))                  # no coherence
    for points in (walk, scattered):
        got = grid_point_clearances(grid, points, chunk=32)
        want = [point_clearance(grid, x, y) for x, y in points]
        np.testing.assert_allclose(got, want, rtol=0.0, atol=1e-12)     # hypot vs sqrt: 1 ulp
        assert (got > 0).sum() > len(points) // 2
