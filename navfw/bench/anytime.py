"""Anytime curves across seeds: each run's best cost as a step function of time, and the
median and interquartile range of those functions over a planner's runs of one query."""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any

import numpy as np


def step_values(curve: list[list[float]], times: np.ndarray) -> np.ndarray:
    """A run's best cost at each of `times`: the last improvement at or before it, carried
    forward; inf before the first solution (and everywhere for a run without one)."""
    out = np.full(len(times), np.inf)
    if not curve:
        return out
    points = np.array(sorted((float(t), float(c)) for t, c in curve))
    best = np.minimum.accumulate(points[:, 1])
    index = np.searchsorted(points[:, 0], times, side="right") - 1
    found = index >= 0
    out[found] = best[index[found]]
    return out


@dataclass
class AnytimeBand:
    """One planner on one query: the time grid, the median and quartiles of its runs' best
    costs there (inf where fewer than that share of runs has a solution yet), the runs'
    first-solution times and how many runs there were."""

    planner: str
    times: np.ndarray
    median: np.ndarray
    q1: np.ndarray
    q3: np.ndarray
    first_solutions: list[float]
    runs: int
    solved_curves: list[np.ndarray] = field(default_factory=list)   # each solved run's best costs

    @property
    def median_first_solution(self) -> float | None:
        """The time from which the median curve has a solution: the upper median of the runs'
        first-solution times (a run without one counts as never), the same rule as the median
        cost's (with an even number of runs both middle runs must have a solution). None when
        that run never finds one."""
        padded = sorted(self.first_solutions) + [np.inf] * (self.runs - len(self.first_solutions))
        if not padded:
            return None
        value = float(padded[len(padded) // 2])
        return value if np.isfinite(value) else None


#: Stands in for inf while interpolating quantiles (inf - inf would be NaN).
_HUGE = 1e300


def quartiles(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The 25th, 50th and 75th percentiles (linear interpolation) over the runs (axis 0) of
    best costs that may be inf (no solution yet): a quantile that falls on or next to an inf
    is inf."""
    capped = np.where(np.isfinite(values), values, _HUGE)
    q = np.percentile(capped, [25, 50, 75], axis=0, method="linear")
    q = np.where(q >= _HUGE * 1e-3, np.inf, q)
    return q[0], q[1], q[2]


def time_grid(runs: list[dict[str, Any]], points: int = 200) -> np.ndarray:
    """A log-spaced grid from just before the earliest improvement to the longest run."""
    firsts = [c[0][0] for c in (r.get("cost_curve") or [] for r in runs) if c]
    ends = [float(r.get("time_s") or 0.0) for r in runs] + \
        [c[-1][0] for c in (r.get("cost_curve") or [] for r in runs) if c]
    lo = max(min(firsts) * 0.8 if firsts else 1e-4, 1e-6)
    hi = max(max(ends, default=1.0), lo * 10)
    return np.geomspace(lo, hi, points)


def bands(records: list[dict[str, Any]]) -> dict[tuple[str, str], list[AnytimeBand]]:
    """Per (world, query), an AnytimeBand for every planner with an anytime curve in some run
    (all its runs of the query count: an unsolved run is inf throughout)."""
    by_query: dict[tuple[str, str], dict[str, list[dict[str, Any]]]] = defaultdict(
        lambda: defaultdict(list))
    for r in records:
        by_query[(r["world"], r["query"])][r["planner"]].append(r)
    out: dict[tuple[str, str], list[AnytimeBand]] = {}
    for key, planners in by_query.items():
        anytime = {p: runs for p, runs in planners.items() if any(r.get("cost_curve") for r in runs)}
        if not anytime:
            continue
        times = time_grid([r for runs in anytime.values() for r in runs])
        found = []
        for planner, runs in anytime.items():
            values = np.array([step_values(r.get("cost_curve") or [], times) for r in runs])
            q1, median, q3 = quartiles(values)
            firsts = [float(r["cost_curve"][0][0]) for r in runs if r.get("cost_curve")]
            solved = [v for v in values if np.isfinite(v).any()]
            found.append(AnytimeBand(planner, times, median, q1, q3, firsts, len(runs), solved))
        out[key] = found
    return out
