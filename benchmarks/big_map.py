"""Issue 13's 4000 x 4000 map: parse time, and `navfw run` (A* with its plot) wall time and peak memory.

    python benchmarks/big_map.py [--side 4000] [--planner astar ...]

The map is den520d from /work/shared/movingai scaled up by nearest neighbour to side x side
cells (a generated rooms map when that is absent), written as a MovingAI .map into a temporary
directory. Parse: `navfw.worlds.movingai.parse_map` on the file's text (median of 3). Run:
`navfw run --world movingai --planner P` from the free cell nearest one corner to the free cell
nearest the opposite corner, in a fresh process (so numba's load is included), plot and
result saved; wall time, CPU time (user + sys) and peak RSS from /usr/bin/time are printed.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

SHARED = Path("/work/shared/movingai/den520d.map")


def big_map(side: int) -> np.ndarray:
    """blocked[y, x] of a side x side map (row y = line y of the file)."""
    from navfw.worlds.movingai import read_map

    if SHARED.is_file():
        small = read_map(SHARED)
        ys = np.arange(side) * small.shape[0] // side
        xs = np.arange(side) * small.shape[1] // side
        return small[ys[:, None], xs[None, :]]
    blocked = np.zeros((side, side), dtype=bool)
    blocked[::50, :] = blocked[:, ::50] = True
    blocked[25::50, :] = blocked[:, 25::50] = False
    for k in range(0, side, 50):
        blocked[k, 10::50] = blocked[10::50, k] = False
    return blocked


def write_map(blocked: np.ndarray, path: Path) -> None:
    ny, nx = blocked.shape
    rows = np.where(blocked, ord("@"), ord(".")).astype(np.uint8)
    lines = (np.concatenate([rows, np.full((ny, 1), ord("\n"), dtype=np.uint8)], axis=1)).tobytes()
    path.write_bytes(f"type octile\nheight {ny}\nwidth {nx}\nmap\n".encode() + lines)


def corner_cells(blocked: np.ndarray) -> tuple[tuple[int, int], tuple[int, int]]:
    """Free cells nearest (0, 0) and the opposite corner, in the largest connected region."""
    from scipy.ndimage import label

    labels, _ = label(~blocked, structure=np.ones((3, 3)))
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    iy, ix = np.nonzero(labels == sizes.argmax())
    ny, nx = blocked.shape
    a = int(np.argmin(ix + iy))
    b = int(np.argmin((nx - 1 - ix) + (ny - 1 - iy)))
    return (int(ix[a]), int(iy[a])), (int(ix[b]), int(iy[b]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--side", type=int, default=4000)
    parser.add_argument("--planner", nargs="*", default=["astar"])
    parser.add_argument("--keep", type=Path, help="copy each run's plot into this directory")
    args = parser.parse_args()
    from navfw.worlds.movingai import parse_map

    blocked = big_map(args.side)
    start, goal = corner_cells(blocked)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"big{args.side}.map"
        write_map(blocked, path)
        text = path.read_text()
        times = []
        for _ in range(3):
            t = time.perf_counter()
            parsed = parse_map(text, str(path))
            times.append(time.perf_counter() - t)
        assert (parsed == blocked).all()
        print(f"{args.side}x{args.side} map ({blocked.mean():.0%} blocked): parse "
              f"{statistics.median(times):.3f} s (median of 3); query {start} -> {goal}")
        for planner in args.planner:
            out = Path(tmp) / f"run-{planner}"
            navfw = Path(sys.executable).with_name("navfw")
            cmd = ["/usr/bin/time", "-f", "PEAK_KB %M %U %S", str(navfw), "run",
                   "--world", "movingai", "--set", f"world.file={path}", "--planner", planner,
                   "--set", "planner.time_limit=120",
                   "--start", f"{start[0] + 0.5},{start[1] + 0.5}",
                   "--goal", f"{goal[0] + 0.5},{goal[1] + 0.5}", "--out", str(out)]
            t = time.perf_counter()
            proc = subprocess.run(cmd, capture_output=True, text=True)
            wall = time.perf_counter() - t
            stats = [line.split()[1:] for line in proc.stderr.splitlines()
                     if line.startswith("PEAK_KB")]
            peak = [int(stats[0][0])] if stats else []
            cpu = float(stats[0][1]) + float(stats[0][2]) if stats else float("nan")
            pngs = sorted(out.rglob("*.png"))
            print(f"  navfw run --planner {planner}: exit {proc.returncode}, wall {wall:.2f} s "
                  f"(CPU {cpu:.2f} s), "
                  f"peak RSS {peak[0] / 1024 if peak else float('nan'):.0f} MB, "
                  f"plot: {pngs[0].name if pngs else 'none'}")
            if proc.returncode:
                print("   ", (proc.stderr or proc.stdout).strip().splitlines()[0])
            if pngs and args.keep:
                args.keep.mkdir(parents=True, exist_ok=True)
                (args.keep / f"big-{planner}.png").write_bytes(pngs[0].read_bytes())


if __name__ == "__main__":
    main()
