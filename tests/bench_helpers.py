"""Helpers of the bench tests: generated MovingAI maps/scenarios with oracle optima, test planners."""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

import numpy as np

from navfw import registry
from navfw.interfaces import Planner
from navfw.types import Plan, PlanStatus
from tests.oracles import distances


def write_map(path: Path, blocked: np.ndarray) -> Path:
    """A MovingAI .map file of `blocked[y, x]`."""
    h, w = blocked.shape
    rows = ["".join("@" if b else "." for b in row) for row in blocked]
    path.write_text(f"type octile\nheight {h}\nwidth {w}\nmap\n" + "\n".join(rows) + "\n")
    return path


def oracle_lengths(blocked: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    """Optimal octile distances from `start` (x, y) without corner cutting, by scipy's Dijkstra."""
    return distances(blocked, start, math.sqrt(2), False)


def make_scenario(folder: Path, seed: int = 3, size: int = 24, count: int = 12,
                  density: float = 0.2) -> tuple[Path, Path, list[float]]:
    """A random map, and a .scen of `count` connected pairs with their oracle optimal lengths."""
    rng = np.random.default_rng(seed)
    blocked = rng.random((size, size)) < density
    map_path = write_map(folder / "gen.map", blocked)
    free = np.argwhere(~blocked)
    lines, optima = ["version 1"], []
    while len(optima) < count:
        (sy, sx), (gy, gx) = free[rng.integers(len(free), size=2)]
        d = oracle_lengths(blocked, (int(sx), int(sy)))[gy, gx]
        if not math.isfinite(d) or d == 0:
            continue
        optima.append(float(d))
        lines.append(f"{len(optima) % 3}\tgen.map\t{size}\t{size}\t{sx}\t{sy}\t{gx}\t{gy}\t{d:.8f}")
    scen = folder / "gen.scen"
    scen.write_text("\n".join(lines) + "\n")
    return map_path, scen, optima


# ---------------------------------------------------------------- misbehaving planners for tests

class Crashing(Planner):
    """Dies of SIGSEGV (like a C++ planner would)."""

    def solve(self, problem):
        import signal
        os.kill(os.getpid(), signal.SIGSEGV)


class Hanging(Planner):
    """Never returns."""

    def solve(self, problem):
        while True:
            time.sleep(0.05)


class Raising(Planner):
    """Raises an unexpected exception."""

    def solve(self, problem):
        raise RuntimeError("planner bug")


class Hungry(Planner):
    """Allocates 4 GB."""

    def solve(self, problem):
        block = bytearray(4 << 30)
        return Plan(PlanStatus.NO_PATH, message=str(len(block)))


class Straight(Planner):
    """A straight segment when it is free (a cheap planner with a known answer)."""

    def solve(self, problem):
        a, b = problem.start, problem.goal
        if not problem.world.motion_free(a, b, problem.radius):
            return Plan(PlanStatus.NO_PATH, message="not in line of sight")
        path = np.array([a, b], dtype=float)
        return Plan(PlanStatus.SOLVED, path, math.dist(a, b))


EXTRA = {"test-crash": Crashing, "test-hang": Hanging, "test-raise": Raising,
         "test-straight": Straight, "test-hungry": Hungry}


def install_test_planners(register=registry.register) -> None:
    """Register the planners above (the `register` fixture unregisters them after the test;
    forked runs inherit them)."""
    for name, cls in EXTRA.items():
        register("planner", name, cls)
