"""A disc on a grid world is checked exactly against the blocked cells' squares: the compiled
tests equal the readable reference bit for bit, and shapely (independent) agrees with both."""

from __future__ import annotations

import math
import os
import struct
import zlib

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point

import navfw
from navfw.footprint import Disc
from navfw.grid import OccupancyGrid, compiled_search
from navfw.grid.disc_cells import disc_hit, first_capsule_hit, verdict_codes
from navfw.grid.world import GridLayers, GridWorld
from navfw.pose import Pose

KERNEL = compiled_search.load("collide_kernel")
needs_numba = pytest.mark.skipif(KERNEL is None, reason="needs numba")


def cells_world(blocked: np.ndarray, xmin: float = 0.0, ymin: float = 0.0, res: float = 0.25,
                raw: np.ndarray | None = None) -> GridWorld:
    class Cells(GridWorld):
        def build_layers(self) -> GridLayers:
            planning = OccupancyGrid(blocked, xmin, ymin, res)
            return GridLayers(planning if raw is None else OccupancyGrid(raw, xmin, ymin, res), planning)

    return Cells()


def random_world(seed: int = 0, res: float = 0.25, density: float = 0.12) -> GridWorld:
    rng = np.random.default_rng(seed)
    return cells_world(rng.random((24, 32)) < density, res=res)


class Squares:
    """The blocked cells as closed shapely squares: distances to them, independently of navfw."""

    def __init__(self, grid: OccupancyGrid) -> None:
        iy, ix = np.nonzero(grid.blocked)
        x0, y0 = grid.xmin + ix * grid.resolution, grid.ymin + iy * grid.resolution
        self.union = shapely.union_all(shapely.box(x0, y0, x0 + grid.resolution, y0 + grid.resolution))

    def gap(self, a, b=None) -> float:
        geom = Point(a) if b is None or tuple(a) == tuple(b) else LineString([a, b])
        return float(self.union.distance(geom))


def graze_points(grid: OccupancyGrid, radius: float, rng, n: int) -> list[tuple[float, float]]:
    """Poses exactly touching a blocked square (distance == radius along an axis) and 1e-12 m
    either side, plus random ones: where a rounding rule would show."""
    cells = np.argwhere(grid.blocked)
    out = []
    for _ in range(n):
        iy, ix = cells[rng.integers(len(cells))]
        x0, y0 = grid.xmin + ix * grid.resolution, grid.ymin + iy * grid.resolution
        side = rng.integers(4)
        along = rng.uniform(0, grid.resolution)
        x, y = [(x0 - radius, y0 + along), (x0 + grid.resolution + radius, y0 + along),
                (x0 + along, y0 - radius), (x0 + along, y0 + grid.resolution + radius)][side]
        out.append((x + rng.choice([0.0, 1e-12, -1e-12]), y))
    return out


@needs_numba
@pytest.mark.parametrize("radius", [0.0, 0.1, 0.3, 0.5, 0.9])
def test_compiled_disc_pose_and_motion_equal_the_reference_bit_for_bit(radius):
    world, rng = random_world(1), np.random.default_rng(7)
    grid = world.layers.planning
    q = world.queries(Disc(radius))
    points = [tuple(rng.uniform((-0.1, -0.1), (8.1, 6.1))) for _ in range(300)]
    if radius > 0:
        points += graze_points(grid, radius, rng, 150)
    for x, y in points:
        ref = disc_hit(grid, x, y, radius)
        inside = world.bounds.contains(x, y)
        code = q.pose_hit(x, y)
        assert code == (-2 if not inside else -1 if ref is None else ref[1] * grid.nx + ref[0])
        assert q.pose_free(x, y) == (inside and ref is None)
        assert (world.collision(Pose(x, y), Disc(radius)) is None) == (inside and ref is None)
    for k in range(300):
        a = points[k]
        b = points[-1 - k] if k % 3 else tuple(np.add(a, rng.uniform(-0.6, 0.6, 2)))
        if not (world.bounds.contains(*a) and world.bounds.contains(*b)):
            continue
        ref = first_capsule_hit(grid, a, b, radius)
        t, code = q.motion_hit(a[0], a[1], None, b[0], b[1], None)
        assert (ref is None) == (t < 0), (a, b)
        if ref is not None:
            assert (t, code) == (ref[0], ref[2] * grid.nx + ref[1]), (a, b)
        assert q.motion_free(a[0], a[1], 0.0, b[0], b[1], 0.0) == (ref is None)


