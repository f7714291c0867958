"""A forward-only car at its goal: re-approach loops (navfw.tracking.loop / reapproach).

A car that cannot reverse and arrives beside the goal drives a loop (a Dubins turn-around
checked against the world, then a straight run-in) and reaches it; where walls leave no room for
any loop it stops and the run says so. Also hw0 fine-a, where the plan ends on a minimum-radius
turn and the noisy car used to end 1-4 cm beside the goal."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navfw import registry
from navfw.footprint import Disc
from navfw.grid import Bounds
from navfw.interfaces import Planner, World
from navfw.pose import Pose
from navfw.runner import PluginChoice, RunConfig, build, run_pipeline
from navfw.tracking.loop import approach_headings, find_loop
from navfw.types import Plan, PlanStatus

FOLLOWERS = ("pure-pursuit", "pose-pursuit", "stanley")
GOAL = (2.0, 2.0)


class Room(World):
    """A free 4 x 4 m room."""

    corridor = False

    @property
    def bounds(self) -> Bounds:
        return Bounds(0.0, 4.0, 0.0, 4.0)

    def collision(self, pose, footprint=Disc(0.0)):
        x, y = pose[0], pose[1]
        r = footprint.bounding_radius
        if not (0.0 <= x <= 4.0 and 0.0 <= y <= 4.0):
            return "outside the bounds"
        if self.corridor and abs(y - GOAL[1]) > 0.25 - r:
            return "a corridor wall"
        if self.corridor and x > GOAL[0] + 0.3 - r:
            return "the end wall"
        return None


class Corridor(Room):
    """The room blocked but for a 0.5 m wide corridor along y = 2 ending in a wall 0.3 m past
    the goal: no turn-around at the bicycle's 0.29 m turning radius fits."""

    corridor = True


def fixed(rows: np.ndarray) -> type[Planner]:
    """A planner class that returns `rows` (a plan need not be one a car can drive)."""

    class Fixed(Planner):
        def solve(self, problem):
            return Plan(PlanStatus.SOLVED, rows, float(np.hypot(*np.diff(rows[:, :2], axis=0).T).sum()))

    return Fixed


def beside_the_goal_line(start_x: float = 1.93, offset: float = 0.02) -> np.ndarray:
    """A plan from a car `offset` beside the goal line (heading 0 through GOAL) that joins the
    line 3 cm on and follows it to the goal: the car cannot close that sideways gap."""
    xs = np.arange(start_x + 0.03, GOAL[0] + 1e-9, 0.01)
    rows = [(start_x, GOAL[1] + offset, 0.0)] + [(x, GOAL[1], 0.0) for x in xs]
    return np.array(rows)


BESIDE = beside_the_goal_line()
#: Registered once per process under its class name (a second class of that name is refused).
BESIDE_PLANNER = fixed(BESIDE)


def drive_beside(controller: str, seed: int, corridor: bool = False, **params):
    rows = BESIDE
    p = build(RunConfig(world=Corridor if corridor else Room, planner=BESIDE_PLANNER, robot=PluginChoice("bicycle"),
                        controller=PluginChoice(controller, params), mode="follow", seed=seed,
                        start=tuple(rows[0]), goal=GOAL, stall_time=5.0))
    return p, run_pipeline(p)


@pytest.mark.parametrize("controller", FOLLOWERS)
def test_a_forward_only_car_beside_the_goal_line_loops_round_and_reaches_the_goal(controller):
    p, result = drive_beside(controller, seed=0)
    assert result.status == "reached", result.message
    assert result.goal_error <= 0.005
    reap = p.controller._reapproach
    assert reap.attempts >= 1 and reap.misses[0] > 0.005
    # It went round: the drive left the goal by more than a turning diameter's worth of loop.
    trajectory = np.asarray(result.trajectory)
    assert np.hypot(trajectory[:, 1] - GOAL[0], trajectory[:, 2] - GOAL[1]).max() > 0.5


@pytest.mark.parametrize("controller", FOLLOWERS)
def test_with_loops_off_the_same_car_stalls_beside_the_goal(controller):
    """The reproduction without the manoeuvre (so the test above measures the loop)."""
    _, result = drive_beside(controller, seed=0, loop_attempts=0)
    assert result.status == "stuck"


@pytest.mark.parametrize("controller", FOLLOWERS)
def test_where_walls_leave_no_room_for_a_loop_the_car_stops_and_says_so(controller):
    _, result = drive_beside(controller, seed=0, corridor=True)
    assert result.status == "stuck" and result.collision is None
    message = result.message
    assert "cannot reverse" in message and "re-approach loops tried" in message, message
    assert "is free: the first one tried hits the end wall" in message or \
        "is free: the first one tried hits a corridor wall" in message, message
    assert "Remedies: --set robot.reverse=true" in message, message
    assert len(message) < 600, message


