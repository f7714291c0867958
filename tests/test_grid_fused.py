"""The fused grid plan (navfw/grid/fused.py and the *_plan_kernel modules: one compiled call per
plan) gives exactly the plans of the generic path (plan_problem -> validate -> solve -> search
-> to_plan), and steps aside wherever it would not."""

from __future__ import annotations

import dataclasses
import math
import threading
from pathlib import Path

import numpy as np
import pytest

import navfw
from navfw.grid import compiled_search, core_choice, fused
from navfw.grid.search import SQRT2
from navfw.interfaces import Planner
from navfw.pose import Pose
from navfw.types import Plan, PlanStats, PlanStatus, Problem

DEN312D = Path(__file__).parent / "data" / "den312d.map"
PLANNERS = ("astar", "dijkstra", "weighted-astar", "jps", "theta-star")


@pytest.fixture(autouse=True)
def compiled(monkeypatch):
    """Compiled cores, as the bench runs them (the fused call needs them)."""
    monkeypatch.setenv("NAVFW_GRID_CORE", "compiled")


@pytest.fixture(scope="module")
def den312d():
    return navfw.create("world", "movingai", file=str(DEN312D))


def _planner(name: str, **params):
    params.setdefault("diagonal_cost", SQRT2)
    params.setdefault("corner_cutting", False)
    return navfw.create("planner", name, **params)


def _generic(planner, world, start, goal, radius=0.0) -> Plan:
    """The plan of the generic path: Planner.plan_problem, skipping GridPlanner's fused call."""
    return Planner.plan_problem(planner, Problem(world, Pose.of(start), Pose.of(goal), radius))


def _same(a: Plan, b: Plan) -> None:
    """Every field of two plans but their timings, byte for byte where they are arrays."""
    assert (a.status, a.cost, a.message) == (b.status, b.cost, b.message)
    assert a.path.dtype == b.path.dtype and a.path.tobytes() == b.path.tobytes()
    assert a.path.shape == b.path.shape
    for field in dataclasses.fields(PlanStats):
        if field.name not in ("time_s", "collision_time_s"):
            assert getattr(a.stats, field.name) == getattr(b.stats, field.name), field.name
    assert a.drawing.expanded.tobytes() == b.drawing.expanded.tobytes()
    assert a.drawing.edges.shape == b.drawing.edges.shape == (0, 2, 2)
    assert a.drawing.vertices.shape == b.drawing.vertices.shape == (0, 2)


def _points(world, count: int, seed: int) -> list[tuple[float, float]]:
    """Free cell centres, blocked cell centres, and points on and outside the bounds."""
    grid = world.occupancy(None)
    rng = np.random.default_rng(seed)
    free = np.argwhere(~grid.blocked)
    blocked = np.argwhere(grid.blocked)
    out = [grid.center(int(ix), int(iy)) for iy, ix in free[rng.choice(len(free), count)]]
    out += [grid.center(int(ix), int(iy)) for iy, ix in blocked[rng.choice(len(blocked), 2)]]
    b = world.bounds
    return out + [(b.xmin, b.ymin), (b.xmax, b.ymax), (b.xmax + 1e-9, 5.5), (-0.5, 3.5)]


@pytest.mark.parametrize("name", PLANNERS)
def test_fused_plans_are_the_generic_plans(name, den312d):
    planner = _planner(name)
    points = _points(den312d, 8, 1)
    statuses = set()
    for radius in (0.0, 0.6):
        for start in points[::2]:
            for goal in points[1::2]:
                plan = planner.plan(den312d, start, goal, radius=radius)
                _same(plan, _generic(planner, den312d, start, goal, radius))
                statuses.add(plan.status)
    assert type(planner.__dict__["_fused"]) is fused.FusedPlan          # it did run fused
    assert {PlanStatus.SOLVED, PlanStatus.INVALID_START, PlanStatus.INVALID_GOAL} <= statuses


@pytest.mark.parametrize("name", PLANNERS)
def test_fused_plan_problem_and_budgets_match(name, den312d):
    planner = _planner(name, max_expansions=7)
    start, goal = (28.5, 42.5), (50.5, 10.5)
    problem = Problem(den312d, Pose(*start), Pose(*goal))
    plan = planner.plan_problem(problem)
    assert plan.status is PlanStatus.TIMEOUT and plan.stats.expanded == 7
    _same(plan, _generic(planner, den312d, start, goal))


