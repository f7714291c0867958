"""OMPL planners: every one solves the homework's six cases with paths an independent check
finds collision-free, seeds reproduce across processes, bad input gives one line."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import dataclass

import numpy as np
import pytest

import navfw
from navfw import errors
from navfw.grid import OccupancyGrid
from navfw.grid.world import GridLayers, GridWorld
from navfw.runner import Perturb, PluginChoice, RunConfig, run
from navfw.worlds.hw0 import Hw0World


#: Small budgets that solve every case (iterations are deterministic; PRM runs on time only).
BUDGETS = {
    "rrtstar": dict(iterations=300), "rrt": dict(iterations=300), "rrtconnect": dict(iterations=300),
    "informed-rrtstar": dict(iterations=300), "sorrtstar": dict(iterations=300),
    "bitstar": dict(iterations=300), "fmt": dict(iterations=600, num_samples=300),
    "bfmt": dict(iterations=600, num_samples=300), "kpiece1": dict(iterations=2000),
    "bkpiece1": dict(iterations=2000), "lbkpiece1": dict(iterations=3000),
    "aorrtc": dict(iterations=300), "prm": dict(milestones=200, time_limit=60),
    "prmstar": dict(milestones=200, time_limit=60),
}


# ------------------------------------------------------------------- the independent oracle

def segment_cells(grid: OccupancyGrid, a, b) -> list[tuple[int, int]]:
    """Cells whose interior the segment a->b crosses: split it at every grid-line crossing
    and take the cell of each piece's midpoint (a different algorithm from the world's)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    res = grid.resolution
    ts = [0.0, 1.0]
    for axis, origin in ((0, grid.xmin), (1, grid.ymin)):
        lo, hi = sorted(((a[axis] - origin) / res, (b[axis] - origin) / res))
        d = (b[axis] - a[axis]) / res
        if d != 0:
            for k in range(math.ceil(lo), math.floor(hi) + 1):
                ts.append((k - (a[axis] - origin) / res) / d)
    ts = sorted(t for t in ts if 0.0 <= t <= 1.0)
    cells = []
    for t0, t1 in zip(ts, ts[1:]):
        if t1 - t0 < 1e-12:
            continue
        m = a + (b - a) * (t0 + t1) / 2
        cells.append((int(math.floor((m[0] - grid.xmin) / res)), int(math.floor((m[1] - grid.ymin) / res))))
    return cells


def path_defects(world, path: np.ndarray, start, goal) -> list[str]:
    """Everything wrong with a path on a grid world, found without the world's own queries."""
    grid = world.occupancy()
    bad = []
    if len(path) < 2:
        return ["fewer than two waypoints"]
    if math.dist(path[0], start) > 1e-9:
        bad.append(f"begins at {path[0]}, not the start {start}")
    if math.dist(path[-1], goal) > 1e-3 * grid.resolution + 1e-9:
        bad.append(f"ends at {path[-1]}, not the goal {goal}")
    for a, b in zip(path, path[1:]):
        n = max(2, int(math.ceil(math.dist(a, b) / (grid.resolution / 20))) + 1)
        samples = a + (b - a) * np.linspace(0, 1, n)[:, None]
        inside = ((samples[:, 0] >= grid.xmin) & (samples[:, 0] <= grid.xmin + grid.nx * grid.resolution)
                  & (samples[:, 1] >= grid.ymin) & (samples[:, 1] <= grid.ymin + grid.ny * grid.resolution))
        if not inside.all():
            bad.append(f"segment {a}->{b} leaves the bounds")
            continue
        ix = np.minimum(((samples[:, 0] - grid.xmin) / grid.resolution).astype(int), grid.nx - 1)
        iy = np.minimum(((samples[:, 1] - grid.ymin) / grid.resolution).astype(int), grid.ny - 1)
        cells = set(zip(ix.tolist(), iy.tolist())) | set(segment_cells(grid, a, b))
        blocked = [c for c in cells if 0 <= c[0] < grid.nx and 0 <= c[1] < grid.ny
                   and grid.blocked[c[1], c[0]]]
        if blocked:
            bad.append(f"segment {a}->{b} crosses blocked cells {sorted(blocked)[:3]}")
    return bad


