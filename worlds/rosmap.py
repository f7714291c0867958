"""ROS map_server maps: a map YAML (image, resolution, origin, thresholds, mode) and its image.

The image is converted exactly as ROS 1 map_server's image_loader does, into the values of a
nav_msgs/OccupancyGrid (100 occupied, 0 free, -1 unknown, 1..99 in `scale` mode, the grey
level itself in `raw` mode); navfw then blocks cells from those values (see RosMapParams).
"""

from __future__ import annotations

import functools
import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from navfw.errors import BadInput
from navfw.files import read_text, required_file
from navfw.grid import OccupancyGrid
from navfw.grid.world import GridLayers, GridWorld, InflationParams
from navfw.params import param

log = logging.getLogger(__name__)

MODES = ("trinary", "scale", "raw")
#: The keys map_server reads; others are ignored with a warning.
KNOWN_KEYS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode")


@dataclass(frozen=True)
class MapYaml:
    """The fields of a map_server YAML file, validated; `image` resolved against the YAML's folder."""

    path: Path
    image: Path
    resolution: float
    origin: tuple[float, float, float]
    negate: bool = False
    occupied_thresh: float = 0.65
    free_thresh: float = 0.196
    mode: str = "trinary"


def read_map_yaml(path: str | Path) -> MapYaml:
    """Parse and validate a map YAML; every problem is one BadInput naming the file and field."""
    import yaml

    path = Path(path)
    where = str(path)
    text = read_text(path, "map yaml")
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise BadInput(f"{where}: malformed YAML{at}: {problem}") from None
    if not isinstance(data, dict):
        raise BadInput(f"{where}: expected a mapping of map_server fields "
                       f"({', '.join(KNOWN_KEYS)}), got {type(data).__name__}")
    for key in data:
        if key not in KNOWN_KEYS:
            from navfw.params import suggest
            log.warning("%s: ignoring unknown field %r%s", where, key, suggest(str(key), KNOWN_KEYS))
    for key in ("image", "resolution", "origin"):
        if key not in data:
            raise BadInput(f"{where}: field {key!r} is missing (map_server requires image, "
                           "resolution and origin)")
    image = data["image"]
    if not isinstance(image, str) or not image.strip():
        raise BadInput(f"{where}: field 'image' must be a file name, got {image!r}")
    image_path = Path(image).expanduser()
    if not image_path.is_absolute():
        image_path = path.parent / image_path
    resolution = _number(data["resolution"], where, "resolution")
    if not resolution > 0:
        raise BadInput(f"{where}: field 'resolution' must be positive, got {data['resolution']!r}")
    origin = data["origin"]
    if not isinstance(origin, (list, tuple)) or len(origin) != 3:
        raise BadInput(f"{where}: field 'origin' must be [x, y, yaw], got {origin!r}")
    origin_xyz = tuple(_number(v, where, f"origin[{k}]") for k, v in enumerate(origin))
    negate = data.get("negate", 0)
    if isinstance(negate, bool):
        negate = int(negate)
    if negate not in (0, 1):
        raise BadInput(f"{where}: field 'negate' must be 0 or 1, got {negate!r}")
    occ = _number(data.get("occupied_thresh", 0.65), where, "occupied_thresh")
    free = _number(data.get("free_thresh", 0.196), where, "free_thresh")
    for key, value in (("occupied_thresh", occ), ("free_thresh", free)):
        if not 0.0 <= value <= 1.0:
            raise BadInput(f"{where}: field {key!r} must be in [0, 1], got {value!r}")
    if not free < occ:
        raise BadInput(f"{where}: free_thresh ({free:g}) must be below occupied_thresh ({occ:g})")
    mode = data.get("mode", "trinary")
    if not isinstance(mode, str) or mode.lower() not in MODES:
        raise BadInput(f"{where}: field 'mode' must be one of {', '.join(MODES)}, got {mode!r}")
    return MapYaml(path, image_path, resolution, origin_xyz, bool(negate), occ, free, mode.lower())


