"""D* Lite compares keys exactly: the den312d walk of issue 13 stays on shortest known paths."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from navfw.grid import OccupancyGrid
from navfw.grid.dstar import snap
from navfw.grid.search import SQRT2, SearchOptions
from navfw.planners.dstar_lite import Navigator
from navfw.worlds.movingai import read_map
from tests.oracles import distances

DEN312D = Path(__file__).parent / "data" / "den312d.map"


def walk_moves_off_shortest_path(blocked, start, goal, options, sensor_range) -> list[int]:
    """Indices of the moves that leave every shortest path on the map known at that moment."""
    grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
    nav = Navigator(grid, start, goal, options, sensor_range)
    nav.observe(grid.center(*start))
    cell, off, moves = start, [], 0
    while cell != goal:
        nxt = nav.next_cell()
        assert nxt is not None and moves < 4 * blocked.size
        known = distances(nav.known, goal, options.diagonal_cost, options.corner_cutting)
        step = nav.move_cost(cell, nxt)
        if not math.isclose(step + known[nxt[1], nxt[0]], known[cell[1], cell[0]], rel_tol=1e-12):
            off.append(moves)
        cell = nxt
        moves += 1
        nav.observe(grid.center(*cell))
    return off


@pytest.mark.parametrize("corner_cutting", [False, True])
def test_den312d_walk_of_issue_13_stays_on_shortest_paths(corner_cutting):
    """With float keys move 50, (45, 53) -> (44, 54), left the shortest path (keys 2e-14 apart)."""
    blocked = read_map(DEN312D)
    options = SearchOptions(diagonal_cost=SQRT2, corner_cutting=corner_cutting)
    assert walk_moves_off_shortest_path(blocked, (44, 67), (37, 23), options, 0.0) == []


def test_snap_makes_sums_of_sqrt2_equal_bit_for_bit():
    a = (SQRT2 + SQRT2 + 1.0) + SQRT2
    b = 1.0 + (SQRT2 + (SQRT2 + SQRT2))
    assert snap(a) == snap(b) and abs(snap(a) - a) < 1e-6
    assert snap(math.inf) == math.inf
    assert snap(3.0 + 2e-14) == snap(3.0 - 2e-14) == 3.0
