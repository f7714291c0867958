"""The benchmark experiment: a TOML file validated into dataclasses, errors naming the key.

Worlds carry their own queries (built-in cases, explicit pairs, random pairs, .scen files);
every planner runs on every query of every world, once per seed.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from navfw.errors import BadInput
from navfw.kinds import DEFAULT_PLUGINS
from navfw.files import read_toml
# QuerySpec lives with the queries it describes (navfw.bench.queries), re-exported here.
from navfw.bench.queries import QuerySpec, scen_map_path

MODES = ("plan", "follow", "interleave")


@dataclass(frozen=True)
class WorldSpec:
    """A world plugin under a label, with parameters and its queries."""

    label: str
    name: str
    params: dict[str, Any]
    queries: tuple[QuerySpec, ...]


@dataclass(frozen=True)
class PlannerSpec:
    """A planner plugin under a label (the same plugin may appear under several labels)."""

    label: str
    name: str
    params: dict[str, Any]
    #: The smoother applied to this entry's plans, {"name": ..., "params": {...}}, or None.
    smoother: dict[str, Any] | None = None


@dataclass(frozen=True)
class Budget:
    """Per-run limits: the planner's time_limit, the wall-clock kill limit, memory."""

    planner_time: float = 5.0
    run_timeout: float = 60.0
    memory_mb: float = 0.0          # 0: no limit


@dataclass(frozen=True)
class Experiment:
    """A whole benchmark: what to run and how many times."""

    name: str
    worlds: tuple[WorldSpec, ...]
    planners: tuple[PlannerSpec, ...]
    seeds: tuple[int, ...]
    budget: Budget = Budget()
    mode: str = "plan"
    robot: dict[str, Any] | None = None        # {"name": ..., "params": {...}}
    controller: dict[str, Any] | None = None
    radius: float | None = None
    #: Parameters of metric plugins by metric name (`[metrics]` table); the rest keep defaults.
    metric_params: dict[str, dict[str, Any]] = field(default_factory=dict)
    source_dir: str = "."
    raw: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)


def load(path: str | Path) -> Experiment:
    """Read and validate an experiment file."""
    path = Path(path)
    data = read_toml(path, "experiment")
    return parse(data, source=str(path), base_dir=path.parent)


def parse(data: dict[str, Any], source: str = "<config>", base_dir: str | Path = ".") -> Experiment:
    """Validate an experiment given as a dict (what the TOML file holds)."""
    v = _Validator(source)
    v.keys(data, "", {"name", "seeds", "budget", "worlds", "planners", "mode", "robot",
                      "controller", "radius", "metrics"})
    metric_params = v.typed(data.get("metrics", {}), "metrics", dict,
                            "a table of metric parameter tables, e.g. cusps = {angle = 45}")
    for metric, values in metric_params.items():
        v.typed(values, f"metrics.{metric}", dict, "a table of that metric's parameters")
    name = v.typed(data.get("name", Path(source).stem), "name", str)
    seeds = _seeds(v, data.get("seeds", 1))
    budget = _budget(v, data.get("budget", {}))
    mode = v.typed(data.get("mode", "plan"), "mode", str)
    if mode not in MODES:
        v.fail("mode", f"{mode!r} is not one of {', '.join(MODES)}")
    robot = _plugin(v, data["robot"], "robot") if "robot" in data else None
    controller = _plugin(v, data["controller"], "controller") if "controller" in data else None
    if controller is not None and mode == "plan":
        mode = "interleave"
    if mode != "plan" and controller is None:
        controller = {"name": DEFAULT_PLUGINS["controller"], "params": {}}
    radius = data.get("radius")
    if radius is not None:
        radius = v.number(radius, "radius", low=0.0)
        if robot is not None or mode != "plan":
            v.fail("radius", "is the disc of plan-only runs without a robot; a robot plans and is "
                   "judged for its own footprint: give robot.params.radius or robot.params.footprint")
    worlds_raw = v.typed(data.get("worlds"), "worlds", list, "a list of [[worlds]] tables")
    planners_raw = v.typed(data.get("planners"), "planners", list, "a list of [[planners]] tables")
    if not worlds_raw:
        v.fail("worlds", "at least one [[worlds]] table is required")
    if not planners_raw:
        v.fail("planners", "at least one [[planners]] table is required")
    base = Path(base_dir)
    worlds = tuple(_world(v, w, f"worlds[{i}]", base) for i, w in enumerate(worlds_raw))
    planners = tuple(_planner(v, p, f"planners[{i}]") for i, p in enumerate(planners_raw))
    _unique(v, [w.label for w in worlds], "worlds", "label")
    _unique(v, [p.label for p in planners], "planners", "label")
    return Experiment(name, worlds, planners, seeds, budget, mode, robot, controller, radius,
                      {k: dict(v) for k, v in metric_params.items()}, str(base), data)


