"""OMPL's PathSimplifier on the plan's own space: R^2 for polylines; for paths with headings
Dubins (forward only) or Reeds-Shepp curves of the turning radius, else SE(2); with navfw's
validity checker and motion validator for the robot's footprint (navfw.ompl.query)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from navfw.interfaces import Smoother
from navfw.params import param
from navfw.smoothing.checks import reverses
from navfw.types import Problem


@dataclass(frozen=True)
class OmplSimplifyParams:
    """Which of OMPL's simplifier calls, and the curve radius for paths with headings."""

    method: str = param("simplify-max", "simplify-max (deterministic: vertex reduction, shortcuts, "
                        "B-spline) or reduce-vertices", choices=("simplify-max", "reduce-vertices"))
    turning_radius: float = param(0.0, "curve radius for paths with headings (m; 0 = the robot's, "
                                  "else the plain SE(2) space)", low=0.0)
    resolution: float = param(0.0, "motion-check step (m; 0 = the world's motion_resolution)", low=0.0)


class OmplSimplify(Smoother):
    """OMPL's PathSimplifier (simplifyMax) on the plan's state space, seeded from the run."""

    Params: ClassVar[type] = OmplSimplifyParams

    def smooth(self, path: np.ndarray, problem: Problem, rng: np.random.Generator) -> np.ndarray:
        from ompl import geometric as og

        from navfw.ompl import query as omplquery, readout, spaces
        from navfw.ompl.seeding import seed_rng

        rows = np.asarray(path, dtype=float)
        oriented = rows.shape[1] == 3
        radius = float(self.params.turning_radius)
        kind = "r2" if not oriented else ("se2" if radius <= 0 else
                                          "reeds-shepp" if reverses(rows) else "dubins")
        choice = spaces.SpaceChoice(kind, radius if kind in ("dubins", "reeds-shepp") else 0.0)
        seed_rng(problem.seed)
        query = omplquery.build_query(problem, self.params.resolution or None, choice,
                                      start_heading=float(rows[0, 2]) if oriented else None)
        space = query.si.getStateSpace()
        ompl_path = og.PathGeometric(query.si)
        for row in rows:
            state = spaces.alloc_state(space)
            spaces.write_state(space, state, float(row[0]), float(row[1]), float(row[2]) if oriented else 0.0)
            ompl_path.append(state)
        simplifier = og.PathSimplifier(query.si, query.pdef.getGoal(), query.objective)
        if self.params.method == "simplify-max":
            simplifier.simplifyMax(ompl_path)
        else:
            simplifier.reduceVertices(ompl_path)
        query.counters.raise_recorded("the world", "ompl-simplify", " in a collision query")
        if not oriented:
            return np.array(readout.path_points(ompl_path, space), dtype=float).reshape(-1, 2)
        return readout.pose_rows(ompl_path, space, spaces.reader(choice, space), query.curve)
