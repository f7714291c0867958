"""Control planners check the motion of every propagation step, not only the state it ends in:
no returned path cuts an obstacle between two free states (issue 19 item 1)."""

from __future__ import annotations

import pytest

pytest.importorskip("ompl")

import navfw  # noqa: E402
from navfw.interfaces import POINT  # noqa: E402
from navfw.pose import Pose  # noqa: E402
from navfw.grid.occupancy import Bounds  # noqa: E402
from navfw.types import Contact  # noqa: E402
from navfw.worlds.hw0 import Hw0World  # noqa: E402

WALL_X, WALL_WIDTH = 5.0, 0.004


class _ThinWall(navfw.World):
    """10 x 10 m with a 4 mm wall across x = 5 for y in [1, 9]: a robot step (2.5-5 cm) can land
    on either side of it, so only a motion check sees the wall. Both queries are exact."""

    @property
    def bounds(self) -> Bounds:
        return Bounds(0.0, 10.0, 0.0, 10.0)

    def collision(self, pose, footprint=POINT):
        x, y = pose[0], pose[1]
        if not (0 <= x <= 10 and 0 <= y <= 10):
            return "outside the bounds"
        if abs(x - WALL_X) <= WALL_WIDTH / 2 and 1.0 <= y <= 9.0:
            return "the thin wall"
        return None

    def motion_contact(self, a, b, footprint=POINT):
        if self.collision(a) is not None:
            return Contact(0.0, str(self.collision(a)))
        lo, hi = WALL_X - WALL_WIDTH / 2, WALL_X + WALL_WIDTH / 2
        ax, bx = a[0], b[0]
        if ax == bx:
            return self.collision(b) and Contact(1.0, str(self.collision(b)))
        for edge in (lo, hi):                       # where the segment meets the wall's faces
            t = (edge - ax) / (bx - ax)
            if 0.0 <= t <= 1.0 and 1.0 <= a[1] + t * (b[1] - a[1]) <= 9.0:
                return Contact(t, "the thin wall")
        hit = self.collision(b)
        return Contact(1.0, hit) if hit else None


def contacts(world, rows, footprint=POINT):
    """Every consecutive pair of path rows whose straight motion the world says collides."""
    return [i for i in range(1, len(rows))
            if world.motion_contact(Pose(*rows[i - 1]), Pose(*rows[i]), footprint) is not None]


@pytest.mark.parametrize("name, budget", [
    ("control-rrt", {"iterations": 4000}), ("control-kpiece1", {"iterations": 4000}),
    ("control-est", {"iterations": 4000}), ("control-sst", {"iterations": 4000})])
def test_no_step_crosses_a_wall_thinner_than_a_step(name, budget):
    world = _ThinWall()
    planner = navfw.create("planner", name, robot="unicycle", v_max=1.0, time_limit=600,
                           goal_tolerance=0.3, **budget)
    plan = planner.plan(world, Pose(3.0, 5.0, 0.0), (7.0, 5.0), seed=2)
    assert plan.path is not None and len(plan.path) > 1, plan.message
    assert contacts(world, plan.path) == []
    assert plan.stats.motion_checks > 0
    if plan.solved:      # it went round the wall: y beyond its ends somewhere
        assert max(abs(plan.path[:, 1] - 5.0)) >= 4.0


def test_the_hw0_reproduction_no_longer_clips_a_landmark():
    # Issue 19: this plan passed 0.7 mm into a landmark between two free states (row 267).
    case = Hw0World.cases["fine-c"]
    world = navfw.create("world", "hw0", **case.world_params)
    plan = navfw.create("planner", "control-rrt", robot="unicycle", iterations=1500,
                        time_limit=300).plan(world, case.start, case.goal, seed=3)
    assert plan.solved, plan.message
    assert contacts(world, plan.path) == []
