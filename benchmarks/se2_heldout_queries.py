"""The lattice per query on heldout.py's se2-grid inputs, with and without its arcs onto the
lattice headings (`onto_lattice`), side by side.

    python benchmarks/se2_heldout_queries.py [--rounds 3] [--queries 5] [--seed 0]

The same worlds, footprints and seeded random queries as `benchmarks/heldout.py --only
se2-grid` (its parking lot with 60 degree bays and its warehouse of 14 x 1.6 m racks for the
4.2 x 2.4 m car, r_min 4 m; its 0.05 m raster depot for the 0.3 m disc, r_min 0.73 m), every
query planned by both variants in each of --rounds rounds (so that a change of the machine's
load falls on both alike), through `Planner.plan`. Prints per query: expansions, path length,
median time, ms per metre and us per expansion for each variant; then per variant the median
ms/m on each side and their ratio (issue 20: polygon / raster <= 3), and the summed path
lengths. The held-out queries start at random headings, which leave the lattice's nodes off
its headings without the arcs (no swept mask applies there).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import heldout as HO  # noqa: E402

import navfw  # noqa: E402

VARIANTS = {"arcs": True, "no arcs": False}


def queries_of(inp, queries: int) -> list[tuple[str, str, object, object, tuple, tuple, float]]:
    """(side, label, world, footprint, start, goal, turning radius) as heldout.py draws them."""
    car, disc = navfw.parse_footprint("box:4.2x2.4"), navfw.parse_footprint("disc:0.3")
    depot = inp.depot_world()
    db = HO.bounds_of(depot)
    depot_free = HO.RasterOracle(inp.depot, inp.depot_res, db[0], db[2]).disc_free_raster(0.5)
    out = []
    sides = (("poly", [("parking-60", inp.scene_world("heldout-parking-60")),
                       ("warehouse", inp.scene_world("heldout-warehouse"))], car, 4.0),
             ("raster", [("depot", depot)], disc, 0.73))
    for side, worlds, fp, r in sides:
        for name, w in worlds:
            q = w.queries(fp)
            rng = np.random.default_rng(61)
            b = HO.bounds_of(w)
            inner = (b[0] + 4, b[1] - 4, b[2] + 4, b[3] - 4)
            if side == "poly":
                def ok(x, y, t, q=q):
                    return q.pose_free(x, y, t)
            else:
                def ok(x, y, t, q=q):
                    return depot_free[int((y - db[2]) / inp.depot_res),
                                      int((x - db[0]) / inp.depot_res)] and q.pose_free(x, y, t)
            pairs = [HO.free_points(2, rng, inner, ok, heading=True) for _ in range(queries + 1)]
            out += [(side, f"{name}/q{i}" if i else f"{name}/warm-up", w, fp, a, g, r)
                    for i, (a, g) in enumerate(pairs)]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--queries", type=int, default=5, help="queries per world (heldout.py: 5)")
    parser.add_argument("--seed", type=int, default=0, help="heldout.py's --seed")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="navfw-se2-heldout-") as tmp:
        inp = HO.Inputs(args.seed, Path(tmp), False)
        tasks = queries_of(inp, args.queries)
        planners = {(v, r): navfw.create("planner", "lattice", turning_radius=r, time_limit=30,
                                         onto_lattice=on)
                    for v, on in VARIANTS.items() for r in {t[6] for t in tasks}}
        runs: dict[tuple[int, str], list] = {}
        for rnd in range(args.rounds + 1):          # round 0 builds the masks (not counted)
            for i, (side, label, w, fp, a, g, r) in enumerate(tasks):
                for v in VARIANTS:
                    plan = planners[v, r].plan(w, a, g, footprint=fp, seed=0)
                    if rnd and not label.endswith("warm-up"):
                        runs.setdefault((i, v), []).append(plan)
    print(f"{'side':<7} {'query':<22}" + "".join(
        f" | {v + ': exp':>12} {'len m':>6} {'ms':>7} {'ms/m':>6} {'us/exp':>7}" for v in VARIANTS))
    per_m = {(v, s): [] for v in VARIANTS for s in ("poly", "raster")}
    length = {(v, s): 0.0 for v in VARIANTS for s in ("poly", "raster")}
    unsolved = {v: 0 for v in VARIANTS}
    for i, (side, label, *_rest) in enumerate(tasks):
        if (i, "arcs") not in runs:
            continue
        line = f"{side:<7} {label:<22}"
        for v in VARIANTS:
            plans = runs[i, v]
            if not all(p.solved for p in plans):
                unsolved[v] += 1
                line += f" | {plans[0].status.value:>12} {'':>6} {'':>7} {'':>6} {'':>7}"
                continue
            t = statistics.median(p.stats.time_s for p in plans)
            metres = HO.path_length(plans[0].path)
            per_m[v, side].append(t / metres)
            length[v, side] += metres
            exp = plans[0].stats.expanded
            line += (f" | {exp:>12d} {metres:>6.1f} {t * 1e3:>7.1f} {t * 1e3 / metres:>6.2f} "
                     f"{t * 1e6 / max(exp, 1):>7.0f}")
        print(line)
    print()
    for v in VARIANTS:
        poly, rast = (statistics.median(per_m[v, s]) for s in ("poly", "raster"))
        print(f"lattice, {v:<8} median ms/m: polygon {poly * 1e3:.2f}, raster depot {rast * 1e3:.2f};"
              f" ratio {poly / rast:.2f} (target <= 3); path lengths: polygon "
              f"{length[v, 'poly']:.1f} m, raster {length[v, 'raster']:.1f} m; unsolved {unsolved[v]}")


if __name__ == "__main__":
    main()
