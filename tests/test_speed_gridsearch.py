"""The compiled grid A* against the pure-Python reference and scipy's Dijkstra oracle."""

from __future__ import annotations

import math

import numpy as np

from navfw.compile_clock import planning_clock
import pytest

from navfw.grid import compiled_search, search as gs
from tests.oracles import distances



def random_grid(rng: np.random.Generator, max_side: int = 40):
    ny, nx = int(rng.integers(1, max_side)), int(rng.integers(1, max_side))
    blocked = rng.random((ny, nx)) < rng.uniform(0.0, 0.45)
    free = np.argwhere(~blocked)
    if len(free) == 0:
        blocked[0, 0] = False
        free = np.argwhere(~blocked)
    (sy, sx), (ty, tx) = free[rng.integers(len(free))], free[rng.integers(len(free))]
    return blocked, (int(sx), int(sy)), (int(tx), int(ty))


def oracle_costs(blocked: np.ndarray, start: tuple[int, int], diag: float, corner: bool,
                 cost: np.ndarray | None = None) -> np.ndarray:
    """Exact shortest-path costs from `start` to every cell, by scipy's Dijkstra."""
    return distances(blocked, start, diag, corner, cost)


def assert_valid_path(result: gs.SearchResult, blocked, start, goal, diag, corner, cost=None):
    path = result.path
    assert tuple(path[0]) == start and tuple(path[-1]) == goal
    steps = np.abs(np.diff(path, axis=0))
    assert steps.max(initial=1) <= 1 and (steps.sum(axis=1) >= 1).all()
    assert not blocked[path[:, 1], path[:, 0]].any()
    if not corner:
        for (x0, y0), (x1, y1) in zip(path[:-1], path[1:]):
            if x0 != x1 and y0 != y1:
                assert not blocked[y0, x1] and not blocked[y1, x0]
    assert math.isclose(gs.path_cost(path, diag, cost), result.cost, rel_tol=1e-12, abs_tol=1e-12)


@pytest.mark.parametrize("diag", [1.0, math.sqrt(2.0)])
@pytest.mark.parametrize("corner", [True, False])
def test_fast_core_matches_reference_and_oracle(diag: float, corner: bool) -> None:
    rng = np.random.default_rng(int(diag * 10) + corner)
    for trial in range(120):
        blocked, start, goal = random_grid(rng)
        heuristic = ("auto", "octile", "chebyshev", "euclidean", "manhattan", "zero")[trial % 6]
        cost = None
        if trial % 4 == 3:
            cost = rng.choice([1.0, 1.5, 3.0, 7.25], size=blocked.shape)
        options = gs.SearchOptions(diagonal_cost=diag, heuristic=heuristic, corner_cutting=corner)
        fast = gs.astar(blocked, start, goal, options, cost)
        ref = gs.astar_reference(blocked, start, goal, options, cost)
        where = f"trial {trial}: {blocked.shape} {start}->{goal} {heuristic} cost={cost is not None}"
        assert fast.status == ref.status, where
        assert fast.expanded == ref.expanded, where
        np.testing.assert_array_equal(fast.closed, ref.closed, err_msg=where)
        np.testing.assert_array_equal(fast.path, ref.path, err_msg=where)
        assert fast.cost == ref.cost, where
        truth = oracle_costs(blocked, start, diag, corner, cost)[goal[1], goal[0]]
        admissible = heuristic in ("auto", "zero", "chebyshev") \
            or (heuristic in ("octile", "euclidean") and diag >= math.sqrt(2.0))
        if math.isinf(truth):
            assert fast.status == "no_path", where
        else:
            assert fast.status == "solved", where
            assert_valid_path(fast, blocked, start, goal, diag, corner, cost)
            if admissible:
                assert math.isclose(fast.cost, truth, rel_tol=1e-12), where
            else:
                assert fast.cost >= truth - 1e-9, where


def test_weighted_search_matches_reference_and_stays_within_bound() -> None:
    rng = np.random.default_rng(7)
    for trial in range(60):
        blocked, start, goal = random_grid(rng, 60)
        w = (1.0, 1.5, 2.0, 5.0)[trial % 4]
        options = gs.SearchOptions(diagonal_cost=math.sqrt(2.0), corner_cutting=bool(trial % 2), weight=w)
        fast = gs.astar(blocked, start, goal, options)
        ref = gs.astar_reference(blocked, start, goal, options)
        assert (fast.status, fast.expanded, fast.cost) == (ref.status, ref.expanded, ref.cost)
        np.testing.assert_array_equal(fast.path, ref.path)
        if fast.status == "solved":
            truth = oracle_costs(blocked, start, math.sqrt(2.0), bool(trial % 2))[goal[1], goal[0]]
            assert truth - 1e-9 <= fast.cost <= w * truth + 1e-9


