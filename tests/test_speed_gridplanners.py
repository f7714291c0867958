"""The compiled cores of jps and theta-star against their readable references on random grids:
same status, expansions (in order, as the sorted closed set), path and cost, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from navfw.grid import compiled_search
from navfw.grid.search import SQRT2, SearchOptions
from navfw.grid.jps import jump_point_search, jump_point_search_reference
from navfw.grid.theta import theta_star, theta_star_reference
from tests.test_speed_gridsearch import random_grid

pytestmark = pytest.mark.skipif(compiled_search.pure_python(), reason="NAVFW_PURE_PYTHON set")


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


def _walk(core_factory, monkeypatch, grid, start, goal, options, sensor_range):
    from navfw.grid import dstar_navigator

    monkeypatch.setattr(dstar_navigator, "make_core", core_factory)
    nav = dstar_navigator.Navigator(grid, start, goal, options, sensor_range)
    cell, moves = start, []
    nav.observe(grid.center(*cell))
    while cell != goal and len(moves) < 4 * grid.nx * grid.ny:
        cell = nav.next_cell()
        if cell is None:
            break
        moves.append(cell)
        nav.observe(grid.center(*cell))
    return nav, moves


def test_compiled_dstar_lite_matches_reference(monkeypatch) -> None:
    """Same moves, same initial and per-replan expansions, same g and rhs bit for bit."""
    from navfw.grid import OccupancyGrid
    from navfw.grid.dstar import CompiledDStarLiteCore, DStarLiteCore, make_core

    rng = np.random.default_rng(8)
    compiled_used = 0
    for trial in range(120):
        blocked, start, goal = random_grid(rng, 32)
        cost = None
        if trial % 3 == 2:
            cost = np.where(rng.random(blocked.shape) < 0.3, rng.uniform(1, 3, blocked.shape), 1.0)
        grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0, cost)
        options = SearchOptions(diagonal_cost=(1.0, SQRT2)[trial % 2],
                                corner_cutting=trial % 4 < 2,
                                heuristic="zero" if trial % 5 == 0 else "auto")
        sensor = float(rng.choice([0.0, 1.5, 4.0]))
        fast, fast_moves = _walk(make_core, monkeypatch, grid, start, goal, options, sensor)
        ref, ref_moves = _walk(DStarLiteCore, monkeypatch, grid, start, goal, options, sensor)
        compiled_used += isinstance(fast.core, CompiledDStarLiteCore)
        where = f"trial {trial}: {blocked.shape} {start}->{goal} {options} sensor {sensor}"
        assert fast_moves == ref_moves, where
        assert fast.initial_expansions == ref.initial_expansions, where
        assert fast.replan_expansions == ref.replan_expansions, where
        np.testing.assert_array_equal(fast.core.g, np.array(ref.core.g), err_msg=where)
        np.testing.assert_array_equal(fast.core.rhs, np.array(ref.core.rhs), err_msg=where)
        np.testing.assert_array_equal(fast.core.expanded_cells(), ref.core.expanded_cells())
    assert compiled_used == 120


def test_compiled_online_walk_matches_reference() -> None:
    from navfw.grid import OccupancyGrid
    from navfw.grid.online import online_walk, online_walk_reference

    rng = np.random.default_rng(21)
    statuses = set()
    for trial in range(300):
        blocked, start, goal = random_grid(rng, 40)
        cost = rng.choice([1.0, 1.5, 3.0], size=blocked.shape) if trial % 4 == 3 else None
        grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0, cost)
        options = SearchOptions(diagonal_cost=(1.0, SQRT2)[trial % 2], corner_cutting=trial % 3 > 0,
                                heuristic=("auto", "euclidean", "manhattan")[trial % 3],
                                weight=(1.0, 2.0)[trial % 5 == 0],
                                max_expansions=7 if trial % 11 == 0 else 0)
        fast, ref = online_walk(grid, start, goal, options), online_walk_reference(grid, start, goal, options)
        where = f"trial {trial}: {blocked.shape} {start}->{goal} {options}"
        assert fast.status == ref.status and fast.expanded == ref.expanded, where
        assert fast.cost == ref.cost, where
        np.testing.assert_array_equal(fast.path, ref.path, err_msg=where)
        np.testing.assert_array_equal(fast.closed, ref.closed, err_msg=where)
        statuses.add(fast.status)
    assert statuses == {"solved", "stuck", "timeout"}


@pytest.mark.parametrize("name,module", [
    ("astar", "navfw.grid.astar_kernel"), ("dijkstra", "navfw.grid.astar_kernel"),
    ("weighted-astar", "navfw.grid.astar_kernel"), ("jps", "navfw.grid.jps_kernel"),
    ("theta-star", "navfw.grid.theta_kernel"), ("dstar-lite", "navfw.grid.dstar_kernel"),
    ("astar-online", "navfw.grid.online_kernel")])
def test_warm_up_loads_the_core_the_planner_runs(name, module):
    """Run in a fresh interpreter: before warm_up the kernel is not imported, after it is."""
    import subprocess
    import sys

    code = (f"import sys, navfw; p = navfw.create('planner', {name!r}); "
            f"assert {module!r} not in sys.modules; p.warm_up(None); "
            f"assert {module!r} in sys.modules; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.stdout.strip() == "ok", out.stderr