class _Validator:
    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, key: str, message: str) -> None:
        raise BadInput(f"{self.source}: {key}: {message}")

    def keys(self, table: Any, where: str, allowed: set[str]) -> None:
        if not isinstance(table, dict):
            self.fail(where or "top level", "expected a table")
        for key in table:
            if key not in allowed:
                from navfw.params import suggest
                self.fail(f"{where}.{key}" if where else key,
                          f"unknown key{suggest(key, sorted(allowed))} (allowed: {', '.join(sorted(allowed))})")

    def typed(self, value: Any, key: str, typ: type, what: str | None = None) -> Any:
        if not isinstance(value, typ) or (typ is int and isinstance(value, bool)):
            self.fail(key, f"expected {what or typ.__name__}, got {value!r}")
        return value

    def number(self, value: Any, key: str, low: float | None = None, integer: bool = False) -> Any:
        ok = isinstance(value, int) if integer else isinstance(value, (int, float))
        if isinstance(value, bool) or not ok or not math.isfinite(value):
            self.fail(key, f"expected {'an integer' if integer else 'a number'}, got {value!r}")
        if low is not None and value < low:
            self.fail(key, f"{value!r} must be >= {low:g}")
        return value if integer else float(value)

    def pose(self, value: Any, key: str):
        """[x, y] or [x, y, theta] (radians, wrapped into [-pi, pi)) -> a Pose."""
        from navfw.pose import Pose

        if not (isinstance(value, list) and len(value) in (2, 3)):
            self.fail(key, f"expected [x, y] or [x, y, theta], got {value!r}")
        return Pose(*(self.number(c, key) for c in value))

    def point(self, value: Any, key: str) -> tuple[float, float]:
        if not (isinstance(value, list) and len(value) == 2):
            self.fail(key, f"expected [x, y], got {value!r}")
        return (self.number(value[0], key), self.number(value[1], key))


#: At most this many seeds per (world, query, planner): a typo such as `seeds = 100000000`
#: is refused at once instead of building (and trying to hold) a hundred million tasks.
MAX_SEEDS = 100_000
#: At most this many runs in one experiment (split a bigger one into several folders).
MAX_RUNS = 1_000_000


def _seeds(v: _Validator, value: Any) -> tuple[int, ...]:
    if isinstance(value, int) and not isinstance(value, bool):
        if value < 1:
            v.fail("seeds", f"{value} runs per combination: must be >= 1")
        if value > MAX_SEEDS:
            v.fail("seeds", f"{value} runs per combination: at most {MAX_SEEDS} (see docs/reliability.md)")
        return tuple(range(value))
    if isinstance(value, list) and len(value) > MAX_SEEDS:
        v.fail("seeds", f"{len(value)} seeds: at most {MAX_SEEDS} (see docs/reliability.md)")
    if isinstance(value, list) and value and all(isinstance(s, int) and not isinstance(s, bool) for s in value):
        if len(set(value)) != len(value):
            v.fail("seeds", "seeds must be distinct")
        return tuple(value)
    v.fail("seeds", f"expected a number of runs (int >= 1) or a list of integer seeds, got {value!r}")
    raise AssertionError


def _budget(v: _Validator, table: Any) -> Budget:
    v.keys(table, "budget", {"planner_time", "run_timeout", "memory_mb"})
    planner_time = v.number(table.get("planner_time", 5.0), "budget.planner_time", low=1e-6)
    run_timeout = v.number(table.get("run_timeout", max(60.0, 3 * planner_time)), "budget.run_timeout",
                           low=1e-3)
    memory = v.number(table.get("memory_mb", 0.0), "budget.memory_mb", low=0.0)
    if run_timeout < planner_time:
        v.fail("budget.run_timeout", f"{run_timeout:g} s is below budget.planner_time "
               f"({planner_time:g} s): every slow run would be killed")
    return Budget(planner_time, run_timeout, memory)


