"""Metric plugins: a held-out third-party metric (its own installed distribution with an entry
point) reaches result.json, bench records, the bench report and the OMPL log; broken metrics
are one-line plugin crashes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.cli_helpers import navfw

METRIC_MODULE = '''
from navfw.interfaces import Metric


class Waypoints(Metric):
    """Rows of the evaluated path (a held-out test metric)."""

    integer = True

    def compute(self, run):
        return float(len(run.path))


class Broken(Metric):
    """Returns what no metric may return."""

    def compute(self, run):
        return float("nan")
'''


def install_metric_distribution(site: Path, entries: dict[str, str]) -> dict[str, str]:
    """A throw-away distribution `navfw-heldout` in `site` whose entry points name `entries`
    (metric name -> class in the module heldout_metrics); the env that makes it importable."""
    site.mkdir(parents=True, exist_ok=True)
    (site / "heldout_metrics.py").write_text(METRIC_MODULE)
    dist = site / "navfw_heldout-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: navfw-heldout\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text(
        "[navfw.metrics]\n" + "".join(f"{name} = heldout_metrics:{cls}\n" for name, cls in entries.items()))
    (dist / "top_level.txt").write_text("heldout_metrics\n")
    return {"PYTHONPATH": str(site)}


@pytest.mark.slow
def test_a_third_party_metric_reaches_every_output(tmp_path: Path) -> None:
    env = install_metric_distribution(tmp_path / "site", {"rows_heldout": "Waypoints"})
    listed = navfw("list", env=env, cwd=tmp_path)
    assert "rows_heldout" in listed.stdout and "navfw-heldout 1.0" in listed.stdout

    run = navfw("run", "--planner", "astar", "--world", "hw0", "--out", str(tmp_path / "run"),
                env=env, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    result = json.loads((tmp_path / "run" / "result.json").read_text())
    assert result["metrics"]["rows_heldout"] == len(result["plan"]["path"])
    assert "rows_heldout" in run.stdout                          # the summary lists it

    exp = tmp_path / "exp.toml"
    exp.write_text('name = "heldout"\nseeds = [0]\n[[worlds]]\nname = "hw0"\n'
                   'queries = [{cases = ["fine-a", "coarse-b"]}]\n[[planners]]\nname = "astar"\n'
                   '[[planners]]\nname = "rrtconnect"\nparams = {iterations = 3000}\n')
    bench = navfw("bench", str(exp), "--out", str(tmp_path / "b"), "--ompl-log", str(tmp_path / "b.log"),
                  env=env, cwd=tmp_path)
    assert bench.returncode == 0, bench.stderr
    records = [json.loads(line) for line in (tmp_path / "b" / "runs.jsonl").read_text().splitlines()]
    assert records and all(r["rows_heldout"] == len(r["path"]) for r in records if r["solved"])
    summary = json.loads((tmp_path / "b" / "report" / "summary.json").read_text())
    assert all("rows_heldout" in g["metrics"] for g in summary["groups"])
    assert "rows_heldout" in (tmp_path / "b" / "report" / "summary.txt").read_text()
    assert "rows_heldout" in bench.stdout
    log = (tmp_path / "b.log").read_text().splitlines()
    assert "rows_heldout INTEGER" in log
    # the last property column of each run line is the metric's value: rows of the path
    props = [line for line in log if " properties for each run" in line]
    count = int(props[0].split()[0])
    first_run = log[log.index(props[0]) + count + 2]
    assert first_run.rstrip("; ").split("; ")[-1] == str(len(records[0]["path"]))


def test_a_metric_returning_nan_is_a_plugin_crash(tmp_path: Path) -> None:
    """Like any plugin that fails while running (PluginCrashed, exit 1), named in one line."""
    env = install_metric_distribution(tmp_path / "site", {"broken_heldout": "Broken"})
    run = navfw("run", "--planner", "astar", "--world", "hw0", "--no-save", env=env, cwd=tmp_path)
    assert run.returncode == 1
    assert "metric 'broken_heldout' returned nan" in run.stderr
    assert "Traceback" not in run.stderr


def test_metric_parameters_per_run_and_per_experiment(tmp_path: Path) -> None:
    from navfw.bench import config, tasks
    from navfw.errors import BadInput
    from navfw.runner import PluginChoice, RunConfig, run

    base = dict(planner=PluginChoice("astar"), case="fine-c")
    default = run(RunConfig(**base)).metrics["cusps"]
    tight = run(RunConfig(**base, metric_params={"cusps": {"angle": 30.0}})).metrics["cusps"]
    assert tight > default                       # fine-c's 45-degree corners count at 30 degrees
    bad = navfw("run", "--planner", "astar", "--set", "metric.cusps.angel=3", "--no-save")
    assert bad.returncode == 2 and "did you mean 'angle'" in bad.stderr
    exp = config.parse({"worlds": [{"name": "hw0"}], "planners": [{"name": "astar"}],
                        "metrics": {"cusps": {"angle": 30}}})
    assert all(t["metrics"] == {"cusps": {"angle": 30.0}} for t in tasks.expand(exp).tasks)
    with pytest.raises(BadInput, match="unknown metric .nope."):
        tasks.expand(config.parse({"worlds": [{"name": "hw0"}], "planners": [{"name": "astar"}],
                                   "metrics": {"nope": {"x": 1}}}))
