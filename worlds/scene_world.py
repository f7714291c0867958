"""The `scene` world: any TOML scene file (circles, boxes, convex polygons, terrain) with FCL."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from navfw.errors import ParameterError
from navfw.params import param
from navfw.pose import Pose
from navfw.types import Case
from navfw.fcl.world import FclWorld, FclWorldParams
from navfw.scene.scenefile import Scene, load_scene


#: The world parameter holding the planning margin, and every name a run may set it by.
PLANNING_MARGIN = "inflation"
INFLATION_KEYS = {"clearance", "inflation"}


@dataclass(frozen=True)
class SceneWorldParams(FclWorldParams):
    file: str | None = param(None, "path of the TOML scene file (format: docs/worlds.md, 'Scene files')",
                             type=str)


class SceneWorld(FclWorld):
    """Obstacles and terrain from a TOML scene file, with exact FCL continuous collision."""

    Params = SceneWorldParams

    def __init__(self, **params: Any) -> None:
        super().__init__(**params)
        if self.params.file is None:
            raise ParameterError(f"{self.label()} needs a scene file: --set world.file=PATH.toml")
        # Validate now, so a malformed file is reported before any planning starts.
        self._scene = load_scene(self.params.file)
        # The file's planning inflation, unless the run sets the world's own (recorded in the
        # world's parameters, so result.json and replays carry the value used).
        if self._scene.inflation is not None and not INFLATION_KEYS & set(params):
            self.params = replace(self.params, **{PLANNING_MARGIN: self._scene.inflation})
        if self._scene.arrival_threshold is not None and "arrival_threshold" not in params:
            self.params = replace(self.params, arrival_threshold=self._scene.arrival_threshold)
        # The file's [[case]] queries (poses with headings); the class has none of its own.
        self.cases = {name: Case(Pose(*start), Pose(*goal), {}, f"from {self.params.file}")
                      for name, start, goal in self._scene.cases}

    def build_scene(self) -> Scene:
        return self._scene
