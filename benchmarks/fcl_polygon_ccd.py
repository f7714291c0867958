"""FCL's own continuous collision for a rotating polygon footprint, against navfw's answer.

navfw's FCL worlds check a polygon footprint's motion (translation + rotation) by conservative
advancement on the exact 2-D gap (navfw/scene/contact.py). This script measures, on
random motions among circles, boxes and convex polygons, how python-fcl's continuousCollide
(GST_INDEP, conservative advancement, CCDM_LINEAR (interpolated) and CCDM_SCREW) compares: how many contacts it
misses or invents, its time-of-contact error, and the time per query of both. The reference is
the first colliding pose of 4000 evenly spaced samples.

    python benchmarks/fcl_polygon_ccd.py [--motions 200]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from navfw.footprint import Polygon
from navfw.interfaces import interpolate_pose
from navfw.pose import Pose
from navfw.fcl.index import prism
from navfw.scene.scenefile import scene_from_dict
from navfw.worlds.scene_world import SceneWorld

OBSTACLES = [{"shape": "circle", "center": [3.0, 0.4], "radius": 0.5},
             {"shape": "box", "center": [6.0, -0.8], "size": [0.3, 1.2], "angle": 0.4},
             {"shape": "polygon", "points": [[8.0, 0.9], [9.0, 0.6], [8.6, 1.6]]},
             {"shape": "circle", "center": [1.0, -2.0], "radius": 0.3},
             {"shape": "box", "center": [5.0, 2.5], "size": [4.0, 0.05]}]


class _World(SceneWorld):
    def __init__(self) -> None:
        super(SceneWorld, self).__init__()
        self._scene = scene_from_dict({"bounds": [-2, 12, -4, 4], "obstacle": OBSTACLES}, source="<bench>")


def fcl_toc(world, a, b, footprint, motion):
    import fcl

    index = world.fcl
    geometry, _ = prism(fcl, footprint.array, 1.0)

    def transform(p):
        c, s = math.cos(p.theta), math.sin(p.theta)
        return fcl.Transform(np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]), np.array([p[0], p[1], 0.0]))

    request = fcl.ContinuousCollisionRequest(
        num_max_iterations=100, toc_err=1e-6, ccd_motion_type=motion,
        gjk_solver_type=fcl.GJKSolverType.GST_INDEP,
        ccd_solver_type=fcl.CCDSolverType.CCDC_CONSERVATIVE_ADVANCEMENT)
    best = None
    for obj in index.objects:
        result = fcl.ContinuousCollisionResult()
        fcl.continuousCollide(fcl.CollisionObject(geometry, transform(a)), transform(b), obj,
                              obj.getTransform(), request, result)
        if result.is_collide:
            best = result.time_of_contact if best is None else min(best, result.time_of_contact)
    return best


def main() -> int:
    import fcl

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--motions", type=int, default=200)
    args = parser.parse_args()
    world = _World()
    box = Polygon.box(0.8, 0.3)
    rng = np.random.default_rng(1)
    motions = []
    while len(motions) < args.motions:
        a = Pose(rng.uniform(-1, 11), rng.uniform(-3, 3), rng.uniform(-math.pi, math.pi))
        b = Pose(a[0] + rng.uniform(-4, 4), a[1] + rng.uniform(-2, 2), rng.uniform(-math.pi, math.pi))
        if world.collision(a, box) is None and world.bounds.contains(*b):
            motions.append((a, b))
    truth = []
    for a, b in motions:
        t = next((k / 4000 for k in range(4001)
                  if world._polygon_collision(interpolate_pose(a, b, k / 4000), box, 0.0)), None)
        truth.append(t)
    rows = []
    started = time.perf_counter()
    ours = [world.motion_contact(a, b, box) for a, b in motions]
    ours_ms = (time.perf_counter() - started) / len(motions) * 1e3
    rows.append(("navfw (exact 2-D CA)", [None if c is None else c.t for c in ours], ours_ms))
    for name, motion in (("fcl CCDM_LINEAR", fcl.CCDMotionType.CCDM_LINEAR),
                         ("fcl CCDM_SCREW", fcl.CCDMotionType.CCDM_SCREW)):
        started = time.perf_counter()
        tocs = [fcl_toc(world, a, b, box, motion) for a, b in motions]
        rows.append((name, tocs, (time.perf_counter() - started) / len(motions) * 1e3))
    hits = sum(t is not None for t in truth)
    print(f"{len(motions)} motions, {hits} collide (4000-sample reference)")
    print(f"{'method':24} {'missed':>7} {'invented':>9} {'max |toc error|':>16} {'ms/query':>9}")
    for name, tocs, ms in rows:
        missed = sum(t is not None and c is None for t, c in zip(truth, tocs))
        invented = sum(t is None and c is not None for t, c in zip(truth, tocs))
        errs = [abs(c - t) for t, c in zip(truth, tocs) if t is not None and c is not None]
        print(f"{name:24} {missed:7d} {invented:9d} {max(errs, default=0.0):16.5f} {ms:9.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
