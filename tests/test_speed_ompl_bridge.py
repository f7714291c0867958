"""The OMPL bridge on the worlds' fast queries: the same answers as the world's own queries,
and time recorded where it went (the curve motion check: tests/test_ompl_curve_check.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.footprint import Disc, Polygon
from navfw.ompl import query as omplquery, spaces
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
