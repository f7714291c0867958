"""The CLI: the headline command, listing, and one clear line with exit 2 for bad input."""

from __future__ import annotations

import json

import pytest

from tests.cli_helpers import navfw


def test_headline_command_reaches_the_goal_and_writes_result_and_plot(tmp_path):
    out = tmp_path / "out"
    proc = navfw("run", "--planner", "astar-online", "--controller", "p", "--world", "hw0", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    assert "status        reached" in proc.stdout
    data = json.loads((out / "result.json").read_text())
    assert data["status"] == "reached" and data["inputs"]["case"] == "fine-a"
    assert data["inputs"]["planner"]["name"] == "astar-online"
    assert (out / "plot.png").stat().st_size > 10_000


def test_plan_only_run_and_no_save(tmp_path):
    proc = navfw("run", "--planner", "astar", "--case", "coarse-c", "--no-save", cwd=tmp_path)
    assert proc.returncode == 0 and "status        planned" in proc.stdout
    assert not (tmp_path / "navfw-out").exists()


def test_list_and_show():
    proc = navfw("list")
    assert proc.returncode == 0
    for name in ("hw0", "astar", "astar-online", "unicycle", "p", "truth"):
        assert f"  {name} " in proc.stdout
    assert "[navfw " in proc.stdout
    show = navfw("show", "planner", "astar")
    assert show.returncode == 0 and "heuristic" in show.stdout and "default auto" in show.stdout
    assert "fine-a" in navfw("show", "world", "hw0").stdout


@pytest.mark.parametrize("args,needle", [
    (["run", "--planner", "astar-onlin"], "did you mean 'astar-online'"),
    (["run", "--world", "hw1"], "unknown world 'hw1'"),
    (["run", "--case", "fine-q"], "no case 'fine-q'"),
    (["run", "--set", "planner.heuristc=zero"], "did you mean 'heuristic'"),
    (["run", "--set", "planner.heuristic=manhatan"], "did you mean 'manhattan'"),
    (["run", "--set", "world.cell_size=-1"], "out of range"),
    (["run", "--set", "world.cell_size=abc"], "not a valid float"),
    (["run", "--set", "nonsense"], "KIND.KEY=VALUE"),
    (["run", "--start", "1,a", "--goal", "1,2"], "not a point"),
    (["run", "--start", "1.78,-2.44", "--goal", "0.95,-1.55"], "landmark 7"),
    (["run", "--start", "2.45,-3.55", "--goal", "9,9"], "outside the bounds"),
    (["run", "--perturb", "x"], "--perturb"),
    (["run", "--start", "1,1"], "both --start and --goal"),
    (["show", "planer", "astar"], "unknown plugin kind 'planer'"),
    (["show", "planner", "nope"], "unknown planner 'nope'"),
])
def test_bad_input_is_one_line_exit_2_without_traceback(args, needle, tmp_path):
    extra = ["--no-save"] if args[0] == "run" else []
    proc = navfw(*args, *extra, cwd=tmp_path)
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    assert needle in proc.stderr
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_debug_shows_the_traceback(tmp_path):
    proc = navfw("run", "--planner", "nope", "--debug", cwd=tmp_path)
    assert proc.returncode != 0 and "Traceback" in proc.stderr


def test_failed_run_exits_1(tmp_path):
    # An expansion budget of 2 cannot reach the goal: timeout -> exit 1.
    proc = navfw("run", "--planner", "astar", "--set", "planner.max_expansions=2", "--no-save", cwd=tmp_path)
    assert proc.returncode == 1 and "timeout" in proc.stdout


def test_a_closed_stdout_loses_no_files(tmp_path):
    import subprocess
    import sys
    out = tmp_path / "out"
    proc = subprocess.run(f"'{sys.executable}' -m navfw.cli run --planner astar --controller p "
                          f"--out '{out}' | head -1", shell=True, capture_output=True, text=True,
                          env={**__import__("os").environ, "MPLBACKEND": "Agg"}, timeout=120)
    assert proc.stdout.startswith("status")
    assert (out / "result.json").exists() and (out / "plot.png").exists()
    assert "Traceback" not in proc.stderr
