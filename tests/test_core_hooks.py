"""Capabilities by hooks: what a plugin can do follows from what its class overrides, never from
probing for attributes, world types or parameter names."""

from __future__ import annotations

import ast
import dataclasses
from pathlib import Path

import pytest

import navfw
from navfw.interfaces import RobotParams, World
from navfw.layers import installed_site, module_files


def test_a_planner_models_its_robot_when_it_overrides_use_robot():
    assert not navfw.create("planner", "astar").models_robot
    for name in ("hybrid-astar", "lattice", "rrtstar", "control-rrt"):
        assert navfw.create("planner", name).models_robot, name
    navfw.create("planner", "astar").use_robot(navfw.create("robot", "bicycle"))   # a no-op


def test_robot_params_give_the_robots_turning_radius_unless_the_planner_has_one():
    bicycle = navfw.create("robot", "bicycle")
    assert bicycle.turning_radius > 0
    assert navfw.create("planner", "hybrid-astar").robot_params(bicycle) == {
        "turning_radius": bicycle.turning_radius}
    assert navfw.create("planner", "hybrid-astar", turning_radius=2.0).robot_params(bicycle) == {}
    assert navfw.create("planner", "rrtstar").robot_params(bicycle) == {
        "turning_radius": bicycle.turning_radius}
    assert navfw.create("planner", "hybrid-astar").robot_params(navfw.create("robot", "unicycle")) == {}
    assert navfw.create("planner", "astar").robot_params(bicycle) == {}


def test_the_run_records_the_turning_radius_the_planner_took_from_the_robot():
    from navfw.pipeline import PluginChoice, RunConfig, build

    p = build(RunConfig(planner=PluginChoice("hybrid-astar"), robot=PluginChoice("bicycle"),
                        controller=PluginChoice("pure-pursuit"), case="fine-c"))
    assert p.planner.params.turning_radius == pytest.approx(p.robot.turning_radius)
    assert p.planner.robot is p.robot
    kept = build(RunConfig(planner=PluginChoice("hybrid-astar", {"turning_radius": 1.5}),
                           robot=PluginChoice("bicycle"), controller=PluginChoice("pure-pursuit"),
                           case="fine-c"))
    assert kept.planner.params.turning_radius == 1.5


def test_short_plan_advice_comes_from_the_planner():
    assert navfw.create("planner", "control-rrt").short_plan_advice() == "a smaller planner.goal_tolerance"
    assert navfw.create("planner", "control-sst").short_plan_advice() == "a smaller planner.goal_tolerance"
    assert navfw.create("planner", "astar").short_plan_advice() == ""


def test_robots_say_whether_they_reverse_and_where_they_head():
    assert navfw.create("robot", "unicycle").can_reverse
    assert not navfw.create("robot", "bicycle").can_reverse
    assert navfw.create("robot", "bicycle", reverse=True).can_reverse
    assert navfw.create("robot", "diffdrive", heading=0.5).heading == 0.5


def test_speed_limits_are_a_robot_hook_the_control_planners_read():
    """The control planners' command bounds come from `speed_limits`: unchanged by default,
    the wheels' caps for differential drive, whatever an overriding robot says."""
    from navfw.ompl.control import limits_of

    unicycle = navfw.create("robot", "unicycle")
    assert unicycle.speed_limits(0.7, 2.0) == (0.7, 2.0)
    diff = navfw.create("robot", "diffdrive", wheel_speed_max=5.0, wheel_radius=0.04, track=0.2)
    rim = 5.0 * 0.04
    assert diff.speed_limits(0.5, 1.5) == (rim, 1.5)
    assert diff.speed_limits(0.5, 9.0) == (rim, 2.0 * rim / 0.2)
    limits = limits_of(diff, None, None, False, 1, 10)
    assert (limits.v_min, limits.v_max, limits.w_max) == (0.0, rim, 1.5)
    planner_set = limits_of(diff, 0.4, 3.0, False, 1, 10)      # the planner's own caps stand
    assert (planner_set.v_max, planner_set.w_max) == (0.4, 3.0)

    class Slow(type(unicycle)):
        def speed_limits(self, v: float, w: float) -> tuple[float, float]:
            return min(v, 0.1), min(w, 0.3)

    slow = limits_of(Slow(), None, None, True, 1, 10)
    assert (slow.v_min, slow.v_max, slow.w_max) == (-0.1, 0.1, 0.3)


