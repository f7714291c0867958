"""MovingAI conformance: `astar` (diagonal sqrt2, no corner cutting) must match every optimum
listed in the .scen files of a folder to 1e-6 (path length and cost). Exit 1 on any mismatch.

    python benchmarks/movingai_conformance.py [FOLDER]    (default: ../shared/movingai)

Exits 0 with a note when the folder is absent (a fresh clone has no ../shared).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

TOLERANCE = 1e-6


def check(scen: Path) -> tuple[int, int, float]:
    """(queries, mismatches, worst absolute error) of one .scen file."""
    from navfw import registry
    from navfw.bench.queries import read_scen, scen_map_path, scen_queries

    map_path = scen_map_path(scen)
    world = registry.create("world", "movingai", file=str(map_path))
    planner = registry.create("planner", "astar", diagonal_cost=math.sqrt(2), corner_cutting=False,
                              time_limit=60.0)
    entries = read_scen(scen)
    bad, worst = 0, 0.0
    for e, q in zip(entries, scen_queries(scen)):
        if (e.width, e.height) != (world.occupancy().nx, world.occupancy().ny):
            print(f"  {scen.name}: map size {e.width}x{e.height} != {map_path.name}")
            bad += 1
            continue
        plan = planner.plan(world, q.start, q.goal)
        if not plan.solved:
            print(f"  {q.name}: {plan.status.value} ({plan.message}); optimum {e.optimal}")
            bad += 1
            continue
        err = max(abs(plan.length - e.optimal), abs(plan.cost - e.optimal))
        worst = max(worst, err)
        if err > TOLERANCE:
            bad += 1
            print(f"  {q.name}: {q.start} -> {q.goal}: length {plan.length:.8f}, cost {plan.cost:.8f}, "
                  f"optimum {e.optimal:.8f}")
    return len(entries), bad, worst


def main(argv: list[str]) -> int:
    folder = Path(argv[1]) if len(argv) > 1 else Path(__file__).resolve().parents[1] / ".." / "shared" / "movingai"
    scens = sorted(folder.glob("*.scen")) if folder.is_dir() else []
    if not scens:
        print(f"movingai conformance: no .scen files in {folder}; skipped")
        return 0
    failed = 0
    for scen in scens:
        t0 = time.perf_counter()
        n, bad, worst = check(scen)
        failed += bad
        print(f"{scen.name}: {n - bad}/{n} optima matched (worst error {worst:.2e}) "
              f"in {time.perf_counter() - t0:.2f} s")
    print("movingai conformance: " + ("OK" if not failed else f"{failed} MISMATCHES"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
