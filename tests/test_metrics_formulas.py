"""Bench-MR's metric formulas against an independent implementation written here (cumulative
arc length for the interpolation and the triple walk, circumradius from a determinant, yaw by
complex numbers), on hand-made and random paths; clearance against exact hand geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navfw import registry
from navfw.footprint import Disc, parse_footprint
from navfw.pathmetrics import benchmr
from navfw.pose import Pose
from navfw.types import FinishedRun, Plan, PlanStatus


# ------------------------------------------------------------------ the independent formulas

def oracle_interpolate(p: np.ndarray, count: int = 500) -> np.ndarray:
    """OMPL's PathGeometric::interpolate(count), restated: per segment, the states it receives."""
    n = len(p)
    if n < 2 or n > count:
        return p
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    budget, rest, pieces = count, seg.sum(), [p[:1]]
    for i, length in enumerate(seg):
        inner = 0
        room = budget + i - n
        if room > 0:
            inner = room if i == n - 2 else min(room, max(0, int(math.floor(0.5 + budget * length / rest)) - 1))
            budget -= inner + 1
            rest -= length
        else:
            budget -= 1
        t = np.arange(1, inner + 2) / (inner + 1)
        pieces.append(p[i] + t[:, None] * (p[i + 1] - p[i]))
    return np.vstack(pieces)


def oracle_triples(q: np.ndarray) -> list[tuple[int, int, int]]:
    out, i = [], 0
    while i < len(q) - 2:
        j = next((k for k in range(i + 1, len(q)) if np.linalg.norm(q[k] - q[i]) >= 0.3), None)
        k = None if j is None else next((m for m in range(j + 1, len(q)) if np.linalg.norm(q[m] - q[j]) >= 0.3), None)
        if k is None:
            break
        if not (np.array_equal(q[i], q[k])):
            out.append((i, j, k))
        i = k + 1
    return out


def oracle_curvature(a, b, c) -> float:
    x, y, z = np.linalg.norm(b - a), np.linalg.norm(c - b), np.linalg.norm(c - a)
    # the triangle's area from the determinant centred on its middle point (Heron's formula
    # turns the rounding of collinear points into curvatures of 1e-8)
    area = 0.5 * abs(np.linalg.det(np.array([a - b, c - b])))
    return 0.0 if area == 0.0 else 4.0 * area / (x * y * z)      # 1/R = 4 area / (abc)


def oracle_yaw_changes(q: np.ndarray) -> np.ndarray:
    d = np.diff(q, axis=0)
    d = d[np.hypot(d[:, 0], d[:, 1]) > 0]
    z = d[:, 0] + 1j * d[:, 1]
    return np.abs(np.angle(z[1:] / z[:-1]))


def metrics_of(path: np.ndarray, world=None, footprint=Disc(0.0)) -> dict[str, float | None]:
    from navfw.pathmetrics.compute import compute_metrics

    world = world or registry.create("world", "scene", file="examples/scenes/door.toml")
    plan = Plan(PlanStatus.SOLVED, np.asarray(path, dtype=float), 1.0)
    return compute_metrics(FinishedRun(world=world, path=plan.path, plan=plan, footprint=footprint))


PATHS = {
    "corner": np.array([[1.0, 1.0], [4.0, 1.0], [4.0, 4.0]]),
    "reversal": np.array([[1.0, 1.0], [3.0, 1.0], [2.0, 1.0]]),
    "zigzag": np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 1.0], [4.0, 2.0], [5.0, 1.0]]),
    "arc": np.column_stack((5 + 2 * np.cos(np.linspace(0, 2, 40)), 4 + 2 * np.sin(np.linspace(0, 2, 40)))),
}


