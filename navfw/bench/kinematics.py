"""Kinematic path metrics: curvature, turning-radius respect, direction changes, heading errors.

Pure functions of a path, so runs, bench records and tests measure paths the same way.

A path is an (N, 2) polyline [x, y] or an (N, 3) SE(2) path [x, y, theta].

SE(2) paths: two consecutive poses are joined by the circular arc (or straight line) a car
drives between them. Its curvature is 2 sin(|dtheta| / 2) / d (d the chord length, dtheta the
wrapped heading change): exact for poses sampled along arcs and straight lines, which is what
Hybrid-A*, Dubins and Reeds-Shepp paths are. An exact arc's chord points along
theta0 + dtheta / 2 (forwards) or its opposite (reversing); a robot model integrated by Euler
steps moves along theta0. A step whose chord direction lies outside the headings it sweeps
(by more than CHORD_TOLERANCE: sideways motion) or that turns on the spot (d ~ 0, dtheta != 0)
is no car motion and has infinite curvature. Rows are never merged: the steps are the path's own
(the curvature test of tests/se2_oracle.py, with its thresholds). Direction changes count the switches between forwards and reversing steps.

Polylines (no headings, e.g. grid A* or R^2 OMPL paths): the path is the polyline itself, so
every interior vertex where it turns (by more than KINK_TOLERANCE) is a kink of infinite
curvature, which no car can follow exactly; straight pieces have curvature 0. A polyline never
reverses. `discrete_curvatures` gives the finite turning rate 2 phi / (a + b) per vertex
(OMPL's smoothness term) for those who want to rank polylines.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

# Moved to navfw.tracking.errors in navfw 0.3 (the runner records them); re-exported here.
from navfw.tracking.errors import (as_path, heading_error, path_headings,  # noqa: F401
                                   tracking_errors, wrap)
# Path curvature moved to navfw.pathmetrics.curvature (smoothers measure it too); re-exported.
from navfw.pathmetrics.curvature import (CHORD_TOLERANCE, KINK_TOLERANCE, MIN_STEP,  # noqa: F401
                                         SAME_PLACE, TURN_ON_THE_SPOT, discrete_curvatures,
                                         is_se2, max_curvature, respects_turning_radius,
                                         step_curvatures)


def direction_changes(path: Any) -> int:
    """How often an SE(2) path switches between driving forwards and reversing (0 for polylines)."""
    p = as_path(path)
    if p.shape[1] != 3 or len(p) < 3:
        return 0
    step = np.diff(p[:, :2], axis=0)
    d = np.hypot(*step.T)
    mid = p[:-1, 2] + wrap(np.diff(p[:, 2])) / 2.0
    along = step[:, 0] * np.cos(mid) + step[:, 1] * np.sin(mid)
    signs = np.sign(along[d > MIN_STEP])
    signs = signs[signs != 0]
    return int(np.count_nonzero(signs[1:] != signs[:-1]))


def path_metrics(path: Any, turning_radius: float) -> dict[str, Any]:
    """The kinematic fields of a bench record for a planned path (None when there is no path)."""
    p = as_path(path)
    if len(p) == 0:
        return {"max_curvature": None, "respects_turning_radius": None, "direction_changes": None,
                "se2_path": None}
    kappa = max_curvature(p)
    return {"max_curvature": kappa if math.isfinite(kappa) else None,   # JSON: None = unbounded
            "respects_turning_radius": respects_turning_radius(p, turning_radius),
            "direction_changes": direction_changes(p),
            "se2_path": bool(p.shape[1] == 3)}


def _median(values: list[Any]) -> float | None:
    values = [float(v) for v in values if v is not None]
    return float(np.median(values)) if values else None


def summarize_group(runs: list[dict[str, Any]]) -> dict[str, Any] | None:
    """Kinematic numbers of one (world, planner) group of bench records, or None when its
    records carry no kinematic fields (plain point-robot experiments)."""
    kinematic = [r for r in runs if "respects_turning_radius" in r]
    if not kinematic:
        return None
    solved = [r for r in kinematic if r.get("solved")]
    respects = [r for r in solved if r.get("respects_turning_radius")]
    driven = [r for r in kinematic if "run_status" in r]
    out = {
        "turning_radius": _median([r.get("turning_radius") for r in kinematic]),
        "max_curvature_median": _median([r.get("kinematic_max_curvature") for r in solved]),
        "unbounded_curvature": sum(1 for r in solved if r.get("kinematic_max_curvature") is None),
        "respects_rate": len(respects) / len(solved) if solved else None,
        "direction_changes_median": _median([r.get("direction_changes") for r in solved]),
        "plan_heading_error_median": _median([r.get("plan_heading_error") for r in solved]),
    }
    if driven:
        out.update({
            "reached_rate": sum(1 for r in driven if r.get("reached")) / len(driven),
            "goal_error_median": _median([r.get("goal_error") for r in driven]),
            "final_heading_error_median": _median([r.get("final_heading_error") for r in driven]),
            "tracking_error_median": _median([r.get("tracking_error_mean") for r in driven]),
        })
    return out


def _informative(k: dict[str, Any]) -> bool:
    """Whether a group's kinematic numbers tell more than "point robot, polylines, not driven"."""
    return bool(k.get("turning_radius") or "reached_rate" in k
                or k.get("max_curvature_median") is not None
                or k.get("plan_heading_error_median") is not None
                or k.get("direction_changes_median"))


