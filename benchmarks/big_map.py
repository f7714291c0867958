"""Issue 13's 4000 x 4000 map: parse time, and `navfw run` (A* with its plot) wall time and peak memory.

    python benchmarks/big_map.py [--side 4000] [--planner astar ...] [--before REF] [--repeat N]

The map is den520d from /work/shared/movingai scaled up by nearest neighbour to side x side
cells (a generated rooms map when that is absent), written as a MovingAI .map into a temporary
directory. Parse: `navfw.worlds.movingai.parse_map` on the file's text (median of 3). Run:
`navfw run --world movingai --planner P` from the free cell nearest one corner to the free cell
nearest the opposite corner, in a fresh process (so numba's load is included), plot and
result saved; wall time, CPU time (user + sys) and peak RSS from /usr/bin/time are printed.

With `--before REF` (a git revision, e.g. main) the same runs are made with that revision's
code too (its files exported from git into a temporary tree put first on PYTHONPATH, laid out
as the installed package is), interleaved with the working tree's runs, so the two are measured
side by side under the same load; each version gets one untimed run first (numba's cache), and
the plan's status, cost, expansions and path are checked to be identical. Medians of --repeat runs.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from dataclasses import dataclass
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


#: Where the installed package's parts live in the repository (pyproject's package-dir).
PACKAGE_DIRS = {"navfw": "navfw", "planners": "navfw/planners", "worlds": "navfw/worlds",
                "robots": "navfw/robots", "controllers": "navfw/controllers",
                "estimators": "navfw/estimators"}
REPO = Path(__file__).resolve().parent.parent


def export_revision(ref: str, into: Path) -> Path:
    """The package files of git revision `ref`, laid out as installed (navfw/planners, ...)."""
    archive = subprocess.run(["git", "-C", str(REPO), "archive", "--format=tar", ref,
                              *PACKAGE_DIRS], capture_output=True, check=True).stdout
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        for member in tar.getmembers():
            top, _, rest = member.name.partition("/")
            if top in PACKAGE_DIRS and member.isfile():
                target = into / PACKAGE_DIRS[top] / rest
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes(tar.extractfile(member).read())
    return into


@dataclass
class Run:
    """One measured `navfw run`."""

    code: int
    wall: float
    cpu: float
    peak_mb: float
    plan: dict
    stderr: str
    png: Path | None


def run_once(planner: str, path: Path, start, goal, out: Path, pythonpath: Path | None) -> Run:
    """`navfw run` in a fresh process under /usr/bin/time (this tree's code, or `pythonpath`'s)."""
    code = "import sys; from navfw.cli import main; sys.exit(main())"
    cmd = ["/usr/bin/time", "-f", "PEAK_KB %M %U %S", sys.executable, "-c", code, "run",
           "--world", "movingai", "--set", f"world.file={path}", "--planner", planner,
           "--set", "planner.time_limit=120",
           "--start", f"{start[0] + 0.5},{start[1] + 0.5}",
           "--goal", f"{goal[0] + 0.5},{goal[1] + 0.5}", "--out", str(out)]
    env = dict(os.environ)
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath)
    t = time.perf_counter()
    # cwd outside the repository: `python -c` puts the cwd first on sys.path.
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=out.parent)
    wall = time.perf_counter() - t
    stats = [line.split()[1:] for line in proc.stderr.splitlines() if line.startswith("PEAK_KB")]
    peak = int(stats[0][0]) / 1024 if stats else float("nan")
    cpu = float(stats[0][1]) + float(stats[0][2]) if stats else float("nan")
    plan = {}
    if (out / "result.json").is_file():
        plan = json.loads((out / "result.json").read_text()).get("plan", {})
    pngs = sorted(out.rglob("*.png"))
    return Run(proc.returncode, wall, cpu, peak, plan, proc.stderr, pngs[0] if pngs else None)


def same_plan(a: dict, b: dict) -> bool:
    """Same status, cost, number of expansions, path and expanded cells (the drawing, in
    expansion order) in two result.json plans."""
    return bool(a) and all(a.get(k) == b.get(k) for k in ("status", "cost", "expanded", "path", "drawing"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--side", type=int, default=4000)
    parser.add_argument("--planner", nargs="*", default=["astar"])
    parser.add_argument("--keep", type=Path, help="copy each run's plot into this directory")
    parser.add_argument("--before", metavar="REF",
                        help="also run git revision REF's code, interleaved (e.g. main)")
    parser.add_argument("--repeat", type=int, default=1, help="timed runs per version (median)")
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
        versions: dict[str, Path | None] = {"this tree": None}
        if args.before:
            sha = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", args.before],
                                 capture_output=True, text=True, check=True).stdout.strip()
            versions = {f"before ({sha})": export_revision(args.before, Path(tmp) / "before"),
                        "this tree": None}
        for planner in args.planner:
            runs: dict[str, list[Run]] = {name: [] for name in versions}
            rounds = args.repeat + (1 if args.before else 0)
            for k in range(rounds):
                for name, pythonpath in versions.items():
                    out = Path(tmp) / f"run-{planner}-{len(runs[name])}-{k}"
                    run = run_once(planner, path, start, goal, out, pythonpath)
                    if run.code:
                        print(f"  {name}: navfw run --planner {planner}: exit {run.code}:",
                              run.stderr.strip().splitlines()[:1])
                    if k or not args.before:        # with --before, round 0 fills the caches
                        runs[name].append(run)
                    if run.png and args.keep:
                        args.keep.mkdir(parents=True, exist_ok=True)
                        tag = "before" if pythonpath is not None else "after"
                        (args.keep / f"big-{planner}-{tag}.png").write_bytes(run.png.read_bytes())
            for name, done in runs.items():
                if not done:
                    continue
                print(f"  {name:>16}: navfw run --planner {planner}: wall "
                      f"{statistics.median(r.wall for r in done):.2f} s "
                      f"(CPU {statistics.median(r.cpu for r in done):.2f} s), peak RSS "
                      f"{statistics.median(r.peak_mb for r in done):.0f} MB "
                      f"(median of {len(done)}; walls {', '.join(f'{r.wall:.2f}' for r in done)})")
            if args.before:
                plans = [r.plan for done in runs.values() for r in done]
                print(f"  same status, cost, expansions, path and expanded cells in every run: "
                      f"{all(same_plan(plans[0], p) for p in plans)}")
                walls = [statistics.median(r.wall for r in done) for done in runs.values()]
                peaks = [statistics.median(r.peak_mb for r in done) for done in runs.values()]
                print(f"  this tree / before: wall {walls[1] / walls[0]:.2f}, "
                      f"peak RSS {peaks[1] / peaks[0]:.2f}")


if __name__ == "__main__":
    main()
