"""The lattice brings an off-lattice start heading onto its 16 headings (navfw.se2.lattice.
onto_lattice), so that its primitives' swept masks apply to every node after the first arc."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.footprint import parse_footprint
from navfw.se2.curves import advance
from navfw.se2.lattice import HEADINGS, onto_lattice
from navfw.validity import check_path

CAR = parse_footprint("polygon:0.5,-0.25;0.5,0.25;-0.5,0.25;-0.5,-0.25")
ROOM = """
name = "room"
bounds = [0.0, 6.0, 0.0, 4.0]
resolution = 0.1
[[obstacle]]
shape = "box"; center = [3.0, 0.6]; size = [0.4, 1.2]; name = "post"
"""


def _lattice_offset(theta: float) -> float:
    return float(np.min(np.abs((HEADINGS - theta + math.pi) % (2 * math.pi) - math.pi)))


def _direction(theta: float) -> tuple[float, float]:
    return round(math.cos(theta), 9), round(math.sin(theta), 9)


@pytest.mark.parametrize("theta", [0.3, -2.0, 3.1, 1.2])
@pytest.mark.parametrize("reverse", [False, True])
def test_arcs_end_on_the_lattice_headings_either_side(theta, reverse):
    arcs = onto_lattice((1.0, 2.0, theta), 1.5, 0.05, reverse, lambda steer, length: True, 1e-3)
    assert len(arcs) == (4 if reverse else 2)
    ends = set()
    for steer, length, end, poses in arcs:
        assert _lattice_offset(end[2]) < 1e-12
        assert abs(abs(end[2] - theta) - abs(length) / 1.5) < 1e-12   # a full-lock arc
        assert np.allclose(advance(1.0, 2.0, theta, steer, length, 1.5), end)
        assert np.allclose(poses[0], (1.0, 2.0, theta)) and np.allclose(poses[-1], end)
        steps = np.hypot(*np.diff(poses[:, :2], axis=0).T)
        assert steps.max() <= 0.05 + 1e-12
        ends.add(_direction(end[2]))
    turns = [math.remainder(h - theta, 2 * math.pi) for h in HEADINGS]
    below = theta + max(d for d in turns if d < 0)
    above = theta + min(d for d in turns if d > 0)
    assert ends == {_direction(below), _direction(above)}


def test_no_arc_on_the_lattice_or_where_the_grid_refuses_every_sub_step():
    on = (1.0, 2.0, HEADINGS[3] + 1e-4)
    assert onto_lattice(on, 1.5, 0.05, True, lambda *p: True, 1e-3) == []
    assert onto_lattice((1.0, 2.0, 0.3), 1.5, 0.05, True, lambda *p: False, 1e-3) == []
    # a check that refuses the forward arcs leaves the reverse ones
    arcs = onto_lattice((1.0, 2.0, 0.3), 1.5, 0.05, True, lambda steer, length: length < 0, 1e-3)
    assert arcs and all(length < 0 for _, length, _, _ in arcs)


@pytest.fixture(scope="module")
def room(tmp_path_factory):
    path = tmp_path_factory.mktemp("room") / "room.toml"
    path.write_text(ROOM)
    return navfw.create("world", "scene", file=str(path))


def test_a_plan_from_an_off_lattice_start_drives_onto_the_lattice(room):
    """The path still starts exactly at the start and is free under the world's check; the
    search's poses after the first arc are at lattice headings (without the arcs none is: every
    node keeps the start's offset), and the shortcut pass may replace the arc itself."""
    start, goal = (1.0, 1.2, 0.3), (5.0, 2.5, 0.2)
    plans = {}
    for onto in (True, False):
        for shortcut in (True, False):
            planner = navfw.create("planner", "lattice", turning_radius=1.0, time_limit=5.0,
                                   onto_lattice=onto, shortcut=shortcut)
            plan = planner.plan(room, start, goal, footprint=CAR, seed=0)
            assert plan.solved, plan.message
            assert np.allclose(plan.path[0], start, atol=1e-12)
            assert np.allclose(plan.path[-1], goal, atol=1e-9)
            assert check_path(room, plan.path, CAR).valid
            plans[onto, shortcut] = plan
    on = [_lattice_offset(t) < 1e-9 for t in plans[True, False].path[:, 2]]
    assert sum(on) >= 2        # the arc's end and the search node(s) after it
    assert not any(_lattice_offset(t) < 1e-9 for t in plans[False, False].path[:, 2])
    # the shortcut pass cut from the start itself: the arc onto the lattice is not kept
    assert plans[True, True].length < plans[True, False].length
    arc_ends = [end for _, _, end, _ in onto_lattice(start, 1.0, 0.05, True, lambda *p: True, 1e-3)]
    kept = [np.min(np.abs(plans[onto, True].path - end).max(axis=1)) < 1e-9
            for onto in (True, False) for end in arc_ends]
    assert kept and not any(kept)
    assert any(np.min(np.abs(plans[True, False].path - end).max(axis=1)) < 1e-9 for end in arc_ends)
