"""hw0 as a continuous-collision world: the 15 MR.CLAM landmarks as discs, checked with FCL."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from navfw.params import param
from navfw.types import Case
from navfw.fcl.world import FclWorld, FclWorldParams
from navfw.maps.hw0 import CASES as HW0_CASES
from navfw.maps.landmarks import HW0_BOUNDS, mrclam_landmarks
from navfw.scene.scenefile import Scene
from navfw.grid import Bounds
from navfw.scene.shapes import Circle


@dataclass(frozen=True)
class Hw0FclParams(FclWorldParams):
    radius: float = param(0.1, "landmark radius in metres (0.1: the physical landmark, as hw0's "
                          "landmark_radius)", low=1e-3, high=2.0)
    inflation: float = param(0.2, "grow every landmark by this many metres for planning; with "
                             "the default radius the planning discs are 0.3 m, hw0's 0.3 m "
                             "inflation", low=0.0, high=3.0)


class Hw0FclWorld(FclWorld):
    """The hw0 landmarks as FCL discs in [-2, 5] x [-6, 6]; exact continuous collision checks."""

    Params = Hw0FclParams
    #: hw0's six queries; the coarse/fine grid sizes do not apply here (one exact world).
    cases = {name: Case(case.start, case.goal, {}, f"hw0's {name} query ({case.description} there)")
             for name, case in HW0_CASES.items()}
    default_case = "fine-a"

    def build_scene(self) -> Scene:
        ids, xy = mrclam_landmarks()
        r = self.params.radius
        discs = tuple(Circle(float(x), float(y), r, name=f"landmark {i} at ({x:.2f}, {y:.2f})")
                      for i, (x, y) in zip(ids, xy))
        return Scene(Bounds(*HW0_BOUNDS), discs, resolution=0.1, name="hw0-fcl")

    def landmarks(self) -> np.ndarray:
        return np.array(mrclam_landmarks()[1])
