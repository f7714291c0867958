"""Whole benchmarks: isolation of crashes and hangs, one record per run, reproducibility,
.scen optima, the report against a recomputation, OMPL's converter on our log."""

from __future__ import annotations

import json
import math
import sqlite3
import statistics

import pytest

from navfw.bench import config, ompl_log, record, store
from navfw.bench.driver import run_benchmark
from tests.bench_helpers import install_test_planners, make_scenario


def _hw0_exp(planners, seeds=2, **budget):
    return config.parse({
        "name": "t", "seeds": seeds, "budget": {"planner_time": 1.0, "run_timeout": 5.0, **budget},
        "worlds": [{"name": "hw0", "queries": [{"cases": ["coarse-a", "fine-a", "fine-c"]},
                                               {"start": [3.05, 2.05], "goal": [3.45, 2.45], "name": "short"}]}],
        "planners": [{"name": p} if isinstance(p, str) else p for p in planners]})


def test_crash_hang_and_exception_are_recorded_and_the_benchmark_goes_on(tmp_path, monkeypatch, register):
    install_test_planners(register)
    exp = config.parse({
        "seeds": 1, "budget": {"planner_time": 0.1, "run_timeout": 1.0},
        "worlds": [{"name": "hw0", "queries": [{"cases": ["fine-a"]}]}],
        "planners": [{"name": n} for n in ("test-crash", "test-hang", "test-raise", "astar")]})
    out = run_benchmark(exp, tmp_path, jobs=2, write_plots=False, progress_stream=open("/dev/null", "w"))
    by = {r["planner"]: r for r in out.records}
    assert by["test-crash"]["status"] == "crash" and "SIGSEGV" in by["test-crash"]["message"]
    assert by["test-hang"]["status"] == "timeout" and by["test-hang"]["wall_s"] >= 1.0
    assert by["test-raise"]["status"] == "crash" and "RuntimeError: planner bug" in by["test-raise"]["message"]
    assert by["astar"]["status"] == "solved" and by["astar"]["memory_mb"] > 1
    assert len(store.read_runs(tmp_path)) == 4


def test_memory_limit_turns_a_hungry_run_into_a_crash(tmp_path, monkeypatch, register):
    install_test_planners(register)
    exp = config.parse({
        "seeds": 1, "budget": {"planner_time": 1.0, "run_timeout": 20.0, "memory_mb": 300},
        "worlds": [{"name": "hw0", "queries": [{"cases": ["fine-a"]}]}],
        "planners": [{"name": "test-hungry"}, {"name": "astar"}]})
    out = run_benchmark(exp, tmp_path, jobs=1, write_plots=False, progress_stream=open("/dev/null", "w"))
    by = {r["planner"]: r for r in out.records}
    assert by["test-hungry"]["status"] == "crash" and "MemoryError" in by["test-hungry"]["message"]
    assert by["astar"]["status"] == "solved"      # the limit leaves room for a normal run


