"""navfw.register: a class usable by name in this process (runner, create, bench, check, show,
list), and plugin classes or instances where RunConfig/PluginChoice/create take a name."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import navfw
from navfw import Plan, PlanStatus, Planner, errors
from navfw.cli import main
from navfw.runner import PluginChoice, RunConfig

ROOT = Path(__file__).resolve().parents[1]


class Beeline(Planner):
    """Straight from start to goal, whatever is in between (a test planner)."""

    def solve(self, problem):
        path = np.array([problem.start, problem.goal], dtype=float)
        return Plan(PlanStatus.SOLVED, path, math.dist(problem.start, problem.goal))


class NotAPlugin:
    """Not derived from any navfw base class."""


def test_a_registered_class_runs_by_name_and_is_recorded_by_name(register):
    register("planner", "beeline", Beeline)
    assert "beeline" in navfw.registry.names("planner")
    assert navfw.load("planner", "beeline") is Beeline
    result = navfw.run(RunConfig(planner=PluginChoice("beeline", {"time_limit": 2.0}), case="coarse-a"))
    assert result.status == "planned"
    assert result.inputs["planner"] == {"name": "beeline", "params": {"time_limit": 2.0}}
    json.dumps(result.inputs)


def test_a_class_or_an_instance_goes_where_a_name_goes(register):
    register("planner", "beeline", Beeline)
    by_class = RunConfig(planner=Beeline, case="coarse-a")
    assert by_class.planner == PluginChoice("beeline")
    by_instance = RunConfig(planner=Beeline(time_limit=3.0), case="coarse-a")
    assert by_instance.planner == PluginChoice("beeline", {"time_limit": 3.0})
    assert PluginChoice(Beeline, {"time_limit": 4.0}).params == {"time_limit": 4.0}
    assert navfw.run(by_instance).inputs["planner"]["params"]["time_limit"] == 3.0
    made = navfw.create("planner", Beeline, time_limit=5.0)
    assert isinstance(made, Beeline) and made.get_params() == {"time_limit": 5.0}
    assert RunConfig(planner="beeline").planner == PluginChoice("beeline")


def test_an_unregistered_class_is_registered_under_its_kebab_name():
    class StraightShot(Beeline):
        """Another straight-line planner."""

    try:
        assert RunConfig(planner=StraightShot).planner.name == "straight-shot"
        assert navfw.load("planner", "straight-shot") is StraightShot
    finally:
        navfw.unregister("planner", "straight-shot")
    assert "straight-shot" not in navfw.registry.names("planner")


def test_clashes_bad_names_and_non_plugins_are_one_line_errors(register):
    with pytest.raises(errors.BadInput, match="'astar' is already installed.*replace=True"):
        navfw.register("planner", "astar", Beeline)
    with pytest.raises(errors.BadInput, match="a plugin name is lower-case"):
        navfw.register("planner", "Bee Line", Beeline)
    with pytest.raises(errors.PluginLoadError, match="not a subclass of navfw.Planner"):
        navfw.register("planner", "thing", NotAPlugin)
    with pytest.raises(errors.PluginLoadError, match="not a subclass of navfw.World"):
        navfw.register("world", "beeline", Beeline)
    with pytest.raises(errors.BadInput, match="unknown plugin kind"):
        navfw.register("planet", "beeline", Beeline)
    register("planner", "beeline", Beeline)

    class Other(Beeline):
        """Another."""

    with pytest.raises(errors.BadInput, match="already registered in this process"):
        navfw.register("planner", "beeline", Other)
    with pytest.raises(errors.BadInput, match="plugin name, class or instance"):
        PluginChoice(3)


def test_replace_shadows_an_installed_plugin_in_this_process_only(register):
    register("planner", "astar", Beeline)            # the fixture passes replace=True
    assert navfw.load("planner", "astar") is Beeline
    navfw.unregister("planner", "astar")
    assert navfw.load("planner", "astar").__name__ != "Beeline"


def test_list_show_and_check_see_a_registered_class(register, capsys):
    register("planner", "beeline", Beeline)
    assert main(["list", "planner"]) == 0
    listed = capsys.readouterr().out
    assert "beeline" in listed and "this process (navfw.register)" in listed
    assert main(["show", "planner", "beeline"]) == 0
    assert "tests.test_core_register:Beeline" in capsys.readouterr().out
    assert main(["check", "planner", "beeline"]) == errors.EXIT_FAILED
    out = capsys.readouterr().out
    assert "FAIL  solves the wall with a gap" in out


def test_a_bench_runs_a_registered_planner_in_its_forked_runs(register, tmp_path):
    from navfw.bench import config
    from navfw.bench.driver import run_benchmark

    register("planner", "beeline", Beeline)
    exp = config.parse({"seeds": 2, "budget": {"planner_time": 1.0, "run_timeout": 20.0},
                        "worlds": [{"name": "hw0", "queries": [{"cases": ["coarse-a"]}]}],
                        "planners": [{"name": "beeline"}, {"name": "astar"}]})
    out = run_benchmark(exp, tmp_path, jobs=2, write_plots=False,
                        progress_stream=open("/dev/null", "w"))
    beeline = [r for r in out.records if r["planner"] == "beeline"]
    assert len(beeline) == 2 and all(r["status"] == "solved" for r in beeline)


SCRIPT = '''
import math, sys
import numpy as np
import navfw
from navfw import Plan, PlanStatus, Planner


class ScriptLine(Planner):
    """A planner defined in the running script itself."""

    def solve(self, problem):
        path = np.array([problem.start, problem.goal], dtype=float)
        return Plan(PlanStatus.SOLVED, path, math.dist(problem.start, problem.goal))


if __name__ == "__main__":
    navfw.register("planner", "script-line", ScriptLine)
    sys.exit(navfw.cli.main(sys.argv[1:]))
'''


def test_register_from_a_script_then_run_and_bench_through_the_cli(tmp_path):
    script = tmp_path / "mine.py"
    script.write_text(SCRIPT.replace("import navfw\n", "import navfw\nimport navfw.cli\n"))
    ran = subprocess.run([sys.executable, str(script), "run", "--case", "coarse-a", "--planner",
                          "script-line", "--out", str(tmp_path / "run")], capture_output=True,
                         text=True, cwd=tmp_path, timeout=300)
    assert ran.returncode == 0, ran.stderr
    recorded = json.loads((tmp_path / "run" / "result.json").read_text())
    assert recorded["inputs"]["planner"]["name"] == "script-line"
    exp = tmp_path / "e.toml"
    exp.write_text(textwrap.dedent('''
        seeds = 2
        [budget]
        planner_time = 1
        [[worlds]]
        name = "hw0"
        queries = [{ cases = ["coarse-a"] }]
        [[planners]]
        name = "script-line"
    '''))
    bench = subprocess.run([sys.executable, str(script), "bench", str(exp), "--out",
                            str(tmp_path / "b"), "-j", "2", "--no-plots"], capture_output=True,
                           text=True, cwd=tmp_path, timeout=300)
    assert bench.returncode == 0, bench.stdout + bench.stderr
    runs = [json.loads(line) for line in (tmp_path / "b" / "runs.jsonl").read_text().splitlines()]
    assert [r["status"] for r in runs] == ["solved", "solved"]


DASK_SCRIPT = '''
import math, sys
import numpy as np
import navfw
from navfw import Plan, PlanStatus, Planner
from navfw.bench import config
from navfw.bench.driver import run_benchmark


class DaskLine(Planner):
    """A planner defined in the script that starts a Dask bench (its workers are spawned)."""

    def solve(self, problem):
        path = np.array([problem.start, problem.goal], dtype=float)
        return Plan(PlanStatus.SOLVED, path, math.dist(problem.start, problem.goal))


if __name__ == "__main__":
    navfw.register("planner", "dask-line", DaskLine)
    exp = config.parse({"seeds": 2, "budget": {"planner_time": 1.0, "run_timeout": 60.0},
                        "worlds": [{"name": "hw0", "queries": [{"cases": ["coarse-a"]}]}],
                        "planners": [{"name": "dask-line"}]})
    out = run_benchmark(exp, sys.argv[1], jobs=1, executor="dask", write_plots=False,
                        progress_stream=open("/dev/null", "w"))
    print(sorted(r["status"] for r in out.records))
'''


def test_a_dask_bench_sends_the_registered_classes_to_its_workers(tmp_path):
    """Dask's workers are spawned, not forked: the class registered in the script (defined in
    its __main__) reaches them with each task."""
    pytest.importorskip("distributed", reason="the Dask executor needs dask.distributed")
    script = tmp_path / "dask_script.py"
    script.write_text(DASK_SCRIPT)
    ran = subprocess.run([sys.executable, str(script), str(tmp_path / "b")], capture_output=True,
                         text=True, cwd=tmp_path, timeout=300)
    assert ran.returncode == 0, ran.stderr[-3000:]
    assert ran.stdout.strip().splitlines()[-1] == "['solved', 'solved']", ran.stdout + ran.stderr[-2000:]