def _plugin(v: _Validator, value: Any, key: str) -> dict[str, Any]:
    if isinstance(value, str):
        return {"name": value, "params": {}}
    v.keys(value, key, {"name", "params"})
    name = v.typed(value.get("name"), f"{key}.name", str, "a plugin name")
    params = v.typed(value.get("params", {}), f"{key}.params", dict, "a table of parameters")
    return {"name": name, "params": dict(params)}


def _world(v: _Validator, table: Any, key: str, base: Path) -> WorldSpec:
    v.keys(table, key, {"name", "label", "params", "queries"})
    name = v.typed(table.get("name"), f"{key}.name", str, "a world plugin name")
    label = v.typed(table.get("label", name), f"{key}.label", str)
    params = dict(v.typed(table.get("params", {}), f"{key}.params", dict, "a table of parameters"))
    raw = table.get("queries", [{"cases": "all"}])
    queries = tuple(_query(v, q, f"{key}.queries[{i}]", base)
                    for i, q in enumerate(v.typed(raw, f"{key}.queries", list, "a list of query tables")))
    if not queries:
        v.fail(f"{key}.queries", "at least one query is required")
    if "file" in params and isinstance(params["file"], str) and params["file"]:
        params["file"] = str(_resolve(base, params["file"]))
    scen = [q for q in queries if q.kind == "scen"]
    if name == "movingai" and not params.get("file") and scen:
        params["file"] = str(scen_map_path(scen[0].scen))
    return WorldSpec(label, name, params, queries)


def _query(v: _Validator, table: Any, key: str, base: Path) -> QuerySpec:
    kinds = [k for k in ("cases", "start", "random", "scen") if isinstance(table, dict) and k in table]
    if len(kinds) != 1:
        v.fail(key, "a query table needs exactly one of: cases = \"all\" | [names], "
               "start/goal = [x, y], random = N, scen = \"file.scen\"")
    kind = kinds[0]
    if kind == "cases":
        v.keys(table, key, {"cases"})
        cases = table["cases"]
        if cases == "all":
            return QuerySpec("cases")
        if not (isinstance(cases, list) and cases and all(isinstance(c, str) for c in cases)):
            v.fail(f"{key}.cases", f"expected \"all\" or a list of case names, got {cases!r}")
        return QuerySpec("cases", cases=tuple(cases))
    if kind == "start":
        v.keys(table, key, {"start", "goal", "name"})
        if "goal" not in table:
            v.fail(f"{key}.goal", "a query with a start needs a goal")
        start, goal = v.pose(table["start"], f"{key}.start"), v.pose(table["goal"], f"{key}.goal")
        name = v.typed(table.get("name", f"({','.join(f'{c:g}' for c in start.as_list())})->"
                                         f"({','.join(f'{c:g}' for c in goal.as_list())})"),
                       f"{key}.name", str)
        return QuerySpec("pair", name=name, start=start, goal=goal)
    if kind == "random":
        v.keys(table, key, {"random", "seed", "min_distance"})
        count = v.number(table["random"], f"{key}.random", low=1, integer=True)
        seed = v.number(table.get("seed", 0), f"{key}.seed", low=0, integer=True)
        dmin = v.number(table.get("min_distance", 0.0), f"{key}.min_distance", low=0.0)
        return QuerySpec("random", count=count, seed=seed, min_distance=dmin)
    v.keys(table, key, {"scen", "limit", "buckets"})
    scen = v.typed(table["scen"], f"{key}.scen", str, "a path to a .scen file")
    limit = v.number(table.get("limit", 0), f"{key}.limit", low=0, integer=True)
    buckets = table.get("buckets", [])
    if not (isinstance(buckets, list) and all(isinstance(b, int) for b in buckets)):
        v.fail(f"{key}.buckets", f"expected a list of bucket numbers, got {buckets!r}")
    path = _resolve(base, scen)
    if not path.is_file():
        unset = "  (an environment variable in it is not set)" if "$" in str(path) else ""
        v.fail(f"{key}.scen", f"{path}: no such file{unset}")
    return QuerySpec("scen", scen=str(path), limit=limit, buckets=tuple(buckets))