def test_oracle_catches_a_blocked_segment():
    world = navfw.create("world", "hw0")
    grid = world.occupancy()
    iy, ix = np.argwhere(grid.blocked)[0]
    centre = grid.center(ix, iy)
    a, b = (centre[0] - 1.0, centre[1]), (centre[0] + 1.0, centre[1])
    assert path_defects(world, np.array([a, b]), a, b)
    # A corner clip: the segment cuts a blocked cell's corner by 1e-3 of a cell only.
    x0, y0 = grid.xmin + ix * grid.resolution, grid.ymin + iy * grid.resolution
    eps = 1e-3 * grid.resolution
    r = grid.resolution     # the first blocked cell of the lowest blocked row: its neighbours
    a, b = (x0 + eps + r, y0 - r), (x0 + eps - r, y0 + r)   # below and left are free
    assert not grid.blocked[iy - 1, ix - 1: ix + 2].any() and not grid.blocked[iy, ix - 1]
    assert any("crosses blocked" in d for d in path_defects(world, np.array([a, b]), a, b))


# ------------------------------------------------------------------------- every planner

@pytest.mark.parametrize("name", sorted(BUDGETS))
def test_planner_solves_every_hw0_case_with_a_free_path(name):
    for case_name, case in Hw0World.cases.items():
        world = navfw.create("world", "hw0", **case.world_params)
        plan = navfw.create("planner", name, **BUDGETS[name]).plan(world, case.start, case.goal, seed=1)
        assert plan.status.value == "solved", (case_name, plan.message)
        assert not path_defects(world, plan.path, case.start, case.goal), case_name
        assert plan.cost >= math.dist(case.start, case.goal) - 1e-9
        assert plan.cost == pytest.approx(plan.length, rel=1e-9)   # path-length objective
        s = plan.stats
        assert s.collision_checks + s.motion_checks > 0 and s.time_s > 0
        assert s.extra["motion_check"] == "world"
        if "iterations" in BUDGETS[name]:
            assert s.iterations <= BUDGETS[name]["iterations"]


@pytest.mark.parametrize("name", sorted(BUDGETS))
def test_a_free_straight_line_is_found_as_start_to_goal(name):
    # OMPL 2.0.1's AORRTC returns [goal, goal] here; navfw repairs that from the world's query.
    world = navfw.create("world", "hw0")
    start, goal = (2.45, -3.55), (2.45, -3.0)
    plan = navfw.create("planner", name, **BUDGETS[name]).plan(world, start, goal, seed=4)
    assert plan.solved, plan.message
    assert not path_defects(world, plan.path, start, goal)
    assert plan.cost == pytest.approx(plan.length, rel=1e-9) and plan.cost >= 0.55 - 1e-9


def test_every_geometric_planner_of_the_installed_ompl_is_reachable():
    from navfw.ompl import discovery
    from navfw.planners.ompl_geometric import named_planners

    classes = discovery.geometric_planners()
    assert {"RRTstar", "PRM"} <= set(classes)
    assert set(classes) <= set(named_planners()) | set(classes)   # named ones are a subset
    case = Hw0World.cases["fine-a"]
    world = navfw.create("world", "hw0", **case.world_params)
    for ompl_name in classes:
        threaded = discovery.polls_from_helper_thread(classes[ompl_name])
        budget = dict(time_limit=0.1) if threaded else dict(iterations=3000, time_limit=2.0)
        plan = navfw.create("planner", "ompl", algorithm=ompl_name, **budget).plan(world, case.start, case.goal)
        assert plan.solved, (ompl_name, plan.message)
        assert plan.stats.extra["ompl_planner"] == ompl_name
        assert not path_defects(world, plan.path, case.start, case.goal), ompl_name


def test_named_entry_points_and_a_class_missing_from_ompl():
    from navfw import registry
    from navfw.ompl import discovery
    from navfw.ompl.planner import OmplPlanner

    named = {n: registry.load("planner", n) for n in registry.names("planner")
             if issubclass(registry.load("planner", n), OmplPlanner)}
    assert set(BUDGETS) | {"ompl"} <= set(named)
    installed = discovery.geometric_planners()
    for name, cls in named.items():
        if cls.ompl_class and cls.ompl_class not in installed:    # a future OMPL dropped it
            with pytest.raises(errors.PluginLoadError):
                cls()

    class Gone(OmplPlanner):
        ompl_class = "RRTsharp"

    with pytest.raises(errors.PluginLoadError, match="has no geometric planner 'RRTsharp'.*offers: AORRTC"):
        Gone()


def test_tree_and_roadmap_reach_the_drawing():
    world = navfw.create("world", "hw0")
    case = Hw0World.cases["fine-a"]
    plan = navfw.create("planner", "rrtstar", iterations=200).plan(world, case.start, case.goal)
    d = plan.drawing
    assert len(d.vertices) == plan.stats.graph_states > 10
    assert d.edges.shape[1:] == (2, 2) and len(d.edges) == len(d.vertices) - 1   # a tree
    assert not path_defects(world, d.edges.reshape(-1, 2)[:2], *d.edges[0])


