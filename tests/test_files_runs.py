"""Runs from files: scenario TOML files (and their errors), --replay, and `navfw plot`."""

from __future__ import annotations

import json

import numpy as np
import pytest

from navfw.cli import main

HEADLINE = ["--planner", "astar-online", "--controller", "p", "--world", "hw0", "--perturb", "15:0,-1.2"]


def run_cli(capsys, argv):
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def saved(out_dir):
    return json.loads((out_dir / "result.json").read_text())


# ------------------------------------------------------------------------------------ replay

def test_replay_reproduces_a_noisy_run_bit_for_bit(tmp_path, capsys):
    first = tmp_path / "first"
    code, _, _ = run_cli(capsys, ["run", *HEADLINE, "--seed", "7", "--out", str(first)])
    assert code == 0
    recorded = saved(first)
    assert recorded["inputs"]["robot"]["params"]["noise"] > 0
    code, out, _ = run_cli(capsys, ["run", "--replay", str(first / "result.json"),
                                    "--out", str(tmp_path / "again")])
    assert code == 0 and "matched" in out
    again = saved(tmp_path / "again")
    # Independent of the replay's own comparison: the files agree exactly.
    assert np.array_equal(np.array(recorded["trajectory"]), np.array(again["trajectory"]))
    assert recorded["plan"]["path"] == again["plan"]["path"]
    assert recorded["replan_log"] == again["replan_log"] and recorded["replan_log"]
    # ... and the noise matters: another seed drives differently, so the check can fail.
    code, _, _ = run_cli(capsys, ["run", *HEADLINE, "--seed", "8", "--out", str(tmp_path / "other")])
    assert not np.array_equal(np.array(recorded["trajectory"]), np.array(saved(tmp_path / "other")["trajectory"]))


def test_the_recorded_inputs_rebuild_every_setting_of_the_config():
    from navfw.runner import PluginChoice, RunConfig, build
    from navfw.scenario import config_from_inputs

    config = RunConfig(controller=PluginChoice("p"), case="fine-a", seed=3, stall_time=60.0,
                       snapshot_every=2.0, waypoint_threshold=0.01, goal_threshold=0.02)
    pipeline = build(config)
    rebuilt = config_from_inputs(pipeline.inputs())
    # The rebuilt config spells out defaults (mode, plugins, params); compare the scalar settings.
    for name in ("case", "seed", "stall_time", "snapshot_every", "waypoint_threshold",
                 "goal_threshold", "max_time"):
        assert getattr(rebuilt, name) == getattr(config, name), name
    assert rebuilt.mode == pipeline.mode


def test_replay_says_when_the_outcome_differs(tmp_path, capsys):
    out_dir = tmp_path / "r"
    run_cli(capsys, ["run", *HEADLINE, "--seed", "2", "--out", str(out_dir)])
    data = saved(out_dir)
    data["trajectory"][500][1] += 1e-12          # one coordinate, one ulp-ish nudge
    tampered = tmp_path / "tampered.json"
    tampered.write_text(json.dumps(data))
    code, out, _ = run_cli(capsys, ["run", "--replay", str(tampered)])
    assert code == 1 and "DIFFERS" in out and "trajectory" in out and "row 500" in out
    data = saved(out_dir)
    data["inputs"]["seed"] = 3                    # a different recorded seed: a different run
    tampered.write_text(json.dumps(data))
    code, out, _ = run_cli(capsys, ["run", "--replay", str(tampered)])
    assert code == 1 and "DIFFERS" in out


def test_replay_rejects_run_flags_and_bad_files(tmp_path, capsys):
    out_dir = tmp_path / "r"
    run_cli(capsys, ["run", "--out", str(out_dir)])
    code, _, err = run_cli(capsys, ["run", "--replay", str(out_dir / "result.json"), "--seed", "3"])
    assert code == 2 and "--seed" in err
    (tmp_path / "junk.json").write_text("{")
    code, _, err = run_cli(capsys, ["run", "--replay", str(tmp_path / "junk.json")])
    assert code == 2 and "junk.json" in err and len(err.strip().splitlines()) == 1


# --------------------------------------------------------------------------------- scenarios

SCENARIO = """
planner = "astar-online"
controller = "p"
case = "fine-a"
seed = 7
perturb = {after = 15, dx = 0.0, dy = -1.2}

[world]
name = "hw0"
params = {inflation = 0.3, cell_size = 0.1}

[robot]
name = "unicycle"
params = {noise = 0.05}
"""


