"""The kinematic problem set of `navfw compare --kinematic` and examples/kinematic.toml.

hw0's six cases with headings: each starts at the seed's heading -pi/2 (the case's own start
pose) and must end facing the direction from start to goal, rounded to the nearest 45 degrees
(the homework leaves the goal heading free; a fixed, explainable rule makes the final heading
measurable); plus the example scenes' [[case]] queries (a parallel parking spot, a corridor with a
U-turn), each scene its own world entry.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from navfw.errors import BadInput

#: The example scenes (examples/scenes/, shipped as navfw.scenes), used when none are given.
EXAMPLE_SCENES = ("parking.toml", "uturn.toml")


def approach_heading(start: tuple[float, float], goal: tuple[float, float]) -> float:
    """The direction from start to goal rounded to the nearest multiple of pi/4, in [-pi, pi)."""
    from navfw.pose import wrap_angle

    raw = math.atan2(goal[1] - start[1], goal[0] - start[0])
    return wrap_angle(round(raw / (math.pi / 4)) * (math.pi / 4))


def hw0_worlds() -> list[dict[str, Any]]:
    """hw0's cases with headings, as bench [[worlds]] tables (coarse and fine grids apart)."""
    from navfw import registry

    cls = registry.load("world", "hw0")
    by_params: dict[str, dict[str, Any]] = {}
    for name, case in cls.cases.items():
        label = "hw0-" + name.split("-")[0]            # hw0-coarse, hw0-fine
        entry = by_params.setdefault(label, {"name": "hw0", "label": label,
                                             "params": dict(case.world_params), "queries": []})
        start = [case.start[0], case.start[1], case.start.theta]
        goal = [case.goal[0], case.goal[1], approach_heading(case.start, case.goal)]
        entry["queries"].append({"name": name, "start": start, "goal": goal})
    return list(by_params.values())


def default_scene_folder() -> Path:
    """The example scenes: examples/scenes/ of the source tree, installed with every navfw
    (editable or not) as the package data `navfw.scenes` (pyproject.toml's package-dir)."""
    import importlib.util

    spec = importlib.util.find_spec("navfw.scenes")
    if spec is not None and spec.submodule_search_locations:
        for folder in spec.submodule_search_locations:
            if all((Path(folder) / name).is_file() for name in EXAMPLE_SCENES):
                return Path(folder)
    return Path(__file__).resolve().parents[2] / "examples" / "scenes"   # a bare source tree


def scene_worlds(files: list[str] | None = None) -> list[dict[str, Any]]:
    """One [[worlds]] table per scene file, running the file's own [[case]] queries."""
    if files is None:
        folder = default_scene_folder()
        files = [str(folder / name) for name in EXAMPLE_SCENES]
        missing = [f for f in files if not Path(f).is_file()]
        if missing:
            raise BadInput(f"the example scenes are not next to this navfw ({missing[0]} is missing); "
                           "give scene files with --scenes A.toml,B.toml")
    out = []
    for f in files:
        from navfw.scene.scenefile import load_scene

        scene = load_scene(f)
        if not scene.cases:
            raise BadInput(f"scene file {f!r}: has no [[case]] queries to compare on")
        out.append({"name": "scene", "label": Path(f).stem, "params": {"file": str(Path(f).resolve())},
                    "queries": [{"cases": "all"}]})
    return out


def worlds(scene_files: list[str] | None = None) -> list[dict[str, Any]]:
    """Every world table of the kinematic problem set."""
    return hw0_worlds() + scene_worlds(scene_files)
