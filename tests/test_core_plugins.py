"""Entry points: a real third-party distribution's planner is found and used; a broken one is
reported by name while the rest keep working."""

from __future__ import annotations

import re
import textwrap
import pytest

from tests.cli_helpers import navfw

PLUGIN = '''
"""A third-party planner: straight to the goal when the world says the segment is free."""
import numpy as np
from navfw import Planner
from navfw.types import Plan, PlanStats, PlanStatus

class StraightLine(Planner):
    """Straight-line planner from a separate distribution."""

    def solve(self, problem):
        free = problem.world.motion_free(problem.start, problem.goal, problem.radius)
        if not free:
            return Plan(PlanStatus.NO_PATH, message="the straight line is blocked")
        path = np.array([problem.start, problem.goal])
        return Plan(PlanStatus.SOLVED, path, float(np.hypot(*(path[1] - path[0]))),
                    PlanStats(motion_checks=1))
'''


def _install_dist(root, name, module_source, entry_points):
    (root / f"{name}.py").write_text(module_source)
    info = root / f"{name}-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(textwrap.dedent(entry_points))


@pytest.mark.slow
def test_third_party_planner_is_used_by_name(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    _install_dist(site, "navfw_straight", PLUGIN, "[navfw.planners]\nstraight = navfw_straight:StraightLine\n")
    env = {"PYTHONPATH": str(site)}
    listing = navfw("list", "planner", env=env)
    assert "straight" in listing.stdout and "navfw_straight 1.0" in listing.stdout
    proc = navfw("run", "--planner", "straight", "--start", "2.45,-3.55", "--goal", "2.45,-4.05",
                 "--out", str(tmp_path / "out"), env=env)
    assert proc.returncode == 0, proc.stderr
    assert "status        planned" in proc.stdout
    blocked = navfw("run", "--planner", "straight", "--case", "fine-a", "--no-save", env=env, cwd=tmp_path)
    assert blocked.returncode == 1 and "no_path" in blocked.stdout


@pytest.mark.slow
def test_broken_plugin_is_reported_and_the_rest_keep_working(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    _install_dist(site, "navfw_broken", "import not_a_real_module\n",
                  "[navfw.planners]\nbroken = navfw_broken:Planner\n[navfw.robots]\nnotarobot = json:dumps\n")
    env = {"PYTHONPATH": str(site)}
    listing = navfw("list", env=env)
    assert listing.returncode == 0
    assert re.search(r"broken +BROKEN: ModuleNotFoundError: No module named 'not_a_real_module'", listing.stdout)
    assert "notarobot" in listing.stdout and "not a subclass of navfw.Robot" in listing.stdout
    assert "  astar " in listing.stdout
    run = navfw("run", "--planner", "broken", "--no-save", env=env, cwd=tmp_path)
    assert run.returncode == 3 and "planner 'broken'" in run.stderr and "Traceback" not in run.stderr
    ok = navfw("run", "--planner", "astar", "--no-save", env=env, cwd=tmp_path)
    assert ok.returncode == 0


def test_every_kind_has_one_interface_and_one_entry_point_group():
    from navfw import registry
    from navfw.interfaces import KINDS as INTERFACES
    from navfw.kinds import KINDS

    assert tuple(INTERFACES) == KINDS == tuple(registry.GROUPS)
    assert all(registry.names(kind) for kind in KINDS)    # built-ins of every kind are installed
