"""Parsing of the CLI's small value syntaxes (points, --set, --perturb) into typed values."""

from __future__ import annotations

import math
from pathlib import Path

from navfw.errors import BadInput
from navfw.kinds import RUN_KINDS
# The point, pose and perturbation syntaxes are navfw.parsing's (scenario files share them).
from navfw.parsing import parse_perturb, parse_point, parse_pose  # noqa: F401

#: The kinds `--set KIND.KEY=VALUE` configures (one plugin of each per run).
SET_KINDS: tuple[str, ...] = RUN_KINDS + ("smoother", "metric")


def parse_sets(items: list[str] | None) -> dict[str, dict[str, str]]:
    """['planner.heuristic=zero', ...] -> {'planner': {'heuristic': 'zero'}, ...}."""
    out: dict[str, dict[str, str]] = {k: {} for k in SET_KINDS}
    for item in items or []:
        key, sep, value = item.partition("=")
        kind, dot, name = key.partition(".")
        if not sep or not dot or not name:
            raise BadInput(f"--set {item!r}: expected KIND.KEY=VALUE, e.g. planner.heuristic=octile")
        if kind not in SET_KINDS:
            raise BadInput(f"--set {item!r}: KIND must be one of {', '.join(SET_KINDS)}")
        if kind == "metric" and "." not in name:
            raise BadInput(f"--set {item!r}: a metric parameter is metric.METRIC.KEY=VALUE, "
                           "e.g. metric.cusps.angle=45")
        out[kind][name.strip()] = value.strip()
    return out


def metric_params(sets: dict[str, str]) -> dict[str, dict[str, str]]:
    """{'cusps.angle': '45'} (parse_sets' metric entries) -> {'cusps': {'angle': '45'}}."""
    out: dict[str, dict[str, str]] = {}
    for key, value in sets.items():
        metric, _, name = key.partition(".")
        out.setdefault(metric, {})[name] = value
    return out


def parse_positive(text: str, what: str) -> float:
    try:
        value = float(text)
        if not (value > 0 and math.isfinite(value)):
            raise ValueError
    except ValueError:
        raise BadInput(f"{what}: {text!r} is not a positive number") from None
    return value


def prepare_out(path: str | Path, what: str = "--out") -> Path:
    """Create the output folder and check it is writable before any work, so a bad --out fails
    at once with one line (exit 2); the folder is removed again if the command fails."""
    from navfw.files import check_writable_folder

    return check_writable_folder(path, what)
