"""Reliability of `navfw run`: named plugin failures, the wall-clock limit, collision numbers,
non-finite parameters and states, writability checked first, outputs written atomically."""

from __future__ import annotations

import json
import os
import resource
import signal
import subprocess
import sys

import pytest

from navfw.cli import main
from tests import reliab_plugins


def test_a_world_raising_inside_the_planners_collision_query_is_blamed_on_the_world(monkeypatch, capsys, register):
    reliab_plugins.install(register)
    code = main(["run", "--world", "test-broken-sensor", "--planner", "test-querying", "--no-save"])
    err = capsys.readouterr().err.strip()
    assert code == 1 and err.count("\n") == 0
    assert "world 'test-broken-sensor' raised RuntimeError: collision sensor cable unplugged" in err
    assert "planner" not in err.split("raised")[0] and "--debug" in err


def test_a_raising_controller_is_named(monkeypatch, capsys, register):
    reliab_plugins.install(register)
    code = main(["run", "--controller", "test-raising", "--no-save"])
    err = capsys.readouterr().err.strip()
    assert code == 1 and "internal error" not in err
    assert "controller 'test-raising' raised ZeroDivisionError: gain schedule divided by zero" in err
    assert "--debug" in err


def test_run_has_a_wall_clock_limit(monkeypatch, capsys, tmp_path, register):
    reliab_plugins.install(register)
    import time
    started = time.monotonic()
    code = main(["run", "--planner", "test-sleeper", "--timeout", "0.5", "--out", str(tmp_path / "o")])
    out = capsys.readouterr().out
    assert code == 1 and time.monotonic() - started < 10
    assert out.startswith("status        timeout") and "--timeout" in out
    assert not (tmp_path / "o").exists()          # the failed run left no empty folder
    assert main(["run", "--timeout", "-1", "--no-save"]) == 2


@pytest.mark.slow
def test_a_planner_ignoring_its_time_limit_is_stopped_after_the_grace(capsys, tmp_path, register):
    """test-sleeper never returns; with time_limit 0.5 s the planning phase ends at 0.5 s + the
    documented grace (status timeout, saying so), not at --timeout's 600 s; the run's own
    --timeout still works around it (re-armed after the plan)."""
    import time

    from navfw.runner import PLAN_GRACE_S

    reliab_plugins.install(register)
    started = time.monotonic()
    code = main(["run", "--planner", "test-sleeper", "--set", "planner.time_limit=0.5",
                 "--out", str(tmp_path / "o")])
    took = time.monotonic() - started
    out = capsys.readouterr().out
    assert code == 1 and 0.5 + PLAN_GRACE_S <= took < 0.5 + PLAN_GRACE_S + 60, (code, took, out)
    assert out.startswith("status        timeout")
    assert "ignored its time_limit of 0.5 s: stopped after 0.5 + 5 s grace" in out
    saved = json.loads((tmp_path / "o" / "result.json").read_text())
    assert saved["status"] == "timeout" and saved["plan"]["time_s"] >= 5.5
    import signal
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)     # nothing left armed


def test_a_collision_run_records_time_steps_and_distance_at_the_collision(tmp_path, capsys):
    out = tmp_path / "o"
    code = main(["run", "--controller", "p", "--set", "controller.pv=1e308", "--set",
                 "controller.pw=1e308", "--out", str(out)])
    text = capsys.readouterr().out
    assert code == 1 and text.startswith("status        collision")
    d = json.loads((out / "result.json").read_text())
    traj = d["trajectory"]
    assert d["status"] == "collision"
    assert d["sim_time"] == pytest.approx(traj[-1][0]) == pytest.approx(d["collision"]["t"])
    assert d["steps"] == len(traj) - 1
    assert traj[-1][1:3] == pytest.approx([d["collision"]["x"], d["collision"]["y"]])
    assert f"simulated     {d['sim_time']:.1f} s, {d['steps']} steps" in text


def test_the_plot_marks_the_collision_point(tmp_path):
    from navfw.runner import RunConfig, PluginChoice, run
    from navfw.viz import plotting

    calls = {}
    real = plotting.draw_collision

    def spy(ax, collision):
        calls["at"] = (collision["x"], collision["y"])
        real(ax, collision)

    result = run(RunConfig(controller=PluginChoice("p", {"pv": 1e308, "pw": 1e308})))
    assert result.status == "collision"
    plotting.draw_collision = spy
    try:
        plotting.plot_result(result, tmp_path / "plot.png")
    finally:
        plotting.draw_collision = real
    assert calls["at"] == (result.collision["x"], result.collision["y"])


def test_non_finite_parameters_are_refused(capsys):
    assert main(["run", "--controller", "p", "--set", "robot.heading=inf", "--no-save"]) == 2
    err = capsys.readouterr().err
    assert "robot 'unicycle'.heading" in err and "finite" in err
    assert main(["run", "--controller", "p", "--set", "controller.pv=nan", "--no-save"]) == 2


def test_a_diverging_state_ends_the_run_with_a_status(monkeypatch, tmp_path, capsys, register):
    reliab_plugins.install(register)
    code = main(["run", "--controller", "test-nan", "--out", str(tmp_path / "o")])
    out = capsys.readouterr().out
    assert code == 1 and out.startswith("status        diverged") and "non-finite" in out
    d = json.loads((tmp_path / "o" / "result.json").read_text())   # saved: JSON-compliant
    assert d["status"] == "diverged" and d["sim_time"] == pytest.approx(d["trajectory"][-1][0])


