"""The `svg` world: an Inkscape/SVG drawing whose filled shapes are obstacles, checked with FCL."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from navfw.errors import ParameterError
from navfw.fcl.world import FclWorld, FclWorldParams
from navfw.params import param
from navfw.scene.scenefile import Scene
from navfw.scene.svgfile import MAX_BYTES, SvgMapping, load_svg


@dataclass(frozen=True)
class SvgWorldParams(FclWorldParams):
    file: str | None = param(None, "path of the SVG drawing (what it reads: docs/worlds.md, "
                             "'SVG worlds')", type=str)
    scale: float = param(1.0, "metres per SVG user unit (the viewBox's unit; e.g. 0.05 for a "
                         "drawing in mm at 1:50)", low=1e-9, high=1e6)
    origin_x: float = param(0.0, "world x of the page's lower-left corner: the bounds start "
                            "here (metres)")
    origin_y: float = param(0.0, "world y of the page's lower-left corner (the SVG's bottom "
                            "edge with flip, its top edge without), metres")
    flip: bool = param(True, "flip SVG's downward y so the world's y points up (the drawing "
                       "looks as it does on screen); false keeps SVG's y as the world's y")
    tolerance: float = param(0.01, "curves (arcs, Beziers, circles under skew, ellipses) become "
                             "polygons whose vertices lie on the curve and whose chords stay "
                             "within this many metres of it", low=1e-6, high=10.0)
    max_bytes: int = param(MAX_BYTES, "refuse SVG files larger than this many bytes", low=1)


class SvgWorld(FclWorld):
    """Obstacles from an SVG drawing (non-convex ones as exact convex pieces), FCL collision."""

    Params = SvgWorldParams

    def __init__(self, **params: Any) -> None:
        super().__init__(**params)
        p = self.params
        if p.file is None:
            raise ParameterError(f"{self.label()} needs a drawing: --set world.file=PATH.svg "
                                 "(and --set world.scale=METRES_PER_UNIT)")
        # Read now, so a bad drawing is reported before any planning starts.
        self._scene = load_svg(p.file, SvgMapping(scale=p.scale, origin=(p.origin_x, p.origin_y),
                                                  flip=p.flip, tolerance=p.tolerance,
                                                  max_bytes=p.max_bytes))

    def build_scene(self) -> Scene:
        return self._scene