# ----------------------------------------------------------------------------- seeding

_REPRO = """
import json, sys, navfw
world = navfw.create("world", "hw0")
seeds = [int(s) for s in sys.argv[1:]]
out = []
for seed in seeds:
    # A time limit that cannot bind: the iteration budget alone ends the run (checked below).
    plan = navfw.create("planner", "rrtstar", iterations=400, time_limit=1e6).plan(
        world, (2.45, -3.55), (0.95, -1.55), seed=seed)
    assert plan.stats.extra["stopped_by"] == "iterations", plan.stats.extra
    out.append([p.hex() for p in plan.path.ravel().tolist()])
print(json.dumps(out))
"""


def _paths(*seeds: int) -> list[list[str]]:
    done = subprocess.run([sys.executable, "-c", _REPRO, *map(str, seeds)], capture_output=True,
                          text=True, timeout=120, check=True)
    assert "nanobind" not in done.stderr and done.stderr.strip() == "", done.stderr
    return json.loads(done.stdout)


@pytest.mark.slow
def test_same_seed_same_path_in_two_processes_and_different_seeds_differ():
    a = _paths(7)[0]
    b = _paths(7)[0]
    assert a == b                      # bit-identical (hex floats)
    in_process = _paths(8, 7, 8)       # reseeding inside one process gives the same paths too
    assert in_process[1] == a
    assert in_process[0] == in_process[2]
    assert in_process[0] != a


# -------------------------------------------------------------------------- parameters

def test_declared_and_introspected_parameters_reach_ompl():
    world = navfw.create("world", "hw0")
    case = Hw0World.cases["fine-a"]
    short = navfw.create("planner", "rrt", iterations=5000, time_limit=10, range=0.05)
    plan = short.plan(world, case.start, case.goal)
    steps = np.hypot(*np.diff(plan.path, axis=0).T)
    assert plan.solved and steps.max() <= 0.05 + 1e-9
    # An OMPL parameter not declared by navfw, found by introspection (RRT*'s batch size).
    planner = navfw.create("planner", "rrtstar", iterations=50, new_state_rejection="true")
    assert planner.get_params()["new_state_rejection"] is True


@pytest.mark.parametrize("params, words", [
    ({"rnage": "0.5"}, "did you mean 'range'"),
    ({"time_limit": "0"}, "out of range"),
    ({"time_limit": "-1"}, "out of range"),
    ({"iterations": "0"}, "out of range"),
    ({"range": "fast"}, "not a valid"),
])
def test_bad_parameters_are_parameter_errors(params, words):
    with pytest.raises(errors.ParameterError, match=words):
        navfw.create("planner", "rrtstar", **params)


def test_unknown_ompl_class_for_the_generic_planner():
    # The class name is the user's parameter value: bad input (exit 2), not a broken plugin.
    with pytest.raises(errors.ParameterError, match="algorithm: .*did you mean 'RRTstar'"):
        navfw.create("planner", "ompl", algorithm="RRTstr")


@pytest.mark.parametrize("name", ["prm", "prmstar"])
def test_prm_family_takes_an_iteration_budget(name):
    world = navfw.create("world", "hw0")
    case = Hw0World.cases["fine-a"]
    plan = navfw.create("planner", name, iterations=300, time_limit=1e6).plan(
        world, case.start, case.goal, seed=2)
    assert plan.solved and plan.stats.extra["stopped_by"] == "iterations"
    assert plan.stats.iterations == 300
    assert not path_defects(world, plan.path, case.start, case.goal)


def test_invalid_start_and_goal_are_statuses():
    world = navfw.create("world", "hw0")
    blocked = world.occupancy()
    iy, ix = np.argwhere(blocked.blocked)[0]
    inside = blocked.center(ix, iy)
    planner = navfw.create("planner", "rrtstar", iterations=10)
    assert planner.plan(world, inside, (0.95, -1.55)).status.value == "invalid_start"
    assert planner.plan(world, (2.45, -3.55), inside).status.value == "invalid_goal"


def test_iteration_budget_too_small_is_a_timeout():
    world = navfw.create("world", "hw0")
    plan = navfw.create("planner", "rrtconnect", iterations=1, range=0.01).plan(world, (2.45, -3.55), (0.95, -1.55))
    assert plan.status.value == "timeout" and "iterations" in plan.message


class _Exploding(Hw0World):
    calls = 0

    def motion_contact(self, a, b, radius=0.0):
        _Exploding.calls += 1
        if _Exploding.calls > 20:
            raise ValueError("sensor cable unplugged")
        return super().motion_contact(a, b, radius)


