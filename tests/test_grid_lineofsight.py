"""The exact line-of-sight check against navfw's segment traversal and analytic cases."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navfw.grid import OccupancyGrid
from navfw.grid.world import first_blocked_on_segment
from navfw.grid.lineofsight import SightChecker, line_of_sight, segment_cost


def _random_segment(rng, nx, ny):
    return ((int(rng.integers(nx)), int(rng.integers(ny))), (int(rng.integers(nx)), int(rng.integers(ny))))


def test_agrees_with_first_blocked_on_segment():
    rng = np.random.default_rng(0)
    for _ in range(4000):
        ny, nx = (int(v) for v in rng.integers(2, 16, 2))
        blocked = rng.random((ny, nx)) < 0.3
        grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
        a, b = _random_segment(rng, nx, ny)
        expected = first_blocked_on_segment(grid, (a[0] + 0.5, a[1] + 0.5), (b[0] + 0.5, b[1] + 0.5)) is None
        assert line_of_sight(blocked, a, b) == expected, (a, b)


def test_vertical_segments_see_blocked_cells():
    """Regression: first_blocked_on_segment used to step diagonally on vertical segments."""
    blocked = np.zeros((6, 3), dtype=bool)
    blocked[3, 1] = True
    grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
    assert first_blocked_on_segment(grid, (1.5, 0.5), (1.5, 5.5)) is not None
    assert not line_of_sight(blocked, (1, 0), (1, 5))


def test_corner_rules():
    free_diagonal = np.array([[False, True], [True, False]])
    # cells (0,0) and (1,1) are free, (1,0) and (0,1) blocked: the diagonal passes their corner
    assert line_of_sight(free_diagonal, (0, 0), (1, 1), corner_cutting=True)
    assert not line_of_sight(free_diagonal, (0, 0), (1, 1), corner_cutting=False)
    one_side = np.array([[False, True], [False, False]])
    assert line_of_sight(one_side, (0, 0), (1, 1), corner_cutting=True)
    assert not line_of_sight(one_side, (0, 0), (1, 1), corner_cutting=False)
    assert line_of_sight(np.zeros((2, 2), dtype=bool), (0, 0), (1, 1), corner_cutting=False)


@pytest.mark.parametrize("corner_cutting", [True, False])
def test_long_segment_check_matches_the_cell_walk(corner_cutting):
    rng = np.random.default_rng(1 + corner_cutting)
    compared = 0
    for _ in range(300):
        ny, nx = (int(v) for v in rng.integers(60, 160, 2))
        blocked = rng.random((ny, nx)) < rng.uniform(0.0, 0.01)
        checker = SightChecker(blocked, None, corner_cutting)
        for _ in range(10):
            a = (int(rng.integers(nx)), int(rng.integers(ny)))
            if rng.random() < 0.5:   # exact slopes through many corners
                k = int(rng.integers(1, 30))
                b = (min(a[0] + k * int(rng.integers(1, 3)), nx - 1), min(a[1] + k, ny - 1))
            else:
                b = (int(rng.integers(nx)), int(rng.integers(ny)))
            if a == b or blocked[a[1], a[0]] or blocked[b[1], b[0]]:
                continue
            walk = math.isfinite(segment_cost(blocked, a, b, None, corner_cutting))
            assert checker._clear_long(a, b) == walk, (a, b)
            assert math.isfinite(checker.cost(a, b)) == walk
            compared += 1
    assert compared > 2000


def test_cost_is_the_integral_along_the_segment():
    rng = np.random.default_rng(4)
    t = (np.arange(100000) + 0.5) / 100000
    for _ in range(100):
        cost = rng.uniform(1, 5, (7, 9))
        blocked = np.zeros(cost.shape, dtype=bool)
        a, b = _random_segment(rng, 9, 7)
        x = a[0] + 0.5 + t * (b[0] - a[0])
        y = a[1] + 0.5 + t * (b[1] - a[1])
        numeric = cost[np.floor(y).astype(int), np.floor(x).astype(int)].mean() * math.dist(a, b)
        assert segment_cost(blocked, a, b, cost) == pytest.approx(numeric, rel=1e-3, abs=1e-9)
    assert segment_cost(np.zeros((3, 3), dtype=bool), (0, 0), (2, 1)) == pytest.approx(math.sqrt(5))
