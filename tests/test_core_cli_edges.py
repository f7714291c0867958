"""Edge cases a newcomer hits at the CLI: negative coordinates, conflicting flags, bad --out,
start == goal, unused plugins in plan mode, malformed result files. Each is one line, the
documented exit code, no traceback."""

from __future__ import annotations

import json

import pytest

import navfw
from navfw import errors
from navfw.cli import main


def cli(capsys, *args):
    """Run `navfw ARGS` in-process; returns (exit code, stdout, stderr)."""
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(err: str, needle: str) -> None:
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err
    assert needle in err, err


def test_negative_coordinates_are_values_not_options(capsys, tmp_path):
    # hw0's coarse-c starts at (-0.5, 5.5): argparse used to read '-0.5,5.5' as an unknown option.
    code, out, err = cli(capsys, "run", "--start", "-0.5,5.5", "--goal", "-1.5,-5.5", "--no-save")
    assert code == 0, err
    assert "(-0.5, 5.5) -> (-1.5, -5.5)" in out
    code, _, err = cli(capsys, "run", "--controller", "p", "--perturb", "-3:0,1", "--no-save")
    assert code == 2
    one_line_error(err, "--perturb: '-3:0,1'")


def test_case_and_start_goal_together_is_a_conflict(capsys):
    code, out, err = cli(capsys, "run", "--case", "fine-b", "--start", "1,1", "--goal", "2,2", "--no-save")
    assert code == 2 and out == ""
    one_line_error(err, "either --case or --start/--goal")


def test_out_that_is_a_file_fails_before_the_run(capsys, tmp_path):
    blocker = tmp_path / "taken"
    blocker.write_text("not a folder")
    code, out, err = cli(capsys, "run", "--out", str(blocker))
    assert code == 2 and "status" not in out
    one_line_error(err, "exists and is not a directory")
    code, out, err = cli(capsys, "run", "--out", str(blocker / "sub"))
    assert code == 2
    one_line_error(err, "cannot create the folder")
    exp = tmp_path / "exp.toml"
    exp.write_text('seeds = 1\n[[worlds]]\nname = "hw0"\nqueries = [{ cases = ["fine-a"] }]\n'
                   '[[planners]]\nname = "astar"\n')
    code, out, err = cli(capsys, "bench", str(exp), "--out", str(blocker), "-j", "1")
    assert code == 2
    one_line_error(err, "exists and is not a directory")


# Start equal to goal gives every planner the one-point plan: a conformance check
# (navfw.testing.planners), run for every built-in planner by tests/test_kit_conformance.py.


def test_start_equal_to_goal_inside_an_obstacle_is_still_invalid():
    world = navfw.create("world", "hw0")
    plan = navfw.create("planner", "astar").plan(world, (1.78, -2.44), (1.78, -2.44))
    assert plan.status.value == "invalid_start"


def test_plan_mode_refuses_a_controller_or_estimator_it_would_ignore(capsys):
    code, _, err = cli(capsys, "run", "--set", "estimator.particles=5", "--no-save")
    assert code == 2
    one_line_error(err, "estimator 'truth' would be ignored")
    code, _, err = cli(capsys, "run", "--controller", "p", "--mode", "plan", "--no-save")
    assert code == 2
    one_line_error(err, "controller 'p' would be ignored")


def test_plan_mode_summary_does_not_pretend_the_robot_drove(capsys):
    code, out, _ = cli(capsys, "run", "--set", "robot.radius=0.05", "--no-save")
    assert code == 0
    assert "not driven in plan mode; footprint disc:0.05)" in out
    assert "simulated" not in out and "goal error" not in out
    code, out, _ = cli(capsys, "run", "--set", "robot.footprint=box:0.3x0.2", "--start", "1,1,0",
                       "--goal", "4,4", "--no-save")
    assert code == 0
    assert "not driven in plan mode; footprint box:0.3x0.2)" in out


@pytest.mark.parametrize("content,needle", [
    ({"schema_version": "x"}, "schema_version 'x' is not an integer"),
    ({"schema_version": 1}, "no recorded `inputs`"),
])
def test_plot_of_a_malformed_result_is_one_line(capsys, tmp_path, content, needle):
    path = tmp_path / "r.json"
    path.write_text(json.dumps(content))
    code, _, err = cli(capsys, "plot", str(path))
    assert code == 2
    one_line_error(err, needle)