def _planner(v: _Validator, table: Any, key: str) -> PlannerSpec:
    v.keys(table, key, {"name", "label", "params", "smoother"})
    name = v.typed(table.get("name"), f"{key}.name", str, "a planner plugin name")
    params = v.typed(table.get("params", {}), f"{key}.params", dict, "a table of parameters")
    smoother = _smoother(v, table["smoother"], f"{key}.smoother") if "smoother" in table else None
    default_label = name if smoother is None else f"{name}+{smoother['name']}"
    label = v.typed(table.get("label", default_label), f"{key}.label", str)
    return PlannerSpec(label, name, dict(params), smoother)


def _smoother(v: _Validator, value: Any, key: str) -> dict[str, Any]:
    """`smoother = "NAME"` or `smoother = {name = "NAME", params = {...}}`."""
    if isinstance(value, str):
        return {"name": value, "params": {}}
    table = v.typed(value, key, dict, 'a smoother name or a table {name = "...", params = {...}}')
    v.keys(table, key, {"name", "params"})
    name = v.typed(table.get("name"), f"{key}.name", str, "a smoother plugin name")
    params = v.typed(table.get("params", {}), f"{key}.params", dict, "a table of parameters")
    return {"name": name, "params": dict(params)}


def _unique(v: _Validator, labels: list[str], key: str, what: str) -> None:
    seen: set[str] = set()
    for i, label in enumerate(labels):
        if label in seen:
            v.fail(f"{key}[{i}].{what}", f"{label!r} is used twice; give each entry its own label")
        seen.add(label)


def _resolve(base: Path, path: str) -> Path:
    p = Path(os.path.expandvars(path)).expanduser()
    return p if p.is_absolute() else (base / p)


EXAMPLE = '''\
# A navfw benchmark experiment.  Run it with:  navfw bench THIS.toml --out DIR
# Every planner runs on every query of every world, once per seed.

name = "grid-vs-sampling"
seeds = 5                 # runs per (world, query, planner): seeds 0..4 (or a list: [0, 7, 42])
mode = "plan"             # plan | follow | interleave (follow/interleave drive a robot)
# radius = 0.0            # disc planned for without a robot (a robot plans for its footprint)
# robot = "unicycle"      # with a controller, each run also drives the robot:
# controller = { name = "p", params = {} }

[budget]
planner_time = 2.0        # each planner's time_limit parameter, in seconds
run_timeout = 30.0        # wall-clock limit of a whole run; beyond it the run is killed -> "timeout"
memory_mb = 0             # memory a run may allocate, in MB (0 = no limit); beyond it -> "crash"

[[worlds]]
name = "hw0"              # any installed world plugin (`navfw list`)
queries = [
  { cases = "all" },                                    # the world's built-in cases
  { start = [2.45, -3.55], goal = [0.95, -1.55], name = "my-query" },
  { random = 4, seed = 1, min_distance = 3.0 },         # 4 random valid, connected pairs
]

# [[worlds]]
# label = "random-32"     # a label lets the same plugin appear with other parameters
# name = "movingai"
# params = { file = "maps/random-32-32-10.map" }        # relative to this file
# queries = [ { scen = "maps/random-32-32-10-random-1.scen", limit = 20 } ]   # optimal lengths known

[[planners]]
name = "astar"

[[planners]]
label = "astar-octile"    # the same planner again, other settings, its own label
name = "astar"
params = { diagonal_cost = "sqrt2", corner_cutting = false }

[[planners]]
name = "astar-online"

[[planners]]
name = "rrtstar"          # a sampling planner (OMPL)
params = { range = 0.5, iterations = 2000, time_limit = 10.0 }   # iterations end the run, the time
                          # limit is a backstop above budget.planner_time: reproducible under load

[[planners]]
name = "prm"              # a roadmap planner: iterations (or milestones) make it reproducible
params = { iterations = 600, time_limit = 10.0 }
'''
