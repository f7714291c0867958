"""Benchmarks with OMPL planners and the FCL world: run when those plugins are installed.

The forked-child design must make OMPL runs reproducible from (world, query, planner, seed):
the same records whatever -j and whatever the completion order, and the seed must matter.
"""

from __future__ import annotations

import sqlite3

import pytest

from navfw import registry
from navfw.bench import config, record, store
from navfw.bench.driver import run_benchmark


#: Sampling planners are reproducible only with an iteration budget (time budgets depend on
#: the machine's load), so rrtstar gets a time limit that cannot bind before its iterations
#: (1500 iterations take 0.7-0.9 s on a loaded 2-core machine, past a 1 s limit under -j 2);
#: PRM gets a milestone budget (navfw drives its roadmap), as reproducible as iterations.
ITERATIONS = {"rrtstar": {"iterations": 1500, "time_limit": 1e6},
              "prm": {"milestones": 300, "time_limit": 1e6}}


def _exp(world="hw0", planners=("astar", "rrtstar", "prm"), seeds=2, cases=("coarse-b", "fine-a")):
    return config.parse({
        "name": "sampling", "seeds": seeds, "budget": {"planner_time": 1.0, "run_timeout": 120.0},
        "worlds": [{"name": world, "queries": [{"cases": list(cases)}]}],
        "planners": [{"name": p, "params": ITERATIONS.get(p, {})} for p in planners]})


def _quiet():
    return open("/dev/null", "w")


@pytest.mark.slow
def test_ompl_runs_are_reproducible_whatever_the_parallelism(tmp_path):
    exp = _exp()
    run_benchmark(exp, tmp_path / "j2", jobs=2, write_plots=False, progress_stream=_quiet())
    run_benchmark(exp, tmp_path / "j1", jobs=1, write_plots=False, progress_stream=_quiet())
    a = {r["id"]: record.comparable(r) for r in store.read_runs(tmp_path / "j2")}
    b = {r["id"]: record.comparable(r) for r in store.read_runs(tmp_path / "j1")}
    assert a.keys() == b.keys()
    for key in a:
        assert a[key] == b[key]          # PRM included: bit for bit, its anytime costs too
    rrt = [r for r in a.values() if r["planner"] == "rrtstar" and r["solved"]]
    assert rrt, "rrtstar solved nothing"
    by_query: dict[str, set] = {}
    for r in rrt:
        by_query.setdefault(r["query"], set()).add(tuple(map(tuple, r["path"])))
    assert any(len(paths) > 1 for paths in by_query.values()), "the seed does not change rrtstar's path"
    for r in a.values():
        if r["solved"] and r["planner"] in ("rrtstar", "prm"):
            assert r["graph_states"] > 0 or r["iterations"] > 0
            assert r["clearance"] is not None and r["clearance"] >= 0


def test_ompl_log_with_sampling_and_grid_planners(tmp_path):
    from ompl import _benchmark_statistics as stats
    out = run_benchmark(_exp(seeds=1), tmp_path, jobs=2, write_plots=False, progress_stream=_quiet(),
                        ompl_log_path=str(tmp_path / "b.log"))
    stats.readBenchmarkLog(str(tmp_path / "b.db"), [str(tmp_path / "b.log")], False)
    con = sqlite3.connect(tmp_path / "b.db")
    assert con.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == len(out.records)
    names = {n for (n,) in con.execute("SELECT name FROM plannerConfigs")}
    assert names == {"astar", "rrtstar", "prm"}
    # The anytime curves reach Planner Arena's progress table: best cost sampled every 0.05 s,
    # carried forward, ending at each run's best cost.
    rows = con.execute("SELECT p.name, progress.runid, progress.time, progress.best_cost "
                       "FROM progress JOIN runs ON runs.id = progress.runid JOIN plannerConfigs p "
                       "ON p.id = runs.plannerid ORDER BY progress.runid, progress.time").fetchall()
    assert {name for name, *_ in rows} == {"rrtstar", "prm"}     # astar returns one path
    last: dict[int, float] = {}
    for _, run, t, cost in rows:
        if cost is not None:
            assert cost <= last.get(run, float("inf")) + 1e-12
            last[run] = cost
    by_run = {r["id"]: r for r in out.records}
    ids = dict(con.execute("SELECT id, run_id FROM runs").fetchall())
    assert last
    for run in last:
        rid = ids[run]
        assert last[run] == pytest.approx(by_run[rid]["cost_curve"][-1][1], rel=1e-12)


@pytest.mark.slow
def test_compare_on_hw0_includes_the_sampling_planners(tmp_path, capsys):
    from navfw.cli import main

    assert main(["compare", "--world", "hw0", "--seeds", "1", "--time", "0.5", "--out", str(tmp_path),
                 "-j", "2", "--no-plots"]) == 0
    planners = {r["planner"] for r in store.read_runs(tmp_path)}
    assert {"astar", "astar-online", "rrtstar", "prm"} <= planners


@pytest.mark.slow
def test_benchmark_on_the_fcl_world(tmp_path):
    planners = ["astar", "rrtstar"]
    cases = list(registry.load("world", "hw0-fcl").cases)[:2]
    assert cases
    out = run_benchmark(_exp("hw0-fcl", planners, seeds=1, cases=cases), tmp_path, jobs=2,
                        progress_stream=_quiet())
    assert len(out.records) == len(planners) * len(cases)
    assert not [r for r in out.records if r["status"] == "crash"], [r["message"] for r in out.records]
    for r in out.records:
        if r["solved"]:
            assert r["clearance"] is not None and r["clearance"] >= 0
    assert list((tmp_path / "report" / "paths").glob("*.png"))


def test_a_planner_setting_the_planner_rejects_fails_before_any_run(tmp_path):
    # A setting the installed OMPL planner has no setter for is one clear error up front, not
    # a 'crash' record in every run of the benchmark.
    exp = config.parse({"seeds": 2, "worlds": [{"name": "hw0", "queries": [{"cases": ["fine-a"]}]}],
                        "planners": [{"name": "astar"}, {"name": "prm", "params": {"rewire_factor": 2}}]})
    from navfw.errors import ParameterError
    with pytest.raises(ParameterError, match="rewire_factor"):
        run_benchmark(exp, tmp_path / "o", jobs=1, write_plots=False, progress_stream=_quiet())
    assert not (tmp_path / "o" / "runs.jsonl").exists()
