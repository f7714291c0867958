"""The bench summary's per-class cost gap: each run against its own query's best known cost,
so a class of unlike-length queries still gets a number that means something."""

from __future__ import annotations

import pytest

from navfw.bench.report import summarize, with_gaps


def run(query: str, planner: str, cost: float, seed: int) -> dict:
    return {"world": "w", "query": query, "query_class": "random1", "planner": planner, "seed": seed,
            "solved": True, "status": "solved", "path_cost": cost, "path_length": cost,
            "time_s": 0.01}


def test_the_class_gap_compares_each_run_with_its_own_querys_best():
    # two queries of one class, 10 m and 20 m long: b is 10 % longer than a on both
    records = [run("q1", "a", 10.0, 0), run("q2", "a", 20.0, 0), run("q1", "b", 11.0, 0),
               run("q2", "b", 22.0, 0)]
    groups = {g["planner"]: g for g in summarize(records)["groups"]}
    assert groups["a"]["gap_median"] == pytest.approx(0.0)
    assert groups["b"]["gap_median"] == pytest.approx(0.10)
    assert groups["b"]["length_median"] == pytest.approx(16.5)     # pooled lengths: unlike
    assert sorted(r["cost_gap"] for r in with_gaps(records)) == pytest.approx([0, 0, 10, 10])
