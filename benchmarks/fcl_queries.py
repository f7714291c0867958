"""Point and motion queries per second on FCL worlds: hw0-fcl and random scenes of 10 to 1,000
obstacles at constant density, with the broad phase and with a loop over every obstacle.

    python benchmarks/fcl_queries.py [--queries 2000] [--seed 0]

The broad-phase rate should stay nearly flat as the scene grows; the loop's falls with N.
Also times the occupancy rasterisation (0.1 m, robot radius 0.2 m) of each world.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import navfw
from navfw.fcl.world import FclWorld
from navfw.scene.scenefile import scene_from_dict


class _SceneFromDict(FclWorld):
    """A benchmark scene built in memory."""

    def __init__(self, data: dict, **params) -> None:
        super().__init__(**params)
        self._scene = scene_from_dict(data, source="<benchmark>")

    def build_scene(self):
        return self._scene


def random_scene(n: int, rng: np.random.Generator) -> dict:
    """n obstacles (circles, boxes, triangles) of ~0.5 m at one obstacle per 4 m^2."""
    side = math.sqrt(4.0 * n)
    obstacles = []
    for k in range(n):
        c = rng.uniform(1.0, side - 1.0, 2)
        if k % 3 == 0:
            obstacles.append({"shape": "circle", "center": c.tolist(), "radius": float(rng.uniform(0.1, 0.5))})
        elif k % 3 == 1:
            obstacles.append({"shape": "box", "center": c.tolist(), "size": rng.uniform(0.05, 0.8, 2).tolist(),
                              "angle": float(rng.uniform(-3, 3))})
        else:
            ang = np.sort(rng.uniform(0, 2 * math.pi, 3)) + np.array([0, 0.3, 0.6])
            pts = c + 0.4 * np.column_stack((np.cos(ang), np.sin(ang)))
            obstacles.append({"shape": "polygon", "points": pts.tolist()})
    return {"bounds": [0.0, side, 0.0, side], "obstacle": obstacles}


def loop_point(world: FclWorld, x: float, y: float, r: float) -> bool:
    """The same point query without the broad phase: FCL narrow phase against every obstacle."""
    import fcl

    index = world.fcl
    foot = index.footprint(r, x, y)
    return any(fcl.collide(foot, obj, index.request) for obj in index.objects)


def loop_motion(world: FclWorld, a, b, r: float) -> bool:
    """Continuous collision against every obstacle, no culling."""
    import fcl

    index = world.fcl
    end = fcl.Transform(np.array([b[0], b[1], 0.0]))
    hit = False
    for obj in index.objects:
        result = fcl.ContinuousCollisionResult()
        fcl.continuousCollide(index.footprint(r, a[0], a[1]), end, obj, obj.getTransform(),
                              index.ccd_request, result)
        hit |= result.is_collide
    return hit


def rate(fn, args) -> float:
    started = time.perf_counter()
    for a in args:
        fn(*a)
    return len(args) / (time.perf_counter() - started)


def bench(label: str, world: FclWorld, queries: int, rng: np.random.Generator) -> None:
    b = world.bounds
    r = 0.2
    pts = np.column_stack((rng.uniform(b.xmin, b.xmax, queries), rng.uniform(b.ymin, b.ymax, queries)))
    ang = rng.uniform(0, 2 * math.pi, queries)
    ends = np.clip(pts + 1.0 * np.column_stack((np.cos(ang), np.sin(ang))), [b.xmin, b.ymin], [b.xmax, b.ymax])
    world.fcl   # build FCL objects outside the timings
    started = time.perf_counter()
    world.occupancy(0.1, r)
    grid_s = time.perf_counter() - started
    point = rate(lambda x, y: world.collision((x, y), r), pts)
    motion = rate(lambda a, e: world.motion_contact(tuple(a), tuple(e), r), list(zip(pts, ends)))
    few = max(50, queries // 10)
    lpoint = rate(lambda x, y: loop_point(world, x, y, r), pts[:few])
    lmotion = rate(lambda a, e: loop_motion(world, a, e, r), list(zip(pts[:few], ends[:few])))
    print(f"{label:<16} {len(world.obstacles):>6} {point:>12,.0f} {motion:>12,.0f} {lpoint:>12,.0f} "
          f"{lmotion:>12,.0f} {point / lpoint:>7.1f}x {motion / lmotion:>7.1f}x {grid_s * 1e3:>9.1f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    print("queries/s with the broad phase (point, 1 m motion) and with a loop over every obstacle; "
          "robot radius 0.2 m")
    print(f"{'world':<16} {'obst.':>6} {'point/s':>12} {'motion/s':>12} {'loop pt/s':>12} "
          f"{'loop mo/s':>12} {'pt gain':>8} {'mo gain':>8} {'grid ms':>9}")
    bench("hw0-fcl", navfw.create("world", "hw0-fcl"), args.queries, rng)
    for n in (10, 100, 1000):
        bench(f"random-{n}", _SceneFromDict(random_scene(n, rng)), args.queries, rng)


if __name__ == "__main__":
    main()
