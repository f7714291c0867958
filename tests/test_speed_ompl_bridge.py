"""The OMPL bridge on the worlds' fast queries: the same answers as the world's own queries,
the curve motion check on the same poses as before, and time recorded where it went."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.footprint import Disc, Polygon
from navfw.ompl import query as omplquery, spaces
from navfw.ompl.curves import motion_params
from navfw.pose import Pose
from navfw.types import Problem

pytest.importorskip("ompl")

CAR = Polygon.box(0.5, 0.3)


def _query(world, footprint, kind, radius=0.0):
    problem = Problem(world, (1.0, 1.0), (9.0, 7.0), footprint=footprint)
    return omplquery.build_query(problem, None, spaces.SpaceChoice(kind, radius), 0.0)


def test_validity_and_motion_callbacks_answer_as_the_world():
    world = navfw.create("world", "scene", file="examples/scenes/door.toml", inflation=0.05)
    query = _query(world, Disc(0.15), "r2")
    space, rng = query.si.getStateSpace(), np.random.default_rng(0)
    for _ in range(400):
        a, b = spaces.alloc_state(space), spaces.alloc_state(space)   # never a stale wrapper
        a[0], a[1] = rng.uniform(0, 10), rng.uniform(0, 8)
        b[0], b[1] = a[0] + rng.uniform(-2, 2), a[1] + rng.uniform(-2, 2)
        pa, pb = Pose(a[0], a[1]), Pose(b[0], b[1])
        assert query.si.isValid(a) == (world.collision(pa, Disc(0.15)) is None)
        if query.si.isValid(a) and world.bounds.contains(b[0], b[1]):
            assert query.si.checkMotion(a, b) == world.motion_free(pa, pb, Disc(0.15))


def _old_curve_check(validator, si, space, read, a, b):
    """The curve motion check as it was: si.isValid at every motion_params pose."""
    work = space.allocState()
    if not si.isValid(b):
        return False
    for t in motion_params(space, read, a, b, validator.step, validator.turning_radius, work,
                           validator.curve_radius)[1:-1]:
        space.interpolate(a, b, t, work)
        if not si.isValid(work):
            return False
    return True


def test_reeds_shepp_motion_check_tests_the_same_poses_as_before():
    world = navfw.create("world", "scene", file="examples/scenes/door.toml")
    query = _query(world, CAR, "reeds-shepp", 0.6)
    validator = query.keep[0]
    si, space = query.si, query.si.getStateSpace()
    read = spaces.reader(query.choice, space)
    rng, answers = np.random.default_rng(1), set()
    for _ in range(60):
        a, b = spaces.alloc_state(space), spaces.alloc_state(space)
        spaces.write_state(space, a, rng.uniform(0.5, 9.5), rng.uniform(0.5, 7.5), rng.uniform(-3, 3))
        spaces.write_state(space, b, rng.uniform(0.5, 9.5), rng.uniform(0.5, 7.5), rng.uniform(-3, 3))
        if not si.isValid(a):
            continue
        new = validator.checkMotion(a, b)
        assert new == _old_curve_check(validator, si, space, read, a, b)
        answers.add(new)
    assert answers == {True, False}


def test_every_ompl_plan_records_where_its_time_went():
    case = navfw.create("world", "hw0").cases["fine-a"]
    plan = navfw.create("planner", "rrtstar", iterations=300, time_limit=60).plan(
        navfw.create("world", "hw0"), case.start, case.goal, seed=1)
    s = plan.stats
    assert s.collision_checks > 0 and s.motion_checks > 0
    assert 0.0 < s.collision_time_s <= s.time_s
    world = navfw.create("world", "scene", file="examples/scenes/door.toml")
    plan = navfw.create("planner", "rrtconnect", space="se2", time_limit=60, iterations=20000).plan(
        world, Pose(1.0, 1.0, 0.0), Pose(9.0, 7.0, math.pi / 2), footprint=CAR, seed=2)
    assert plan.solved and 0.0 < plan.stats.collision_time_s <= plan.stats.time_s
    assert world.trajectory_collision(plan.path, CAR) is None
