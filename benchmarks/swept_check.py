"""An independent swept-footprint check of solved paths, with shapely (no navfw collision code).

    python benchmarks/swept_check.py RUNS_DIR [RUNS_DIR ...]   # a bench or suite output folder

Why: issue 19 is judged on "every solved path valid under an independent swept-footprint
check". This script is that check done apart from navfw: obstacles are read from the scene's
TOML file itself (circles as polygons circumscribing them, boxes, polygons with holes) or, for
grid worlds, from the map's uninflated cells (navfw only loads the map's cells); the robot's
footprint is placed with shapely at poses interpolated densely between consecutive path rows
(along the arc tangent to the first row through the second where the rows are on one, else the
straight move with the heading turning the short way), no footprint point moving more than
`--travel` metres (default 5 mm) between two placed poses, and a disc footprint is swept
exactly (the path's segments buffered by the radius). A path is invalid when a placed
footprint overlaps an obstacle by more than `--overlap` m^2 (default 1e-10: touching is not a
collision). Every solved record of every folder is checked; the script prints per folder the
solved paths, the invalid ones and where each first overlaps, and exits 1 if any is invalid.

`check_path` is also imported by benchmarks/se2_vs_ompl.py for its `swept` column.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
from shapely import STRtree
from shapely.affinity import rotate, translate
from shapely.geometry import LineString, Point, Polygon, box

TRAVEL = 0.005
OVERLAP = 1e-10


def _statements(text: str) -> str:
    """TOML from a scene file whose lines may hold several `key = value` statements split by
    "; " (navfw's one-line form): each becomes its own line (outside strings and brackets)."""
    out, depth, quote, comment = [], 0, "", False
    for ch in text:
        if comment:
            comment = ch != "\n"
        elif quote:
            quote = "" if ch == quote else quote
        elif ch == "#":
            comment = True
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == ";" and depth == 0:
            ch = "\n"
        out.append(ch)
    return "".join(out)


def scene_obstacles(path: Path) -> list[Any]:
    """The obstacles of a scene TOML file as shapely geometry (circles circumscribed: never
    smaller than the true circle)."""
    text = path.read_text()
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        data = tomllib.loads(_statements(text))
    shapes = []
    for entry in data.get("obstacle", []):
        kind = entry["shape"]
        if kind == "circle":
            (cx, cy), r = entry["center"], float(entry["radius"])
            n = 512
            corner = r / math.cos(math.pi / n)
            shapes.append(Polygon([(cx + corner * math.cos(2 * math.pi * (k + 0.5) / n),
                                    cy + corner * math.sin(2 * math.pi * (k + 0.5) / n))
                                   for k in range(n)]))
        elif kind == "box":
            (cx, cy), (w, h) = entry["center"], entry["size"]
            shape = box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
            shapes.append(rotate(shape, float(entry.get("angle", 0.0)), origin=(cx, cy),
                                 use_radians=True))
        elif kind == "polygon":
            shapes.append(Polygon(entry["points"], entry.get("holes", [])))
        else:
            raise ValueError(f"{path}: unknown obstacle shape {kind!r}")
    return shapes


def grid_obstacles(world: Any) -> list[Any]:
    """A grid world's blocked cells (its uninflated map) as squares."""
    raw = world.layers.raw
    iy, ix = np.nonzero(raw.blocked)
    x0 = raw.xmin + ix * raw.resolution
    y0 = raw.ymin + iy * raw.resolution
    return [box(x, y, x + raw.resolution, y + raw.resolution) for x, y in zip(x0, y0)]


def parse_footprint(text: str | None) -> tuple[str, Any]:
    """("disc", radius) or ("polygon", robot-frame vertices) from navfw's footprint text."""
    if not text:
        return "disc", 0.0
    kind, _, spec = text.partition(":")
    if kind == "disc":
        return "disc", float(spec)
    if kind == "box":
        length, width = (float(v) for v in re.split("[xX]", spec))
        return "polygon", [(-length / 2, -width / 2), (length / 2, -width / 2),
                           (length / 2, width / 2), (-length / 2, width / 2)]
    if kind == "polygon":
        return "polygon", [tuple(float(c) for c in p.split(",")) for p in spec.split(";") if p]
    raise ValueError(f"footprint {text!r}: not disc:, box: or polygon:")


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def dense_poses(rows: np.ndarray, reach: float, travel: float = TRAVEL) -> np.ndarray:
    """Poses between consecutive rows, no footprint point (within `reach` of the reference
    point) moving more than `travel` between two of them."""
    out = [rows[0]]
    for (xa, ya, ta), (xb, yb, tb) in zip(rows[:-1], rows[1:]):
        chord = math.hypot(xb - xa, yb - ya)
        dth = _wrap(tb - ta)
        bearing = math.atan2(yb - ya, xb - xa) if chord > 1e-12 else ta
        ahead = abs(_wrap(bearing - ta - dth / 2))
        on_arc = chord > 1e-12 and min(ahead, math.pi - ahead) < 1e-6 and abs(dth) > 1e-12
        arc = chord * (abs(dth) / 2) / math.sin(abs(dth) / 2) if on_arc else chord
        n = max(1, math.ceil((arc + reach * abs(dth)) / travel))
        for j in range(1, n + 1):
            u = j / n
            t = ta + u * dth
            if on_arc:
                sign = 1.0 if ahead <= math.pi / 2 else -1.0
                rad = sign * arc / dth
                out.append((xa + rad * (math.sin(t) - math.sin(ta)),
                            ya - rad * (math.cos(t) - math.cos(ta)), t))
            else:
                out.append((xa + u * (xb - xa), ya + u * (yb - ya), t))
    return np.asarray(out, dtype=float)


def check_path(obstacles: list[Any], footprint: tuple[str, Any], path: Any,
               travel: float = TRAVEL, overlap: float = OVERLAP) -> str | None:
    """None when the footprint swept along `path` stays clear of `obstacles`, else where it
    first overlaps one."""
    rows = np.asarray(path, dtype=float)
    tree = STRtree(obstacles)
    kind, spec = footprint
    if kind == "disc" or rows.shape[1] < 3:
        if kind != "disc":
            raise ValueError("a polygon footprint needs rows with headings")
        xy = rows[:, :2]
        swept = LineString(xy).buffer(spec, 64) if spec > 0 and len(xy) > 1 else \
            (LineString(xy) if len(xy) > 1 else Point(xy[0]).buffer(max(spec, 1e-12)))
        for k in tree.query(swept):
            if spec == 0:      # a point robot: the path's interior inside an obstacle's
                if swept.relate_pattern(obstacles[k], "T********"):
                    return f"the path enters obstacle {k}"
            elif swept.intersection(obstacles[k]).area > overlap:
                return f"the swept disc overlaps obstacle {k}"
        return None
    local = Polygon(spec)
    reach = max(math.hypot(x, y) for x, y in spec)
    for i, (x, y, th) in enumerate(dense_poses(rows[:, :3], reach, travel)):
        placed = translate(rotate(local, th, origin=(0, 0), use_radians=True), x, y)
        for k in tree.query(placed):
            area = placed.intersection(obstacles[k]).area
            if area > overlap:
                return f"dense pose {i} ({x:.4f}, {y:.4f}, {th:.4f}) overlaps obstacle {k} by {area:.3g} m^2"
    return None


def world_obstacles(plugin: str, params: dict[str, Any]) -> list[Any]:
    """Obstacles of a recorded world: the scene file itself, or a grid world's map cells."""
    if plugin == "scene":
        return scene_obstacles(Path(params["file"]))
    import navfw

    return grid_obstacles(navfw.create("world", plugin, **params))


def check_folder(folder: Path) -> tuple[int, list[str]]:
    """(solved paths, descriptions of the invalid ones) of a bench / suite part's runs.jsonl."""
    config = json.loads((folder / "experiment.json").read_text())["config"]
    footprint = parse_footprint((config.get("robot") or {}).get("params", {}).get("footprint"))
    cache: dict[str, list[Any]] = {}
    solved, invalid = 0, []
    for line in (folder / "runs.jsonl").read_text().splitlines():
        if not line.strip():
            continue
        r = json.loads(line)
        if not r.get("solved") or not r.get("path"):
            continue
        solved += 1
        key = json.dumps([r["world_plugin"], r["world_params"]], sort_keys=True)
        if key not in cache:
            cache[key] = world_obstacles(r["world_plugin"], r["world_params"])
        why = check_path(cache[key], footprint, r["path"])
        if why is not None:
            invalid.append(f"{r['world']} {r['query']} {r['planner']} seed {r['seed']}: {why}")
    return solved, invalid


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path,
                        help="bench output folders, or a suite's (its parts are checked)")
    args = parser.parse_args()
    bad = 0
    for folder in args.folders:
        parts = [folder] if (folder / "runs.jsonl").exists() else \
            sorted(p.parent for p in folder.glob("*/runs.jsonl"))
        for part in parts:
            solved, invalid = check_folder(part)
            bad += len(invalid)
            print(f"{part}: {solved} solved paths, {len(invalid)} invalid under the swept check")
            for line in invalid:
                print(f"  INVALID {line}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
