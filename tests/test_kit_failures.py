"""The conformance kit catches what it promises to: each broken plugin fails the named check
(and only plugins that break something fail), and `navfw check` reports it with exit codes."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np
import pytest

import navfw
from navfw import Command, Controller, Planner, Plan, PlanStatus, Robot, RobotState
from navfw.params import param
from navfw.testing import ConformanceError, check_plugin, run_checks
from navfw.testing.worlds import KitWorld
from tests.cli_helpers import navfw as navfw_cli


#: The fresh-process check is tested in test_kit_catches.py; here it would only add time.
IN_PROCESS = {"same-plans-fresh-processes": "tested in test_kit_catches.py"}


def failed(cls, **params) -> dict[str, str]:
    skip = IN_PROCESS if issubclass(cls, Planner) else None
    return {o.name: o.detail for o in run_checks(cls, params, skip=skip).failures}


class Straight(Planner):
    """Straight from start to goal, whatever is in between."""

    def solve(self, problem):
        path = np.array([problem.start, problem.goal], dtype=float)
        return Plan(PlanStatus.SOLVED, path, math.dist(problem.start, problem.goal))


class ShortOfGoal(Planner):
    """Stops 1 m before the goal and claims a made-up cost."""

    def solve(self, problem):
        inner = navfw.create("planner", "astar").plan_problem(problem)
        if not inner.solved:
            return inner
        return Plan(PlanStatus.SOLVED, inner.path[:-2], 1.0)


class Random(Planner):
    """Samples a detour point from an unseeded generator (not reproducible)."""

    def solve(self, problem):
        inner = navfw.create("planner", "astar").plan_problem(problem)
        if inner.solved:
            inner.path = inner.path + np.random.default_rng().uniform(0, 1e-9, inner.path.shape)
        return inner


def test_a_straight_line_planner_fails_the_wall_and_the_unreachable_goal():
    bad = failed(Straight)
    assert "collides" in bad["solves the wall with a gap"] or "not free" in bad["solves the wall with a gap"]
    assert "status solved" in bad["reports the walled-off goal as unsolved"]
    assert "solves the open square" not in bad
    with pytest.raises(ConformanceError, match=r"planner 'Straight' failed \d+ of \d+") as info:
        check_plugin(Straight)
    assert "solves the wall with a gap" in str(info.value)


def test_wrong_endpoint_cost_and_randomness_are_caught():
    bad = failed(ShortOfGoal)
    assert "not the goal" in bad["solves the open square"]
    bad = failed(Random)
    assert set(bad) >= {"same seed, same plan"}


@dataclass(frozen=True)
class GainParams:
    gain: float = param(1.0, "gain")


class DividesByDistance(Controller):
    """w = 1 / distance: infinite at the target."""

    Params = GainParams

    def command(self, state, target, dt):
        d = math.dist((state.x, state.y), target.point)
        return Command(0.2, self.params.gain / d if d else math.inf)


class Forgets(Controller):
    """Constructed with a required world argument and a parameter it does not record."""

    Params = GainParams

    def __init__(self, world, **params):
        super().__init__(**params)

    def command(self, state, target, dt):
        return Command(0.0, 0.0)


def test_unbounded_commands_and_bad_constructors_fail():
    bad = failed(DividesByDistance)
    assert "not finite" in bad["commands at the target itself are finite"]
    report = run_checks(Forgets)
    names = {o.name for o in report.failures}
    assert "constructor takes parameters only" in names and "constructs from its parameters" in names


class BatchDrift(Robot):
    """step_batch adds 1 mm that step does not."""

    def step(self, state, command, noise):
        return RobotState(state.x + command.v * self.dt, state.y, state.theta, command.v, command.w)

    def step_batch(self, states, command, normals):
        out = {k: v.copy() for k, v in states.items()}
        out["x"] = states["x"] + command.v * self.dt + 1e-3
        out["v"], out["w"] = np.full_like(states["x"], command.v), np.full_like(states["x"], command.w)
        return out


class Mutates(Robot):
    """Moves its input state in place."""

    def step(self, state, command, noise):
        state.x += command.v * self.dt
        return state


def test_robot_batch_mismatch_and_in_place_steps_fail():
    assert "step_batch" in failed(BatchDrift)["step_batch equals step per state"]
    bad = failed(Mutates)
    assert "returned its input state" in bad["step gives finite new states and leaves its input alone"]
    good = run_checks(navfw.load("robot", "unicycle"))
    assert good.ok


class LeakyWorld(KitWorld):
    """Says every motion is free, through the wall too."""

    def motion_contact(self, a, b, *args, **kwargs):
        return None


def test_a_world_whose_motion_query_disagrees_with_collision_fails():
    bad = failed(LeakyWorld, layout="wall-gap")
    assert "is free but its" in bad["a free motion has free endpoints and free points"]
    assert run_checks(KitWorld, {"layout": "wall-gap"}).ok


PLUGIN = '''
import math
import numpy as np
from navfw import Planner, Plan, PlanStatus

class Straight(Planner):
    """Straight from start to goal, whatever is in between."""

    def solve(self, problem):
        path = np.array([problem.start, problem.goal], dtype=float)
        return Plan(PlanStatus.SOLVED, path, math.dist(problem.start, problem.goal))
'''


@pytest.mark.slow
def test_cli_check_lines_and_exit_codes(tmp_path):
    ok = navfw_cli("check", "planner", "astar")
    assert ok.returncode == 0, ok.stderr
    lines = ok.stdout.splitlines()
    assert re.fullmatch(r"planner 'astar': all \d+ checks passed", lines[-1])
    assert all(line.startswith(("PASS ", "SKIP ")) for line in lines[:-1])
    site = tmp_path / "site"
    site.mkdir()
    (site / "navfw_straight.py").write_text(PLUGIN)
    info = site / "navfw_straight-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: navfw_straight\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[navfw.planners]\nstraight = navfw_straight:Straight\n")
    bad = navfw_cli("check", "planner", "straight", env={"PYTHONPATH": str(site)})
    assert bad.returncode == 1
    assert any(line.startswith("FAIL  solves the wall with a gap") for line in bad.stdout.splitlines())
    assert "planner 'straight': " in bad.stdout.splitlines()[-1] and "checks failed" in bad.stdout


@pytest.mark.parametrize("args, needle", [
    (("check", "planet", "astar"), "unknown plugin kind 'planet'"),
    (("check", "planner", "astr"), "did you mean 'astar'"),
    (("check", "world", "movingai"), "needs a map"),
    (("check", "planner", "astar", "--set", "heuristic=nope"), "heuristic"),
])
def test_cli_check_bad_input_is_one_line_exit_2(args, needle):
    proc = navfw_cli(*args)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert needle in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert "Traceback" not in proc.stderr


class MinimalWorld(navfw.World):
    """The documented minimum: bounds and a collision query (a 4 m square with one disc)."""

    @property
    def bounds(self):
        from navfw.grid import Bounds

        return Bounds(0.0, 4.0, 0.0, 4.0)

    def collision(self, pose, footprint):
        x, y = pose[0], pose[1]
        if not self.bounds.contains(x, y):
            return "outside the square"
        return "the disc" if math.hypot(x - 2.0, y - 2.0) < 0.5 + footprint.bounding_radius else None


def test_a_world_with_only_bounds_and_collision_passes():
    report = check_plugin(MinimalWorld)
    motion = next(o for o in report.outcomes if o.name.startswith("a free motion"))
    assert "sampled" in motion.detail        # the default motion query is the sampled one
