"""Anytime curves: recorded during the plan, kept in records, summarised across seeds (median
and IQR of step functions), plotted per query, and sampled into OMPL's progress format."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navfw.bench.anytime import bands, step_values, time_grid
from navfw.bench.ompl_log import progress_lines, progress_samples
from navfw.bench.record import comparable


def _record(planner, seed, curve, time_s=1.0, query="q"):
    return {"world": "w", "query": query, "planner": planner, "seed": seed, "time_s": time_s,
            "cost_curve": curve}


def test_step_values_carry_the_best_cost_forward():
    curve = [[0.2, 4.5], [0.1, 5.0], [0.3, 4.0]]       # unsorted on purpose
    got = step_values(curve, np.array([0.05, 0.1, 0.15, 0.2, 0.29, 0.3, 9.0]))
    assert got.tolist() == [math.inf, 5.0, 5.0, 4.5, 4.5, 4.0, 4.0]
    assert np.isinf(step_values([], np.array([1.0, 2.0]))).all()


def test_bands_are_the_median_and_quartiles_of_the_seeds_step_functions():
    runs = [_record("a", 0, [[0.1, 10.0], [0.5, 6.0]]), _record("a", 1, [[0.2, 9.0]]),
            _record("a", 2, [[0.3, 8.0], [0.4, 7.0]]), _record("a", 3, []),
            _record("grid", 0, [])]                     # no curve in any run: not anytime
    (band,) = bands(runs)[("w", "q")]
    assert band.planner == "a" and band.runs == 4
    inf = math.inf
    # By hand, linear-interpolated quartiles of the four runs' costs at t (inf: no solution yet):
    # t=0.25: [9, 10, inf, inf]; t=0.45: [7, 9, 10, inf]; t=0.6: [6, 7, 9, inf].
    for t, expect in ((0.15, (inf, inf, inf)), (0.25, (9.75, inf, inf)),
                      (0.45, (8.5, 9.5, inf)), (0.6, (6.75, 8.0, inf))):
        i = int(np.searchsorted(band.times, t, side="right") - 1)
        assert band.times[i] <= t < band.times[i + 1]
        grid_t = band.times[i]
        if any(abs(grid_t - edge) < 1e-12 for edge in (0.1, 0.2, 0.3, 0.4, 0.5)):
            continue
        assert (band.q1[i], band.median[i], band.q3[i]) == pytest.approx(expect), t
    assert band.first_solutions == [0.1, 0.2, 0.3]
    assert band.median_first_solution == 0.3      # upper median of 0.1, 0.2, 0.3, never
    i = int(np.searchsorted(band.times, 0.3))
    assert np.isinf(band.median[i - 1]) and np.isfinite(band.median[i])   # where the line starts
    assert time_grid(runs)[0] < 0.1 and time_grid(runs)[-1] >= 1.0


def test_a_planner_solving_in_under_half_its_runs_has_no_median_first_solution():
    runs = [_record("a", 0, [[0.1, 3.0]]), _record("a", 1, []), _record("a", 2, [])]
    (band,) = bands(runs)[("w", "q")]
    assert band.median_first_solution is None
    assert np.isinf(band.median).all()


def test_progress_samples_follow_ompls_regular_updates():
    samples = progress_samples([[0.01, 5.0], [0.12, 4.0]], run_time=0.16)
    assert samples == [(0.05, 5.0), (0.1, 5.0), (0.15, 4.0), (0.2, 4.0)]
    late = progress_samples([[0.07, 2.0]], run_time=0.07)
    assert late[0] == (0.05, math.inf) and late[-1] == (0.1, 2.0)
    lines = progress_lines([{"cost_curve": [[0.07, 2.0]], "time_s": 0.07},
                            {"cost_curve": [], "time_s": 0.3}])
    assert lines == ["2 progress properties for each run", "time REAL", "best cost REAL",
                     "2 runs", "0.05,inf,;0.1,2.0,;", ""]


def test_records_compare_curves_by_cost_not_time():
    a = {"id": "x", "time_s": 1.0, "cost_curve": [[0.1, 3.0], [0.2, 2.5]]}
    b = {"id": "x", "time_s": 2.0, "cost_curve": [[0.3, 3.0], [0.9, 2.5]]}
    assert comparable(a) == comparable(b) == {"id": "x", "cost_curve": [3.0, 2.5]}


def test_the_report_plots_one_anytime_figure_per_query_with_curves(tmp_path):
    from navfw.bench.report import plot_anytime

    runs = [_record("a", s, [[0.01 * (s + 1), 5.0 - s], [0.5, 3.0]]) for s in range(3)]
    runs += [_record("b", s, [[0.2, 4.0]], query="r") for s in range(2)]
    runs += [_record("grid", 0, [], query="s")]
    written = plot_anytime(runs, tmp_path)
    assert sorted(p.name for p in written) == ["w__q.png", "w__r.png"]
    assert all(p.stat().st_size > 5000 for p in written)
    assert plot_anytime([_record("grid", 0, [])], tmp_path / "none") == []


def test_a_query_most_seeds_left_unsolved_still_plots_its_solved_runs(tmp_path):
    """One solved seed of two: the median is inf everywhere (bench once ended in 'Data cannot
    be log-scaled'); the figure keeps the time axis and draws the solved run."""
    from navfw.bench.report import plot_anytime

    runs = [_record("bitstar", 0, []), _record("bitstar", 1, [[0.17, 19.7], [0.41, 18.2]])]
    (band,) = bands(runs)[("w", "q")]
    assert np.isinf(band.median).all() and len(band.solved_curves) == 1
    written = plot_anytime(runs, tmp_path)
    assert [p.name for p in written] == ["w__q.png"] and written[0].stat().st_size > 5000


ompl = pytest.importorskip("ompl")


@pytest.mark.parametrize("name, budget", [("rrtstar", {"iterations": 800}),
                                          ("bitstar", {"iterations": 200}),
                                          ("prmstar", {"milestones": 300}),
                                          ("rrtconnect", {"iterations": 800})])
def test_plans_record_their_cost_curve(name, budget):
    import navfw
    from navfw.worlds.hw0 import Hw0World

    world = navfw.create("world", "hw0")
    case = Hw0World.cases["fine-a"]
    plan = navfw.create("planner", name, time_limit=1e6, **budget).plan(
        world, case.start, case.goal, seed=3)
    assert plan.solved
    curve = plan.stats.cost_curve
    if name == "rrtconnect":            # one path, no anytime curve
        assert curve == []
        return
    times, costs = [t for t, _ in curve], [c for _, c in curve]
    assert curve and times == sorted(times) and 0 < times[0] and times[-1] <= plan.stats.time_s
    assert all(b < a for a, b in zip(costs, costs[1:]))            # each point an improvement
    assert costs[-1] == pytest.approx(plan.stats.extra["raw_cost"], rel=1e-9)
    assert costs[-1] >= math.dist(case.start, case.goal)