def test_plot_out_with_an_unknown_picture_type_fails_before_drawing(capsys, tmp_path):
    code, _, _ = cli(capsys, "run", "--case", "coarse-a", "--out", str(tmp_path / "run"))
    assert code == 0
    code, _, err = cli(capsys, "plot", str(tmp_path / "run" / "result.json"), "--out", str(tmp_path / "p.txt"))
    assert code == 2
    one_line_error(err, "the picture must end in .png")
    code, out, err = cli(capsys, "plot", str(tmp_path / "run" / "result.json"), "--out",
                         str(tmp_path / "new" / "p.svg"))
    assert code == 0, err
    assert (tmp_path / "new" / "p.svg").stat().st_size > 1000


def test_unknown_parameter_message_reads_as_a_sentence():
    with pytest.raises(errors.ParameterError) as info:
        navfw.create("planner", "astar", heuristc="zero")
    text = str(info.value)
    assert "did you mean 'heuristic'? Valid: time_limit" in text and "?." not in text
    with pytest.raises(errors.ParameterError, match=r"has no parameter 'zzz'\. Valid: "):
        navfw.create("planner", "astar", zzz=1)


def test_a_directory_given_as_a_movingai_map_is_bad_input(capsys, tmp_path):
    code, _, err = cli(capsys, "run", "--world", "movingai", "--set", f"world.file={tmp_path}",
                       "--start", "1,1", "--goal", "2,2", "--no-save")
    assert code == 2  # was exit 1: "planner 'astar' raised IsADirectoryError"
    one_line_error(err, "is a directory, not a file")


def test_case_on_a_world_without_cases_says_so(capsys, tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text("bounds = [0.0, 4.0, 0.0, 4.0]\n")
    code, _, err = cli(capsys, "run", "--world", "scene", "--set", f"world.file={scene}",
                       "--case", "fine-a", "--no-save")
    assert code == 2
    one_line_error(err, "world 'scene' has no built-in cases (so no case 'fine-a')")


@pytest.mark.parametrize("perturb,needle", [
    ("15:100,100", "where it hits the bounds"),       # was "put the robot inside the bounds"
    ("15:0.43,-0.09", "where it hits landmark 7"),
])
def test_a_perturbation_into_a_collision_says_where_and_what(capsys, perturb, needle):
    code, out, _ = cli(capsys, "run", "--controller", "p", "--perturb", perturb, "--no-save")
    assert code == 1
    status = out.splitlines()[0]
    assert status.startswith("status        collision") and needle in status, status
    assert "inside the bounds" not in status


def test_show_prints_an_empty_default_visibly(capsys):
    code, out, _ = cli(capsys, "show", "world", "movingai")
    assert code == 0
    line = next(l for l in out.splitlines() if l.strip().startswith("file "))
    assert 'default ""' in line


@pytest.mark.parametrize("line,needle", [
    ('{"a": 1}', "line 1 is not a navfw run record (no id, world"),
    ("[1]", "line 1 is not a navfw run record (not a JSON object)"),
])
def test_report_only_on_foreign_jsonl_is_bad_input(capsys, tmp_path, line, needle):
    (tmp_path / "runs.jsonl").write_text(line + "\n")
    code, _, err = cli(capsys, "bench", "--report-only", "--out", str(tmp_path), "--no-plots")
    assert code == 2  # was an internal error (KeyError / TypeError)
    one_line_error(err, needle)


def test_fixed_choices_are_shown_as_the_user_types_them():
    with pytest.raises(errors.ParameterError, match=r"diagonal_cost: 1 is not one of sqrt2$"):
        navfw.create("planner", "theta-star", diagonal_cost=1)
    with pytest.raises(errors.ParameterError, match=r"corner_cutting: true is not one of false$"):
        navfw.create("planner", "jps", corner_cutting=True)


@pytest.mark.parametrize("args,needle", [
    (["run", "--animate-fps", "5", "--no-save"], "--animate-fps shapes an animation: add --animate"),
    (["run", "--no-save", "--out", "somewhere"], "--no-save writes nothing, --out says where"),
])
def test_flags_that_would_be_ignored_are_refused(capsys, tmp_path, monkeypatch, args, needle):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, *args)
    assert code == 2 and out == ""
    one_line_error(err, needle)
    assert not (tmp_path / "somewhere").exists()


