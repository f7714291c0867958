"""SE(2) grid planners on polygon scenes: the world's exact pose test where a footprint mask
refuses a pose (a passage the masks' slack closes is passed, and the path is valid for the
true footprint), and swept masks that cover every cell the primitives' sub-step tests read."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import navfw
from navfw.footprint import parse_footprint
from navfw.se2 import kernel
from navfw.se2.curves import advance
from navfw.types import Problem
from navfw.validity import check_path

CAR = parse_footprint("polygon:0.5,-0.25;0.5,0.25;-0.5,0.25;-0.5,-0.25")
#: The car with a 0.7 x 0.25 m bite out of its front left: an L as wide as the car (non-convex,
#: checked as its convex pieces), which passes the gap where the car does.
L_CAR = parse_footprint("polygon:0.5,-0.25;0.5,0.0;-0.2,0.0;-0.2,0.25;-0.5,0.25;-0.5,-0.25")
#: A wall across a 6 x 4 m room with a gap 0.74 m wide for the 0.5 m wide car: 0.12 m to spare
#: on each side, less than the masks' slack (cell, heading bin, sub-step) at 0.1 m cells.
GAP_SCENE = """
name = "gap"
bounds = [0.0, 6.0, 0.0, 4.0]
resolution = 0.1
[[obstacle]]
shape = "box"; center = [3.0, 0.815]; size = [0.2, 1.63]; name = "wall south"
[[obstacle]]
shape = "box"; center = [3.0, 3.185]; size = [0.2, 1.63]; name = "wall north"
"""


@pytest.fixture(scope="module")
def gap_world(tmp_path_factory):
    path = tmp_path_factory.mktemp("gap") / "gap.toml"
    path.write_text(GAP_SCENE)
    return navfw.create("world", "scene", file=str(path))


@pytest.mark.parametrize("name", ["hybrid-astar", "lattice"])
@pytest.mark.parametrize("footprint", [CAR, L_CAR], ids=["car", "L"])
def test_a_passage_the_masks_close_is_passed_with_the_worlds_exact_test(gap_world, name,
                                                                       footprint):
    """Convex and non-convex (every piece tested in the exact test) alike."""
    planner = navfw.create("planner", name, turning_radius=1.0, space="dubins", time_limit=5.0)
    start, goal = (1.0, 2.0, 0.0), (5.0, 2.0, 0.0)
    problem = Problem(gap_world, start, goal, footprint=footprint)
    res = planner.resolution(problem, 1.0)
    fine = len(planner.primitives(1.0, res, False).key_of_fine)
    model = planner.collision_model(problem, res, fine)
    assert model.exact_margin > 0.0
    through = (3.0, 2.0, 0.0)      # in the gap: the world calls it free, the masks do not
    assert gap_world.collision(navfw.Pose(*through), footprint) is None
    args = model.pose_args
    assert not kernel.pose_free(*through, *args[:11]), "the premise: the mask refuses it"
    assert kernel.checked_pose_free(*through, *args)
    plan = planner.plan(gap_world, start, goal, footprint=footprint)
    assert plan.solved, plan.message
    assert check_path(gap_world, plan.path, footprint).valid
    assert np.all(np.abs(plan.path[:, 1] - 2.0) < 0.12 + 1e-9)     # straight through the gap
    # without the exact test (the masks alone) there is no way through
    key = next(k for k, v in planner.world_cache(gap_world).items() if v is model)
    planner.world_cache(gap_world)[key] = dataclasses.replace(model, exact_margin=-1.0)
    try:
        assert planner.plan(gap_world, start, goal, footprint=footprint).status.value == "no_path"
    finally:
        planner.world_cache(gap_world)[key] = model


def test_the_exact_test_of_an_l_is_its_pieces_not_its_hull(gap_world):
    """The wall's end inside the L's bite, 0.1-0.12 m from the L: the exact test passes the
    pose (the masks' slack refuses it), while the L's hull, tested the same way, overlaps."""
    from navfw.footprint import Polygon

    hull = Polygon.box(1.0, 0.5)
    pose = (3.0, 2.25, 0.0)
    assert gap_world.collision(navfw.Pose(*pose), L_CAR) is None
    assert gap_world.collision(navfw.Pose(*pose), hull) is not None
    for footprint, free in ((L_CAR, True), (hull, False)):
        planner = navfw.create("planner", "hybrid-astar", turning_radius=1.0)
        problem = Problem(gap_world, (1.0, 2.0, 0.0), (5.0, 2.0, 0.0), footprint=footprint)
        model = planner.collision_model(problem, 0.1, 72)
        assert model.exact_margin > 0.0
        assert not kernel.pose_free(*pose, *model.pose_args[:11])
        assert kernel.checked_pose_free(*pose, *model.pose_args) is free


def test_the_exact_test_keeps_its_margin_from_the_obstacles(gap_world):
    planner = navfw.create("planner", "hybrid-astar", turning_radius=1.0)
    problem = Problem(gap_world, (1.0, 2.0, 0.0), (5.0, 2.0, 0.0), footprint=CAR)
    model = planner.collision_model(problem, 0.1, 72)
    args = model.pose_args
    # the car's side 0.12 m from the wall end passes; 0.01 m (inside the slack margin) does not
    assert kernel.checked_pose_free(3.0, 2.0, 0.0, *args)
    assert model.exact_margin > 0.01
    assert not kernel.checked_pose_free(3.0, 2.11, 0.0, *args)
    assert gap_world.collision(navfw.Pose(3.0, 2.11, 0.0), CAR) is None


@pytest.mark.parametrize("name", ["hybrid-astar", "lattice"])
def test_swept_masks_hold_every_cell_a_sub_step_test_reads(gap_world, name):
    planner = navfw.create("planner", name, turning_radius=1.0)
    problem = Problem(gap_world, (1.0, 2.0, 0.0), (5.0, 2.0, 0.0), footprint=CAR)
    res = planner.resolution(problem, 1.0)
    prims = planner.primitives(1.0, res, True)
    model = planner.collision_model(problem, res, len(prims.key_of_fine))
    headings, runs, starts, far = model.swept_for(prims, 1.0)
    rng = np.random.default_rng(3)
    masks = {}
    for b in range(len(model.mask_start) - 1):
        masks[b] = {(dx, dy) for dy, x0, x1 in model.runs[model.mask_start[b]:model.mask_start[b + 1]]
                    for dx in range(x0, x1 + 1)}
    tol = kernel.SWEPT_HEADING_TOLERANCE
    for p in rng.choice(len(prims.steer), 12, replace=False):
        swept = {(dx, dy) for dy, x0, x1 in runs[starts[p]:starts[p + 1]] for dx in range(x0, x1 + 1)}
        assert max(max(abs(dx), abs(dy)) for dx, dy in swept) == far[p]
        # the node anywhere in its cell, its heading nominal or off by up to the tolerance
        offs = [0.0, tol, -tol, *rng.uniform(-tol, tol, 3)]
        for (fx, fy), off in zip(rng.uniform(0.0, 1.0, (6, 2)), offs):
            x, y, th = fx * res, fy * res, float(headings[p]) + off
            for k in range(prims.steer.shape[1]):
                seg = float(prims.lengths[p, k])
                if seg == 0.0:
                    continue
                n = max(1, int(math.ceil(abs(seg) / model.step)))
                for j in range(1, n + 1):
                    px, py, pt = advance(x, y, th, int(prims.steer[p, k]), seg * j / n, 1.0)
                    cell = (math.floor(px / res), math.floor(py / res))
                    b = model.mask_of_fine[int(math.floor(pt / (2 * math.pi) * model.fine + 0.5))
                                           % model.fine]
                    assert {(cell[0] + dx, cell[1] + dy) for dx, dy in masks[b]} <= swept
                x, y, th = advance(x, y, th, int(prims.steer[p, k]), seg, 1.0)


def test_swept_masks_change_no_search_result(gap_world):
    """They only skip sub-step tests that would pass: the same expansions and path without them."""
    planner = navfw.create("planner", "lattice", turning_radius=1.0, time_limit=5.0)
    start, goal = (0.8, 1.0, 0.0), (5.0, 3.0, math.pi / 2)
    with_swept = planner.plan(gap_world, start, goal, footprint=CAR)
    problem = Problem(gap_world, start, goal, footprint=CAR)
    res = planner.resolution(problem, 1.0)
    prims = planner.primitives(1.0, res, True)
    model = planner.collision_model(problem, res, len(prims.key_of_fine))
    saved = dict(model.swept)
    for key, (headings, runs, starts, far) in saved.items():
        model.swept[key] = (headings, runs[:0], np.zeros_like(starts), far)
    try:
        without = planner.plan(gap_world, start, goal, footprint=CAR)
    finally:
        model.swept.update(saved)
    assert with_swept.solved and without.solved
    assert with_swept.stats.expanded == without.stats.expanded
    assert np.array_equal(with_swept.path, without.path)


def test_a_swept_mask_applies_to_a_node_a_few_microradians_off_its_heading(gap_world):
    """A start typed as 1.5708 (pi/2 - 3.7e-6) puts every lattice node that far off its
    heading; before, no swept mask applied to any node then (each sub-step was tested)."""
    planner = navfw.create("planner", "lattice", turning_radius=1.0)
    problem = Problem(gap_world, (1.0, 2.0, 0.0), (5.0, 2.0, 0.0), footprint=CAR)
    res = planner.resolution(problem, 1.0)
    prims = planner.primitives(1.0, res, True)
    model = planner.collision_model(problem, res, len(prims.key_of_fine))
    headings, runs, starts, far = model.swept_for(prims, 1.0)
    p = int(np.flatnonzero(np.isclose(headings, math.pi / 2))[0])
    args = (p, headings, runs, starts, far, model.blocked, model.rowsum, model.clear,
            model.xmin, model.ymin, model.resolution)
    x, y = 1.05, 0.95                 # open floor, primitives from here stay clear of the walls
    swept_free = getattr(kernel._swept_free, "py_func", kernel._swept_free)   # no compile
    for th, applies in ((math.pi / 2, True), (1.5708, True), (1.5708 + 2.5e-3, False)):
        assert swept_free(x, y, th, *args) is applies, th