def _world(blocked: np.ndarray) -> "navfw.World":
    """A MovingAI world of the cells `blocked[iy, ix]` (row 0 at the bottom)."""
    import tempfile

    rows = ["".join("@" if b else "." for b in row) for row in blocked[::-1]]
    path = Path(tempfile.mkdtemp()) / "made.map"
    path.write_text(f"type octile\nheight {blocked.shape[0]}\nwidth {blocked.shape[1]}\nmap\n"
                    + "\n".join(rows) + "\n")
    return navfw.create("world", "movingai", file=str(path))


def _walled(n: int) -> "navfw.World":
    """An n x n open map with a wall across x = n / 2 and a gap at its top: a long search."""
    blocked = np.zeros((n, n), dtype=bool)
    blocked[:n - 1, n // 2] = True
    return _world(blocked)


@pytest.mark.parametrize("name,world", [("dijkstra", "walled"), ("theta-star", "walled"),
                                        ("jps", "random")])
def test_searches_longer_than_a_stretch_resume_and_grow_the_heap(name, world, monkeypatch):
    """dijkstra expands > 65,536 cells, theta-star > 16,384 (its heap grows), JPS > 16,384
    jump points on a random map: each resumes at least once, and Theta*'s heap grows."""
    if world == "walled":
        made, start, goal = _walled(300), (10.5, 150.5), (290.5, 150.5)
    else:
        blocked = np.random.default_rng(3).random((500, 500)) < 0.3
        blocked[:2, :] = blocked[:, :2] = False                     # a free frame joins all
        blocked[-2:, :] = blocked[:, -2:] = False
        made, start, goal = _world(blocked), (0.5, 250.5), (499.5, 250.5)
    resumed, grown = [], []
    resume, grow = fused.FusedPlan._resume, compiled_search.Workspace.grow_heap
    monkeypatch.setattr(fused.FusedPlan, "_resume", lambda self, *a: resumed.append(1) or resume(self, *a))
    monkeypatch.setattr(compiled_search.Workspace, "grow_heap", lambda ws: grown.append(1) or grow(ws))
    planner = _planner(name)
    plans = []
    fresh = threading.Thread(target=lambda: plans.append(planner.plan(made, start, goal)))
    fresh.start()                                   # a new thread: a new workspace, small heap
    fresh.join()
    plan = plans[0]
    assert plan.solved and type(planner.__dict__["_fused"]) is fused.FusedPlan and resumed
    assert bool(grown) == (name == "theta-star")
    _same(plan, _generic(planner, made, start, goal))


def test_the_deadline_still_stops_a_long_fused_search():
    world = _walled(300)
    planner = _planner("dijkstra", time_limit=1e-6)
    plan = planner.plan(world, (10.5, 150.5), (290.5, 150.5))
    assert plan.status is PlanStatus.TIMEOUT and plan.stats.expanded == 65536   # one stretch
    assert plan.message == "the search used up its time or expansion budget"


def test_an_unreachable_goal_exhausts_as_before():
    world = _walled(40)
    grid = world.occupancy(None)
    blocked = grid.blocked.copy()
    planner = _planner("astar")
    try:
        grid.blocked[0, 20] = True                      # close the gap, in place
        plan = planner.plan(world, (5.5, 20.5), (35.5, 20.5))
        assert plan.status is PlanStatus.NO_PATH and plan.stats.expanded > 0
        _same(plan, _generic(planner, world, (5.5, 20.5), (35.5, 20.5)))
    finally:
        grid.blocked[:] = blocked
    assert planner.plan(world, (5.5, 20.5), (35.5, 20.5)).solved       # the edit undone, seen


def test_fused_plans_keep_the_weighted_bound_and_terrain_refusals(den312d):
    plan = _planner("weighted-astar", epsilon=1.5).plan(den312d, (28.5, 42.5), (50.5, 10.5))
    assert plan.stats.extra["suboptimality_bound"] == 1.5
    assert plan.message.startswith("weighted A* (epsilon=1.5): cost ")
    manhattan = _planner("weighted-astar", heuristic="manhattan").plan(den312d, (28.5, 42.5), (50.5, 10.5))
    assert manhattan.stats.extra["suboptimality_bound"] is None
    assert "not admissible" in manhattan.message


def test_other_settings_take_the_generic_path(den312d, monkeypatch):
    from navfw.footprint import parse_footprint

    start, goal = (28.5, 42.5), (50.5, 10.5)
    coarse = _planner("astar", resolution=2.0)
    assert coarse.plan(den312d, start, goal).solved and coarse.__dict__["_fused"] is None
    car = _planner("astar")
    assert car.plan(den312d, start, goal, footprint=parse_footprint("box:0.6x0.4")).solved
    assert "_fused" not in car.__dict__
    scene = navfw.create("world", "hw0-fcl")
    on_fcl = _planner("astar")
    assert on_fcl.plan(scene, (2.45, -3.55), (0.95, -1.55)).solved and on_fcl.__dict__["_fused"] is None

    class OwnSearch(type(_planner("astar"))):
        def search(self, grid, start, goal):
            self.searched = True
            return super().search(grid, start, goal)

    own = OwnSearch(diagonal_cost=SQRT2, corner_cutting=False)
    assert own.plan(den312d, start, goal).solved and own.searched
    assert fused.core_of(OwnSearch) is None and fused.core_of(type(_planner("jps"))) is fused.CORES["jps"]

    class Noted(type(_planner("astar"))):
        def annotate(self, plan, grid):
            plan.message = f"{len(plan.path)} cells of {grid.nx} x {grid.ny}"

    noted = Noted(diagonal_cost=SQRT2, corner_cutting=False)
    assert fused.core_of(Noted) is fused.CORES["astar"]                  # annotate: still fused
    assert noted.plan(den312d, start, goal).message == "52 cells of 65 x 81"
    assert type(noted.__dict__["_fused"]) is fused.FusedPlan
    assert _generic(noted, den312d, start, goal).message == "52 cells of 65 x 81"

    planner = _planner("astar")
    assert planner.plan(den312d, start, goal).solved
    made = planner.plan(den312d, start, goal)
    monkeypatch.setenv("NAVFW_GRID_CORE", "python")       # set after the FusedPlan was made
    assert fused.answer(planner, den312d, start, goal, 0.0) is None
    _same(planner.plan(den312d, start, goal), _generic(planner, den312d, start, goal))
    assert len(made.drawing.expanded) == made.stats.expanded          # drawn under python too


def test_endpoints_the_fused_call_does_not_take_get_the_generic_answers(den312d):
    planner = _planner("astar")
    start, goal = (28.5, 42.5), (50.5, 10.5)
    for a, b in ((start, start), ((28, 42), goal), (np.array(start), goal), (start, [50.5, 10.5]),
                 ((float("nan"), 1.0), goal), (start, (float("inf"), 1.0))):
        assert fused.answer(planner, den312d, a, b, 0.0) is None
        plan = planner.plan(den312d, a, b)
        assert (plan.status, plan.message) == (_generic_or_bad(planner, den312d, a, b))
    headed = planner.plan(den312d, Pose(*start, 1.0), Pose(*goal, -2.0))     # headings ignored
    _same(headed, planner.plan(den312d, start, goal))
    floats64 = planner.plan(den312d, tuple(np.float64(v) for v in start), goal)
    _same(floats64, planner.plan(den312d, start, goal))


@pytest.mark.parametrize("name", ["astar", "jps", "theta-star", "dijkstra", "weighted-astar"])
def test_a_point_that_is_not_finite_gets_the_generic_message_for_a_disc_too(name):
    """Radius > 0 looks the endpoints up in the disc's grid first (review: NaN raised there)."""
    blocked = np.zeros((20, 20), bool)
    blocked[5:15, 10] = True
    world, planner = _world(blocked), _planner(name)
    assert planner.plan(world, (2.5, 2.5), (17.5, 17.5), radius=0.4).solved   # fused call made
    for a, b in (((float("nan"), 1.0), (17.5, 17.5)), ((2.5, 2.5), (float("inf"), 1.0))):
        plan = planner.plan(world, a, b, radius=0.4)
        assert (plan.status, plan.message) == _generic_or_bad(planner, world, a, b)
        assert "is not a finite point" in plan.message


def test_a_disc_wider_than_the_whole_grid_is_refused_with_a_message():
    """inflate once sliced past a small grid (review: ValueError on a 2 x 2 map, radius 2.5)."""
    world, planner = _world(np.array([[False, False], [False, True]])), _planner("astar")
    plan = planner.plan(world, (0.5, 0.5), (1.5, 0.5), radius=2.5)
    assert plan.status.name == "INVALID_START" and "obstacle" in plan.message
    assert "obstacle" in world.collision(Pose(0.5, 0.5), navfw.Disc(20.0))


def _generic_or_bad(planner, world, a, b) -> tuple:
    """(status, message) of Planner.plan without GridPlanner's override."""
    class Plain(type(planner)):
        fused_core = None
    plain = Plain()
    plain.params = planner.params
    plan = plain.plan(world, a, b)
    return plan.status, plan.message


def test_a_new_parameter_set_or_radius_gets_its_own_fused_plan(den312d):
    planner = _planner("astar")
    planner.plan(den312d, (28.5, 42.5), (50.5, 10.5))
    first = planner.__dict__["_fused"]
    planner.plan(den312d, (28.5, 42.5), (50.5, 10.5), radius=0.4)
    assert planner.__dict__["_fused"] is not first and planner.__dict__["_fused"].radius == 0.4
    from navfw.footprint import Disc

    as_disc = planner.plan(den312d, (28.5, 42.5), (50.5, 10.5), footprint=Disc(0.3))
    assert planner.__dict__["_fused"].radius == 0.3                   # a Disc footprint: fused
    _same(as_disc, _generic(planner, den312d, (28.5, 42.5), (50.5, 10.5), 0.3))
    planner.params = dataclasses.replace(planner.params, max_expansions=3)
    assert planner.plan(den312d, (28.5, 42.5), (50.5, 10.5)).stats.expanded == 3


def test_threads_plan_in_their_own_workspaces(den312d):
    planner = _planner("jps")
    points = _points(den312d, 12, 4)[:12]
    pairs = list(zip(points[::2], points[1::2]))
    expected = [planner.plan(den312d, a, b) for a, b in pairs]
    got: dict[int, list[Plan]] = {}

    def work(k: int) -> None:
        got[k] = [planner.plan(den312d, a, b) for _ in range(20) for a, b in pairs][-len(pairs):]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for plans in got.values():
        for a, b in zip(plans, expected):
            _same(a, b)


def test_plans_built_directly_equal_the_dataclass_built_ones():
    from navfw.grid.grid_plans import plan_of

    drawing = navfw.types.PlanDrawing()
    path = np.zeros((2, 2))
    made = plan_of(PlanStatus.SOLVED, path, 1.5, 4, drawing, "m", 0.25, 0.125)
    plain = Plan(PlanStatus.SOLVED, path, 1.5, PlanStats(expanded=4, time_s=0.25, collision_checks=32,
                                                         collision_time_s=0.125), drawing, "m")
    assert made == plain and made.stats == plain.stats
    assert set(made.stats.__dict__) == {f.name for f in dataclasses.fields(PlanStats)}
    assert set(made.__dict__) == {f.name for f in dataclasses.fields(Plan)}
    assert made.stats.extra is not plan_of(PlanStatus.SOLVED, path, 1.5, 4, drawing, "", 0, 0).stats.extra


def test_the_fused_slots_are_the_kernels():
    from navfw.grid import plan_steps, resumable

    assert fused._S_EXPANDED == resumable.S_EXPANDED
    assert (fused._S_PLAN, fused._S_GOAL) == (plan_steps.S_PLAN, plan_steps.S_GOAL)
    assert plan_steps.S_GOAL < 8                       # inside every workspace's st array


def test_warm_up_loads_the_fused_call_and_a_plan_reports_no_compile(den312d):
    planner = _planner("theta-star")
    planner.warm_up(den312d)
    plan = planner.plan(den312d, (28.5, 42.5), (50.5, 10.5))
    assert plan.solved and "compile_s" not in plan.stats.extra
    assert 0.0 <= plan.stats.collision_time_s <= plan.stats.time_s < 1.0
    assert math.isclose(plan.cost, _generic(planner, den312d, (28.5, 42.5), (50.5, 10.5)).cost)


def test_auto_mode_on_a_small_grid_without_numba_takes_the_reference(monkeypatch, den312d):
    monkeypatch.setenv("NAVFW_GRID_CORE", "auto")
    monkeypatch.setattr(core_choice, "wants_compiled", lambda cells: False)
    planner = _planner("astar")
    assert planner.plan(den312d, (28.5, 42.5), (50.5, 10.5)).solved
    assert planner.__dict__["_fused"] is None
