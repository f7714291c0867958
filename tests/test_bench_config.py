"""Experiment files: validation errors name the key; queries expand as specified."""

from __future__ import annotations

import math
import tomllib

import pytest

from navfw import registry
from navfw.bench import config, queries, tasks
from navfw.errors import BadInput
from tests.bench_helpers import make_scenario


def _exp(**over):
    data = {"worlds": [{"name": "hw0"}], "planners": [{"name": "astar"}]}
    data.update(over)
    return data


@pytest.mark.parametrize("data, key", [
    (_exp(sedes=3), "sedes"),
    (_exp(seeds=0), "seeds"),
    (_exp(seeds=[1, 1]), "seeds"),
    (_exp(worlds=[]), "worlds"),
    (_exp(planners=[{"label": "x"}]), "planners[0].name"),
    (_exp(planners=[{"name": "astar"}, {"name": "astar"}]), "planners[1].label"),
    (_exp(budget={"planner_time": 5, "run_timeout": 1}), "budget.run_timeout"),
    (_exp(budget={"planer_time": 5}), "budget.planer_time"),
    (_exp(worlds=[{"name": "hw0", "queries": [{"start": [0, 0]}]}]), "worlds[0].queries[0].goal"),
    (_exp(worlds=[{"name": "hw0", "queries": [{"random": 0}]}]), "worlds[0].queries[0].random"),
    (_exp(worlds=[{"name": "hw0", "queries": [{"cases": "all", "random": 2}]}]), "worlds[0].queries[0]"),
    (_exp(mode="fly"), "mode"),
])
def test_errors_name_the_key(data, key):
    with pytest.raises(BadInput) as info:
        config.parse(data, source="x.toml")
    assert f"x.toml: {key}:" in str(info.value)


def test_bad_plugin_parameter_fails_before_any_run():
    exp = config.parse(_exp(planners=[{"name": "astar", "params": {"heuristik": "zero"}}]))
    with pytest.raises(BadInput, match="heuristik"):
        tasks.expand(exp)


def test_example_parses_and_expands():
    exp = config.parse(tomllib.loads(config.EXAMPLE))
    plan = tasks.expand(exp)
    per_world = len(plan.queries["hw0"])
    assert per_world == 6 + 1 + 4
    assert len(plan.tasks) == per_world * 5 * 5          # 3 grid planners, rrtstar and prm
    assert len({t["id"] for t in plan.tasks}) == len(plan.tasks)
    astar = [t for t in plan.tasks if t["planner"]["label"] == "astar"][0]
    assert astar["planner"]["params"]["time_limit"] == 2.0
    for label in ("rrtstar", "prm"):                     # iterations, not the load, end their runs
        params = [t for t in plan.tasks if t["planner"]["label"] == label][0]["planner"]["params"]
        assert params["iterations"] and params["time_limit"] >= 10.0


def test_ids_are_stable_and_depend_on_what_determines_the_run():
    a = tasks.expand(config.parse(_exp(seeds=2))).tasks
    b = tasks.expand(config.parse(_exp(seeds=2, budget={"run_timeout": 99}))).tasks
    assert [t["id"] for t in a] == [t["id"] for t in b]          # the kill limit does not matter
    c = tasks.expand(config.parse(_exp(seeds=2, budget={"planner_time": 3}))).tasks
    assert {t["id"] for t in a}.isdisjoint({t["id"] for t in c})  # the planner's budget does


def test_case_queries_carry_the_cases_world_parameters():
    plan = tasks.expand(config.parse(_exp()))
    coarse = [t for t in plan.tasks if t["query"]["name"] == "coarse-a"][0]
    assert coarse["world"]["params"]["cell_size"] == 1.0


def test_random_pairs_are_valid_connected_reproducible(hw0):
    a = queries.random_pairs(hw0, 20, seed=5, min_distance=2.0)
    b = queries.random_pairs(hw0, 20, seed=5, min_distance=2.0)
    assert a == b and len(a) == 20
    assert queries.random_pairs(hw0, 20, seed=6) != a
    from navfw import registry
    astar = registry.create("planner", "astar")
    for q in a:
        assert hw0.is_free(q.start) and hw0.is_free(q.goal)
        assert math.dist(q.start, q.goal) >= 2.0
        assert astar.plan(hw0, q.start, q.goal).solved


def test_scen_queries_and_their_map(tmp_path):
    map_path, scen, optima = make_scenario(tmp_path, count=6)
    qs = queries.scen_queries(scen)
    assert [q.optimal for q in qs] == pytest.approx(optima, abs=1e-8)
    entries = queries.read_scen(scen)
    assert qs[0].start == (entries[0].start[0] + 0.5, entries[0].start[1] + 0.5)
    assert queries.scen_map_path(scen) == map_path
    assert len(queries.scen_queries(scen, limit=2)) == 2
    assert all(queries.read_scen(scen)[int(q.name.split("#")[1])].bucket == 1
               for q in queries.scen_queries(scen, buckets=(1,)))
    # a movingai world without a file takes the map the .scen names
    exp = config.parse({"worlds": [{"name": "movingai", "queries": [{"scen": str(scen)}]}],
                        "planners": [{"name": "astar"}]})
    assert exp.worlds[0].params["file"] == str(map_path)


def test_malformed_scen_is_one_clear_error(tmp_path):
    bad = tmp_path / "bad.scen"
    bad.write_text("version 1\n0\tm.map\t4\t4\t1\t1\n")
    with pytest.raises(BadInput, match="line 2: expected 9 fields"):
        queries.read_scen(bad)


def test_the_documented_experiment_parses_and_expands():
    import tomllib

    from tests.doc_examples import ROOT, blocks

    # the section's first block is the whole experiment (the Smoothers subsection shows an entry)
    example = blocks(ROOT / "docs/benchmarking.md", section="Experiment files", language="toml")[0]
    data = tomllib.loads(example.code)
    # the MovingAI world needs ../shared, which a fresh clone lacks: check the rest
    data["worlds"] = [w for w in data["worlds"] if "$MOVINGAI" not in str(w)]
    installed = set(registry.names("planner"))
    data["planners"] = [p for p in data["planners"] if p["name"] in installed]
    exp = config.parse(data, source="docs/benchmarking.md")
    assert len(tasks.expand(exp).tasks) == 5 * len(exp.planners) * (6 + 1 + 4)