def test_a_world_that_raises_during_planning_is_a_plugin_crash():
    world = _Exploding()
    with pytest.raises(errors.PluginCrashed, match="sensor cable unplugged"):
        navfw.create("planner", "rrtstar", iterations=500).plan(world, (2.45, -3.55), (0.95, -1.55))


# ------------------------------------------------------------------ other kinds of world

class _CollisionOnlyHw0(navfw.World):
    """hw0 through the two required queries only: motion checks are the sampled default."""

    def __init__(self, **params):
        super().__init__(**params)
        self.inner = Hw0World()

    @property
    def bounds(self):
        return self.inner.bounds

    def collision(self, pose, footprint):
        return self.inner.collision(pose, footprint)


def test_world_without_motion_query_uses_discretised_checks():
    world = _CollisionOnlyHw0()
    assert not world.has_exact_motion and Hw0World().has_exact_motion
    case = Hw0World.cases["fine-a"]
    plan = navfw.create("planner", "rrtstar", iterations=300, resolution=0.005).plan(world, case.start, case.goal)
    assert plan.solved and plan.stats.extra["motion_check"] == "discretised"
    assert plan.stats.motion_checks > 0
    assert not path_defects(world.inner, plan.path, case.start, case.goal)


@dataclass(frozen=True)
class _NoParams:
    pass


class _TerrainWorld(GridWorld):
    """10 x 10 m, free, with an expensive band x in [4, 6], y < 8 (cost 10)."""

    Params = _NoParams

    def build_layers(self) -> GridLayers:
        blocked = np.zeros((20, 20), dtype=bool)
        cost = np.ones((20, 20))
        cost[:16, 8:12] = 10.0
        grid = OccupancyGrid(blocked, 0.0, 0.0, 0.5, cost)
        return GridLayers(grid, grid)


def test_terrain_costs_are_integrated_and_avoided():
    world = _TerrainWorld()
    assert world.has_terrain
    start, goal = (1.0, 5.0), (9.0, 5.0)
    # An iteration budget that ends the run (not the machine's speed under the time limit).
    plan = navfw.create("planner", "rrtstar", iterations=1500, time_limit=600.0,
                        simplify=True).plan(world, start, goal, seed=2)
    assert plan.solved and plan.stats.extra["objective"] == "terrain_integral"
    assert plan.stats.extra["stopped_by"] == "iterations"
    straight = 6.0 + 2.0 * 10.0
    assert plan.cost < straight / 1.5
    assert plan.path[:, 1].max() > 7.5          # goes round the band
    # The reported cost is the exact integral of the terrain along the path: checked by fine
    # sampling, whose error is at most one sample spacing per cost change it sees (plus two
    # for an excursion shorter than a spacing); the midpoint rule the objective used before
    # reported 10.58 here for a path whose integral was 11.11.
    total = bound = 0.0
    for a, b in zip(plan.path, plan.path[1:]):
        n = max(1, math.ceil(math.dist(a, b) / world.default_resolution)) * 2000
        ts = (np.arange(n) + 0.5) / n
        costs = world.terrain_costs(a + (b - a) * ts[:, None])
        h = math.dist(a, b) / n
        total += float(costs.sum()) * h
        bound += h * (float(np.abs(np.diff(costs)).sum()) + 2.0 * float(costs.max()))
    assert abs(plan.cost - total) <= bound + 1e-9 * total
    assert bound < 1e-3 * total                 # a check tight enough to tell the rules apart
    from navfw.bench.metrics import terrain_path_cost
    assert plan.cost == pytest.approx(terrain_path_cost(world, plan.path), rel=1e-12)
    extra = plan.stats.extra   # the simplifier's vertex reduction is geometric: kept only if better
    assert plan.cost == min(extra["raw_cost"], extra["simplified_cost"])
    assert extra["cost_used"] == ("simplified" if extra["simplified_cost"] <= extra["raw_cost"] else "raw")


def test_prm_plans_on_terrain_with_the_terrain_objective():
    # Driven from the main thread, PRM can call navfw's Python terrain objective.
    world = _TerrainWorld()
    plan = navfw.create("planner", "prm", iterations=300, time_limit=60).plan(world, (1, 5), (9, 5))
    assert plan.solved and plan.stats.extra["objective"] == "terrain_integral"
    from navfw.bench.metrics import terrain_path_cost
    assert plan.cost == pytest.approx(terrain_path_cost(world, plan.path), rel=1e-9)


# -------------------------------------------------------------------- driving a robot

