"""Reeds-Shepp plans with cusps: their rows lie on one arc or line per step, so the bench's
curvature measure (navfw.bench.kinematics) and the independent checker (tests/se2_oracle.py)
agree that they respect the turning radius; paths that do not are still flagged by both."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.bench import kinematics
from navfw.footprint import Disc
from navfw.pose import Pose
from navfw.types import Problem
from tests.se2_oracle import check_se2_path

pytest.importorskip("ompl")

R_MIN = 0.29


def _arc(x, y, theta, signed_length, curvature, n):
    """n + 1 exact poses along an arc (or line) of signed length (negative: reversing)."""
    rows = []
    for s in np.linspace(0.0, signed_length, n + 1):
        t = theta + curvature * s
        if curvature == 0.0:
            rows.append((x + s * math.cos(theta), y + s * math.sin(theta), t))
        else:
            rows.append((x + (math.sin(t) - math.sin(theta)) / curvature,
                         y - (math.cos(t) - math.cos(theta)) / curvature, t))
    return np.array(rows)


def test_a_row_either_side_of_a_cusp_is_no_car_step_and_the_cusp_row_is():
    # forwards-left, then reversing-right (the heading keeps turning the same way)
    k = 1.0 / R_MIN
    fwd = _arc(0.0, 0.0, 0.0, 0.2, k, 10)
    back = _arc(*fwd[-1], -0.2, -k, 10)
    with_cusp = np.vstack([fwd, back[1:]])
    assert kinematics.max_curvature(with_cusp) <= k + 1e-6
    assert kinematics.direction_changes(with_cusp) == 1
    # what the old readout returned: the cusp itself replaced by rows 1e-6 m either side of it
    before = _arc(0.0, 0.0, 0.0, 0.2 - 1e-6, k, 1)[-1]
    after = _arc(*fwd[-1], -1e-6, -k, 1)[-1]
    straddling = np.vstack([fwd[:-1], before, after, back[1:]])
    assert kinematics.max_curvature(straddling) > k + 1e-6


def test_an_infeasible_arc_is_flagged_by_the_measure_and_the_checker():
    tight = _arc(0.0, 0.0, 0.0, 0.3, 2.0 / R_MIN, 12)            # radius r_min / 2
    assert not kinematics.respects_turning_radius(tight, R_MIN)
    world = navfw.create("world", "hw0", cell_size=1.0, inflation=0.0)
    shifted = tight + (4.5, 3.5, 0.0)
    assert any("curvature" in m for m in check_se2_path(world, shifted, Disc(0.0), R_MIN))


@pytest.mark.parametrize("planner, seed", [("bitstar", 0), ("bitstar", 2), ("rrtconnect", 1)])
def test_reeds_shepp_plans_with_cusps_respect_the_turning_radius(planner, seed):
    # hw0 coarse-b of examples/kinematic.toml: leave facing down, arrive facing down 5 m lower
    world = navfw.create("world", "hw0", cell_size=1.0, inflation=0.0)
    start, goal = Pose(4.5, 3.5, -math.pi / 2), Pose(4.5, -1.5, -math.pi / 2)
    plan = navfw.create("planner", planner, space="reeds-shepp", turning_radius=R_MIN,
                        iterations=2000, time_limit=30.0)
    result = plan.plan_problem(Problem(world, start, goal, seed=seed, footprint=Disc(0.0)))
    assert result.solved, result.message
    path = np.asarray(result.path)
    assert kinematics.max_curvature(path) <= 1.0 / R_MIN + 1e-6
    assert kinematics.respects_turning_radius(path, R_MIN)
    assert check_se2_path(world, path, Disc(0.0), R_MIN, start=(*start, start.theta)) == []
    steps = np.hypot(*np.diff(path[:, :2], axis=0).T)
    assert steps.min() > 1e-8, "no bisection debris: rows closer than 1e-8 m"
    if planner == "bitstar" and seed == 0:
        assert kinematics.direction_changes(path) >= 1    # the case that showed the bug has cusps
