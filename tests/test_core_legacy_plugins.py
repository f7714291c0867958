"""Plugins written against navfw 0.1 (a planner, a world and a controller in their own
distribution) still run through the 0.2 adapter, or print the documented one-line message."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from tests.cli_helpers import navfw

LEGACY_MODULE = '''
"""A navfw 0.1 plugin distribution, written against the 0.1 interfaces and import paths."""
import math
from dataclasses import dataclass

import numpy as np

from navfw.grid import Bounds, OccupancyGrid
from navfw.interfaces import Controller, Planner, PlannerParams, World
from navfw.params import param
from navfw.types import Command, Contact, Plan, PlanStatus, Problem


@dataclass(frozen=True)
class RingParams:
    size: float = param(10.0, "side of the square world in metres", low=1.0)


class RingWorld(World):
    """A square with one round obstacle in the middle (navfw 0.1 signatures)."""

    Params = RingParams
    has_motion_query = True

    @property
    def bounds(self):
        s = self.params.size
        return Bounds(0.0, s, 0.0, s)

    @property
    def default_resolution(self):
        return 0.1

    def collision(self, point, radius=0.0):
        x, y = point
        s = self.params.size
        if not (0 <= x <= s and 0 <= y <= s):
            return "outside the bounds"
        if math.hypot(x - s / 2, y - s / 2) < 1.0 + radius:
            return "the ring"
        return None

    def motion_contact(self, a, b, radius=0.0):
        n = max(1, int(math.dist(a, b) / 0.01))
        for k in range(n + 1):
            t = k / n
            if self.collision((a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t), radius):
                return Contact(t, "the ring")
        return None

    def occupancy(self, resolution=None, radius=0.0):
        res = resolution or self.default_resolution
        n = int(round(self.params.size / res))
        c = (np.arange(n) + 0.5) * res
        gx, gy = np.meshgrid(c, c)
        blocked = np.hypot(gx - self.params.size / 2, gy - self.params.size / 2) < 1.0 + radius + res
        return OccupancyGrid(blocked, 0.0, 0.0, res)


class DetourPlanner(Planner):
    """Straight if free, else via the first free corner of a square around the obstacle."""

    Params = PlannerParams

    def solve(self, problem: Problem) -> Plan:
        world, r = problem.world, problem.radius
        start, goal = tuple(problem.start), tuple(problem.goal)
        options = [[start, goal]] + [[start, c, goal] for c in
                                     ((1.0, 9.0), (9.0, 9.0), (9.0, 1.0), (1.0, 1.0))]
        for points in options:
            if all(world.motion_contact(a, b, r) is None for a, b in zip(points, points[1:])) \\
                    and all(world.collision(p, r) is None for p in points):
                path = np.array(points, dtype=float)
                return Plan(PlanStatus.SOLVED, path, float(np.sum(np.hypot(*np.diff(path, axis=0).T))))
        return Plan(PlanStatus.NO_PATH, message="no detour")


class GentleController(Controller):
    """Turn towards the target, then drive (navfw 0.1: tracks_path flag, no passed)."""

    tracks_path = False

    def command(self, state, target, dt):
        dx, dy = target.point[0] - state.x, target.point[1] - state.y
        err = math.atan2(math.sin(math.atan2(dy, dx) - state.theta),
                        math.cos(math.atan2(dy, dx) - state.theta))
        v = 0.0 if abs(err) > 0.3 else min(0.5, math.hypot(dx, dy) / dt / 2)
        return Command(v, 2.0 * err)
'''


def _install(site: Path) -> Path:
    """The 0.1 distribution as an installed package (a .dist-info with entry points)."""
    site.mkdir(parents=True)
    (site / "legacy_navfw_plugins.py").write_text(LEGACY_MODULE)
    info = site / "legacy_navfw_plugins-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: legacy-navfw-plugins\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(textwrap.dedent("""\
        [navfw.worlds]
        ring = legacy_navfw_plugins:RingWorld
        [navfw.planners]
        detour = legacy_navfw_plugins:DetourPlanner
        [navfw.controllers]
        gentle = legacy_navfw_plugins:GentleController
        """))
    return site


@pytest.fixture(scope="module")
def legacy_site(tmp_path_factory) -> Path:
    return _install(tmp_path_factory.mktemp("legacy") / "site")


@pytest.mark.slow
def test_legacy_plugins_plan_and_drive_unchanged(legacy_site: Path, tmp_path: Path) -> None:
    env = {"PYTHONPATH": str(legacy_site)}
    done = navfw("run", "--world", "ring", "--planner", "detour", "--controller", "gentle",
                 "--start", "1,5", "--goal", "9,5", "--set", "robot.radius=0.2",
                 "--out", str(tmp_path / "out"), cwd=tmp_path, env=env)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "status        reached" in done.stdout
    assert (tmp_path / "out" / "result.json").is_file()
    # A 0.2 grid planner and an OMPL planner on the 0.1 world, through the adapter.
    for planner in ("astar", "rrtconnect"):
        done = navfw("run", "--world", "ring", "--planner", planner, "--start", "1,5",
                     "--goal", "9,5", "--no-save", cwd=tmp_path, env=env)
        assert done.returncode == 0, (planner, done.stdout + done.stderr)


def test_a_polygon_footprint_on_a_legacy_world_is_one_line_of_migration(legacy_site: Path,
                                                                         tmp_path: Path) -> None:
    done = navfw("run", "--world", "ring", "--planner", "detour", "--controller", "gentle",
                 "--start", "1,5", "--goal", "9,5", "--set", "robot.footprint=box:0.6x0.4",
                 "--no-save", cwd=tmp_path, env={"PYTHONPATH": str(legacy_site)})
    assert done.returncode == 2, done.stdout + done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr
    assert "world 'ring' implements the navfw 0.1 query collision(..., radius)" in lines[0]
    assert "docs/plugin-contract.md" in lines[0]


def test_legacy_world_warns_once_naming_the_plugin(legacy_site: Path) -> None:
    code = textwrap.dedent("""
        import warnings
        import navfw
        warnings.simplefilter("always")
        with warnings.catch_warnings(record=True) as caught:
            world = navfw.create("world", "ring")
            for _ in range(3):
                world.collision(navfw.pose.Pose(1, 1), navfw.footprint.Disc(0.1))
        messages = [str(w.message) for w in caught if w.category is DeprecationWarning]
        assert len(messages) == 1 and "world 'ring'" in messages[0], messages
        print("ok")
        """)
    done = subprocess.run([sys.executable, "-c", "import navfw.pose, navfw.footprint\n" + code],
                          env={"PYTHONPATH": str(legacy_site), "PATH": "/usr/bin:/bin"},
                          capture_output=True, text=True, timeout=120)
    assert done.stdout.strip() == "ok", done.stderr


@pytest.mark.parametrize("module, names", [
    ("navfw", ["World", "Planner", "Robot", "Controller", "Estimator", "Plan", "PlanStatus",
               "Problem", "RobotState", "Command", "Target", "param", "create", "run"]),
    ("navfw.interfaces", ["World", "Planner", "PlannerParams", "PlanSession", "PathSession",
                          "Robot", "Controller", "Estimator", "validate_endpoints"]),
    ("navfw.types", ["Point", "Problem", "Plan", "PlanStats", "PlanDrawing", "PlanStatus",
                     "RobotState", "Command", "Target", "WorldDrawing", "Contact", "Case"]),
    ("navfw.params", ["param", "NoParams"]),
    ("navfw.grid", ["Bounds", "OccupancyGrid", "inflate", "inflate_square"]),
])
def test_the_0_1_import_paths_still_import_what_plugins_used(module, names) -> None:
    import importlib
    mod = importlib.import_module(module)
    missing = [n for n in names if not hasattr(mod, n)]
    assert not missing


def test_navfw_gridworld_reexports_with_a_warning() -> None:
    done = subprocess.run([sys.executable, "-W", "always::DeprecationWarning", "-c",
                           "from navfw.gridworld import GridWorld, GridLayers; print('ok')"],
                          capture_output=True, text=True, timeout=120)
    assert done.stdout.strip() == "ok" and "DeprecationWarning" in done.stderr
