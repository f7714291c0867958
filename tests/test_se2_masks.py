"""SE(2) grid planners' collision model on polygon scenes: row-run masks tested by prefix sums
and the clearance shortcut agree with the cell-by-cell mask test; grids and masks are cached
on the world, so a new planner on the same world and footprint reuses them."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import navfw
from navfw.footprint import parse_footprint
from navfw.se2 import kernel
from navfw.se2.cells import polygon_masks, row_runs
from navfw.types import Problem

ROOT = Path(__file__).resolve().parent.parent
PARKING = str(ROOT / "examples" / "scenes" / "parking.toml")
CAR = parse_footprint("polygon:0.15,-0.06;0.15,0.06;0.12,0.08;-0.15,0.08;-0.15,-0.08;0.12,-0.08")


def _cellwise(x, y, th, blocked, xmin, ymin, res, offsets, starts, mask_of_fine, fine):
    """The reference: every mask cell looked up (outside the grid = blocked)."""
    ny, nx = blocked.shape
    ix, iy = int(math.floor((x - xmin) / res)), int(math.floor((y - ymin) / res))
    if not (0 <= ix < nx and 0 <= iy < ny):
        return False
    b = int(math.floor(th / (2 * math.pi) * fine + 0.5)) % fine
    m = mask_of_fine[b]
    for dx, dy in offsets[starts[m]:starts[m + 1]]:
        cx, cy = ix + dx, iy + dy
        if not (0 <= cx < nx and 0 <= cy < ny) or blocked[cy, cx]:
            return False
    return True


def test_row_runs_cover_exactly_the_mask_cells():
    offsets, starts = polygon_masks(CAR, 0.05, 72, 0.0125, 0.05)
    runs, run_starts = row_runs(offsets, starts)
    for b in range(72):
        cells = {tuple(c) for c in offsets[starts[b]:starts[b + 1]]}
        covered = {(dx, dy) for dy, x0, x1 in runs[run_starts[b]:run_starts[b + 1]]
                   for dx in range(x0, x1 + 1)}
        assert covered == cells
    # a non-convex mask (a U) splits a row into two runs
    u = np.array([[0, 0], [1, 0], [2, 0], [0, 1], [2, 1]])
    r, s = row_runs(u, np.array([0, 5]))
    assert sorted(map(tuple, r.tolist())) == [(0, 0, 2), (1, 0, 0), (1, 2, 2)]


def test_pose_free_with_runs_and_clearance_equals_the_cellwise_mask_test():
    world = navfw.create("world", "scene", file=PARKING)
    planner = navfw.create("planner", "hybrid-astar", turning_radius=0.3)
    problem = Problem(world, (0.3, 1.05, 0.0), (3.0, 1.0, 0.0), footprint=CAR)
    res = planner.resolution(problem, 0.3)
    fine = len(planner.primitives(0.3, res, True).key_of_fine)
    model = planner.collision_model(problem, res, fine)
    offsets, starts = polygon_masks(CAR, res, planner.mask_bins, res / 4.0,
                                    res / 2.0 / 0.3 / 2.0 + (0.0 if fine == planner.mask_bins
                                                             else math.pi / fine))
    rng = np.random.default_rng(4)
    b = world.bounds
    agree = free = 0
    for x, y, th in zip(rng.uniform(b.xmin - 0.1, b.xmax + 0.1, 4000),
                        rng.uniform(b.ymin - 0.1, b.ymax + 0.1, 4000), rng.uniform(-math.pi, math.pi, 4000)):
        fast = kernel.pose_free(x, y, th, model.blocked, model.rowsum, model.clear, model.far,
                                model.xmin, model.ymin, model.resolution, model.runs,
                                model.mask_start, model.mask_of_fine, model.fine)
        slow = _cellwise(x, y, th, model.blocked, model.xmin, model.ymin, model.resolution,
                         offsets, starts, model.mask_of_fine, model.fine)
        agree += fast == slow
        free += slow
    assert agree == 4000 and 500 < free < 3500     # both outcomes well represented


def test_a_new_planner_on_the_same_world_reuses_the_cached_model():
    world = navfw.create("world", "scene", file=PARKING)
    problem = Problem(world, (0.3, 1.05, 0.0), (3.0, 1.0, 0.0), footprint=CAR)
    first = navfw.create("planner", "hybrid-astar", turning_radius=0.3)
    first.warm_up_problem(problem)
    second = navfw.create("planner", "hybrid-astar", turning_radius=0.3)
    res = second.resolution(problem, 0.3)
    fine = len(second.primitives(0.3, res, True).key_of_fine)
    assert second.collision_model(problem, res, fine) is first.collision_model(problem, res, fine)
    # another turning radius changes the masks' heading slack: its own model
    other = navfw.create("planner", "hybrid-astar", turning_radius=0.6)
    assert other.collision_model(problem, res, fine) is not first.collision_model(problem, res, fine)


def test_starts_and_goals_clear_of_the_check_margin_are_never_refused():
    """Poses whose true footprint clearance (exact polygon gap) is 0.06-0.3 m, above the 0.05 m
    grid's check margin: hybrid-astar and the lattice plan from and to them (no invalid_*)."""
    from navfw.pose import Pose
    from navfw.scene.contact import bounds_gap, footprint_gap
    from navfw.types import PlanStatus

    world = navfw.create("world", "scene", file=PARKING)
    shapes, b = world.scene.obstacles, world.bounds
    rng = np.random.default_rng(7)
    poses = []
    while len(poses) < 8:
        x, y, th = rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax), rng.uniform(-math.pi, math.pi)
        v = CAR.at(x, y, th)
        if 0.06 < min([footprint_gap(v, s) for s in shapes] + [bounds_gap(v, b)]) < 0.3:
            poses.append(Pose(x, y, th))
    lane = Pose(2.0, 1.05, 0.0)
    for name in ("hybrid-astar", "lattice"):
        planner = navfw.create("planner", name, turning_radius=0.3, time_limit=2.0)
        for pose in poses:
            for start, goal in ((pose, lane), (lane, pose)):
                status = planner.plan(world, start, goal, footprint=CAR).status
                assert status not in (PlanStatus.INVALID_START, PlanStatus.INVALID_GOAL), (name, pose)
