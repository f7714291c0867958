"""Convex decomposition of polygons with holes, checked against shapely (an independent library)."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon as ShapelyPolygon

from navfw.scene.decompose import check_rings, convex_pieces, DecompositionError, signed_area
from navfw.scene.outline import Piece, outline_shapes


def star(rng, n, centre=(0.0, 0.0), r0=1.0, r1=3.0):
    """A random star-shaped (generally non-convex) ring around `centre`."""
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    radii = rng.uniform(r0, r1, n)
    return np.column_stack((centre[0] + radii * np.cos(angles), centre[1] + radii * np.sin(angles)))


def random_polygon(rng):
    """A valid random polygon with up to three holes, as (outer, holes)."""
    while True:
        outer = star(rng, int(rng.integers(5, 40)), r0=2, r1=6)
        if ShapelyPolygon(outer).is_valid:
            break
    holes = []
    for _ in range(int(rng.integers(0, 4))):
        hole = star(rng, int(rng.integers(3, 10)), rng.uniform(-1.5, 1.5, 2), 0.05, 0.4)
        candidate = ShapelyPolygon(hole)
        if candidate.is_valid and ShapelyPolygon(outer).contains(candidate.buffer(0.01)) \
                and all(not ShapelyPolygon(h).buffer(0.01).intersects(candidate) for h in holes):
            holes.append(hole)
    return outer, holes


def assert_exact_pieces(pieces, outer, holes, rng):
    """Every piece convex and CCW; pieces pairwise disjoint; their union equals the polygon in
    area and at random points."""
    truth = ShapelyPolygon(outer, holes)
    shapes = [ShapelyPolygon(p) for p in pieces]
    for p in pieces:
        assert signed_area(p) > 0
        e = np.roll(p, -1, axis=0) - p
        nxt = np.roll(e, -1, axis=0)
        assert np.all(e[:, 0] * nxt[:, 1] - e[:, 1] * nxt[:, 0] > -1e-9)
    for i in range(len(shapes)):
        for j in range(i + 1, len(shapes)):
            assert shapes[i].intersection(shapes[j]).area < 1e-9
    union = shapely.union_all(shapes)
    assert abs(sum(s.area for s in shapes) - truth.area) < 1e-9 * max(1.0, truth.area)
    assert union.symmetric_difference(truth).area < 1e-9
    xmin, ymin, xmax, ymax = truth.bounds
    pts = rng.uniform((xmin, ymin), (xmax, ymax), (2000, 2))
    far = shapely.distance(truth.boundary, shapely.points(pts)) > 1e-7
    in_pieces = np.zeros(len(pts), dtype=bool)
    for piece in shapes:
        in_pieces |= shapely.intersects_xy(piece, pts[:, 0], pts[:, 1])
    assert np.array_equal(in_pieces[far], shapely.contains_xy(truth, pts[far, 0], pts[far, 1]))


def test_random_polygons_with_holes_decompose_exactly():
    rng = np.random.default_rng(7)
    for _ in range(80):
        outer, holes = random_polygon(rng)
        check_rings([outer, *holes])
        pieces = convex_pieces(outer, holes)
        assert_exact_pieces(pieces, outer, holes, rng)


def test_hertel_mehlhorn_merges_triangles():
    """An L-shape needs two convex pieces; the merge gets it from its four triangles."""
    rng = np.random.default_rng(1)
    outer = np.array([[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [0, 3]], dtype=float)
    pieces = convex_pieces(outer)
    assert len(pieces) == 2
    assert_exact_pieces(pieces, outer, [], rng)


def test_square_with_square_hole_and_either_winding():
    rng = np.random.default_rng(2)
    outer = np.array([[0, 0], [0, 4], [4, 4], [4, 0]], dtype=float)      # clockwise
    hole = np.array([[1, 1], [3, 1], [3, 3], [1, 3]], dtype=float)       # counter-clockwise
    pieces = convex_pieces(outer, [hole])
    assert len(pieces) <= 8
    assert_exact_pieces(pieces, outer, [hole], rng)


def test_convex_input_is_one_piece_and_collinear_points_are_kept_out():
    shapes = outline_shapes([[0, 0], [1, 0], [2, 0], [2, 2], [0, 2]], name="square")
    assert len(shapes) == 1 and not isinstance(shapes[0], Piece)
    assert len(shapes[0].points) == 4


def test_pieces_carry_one_outline_and_the_name():
    shapes = outline_shapes([[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [0, 3]], name="curb")
    assert len(shapes) == 2 and all(isinstance(s, Piece) for s in shapes)
    assert shapes[0].outline is shapes[1].outline and {s.name for s in shapes} == {"curb"}
    assert shapes[0].outline.area == pytest.approx(6.0)


@pytest.mark.parametrize("outer, holes, words", [
    ([[0, 0], [2, 2], [2, 0], [0, 2]], [], "crosses or touches itself"),
    ([[0, 0], [4, 0], [4, 4], [0, 4]], [[[3, 1], [5, 1], [5, 2]]], "cross or touch"),
    ([[0, 0], [4, 0], [4, 4], [0, 4]], [[[1, 1], [2, 1], [2, 2]], [[1.5, 1.2], [3, 1.2], [3, 3]]],
     "cross or touch"),
    ([[0, 0], [4, 0], [4, 4], [0, 4]], [[[5, 5], [6, 5], [6, 6]]], "not inside"),
    ([[0, 0], [1, 1], [2, 2]], [], "no area"),
    ([[0, 0], [4, 0], [4, 4], [2, 0], [0, 4]], [], "crosses or touches itself"),   # touching
])
def test_bad_rings_are_refused(outer, holes, words):
    with pytest.raises(ValueError, match=words):
        outline_shapes(outer, holes)


def test_check_rings_refuses_a_hole_touching_the_outline():
    with pytest.raises(DecompositionError):
        check_rings([np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float),
                     np.array([[0, 1], [1, 1], [1, 2]], float)])


def test_many_vertices_stay_fast_enough():
    """A 600-vertex star with holes (a flattened curve's size) decomposes exactly."""
    rng = np.random.default_rng(3)
    outer = star(rng, 600, r0=5, r1=6)
    holes = [np.array([[0.5 * np.cos(a), 0.5 * np.sin(a)] for a in np.linspace(0, 2 * np.pi, 40,
                                                                                 endpoint=False)])]
    pieces = convex_pieces(outer, holes)
    assert_exact_pieces(pieces, outer, holes, rng)
