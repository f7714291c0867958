"""The new grid planners and terrain through the command line (exit codes, result.json)."""

from __future__ import annotations

import json

import pytest

from navfw.cli import main


@pytest.mark.parametrize("planner", ["dijkstra", "weighted-astar", "theta-star", "jps", "dstar-lite"])
def test_each_planner_plans_hw0(planner, tmp_path):
    assert main(["run", "--planner", planner, "--world", "hw0", "--out", str(tmp_path)]) == 0
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["status"] == "planned"
    if planner == "weighted-astar":
        assert result["plan"]["stats"]["suboptimality_bound"] == 2.0


def test_dstar_lite_drives_hw0_with_terrain(tmp_path):
    code = main(["run", "--planner", "dstar-lite", "--controller", "p", "--world", "hw0",
                 "--case", "fine-c", "--set", "planner.sensor_range=0.5",
                 "--set", "world.terrain=-0.5,2,1,3:3", "--out", str(tmp_path)])
    assert code == 0
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["status"] == "reached"
    assert (tmp_path / "plot.png").stat().st_size > 10000


@pytest.mark.parametrize("args,message", [
    (["--set", "world.terrain=1,2,3:4"], "x0,y0,x1,y1:cost"),
    (["--planner", "jps", "--set", "world.terrain=1,-3,2,-1:3"], "uniform cost"),
    (["--planner", "jps", "--set", "planner.corner_cutting=true"], "corner_cutting"),
    (["--planner", "weighted-astar", "--set", "planner.epsilon=0.5"], "epsilon"),
])
def test_bad_input_is_one_line_and_exit_2(args, message, capsys):
    assert main(["run", "--world", "hw0", "--no-save", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1
