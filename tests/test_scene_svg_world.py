"""The svg world: obstacles agree with shapely (an independent geometry library) on random
points, per element type, transform and fill rule; hostile and unsupported files are one line."""

from __future__ import annotations


import numpy as np
import pytest
import shapely
from shapely import affinity
from shapely.geometry import Point, box
from shapely.geometry import Polygon as ShapelyPolygon

import navfw
from navfw.errors import BadInput
from navfw.footprint import Disc, NonConvexPolygon, Polygon, parse_footprint
from tests.cli_helpers import ROOT, navfw as run_cli

SCALE = 0.1        # metres per user unit in these drawings
TOL = 0.01         # the world's default flattening tolerance (metres)


def svg(body: str, viewbox: str = "0 0 100 50", extra: str = "") -> str:
    return (f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{viewbox}" {extra}>{body}</svg>')


def world_of(tmp_path, text: str, **params):
    path = tmp_path / "drawing.svg"
    path.write_text(text)
    return navfw.create("world", "svg", file=str(path), **{"scale": SCALE, **params})


def to_world(geometry, vbh: float = 50.0, scale: float = SCALE, flip: bool = True, origin=(0, 0)):
    """The SVG-space shapely geometry in world coordinates (independent of navfw's mapping)."""
    if flip:
        return affinity.affine_transform(geometry, [scale, 0, 0, -scale, origin[0], origin[1] + scale * vbh])
    return affinity.affine_transform(geometry, [scale, 0, 0, scale, origin[0], origin[1]])


def assert_agrees(world, truth, rng=None, n=700, margin=3 * TOL):
    """The world's point query and shapely agree at random points not within `margin` of the
    true boundary (curves are flattened to the tolerance)."""
    rng = rng or np.random.default_rng(0)
    b = world.bounds
    pts = rng.uniform((b.xmin, b.ymin), (b.xmax, b.ymax), (n, 2))
    # Half the points near the obstacle, where mistakes would be.
    xmin, ymin, xmax, ymax = truth.bounds
    pts[: n // 2] = rng.uniform((max(b.xmin, xmin - 0.5), max(b.ymin, ymin - 0.5)),
                                (min(b.xmax, xmax + 0.5), min(b.ymax, ymax + 0.5)), (n // 2, 2))
    far = shapely.distance(truth.boundary, shapely.points(pts)) > margin
    expected = shapely.contains_xy(truth, pts[:, 0], pts[:, 1])
    got = np.array([world.collision((float(x), float(y))) is not None for x, y in pts])
    assert far.sum() > n // 2
    bad = np.nonzero(far & (got != expected))[0]
    assert len(bad) == 0, f"{len(bad)} points disagree, e.g. {pts[bad[0]]} expected {expected[bad[0]]}"


def bezier(points, n=400):
    """Points of a Bezier curve of any degree by de Casteljau (the test's own formula)."""
    p = np.asarray(points, dtype=float)
    out = []
    for t in np.linspace(0, 1, n):
        q = p.copy()
        while len(q) > 1:
            q = (1 - t) * q[:-1] + t * q[1:]
        out.append(q[0])
    return np.array(out)


# ------------------------------------------------------------------------ element types

def test_rect_rotated_about_a_point(tmp_path):
    w = world_of(tmp_path, svg('<rect x="30" y="15" width="40" height="20" transform="rotate(30 50 25)"/>'))
    truth = affinity.rotate(box(30, 15, 70, 35), 30, origin=(50, 25))
    assert_agrees(w, to_world(truth))


def test_rounded_rect(tmp_path):
    w = world_of(tmp_path, svg('<rect x="20" y="10" width="50" height="30" rx="8"/>'))
    truth = box(28, 18, 62, 32).buffer(8, quad_segs=128)
    assert_agrees(w, to_world(truth))


def test_rounded_rect_with_rx_ry_clamped(tmp_path):
    w = world_of(tmp_path, svg('<rect x="20" y="10" width="50" height="30" rx="10" ry="40"/>'))
    # ry is clamped to half the height (15): corner ellipses of radii 10 x 15 centred on the
    # inner box's left and right edges; their union with the inner box is the rounded rect.
    corner = affinity.scale(Point(0, 0).buffer(1, quad_segs=128), 10, 15)
    truth = shapely.union_all([box(30, 10, 60, 40), affinity.translate(corner, 30, 25),
                               affinity.translate(corner, 60, 25)])
    assert_agrees(w, to_world(truth))


def test_circle_under_skew_and_exact_circle(tmp_path):
    w = world_of(tmp_path, svg('<circle cx="25" cy="25" r="12" transform="skewX(20)"/>'
                               '<circle cx="80" cy="25" r="10"/>'))
    skewed = affinity.skew(Point(25, 25).buffer(12, quad_segs=256), xs=20, origin=(0, 0))
    truth = skewed.union(Point(80, 25).buffer(10, quad_segs=256))
    assert_agrees(w, to_world(truth))
    kinds = sorted(type(s).__name__ for s in w.obstacles)
    assert kinds == ["Circle", "Polygon"]     # the unskewed circle stays an exact circle


def test_ellipse_rotated(tmp_path):
    w = world_of(tmp_path, svg('<ellipse cx="50" cy="25" rx="30" ry="10" transform="rotate(-25 50 25)"/>'))
    truth = affinity.rotate(affinity.scale(Point(50, 25).buffer(1, quad_segs=256), 30, 10),
                            -25, origin=(50, 25))
    assert_agrees(w, to_world(truth))


def test_polygon_and_polyline_non_convex(tmp_path):
    w = world_of(tmp_path, svg(
        '<polygon points="10,10 40,10 40,40 30,40 30,20 10,20"/>'
        '<polyline points="60 10, 90 10, 90 40, 80 40, 80 20, 60 20" transform="translate(0,2)"/>'))
    truth = ShapelyPolygon([(10, 10), (40, 10), (40, 40), (30, 40), (30, 20), (10, 20)]).union(
        affinity.translate(ShapelyPolygon([(60, 10), (90, 10), (90, 40), (80, 40), (80, 20), (60, 20)]), 0, 2))
    assert_agrees(w, to_world(truth), margin=1e-6)
    assert len(w.obstacles) == 4                # each an L: two convex pieces
    assert len(w.drawing().shapes) == 2          # drawn as the two outlines


def test_path_lines_absolute_and_relative(tmp_path):
    w = world_of(tmp_path, svg('<path d="M10,10 H40 V20 h-20 v10 l20,0 L40,40 H10 z'
                               'm60,0 l20,0 0,20 -20,0 Z"/>'))
    truth = ShapelyPolygon([(10, 10), (40, 10), (40, 20), (20, 20), (20, 30), (40, 30), (40, 40),
                            (10, 40)]).union(box(70, 10, 90, 30))
    assert_agrees(w, to_world(truth), margin=1e-6)


def test_path_arcs_full_circle_and_half_disc(tmp_path):
    w = world_of(tmp_path, svg('<path d="M10,25 A15 15 0 0 1 40,25 Z"/>'
                               '<path d="M60,25 a10,10 0 1,0 20,0 a10,10 0 1,0 -20,0 z"/>'))
    half = Point(25, 25).buffer(15, quad_segs=256).intersection(box(0, 0, 100, 25))
    truth = half.union(Point(70, 25).buffer(10, quad_segs=256))
    assert_agrees(w, to_world(truth))


def test_path_arc_radii_scaled_up_and_rotated(tmp_path):
    """Radii too small for the endpoints are scaled up (SVG's rule): a half ellipse."""
    w = world_of(tmp_path, svg('<path d="M20,25 A5 2 0 0 0 80,25 Z"/>'))
    # rx:ry = 5:2 scaled to reach: rx = 30, ry = 12; sweep 0 goes the negative-angle way.
    ellipse = affinity.scale(Point(50, 25).buffer(1, quad_segs=256), 30, 12)
    truth = ellipse.intersection(box(0, 25, 100, 50))
    assert_agrees(w, to_world(truth))


def test_path_cubic_smooth_quadratic_and_smooth_quadratic(tmp_path):
    d = ("M10,40 C10,20 30,20 30,40 Z "
         "M40,45 C40,35 45,35 50,45 S60,50 60,45 V58 H40 Z "
         "M70,45 Q75,30 80,45 T90,45 V58 H70 Z")
    w = world_of(tmp_path, svg(f'<path d="{d}"/>', viewbox="0 0 100 60"))
    c = bezier([(10, 40), (10, 20), (30, 20), (30, 40)])
    s1 = bezier([(40, 45), (40, 35), (45, 35), (50, 45)])
    s2 = bezier([(50, 45), (55, 55), (60, 50), (60, 45)])     # first control reflected
    q1 = bezier([(70, 45), (75, 30), (80, 45)])
    q2 = bezier([(80, 45), (85, 60), (90, 45)])                # control reflected
    truth = shapely.union_all([ShapelyPolygon(c),
                               ShapelyPolygon(np.vstack((s1, s2[1:], [(60, 58), (40, 58)]))),
                               ShapelyPolygon(np.vstack((q1, q2[1:], [(90, 58), (70, 58)])))])
    assert_agrees(w, to_world(truth, vbh=60), n=900)


def test_compact_path_syntax(tmp_path):
    """Numbers run together ('-5-5', '.5.5'), implicit repeats after M, arc flags without spaces."""
    w = world_of(tmp_path, svg('<path d="M10 10 20 10 20 20 10 20z M30,10h10v10l-10.5.5z'
                               'M60,30a10 10 0 0110 10 L60,40z"/>'))
    quarter = Point(60, 40).buffer(10, quad_segs=256).intersection(box(60, 30, 70, 40))
    truth = shapely.union_all([box(10, 10, 20, 20),
                               ShapelyPolygon([(30, 10), (40, 10), (40, 20), (29.5, 20.5)]), quarter])
    assert_agrees(w, to_world(truth))


# ------------------------------------------------------------------------ fill rules, styles

RING_SAME = "M10,10 H90 V40 H10 Z M30,20 H70 V30 H30 Z"           # both clockwise on screen
RING_OPPOSITE = "M10,10 H90 V40 H10 Z M30,20 V30 H70 V20 Z"        # inner one reversed


@pytest.mark.parametrize("d, rule, hole", [
    (RING_SAME, "nonzero", False), (RING_SAME, "evenodd", True),
    (RING_OPPOSITE, "nonzero", True), (RING_OPPOSITE, "evenodd", True)])
def test_fill_rules_make_holes(tmp_path, d, rule, hole):
    w = world_of(tmp_path, svg(f'<path fill-rule="{rule}" d="{d}"/>'))
    truth = box(10, 10, 90, 40).difference(box(30, 20, 70, 30)) if hole else box(10, 10, 90, 40)
    assert_agrees(w, to_world(truth), margin=1e-6)


def test_evenodd_island_in_a_hole_and_style_attribute(tmp_path):
    d = "M5,5 H95 V45 H5 Z M15,10 H85 V40 H15 Z M40,20 H60 V30 H40 Z"
    w = world_of(tmp_path, svg(f'<g style="fill-rule:evenodd"><path fill-rule="nonzero" '
                               f'style="fill-rule:evenodd;fill:#123456" d="{d}"/></g>'))
    truth = box(5, 5, 95, 45).difference(box(15, 10, 85, 40)).union(box(40, 20, 60, 30))
    assert_agrees(w, to_world(truth), margin=1e-6)


def test_hidden_unfilled_and_lines_are_not_obstacles(tmp_path):
    body = ('<rect x="5" y="5" width="10" height="10" style="display:none"/>'
            '<g display="none"><rect x="20" y="5" width="10" height="10"/></g>'
            '<rect x="35" y="5" width="10" height="10" fill="none" stroke="black"/>'
            '<g style="fill:none"><rect x="50" y="5" width="10" height="10"/>'
            '<rect x="50" y="30" width="10" height="10" style="fill:red"/></g>'
            '<g visibility="hidden"><rect x="65" y="5" width="10" height="10"/>'
            '<rect x="65" y="30" width="10" height="10" visibility="visible"/></g>'
            '<line x1="0" y1="25" x2="100" y2="25" stroke="black" stroke-width="5"/>'
            '<title>t</title><desc>d</desc><defs><rect x="80" y="5" width="10" height="10"/></defs>')
    w = world_of(tmp_path, svg(body))
    truth = box(50, 30, 60, 40).union(box(65, 30, 75, 40))
    assert_agrees(w, to_world(truth), margin=1e-6)


def test_nested_group_transforms(tmp_path):
    body = ('<g transform="translate(10,5)"><g transform="scale(2) skewY(10)">'
            '<g transform="matrix(1,0,0,1,2,3)"><rect x="0" y="0" width="10" height="5" '
            'transform="rotate(15)"/></g></g></g>')
    w = world_of(tmp_path, svg(body))
    g = affinity.rotate(box(0, 0, 10, 5), 15, origin=(0, 0))
    g = affinity.translate(g, 2, 3)
    g = affinity.skew(g, ys=10, origin=(0, 0))
    g = affinity.scale(g, 2, 2, origin=(0, 0))
    g = affinity.translate(g, 10, 5)
    assert_agrees(w, to_world(g), margin=1e-6)


def test_units_and_page_without_viewbox(tmp_path):
    # No viewBox: the page is width x height in px (user units); 1in = 96px, 1mm = 96/25.4 px.
    text = ('<svg xmlns="http://www.w3.org/2000/svg" width="2in" height="1in">'
            '<rect x="10mm" y="0.5cm" width="36pt" height="24px"/></svg>')
    w = world_of(tmp_path, text, scale=0.01)
    assert (w.bounds.xmax, w.bounds.ymax) == pytest.approx((1.92, 0.96))
    mm = 96 / 25.4
    truth = box(10 * mm, 5 * mm, 10 * mm + 48, 5 * mm + 24)
    assert_agrees(w, to_world(truth, vbh=96, scale=0.01), margin=1e-6)


def test_viewbox_offset_origin_and_no_flip(tmp_path):
    text = svg('<rect x="-40" y="20" width="30" height="10"/>', viewbox="-50 10 100 50")
    for flip in (True, False):
        w = world_of(tmp_path, text, flip=flip, origin_x=3.0, origin_y=-2.0)
        assert (w.bounds.xmin, w.bounds.xmax, w.bounds.ymin, w.bounds.ymax) == \
            pytest.approx((3.0, 13.0, -2.0, 3.0))
        moved = affinity.translate(box(-40, 20, -10, 30), 50, -10)       # viewBox corner at 0, 0
        assert_agrees(w, to_world(moved, flip=flip, origin=(3.0, -2.0)), margin=1e-6)


def test_curves_within_the_stated_tolerance(tmp_path):
    """A coarse tolerance: every vertex on the circle, every point of the outline within it."""
    w = world_of(tmp_path, svg('<circle cx="50" cy="25" r="20" transform="scale(1,1.01)"/>'),
                 tolerance=0.05)
    (poly,) = w.obstacles
    truth = to_world(affinity.scale(Point(50, 25).buffer(20, quad_segs=512), 1, 1.01, origin=(0, 0)))
    outline = ShapelyPolygon(poly.points)
    assert truth.boundary.hausdorff_distance(outline.boundary) <= 0.05 + 1e-6
    assert all(truth.boundary.distance(Point(p)) < 1e-3 for p in poly.points)
    assert len(poly.points) < 40           # and not needlessly fine


def test_example_parking_row(tmp_path):
    w = navfw.create("world", "svg", file=str(ROOT / "examples/svg/parking.svg"), scale=0.05)
    names = {s.name.split(" ")[0] for s in w.obstacles}
    assert {"car1", "car2", "car3", "car4", "car5", "van", "curb", "planter", "pillar-west",
            "bin"} <= names
    assert not any(n.startswith(("bay-lines", "aisle-centre", "hidden-note")) for n in names)
    assert w.collision((9.4, 7.0)) is None            # the empty bay
    assert w.collision((1.9, 7.0)) is not None        # inside car1
    assert w.collision((10.5, 0.75)) is None          # the planter's hole
    assert w.collision((9.15, 0.75)) is not None      # the planter's ring


# ------------------------------------------------------------------------ footprints

def test_footprint_from_svg(tmp_path):
    car = parse_footprint(f"svg:{ROOT / 'examples/svg/car.svg'}@0.01")
    assert isinstance(car, Polygon)
    v = np.array(car.vertices)
    assert v[:, 0].min() == pytest.approx(-0.9) and v[:, 0].max() == pytest.approx(3.3)
    assert v[:, 1].min() == pytest.approx(-0.9) and v[:, 1].max() == pytest.approx(0.9)
    assert parse_footprint(car.describe()) == car
    # Without a reference mark: the page's centre; y up in the robot frame.
    path = tmp_path / "tri.svg"
    path.write_text(svg('<polygon points="50,10 80,40 20,40"/>', viewbox="0 0 100 50"))
    tri = parse_footprint(f"svg:{path}@0.1")
    assert sorted(map(tuple, np.round(tri.vertices, 9))) == [(-3.0, -1.5), (0.0, 1.5), (3.0, -1.5)]
    path.write_text(svg('<circle cx="50" cy="25" r="7"/>'))
    assert parse_footprint(f"svg:{path}") == Disc(7.0)


def test_non_convex_svg_footprints_are_their_outline(tmp_path):
    path = tmp_path / "ell.svg"
    path.write_text(svg('<polygon points="10,10 40,10 40,40 30,40 30,20 10,20"/>', viewbox="0 0 50 50"))
    ell = parse_footprint(f"svg:{path}")
    assert isinstance(ell, NonConvexPolygon) and len(ell.pieces) == 2
    assert sorted(map(tuple, np.round(ell.vertices, 9))) == sorted(
        [(-15.0, 15.0), (15.0, 15.0), (15.0, -15.0), (5.0, -15.0), (5.0, 5.0), (-15.0, 5.0)])
    car = parse_footprint(f"svg:{ROOT / 'examples/svg/car-mirrors.svg'}@0.01")
    assert isinstance(car, NonConvexPolygon)
    v = np.array(car.vertices)
    assert v[:, 1].min() == pytest.approx(-1.08) and v[:, 1].max() == pytest.approx(1.08)
    def area(points) -> float:
        x, y = np.array(points).T
        return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))

    # the pieces tile the outline: the body (4.2 x 1.8 less the front chamfers) and two mirrors
    assert sum(area(p.vertices) for p in car.pieces) == pytest.approx(area(car.vertices))
    assert area(car.vertices) == pytest.approx(4.2 * 1.8 - 2 * 0.5 * 0.5 * 0.3 + 2 * 0.2 * 0.16)


@pytest.mark.parametrize("body, words", [
    ('<path d="M0,0 H50 V50 H0 Z M10,10 V40 H40 V10 Z"/>', "has a hole"),
    ('<rect width="5" height="5"/><rect x="10" width="5" height="5"/>', "one filled shape, found 2"),
    ('<rect width="0" height="5"/>', "found 0"),
    ('<rect width="5" height="5" id="reference"/>', "must be a circle or an ellipse"),
])
def test_bad_svg_footprints(tmp_path, body, words):
    path = tmp_path / "foot.svg"
    path.write_text(svg(body))
    with pytest.raises(BadInput, match=words):
        parse_footprint(f"svg:{path}")


@pytest.mark.slow
def test_svg_footprint_runs_on_an_svg_world():
    proc = run_cli("run", "--world", "svg", "--set", "world.file=examples/svg/parking.svg",
                   "--set", "world.scale=0.05", "--start", "2,3.2,0", "--goal", "16,3.2,0",
                   "--planner", "rrtconnect", "--set", "planner.space=se2",
                   "--set", "robot.footprint=svg:examples/svg/car.svg@0.005",
                   "--set", "planner.iterations=3000", "--seed", "1", "--no-save", cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert "solved" in proc.stdout


# ------------------------------------------------------------------------ bad and hostile files

LAUGHS = ('<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY a "aaaaaaaaaa">'
          + "".join(f'<!ENTITY {c} "{("&" + p + ";") * 10}">' for p, c in zip("abcdefgh", "bcdefghi"))
          + ']><svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><desc>&i;</desc>'
            '<rect width="1" height="1"/></svg>')

HOSTILE = [
    (LAUGHS, "internal DTD subset"),
    ('<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
     '<svg xmlns="http://www.w3.org/2000/svg"><desc>&x;</desc></svg>', "internal DTD subset"),
    ('<?xml version="1.0"?><!DOCTYPE svg SYSTEM "http://example.com/evil.dtd">'
     '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><desc>&x;</desc></svg>',
     "undefined entity"),
    (svg('<rect width="1e300" height="10"/>'), "coordinates beyond"),
    (svg('<rect width="10" height="10"/>', viewbox="0 0 1e12 10"), "coordinates beyond"),
    (svg('<text x="10" y="10">hello</text>'), "<text> is not supported: convert it to a path"),
    (svg('<use href="#a"/>'), "<use> is not supported"),
    (svg('<image href="x.png" width="10" height="10"/>'), "<image> is not supported"),
    (svg('<blink/>'), "<blink> is not supported"),
    (svg('<style>rect { fill: none }</style><rect width="10" height="10"/>'), "CSS style sheets"),
    (svg('<rect width="10" height="10" clip-path="url(#c)"/>'), "clip-path is not supported"),
    (svg('<rect width="10%" height="10"/>'), "unit '%' is not supported"),
    (svg('<rect width="10" height="-10"/>'), "must not be negative"),
    (svg('<path d="M10,10 L40,40 L40,10 L10,40 Z"/>'), "crosses or touches itself"),
    (svg('<path d="M10,10 H40 V40 H10 Z M30,20 H60 V30 H30 Z"/>'), "cross or touch"),
    (svg('<path d="M10,10 L20,x"/>'), "expected a number"),
    (svg('<path d="L10,10 20,20"/>'), "must start with a move"),
    (svg('<rect width="10" height="10" transform="rotate(1,2)"/>'), "rotate takes 1 or 3 numbers"),
    (svg('<rect width="10" height="10" transform="spin(3)"/>'), "cannot read"),
    (svg('<rect width="10" height="10" fill="none"/><line x1="0" y1="0" x2="5" y2="5"/>'),
     "no filled shape"),
    (svg('<rect x="95" width="10" height="10"/>'), "outside the page"),
    ('<svg xmlns="http://www.w3.org/2000/svg"><rect width="1" height="1"/></svg>', "page's size is unknown"),
    ('<html><rect/></html>', "not an SVG drawing"),
    ('<svg><rect', "not well-formed XML"),
    ("", "not well-formed XML"),
    ('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">' + "<g>" * 300 + "</g>" * 300
     + "</svg>", "nested more than"),
]


@pytest.mark.parametrize("text, words", HOSTILE)
def test_bad_or_hostile_svg_is_one_line(tmp_path, text, words):
    with pytest.raises(BadInput) as info:
        world_of(tmp_path, text)
    message = str(info.value)
    assert words in message and "\n" not in message and "drawing.svg" in message


def test_file_over_the_size_limit(tmp_path):
    text = svg('<rect width="10" height="10"/>' + "<!-- padding -->" * 100)
    with pytest.raises(BadInput, match="over the limit of 500"):
        world_of(tmp_path, text, max_bytes=500)


def test_cli_bad_svg_exit_2_one_line(tmp_path):
    path = tmp_path / "bomb.svg"
    path.write_text(LAUGHS)
    proc = run_cli("run", "--world", "svg", "--set", f"world.file={path}", "--start", "1,1",
                   "--goal", "2,2", "--planner", "rrt", "--no-save")
    assert proc.returncode == 2
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "internal DTD subset" in lines[0] and "Traceback" not in proc.stderr
    proc = run_cli("run", "--world", "svg", "--start", "1,1", "--goal", "2,2", "--planner", "rrt")
    assert proc.returncode == 2 and "world.file=PATH.svg" in proc.stderr
