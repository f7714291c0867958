"""The README's and the examples' driven runs reach their goal without collision, seed after
seed, with the robot's default noise (benchmarks/drive_clearance.py's commands, as a user runs
them: `navfw run ... --seed S` in a fresh process)."""

from __future__ import annotations

import importlib.util

import pytest

from tests.cli_helpers import ROOT


def _commands():
    spec = importlib.util.spec_from_file_location("drive_clearance", ROOT / "benchmarks/drive_clearance.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


DRIVE = _commands()


@pytest.mark.slow
@pytest.mark.parametrize("label, args", [(label, args) for label, args, _ in DRIVE.COMMANDS
                                         if not label.startswith("probe")])
def test_example_drives_are_collision_free(label, args):
    outcomes = {seed: DRIVE.run_once(args, seed) for seed in range(3)}
    hits = {seed: detail for seed, (status, detail) in outcomes.items() if status == "collision"}
    assert not hits, f"{label}: collided with seeds {hits}"
    assert all(status == "reached" for status, _ in outcomes.values()), outcomes


def test_the_door_scene_asks_for_an_inflation():
    """The door scene's own planning margin (its plans keep 5 cm from the walls)."""
    from navfw.scene.scenefile import load_scene

    assert (load_scene(ROOT / "examples/scenes/door.toml").inflation or 0.0) > 0.0
