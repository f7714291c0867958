"""Grid A* speed and optimality: navfw against pyastar2d and `pathfinding`, in one run.

On MovingAI maps and a seeded random 512x512 grid (20% blocked), with seeded random queries
between cells of the map's largest connected region, it times:
  * navfw `astar` and pyastar2d on the same problem: diagonal cost 1, corner cutting allowed;
  * navfw `astar` on the sqrt(2) problem without corner cutting, checking every cost against
    scipy's Dijkstra, and `pathfinding` (pure Python) on the same problem and queries.
Median wall times per map (all sides timed query by query, interleaved), their ratios, and navfw's expanded nodes per second.

Each side is timed the way a user calls it, one query after another on a grid built once:
  * navfw: one `gridsearch.astar(blocked, start, goal, options)` call, which resets its search
    state (an O(1) stamp), runs the kernel and returns the path array (its closed list is
    kept as a copy of the flat expansion order and converted on first access, untimed here);
  * pyastar2d: one `astar_path(weights, start, goal, allow_diagonal)` call (the float32 weight
    grid is built once per map, as a user would);
  * pathfinding: one `AStarFinder.find_path(start, end, grid)` call. `find_path` resets the
    grid's nodes itself (`Grid.cleanup`, O(cells) in Python) whenever the grid was used
    before, which a user must do between queries (or build a new Grid, slower); an untimed
    warm-up query makes every timed call include that reset, as in a user's steady state. The
    reset's own cost is measured separately and printed, with the speedup without it.

    pip install -e ".[bench]"
    python benchmarks/grid_search.py [--maps ../shared/movingai] [--queries 100]
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from navfw.grid import search as gs
from navfw.worlds.movingai import read_map

MAPS = ("den520d", "brc202d", "w_woundedcoast", "orz900d", "random-64-64-20")
SQRT2 = math.sqrt(2.0)
TARGETS = {"pyastar2d_ratio": 1.5, "pathfinding_speedup": 100.0, "orz900d_nodes_per_s": 5e6}


def random_grid(seed: int = 0, side: int = 512, density: float = 0.2) -> np.ndarray:
    return np.random.default_rng(seed).random((side, side)) < density


def queries(blocked: np.ndarray, count: int, seed: int) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """`count` (start, goal) cell pairs, both in the largest 4-connected free region (so a path
    exists even without corner cutting), start != goal."""
    from scipy import ndimage

    labels, _ = ndimage.label(~blocked)
    biggest = np.argmax(np.bincount(labels.ravel())[1:]) + 1
    free = np.argwhere(labels == biggest)
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        i, j = rng.integers(len(free), size=2)
        if i != j:
            out.append(((int(free[i][1]), int(free[i][0])), (int(free[j][1]), int(free[j][0]))))
    return out


def sqrt2_graph(blocked: np.ndarray):
    """The sqrt(2), no-corner-cutting 8-connected grid as a scipy sparse graph."""
    from scipy.sparse import csr_matrix

    ny, nx = blocked.shape
    free = ~blocked
    index = np.arange(nx * ny).reshape(ny, nx)
    rows, cols, weights = [], [], []
    for dx, dy in gs.NEIGHBOURS:
        ys, xs = np.mgrid[0:ny, 0:nx]
        u, v = xs + dx, ys + dy
        ok = (u >= 0) & (u < nx) & (v >= 0) & (v < ny)
        ok[ok] &= free[ys[ok], xs[ok]] & free[v[ok], u[ok]]
        if dx and dy:
            ok[ok] &= free[ys[ok], u[ok]] & free[v[ok], xs[ok]]
        rows.append(index[ys[ok], xs[ok]])
        cols.append(index[v[ok], u[ok]])
        weights.append(np.full(int(ok.sum()), SQRT2 if dx and dy else 1.0))
    return csr_matrix((np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(nx * ny, nx * ny))


def oracle_cost(graph, nx: int, start, goal, bound: float) -> float:
    """Exact shortest-path cost by Dijkstra (searching no further than `bound`)."""
    from scipy.sparse.csgraph import dijkstra

    dist = dijkstra(graph, indices=start[1] * nx + start[0], limit=bound)
    return float(dist[goal[1] * nx + goal[0]])


def timed(fn, *args):
    t0 = time.perf_counter()
    out = fn(*args)
    return time.perf_counter() - t0, out


def bench_map(name: str, blocked: np.ndarray, n_queries: int, n_pathfinding: int, seed: int) -> dict:
    """Time every side query by query (so a change of machine load hits all sides alike)."""
    import pyastar2d

    ny, nx = blocked.shape
    qs = queries(blocked, n_queries, seed)
    same = gs.SearchOptions(diagonal_cost=1.0, corner_cutting=True)
    exact = gs.SearchOptions(diagonal_cost=SQRT2, corner_cutting=False)
    weights = np.where(blocked, np.inf, 1.0).astype(np.float32)
    gs.astar(blocked, *qs[0], same)          # warm: the compiled kernel is loaded once per process
    pyastar2d.astar_path(weights, qs[0][0][::-1], qs[0][1][::-1], allow_diagonal=True)
    pf = Pathfinding(blocked, qs[0])
    graph = sqrt2_graph(blocked)
    row = dict(map=name, size=f"{nx}x{ny}", queries=len(qs), nav1=[], pya=[], nav2=[], expanded=0,
               same_cost_mismatch=0, oracle_mismatch=0, pf=[], pf_mismatch=0)
    for k, (s, t) in enumerate(qs):
        dt, r1 = timed(gs.astar, blocked, s, t, same)
        row["nav1"].append(dt)
        dt, path = timed(pyastar2d.astar_path, weights, s[::-1], t[::-1], True)
        row["pya"].append(dt)
        if path is None or r1.cost != len(path) - 1:
            row["same_cost_mismatch"] += 1
        dt, r2 = timed(gs.astar, blocked, s, t, exact)
        row["nav2"].append(dt)
        row["expanded"] += r2.expanded
        truth = oracle_cost(graph, nx, s, t, r2.cost + 1e-6)
        if r2.status != "solved" or not math.isclose(r2.cost, truth, rel_tol=1e-12):
            row["oracle_mismatch"] += 1
        if k < n_pathfinding:
            dt, cost = pf.query(s, t)
            row["pf"].append(dt)
            row["pf_mismatch"] += not math.isclose(cost, truth, rel_tol=1e-9)
    row["pf_nav"] = row["nav2"][:len(row["pf"])]
    row["pf_reset"] = pf.reset_time()
    return row


class Pathfinding:
    """`pathfinding`'s A* (octile, no corner cutting) on the sqrt(2) problem, on one Grid
    built once, as a user runs query after query."""

    def __init__(self, blocked: np.ndarray, warm_query) -> None:
        from pathfinding.core.diagonal_movement import DiagonalMovement
        from pathfinding.core.grid import Grid
        from pathfinding.finder.a_star import AStarFinder

        self.grid = Grid(matrix=(~blocked).astype(int).tolist())
        self.finder = AStarFinder(diagonal_movement=DiagonalMovement.only_when_no_obstacle)
        (s, t) = warm_query                # untimed warm-up: the grid is now dirty
        self.finder.find_path(self.grid.node(*s), self.grid.node(*t), self.grid)

    def query(self, s, t) -> tuple[float, float]:
        """Wall time of one `find_path` call (its built-in grid reset included) and its path cost."""
        assert self.grid.dirty                 # so find_path resets the grid inside the timed call
        start, end = self.grid.node(*s), self.grid.node(*t)
        dt, (path, _) = timed(self.finder.find_path, start, end, self.grid)
        cells = np.array([(p.x, p.y) if hasattr(p, "x") else tuple(p) for p in path])
        return dt, gs.path_cost(cells, SQRT2)

    def reset_time(self) -> float:
        """Time of the grid reset alone (`Grid.cleanup`): the fastest of 7, a fixed amount of
        work that load spikes only inflate (the smallest estimate favours `pathfinding` in
        the 'w/o reset' column)."""
        return min(timed(self.grid.cleanup)[0] for _ in range(7))


def call_overhead(blocked: np.ndarray, calls: int = 3000) -> float:
    """Median wall time of a navfw `astar` call that expands one cell (start == goal): the
    fixed cost of a query (argument checks, kernel dispatch, result)."""
    cell = tuple(int(v) for v in np.argwhere(~blocked)[0][::-1])
    options = gs.SearchOptions(diagonal_cost=SQRT2, corner_cutting=False)
    return statistics.median(timed(gs.astar, blocked, cell, cell, options)[0] for _ in range(calls))


def report(rows: list[dict], n_pathfinding: int) -> bool:
    med = statistics.median
    ok = True
    print(f"{'map':<16} {'size':>9} {'navfw d1':>9} {'pyastar2d':>9} {'ratio':>6} | "
          f"{'navfw √2':>9} {'Mexp/s':>6} {'oracle':>7} | {'pathfinding':>11} {'(reset)':>8} "
          f"{'speedup':>8} {'w/o reset':>9}")
    for r in rows:
        n1, pa, n2 = med(r["nav1"]), med(r["pya"]), med(r["nav2"])
        ratio = n1 / pa
        rate = r["expanded"] / sum(r["nav2"])
        speedup = med(r["pf"]) / med(r["pf_nav"])
        search_only = (med(r["pf"]) - r["pf_reset"]) / med(r["pf_nav"])
        oracle = f"{r['queries'] - r['oracle_mismatch']}/{r['queries']}"
        print(f"{r['map']:<16} {r['size']:>9} {n1 * 1e3:7.3f}ms {pa * 1e3:7.3f}ms {ratio:6.2f} | "
              f"{n2 * 1e3:7.3f}ms {rate / 1e6:6.2f} {oracle:>7} | {med(r['pf']) * 1e3:9.1f}ms "
              f"{r['pf_reset'] * 1e3:6.1f}ms {speedup:7.0f}x {search_only:8.0f}x")
        ok &= ratio <= TARGETS["pyastar2d_ratio"] and r["oracle_mismatch"] == 0
        ok &= speedup >= TARGETS["pathfinding_speedup"] and r["same_cost_mismatch"] == 0
        if r["map"] == "orz900d":
            ok &= rate >= TARGETS["orz900d_nodes_per_s"]
    print(f"\nmedian wall times; 'navfw d1' and pyastar2d: diagonal cost 1, corner cutting (the "
          f"costs agree on {sum(r['queries'] - r['same_cost_mismatch'] for r in rows)}/"
          f"{sum(r['queries'] for r in rows)} queries);")
    print("'navfw √2': sqrt(2) diagonals, no corner cutting, cost checked against scipy Dijkstra "
          "('oracle': equal/total); Mexp/s = navfw expanded nodes per second on that problem;")
    n_pf = min(len(r["pf"]) for r in rows)
    print(f"pathfinding: same √2 problem, first {n_pf} queries of each map, one find_path call "
          "each, which includes its own grid reset (Grid.cleanup; '(reset)': its time alone, fastest of 7); "
          "speedup = its median / navfw's median on those same queries; 'w/o reset' = "
          f"(its median - reset) / navfw's median (its costs: "
          f"{sum(len(r['pf']) - r['pf_mismatch'] for r in rows)}/{sum(len(r['pf']) for r in rows)} "
          "optimal).")
    print("navfw times are whole gridsearch.astar calls (state reset, search, the path array and "
          "a copy of the expansion order; `closed` becomes (ix, iy) rows on first access, not "
          "timed); pyastar2d times are whole astar_path calls.")
    print(f"targets: ratio <= {TARGETS['pyastar2d_ratio']} on every map, every √2 cost equal to the "
          f"oracle, speedup (as called, reset included) >= {TARGETS['pathfinding_speedup']:.0f}x, >= "
          f"{TARGETS['orz900d_nodes_per_s'] / 1e6:.0f} M expanded/s on orz900d: "
          f"{'ALL MET' if ok else 'NOT ALL MET'}")
    return ok


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = Path(__file__).resolve().parent
    parser.add_argument("--maps", type=Path, default=here.parent.parent.parent / "shared" / "movingai",
                        help="directory of MovingAI .map files (default ../shared/movingai)")
    parser.add_argument("--queries", type=int, default=100, help="random queries per map")
    parser.add_argument("--pathfinding-queries", type=int, default=None,
                        help="queries per map timed for the slow `pathfinding` peer "
                             "(default: all of --queries, about 2 min in all)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    maps = [(name, read_map(args.maps / f"{name}.map")) for name in MAPS
            if (args.maps / f"{name}.map").exists()]
    if len(maps) < len(MAPS):
        print(f"note: {len(MAPS) - len(maps)} map(s) missing from {args.maps}", file=sys.stderr)
    maps.append(("random-512-20%", random_grid(args.seed)))
    if args.pathfinding_queries is None or args.pathfinding_queries > args.queries:
        args.pathfinding_queries = args.queries
    rows = []
    for k, (name, blocked) in enumerate(maps):
        rows.append(bench_map(name, blocked, args.queries, args.pathfinding_queries, args.seed + k))
        print(f"  done {name}", file=sys.stderr, flush=True)
    ok = report(rows, args.pathfinding_queries)
    print(f"navfw per-query overhead (a one-expansion astar call on {maps[0][0]}, median): "
          f"{call_overhead(maps[0][1]) * 1e6:.1f} us")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
