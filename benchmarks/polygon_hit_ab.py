"""The scene's compiled polygon pose test (shape_kernel.polygon_hit) of this tree against a revision's,
side by side in one run on the same packed scene and poses (the verdicts must be equal).

A convex box, and an L of two pieces (a revision from before pieces existed tests its hull and
differs there), on examples/scenes/parking.toml; random poses over the
bounds; each kernel called from a compiled loop so that only the test itself is timed (best of
--rounds, ns per call). The revision's module is read with `git show REV:navfw/scene/shape_kernel.py`
(its packing must be one this tree's F, I still satisfy: layouts only ever gained data at the end).

    python benchmarks/polygon_hit_ab.py [--before REV] [--poses 20000] [--rounds 5]
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import navfw
from navfw.grid.jit import import_numba

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "examples" / "scenes" / "parking.toml"
FOOTPRINTS = {"box 0.9 x 0.5 (convex)": "box:0.9x0.5",
              "L of two pieces": "polygon:-0.5,-0.3;0.6,-0.3;0.6,0;0,0;0,0.3;-0.5,0.3"}


def revision_kernel(rev: str, folder: Path):
    """The revision's shape_kernel as a module of its own (compiled afresh, not cached)."""
    text = subprocess.run(["git", "-C", str(ROOT), "show", f"{rev}:navfw/scene/shape_kernel.py"],
                          check=True, capture_output=True, text=True).stdout
    path = folder / "shape_kernel_before.py"
    path.write_text(text.replace("cache=cache_enabled()", "cache=False"))
    spec = importlib.util.spec_from_file_location("shape_kernel_before", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def timer(numba, kernel):
    """A compiled loop over the poses writing kernel.polygon_hit's answer for each to `out`."""
    hit = kernel.polygon_hit

    @numba.njit
    def loop(F, I, P, margin, out):
        for i in range(P.shape[0]):
            out[i] = hit(F, I, P[i, 0], P[i, 1], P[i, 2], margin)
    return loop


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", default="main", help="the revision to compare against")
    parser.add_argument("--poses", type=int, default=20_000)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    numba = import_numba()
    from navfw.scene import shape_kernel as after
    with tempfile.TemporaryDirectory() as tmp:
        before = revision_kernel(args.before, Path(tmp))
        world = navfw.create("world", "scene", file=str(SCENE))
        b = world.bounds
        rng = np.random.default_rng(0)
        poses = np.column_stack((rng.uniform(b.xmin, b.xmax, args.poses),
                                 rng.uniform(b.ymin, b.ymax, args.poses),
                                 rng.uniform(-np.pi, np.pi, args.poses)))
        print(f"{'footprint':26s} {'before ns':>10s} {'after ns':>10s} {'after/before':>13s}  hits")
        for label, text in FOOTPRINTS.items():
            queries = world.queries(navfw.parse_footprint(text))
            F, I, margin = queries.F, queries.I, queries.margin
            loops = {"before": timer(numba, before), "after": timer(numba, after)}
            answers = {name: np.empty(len(poses), dtype=np.int64) for name in loops}
            for name, loop in loops.items():
                loop(F, I, poses, margin, answers[name])
            best = {name: float("inf") for name in loops}
            for _ in range(args.rounds):
                for name, loop in loops.items():      # taking turns: load falls on both
                    t = time.perf_counter()
                    loop(F, I, poses, margin, answers[name])
                    best[name] = min(best[name], (time.perf_counter() - t) / len(poses) * 1e9)
            differ = int(np.count_nonzero(answers["before"] != answers["after"]))
            print(f"{label:26s} {best['before']:10.0f} {best['after']:10.0f} "
                  f"{best['after'] / best['before']:13.2f}  "
                  f"{int(np.count_nonzero(answers['after'] >= 0))} "
                  f"({'same answers' if not differ else f'{differ} answers DIFFER'})")
            if differ:
                sys.exit(1)


if __name__ == "__main__":
    main()
