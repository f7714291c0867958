"""Plugin-author mistakes, caught where navfw first meets them: one line naming the plugin,
what is wrong and what to change (navfw.errors.PluginContractError, exit 3), instead of an
AttributeError deep inside the runner.

Checked: a plugin's `Params` (a frozen dataclass whose every field is made with `param()`),
and the first answer of each method a run calls: a planner's `solve` (a `Plan` with a
`PlanStatus` and an (N, 2) or (N, 3) path), a controller's `command` (a `Command`), a robot's
`initial_state`/`step` and an estimator's `reset`/`update` (a `RobotState`), a world's
`collision` (None or a description string).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from navfw.errors import PluginContractError
# Params checks live with the parameters (navfw.params, the base layer); re-exported here.
from navfw.params import check_params_class  # noqa: F401
from navfw.types import Command, Plan, PlanStatus, RobotState


def _label(owner: Any) -> str:
    label = getattr(owner, "label", None)
    return label() if callable(label) else str(owner)


def _type(value: Any) -> str:
    return "None" if value is None else type(value).__name__


def plan(planner: Any, value: Any) -> Any:
    """`value` if it is a usable Plan from `planner.solve`, else PluginContractError."""
    # What every built-in returns, recognised in a few type reads (this runs once per plan):
    # a Plan whose status is a PlanStatus and whose path is an (N, 2) or (N, 3) float array,
    # non-empty when solved. Anything else takes the checks below, which name the mistake.
    path = getattr(value, "path", None)
    if type(path) is np.ndarray and path.dtype.kind == "f" and path.ndim == 2 \
            and isinstance(value, Plan) and type(value.status) is PlanStatus:
        if path.shape[1] in (2, 3) and (len(path) or value.status is not PlanStatus.SOLVED):
            return value
    who = _label(planner)
    if not isinstance(value, Plan):
        hint = (" (an array of waypoints? wrap it: Plan(PlanStatus.SOLVED, path, cost))"
                if isinstance(value, (np.ndarray, list, tuple)) else "")
        raise PluginContractError(f"{who}: solve() returned {_type(value)}, not a navfw.Plan{hint}")
    if not isinstance(value.status, PlanStatus):
        raise PluginContractError(
            f"{who}: solve() returned a Plan whose status is {value.status!r}, not a PlanStatus "
            f"member: use e.g. PlanStatus.SOLVED")
    try:
        path = np.asarray(value.path, dtype=float)
    except (TypeError, ValueError):
        raise PluginContractError(f"{who}: solve() returned a Plan whose path is not numbers: "
                                  "give an (N, 2) array of x, y or (N, 3) of x, y, theta") from None
    if value.status.ok and (path.ndim != 2 or path.shape[1] not in (2, 3) or len(path) < 1):
        raise PluginContractError(
            f"{who}: solve() returned a solved Plan whose path has shape {path.shape}: give an "
            "(N, 2) array of x, y or (N, 3) of x, y, theta, start first")
    if not isinstance(value.path, np.ndarray) and value.status.ok:
        value.path = path
    return value


def command(controller: Any, value: Any) -> Any:
    """`value` if it is a navfw Command, else PluginContractError."""
    if not isinstance(value, Command):
        raise PluginContractError(
            f"{_label(controller)}: command() returned {_type(value)}, not a navfw.Command: "
            "return Command(v, w)")
    return value


def state(plugin: Any, method: str, value: Any) -> Any:
    """`value` if it is a navfw RobotState (what robots and estimators return), else an error."""
    if not isinstance(value, RobotState):
        raise PluginContractError(
            f"{_label(plugin)}: {method}() returned {_type(value)}, not a navfw.RobotState: "
            "return RobotState(x, y, theta, v, w)")
    return value


def collision(world: Any, value: Any) -> Any:
    """`value` if it is what `collision` answers (None, or a non-empty description), else an error."""
    if value is None or (isinstance(value, str) and value):
        return value
    hint = " (True/False? return None when free, a string saying what is hit otherwise)" \
        if isinstance(value, bool) else ": return None when free, a string saying what is hit"
    raise PluginContractError(f"{_label(world)}: collision() returned {value!r}, not None or a "
                              f"description{hint}")
