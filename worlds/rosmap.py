"""ROS map_server maps: a map YAML (image, resolution, origin, thresholds, mode) and its image.

The image is converted exactly as ROS 1 map_server's image_loader does, into the values of a
nav_msgs/OccupancyGrid (100 occupied, 0 free, -1 unknown, 1..99 in `scale` mode, the grey
level itself in `raw` mode); navfw then blocks cells from those values (see RosMapParams).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numpy as np

from navfw.errors import BadInput
from navfw.files import required_file
from navfw.grid import OccupancyGrid
from navfw.grid.world import GridLayers, GridWorld, InflationParams
from navfw.params import param
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
from navfw.maps.rosmap import (KNOWN_KEYS, MODES, MapYaml, map_server_values,  # noqa: F401
                              read_map_yaml)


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