@pytest.fixture(scope="module")
def small_bench(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    exp = _hw0_exp(["astar", "astar-online",
                    {"label": "astar-octile", "name": "astar", "params": {"diagonal_cost": "sqrt2"}}])
    result = run_benchmark(exp, out, jobs=2, progress_stream=open("/dev/null", "w"),
                           ompl_log_path=str(out / "bench.log"))
    return exp, out, result


def test_one_line_per_run_and_reproducible_whatever_the_order(small_bench, tmp_path):
    exp, out, result = small_bench
    lines = (out / "runs.jsonl").read_text().splitlines()
    assert len(lines) == 4 * 3 * 2
    ids = [json.loads(l)["id"] for l in lines]
    assert len(set(ids)) == len(ids)
    run_benchmark(exp, tmp_path, jobs=1, write_plots=False, progress_stream=open("/dev/null", "w"))
    first = {r["id"]: record.comparable(r) for r in store.read_runs(out)}
    second = {r["id"]: record.comparable(r) for r in store.read_runs(tmp_path)}
    assert first == second


def test_resume_skips_done_runs(small_bench, tmp_path):
    exp, out, _ = small_bench
    import shutil
    shutil.copy(out / "runs.jsonl", tmp_path / "runs.jsonl")
    lines = (tmp_path / "runs.jsonl").read_text().splitlines(keepends=True)
    # keep 10 runs and a torn 11th line, as a kill during a write would leave
    (tmp_path / "runs.jsonl").write_text("".join(lines[:10]) + lines[10][:25])
    with pytest.raises(Exception, match="--resume"):
        run_benchmark(exp, tmp_path, write_plots=False)
    result = run_benchmark(exp, tmp_path, resume=True, write_plots=False,
                           progress_stream=open("/dev/null", "w"))
    assert result.skipped == 10 and result.ran == 14
    ids = [r["id"] for r in store.read_runs(tmp_path)]
    assert len(ids) == len(set(ids)) == 24


def test_report_numbers_agree_with_a_recomputation_from_runs_jsonl(small_bench):
    _, out, _ = small_bench
    runs = [json.loads(l) for l in (out / "runs.jsonl").read_text().splitlines()]
    summary = json.loads((out / "report" / "summary.json").read_text())
    assert summary["runs"] == len(runs)

    def quart(v):  # statistics' "inclusive" method is linear interpolation, like numpy's default
        q = statistics.quantiles(v, n=4, method="inclusive") if len(v) > 1 else [v[0]] * 3
        return q[1], q[2] - q[0]

    def query_class(r):   # lettered cases pool by the name before their dash (coarse-a: coarse), others alone
        lettered = r.get("case") and len(r["query"].rsplit("-", 1)[-1]) == 1
        return r["query"].rsplit("-", 1)[0] if lettered else r["query"]

    assert {(g["world"], g["query_class"], g["planner"]) for g in summary["groups"]} == \
        {(r["world"], query_class(r), r["planner"]) for r in runs}
    for g in summary["groups"]:
        mine = [r for r in runs if r["world"] == g["world"] and r["planner"] == g["planner"]
                and query_class(r) == g["query_class"]]
        solved = [r for r in mine if r["solved"]]
        assert g["runs"] == len(mine) and g["solved"] == len(solved)
        assert g["queries"] == len({r["query"] for r in mine})
        assert g["success_rate"] == pytest.approx(len(solved) / len(mine))
        med, iqr = quart([r["time_s"] for r in mine])
        assert g["time_median"] == pytest.approx(med) and g["time_iqr"] == pytest.approx(iqr)
        med, iqr = quart([r["path_length"] for r in solved])
        assert g["length_median"] == pytest.approx(med) and g["length_iqr"] == pytest.approx(iqr)
    for q in summary["queries"]:
        mine = [r for r in runs if r["world"] == q["world"] and r["query"] == q["query"]]
        costs_all = [r["path_cost"] for r in mine if r["solved"]]
        if not costs_all:
            assert q["best_cost"] is None
            continue
        best = min(costs_all)
        assert q["best_cost"] == pytest.approx(best)
        for p, s in q["planners"].items():
            costs = [r["path_cost"] for r in mine if r["planner"] == p and r["solved"]]
            assert s["gap_median"] == pytest.approx(statistics.median(costs) / best - 1)
    # the octile A* is the optimal one among these, so its gap is zero everywhere
    assert all(q["planners"]["astar-octile"]["gap_median"] == pytest.approx(0) for q in summary["queries"])
    text = (out / "report" / "summary.txt").read_text()
    g = summary["groups"][0]
    assert f"{g['time_median'] * 1000:.3f}" in text
    for name in ("time_box.png", "length_box.png", "success_vs_budget.png", "cost_gap_box.png",
                 "index.html"):
        assert (out / "report" / name).stat().st_size > 1000
    assert len(list((out / "report" / "paths").glob("*.png"))) == 4


def test_metrics_of_a_known_path(small_bench):
    _, out, _ = small_bench
    r = next(r for r in store.read_runs(out) if r["query"] == "short" and r["planner"] == "astar-octile")
    # cell centres on one diagonal of the 0.1 m grid, free between: the octile path is straight
    assert r["smoothness"] == pytest.approx(0.0, abs=1e-12)
    assert r["path_length"] == pytest.approx(math.dist((3.05, 2.05), (3.45, 2.45)))
    assert r["waypoints"] == 5 and r["clearance"] > 0


def test_ompls_converter_accepts_the_log_one_row_per_run(small_bench, tmp_path):
    stats = pytest.importorskip("ompl._benchmark_statistics")
    _, out, result = small_bench
    db = tmp_path / "b.db"
    stats.readBenchmarkLog(str(db), [str(out / "bench.log")], False)
    con = sqlite3.connect(db)
    rows = con.execute("SELECT plannerConfigs.name, runs.run_id, runs.solved, runs.solution_length, "
                       "runs.time, runs.status FROM runs JOIN plannerConfigs "
                       "ON runs.plannerid = plannerConfigs.id").fetchall()
    assert len(rows) == len(result.records)
    by_id = {r["id"]: r for r in result.records}
    assert {row[1] for row in rows} == set(by_id)
    for name, rid, solved, length, time_s, status in rows:
        r = by_id[rid]
        assert name == r["planner"] and bool(solved) == r["solved"]
        assert length == pytest.approx(r["path_length"]) and time_s == pytest.approx(r["time_s"])
        assert status == 6
    assert {n for (n,) in con.execute("SELECT name FROM plannerConfigs")} == {"astar", "astar-online", "astar-octile"}
    # one log per problem
    logs = ompl_log.write_logs(tmp_path / "logs", result.records, "t", 5.0)
    assert len(logs) == 4
    db2 = tmp_path / "per-problem.db"
    stats.readBenchmarkLog(str(db2), [str(p) for p in logs], False)
    con2 = sqlite3.connect(db2)
    assert con2.execute("SELECT COUNT(*) FROM experiments").fetchone()[0] == 4
    assert con2.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == len(result.records)


def test_scen_optima_are_matched_by_octile_astar(tmp_path):
    map_path, scen, optima = make_scenario(tmp_path, count=10)
    exp = config.parse({
        "seeds": 1, "worlds": [{"name": "movingai", "queries": [{"scen": str(scen)}]}],
        "planners": [{"label": "octile", "name": "astar",
                      "params": {"diagonal_cost": "sqrt2", "corner_cutting": False}},
                     {"label": "cutting", "name": "astar", "params": {"diagonal_cost": "sqrt2"}}]})
    result = run_benchmark(exp, tmp_path / "out", jobs=2, write_plots=False,
                           progress_stream=open("/dev/null", "w"))
    octile = [r for r in result.records if r["planner"] == "octile"]
    assert len(octile) == 10
    for r in octile:
        assert r["solved"] and r["path_length"] == pytest.approx(r["optimal"], abs=1e-6)
    for q in result.summary["queries"]:
        assert q["optimal"] is not None
        assert q["planners"]["octile"]["optimal_gap_median"] == pytest.approx(0.0, abs=1e-7)
        # corner cutting can only be shorter than the optimum without it; the best known is the shortest
        assert q["planners"]["cutting"]["optimal_gap_median"] <= 1e-7
        assert q["planners"]["cutting"]["gap_median"] == pytest.approx(0.0, abs=1e-7)
        assert q["best_cost"] <= q["optimal"] + 1e-9


def test_driving_metrics_with_robot_and_controller(tmp_path):
    exp = config.parse({
        "seeds": 1, "controller": "p", "mode": "follow",
        "worlds": [{"name": "hw0", "queries": [{"cases": ["coarse-a"]}]}],
        "planners": [{"name": "astar"}]})
    r = run_benchmark(exp, tmp_path, write_plots=False, progress_stream=open("/dev/null", "w")).records[0]
    assert r["run_status"] == "reached" and r["collisions"] == 0
    assert r["distance_driven"] >= r["path_length"] * 0.9
    assert r["sim_time"] > 0 and 0 <= r["tracking_error_mean"] <= r["tracking_error_max"] < 1.0
