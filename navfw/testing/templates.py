"""The files `navfw new` writes: a pip-installable distribution with one working plugin of a
kind, its entry point, and a test that runs the conformance kit on it.

Each template is a string.Template ($name placeholders); the plugin code targets navfw 0.2
(poses and footprints) and passes `check_plugin` as generated.
"""

from __future__ import annotations

PYPROJECT = '''\
[build-system]
requires = ["setuptools>=61"]
build-backend = "setuptools.build_meta"

[project]
name = "$dist"
version = "0.1.0"
description = "$summary"
requires-python = ">=3.11"
dependencies = ["navfw>=$navfw_version"]

[project.optional-dependencies]
test = ["pytest>=8"]

# navfw finds the plugin through this entry point: NAME = "package.module:Class".
[project.entry-points."navfw.${kind}s"]
$name = "$package.$kind:$cls"

[tool.setuptools]
packages = ["$package"]

[tool.pytest.ini_options]
testpaths = ["tests"]
pythonpath = ["."]
'''

README = '''\
# $dist

$summary

    pip install .              # registers $kind '$name' with navfw
    navfw check $kind $name    # navfw's conformance checks
    pytest                     # the same checks, plus this package's own tests
    $try_it

The plugin is `$cls` in `$package/$kind.py`; its parameters are in `$cls.Params`
(`navfw show $kind $name` lists them).
'''

TEST = '''\
"""The plugin passes navfw's conformance kit (the checks `navfw check $kind $name` runs)."""

from importlib import metadata

import pytest

import navfw
from navfw.testing import check_plugin

from $package.$kind import $cls


def test_${ident}_passes_the_conformance_kit():
    check_plugin($cls)


def test_the_entry_point_names_this_class():
    try:
        metadata.distribution("$dist")
    except metadata.PackageNotFoundError:
        pytest.skip("$dist is not installed here (pip install . registers its entry point)")
    loaded = navfw.load("$kind", "$name")
    assert (loaded.__module__, loaded.__qualname__) == ($cls.__module__, $cls.__qualname__)
'''

INIT = '''\
"""$summary"""
'''

PLANNER = '''\
"""$summary

A best-first search over the world's occupancy grid (8-connected, no corner cutting):
`greediness` 1 is A* (shortest on the grid), larger values expand fewer cells for longer paths.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from navfw import Plan, Planner, PlanStatus
from navfw.interfaces import PlannerParams
from navfw.params import param
from navfw.types import PlanDrawing, PlanStats

_MOVES = [(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy]


@dataclass(frozen=True)
class ${cls}Params(PlannerParams):
    greediness: float = param(1.0, "weight on the distance still to go (1 = A*, larger = greedier)",
                              low=1.0, high=100.0)


class $cls(Planner):
    """$summary"""

    Params = ${cls}Params

    def solve(self, problem):
        # Blocked where the footprint (at any heading) cannot be, at the world's resolution.
        grid = problem.world.occupancy(None, problem.footprint)
        start = grid.clamped_cell_of(problem.start[0], problem.start[1])
        goal = grid.clamped_cell_of(problem.goal[0], problem.goal[1])
        for which, (ix, iy) in (("start", start), ("goal", goal)):
            if grid.blocked[iy, ix]:
                status = PlanStatus.INVALID_START if which == "start" else PlanStatus.INVALID_GOAL
                return Plan(status, message=f"the {which} cell ({ix}, {iy}) is blocked on the grid")
        cells, closed = self.search(grid.blocked, start, goal)
        expanded = len(closed)
        # The plot draws the expanded cells' centres (navfw plot, --animate).
        drawing = PlanDrawing(expanded=grid.centers(np.array(closed, dtype=np.int64).reshape(-1, 2)))
        if cells is None:
            return Plan(PlanStatus.NO_PATH, message=f"no cell path reaches the goal ({expanded} "
                        "cells expanded)", stats=PlanStats(expanded=expanded), drawing=drawing)
        points = [tuple(problem.start)] + [grid.center(ix, iy) for ix, iy in cells] + [tuple(problem.goal)]
        path = [points[0]]
        for point in points[1:]:                       # drop repeats (an endpoint on a centre)
            if math.dist(point, path[-1]) > 1e-12:
                path.append(point)
        path = np.array(path, dtype=float)
        length = float(np.hypot(*np.diff(path, axis=0).T).sum()) if len(path) > 1 else 0.0
        return Plan(PlanStatus.SOLVED, path, length, PlanStats(expanded=expanded), drawing=drawing)

    def search(self, blocked, start, goal):
        """(cells from start to goal inclusive or None when unreachable, the expanded cells in
        the order they were expanded)."""
        ny, nx = blocked.shape
        weight = self.params.greediness
        came = {start: None}
        cost = {start: 0.0}
        frontier = [(0.0, 0, start)]
        tie = 0
        closed = {}                                     # cell -> None, in expansion order
        while frontier:
            _, _, cell = heapq.heappop(frontier)
            if cell in closed:
                continue
            closed[cell] = None
            if cell == goal:
                path = []
                while cell is not None:
                    path.append(cell)
                    cell = came[cell]
                return path[::-1], list(closed)
            x, y = cell
            for dx, dy in _MOVES:
                nxt = (x + dx, y + dy)
                if not (0 <= nxt[0] < nx and 0 <= nxt[1] < ny) or blocked[nxt[1], nxt[0]]:
                    continue
                if dx and dy and (blocked[y, x + dx] or blocked[y + dy, x]):
                    continue                            # no corner cutting
                new = cost[cell] + math.hypot(dx, dy)
                if new < cost.get(nxt, math.inf):
                    cost[nxt], came[nxt] = new, cell
                    tie += 1
                    h = math.hypot(goal[0] - nxt[0], goal[1] - nxt[1])
                    heapq.heappush(frontier, (new + weight * h, tie, nxt))
        return None, list(closed)
'''

