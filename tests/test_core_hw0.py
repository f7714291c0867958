"""The hw0 world: the homework's grids, inflation and collision descriptions."""

from __future__ import annotations

import numpy as np
import pytest

import navfw
from navfw.maps.landmarks import mrclam_landmarks


def test_coarse_grid_blocks_exactly_the_15_landmark_cells():
    world = navfw.create("world", "hw0", cell_size=1.0, inflation=0.0)
    grid = world.occupancy()
    assert grid.shape == (12, 7)
    assert grid.blocked.sum() == 15
    _, xy = mrclam_landmarks()
    cells = np.floor((xy - (-2.0, -6.0)) / 1.0).astype(int)
    assert grid.blocked[cells[:, 1], cells[:, 0]].all()


def test_fine_grid_inflation_is_a_7x7_block_per_landmark():
    world = navfw.create("world", "hw0")
    grid = world.occupancy()
    assert grid.shape == (120, 70)
    _, xy = mrclam_landmarks()
    cells = np.floor((xy - (-2.0, -6.0)) / 0.1).astype(int)
    expected = np.zeros_like(grid.blocked)
    for ix, iy in cells:
        expected[max(iy - 3, 0):iy + 4, max(ix - 3, 0):ix + 4] = True
    assert (grid.blocked == expected).all()
    assert grid.blocked.sum() == 15 * 49   # no two blocks overlap or leave the map


def test_collision_names_the_landmark_and_the_bounds():
    world = navfw.create("world", "hw0")
    assert "landmark 7" in world.collision((1.78, -2.44))
    assert "outside the bounds" in world.collision((6.0, 0.0))
    assert world.collision((2.45, -3.55)) is None


def test_segment_query_is_exact_across_cells():
    world = navfw.create("world", "hw0")
    assert world.motion_free((2.45, -3.55), (2.45, -3.05))
    contact = world.motion_contact((1.0, -2.44), (2.6, -2.44))
    assert contact is not None and "landmark 7" in contact.obstacle
    # It enters the block (cells 34..40 in x, i.e. x >= 1.4) at t = (1.4 - 1.0) / 1.6.
    assert abs(contact.t - 0.4 / 1.6) < 1e-9


def test_disc_inflation_option_and_footprint_radius():
    square = navfw.create("world", "hw0").occupancy().blocked.sum()
    disc = navfw.create("world", "hw0", inflation_shape="disc").occupancy().blocked.sum()
    assert 15 < disc < square
    world = navfw.create("world", "hw0")
    assert world.occupancy(radius=0.2).blocked.sum() > square
    assert world.is_free((2.45, -3.55)) and world.is_free((2.45, -3.55), radius=0.2)


# ------------------------------------------------- the landmark discs the coarse cells miss

def test_coarse_queries_refuse_the_landmark_discs_the_cells_miss():
    """Landmark 13 (3.08, 0.25) pokes 2 cm out of its 1 m cell: a motion along x = 2.99 stays
    in free cells but crosses its disc. Grid planners keep the homework's cells; the pose and
    motion queries (what sampling planners plan on) refuse the disc as the plan check does."""
    from navfw.footprint import Polygon
    from navfw.pose import Pose
    from navfw.validity import check_path

    world = navfw.create("world", "hw0", cell_size=1.0, inflation=0.0)
    assert world.occupancy().blocked.sum() == 15                     # the homework's map
    poking = set(world.disc_guard.names)
    assert any(name.startswith("landmark 13 ") for name in poking)
    assert not any(name.startswith("landmark 7 ") for name in poking)  # 0.22 m inside its cell
    a, b = Pose(2.99, -0.5), Pose(2.99, 1.0)
    assert check_path(world, [a, b]).valid is False
    assert not world.motion_free(a, b)
    assert not world.queries().motion_free(2.99, -0.5, None, 2.99, 1.0, None)
    assert world.motion_contact(a, b).t == pytest.approx((0.25 - np.sqrt(0.1**2 - 0.0896**2) + 0.5) / 1.5,
                                                         abs=1e-3)
    assert world.collision(Pose(2.99, 0.25)).startswith("inside landmark 13 ")
    assert world.motion_free(Pose(2.85, -0.5), Pose(2.85, 1.0))       # 0.23 m off: free
    box = Polygon.box(0.1, 0.1)
    assert not world.queries(box).pose_free(2.97, 0.25, 0.0)
    assert world.queries(box).pose_free(2.85, 0.25, 0.0)
    fine = navfw.create("world", "hw0")
    assert not fine.disc_guard                                         # the 0.3 m blocks hold them


def test_coarse_oriented_checks_refuse_the_landmark_discs_too():
    """The verdict / exact_free pair OMPL's oriented validity checker reads (the heading only
    where the position leaves the answer open) answers as pose_free, discs included: a disc
    robot at (2.97, 0.25) sits in a free cell but inside landmark 13's post."""
    from navfw.footprint import Disc, Polygon, parse_footprint

    world = navfw.create("world", "hw0", cell_size=1.0, inflation=0.0)
    centers = world.disc_guard.centers
    rng = np.random.default_rng(4)
    l_shape = parse_footprint("polygon:-0.3,-0.2;0.3,-0.2;0.3,-0.05;-0.15,-0.05;-0.15,0.2;-0.3,0.2")
    for footprint in (Disc(0.05), Polygon.box(0.1, 0.1), l_shape):
        q = world.queries(footprint)
        assert not q.pose_free(2.97, 0.25, 0.0)
        refused = 0
        for _ in range(300):
            cx, cy = centers[rng.integers(len(centers))]
            x, y, th = cx + rng.uniform(-0.5, 0.5), cy + rng.uniform(-0.5, 0.5), rng.uniform(-3, 3)
            v = q.verdict(x, y)
            assert (v == 0 or (v == 2 and q.exact_free(x, y, th))) == q.pose_free(x, y, th)
            refused += not q.pose_free(x, y, th) and q.inner.pose_free(x, y, th)
        assert refused > 0                  # poses only the discs refuse


@pytest.mark.parametrize("planner", ["rrtconnect", pytest.param("rrtstar", marks=pytest.mark.slow)])
def test_ompl_paths_past_landmark_13_on_the_coarse_grid_are_valid(planner):
    from navfw.pose import Pose
    from navfw.validity import check_path

    world = navfw.create("world", "hw0", cell_size=1.0, inflation=0.0)
    for seed in range(4):
        plan = navfw.create("planner", planner, iterations=1500).plan(
            world, Pose(2.99, -0.6), Pose(2.99, 1.1), seed=seed)   # straight: through its disc
        assert plan.status == "solved"
        assert check_path(world, plan.path).valid, seed
