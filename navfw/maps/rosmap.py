"""ROS map_server map files: the map YAML read and validated, and its image converted exactly as
ROS 1 map_server's image_loader does into nav_msgs/OccupancyGrid values. The world `rosmap`
(navfw.worlds.rosmap) registers the class.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from navfw.errors import BadInput
from navfw.files import read_text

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


def _number(value: Any, where: str, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise BadInput(f"{where}: field {key!r} must be a finite number, got {value!r}")
    return float(value)
