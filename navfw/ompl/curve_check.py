"""The SE(2) / Dubins / Reeds-Shepp motion check of one OMPL query, and the poses it samples.

One object answers both questions the bridge asks of a curve: is the motion a -> b free
(CurveMotionValidator, once per OMPL motion check) and which poses stand for it in the plan's
rows (readout.pose_rows). Both come from the same samples, so every row was checked. Where and
why: navfw.ompl.curve_reference (the readable version and the proof of the bound);
navfw.ompl.curve_kernel (compiled: the curve, its samples and the pose test of every grown
convex piece in one call, used where the world's queries are the built-in compiled ones - grid,
scene, and hw0's grid behind its landmark-disc guard - and numba is on).
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from navfw.footprint import Polygon, pieces_of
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
        pieces = pieces_of(footprint)
        # a grown disc is tested as the octagon around it: every world's polygon test is exact,
        # while a disc test may be a raster lookup (a grid world's, or one behind a subclass)
        grown = [ref.grown_footprint(p, self.step / 2.0, True) for p in pieces]
        per_piece = [world.queries(p) for p in grown]
        self.grown_free = _all_free([q.pose_free for q in per_piece])
        compiled = _compiled(per_piece, grown)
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


def _compiled(per_piece: list[Any], grown: list[Polygon]) -> tuple[Any, tuple[Any, ...]] | None:
    """(curve_kernel, the pose-test arguments of motion_free) for the world's queries of each
    grown piece, when they are the built-in compiled ones (grid or scene queries, or hw0's grid
    queries behind a landmark-disc guard) of one world; else None (the reference runs)."""
    from navfw.grid.queries import GridQueries
    from navfw.scene.disc_guard import GuardedQueries
    from navfw.scene.queries import SceneQueries

    kernel = _kernel()
    if kernel is None:
        return None
    guarded = [q for q in per_piece if isinstance(q, GuardedQueries)]
    if guarded and (len(guarded) != len(per_piece) or len({id(q.guard) for q in guarded}) != 1):
        return None
    inner = [q.inner for q in guarded] if guarded else per_piece
    kinds = {type(q) for q in inner}
    if kinds not in ({GridQueries}, {SceneQueries}) or len({id(q.world) for q in inner}) != 1:
        return None
    if any(getattr(q, "kernel", None) is None or not q.polygon for q in inner):
        return None
    # the raster of the widest piece: a cell free for it is free for every piece (the rasters'
    # "certainly free" shrinks as the reach grows); its other cells ask every piece exactly
    widest = max(inner, key=lambda q: q.reach)
    codes, geo = widest.verdict_raster()
    discs = guarded[0].guard.packed() if guarded else np.zeros(0)
    body = kernel.pack_body(grown)
    first = inner[0]
    if isinstance(first, GridQueries):
        return kernel, (kernel.GRID_POLYGON, codes, np.asarray(geo, dtype=float), first.flat,
                        first.geo, np.zeros(0, dtype=np.int64), 0.0, body, discs)
    return kernel, (kernel.SCENE_POLYGON, codes, np.asarray(geo, dtype=float),
                    np.zeros(0, dtype=np.bool_), first.F, first.I, float(first.margin), body,
                    discs)
