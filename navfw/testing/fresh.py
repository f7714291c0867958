"""Plans in fresh interpreter processes: a planner's plans must not depend on what a process
randomises (`hash()` of strings under PYTHONHASHSEED, object addresses, set order), because a
bench runs each query in its own process and `--replay` repeats a run in a new one."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from typing import Any, Mapping

from navfw.testing.runner import Skipped
from navfw.testing.worlds import SOLVABLE, Query, kit_world

#: The two hash seeds the two fresh processes get (any two differing values would do).
HASH_SEEDS = ("1", "2")
#: The queries planned in each process: the kit's solvable queries (the open square, the wall
#: with a gap for a point and for a box), each at its own seed.
QUERIES = ((0, 3), (1, 11), (3, 5))
#: Seconds one fresh process may take before the check fails on it.
TIMEOUT_S = 900.0

_CHILD = ("import json, sys\n"
          "spec = json.loads(sys.stdin.read())\n"
          "sys.path[:0] = spec['sys_path']\n"
          "from navfw.testing.fresh import serve\n"
          "print(json.dumps(serve(spec)))\n")


def importable(cls: type) -> str | None:
    """Why a fresh process cannot import `cls` (defined in a script or a function), or None."""
    module = sys.modules.get(cls.__module__)
    if cls.__module__ == "__main__" or "<locals>" in cls.__qualname__:
        return f"{cls.__qualname__} is defined in {'a function' if '<locals>' in cls.__qualname__ else 'the running script'}"
    if module is None or not getattr(module, "__file__", None):
        return f"its module {cls.__module__!r} is not a file a fresh process can import"
    return None


def queries() -> list[tuple[Query, int]]:
    """(query, seed) pairs each process plans."""
    return [(SOLVABLE[index], seed) for index, seed in QUERIES]


def serve(spec: Mapping[str, Any]) -> list[dict[str, Any]]:
    """In the fresh process: import the class, plan every query, return exact summaries."""
    import importlib

    obj: Any = importlib.import_module(spec["module"])
    for part in spec["qualname"].split("."):
        obj = getattr(obj, part)
    planner = obj(**spec["params"])
    return [summary(planner, q, seed) for q, seed in queries()]


def summary(planner: Any, query: Query, seed: int) -> dict[str, Any]:
    """A plan as exact text (floats in hex), so two processes compare bit for bit."""
    import numpy as np

    plan = planner.plan(kit_world(query.layout), query.start, query.goal, radius=query.radius,
                        seed=seed, footprint=query.footprint)
    path = [] if plan.path is None else np.asarray(plan.path, dtype=float).tolist()
    return {"query": query.title, "seed": seed, "status": plan.status.value,
            "cost": float(plan.cost).hex(), "path": [[float(v).hex() for v in row] for row in path]}


def check_fresh_processes(cls: type, params: Mapping[str, Any]) -> str:
    """Plan the kit's queries in two fresh processes with different hash seeds; they must agree."""
    from navfw.testing.runner import require

    why = importable(cls)
    if why is not None:
        return Skipped(f"{why}: a fresh process cannot import it (move it into a module)")
    spec = json.dumps({"module": cls.__module__, "qualname": cls.__qualname__,
                       "params": dict(params), "sys_path": [p for p in sys.path if p]})
    children = []
    for seed in HASH_SEEDS:
        env = {**os.environ, "PYTHONHASHSEED": seed, "MPLBACKEND": "Agg"}
        children.append(subprocess.Popen([sys.executable, "-c", _CHILD], stdin=subprocess.PIPE,
                                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                         text=True, env=env))
    answers = []
    for seed, child in zip(HASH_SEEDS, children):
        try:
            out, err = child.communicate(spec, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            for c in children:
                c.kill()
            raise AssertionError(f"a fresh process (PYTHONHASHSEED={seed}) took over {TIMEOUT_S:g} s")
        last = (err.strip().splitlines() or ["no output"])[-1]
        require(child.returncode == 0, f"a fresh process (PYTHONHASHSEED={seed}) failed: {last}")
        answers.append(json.loads(out.strip().splitlines()[-1]))
    first, second = answers
    for a, b in zip(first, second):
        where = f"{a['query']}, seed {a['seed']}"
        require(a["status"] == b["status"], f"{where}: status {a['status']} in one fresh process, "
                f"{b['status']} in another (PYTHONHASHSEED {HASH_SEEDS[0]} vs {HASH_SEEDS[1]})")
        require(a["path"] == b["path"] and a["cost"] == b["cost"],
                f"{where}: the same seed gives different plans in two fresh processes "
                f"({len(a['path'])} vs {len(b['path'])} waypoints, cost "
                f"{float.fromhex(a['cost']):.6g} vs {float.fromhex(b['cost']):.6g}; PYTHONHASHSEED "
                f"{HASH_SEEDS[0]} vs {HASH_SEEDS[1]}): does it order by hash(), id() or a set?")
    return f"{len(first)} plans identical (PYTHONHASHSEED {' and '.join(HASH_SEEDS)})"