def test_large_open_grid_cost_is_octile_distance() -> None:
    blocked = np.zeros((300, 400), dtype=bool)
    result = gs.astar(blocked, (0, 0), (399, 150), gs.SearchOptions(diagonal_cost=math.sqrt(2.0)))
    assert result.status == "solved"
    assert math.isclose(result.cost, 249 + 150 * math.sqrt(2.0), rel_tol=1e-12)


def test_workspace_reuse_across_grid_sizes_and_queries() -> None:
    """Stale per-cell state of an earlier (bigger or smaller) query never leaks into the next."""
    rng = np.random.default_rng(3)
    grids = [random_grid(rng, side) for side in (80, 10, 80, 30, 5, 80)]
    options = gs.SearchOptions(diagonal_cost=math.sqrt(2.0), corner_cutting=False)
    for _ in range(3):
        for blocked, start, goal in grids:
            fast = gs.astar(blocked, start, goal, options)
            ref = gs.astar_reference(blocked, start, goal, options)
            assert (fast.status, fast.expanded, fast.cost) == (ref.status, ref.expanded, ref.cost)


def test_budgets_stop_the_search() -> None:
    blocked = np.zeros((200, 200), dtype=bool)
    blocked[100, 1:] = True
    options = gs.SearchOptions(heuristic="zero", max_expansions=500)
    fast = gs.astar(blocked, (150, 10), (150, 190), options)
    ref = gs.astar_reference(blocked, (150, 10), (150, 190), options)
    assert fast.status == ref.status == "timeout"
    assert fast.expanded == ref.expanded == 500
    np.testing.assert_array_equal(fast.closed, ref.closed)
    big = np.zeros((1500, 1500), dtype=bool)
    late = gs.astar(big, (0, 0), (1499, 1499),
                    gs.SearchOptions(heuristic="zero", deadline=planning_clock()))
    assert late.status == "timeout" and 0 < late.expanded < big.size


def test_blocked_goal_exhausts_and_out_of_grid_cells_are_rejected() -> None:
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[4, 4] = True
    assert gs.astar(blocked, (0, 0), (4, 4)).status == "no_path"
    with pytest.raises(ValueError, match="outside"):
        gs.astar(blocked, (0, 0), (5, 0))


def test_world_grid_is_built_once_and_reused_by_queries_and_sessions(monkeypatch) -> None:
    import navfw
    from navfw.worlds.hw0 import Hw0World

    calls = []
    original = Hw0World.build_layers
    monkeypatch.setattr(Hw0World, "build_layers", lambda self: calls.append(1) or original(self))
    world = navfw.create("world", "hw0")
    planner = navfw.create("planner", "astar")
    first = planner.plan(world, (2.45, -3.55), (0.95, -1.55), radius=0.05)
    second = planner.plan(world, (-0.55, 1.45), (1.95, 3.95), radius=0.05)
    assert first.solved and second.solved
    assert world.occupancy(None, 0.05) is world.occupancy(None, 0.05)
    assert world.occupancy(0.2, 0.05) is world.occupancy(0.2, 0.05)
    online = navfw.create("planner", "astar-online")
    problem = navfw.Problem(world, (2.45, -3.55), (0.95, -1.55), 0.05, 0)
    session = online.session(problem, online.plan(world, (2.45, -3.55), (0.95, -1.55), radius=0.05))
    assert session.grid is world.occupancy(None, 0.05)
    assert len(calls) == 1