def format_groups(groups: list[dict[str, Any]]) -> list[str]:
    """The terminal table of the groups' kinematic numbers (empty when there are none, or when
    they say nothing: point-robot polylines on hw0's cases, which start with a heading, made
    every plain `navfw compare` print a table of r_min 0, curvature inf and dashes)."""
    rows = [g for g in groups if g.get("kinematics")]
    if not any(_informative(g["kinematics"]) for g in rows):
        return []

    def num(x: float | None, digits: int = 3) -> str:
        return "-" if x is None else f"{x:.{digits}f}"

    def pct(x: float | None) -> str:
        return "-" if x is None else f"{100 * x:.0f}%"

    def where(g: dict[str, Any]) -> str:    # the world and, when it has several, the query class
        return g["world"] + (f" {g['query_class']}" if g.get("query_class") and len(
            {h.get("query_class") for h in rows if h["world"] == g["world"]}) > 1 else "")

    gw = max([5] + [len(where(g)) for g in rows])
    gp = max([7] + [len(g["planner"]) for g in rows])
    head = (f"{'world':<{gw}} {'planner':<{gp}} {'r_min':>6} {'max curv':>9} {'<=1/r':>6} {'dir chg':>7} "
            f"{'plan dth':>8} {'reached':>8} {'pos err':>8} {'dth err':>8} {'track':>7}")
    out = ["", "kinematics (medians over solved runs; max curv 1/m, inf = a kink or a turn on the spot, "
           "'-' = no solved run; <=1/r: share of paths within the turning radius; dth = heading error, rad; driving: "
           "final position error m, final heading error, mean tracking error m)", head, "-" * len(head)]
    for g in rows:
        k = g["kinematics"]
        curv = num(k["max_curvature_median"], 2)
        if k["unbounded_curvature"] and k["max_curvature_median"] is None:
            curv = "inf"
        out.append(f"{where(g):<{gw}} {g['planner']:<{gp}} {num(k['turning_radius'], 2):>6} {curv:>9} "
                   f"{pct(k['respects_rate']):>6} {num(k['direction_changes_median'], 0):>7} "
                   f"{num(k['plan_heading_error_median']):>8} {pct(k.get('reached_rate')):>8} "
                   f"{num(k.get('goal_error_median')):>8} {num(k.get('final_heading_error_median')):>8} "
                   f"{num(k.get('tracking_error_median')):>7}")
    return out