WORLD = '''\
"""$summary

Discs in a 10 m square: collision is a distance test against each disc grown by the
footprint's bounding radius, and motions are checked exactly (segment against disc).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from navfw import World
from navfw.footprint import as_footprint
from navfw.grid import Bounds
from navfw.params import param
from navfw.pose import Pose
from navfw.types import Case, Contact, WorldDrawing

CENTRES = ((3.0, 3.0), (7.0, 4.0), (4.0, 7.5), (7.5, 8.0))


@dataclass(frozen=True)
class ${cls}Params:
    disc_radius: float = param(0.8, "radius of each disc obstacle in metres", low=0.01, high=1.5)


class $cls(World):
    """$summary"""

    Params = ${cls}Params
    cases = {"across": Case((1.0, 1.0), (9.0, 9.0), description="corner to corner between the discs")}
    default_case = "across"

    @property
    def bounds(self):
        return Bounds(0.0, 10.0, 0.0, 10.0)

    def collision(self, pose, footprint):
        x, y = Pose.of(pose)
        if not self.bounds.contains(x, y):
            return "outside the 10 m square"
        grown = self.params.disc_radius + as_footprint(footprint).bounding_radius
        for k, (cx, cy) in enumerate(CENTRES):
            if math.hypot(x - cx, y - cy) < grown:
                return f"inside disc {k} at ({cx:g}, {cy:g})"
        return None

    def motion_contact(self, a, b, footprint):
        a, b = Pose.of(a), Pose.of(b)
        hit = self.collision(a, footprint)
        if hit is not None:
            return Contact(0.0, hit)
        grown = self.params.disc_radius + as_footprint(footprint).bounding_radius
        dx, dy = b[0] - a[0], b[1] - a[1]
        first = None
        for k, (cx, cy) in enumerate(CENTRES):
            # |a + t (b - a) - c| = grown: the smaller root in [0, 1] is where it touches disc k.
            fx, fy = a[0] - cx, a[1] - cy
            qa, qb, qc = dx * dx + dy * dy, 2 * (fx * dx + fy * dy), fx * fx + fy * fy - grown * grown
            disc = qb * qb - 4 * qa * qc
            if qa > 0 and disc > 0:
                t = (-qb - math.sqrt(disc)) / (2 * qa)
                if 0.0 <= t <= 1.0 and (first is None or t < first.t):   # the earliest disc
                    first = Contact(t, f"disc {k} at ({cx:g}, {cy:g})")
        leaves = self._leaves_square(a, b)
        if leaves is not None and (first is None or leaves < first.t):
            return Contact(leaves, "outside the 10 m square")
        return first

    def _leaves_square(self, a, b):
        """The fraction of a -> b where it leaves the square, or None when it stays inside."""
        box, t = self.bounds, 1.0
        for p, q, low, high in ((a[0], b[0], box.xmin, box.xmax), (a[1], b[1], box.ymin, box.ymax)):
            if q > high:
                t = min(t, (high - p) / (q - p))
            elif q < low:
                t = min(t, (low - p) / (q - p))
        return None if self.bounds.contains(b[0], b[1]) else t

    def drawing(self):
        r = self.params.disc_radius
        shapes = [{"shape": "circle", "center": [cx, cy], "radius": r} for cx, cy in CENTRES]
        return WorldDrawing(grid=self.occupancy(), shapes=shapes)
'''

ROBOT = '''\
"""$summary"""

from __future__ import annotations

import math
from dataclasses import dataclass

from navfw import Robot, RobotState
from navfw.params import param


@dataclass(frozen=True)
class ${cls}Params:
    v_max: float = param(0.5, "speed limit in m/s (forwards and backwards)", low=1e-6)


class $cls(Robot):
    """$summary"""

    Params = ${cls}Params

    def step(self, state, command, noise):
        dt = self.dt
        v = max(-self.params.v_max, min(self.params.v_max, command.v))
        w = command.w
        theta = state.theta + w * dt
        # Move along the mean heading of the step (exact for straight lines, close on arcs).
        mean = state.theta + 0.5 * w * dt
        return RobotState(state.x + v * dt * math.cos(mean), state.y + v * dt * math.sin(mean),
                          (theta + math.pi) % (2 * math.pi) - math.pi, v, w)
'''

