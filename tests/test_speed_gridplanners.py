"""The compiled cores of jps and theta-star against their readable references on random grids:
same status, expansions (in order, as the sorted closed set), path and cost, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from navfw.grid import anysearch
from navfw.grid.search import SQRT2, SearchOptions
from navfw.planners.jps import jump_point_search, jump_point_search_reference
from navfw.planners.theta_star import theta_star, theta_star_reference
from tests.test_speed_gridsearch import random_grid

pytestmark = pytest.mark.skipif(anysearch.pure_python(), reason="NAVFW_PURE_PYTHON set")


def assert_same(fast, ref, where: str) -> None:
    assert fast.status == ref.status, where
    assert fast.expanded == ref.expanded, where
    assert fast.cost == ref.cost, where
    np.testing.assert_array_equal(fast.closed, ref.closed, err_msg=where)
    np.testing.assert_array_equal(fast.path, ref.path, err_msg=where)


def test_compiled_jps_matches_reference() -> None:
    rng = np.random.default_rng(13)
    solved = 0
    for trial in range(300):
        blocked, start, goal = random_grid(rng, 40 if trial % 5 else 90)
        heuristic = ("auto", "zero", "euclidean", "octile")[trial % 4]
        options = SearchOptions(diagonal_cost=SQRT2, corner_cutting=False, heuristic=heuristic)
        fast = jump_point_search(blocked, start, goal, options)
        ref = jump_point_search_reference(blocked, start, goal, options)
        assert_same(fast, ref, f"trial {trial}: {blocked.shape} {start}->{goal} {heuristic}")
        solved += fast.status == "solved"
    assert solved > 100


def test_compiled_jps_budget_stops_where_the_reference_does() -> None:
    rng = np.random.default_rng(5)
    for trial in range(40):
        blocked, start, goal = random_grid(rng, 60)
        options = SearchOptions(diagonal_cost=SQRT2, corner_cutting=False, max_expansions=3)
        assert_same(jump_point_search(blocked, start, goal, options),
                    jump_point_search_reference(blocked, start, goal, options), f"trial {trial}")


@pytest.mark.parametrize("corner_cutting", [True, False])
def test_compiled_theta_star_matches_reference(corner_cutting: bool) -> None:
    rng = np.random.default_rng(int(corner_cutting))
    solved = 0
    for trial in range(200):
        blocked, start, goal = random_grid(rng, 40 if trial % 5 else 110)   # > LONG: numpy sight
        cost = rng.choice([1.0, 1.5, 3.0, 7.25], size=blocked.shape) if trial % 4 == 3 else None
        kw = dict(corner_cutting=corner_cutting, euclidean=trial % 3 != 0,
                  max_expansions=5 if trial % 17 == 0 else 0)
        fast = theta_star(blocked, start, goal, cost, **kw)
        ref = theta_star_reference(blocked, start, goal, cost, **kw)
        assert_same(fast, ref, f"trial {trial}: {blocked.shape} {start}->{goal} {kw} "
                               f"cost={cost is not None}")
        solved += fast.status == "solved"
    assert solved > 80


def test_workspace_reuse_across_grid_sizes_keeps_results() -> None:
    """A big grid's stale marks never leak into a later, smaller query (stamps)."""
    rng = np.random.default_rng(3)
    grids = [random_grid(rng, side) for side in (80, 10, 60, 5, 80)]
    options = SearchOptions(diagonal_cost=SQRT2, corner_cutting=False)
    for blocked, start, goal in grids * 2:
        assert_same(jump_point_search(blocked, start, goal, options),
                    jump_point_search_reference(blocked, start, goal, options), "reuse")
        assert_same(theta_star(blocked, start, goal), theta_star_reference(blocked, start, goal),
                    "reuse")