@pytest.mark.slow
def test_an_overflowing_state_is_diverged_with_a_strict_json_result(tmp_path):
    """Gains and limits of 1e308 overflow the state to inf: status diverged, and result.json
    is strict JSON (an overflowed mean is null), with no warning or internal error on stderr."""
    from tests.cli_helpers import navfw as navfw_cli

    proc = navfw_cli("run", "--controller", "p", "--set", "controller.pv=1e308", "--set",
                     "controller.pw=1e308", "--set", "robot.a_max=1e308", "--set",
                     "robot.alpha_max=1e308", "--out", str(tmp_path / "o"))
    assert proc.returncode == 1, proc.stderr
    assert proc.stdout.startswith("status        diverged") and proc.stderr == ""
    assert "e+307" in proc.stdout and "000000000" not in proc.stdout   # huge numbers stay short

    def refuse(constant):
        raise AssertionError(f"result.json holds {constant}")

    d = json.loads((tmp_path / "o" / "result.json").read_text(), parse_constant=refuse)
    assert d["status"] == "diverged" and d["metrics"]["tracking_error_mean"] is None
    assert (tmp_path / "o" / "plot.png").stat().st_size > 0


def test_debug_is_accepted_before_the_subcommand(capsys):
    assert main(["--debug", "show", "planner", "astar"]) == 0
    assert "planner astar" in capsys.readouterr().out


def test_unwritable_out_and_animate_fail_before_the_run(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["run", "--out", str(blocker / "sub")]) == 2
    assert "cannot create the folder" in capsys.readouterr().err
    (tmp_path / "movie.gif").mkdir()
    assert main(["run", "--out", str(tmp_path / "o"), "--animate", str(tmp_path / "movie.gif")]) == 2
    err = capsys.readouterr().err
    assert "--animate" in err and "directory" in err
    assert not (tmp_path / "o").exists()
    if os.path.isdir("/proc/self"):               # a folder nobody (root included) can write in
        assert main(["run", "--out", "/proc/self"]) == 2
        assert "cannot write there" in capsys.readouterr().err


def test_a_failed_command_leaves_no_empty_out_folder(tmp_path, capsys):
    out = tmp_path / "a" / "b"
    assert main(["run", "--start", "100,100", "--goal", "1,1", "--out", str(out)]) == 2
    assert not (tmp_path / "a").exists()


def _limit_file_size():
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)       # EFBIG instead of death by SIGXFSZ
    resource.setrlimit(resource.RLIMIT_FSIZE, (20_000, 20_000))


def test_a_file_size_limit_is_one_line_naming_the_file_and_no_temporary_file_stays(tmp_path):
    out = tmp_path / "o"
    proc = subprocess.run([sys.executable, "-m", "navfw.cli", "run", "--controller", "p", "--out", str(out)],
                          capture_output=True, text=True, timeout=120, preexec_fn=_limit_file_size,
                          env={**os.environ, "MPLBACKEND": "Agg"})
    err = proc.stderr.strip()
    assert proc.returncode == 1 and err.count("\n") == 0, err
    assert "result.json" in err and "EFBIG" in err and "internal error" not in err
    assert not out.exists() or [p.name for p in out.iterdir()] == []   # no result.json, no *.tmp


def test_atomic_output_keeps_the_old_file_and_removes_the_temporary_one(tmp_path):
    from navfw.files import atomic_output, write_text_atomic

    target = tmp_path / "plot.png"
    write_text_atomic(target, "old")
    with pytest.raises(KeyError):
        with atomic_output(target) as tmp:
            tmp.write_text("half a pic")
            raise KeyError("killed mid-write")
    assert target.read_text() == "old" and sorted(p.name for p in tmp_path.iterdir()) == ["plot.png"]


def test_plot_reports_an_unwritable_out_before_drawing(tmp_path, capsys):
    assert main(["run", "--out", str(tmp_path / "r")]) == 0
    capsys.readouterr()
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["plot", str(tmp_path / "r" / "result.json"), "--out", str(blocker / "p.png")]) == 2
    assert "is not a directory" in capsys.readouterr().err


def test_a_malformed_trajectory_in_a_result_file_is_named(tmp_path, capsys):
    assert main(["run", "--controller", "p", "--out", str(tmp_path / "r")]) == 0
    capsys.readouterr()
    path = tmp_path / "r" / "result.json"
    d = json.loads(path.read_text())
    d["trajectory"] = [[0, 1, 2]]
    path.write_text(json.dumps(d))
    assert main(["plot", str(path), "--out", str(tmp_path / "p.png")]) == 2
    assert "field 'trajectory'" in capsys.readouterr().err


def test_the_wall_clock_limit_also_stops_an_ompl_planner(capsys):
    import time
    started = time.monotonic()
    code = main(["run", "--planner", "rrtstar", "--set", "planner.time_limit=20",
                 "--set", "planner.iterations=none", "--timeout", "0.5",
                 "--no-save"])
    out, err = capsys.readouterr()
    assert code == 1 and out.startswith("status        timeout") and err == ""
    assert time.monotonic() - started < 10
