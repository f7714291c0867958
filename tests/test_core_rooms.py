"""The split modules: interfaces beside defaults/sessions, runner beside pipeline/simulation,
the CLI namespace stopping at navfw.commands, one footprint parse per view."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import navfw


@pytest.mark.parametrize("old, new, names", [
    ("navfw.interfaces", "navfw.defaults",
     ["nice_step", "interpolate_pose", "sampled_motion_contact", "rasterise_collision",
      "validate_endpoints", "free_heading_at", "FREE_HEADINGS"]),
    ("navfw.interfaces", "navfw.sessions", ["PlanSession", "PathSession"]),
    ("navfw.runner", "navfw.pipeline",
     ["RunConfig", "PluginChoice", "Perturb", "Pipeline", "build", "problem_of", "thresholds", "MODES"]),
    ("navfw.runner", "navfw.simulation", ["Simulation", "MAX_SNAPSHOTS", "_target"]),
])
def test_old_module_names_are_the_new_homes_objects(old, new, names):
    import importlib

    old_module, new_module = importlib.import_module(old), importlib.import_module(new)
    for name in names:
        assert getattr(old_module, name) is getattr(new_module, name), name


def test_interfaces_module_defines_only_the_abstract_classes_and_their_params():
    tree = ast.parse(Path(navfw.__file__).with_name("interfaces.py").read_text())
    functions = [node.name for node in tree.body if isinstance(node, ast.FunctionDef)]
    assert functions == []
    classes = {node.name for node in tree.body if isinstance(node, ast.ClassDef)}
    assert classes == {"Plugin", "World", "PlannerParams", "Planner", "RobotParams", "Robot",
                       "Controller", "Estimator", "Metric", "Smoother"}


def test_viz_never_sees_the_argparse_namespace():
    viz = Path(navfw.__file__).with_name("viz")
    for source in sorted(viz.glob("*.py")):
        tree = ast.parse(source.read_text())
        imported = {alias.name for node in ast.walk(tree) if isinstance(node, ast.Import)
                    for alias in node.names}
        imported |= {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
        assert "argparse" not in imported, source.name


def test_a_view_parses_the_recorded_footprint_once(monkeypatch):
    import navfw.footprint
    from navfw.pipeline import PluginChoice, RunConfig
    from navfw.runner import run
    from navfw.viz.view import view_of

    result = run(RunConfig(planner=PluginChoice("astar"), controller=PluginChoice("p"),
                           robot=PluginChoice("unicycle", {"footprint": "box:0.2x0.1"}),
                           case="coarse-a"))
    data = result.to_dict()
    calls = []
    real = navfw.footprint.parse_footprint
    monkeypatch.setattr(navfw.footprint, "parse_footprint",
                        lambda text: calls.append(text) or real(text))
    view = view_of(data)
    assert calls == [data["footprint"]]
    assert view.robot_footprint == real(data["footprint"])
    assert view.footprint == pytest.approx(real(data["footprint"]).bounding_radius)


def test_animation_flags_become_typed_options():
    import argparse

    from navfw.commands.animation_flags import add_arguments, check_used, options_from_args
    from navfw.errors import BadInput
    from navfw.viz.animation_options import AnimationOptions

    parser = argparse.ArgumentParser()
    add_arguments(parser)
    args = parser.parse_args(["--animate", "x.gif", "--animate-fps", "7"])
    assert options_from_args(args, args.animate) == AnimationOptions(fps=7)
    with pytest.raises(BadInput, match="--animate-fps shapes an animation"):
        check_used(parser.parse_args(["--animate-fps", "7"]), None)
    with pytest.raises(BadInput, match=r"--animate-dpi: 5 is out of range \[10, 600\]"):
        options_from_args(parser.parse_args(["--animate-dpi", "5"]), "x.gif")


#: The test areas docs/contributing.md lists: tests/test_<area>_<what>.py.
TEST_AREAS = ("core", "grid", "se2", "ompl", "fcl", "scene", "footprint", "motion", "drive",
              "files", "bench", "metrics", "smoothers", "kit", "reliab", "speed")


def test_every_test_file_is_named_for_a_documented_area():
    """A module's tests are found from their name: tests/test_<area>_<what>.py, one of the
    areas the contributor guide lists (and it lists no area without tests)."""
    tests = Path(__file__).parent
    areas = {path.stem.split("_")[1] for path in tests.glob("test_*.py")}
    assert areas <= set(TEST_AREAS), f"test files outside the documented areas: {areas - set(TEST_AREAS)}"
    assert areas == set(TEST_AREAS), f"areas without a test file: {set(TEST_AREAS) - areas}"
    guide = (tests.parent / "docs" / "contributing.md").read_text()
    assert all(f"`{area}`" in guide for area in TEST_AREAS)