def test_a_robots_own_speed_caps_come_from_its_hook_not_its_parameter_names():
    from navfw.ompl.control import limits_of

    capped = navfw.create("robot", "unicycle", v_max=0.3, w_max=0.9)
    assert capped.speed_caps() == (0.3, 0.9)
    limits = limits_of(capped, None, None, False, 1, 10)
    assert (limits.v_max, limits.w_max) == (0.3, 0.9)
    assert navfw.create("robot", "bicycle", v_max=0.4).speed_caps() == (0.4, None)

    class NamedLikeACap(type(capped)):      # parameters named v_max alone cap nothing
        def speed_caps(self):
            return None, None

    plain = limits_of(NamedLikeACap(v_max=0.3, w_max=0.9), None, None, False, 1, 10)
    assert (plain.v_max, plain.w_max) == (0.5, 1.5)


@pytest.mark.parametrize("name", ["unicycle", "diffdrive", "bicycle"])
def test_every_built_in_robot_declares_the_robot_parameter_base(name):
    cls = navfw.load("robot", name)
    assert issubclass(cls.Params, RobotParams)
    shared = {f.name for f in dataclasses.fields(RobotParams)}
    assert shared == {"dt", "heading", "radius", "footprint"}
    robot = cls(dt=0.05, radius=0.2, heading=1.0)
    assert (robot.dt, robot.radius, robot.heading) == (0.05, 0.2, 1.0)


def test_grid_worlds_say_their_occupancy_covers_cells_and_give_their_terrain_pieces():
    hw0 = navfw.create("world", "hw0", terrain="0,0,1,1:3")
    assert hw0.occupancy_covers_cells and World.occupancy_covers_cells.fget(hw0) is False
    pieces = hw0.terrain_pieces()
    assert pieces.kind == "grid" and pieces.grid.cost.max() == 3.0
    assert navfw.create("world", "hw0").terrain_pieces() is None          # no cost layer
    scene = navfw.create("world", "scene", file=str(Path(__file__).parent.parent
                                                    / "examples/scenes/door.toml"))
    assert not scene.occupancy_covers_cells


def _planner_engine_files() -> list[tuple[str, Path]]:
    files = module_files(installed_site())
    chosen = ("navfw.grid.", "navfw.se2.", "navfw.ompl.", "navfw.control.", "navfw.planners.")
    return sorted((name, path) for name, (path, _) in files.items() if name.startswith(chosen))


@pytest.mark.parametrize("module, path", _planner_engine_files(), ids=lambda v: str(v).rpartition(".")[2])
def test_planners_probe_neither_attributes_nor_world_types(module, path):
    """No hasattr(robot, ...)-style probes (capabilities are hooks), no isinstance checks on
    World classes."""
    world_classes = {"World", "GridWorld", "FclWorld", "SceneWorld", "Hw0World", "MovingAIWorld"}
    plugins = {"robot", "world", "planner", "controller", "estimator"}     # hasattr on these: a probe
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)):
            continue
        if node.func.id == "isinstance" and len(node.args) == 2:
            named = {n.id if isinstance(n, ast.Name) else getattr(n, "attr", "")
                     for n in ast.walk(node.args[1])}
            assert not named & world_classes, f"{module}:{node.lineno} checks a world's type"
        if node.func.id in ("hasattr", "getattr") and len(node.args) >= 2 \
                and isinstance(node.args[1], ast.Constant):
            probed = node.args[0]
            owner = probed.id if isinstance(probed, ast.Name) else getattr(probed, "attr", "")
            assert not (node.func.id == "hasattr" and owner in plugins), \
                f"{module}:{node.lineno} probes {owner} for {node.args[1].value!r}"
            assert node.args[1].value not in ("use_robot", "turning_radius", "reverse", "heading",
                                              "goal_tolerance", "wheel_targets", "speed_limits"), \
                f"{module}:{node.lineno} probes for {node.args[1].value!r}"