def map_server_values(pixels: np.ndarray, has_alpha: bool, spec: MapYaml) -> np.ndarray:
    """The OccupancyGrid values map_server makes of an (H, W, C) image, as int8 (H, W) with
    row 0 = the TOP image row (the caller flips it). ROS 1 image_loader's rules:

    mean of the channels (alpha included in trinary mode, as map_server does); negate flips
    it (255 - mean); raw mode stores the mean itself (as a byte); otherwise
    p = (255 - mean) / 255, p > occupied_thresh -> 100, p < free_thresh -> 0, in between -1
    (trinary, or a fully transparent pixel) or 1 + 98 * ratio truncated (scale).
    One deliberate difference: for a 3-channel image without alpha ROS 1 reads the last
    colour byte as the alpha (a bug); navfw treats such pixels as opaque.
    """
    px = pixels                     # uint8; sums in int32, no 8-byte copy of every channel
    channels = px.shape[2]
    if has_alpha and spec.mode != "trinary":
        avg = px[:, :, :channels - 1].sum(axis=2, dtype=np.int32) / float(channels - 1)
    else:
        avg = px.sum(axis=2, dtype=np.int32) / float(channels)
    alpha = px[:, :, -1] if has_alpha else np.full(px.shape[:2], 255, dtype=np.uint8)
    if spec.negate:
        avg = 255.0 - avg
    if spec.mode == "raw":
        return np.trunc(avg).astype(np.uint8).view(np.int8)
    occ = (255.0 - avg) / 255.0
    values = np.full(avg.shape, -1, dtype=np.int16)
    between = ~((occ > spec.occupied_thresh) | (occ < spec.free_thresh))
    if spec.mode == "scale":
        ratio = (occ - spec.free_thresh) / (spec.occupied_thresh - spec.free_thresh)
        scaled = np.trunc(1.0 + 98.0 * ratio).astype(np.int16)
        opaque = between & (alpha >= 1)
        values[opaque] = scaled[opaque]
    values[occ > spec.occupied_thresh] = 100
    values[occ < spec.free_thresh] = 0
    return values.astype(np.int8)


@dataclass(frozen=True)
class RosMapParams(InflationParams):
    yaml: str = param("", "path of the map_server YAML file (its `image` is relative to it)")
    unknown: str = param("blocked", "what unknown cells (-1) are for planning and driving",
                         choices=("blocked", "free"))
    lethal: int = param(100, "scale/raw modes: cells with a value >= this (1..100) are blocked",
                        low=1, high=100)
    scale_cost: float = param(0.0, "scale/raw modes: free cells with value v cost 1 + "
                              "scale_cost * v / 100 to cross (0 = all free cells cost 1)",
                              low=0.0, high=1000.0)
    ignore_yaw: bool = param(False, "accept a non-zero origin yaw and ignore it (as many ROS "
                             "consumers do); otherwise a non-zero yaw is an error")


class RosMapWorld(GridWorld):
    """A ROS map_server map (YAML + PGM/PNG), converted exactly as map_server does."""

    Params = RosMapParams

    def __init__(self, **params: Any) -> None:
        super().__init__(**params)
        path = required_file(self, "yaml", "map file, e.g. --set world.yaml=maps/office.yaml")
        self.spec = read_map_yaml(path)
        yaw = self.spec.origin[2]
        if yaw != 0.0 and not self.params.ignore_yaw:
            raise BadInput(f"{path}: field 'origin' has yaw {yaw:g} rad; navfw grids are "
                           "axis-aligned, so a rotated map is not supported (set world.ignore_yaw=true "
                           "to use the map unrotated, as many ROS consumers do)")
        from navfw.maps.imagefile import check_image
        check_image(self.spec.image, f"{path}: field 'image'", self.params.max_cells)

    @functools.cached_property
    def map_values(self) -> np.ndarray:
        """The nav_msgs/OccupancyGrid data as an int8 (ny, nx) array, row 0 = the map's bottom."""
        from navfw.maps.imagefile import read_channels

        spec = self.spec
        pixels, has_alpha = read_channels(spec.image, f"{spec.path}: field 'image'", self.params.max_cells)
        if pixels.shape[2] == 2:   # grey + alpha is read by map_server as RGBA
            pixels = np.concatenate([pixels[:, :, :1]] * 3 + [pixels[:, :, 1:]], axis=2)
        return np.ascontiguousarray(map_server_values(pixels, has_alpha, spec)[::-1])

    def build_layers(self) -> GridLayers:
        spec, p = self.spec, self.params
        values = self.map_values
        # -1 is unknown; in raw mode bytes above 127 wrap to negative values: unknown too.
        unknown = values < 0
        occupied = values >= (100 if spec.mode == "trinary" else p.lethal)
        blocked = occupied | unknown if p.unknown == "blocked" else occupied
        cost = None
        if spec.mode != "trinary" and p.scale_cost > 0:
            cost = 1.0 + p.scale_cost * np.clip(values, 0, 100).astype(float) / 100.0
        raw = OccupancyGrid(blocked, spec.origin[0], spec.origin[1], spec.resolution, cost)
        labels = np.full(values.shape, -1, dtype=np.int32)
        labels[unknown & blocked] = 1
        labels[occupied] = 0
        return GridLayers(raw, self.planning_grid(raw), labels, ("occupied space", "unknown space"))


def _number(value: Any, where: str, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise BadInput(f"{where}: field {key!r} must be a finite number, got {value!r}")
    return float(value)
