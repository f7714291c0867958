"""Compute every installed metric plugin for a finished run: the one registry that run
summaries, result.json, bench records, reports and OMPL logs read."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from navfw import errors, registry
from navfw.types import FinishedRun


@dataclass(frozen=True)
class MetricInfo:
    """What outputs need to know of a metric besides its value."""

    name: str
    unit: str
    integer: bool
    summary: str


def metric_names() -> list[str]:
    """Every installed metric, in name order (the order of every output's columns)."""
    return registry.names("metric")


def metric_infos() -> list[MetricInfo]:
    """Unit, type and one-line description of every installed metric."""
    out = []
    for name in metric_names():
        cls = registry.load("metric", name)
        out.append(MetricInfo(name, cls.unit, bool(cls.integer), cls.summary()))
    return out


def compute_metrics(run: FinishedRun, params: dict[str, dict[str, Any]] | None = None) -> dict[str, float | None]:
    """{name: value} of every installed metric for `run` (None where it does not apply).

    `params` maps a metric's name to its parameters. A metric that raises or returns something
    other than a finite number or None is a plugin failure (PluginCrashed, exit 3) naming it.
    """
    params = params or {}
    values: dict[str, float | None] = {}
    for name in metric_names():
        metric = registry.create("metric", name, **params.get(name, {}))
        values[name] = value_of(metric, run)
    return values


def applies(metric: Any, run: FinishedRun) -> bool:
    """Whether the metric reads something this run has (a path, a drive)."""
    needs = getattr(metric, "needs", "path")
    if needs == "path":
        return run.solved
    if needs == "drive":
        return run.trajectory is not None and len(run.trajectory) > 0
    return True


def value_of(metric: Any, run: FinishedRun) -> float | None:
    """One metric's checked value for `run`."""
    if not applies(metric, run):
        return None
    try:
        value = metric.compute(run)
    except errors.NavfwError:
        raise
    except Exception as exc:
        raise errors.PluginCrashed(f"{metric.label()} raised {type(exc).__name__}: {exc}") from exc
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(float(value)):
        raise errors.PluginCrashed(f"{metric.label()} returned {value!r}: a metric returns a finite "
                                   "number, or None where it does not apply")
    return float(value)