@pytest.mark.parametrize("radius", [0.1, 0.3, 0.9])
def test_disc_verdicts_agree_with_shapely(radius):
    world, rng = random_world(2), np.random.default_rng(3)
    grid = world.layers.planning
    squares, q = Squares(grid), world.queries(Disc(radius))
    judged = 0
    for x, y in [tuple(rng.uniform((0, 0), (8, 6))) for _ in range(400)] + graze_points(grid, radius, rng, 100):
        gap = squares.gap((x, y))
        if abs(gap - radius) < 1e-9:
            continue              # shapely's own round-off decides exact touches
        judged += 1
        assert q.pose_free(x, y) == (gap > radius), (x, y, gap)
        assert (world.collision(Pose(x, y), Disc(radius)) is None) == (gap > radius)
    assert judged > 400
    for _ in range(200):
        a = tuple(rng.uniform((0, 0), (8, 6)))
        b = tuple(np.clip(np.add(a, rng.uniform(-1.5, 1.5, 2)), 0, (8, 6)))
        gap = squares.gap(a, b)
        if abs(gap - radius) < 1e-9:
            continue
        contact = world.motion_contact(Pose(*a), Pose(*b), Disc(radius))
        assert (contact is None) == (gap > radius), (a, b, gap)
        if contact is not None:          # the first contact: touching there, free before it
            if contact.t == 0.0:
                assert squares.gap(a) < radius
                continue
            at = np.add(a, contact.t * np.subtract(b, a))
            assert squares.gap(at) == pytest.approx(radius, abs=1e-9)
            assert squares.gap(a, tuple(np.add(a, (contact.t - 1e-9) * np.subtract(b, a)))) \
                >= radius - 1e-9


def test_the_judges_reproduction_a_disc_half_a_cell_from_a_pixel_collides(tmp_path):
    dark = np.zeros((40, 40), dtype=bool)
    dark[39 - 20, 20] = True                     # cell (20, 20): row 0 of the image is the top
    png = tmp_path / "one.png"
    rows = np.where(dark, 0, 255).astype(np.uint8)
    raw = b"".join(b"\x00" + row.tobytes() for row in rows)

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    png.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 40, 40, 8, 0, 0, 0, 0))
                    + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    world = navfw.create("world", "image", file=os.fspath(png), resolution=0.1)
    disc = navfw.parse_footprint("disc:0.25")
    assert world.layers.planning.blocked[20, 20]
    assert not world.queries(disc).pose_free(2.34, 2.05)             # 0.24 m from the square
    assert "overlaps blocked cell (20, 20)" in world.collision(Pose(2.34, 2.05), disc)
    assert world.queries(disc).pose_free(2.35, 2.05)                 # 0.25 m: touching is free
    check = navfw.check_path(world, [(2.34, 1.0), (2.34, 3.0)], disc)
    assert check.valid is False and check.first_waypoint == 1
    contact = world.motion_contact(Pose(2.34, 1.0), Pose(2.34, 3.0), disc)
    # first contact with the corner (2.1, 2.0): 0.24 m across, sqrt(0.25^2 - 0.24^2) below it
    assert 1.0 + 2.0 * contact.t == pytest.approx(2.0 - math.sqrt(0.25 ** 2 - 0.24 ** 2), abs=1e-12)
    assert navfw.check_path(world, [(2.35, 1.0), (2.35, 3.0)], disc).valid is True


def test_the_verdict_raster_never_contradicts_the_exact_test():
    world = random_world(4)
    grid = world.layers.planning
    for radius in (0.05, 0.2, 0.4, 1.0):
        codes = verdict_codes(grid, radius)
        assert (codes == 2).any() and ((codes == 0).any() or radius > 0.5) and (codes == 1).any()
        rng = np.random.default_rng(5)
        for _ in range(400):
            ix, iy = int(rng.integers(grid.nx)), int(rng.integers(grid.ny))
            corners = rng.integers(0, 2, 2) if rng.random() < 0.3 else rng.uniform(0, 1, 2)
            x = grid.xmin + (ix + corners[0]) * grid.resolution
            y = grid.ymin + (iy + corners[1]) * grid.resolution
            if grid.clamped_cell_of(x, y) != (ix, iy):
                continue
            if codes[iy, ix] == 0:
                assert disc_hit(grid, x, y, radius) is None
            elif codes[iy, ix] == 1:
                assert disc_hit(grid, x, y, radius) is not None


def test_a_point_robot_keeps_the_cell_lookup_and_the_cell_walk():
    world, rng = random_world(6), np.random.default_rng(8)
    grid = world.layers.planning
    q = world.queries(Disc(0.0))
    assert bytes(verdict_codes(grid, 0.0).ravel()) == grid.blocked.ravel().astype(np.uint8).tobytes()
    for _ in range(300):
        x, y = (round(v, 2) for v in rng.uniform((0, 0), (8, 6)))   # on cell lines too
        ix, iy = grid.clamped_cell_of(x, y)
        assert q.pose_free(x, y) == (not grid.blocked[iy, ix])
        assert (world.collision(Pose(x, y), Disc(0.0)) is None) == (not grid.blocked[iy, ix])