CONTROLLER = '''\
"""$summary"""

from __future__ import annotations

import math
from dataclasses import dataclass

from navfw import Command, Controller
from navfw.params import param


@dataclass(frozen=True)
class ${cls}Params:
    speed: float = param(0.3, "cruise speed in m/s (slower when close or facing away)", low=1e-6)


class $cls(Controller):
    """$summary"""

    Params = ${cls}Params

    def command(self, state, target, dt):
        dx, dy = target.point[0] - state.x, target.point[1] - state.y
        distance = math.hypot(dx, dy)
        error = (math.atan2(dy, dx) - state.theta + math.pi) % (2 * math.pi) - math.pi
        # Slow down near the target and while facing away from it; turn hard towards it.
        v = min(self.params.speed, 2.0 * distance) * max(0.0, math.cos(error)) ** 2
        return Command(v, 4.0 * error)
'''

ESTIMATOR = '''\
"""$summary"""

from __future__ import annotations

import math
from dataclasses import dataclass

from navfw import Estimator, RobotState
from navfw.params import param

_GAIN = 0.3


@dataclass(frozen=True)
class ${cls}Params:
    fix_noise: float = param(0.1, "std of the simulated position fix in metres", low=0.0)


class $cls(Estimator):
    """$summary"""

    Params = ${cls}Params

    def reset(self, world, robot, state, noise):
        self.robot = robot
        self.estimate = state.copy()
        return self.estimate.copy()

    def update(self, true_state, command, noise):
        predicted = self.robot.step(self.estimate, command, noise)
        fix_x = true_state.x + noise.normal(self.params.fix_noise)
        fix_y = true_state.y + noise.normal(self.params.fix_noise)
        x = predicted.x + _GAIN * (fix_x - predicted.x)
        y = predicted.y + _GAIN * (fix_y - predicted.y)
        turn = math.remainder(true_state.theta - predicted.theta, 2 * math.pi)
        theta = predicted.theta + _GAIN * turn
        self.estimate = RobotState(x, y, theta, predicted.v, predicted.w, dict(predicted.extra))
        return self.estimate.copy()
'''

METRIC = '''\
"""$summary"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from navfw import Metric
from navfw.params import param


@dataclass(frozen=True)
class ${cls}Params:
    threshold: float = param(1.0, "a segment longer than this (m) counts", low=0.0)


class $cls(Metric):
    """$summary"""

    Params = ${cls}Params
    integer = True          # a count: the OMPL log declares it INTEGER
    needs = "path"          # computed for solved runs only ("drive": driven runs, "run": every run)

    def compute(self, run):
        points = np.asarray(run.path, dtype=float)[:, :2]
        lengths = np.hypot(*np.diff(points, axis=0).T) if len(points) > 1 else np.empty(0)
        return float(np.count_nonzero(lengths > self.params.threshold))
'''

SMOOTHER = '''\
"""$summary"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from navfw import Pose, Smoother
from navfw.params import param


@dataclass(frozen=True)
class ${cls}Params:
    passes: int = param(3, "how many times to sweep the path", low=1)


class $cls(Smoother):
    """$summary"""

    Params = ${cls}Params

    def smooth(self, path, problem, rng):
        rows = [np.asarray(row, dtype=float) for row in path]
        world, footprint = problem.world, problem.planar_footprint
        if len(rows[0]) == 3:           # rows with headings: keep them (navfw re-checks curvature)
            return np.asarray(rows)
        for _ in range(self.params.passes):
            i = 1
            while i < len(rows) - 1:
                # drop row i where its neighbours see each other (navfw re-checks the result)
                if world.motion_contact(Pose(*rows[i - 1]), Pose(*rows[i + 1]), footprint) is None:
                    del rows[i]
                else:
                    i += 1
        return np.asarray(rows)
'''

PLUGINS = {"planner": PLANNER, "world": WORLD, "robot": ROBOT, "controller": CONTROLLER,
           "estimator": ESTIMATOR, "metric": METRIC, "smoother": SMOOTHER}

SUMMARIES = {
    "planner": "A best-first grid search with a greediness weight (1 = A*).",
    "world": "A 10 m square with four disc obstacles; exact motion checks.",
    "robot": "A unicycle with a speed limit and no noise.",
    "controller": "Go to the target: turn towards it, drive at a cruise speed.",
    "estimator": "Dead reckoning corrected by a noisy position fix.",
    "metric": "How many of the path's segments are longer than a threshold.",
    "smoother": "Drop every waypoint whose neighbours see each other (greedy vertex removal).",
}

#: The README's "try it" line per kind (the other plugins are navfw's defaults).
TRY = {"planner": "navfw run --planner $name", "world": "navfw run --world $name",
       "robot": "navfw run --robot $name --controller p",
       "controller": "navfw run --controller $name", "estimator": "navfw run --estimator $name --controller p",
       "metric": "navfw run --planner rrt   # result.json's metrics.$name",
       "smoother": "navfw run --planner rrt --smoother $name"}
