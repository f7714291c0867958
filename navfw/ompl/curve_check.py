"""The SE(2) / Dubins / Reeds-Shepp motion check of one OMPL query, and the poses it samples.

One object answers both questions the bridge asks of a curve: is the motion a -> b free
(CurveMotionValidator, once per OMPL motion check) and which poses stand for it in the plan's
rows (readout.pose_rows). Both come from the same samples, so every row was checked. Where and
why: navfw.ompl.curve_reference (the readable version and the proof of the bound);
navfw.ompl.curve_kernel (compiled: the curve, its samples and the grown footprint's pose test in
one call, used where the world's queries are the built-in compiled ones and numba is on).
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from navfw.footprint import Disc, Polygon
from navfw.ompl import curve_reference as ref
from navfw.types import Problem


class CurveCheck:
    """The motion check for `problem`'s footprint on space `kind` ("se2", "dubins",
    "reeds-shepp"), turning radius `radius` (curves only), sample spacing `step` metres."""

    def __init__(self, problem: Problem, kind: str, radius: float, step: float) -> None:
        world, footprint = problem.world, problem.footprint
        self.kind = ref.KIND[kind]
        self.radius = float(radius) if radius > 0.0 else 1.0
        self.step = float(step)
        self.reach = ref.rotation_reach(footprint)
        b = world.bounds
        self.bounds = (b.xmin, b.xmax, b.ymin, b.ymax)
        pieces = (footprint,) if isinstance(footprint, (Disc, Polygon)) else \
            tuple(getattr(footprint, "pieces", (footprint,)))
        # a grown disc is tested as the octagon around it: every world's polygon test is exact,
        # while a disc test may be a raster lookup (a grid world's, or one behind a subclass)
        grown = [world.queries(ref.grown_footprint(p, self.step / 2.0, True)) for p in pieces]
        self.grown_free = _all_free([q.pose_free for q in grown])
        compiled = _compiled(grown[0]) if len(grown) == 1 else None
        if compiled is not None:
            compiled = (compiled[0], compiled[1] + (np.asarray(self.bounds, dtype=float),))
        self._compiled = compiled

    @property
    def compiled(self) -> bool:
        """Whether checks run in curve_kernel (else in the readable reference)."""
        return self._compiled is not None

    def motion_free(self, ax: float, ay: float, at: float, bx: float, by: float,
                    bt: float) -> tuple[bool, int]:
        """(free, poses tested) for the motion between two states, neither end tested."""
        if self._compiled is not None:
            kernel, args = self._compiled
            return kernel.motion_free(self.kind, self.radius, self.step, self.reach,
                                      ax, ay, at, bx, by, bt, *args)
        return ref.motion_free(self.kind, (ax, ay, at), (bx, by, bt), self.radius, self.step,
                               self.reach, self.grown_free, self.bounds)

    def poses(self, a: tuple[float, float, float], b: tuple[float, float, float]) -> np.ndarray:
        """(N, 3) sample poses of the motion a -> b, a first and b last: the plan's rows."""
        kernel = _kernel()
        if kernel is not None:
            return kernel.poses(self.kind, *a, *b, self.radius, self.step, self.reach)
        return np.asarray(ref.sample_poses(self.kind, a, b, self.radius, self.step, self.reach),
                          dtype=float).reshape(-1, 3)


def _all_free(tests: list[Callable[..., bool]]) -> Callable[..., bool]:
    if len(tests) == 1:
        return tests[0]
    return lambda x, y, theta: all(test(x, y, theta) for test in tests)


def _kernel() -> Any:
    from navfw.grid import compiled_search

    return compiled_search.load("navfw.ompl.curve_kernel")


def _compiled(queries: Any) -> tuple[Any, tuple[Any, ...]] | None:
    """(curve_kernel, the pose-test arguments of motion_free) for the built-in compiled world
    queries of the grown footprint, or None (the reference runs)."""
    from navfw.grid.queries import GridQueries
    from navfw.scene.queries import SceneQueries

    kernel = _kernel()
    if kernel is None or getattr(queries, "kernel", None) is None:
        return None
    empty_i = np.zeros(0, dtype=np.int64)
    no_cells = np.zeros(0, dtype=np.bool_)
    if isinstance(queries, GridQueries):
        codes, geo = queries.verdict_raster()
        if not queries.polygon:
            return None
        return kernel, (kernel.GRID_POLYGON, codes, np.asarray(geo, dtype=float), queries.flat,
                        queries.geo, empty_i, 0.0)
    if isinstance(queries, SceneQueries):
        codes, geo = queries.verdict_raster()
        mode, size = ((kernel.SCENE_POLYGON, queries.margin) if queries.polygon
                      else (kernel.SCENE_DISC, queries.radius))
        return kernel, (mode, codes, np.asarray(geo, dtype=float), no_cells, queries.F, queries.I,
                        float(size))
    return None
