"""Compile every navfw kernel into numba's disk cache now, in parallel, rather than in first plans.

A fresh install compiles its kernels on first use (10-60 s in all on 2 cores). Runs do not count
that as planning (navfw.compile_clock), but a test suite or a bench on a fresh machine pays it in
every process that meets a kernel first. `python -m navfw.precompile [-j N]` plans one tiny query
of each compiled planner family on each kind of world (grid, polygon scene, terrain) in N
processes at once, so later processes load every kernel from the cache. With a warm cache it only
loads them (about a second per process).

numba keys each cached kernel on its own source file only: a kernel that calls one in another
file (curve_kernel -> shape_kernel, the fused grid plans -> astar_kernel) keeps the callee's old
code after that other file is edited. `--fresh` deletes navfw's cached kernels first, so every
kernel is compiled from the sources as they are (do it after editing a kernel in a checkout;
installs and upgrades from a package change every file, which numba notices).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

@dataclass(frozen=True)
class Workload:
    """One small plan that compiles a family of kernels: world, planner, robot and the query."""

    name: str
    world: str
    planner: str
    world_params: dict[str, Any] = field(default_factory=dict)
    planner_params: dict[str, Any] = field(default_factory=dict)
    robot: str | None = None
    robot_params: dict[str, Any] = field(default_factory=dict)
    case: str | None = None
    #: Workloads of one process share kernels (Hybrid-A* and the lattice): keep them together.
    process: int = 1
    start: tuple[float, ...] | None = None
    goal: tuple[float, ...] | None = None


def _scene(name: str) -> dict[str, Any]:
    """World parameters of an example scene (package data navfw.scenes)."""
    from navfw.bench.kinematic_problems import default_scene_folder

    return {"file": str(default_scene_folder() / name)}


#: Grid searches, SE(2) search (disc and polygon footprints), the lattice, and the compiled world
#: queries OMPL's checkers call (grid raster, polygon scene, terrain integrals).
WORKLOADS: tuple[Workload, ...] = (
    Workload("astar-online on hw0", "hw0", "astar-online", case="fine-a"),
    Workload("astar on hw0", "hw0", "astar", case="coarse-a"),
    Workload("jps on hw0", "hw0", "jps", case="coarse-a"),
    Workload("theta-star on hw0", "hw0", "theta-star", case="coarse-a"),
    Workload("dstar-lite on hw0", "hw0", "dstar-lite", case="coarse-a"),
    Workload("hybrid-astar on hw0", "hw0", "hybrid-astar", case="fine-a", robot="bicycle",
             process=0),
    Workload("hybrid-astar on a polygon scene", "scene", "hybrid-astar", _scene("parking.toml"),
             case="park", robot="bicycle", robot_params={"reverse": True}, process=0),
    Workload("lattice on hw0", "hw0", "lattice", case="fine-a", robot="bicycle", process=0),
    Workload("rrtstar on hw0", "hw0", "rrtstar", planner_params={"iterations": 200}, case="fine-a"),
    Workload("rrtstar on a polygon scene", "scene", "rrtstar", _scene("parking.toml"),
             planner_params={"iterations": 200}, case="park", robot="bicycle"),
    Workload("rrtstar on terrain", "scene", "rrtstar", _scene("door.toml"),
             planner_params={"iterations": 200}, start=(1.0, 1.0), goal=(9.0, 7.0)),
    # the compiled curve motion check (navfw.ompl.curve_kernel)
    Workload("rrtconnect reeds-shepp on a polygon scene", "scene", "rrtconnect",
             _scene("parking.toml"), planner_params={"space": "reeds-shepp", "iterations": 200},
             case="park", robot="bicycle", robot_params={"reverse": True}),
)


def run_workload(work: Workload, seed: int = 0) -> str:
    """Plan `work` once (mode plan); returns its plan status."""
    from navfw.runner import PluginChoice, RunConfig, run

    robot = PluginChoice(work.robot, dict(work.robot_params)) if work.robot else None
    config = RunConfig(world=PluginChoice(work.world, dict(work.world_params)),
                       planner=PluginChoice(work.planner, dict(work.planner_params)),
                       case=work.case, start=work.start, goal=work.goal, mode="plan", seed=seed,
                       **({"robot": robot} if robot is not None else {}))
    return run(config).plan.status.value


def run_part(part: int, parts: int) -> list[str]:
    """Run the workloads of process `part` of `parts` (0-based); one line per workload."""
    lines = []
    for work in WORKLOADS:
        if work.process % parts != part:
            continue
        started = time.perf_counter()
        try:
            status = run_workload(work)
        except Exception as exc:    # noqa: BLE001 - a workload that fails only loses its warm-up
            status = f"failed ({type(exc).__name__}: {exc})"
        lines.append(f"{work.name}: {status} in {time.perf_counter() - started:.1f} s")
    return lines


def precompile(jobs: int = 2, quiet: bool = False) -> int:
    """Run the workloads in `jobs` processes at once; returns how many failed."""
    jobs = max(1, min(int(jobs), len({work.process for work in WORKLOADS})))
    started = time.perf_counter()
    procs = [subprocess.Popen([sys.executable, "-m", "navfw.precompile", "--part", str(i),
                               "--parts", str(jobs)], stdout=subprocess.PIPE, text=True,
                              env={**os.environ, "PYTHONWARNINGS": "ignore",
                                   "NAVFW_GRID_CORE": "compiled"})
             for i in range(jobs)]
    lines = [line for proc in procs for line in proc.communicate()[0].splitlines()]
    failed = sum("failed" in line for line in lines) + sum(p.returncode != 0 for p in procs)
    if not quiet:
        print("\n".join(lines))
        print(f"navfw kernels compiled or loaded in {time.perf_counter() - started:.1f} s "
              f"({jobs} processes)")
    return failed


def cached_kernel_files() -> list[Path]:
    """navfw's numba cache files (index .nbi and data .nbc) wherever navfw.grid.jit keeps them."""
    from navfw.grid import jit

    jit.import_numba()
    root = jit.cache_dir()
    if root is None:
        return []
    package = Path(jit.__file__).resolve().parent.parent
    if root.resolve().is_relative_to(package):       # in-tree: __pycache__ next to each module
        folders = [p for p in package.rglob("__pycache__") if p.is_dir()]
    else:                                            # numba mirrors the module paths under root
        folders = [root]
    return sorted(f for folder in folders for pattern in ("*.nbi", "*.nbc")
                  for f in folder.rglob(pattern) if "navfw" in str(f))


def forget_kernels(quiet: bool = False) -> int:
    """Delete navfw's cached kernels; returns how many files went."""
    files = cached_kernel_files()
    for f in files:
        f.unlink(missing_ok=True)
    if not quiet:
        print(f"navfw: deleted {len(files)} cached kernel files")
    return len(files)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m navfw.precompile", description=__doc__)
    parser.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1,
                        help="processes compiling at once (default: one per core)")
    parser.add_argument("--fresh", action="store_true",
                        help="delete navfw's cached kernels first and compile them all anew "
                             "(after editing a kernel: numba does not notice an edited callee)")
    parser.add_argument("--part", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--parts", type=int, default=1, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.fresh and args.part is None:
        forget_kernels()
    if args.part is not None:
        print("\n".join(run_part(args.part, args.parts)), flush=True)
        return 0
    return 1 if precompile(args.jobs) else 0


if __name__ == "__main__":
    sys.exit(main())
