"""FCL world motion and point queries against analytic answers computed independently here."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navfw.scene.scenefile import scene_from_dict
from navfw.worlds.scene_world import SceneWorld
from navfw.scene.shapes import convex_polygon



class _World(SceneWorld):
    """A scene world built from a dict instead of a file (the test's own scenes)."""

    def __init__(self, data: dict, **params) -> None:
        super(SceneWorld, self).__init__(**params)
        self._scene = scene_from_dict(data, source="<test>")


def world_of(obstacles: list[dict], bounds=(-20.0, 20.0, -20.0, 20.0), **params) -> _World:
    return _World({"bounds": list(bounds), "obstacle": obstacles}, **params)


# ------------------------------------------------------------------ independent oracles

def toc_circle(a, b, c, reach):
    """First t in [0, 1] with |p(t) - c| <= reach, from the quadratic; None if never."""
    a, b, c = (np.asarray(v, dtype=float) for v in (a, b, c))
    d, f = b - a, a - c
    A, B, C = d @ d, 2 * f @ d, f @ f - reach * reach
    disc = B * B - 4 * A * C
    if disc < 0:
        return None
    t = (-B - math.sqrt(disc)) / (2 * A)
    return t if 0 <= t <= 1 else None


def toc_slab(a, b, lo, hi):
    """First t in [0, 1] at which the segment enters the axis-aligned rectangle [lo, hi]."""
    t0, t1 = 0.0, 1.0
    for k in range(2):
        d = b[k] - a[k]
        if abs(d) < 1e-15:
            if not lo[k] <= a[k] <= hi[k]:
                return None
            continue
        u0, u1 = sorted(((lo[k] - a[k]) / d, (hi[k] - a[k]) / d))
        t0, t1 = max(t0, u0), min(t1, u1)
    return t0 if t0 <= t1 else None


def toc_box(a, b, center, size, angle, r):
    """Disc of radius r vs a rotated box: the rounded rectangle as two slabs and four corner
    circles, in the box's frame (a different construction from the world's offset edges)."""
    c, s = math.cos(-angle), math.sin(-angle)
    rot = np.array([[c, -s], [s, c]])
    la = rot @ (np.asarray(a, float) - center)
    lb = rot @ (np.asarray(b, float) - center)
    hw, hh = size[0] / 2, size[1] / 2
    times = [toc_slab(la, lb, (-hw - r, -hh), (hw + r, hh)),
             toc_slab(la, lb, (-hw, -hh - r), (hw, hh + r))]
    if r > 0:
        times += [toc_circle(la, lb, (sx * hw, sy * hh), r) for sx in (-1, 1) for sy in (-1, 1)]
    times = [t for t in times if t is not None]
    return min(times) if times else None


def generated_motions(rng, extent, r, n):
    """Segments aimed near an obstacle centred at the origin-relative centre (hits and misses)."""
    for _ in range(n):
        ang = rng.uniform(0, 2 * math.pi)
        u = np.array([math.cos(ang), math.sin(ang)])
        normal = np.array([-u[1], u[0]])
        offset = rng.uniform(-1.3, 1.3) * (extent + r)
        a = -u * rng.uniform(extent + r + 0.2, 6) + normal * offset
        b = u * rng.uniform(-0.3, 6) + normal * offset
        yield a, b


# --------------------------------------------------------------------------- the tests

def test_time_of_contact_disc_into_circle_matches_analytic():
    rng = np.random.default_rng(7)
    checked = hits = 0
    for case in range(60):
        R, r = rng.uniform(0.1, 1.5), rng.uniform(0.0, 0.6)
        c = rng.uniform(-5, 5, 2)
        world = world_of([{"shape": "circle", "center": c.tolist(), "radius": R}])
        for a, b in generated_motions(rng, R, r, 4):
            a, b = a + c, b + c
            expected = toc_circle(a, b, c, R + r)
            # Stay clear of grazing motions, whose answer flips with the last bit.
            u, v = b - a, c - a
            d = abs(u[0] * v[1] - u[1] * v[0]) / np.linalg.norm(u)
            if abs(d - (R + r)) < 1e-6:
                continue
            got = world.motion_contact(tuple(a), tuple(b), r)
            checked += 1
            if expected is None:
                assert got is None, (a, b, got)
            else:
                hits += 1
                assert got is not None, (a, b, expected)
                assert abs(got.t - expected) < 1e-6
                assert "obstacle 1" in got.obstacle
    assert checked >= 200 and hits >= 60


@pytest.mark.parametrize("rotated", [False, True])
def test_time_of_contact_disc_into_box_matches_analytic(rotated):
    rng = np.random.default_rng(11 + rotated)
    checked = hits = 0
    for case in range(50):
        size = rng.uniform(0.01, 2.0, 2)
        angle = rng.uniform(-math.pi, math.pi) if rotated else 0.0
        center = rng.uniform(-5, 5, 2)
        r = rng.uniform(0.0, 0.5) if case % 5 else 0.0
        world = world_of([{"shape": "box", "center": center.tolist(), "size": size.tolist(),
                           "angle": angle}])
        for a, b in generated_motions(rng, float(np.hypot(*size)) / 2, r, 4):
            a, b = a + center, b + center
            expected = toc_box(a, b, center, size, angle, r)
            got = world.motion_contact(tuple(a), tuple(b), r)
            if expected is None and got is not None:
                # Only a grazing miss may differ; make sure this one really is grazing.
                assert toc_box(a, b, center, size, angle, r + 1e-6) is not None
                continue
            checked += 1
            if expected is None:
                assert got is None
            else:
                hits += 1
                assert got is not None, (a, b, expected)
                assert abs(got.t - expected) < 1e-6, (got.t, expected)
    assert checked >= 150 and hits >= 50


def test_fcl_raw_time_of_contact_is_conservative_and_close():
    """FCL's own answer (before the exact refinement) is never later than the truth."""
    rng = np.random.default_rng(3)
    world = world_of([{"shape": "circle", "center": [0, 0], "radius": 0.7},
                      {"shape": "box", "center": [6, 0], "size": [1.0, 0.4], "angle": 0.4},
                      {"shape": "polygon", "points": [[-6, -1], [-4, -1], [-5, 1]]}])
    index = world.fcl
    compared = 0
    for shape_id, centre in enumerate(((0, 0), (6, 0), (-5, 0))):
        for a, b in generated_motions(rng, 1.0, 0.3, 30):
            a, b = tuple(a + centre), tuple(b + centre)
            exact = world.obstacles[shape_id].contact_time(a, b, 0.3)
            raw = {i: t for t, i in index.fcl_contacts(a, b, 0.3)}
            if exact is None:
                continue
            assert shape_id in raw, "FCL missed a contact"
            length = math.dist(a, b)
            assert raw[shape_id] <= exact + 1e-9
            assert (exact - raw[shape_id]) * length < 2e-3
            compared += 1
    assert compared >= 30


def test_gap_narrower_than_the_robot_is_blocked():
    r = 0.25
    for gap in (0.3, 0.45, 0.49):
        half = gap / 2
        world = world_of([{"shape": "circle", "center": [0, 1 + half], "radius": 1.0},
                          {"shape": "box", "center": [0, -half - 0.5], "size": [2.0, 1.0]}])
        contact = world.motion_contact((-3, 0), (3, 0), r)
        assert contact is not None and 0 < contact.t < 0.5
        assert world.collision((0, 0), r) is not None
    wide = world_of([{"shape": "circle", "center": [0, 1.26], "radius": 1.0},
                     {"shape": "box", "center": [0, -0.76], "size": [2.0, 1.0]}])
    assert wide.motion_free((-3, 0), (3, 0), r)   # gap 0.52 > 0.5


def test_long_motion_through_a_1cm_wall_is_blocked_where_sampling_misses_it():
    world = world_of([{"shape": "box", "center": [5.03, 0.0], "size": [0.01, 6.0]}])
    a, b = (0.0, 0.0), (10.0, 0.0)
    samples = [(0.1 * k, 0.0) for k in range(101)]
    assert all(world.is_free(p) for p in samples), "the discrete 0.1 m check should miss the wall"
    contact = world.motion_contact(a, b)
    assert contact is not None and abs(contact.t - 0.5025) < 1e-9
    # A rotated wall, a disc footprint and a 40 m step: same story.
    world = world_of([{"shape": "box", "center": [0.02, 0.0], "size": [0.01, 3.0], "angle": 0.3}])
    assert all(world.is_free((x, 0.0), 0.002) for x in np.linspace(-20, 20, 401))
    contact = world.motion_contact((-20, 0), (20, 0), 0.002)
    assert contact is not None and abs(contact.t * 40 - 20) < 0.05


def test_point_queries_agree_with_exact_signed_distance():
    rng = np.random.default_rng(5)
    obstacles = []
    for k in range(40):
        c = rng.uniform(-9, 9, 2).tolist()
        if k % 3 == 0:
            obstacles.append({"shape": "circle", "center": c, "radius": float(rng.uniform(0.1, 1))})
        elif k % 3 == 1:
            obstacles.append({"shape": "box", "center": c, "size": rng.uniform(0.05, 2, 2).tolist(),
                              "angle": float(rng.uniform(-3, 3))})
        else:
            ang = np.sort(rng.uniform(0, 2 * math.pi, 5))
            pts = np.column_stack((np.cos(ang), np.sin(ang))) * rng.uniform(0.3, 1) + c
            obstacles.append({"shape": "polygon", "points": pts.tolist()})
    world = world_of(obstacles, bounds=(-11, 11, -11, 11))
    points = rng.uniform(-10, 10, (1500, 2))
    for r in (0.0, 0.3):
        sd = np.min([s.signed_distance(points) for s in world.obstacles], axis=0)
        for p, d in zip(points, sd):
            if abs(d - r) < 1e-6:
                continue
            assert (world.collision(tuple(p), r) is not None) == (d < r), (p, d, r)


def test_point_robot_is_exact_at_the_boundary():
    world = world_of([{"shape": "polygon", "points": [[0, 0], [2, 0], [1, 1]]},
                      {"shape": "circle", "center": [5, 0], "radius": 1.0}])
    assert world.collision((1, -1e-6)) is None
    assert world.collision((1, 1e-6)) is not None
    assert world.collision((6 + 1e-6, 0)) is None
    assert "inside obstacle 2" in world.collision((6 - 1e-6, 0))
    assert world.motion_contact((1, -1), (1, -1e-6)) is None


def test_trajectory_collision_reports_first_hit_without_clearance():
    world = world_of([{"shape": "circle", "center": [5, 0], "radius": 1.0, "name": "rock"}],
                     bounds=(0, 10, -5, 5), clearance=0.5)
    xs = np.linspace(0.5, 4.5, 41)
    line = np.column_stack((xs, np.zeros_like(xs)))
    hit = world.trajectory_collision(line, 0.2)
    assert hit is not None and "rock" in hit[1]
    # First point whose incoming segment reaches distance < 1.2 of the centre: x > 3.8.
    assert line[hit[0]][0] > 3.8 and line[hit[0] - 1][0] <= 3.8 + 1e-9
    # Planning keeps the clearance, the driven check does not.
    assert world.collision((3.5, 0.0), 0.2) is not None
    assert world.trajectory_collision(line[:30], 0.2) is None
    out = np.array([[9.0, 0.0], [10.5, 0.0]])
    assert world.trajectory_collision(out, 0.0) == (1, "the bounds")


def test_motion_leaving_the_bounds_is_blocked():
    world = world_of([], bounds=(0, 10, 0, 10))
    contact = world.motion_contact((5, 5), (15, 5))
    assert contact is not None and contact.obstacle == "the bounds" and abs(contact.t - 0.5) < 1e-12


def test_polygon_validation_rejects_bad_outlines():
    convex_polygon([[0, 0], [1, 0], [0, 1]])
    for points, words in (([[0, 0], [1, 0]], "at least 3"),
                          ([[0, 0], [1, 0], [2, 0]], "zero area"),
                          ([[0, 0], [1, 0], [2, 0], [1, 1]], "degenerate"),
                          ([[0, 0], [2, 0], [1, 0.5], [2, 2], [0, 2]], "non-convex"),
                          ([[0, 0], [1, 0], [1, 0], [0, 1]], "coincide")):
        with pytest.raises(ValueError, match=words):
            convex_polygon(points)
    star = [[math.cos(a), math.sin(a)] for a in np.arange(5) * 4 * math.pi / 5]
    with pytest.raises(ValueError, match="crosses itself"):
        convex_polygon(star)
    clockwise = convex_polygon([[0, 0], [0, 1], [1, 0]])
    assert clockwise.signed_distance(np.array([[0.2, 0.2]]))[0] < 0


def test_segment_clearance_matches_dense_sampling():
    rng = np.random.default_rng(13)
    from navfw.scene.shapes import Circle, box

    shapes = [Circle(0.0, 0.0, 0.8), box((0.0, 0.0), (1.5, 0.4), 0.6),
              convex_polygon([[-1, -1], [1, -0.8], [0.3, 1.2]])]
    a = rng.uniform(-3, 3, (300, 2))
    b = a + rng.uniform(-3, 3, (300, 2))
    ts = np.linspace(0, 1, 4001)
    for shape in shapes:
        got = shape.segment_distance(a, b)
        for i in range(len(a)):
            sampled = shape.signed_distance(a[i] + ts[:, None] * (b[i] - a[i])).min()
            if sampled < -1e-3:
                assert got[i] < 0
            elif sampled > 1e-3:
                assert abs(got[i] - sampled) < 1e-5 * max(1.0, np.linalg.norm(b[i] - a[i]))