def test_driving_flags_in_a_plan_only_run_are_refused(capsys):
    code, out, err = cli(capsys, "run", "--perturb", "15:0,-1.2", "--max-time", "5", "--no-save")
    assert code == 2 and out == ""
    one_line_error(err, "--perturb, --max-time only matter when the robot drives")
    code, out, err = cli(capsys, "run", "--perturb", "15:0,-1.2", "--no-save")
    assert code == 2 and out == ""
    one_line_error(err, "--perturb only matters when the robot drives: add --controller NAME "
                   "(e.g. p), or drop it")
    code, out, _ = cli(capsys, "run", "--mode", "follow", "--max-time", "500", "--no-save")
    assert code == 0 and "robot         unicycle + p" in out


def _broken_copy(tmp_path, capsys, edit):
    code, _, _ = cli(capsys, "run", "--case", "coarse-a", "--out", str(tmp_path / "run"))
    assert code == 0
    data = json.loads((tmp_path / "run" / "result.json").read_text())
    edit(data)
    path = tmp_path / "broken.json"
    path.write_text(json.dumps(data))
    return str(path)


@pytest.mark.parametrize("edit,plot_needle,replay_needle", [
    (lambda d: d["plan"].update(path="x"), "malformed result.json", None),
    (lambda d: d["plan"].update(status="weird"), "'weird' is not a valid PlanStatus", None),
    (lambda d: d["inputs"].update(start="x", case=None), "malformed result.json",
     "its `inputs` are incomplete or malformed"),
])
def test_malformed_fields_of_a_result_are_bad_input_for_plot_and_replay(
        tmp_path, capsys, edit, plot_needle, replay_needle):
    path = _broken_copy(tmp_path, capsys, edit)
    code, _, err = cli(capsys, "plot", path, "--out", str(tmp_path / "p.png"))
    assert code == 2
    one_line_error(err, plot_needle)
    code, out, err = cli(capsys, "run", "--replay", path)
    assert "Traceback" not in err and "internal error" not in err
    if replay_needle:
        assert code == 2
        one_line_error(err, replay_needle)
    else:
        assert code == 1 and "DIFFERS" in out   # a replay says what does not match


def test_compare_on_a_world_without_cases_says_what_to_do(capsys, tmp_path):
    code, _, err = cli(capsys, "compare", "--world", "movingai", "--out", str(tmp_path / "c"))
    assert code == 2  # it used to suggest --set, which compare does not have
    one_line_error(err, "world 'movingai' has none (worlds with cases: hw0")
    assert "--set" not in err


def test_a_colliding_start_pose_is_its_one_line_and_nothing_else(capsys, tmp_path):
    out_dir = tmp_path / "never"
    code, out, err = cli(capsys, "run", "--start", "0,0,0", "--goal", "4,4",
                         "--set", "robot.footprint=box:0.6x0.4", "--out", str(out_dir))
    assert code == 2
    one_line_error(err, "start (0, 0) is inside landmark 14")
    assert out == "" and not out_dir.exists()


def test_a_drive_stuck_short_of_the_goal_on_a_region_plan_names_the_threshold(capsys):
    # control planners end within goal_tolerance (0.3 m here) of the goal; hw0 wants 5 mm
    code, out, _ = cli(capsys, "run", "--planner", "control-rrt", "--robot", "bicycle",
                       "--controller", "pose-pursuit", "--set", "planner.iterations=3000",
                       "--set", "planner.time_limit=60",      # the iterations end it, not the load
                       "--set", "planner.goal_tolerance=0.3", "--mode", "follow", "--no-save",
                       "--set", "controller.loop_attempts=0")    # (a re-approach loop reaches it)
    status = out.splitlines()[0]         # seed 0: the plan ends 0.204 m short, the drive 0.1425 m
    assert code == 1 and "stuck" in status
    assert "the plan itself ends 0.2040 m from the goal" in status
    assert ("(planner 'control-rrt' stops within its goal region). Remedies: a smaller "
            "planner.goal_tolerance; or --goal-threshold 0.143 or more") in status
