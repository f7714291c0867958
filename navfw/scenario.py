"""Runs from files: scenario TOML files, and the inputs of a recorded result.json.

A scenario names the plugins (with parameters) and the query of a run; the `run` command
lays its own flags over it. `config_from_inputs` rebuilds the exact RunConfig of a recorded
run so that `navfw run --replay result.json` can repeat it.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from navfw.errors import BadInput
from navfw.params import suggest
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
from navfw.parsing import parse_perturb, recorded_pose

#: Every key a scenario file may hold, with what it is (shown in errors and docs/running.md).
SCENARIO_KEYS = {
    "world": "plugin", "planner": "plugin", "robot": "plugin", "controller": "plugin",
    "estimator": "plugin", "smoother": "plugin", "case": "string", "start": "pose", "goal": "pose",
    "mode": "string", "seed": "integer", "perturb": "perturb", "waypoint_threshold": "positive",
    "goal_threshold": "positive", "max_time": "positive", "stall_time": "positive",
    "out": "path", "animate": "path",
}


def load_scenario(path: str | Path) -> dict[str, Any]:
    """Read and validate a scenario TOML file into plain values keyed like SCENARIO_KEYS.

    Plugins become {"name": str, "params": dict}; start/goal Poses; perturb (after, dx, dy);
    relative paths (`out`, `animate`, and plugin parameters naming files that exist next to
    the scenario) are resolved against the scenario's folder.
    """
    from navfw.files import read_toml

    path = Path(path)
    data = read_toml(path, "scenario")
    where = str(path)
    base = path.resolve().parent
    out: dict[str, Any] = {}
    for key, value in data.items():
        kind = SCENARIO_KEYS.get(key)
        if kind is None:
            raise BadInput(f"{where}: unknown key {key!r}{suggest(key, list(SCENARIO_KEYS))} "
                           f"(valid: {', '.join(SCENARIO_KEYS)})")
        out[key] = _convert(kind, value, f"{where}: {key}", base)
    return out


def _convert(kind: str, value: Any, where: str, base: Path) -> Any:
    if kind == "plugin":
        return _plugin(value, where, base)
    if kind == "string":
        if not isinstance(value, str):
            raise BadInput(f"{where}: expected a string, got {value!r}")
        return value
    if kind == "pose":
        return _pose(value, where)
    if kind == "integer":
        if isinstance(value, bool) or not isinstance(value, int):
            raise BadInput(f"{where}: expected an integer, got {value!r}")
        return value
    if kind == "positive":
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not (value > 0 and math.isfinite(value)):
            raise BadInput(f"{where}: expected a positive number, got {value!r}")
        return float(value)
    if kind == "perturb":
        return _perturb(value, where)
    if kind == "path":
        if not isinstance(value, str) or not value:
            raise BadInput(f"{where}: expected a file or folder name, got {value!r}")
        p = Path(value).expanduser()
        return str(p if p.is_absolute() else base / p)
    raise AssertionError(kind)


def _plugin(value: Any, where: str, base: Path) -> dict[str, Any]:
    if isinstance(value, str):
        return {"name": value, "params": {}}
    if not isinstance(value, dict):
        raise BadInput(f"{where}: expected a plugin name or a table with name and params, got {value!r}")
    table = where.rsplit(": ", 1)[-1]
    for key in value:
        if key in SCENARIO_KEYS:
            raise BadInput(f"{where}: unknown key {key!r}: in TOML, keys after a [{table}] header "
                           "belong to that table; put top-level keys before the first [table]")
        if key not in ("name", "params"):
            raise BadInput(f"{where}: unknown key {key!r} (a plugin table holds `name` and a "
                           f"`params` table; put parameters under [{table}.params])")
    name = value.get("name")
    if not isinstance(name, str) or not name:
        raise BadInput(f"{where}: `name` (the plugin's name) is required")
    params = value.get("params", {})
    if not isinstance(params, dict):
        raise BadInput(f"{where}.params: expected a table of parameter values, got {params!r}")
    resolved = {}
    for key, v in params.items():
        if isinstance(v, (dict, list)):
            raise BadInput(f"{where}.params.{key}: expected a single value, got {v!r}")
        if isinstance(v, str) and v and not Path(v).expanduser().is_absolute() and (base / v).exists():
            v = str(base / v)
        resolved[key] = v
    return {"name": name, "params": resolved}


def _point(value: Any, where: str) -> tuple[float, float]:
    if isinstance(value, (list, tuple)) and len(value) == 2 and all(
            isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c) for c in value):
        return float(value[0]), float(value[1])
    raise BadInput(f"{where}: expected a point [x, y] of two finite numbers, got {value!r}")


def _pose(value: Any, where: str):
    """[x, y] or [x, y, theta] (radians) -> a Pose (heading wrapped into [-pi, pi), or None)."""
    from navfw.pose import Pose

    if isinstance(value, (list, tuple)) and len(value) in (2, 3) and all(
            isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c) for c in value):
        return Pose(*value)
    raise BadInput(f"{where}: expected a pose [x, y] or [x, y, theta] of finite numbers "
                   f"(theta in radians), got {value!r}")


def _perturb(value: Any, where: str) -> tuple[int, float, float]:
    if isinstance(value, str):
        try:
            return parse_perturb(value)
        except BadInput:
            raise BadInput(f"{where}: {value!r} is not N:DX,DY (e.g. \"15:0,-1.2\")") from None
    if isinstance(value, dict):
        unknown = [k for k in value if k not in ("after", "dx", "dy")]
        if unknown or "after" not in value:
            raise BadInput(f"{where}: expected {{after = N, dx = DX, dy = DY}}, got {value!r}")
        value = [value["after"], value.get("dx", 0.0), value.get("dy", 0.0)]
    if isinstance(value, (list, tuple)) and len(value) == 3 and isinstance(value[0], int) \
            and not isinstance(value[0], bool) and value[0] >= 1:
        dx, dy = _point(value[1:], where)
        return int(value[0]), dx, dy
    raise BadInput(f"{where}: expected \"N:DX,DY\", [N, DX, DY] or {{after = N, dx = DX, dy = DY}} "
                   f"with N >= 1, got {value!r}")


def config_from_inputs(inputs: dict[str, Any], where: str = "result.json"):
    """The RunConfig that repeats a recorded run: every parameter after defaults, same seed."""
    from navfw.runner import Perturb, PluginChoice, RunConfig

    try:
        def choice(kind: str) -> PluginChoice | None:
            entry = inputs.get(kind)
            if entry is None:
                return None
            return PluginChoice(entry["name"], dict(entry.get("params") or {}))

        perturb = inputs.get("perturb")
        case = inputs.get("case")
        start, goal = (recorded_pose(inputs[k]) for k in ("start", "goal"))
        return RunConfig(
            world=choice("world"), planner=choice("planner"), robot=choice("robot"),
            controller=choice("controller"), estimator=choice("estimator"),
            smoother=choice("smoother"), metric_params=dict(inputs.get("metrics") or {}), case=case, start=None if case else start, goal=None if case else goal,
            mode=inputs["mode"], seed=int(inputs["seed"]),
            perturb=None if perturb is None else Perturb(int(perturb[0]), float(perturb[1]), float(perturb[2])),
            waypoint_threshold=inputs.get("waypoint_threshold"),
            goal_threshold=inputs.get("goal_threshold"),
            max_time=float(inputs.get("max_time", 20000.0)),
            stall_time=float(inputs.get("stall_time", 120.0)),
            snapshot_every=float(inputs.get("snapshot_every", 5.0)),
            radius=float(inputs.get("radius", 0.0)),
        )
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise BadInput(f"{where}: its `inputs` are incomplete or malformed ({type(exc).__name__}: {exc})") from None