def test_driven_disc_paths_are_judged_against_the_raw_cells_exactly():
    blocked = np.zeros((8, 8), dtype=bool)
    raw = blocked.copy()
    raw[4, 4] = True                                  # square [1, 1.25] x [1, 1.25]
    blocked[3:6, 3:6] = True                          # planning: inflated, not what is driven
    world = cells_world(blocked, raw=raw)
    disc = Disc(0.25)
    assert world.trajectory_collision(np.array([[0.75, 0.2], [0.75, 1.9]]), disc) is None   # touching
    hit = world.trajectory_collision(np.array([[0.2, 0.2], [0.9, 0.2], [0.9, 1.9]]), disc)
    assert hit == (2, "an obstacle (cell (4, 4))")
    assert world.trajectory_collision(np.array([[0.2, 0.2], [2.5, 0.2]]), disc) == (1, "outside the bounds")
    assert world.trajectory_collision(np.array([[1.3, 1.3]]), disc) == (0, "an obstacle (cell (4, 4))")


@pytest.mark.parametrize("radius", [0.07, 0.125, 0.3])
def test_every_move_between_free_neighbouring_centres_passes_the_exact_check(radius):
    world = random_world(9, res=0.1, density=0.03)
    q = world.queries(Disc(radius))
    for resolution in (None, 0.15):
        grid = world.occupancy(resolution, Disc(radius))
        free = np.argwhere(~grid.blocked)
        moves = 0
        for iy, ix in free:
            a = grid.center(int(ix), int(iy))
            for dx, dy in ((1, 0), (0, 1), (1, 1), (1, -1)):
                jx, jy = ix + dx, iy + dy
                if 0 <= jx < grid.nx and 0 <= jy < grid.ny and not grid.blocked[jy, jx]:
                    b = grid.center(int(jx), int(jy))
                    if world.bounds.contains(*a) and world.bounds.contains(*b):
                        moves += 1
                        assert q.motion_free(a[0], a[1], 0.0, b[0], b[1], 0.0), (a, b)
        assert moves > 100


def test_cells_grown_by_the_radius_alone_let_corner_cutting_diagonals_clip_a_square():
    world, clipped = random_world(9, res=0.1, density=0.08), 0
    for radius in (0.15, 0.25):
        q = world.queries(Disc(radius))
        grown = world.layers.planning.inflated(radius)          # the grid planners searched before
        for iy, ix in np.argwhere(~grown.blocked[:-1, :-1]):
            if not grown.blocked[iy + 1, ix + 1]:
                a, b = grown.center(int(ix), int(iy)), grown.center(int(ix) + 1, int(iy) + 1)
                clipped += not q.motion_free(a[0], a[1], 0.0, b[0], b[1], 0.0)
    assert clipped > 0


def test_a_point_robots_grids_are_the_planning_grid_as_before():
    world = random_world(10, res=0.1)
    assert world.occupancy(None, Disc(0.0)) is world.layers.planning
    assert world.cell_occupancy(None, Disc(0.0)) is world.layers.planning
    grid, sure = world.search_cells(0.0)
    assert grid is world.layers.planning and (sure == ~grid.blocked).all()


@pytest.mark.parametrize("name", ["astar", "jps", "theta-star", "dijkstra"])
def test_grid_planner_disc_paths_pass_the_exact_check(name):
    world = random_world(11, res=0.1, density=0.015)
    disc = Disc(0.12)
    planner, rng = navfw.create("planner", name), np.random.default_rng(12)
    q = world.queries(disc)
    solved = 0
    for _ in range(12):
        a, b = (tuple(rng.uniform((0.1, 0.1), (3.1, 2.3))) for _ in range(2))
        plan = planner.plan(world, a, b, footprint=disc)
        if plan.status.value != "solved":
            continue
        solved += 1
        assert navfw.check_path(world, plan.path, disc).valid
        for p, r in zip(plan.path[:-1], plan.path[1:]):
            assert q.motion_free(p[0], p[1], 0.0, r[0], r[1], 0.0)
    assert solved >= 3


def test_the_endpoint_fast_path_agrees_with_the_exact_check_near_obstacles():
    from navfw.defaults import validate_endpoints
    from navfw.grid.planner import native_endpoints
    from navfw.types import Problem

    world = random_world(13, res=0.1, density=0.03)
    disc = Disc(0.12)
    planner, rng = navfw.create("planner", "astar"), np.random.default_rng(14)
    near = fast = 0
    for _ in range(400):
        a, b = (tuple(rng.uniform((0.0, 0.0), (3.2, 2.4))) for _ in range(2))
        problem = Problem(world, Pose(*a), Pose(*b), footprint=disc)
        known = native_endpoints(planner, problem)
        generic = validate_endpoints(problem)
        if known is not None:
            fast += 1
            assert generic is None                    # the fast path only passes free endpoints
            grid = known[5]
            assert not grid.blocked[known[6][1], known[6][0]] and not grid.blocked[known[7][1], known[7][0]]
        else:
            near += generic is None
    assert fast > 20 and near > 20                 # both paths taken
