"""Kinematic path metrics (navfw.bench.kinematics) against paths with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navfw.bench import kinematics as k


def arc(radius: float, sweep: float, n: int = 50) -> np.ndarray:
    """Poses along a left-turning circular arc of `radius` from the origin heading +x."""
    s = np.linspace(0.0, sweep, n)
    x, y = radius * np.sin(s), radius * (1.0 - np.cos(s))
    return np.column_stack([x, y, np.array([k.wrap(t) for t in s])])


def test_an_arc_has_the_curvature_of_its_circle():
    for radius in (0.3, 1.0, 4.0):
        path = arc(radius, 1.5)
        assert k.max_curvature(path) == pytest.approx(1.0 / radius, rel=1e-9)
        assert k.respects_turning_radius(path, radius)
        assert not k.respects_turning_radius(path, radius * 1.01)
        assert k.direction_changes(path) == 0


def test_straight_line_has_zero_curvature_and_any_radius_is_respected():
    path = np.column_stack([np.linspace(0, 5, 11), np.zeros(11), np.full(11, 0.0)])
    assert k.max_curvature(path) == 0.0
    assert k.respects_turning_radius(path, 100.0)


def test_sideways_motion_and_turning_on_the_spot_are_not_arcs():
    sideways = np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]])    # facing +x, moving +y
    assert k.max_curvature(sideways) == math.inf
    on_the_spot = np.array([[1.0, 1.0, 0.0], [1.0, 1.0, 1.0]])
    assert k.max_curvature(on_the_spot) == math.inf
    assert not k.respects_turning_radius(on_the_spot, 0.2)
    assert k.respects_turning_radius(on_the_spot, 0.0)      # a unicycle turns on the spot


def test_euler_integrated_robot_steps_count_as_arcs():
    # x += v cos(theta0) dt, theta += w dt: the chord leaves along theta0, not theta0 + dtheta / 2
    poses = [(0.0, 0.0, 0.0)]
    for _ in range(40):
        x, y, t = poses[-1]
        poses.append((x + 0.01 * math.cos(t), y + 0.01 * math.sin(t), t + 0.01 * 2.0))
    kappa = k.max_curvature(np.array(poses))
    assert math.isfinite(kappa) and kappa == pytest.approx(2.0, rel=1e-3)


def test_a_pose_repeated_up_to_rounding_is_no_turn():
    # the thresholds of tests/se2_oracle.py: within 1e-12 m and 1e-9 rad is the same pose
    path = arc(1.0, 0.5)
    noisy = np.insert(path, 10, path[10] + [3e-13, -2e-13, 5e-10], axis=0)
    assert k.max_curvature(noisy) == pytest.approx(1.0, rel=1e-6)
    spin = np.insert(path, 10, path[10] + [3e-13, -2e-13, 1e-6], axis=0)
    assert k.max_curvature(spin) == math.inf


def test_rows_either_side_of_a_cusp_are_not_merged_into_one_step():
    # forwards along an arc of curvature 1, then reversing along one of curvature -1: the
    # heading keeps turning the same way; rows 4e-7 m either side of the cusp, no cusp row
    fwd = arc(1.0, 0.5)
    x, y, t = fwd[-1]

    def reversed_right(s: float) -> list[float]:       # s metres back from the cusp, curvature -1
        return [x - math.sin(t + s) + math.sin(t), y + math.cos(t + s) - math.cos(t), t + s]

    back = np.array([reversed_right(s) for s in np.linspace(0.0, 0.5, 26)])
    assert k.max_curvature(np.vstack([fwd, back[1:]])) == pytest.approx(1.0, rel=1e-6)
    before = arc(1.0, 0.5 - 4e-7)[-1]
    straddled = np.vstack([fwd[:-1], before, reversed_right(4e-7), back[1:]])
    assert k.max_curvature(straddled) > 1.5          # the old merging measured this as <= 1


def test_reversing_counts_direction_changes():
    forward = arc(1.0, 1.0)
    backward = forward[::-1]          # the same poses in reverse order: backing along the arc
    path = np.vstack([forward, backward[1:], forward[1:]])
    assert k.direction_changes(path) == 2
    assert k.max_curvature(path) == pytest.approx(1.0, rel=1e-9)


def test_headings_wrap_across_pi_without_a_false_turn():
    path = np.array([[0.0, 0.0, math.pi - 0.01], [-1.0, 0.0, -math.pi + 0.01]])
    # 0.02 rad over a chord of 1 m: curvature 2 sin(0.01) / 1
    assert k.max_curvature(path) == pytest.approx(2 * math.sin(0.01), rel=1e-9)


def test_a_polyline_corner_is_a_kink_and_its_discrete_turning_rate_is_finite():
    corner = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    assert k.max_curvature(corner) == math.inf
    assert not k.respects_turning_radius(corner, 0.1) and k.respects_turning_radius(corner, 0.0)
    assert k.discrete_curvatures(corner) == pytest.approx([math.pi / 2])    # 2 (pi/2) / (1 + 1)
    assert k.direction_changes(corner) == 0
    assert not k.is_se2(corner) and k.is_se2(arc(1.0, 1.0))
    straight = np.array([[0.0, 0.0], [1.0, 1.0], [1.0, 1.0], [3.0, 3.0]])  # a repeated point too
    assert k.max_curvature(straight) == 0.0
    # a densely sampled circle's discrete turning rate converges to its curvature
    dense = arc(2.0, 3.0, n=2000)[:, :2]
    assert np.max(k.discrete_curvatures(dense)) == pytest.approx(0.5, rel=1e-3)


def test_heading_error_wraps_and_free_headings_have_none():
    assert k.heading_error(3.1, -3.1) == pytest.approx(2 * math.pi - 6.2)
    assert k.heading_error(0.5, 0.25) == pytest.approx(0.25)
    assert k.heading_error(1.0, None) is None


def test_tracking_errors_use_the_points_of_an_se2_path():
    path = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]])
    traj = np.array([[0.0, 0.0, 0.1, 0.0], [1.0, 1.0, -0.3, 0.0], [2.0, 2.0, 0.0, 0.0]])
    found = k.tracking_errors(traj, [path])
    assert found == {"mean": pytest.approx(0.4 / 3), "max": pytest.approx(0.3)}
    assert k.tracking_errors(np.empty((0, 4)), [path]) is None


def test_path_metrics_of_a_record():
    fields = k.path_metrics(arc(0.5, 1.0), 0.5)
    assert fields["respects_turning_radius"] and fields["se2_path"]
    assert fields["max_curvature"] == pytest.approx(2.0)
    unbounded = k.path_metrics(np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]), 0.3)
    assert unbounded["max_curvature"] is None and unbounded["respects_turning_radius"] is False
    assert k.path_metrics([], 0.3)["max_curvature"] is None
    with pytest.raises(ValueError):
        k.as_path(np.zeros((3, 4)))