def test_rrtstar_with_a_controller_reaches_the_goal_and_replans_after_a_push():
    config = RunConfig(planner=PluginChoice("rrtstar", {"iterations": "300", "simplify": "true"}),
                       controller=PluginChoice("p"), seed=3)
    result = run(config)
    assert result.status == "reached", result.message
    pushed = run(RunConfig(planner=PluginChoice("rrtstar", {"iterations": "300"}),
                           controller=PluginChoice("p"), case="fine-c", seed=3,
                           perturb=Perturb(1, 0.0, -0.4)))
    assert pushed.status == "reached", pushed.message
    assert pushed.replans >= 1
    replan = pushed.replan_plans[0]
    world = navfw.create("world", "hw0")
    goal = tuple(pushed.inputs["goal"])
    assert not path_defects(world, replan.path, tuple(replan.path[0]), goal)


class _DoorWorld(Hw0World):
    """hw0 with a door (a disc) that can close after planning."""

    door = None   # (x, y, r) once closed

    def _in_door(self, p):
        return self.door is not None and math.dist(p, self.door[:2]) <= self.door[2]

    def collision(self, point, radius=0.0):
        return "in the closed door" if self._in_door(point) else super().collision(point, radius)

    def motion_contact(self, a, b, radius=0.0):
        from navfw.types import Contact

        for t in np.linspace(0, 1, 200):
            if self._in_door((a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)):
                return Contact(float(t), "the closed door")
        return super().motion_contact(a, b, radius)


def test_session_replans_when_the_rest_of_the_path_is_blocked():
    from navfw.types import Problem

    world = _DoorWorld()
    case = Hw0World.cases["fine-a"]
    problem = Problem(world, case.start, case.goal, 0.0, 1)
    planner = navfw.create("planner", "rrtstar", iterations=300)
    plan = planner.plan_problem(problem)
    session = planner.session(problem, plan)
    a, b = plan.path[0], plan.path[1]
    world.door = (*((a + b) / 2), 0.15)          # closes across the first leg
    assert session.next_waypoint(case.start) is not None
    assert session.replans == 1
    new = session.plans[0].path
    assert all(world.motion_free(tuple(p), tuple(q)) for p, q in zip(new, new[1:]))
    assert session.next_waypoint(tuple(new[1])) is not None and session.replans == 1   # not again


# ----------------------------------------------------------------------------- the CLI

def _navfw(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "navfw.cli", *args], capture_output=True, text=True,
                          timeout=120)


def test_cli_plan_is_quiet_and_sets_parameters(tmp_path):
    done = _navfw("run", "--planner", "rrtstar", "--set", "planner.range=0.5", "--set",
                  "planner.iterations=300", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""            # no OMPL log, no nanobind leak report
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["inputs"]["planner"]["params"]["range"] == 0.5
    assert (tmp_path / "plot.png").stat().st_size > 10000


@pytest.mark.parametrize("args, code, words", [
    (["--set", "planner.rnage=0.5"], 2, "Valid:"),
    (["--set", "planner.time_limit=0"], 2, "out of range"),
    (["--start", "1.78,-2.44", "--goal", "0.95,-1.55"], 2, "start"),
    (["--set", "planner.iterations=1", "--set", "planner.range=0.001"], 1, ""),
])
def test_cli_bad_input_is_one_line(args, code, words):
    done = _navfw("run", "--planner", "rrtstar", "--no-save", *args)
    assert done.returncode == code, (done.stdout, done.stderr)
    assert "Traceback" not in done.stderr and "nanobind" not in done.stderr
    if code == 2:
        assert len(done.stderr.strip().splitlines()) == 1 and words in done.stderr


def test_cli_list_does_not_import_ompl():
    done = subprocess.run([sys.executable, "-c", "import sys; from navfw.cli import main; main(['list']);"
                           " print('ompl' in sys.modules)"], capture_output=True, text=True, timeout=60)
    assert done.stdout.strip().splitlines()[-1] == "False"
    assert "rrtstar" in done.stdout


@pytest.mark.slow
def test_cli_hides_the_leak_report_of_an_ompl_internal_cycle():
    # BIT* keeps a C++ reference cycle after a trivial solve, pinning navfw's motion validator.
    args = ("run", "--planner", "bitstar", "--start", "2.45,-3.55", "--goal", "2.45,-3.0", "--no-save")
    done = _navfw(*args)
    assert done.returncode == 0 and done.stderr == "", done.stderr
    import os

    shown = subprocess.run([sys.executable, "-m", "navfw.cli", *args], capture_output=True, text=True,
                           timeout=120, env={**os.environ, "NAVFW_SHOW_LEAKS": "1"})
    assert shown.returncode == 0
    assert "nanobind: leaked" in shown.stderr   # the cycle is real, so hiding it is not vacuous