def test_a_loop_is_free_of_the_world_ends_on_the_goal_and_runs_in_straight():
    world = Room()
    free = world.queries(Disc(0.1)).motion_free
    pose = (2.0, 2.02, 0.1)
    found = find_loop(pose, GOAL, [0.0], [0.36], [0.6], free)
    loop = found.loop
    assert loop is not None and found.tried == 1
    rows = loop.rows
    assert rows[0] == pytest.approx(pose) and tuple(rows[-1][:2]) == pytest.approx(GOAL)
    # The last 0.6 m is the straight run-in along heading 0 onto the goal.
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(rows[:, :2], axis=0).T))])
    runin = rows[s >= loop.runin_start - 1e-9]
    assert s[-1] - loop.runin_start == pytest.approx(0.6, abs=1e-6)
    assert np.allclose(runin[:, 1], GOAL[1]) and np.allclose(runin[:, 2], 0.0)
    # Steps are short and curve no tighter than the radius it was planned with.
    steps = np.hypot(*np.diff(rows[:, :2], axis=0).T)
    turns = np.abs(np.remainder(np.diff(rows[:, 2]) + math.pi, 2 * math.pi) - math.pi)
    curvature = 2.0 * np.sin(turns / 2.0) / steps        # exact for poses sampled along arcs
    assert steps.max() <= 0.0201 and curvature.max() <= 1 / 0.36 + 1e-6
    # Independent check: every centimetre of the loop is free for the disc.
    for a, b in zip(rows, rows[1:]):
        for t in np.linspace(0.0, 1.0, 3):
            assert world.collision(Pose(*(a[:2] + t * (b[:2] - a[:2]))), Disc(0.1)) is None


def test_in_a_corridor_every_alternative_is_tried_and_none_fits():
    world = Corridor()
    free = world.queries(Disc(0.0)).motion_free
    headings = approach_headings(0.0, free=True)
    found = find_loop((1.95, 2.02, 0.0), GOAL, headings, [0.36, 0.29], [0.6, 0.9, 1.2], free)
    assert found.loop is None
    # Six Dubins words at most for each of 8 headings x 2 radii x 3 run-ins.
    assert 8 * 2 * 3 <= found.tried <= 8 * 2 * 3 * 6
    a, b = found.blocked_at
    assert world.collision(Pose(*b), Disc(0.0)) is not None or not free(*a, *b)


def test_approach_headings_keep_a_goal_heading_and_fan_out_for_a_free_one():
    assert approach_headings(0.5, free=False) == [0.5]
    fan = approach_headings(0.5, free=True)
    assert fan[0] == pytest.approx(0.5) and len(fan) == 8
    eighths = {round(math.remainder(h - 0.5, 2 * math.pi) / (math.pi / 4)) % 8 for h in fan}
    assert eighths == set(range(8))


def fine_a(controller: str, seed: int, **robot):
    return run_pipeline(build(RunConfig(
        world=PluginChoice("hw0"), case="fine-a", planner=PluginChoice("hybrid-astar"),
        robot=PluginChoice("bicycle", robot), controller=PluginChoice(controller), mode="follow",
        seed=seed)))


@pytest.mark.parametrize("controller", FOLLOWERS)
def test_a_forward_only_car_reaches_the_hw0_fine_a_goal(controller):
    """Issue 21: seed 1 circled the goal (pure-pursuit) or stopped 1.4-3.7 cm beside it."""
    result = fine_a(controller, 1)
    assert result.status == "reached", result.message


@pytest.mark.slow
@pytest.mark.parametrize("controller", FOLLOWERS)
@pytest.mark.parametrize("case", ["fine-a", "fine-b", "fine-c", "coarse-a", "coarse-b", "coarse-c"])
def test_a_forward_only_car_reaches_every_hw0_goal_on_seeds_0_to_7(controller, case):
    for seed in range(8):
        result = run_pipeline(build(RunConfig(
            world=PluginChoice("hw0"), case=case, planner=PluginChoice("hybrid-astar"),
            robot=PluginChoice("bicycle"), controller=PluginChoice(controller), mode="follow",
            seed=seed)))
        assert result.status == "reached", (seed, result.message)


def test_a_miss_is_a_goal_inside_the_turning_circle_by_more_than_the_threshold():
    from navfw.tracking.reapproach import Reapproach
    from navfw.types import DriveSetup, RobotState, Target

    robot = registry.create("robot", "bicycle")            # r_min 0.292 m, forward only
    reap = Reapproach(registry.create("controller", "pose-pursuit").params)
    reap.begin(DriveSetup(Room(), robot, Disc(0.0), Pose(1.0, 1.0), 0.005, 0.005))
    goal = Target((1.0, 1.0), None, True)

    def miss(x, y, theta, stopped=False):
        return reap.miss(RobotState(x, y, theta), goal, stopped)

    assert reap.applies(goal) and reap.can_reverse is False
    assert miss(1.0, 0.988, 0.0) == pytest.approx(0.012)      # abeam, 12 mm to the side
    assert miss(1.0, 1.012, 0.0) == pytest.approx(0.012)      # either side
    assert miss(0.7, 1.0, 0.0) is None                        # straight ahead
    assert miss(0.9, 0.99, 0.0) is None                       # a gentle turn still gets there
    assert miss(0.997, 1.0, 0.0) is None                      # within the threshold
    assert miss(0.994, 1.0, 0.0) is None                      # 6 mm ahead, still driving
    assert miss(0.994, 1.0, 0.0, stopped=True) == pytest.approx(0.006)   # stopped short of it
    assert miss(1.0, 0.7, math.pi / 2) is None                # the goal ahead at any heading
    # A robot that turns on the spot never loops.
    reap.begin(DriveSetup(Room(), registry.create("robot", "unicycle"), Disc(0.0), Pose(1.0, 1.0),
                          0.005, 0.005))
    assert not reap.applies(goal)