@pytest.mark.parametrize("name", [*PATHS, "random0", "random1", "random2", "random3"])
def test_bench_mr_metrics_equal_the_independent_formulas(name: str) -> None:
    if name.startswith("random"):
        rng = np.random.default_rng(int(name[-1]))
        path = rng.uniform(0.5, 9.5, size=(int(rng.integers(2, 40)), 2))
    else:
        path = PATHS[name]
    q = oracle_interpolate(path)
    got = metrics_of(path)
    assert np.allclose(benchmr.interpolated(path), q)
    assert got["length"] == pytest.approx(np.linalg.norm(np.diff(path, axis=0), axis=1).sum(), rel=1e-12)
    triples = oracle_triples(q)
    curvatures = [oracle_curvature(q[i], q[j], q[k]) for i, j, k in triples]
    assert got["max_curvature"] == pytest.approx(max(curvatures, default=0.0), rel=1e-9, abs=1e-9)
    normalized = sum(c * (np.linalg.norm(q[j] - q[i]) + np.linalg.norm(q[k] - q[j]))
                     for c, (i, j, k) in zip(curvatures, triples))
    assert got["normalized_curvature"] == pytest.approx(normalized, rel=1e-9, abs=1e-9)
    changes = oracle_yaw_changes(q)
    assert got["aol"] == pytest.approx(changes.sum() / got["length"], rel=1e-9, abs=1e-12)
    assert got["cusps"] == np.count_nonzero(changes > math.radians(60))


def test_hand_made_values() -> None:
    corner = metrics_of(PATHS["corner"])
    assert corner["length"] == pytest.approx(6.0)
    assert corner["aol"] == pytest.approx((math.pi / 2) / 6.0)        # one 90-degree turn
    assert corner["cusps"] == 1                                        # 90 > 60 degrees
    assert metrics_of(PATHS["reversal"])["cusps"] == 1                  # driving back: a cusp
    assert metrics_of(PATHS["zigzag"])["cusps"] == 3
    arc = metrics_of(PATHS["arc"])
    assert arc["max_curvature"] == pytest.approx(0.5, rel=2e-3)   # chords of a circle of radius 2
    assert arc["cusps"] == 0
    assert metrics_of(np.array([[1.0, 1.0], [2.0, 1.0]]))["max_curvature"] == 0.0


def test_clearance_is_the_exact_distance_to_the_obstacles(tmp_path) -> None:
    scene = tmp_path / "one.toml"
    scene.write_text('bounds = [0.0, 10.0, 0.0, 10.0]\n[[obstacle]]\nshape = "circle"; center = [5.0, 5.0]; '
                     'radius = 1.0\n[[obstacle]]\nshape = "box"; center = [9.0, 5.0]; size = [2.0, 10.0]\n')
    world = registry.create("world", "scene", file=str(scene))
    assert world.clearance(Pose(5.0, 7.5)) == pytest.approx(1.5)
    assert world.clearance(Pose(5.0, 7.5), Disc(0.2)) == pytest.approx(1.3)
    assert world.clearance(Pose(5.0, 5.5)) == 0.0                       # inside
    box = parse_footprint("box:1.0x0.4")                                 # 1 m long, 0.4 m wide
    assert world.clearance(Pose(5.0, 7.5, 0.0), box) == pytest.approx(1.3)          # its long side
    assert world.clearance(Pose(6.0, 7.5, 0.0), box) == pytest.approx(math.hypot(0.5, 2.3) - 1.0)  # corner
    assert world.clearance(Pose(5.0, 7.5, math.pi / 2), box) == pytest.approx(1.0)  # turned: its end
    assert world.clearance(Pose(7.0, 2.0, 0.0), box) == pytest.approx(0.5)   # to the wall at x = 8
    path = np.array([[1.0, 2.0], [7.0, 2.0]])
    got = metrics_of(path, world, Disc(0.1))
    q = oracle_interpolate(path)
    expect = np.minimum(np.hypot(q[:, 0] - 5, q[:, 1] - 5) - 1.0, 8.0 - q[:, 0]) - 0.1
    assert got["min_clearance"] == pytest.approx(expect.min())
    assert got["mean_clearance"] == pytest.approx(expect.mean())


def test_grid_world_clearance_measures_the_raw_cells() -> None:
    world = registry.create("world", "hw0")
    raw = world.layers.raw
    cells = np.argwhere(raw.blocked)
    lo = np.column_stack((raw.xmin + cells[:, 1] * raw.resolution, raw.ymin + cells[:, 0] * raw.resolution))
    for x, y in [(2.45, -3.55), (0.95, -1.55), (0.0, 0.0)]:
        d = np.maximum(np.maximum(lo - [x, y], [x, y] - (lo + raw.resolution)), 0.0)
        assert world.clearance(Pose(x, y)) == pytest.approx(np.hypot(d[:, 0], d[:, 1]).min())
