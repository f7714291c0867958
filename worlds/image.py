"""A plain image (PNG, PGM, BMP...) as a map: dark pixels are obstacles.

Row 0 of the image is the top of the map; the bottom-left pixel's corner sits at
(origin_x, origin_y); each pixel is a `resolution`-metre square cell.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from navfw.files import required_file
from navfw.grid import OccupancyGrid
from navfw.grid.world import GridLayers, GridWorld, InflationParams
from navfw.params import param


@dataclass(frozen=True)
class ImageParams(InflationParams):
    file: str = param("", "path of the image (PNG, PGM, ...); row 0 is the top of the map")
    resolution: float = param(0.05, "size of one pixel in metres", low=1e-6, high=1e6)
    origin_x: float = param(0.0, "x of the bottom-left pixel's lower-left corner (m)")
    origin_y: float = param(0.0, "y of the bottom-left pixel's lower-left corner (m)")
    threshold: float = param(0.5, "a pixel is blocked when its darkness 1 - grey/255 exceeds this",
                             low=0.0, high=1.0)
    negate: bool = param(False, "swap the meaning: light pixels are obstacles")


class ImageWorld(GridWorld):
    """A plain black-and-white image as a map (dark = obstacle), with a resolution and origin."""

    Params = ImageParams

    def __init__(self, **params: Any) -> None:
        super().__init__(**params)
        path = required_file(self, "file", "image, e.g. --set world.file=maps/floor.png")
        from navfw.maps.imagefile import check_image
        check_image(path, f"{self.label()} file", self.params.max_cells)

    @functools.cached_property
    def darkness(self) -> np.ndarray:
        """1 - grey/255 per cell (after negate), row 0 = the map's bottom; alpha is ignored."""
        from navfw.maps.imagefile import read_channels

        pixels, has_alpha = read_channels(Path(self.params.file), f"{self.label()} file",
                                          self.params.max_cells)
        colour = pixels[:, :, :-1] if has_alpha else pixels
        grey = colour.sum(axis=2, dtype=np.int32) / float(colour.shape[2])   # no float copy per channel
        dark = (255.0 - grey) / 255.0
        if self.params.negate:
            dark = 1.0 - dark
        return np.ascontiguousarray(dark[::-1])

    def build_layers(self) -> GridLayers:
        p = self.params
        blocked = self.darkness > p.threshold
        raw = OccupancyGrid(blocked, p.origin_x, p.origin_y, p.resolution)
        return GridLayers(raw, self.planning_grid(raw))
