"""Exact segment checks on grids agree with dense sampling (an independent approximation)."""

from __future__ import annotations

import numpy as np

from navfw.grid import OccupancyGrid
from navfw.grid.world import first_blocked_on_segment
from tests.oracles import segment_cells_dense


def _dense_blocked(grid, a, b):
    cells = segment_cells_dense(grid, a, b, step_fraction=0.001)
    inside = (cells[:, 0] >= 0) & (cells[:, 0] < grid.nx) & (cells[:, 1] >= 0) & (cells[:, 1] < grid.ny)
    if not inside.all():
        return True
    return bool(grid.blocked[cells[:, 1], cells[:, 0]].any())


def test_random_segments_match_dense_sampling():
    rng = np.random.default_rng(0)
    disagreements = 0
    for _ in range(400):
        blocked = rng.random((12, 14)) < 0.15
        grid = OccupancyGrid(blocked, -1.0, 2.0, 0.25)
        b = grid.bounds
        a = (rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax))
        c = (rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax))
        exact = first_blocked_on_segment(grid, a, c) is not None
        if exact != _dense_blocked(grid, a, c):
            # Dense sampling can only miss a sliver; it never invents a blocked cell.
            assert exact and not _dense_blocked(grid, a, c)
            disagreements += 1
    assert disagreements <= 4


def test_contact_time_is_where_the_segment_enters_the_cell():
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[2, 3] = True           # cell x in [3, 4), y in [2, 3)
    grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
    t, ix, iy = first_blocked_on_segment(grid, (0.5, 2.5), (4.5, 2.5))
    assert (ix, iy) == (3, 2) and abs(t - 2.5 / 4.0) < 1e-12


def test_cell_centre_diagonals_pass_between_corner_touching_cells():
    # Corner cutting: a centre-to-centre diagonal touches only the shared corner of two
    # blocked cells, so it is free (matching A* with corner_cutting=True).
    blocked = np.zeros((3, 3), dtype=bool)
    blocked[0, 1] = blocked[1, 0] = True
    grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
    assert first_blocked_on_segment(grid, (0.5, 0.5), (1.5, 1.5)) is None
    assert first_blocked_on_segment(grid, (0.5, 0.5), (1.5, 1.4)) is not None


def test_axis_aligned_and_degenerate_segments():
    blocked = np.zeros((4, 4), dtype=bool)
    blocked[1, 2] = True
    grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
    assert first_blocked_on_segment(grid, (2.5, 0.5), (2.5, 3.5)) is not None
    assert first_blocked_on_segment(grid, (0.5, 0.5), (0.5, 3.5)) is None
    assert first_blocked_on_segment(grid, (2.5, 1.5), (2.5, 1.5)) is not None
    assert first_blocked_on_segment(grid, (0.5, 0.5), (0.5, 0.5)) is None
    # Segments ending exactly on the grid's far boundary stay inside.
    assert first_blocked_on_segment(grid, (0.5, 0.5), (0.5, 4.0)) is None


def test_a_short_driven_step_that_clips_a_blocked_corner_is_a_collision():
    # From cell (0, 0) to cell (1, 1) in 0.21 m: the step crosses x = 1 at y = 0.95, inside
    # the blocked cell (1, 0); both samples are in free cells.
    from tests._grid_oracle import ArrayWorld

    blocked = np.zeros((3, 3), dtype=bool)
    blocked[0, 1] = True
    world = ArrayWorld(blocked)
    points = np.array([[0.5, 0.5], [0.95, 0.9], [1.1, 1.05], [1.5, 1.5]])
    hit = world.trajectory_collision(points)
    assert hit is not None and hit[0] == 2 and "cell (1, 0)" in hit[1]
    # The same step one cell higher passes (1, 1) -> (2, 2) beside free cells only.
    assert world.trajectory_collision(points + [0.0, 1.0]) is None


def test_a_trajectory_starting_on_the_far_bounds_is_not_a_collision():
    # (3, 3) is inside the closed bounds (a valid start for planning) though past the last cell.
    from tests._grid_oracle import ArrayWorld

    world = ArrayWorld(np.zeros((3, 3), dtype=bool))
    assert world.is_free((3.0, 3.0))
    assert world.trajectory_collision(np.array([[3.0, 3.0], [2.5, 2.5], [0.0, 0.0]])) is None
    assert world.trajectory_collision(np.array([[2.5, 2.5], [3.0, 3.01]]))[0] == 1