def test_scenario_gives_the_same_run_as_flags(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(f'out = "{tmp_path / "from-file"}"\n' + SCENARIO)
    assert run_cli(capsys, ["run", str(path)])[0] == 0
    flags = ["run", *HEADLINE, "--seed", "7", "--set", "robot.noise=0.05", "--case", "fine-a",
             "--out", str(tmp_path / "from-flags")]
    assert run_cli(capsys, flags)[0] == 0
    a, b = saved(tmp_path / "from-file"), saved(tmp_path / "from-flags")
    assert a["inputs"] == b["inputs"]
    assert a["trajectory"] == b["trajectory"]


def test_flags_override_the_scenario(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(SCENARIO)
    out = tmp_path / "o"
    code, _, _ = run_cli(capsys, ["run", str(path), "--seed", "9", "--set", "world.inflation=0.2",
                                  "--start", "0.5,-1.5", "--goal", "0.5,1.5", "--out", str(out)])
    assert code == 0
    inputs = saved(out)["inputs"]
    assert inputs["seed"] == 9
    assert inputs["world"]["params"]["inflation"] == 0.2
    assert inputs["robot"]["params"]["noise"] == 0.05          # kept from the file
    assert inputs["case"] is None and inputs["start"] == [0.5, -1.5]
    assert inputs["perturb"] == [15, 0.0, -1.2]
    # Another world on the command line drops the file's world parameters.
    code, _, err = run_cli(capsys, ["run", str(path), "--world", "nosuchworld", "--no-save"])
    assert code == 2 and "nosuchworld" in err


def test_scenario_paths_are_relative_to_the_file(tmp_path, capsys, monkeypatch):
    from tests.test_files_maps import write_map, corridor_pixels, cell_centre, H
    maps = tmp_path / "maps"
    maps.mkdir()
    write_map(maps, corridor_pixels(), name="office")
    (maps / "run.toml").write_text(
        'world = {name = "rosmap", params = {yaml = "office.yaml", inflation = 0.1}}\n'
        f"start = {list(cell_centre(6, H - 1))}\ngoal = {list(cell_centre(9, H - 1))}\n"
        'out = "result"\n')
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    code, out, _ = run_cli(capsys, ["run", str(maps / "run.toml")])
    assert code == 0, out
    data = saved(maps / "result")
    assert data["inputs"]["world"]["params"]["yaml"] == str(maps / "office.yaml")
    # The saved run replays from anywhere (the map path was recorded absolute).
    assert run_cli(capsys, ["run", "--replay", str(maps / "result" / "result.json")])[0] == 0


@pytest.mark.parametrize("text,words", [
    ('planer = "astar"\n', ["unknown key 'planer'", "did you mean 'planner'"]),
    ('[world]\nname = "hw0"\ninflation = 0.3\n', ["unknown key 'inflation'", "params"]),
    ('start = [1, "a"]\ngoal = [0, 0]\n', ["start", "[x, y]"]),
    ('perturb = "x:1,2"\n', ["perturb"]),
    ('seed = 1.5\n', ["seed", "integer"]),
    ('[world]\nname = "hw0"\nseed = 3\n', ["unknown key 'seed'", "before the first [table]"]),
    ('max_time = -3\n', ["max_time", "positive"]),
    ('world = {name = "hw0", params = {inflashun = 1}}\n', ["inflashun", "did you mean 'inflation'"]),
    ('seed = \n', ["malformed TOML"]),
    ('mode = "drive"\n', ["unknown mode 'drive'"]),
])
def test_bad_scenarios_give_one_clear_line(tmp_path, capsys, text, words):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    code, _, err = run_cli(capsys, ["run", str(path), "--no-save"])
    assert code == 2
    assert len(err.strip().splitlines()) == 1
    for word in words:
        assert word in err


def test_missing_scenario(tmp_path, capsys):
    code, _, err = run_cli(capsys, ["run", str(tmp_path / "nope.toml")])
    assert code == 2 and "nope.toml" in err and "does not exist" in err


# ------------------------------------------------------------------------------------- plot

def test_plot_redraws_a_saved_run(tmp_path, capsys):
    from PIL import Image
    from navfw.viz.plotting import TRAJ_COLOUR

    out_dir = tmp_path / "r"
    run_cli(capsys, ["run", *HEADLINE, "--out", str(out_dir)])
    code, out, _ = run_cli(capsys, ["plot", str(out_dir / "result.json"), "--out", str(tmp_path / "again.png")])
    assert code == 0 and "again.png" in out
    redrawn = np.asarray(Image.open(tmp_path / "again.png").convert("RGB")).astype(int)
    live = np.asarray(Image.open(out_dir / "plot.png").convert("RGB")).astype(int)
    red = np.array([int(TRAJ_COLOUR[i:i + 2], 16) for i in (1, 3, 5)])
    assert (np.abs(redrawn - red).sum(axis=2) < 30).sum() > 100, "the trajectory is drawn"
    # One drawing path: the saved result redraws exactly as the live run was drawn.
    assert redrawn.shape == live.shape and np.array_equal(redrawn, live)
    # A plan-only run has no trajectory to draw.
    run_cli(capsys, ["run", "--out", str(tmp_path / "p")])
    run_cli(capsys, ["plot", str(tmp_path / "p" / "result.json"), "--out", str(tmp_path / "p.png")])
    plain = np.asarray(Image.open(tmp_path / "p.png").convert("RGB")).astype(int)
    assert (np.abs(plain - red).sum(axis=2) < 30).sum() < 20
    # Default output: next to the result.
    assert run_cli(capsys, ["plot", str(out_dir / "result.json")])[0] == 0
    assert (out_dir / "result.png").is_file()


def test_plot_of_a_missing_file(tmp_path, capsys):
    code, _, err = run_cli(capsys, ["plot", str(tmp_path / "none.json")])
    assert code == 2 and "none.json" in err


def test_the_office_example_runs(tmp_path, capsys, monkeypatch):
    from pathlib import Path
    example = Path(__file__).resolve().parent.parent / "examples" / "office" / "office.toml"
    monkeypatch.chdir(tmp_path)
    code, out, _ = run_cli(capsys, ["run", str(example), "--no-save"])
    assert code == 0 and "status        reached" in out