def test_open_list_grows_when_full() -> None:
    """A search that outgrows the workspace's heap resumes after growing it, same result."""
    import threading

    blocked = np.random.default_rng(5).random((120, 150)) < 0.15
    blocked[0, 0] = blocked[119, 149] = False
    options = gs.SearchOptions(diagonal_cost=math.sqrt(2.0), heuristic="zero")
    out = {}

    def run() -> None:
        ws = compiled_search.workspace("astar", blocked.size, indexed=True)
        ws.heap = np.empty(4 * 9)
        out["fast"] = gs.astar(blocked, (0, 0), (149, 119), options)
        out["capacity"] = len(ws.heap)

    thread = threading.Thread(target=run)
    thread.start()
    thread.join()
    ref = gs.astar_reference(blocked, (0, 0), (149, 119), options)
    assert out["capacity"] > 4 * 9
    assert (out["fast"].status, out["fast"].expanded, out["fast"].cost) == (ref.status, ref.expanded, ref.cost)
    np.testing.assert_array_equal(out["fast"].path, ref.path)


def test_infinite_terrain_cost_cells_are_never_opened() -> None:
    """A move of infinite cost does not open a cell (the reference's g < inf rule): no
    'solved' result of infinite cost. The compiled core used to open such cells."""
    blocked = np.zeros((3, 4), dtype=bool)
    cost = np.ones((3, 4))
    cost[:, 2] = np.inf
    options = gs.SearchOptions(diagonal_cost=1.0)
    fast = gs.astar(blocked, (0, 1), (3, 1), options, cost)
    ref = gs.astar_reference(blocked, (0, 1), (3, 1), options, cost)
    assert fast.status == ref.status == "no_path"
    assert fast.expanded == ref.expanded == 6
    np.testing.assert_array_equal(fast.closed, ref.closed)
    rng = np.random.default_rng(11)
    for _ in range(40):
        blocked, start, goal = random_grid(rng, 25)
        cost = np.where(rng.random(blocked.shape) < 0.2, np.inf, rng.choice([1.0, 2.5], blocked.shape))
        fast = gs.astar(blocked, start, goal, options, cost)
        ref = gs.astar_reference(blocked, start, goal, options, cost)
        assert (fast.status, fast.expanded, fast.cost) == (ref.status, ref.expanded, ref.cost)
        np.testing.assert_array_equal(fast.closed, ref.closed)


def test_closed_list_is_converted_lazily_but_survives_later_queries() -> None:
    """The compiled result keeps its own copy of the expansion order: reading `closed` after
    other queries reused the workspace still gives this query's closed list."""
    import dataclasses

    rng = np.random.default_rng(13)
    options = gs.SearchOptions(diagonal_cost=math.sqrt(2.0), corner_cutting=False)
    cases = [random_grid(rng, 50) for _ in range(6)]
    fast = [gs.astar(b, s, t, options) for b, s, t in cases]
    for (b, s, t), result in zip(cases, fast):
        ref = gs.astar_reference(b, s, t, options)
        np.testing.assert_array_equal(result.closed, ref.closed)
        np.testing.assert_array_equal(result.path, ref.path)
        assert result.closed.dtype == np.int64 and result.closed.shape == (ref.expanded, 2)
        for f in dataclasses.fields(gs.SearchResult):     # every field is set by the fast path
            getattr(result, f.name)
        copy = dataclasses.replace(result, status="timeout")
        assert copy.status == "timeout" and copy.expanded == result.expanded
        np.testing.assert_array_equal(copy.closed, ref.closed)


def test_query_stamp_wrap_around_clears_stale_marks() -> None:
    """When the per-query stamp reaches its int32 limit the kernel clears the marks once;
    queries before and after the wrap match the reference."""
    import threading

    from navfw.grid import astar_kernel as kernel

    rng = np.random.default_rng(17)
    cases = [random_grid(rng, 30) for _ in range(8)]
    options = gs.SearchOptions(diagonal_cost=math.sqrt(2.0), corner_cutting=False)
    out = []

    def run() -> None:
        ws = compiled_search.workspace("astar", 30 * 30, indexed=True)
        ws.st[kernel.S_QID] = kernel.QID_LIMIT - 6
        for b, s, t in cases:
            r = gs.astar(b, s, t, options)
            out.append((r.status, r.expanded, r.cost, r.path.tolist(), r.closed.tolist(),
                        int(ws.st[kernel.S_QID])))

    thread = threading.Thread(target=run)
    thread.start()
    thread.join()
    assert [o[5] for o in out][:4] == [kernel.QID_LIMIT - 4, kernel.QID_LIMIT - 2, 2, 4]
    for (b, s, t), got in zip(cases, out):
        ref = gs.astar_reference(b, s, t, options)
        assert got[:5] == (ref.status, ref.expanded, ref.cost, ref.path.tolist(), ref.closed.tolist())
