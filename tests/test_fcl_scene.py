"""Scene files: the documented format loads; every malformed file is one clear BadInput."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import navfw
from navfw.errors import BadInput, ParameterError
from navfw.scene.scenefile import load_scene

ISSUE_EXAMPLE = """\
bounds = [0.0, 10.0, 0.0, 8.0]      # xmin, xmax, ymin, ymax
[[obstacle]]
shape = "circle"; center = [3.0, 4.0]; radius = 0.5
[[obstacle]]
shape = "box"; center = [6.0, 2.0]; size = [2.0, 0.2]; angle = 0.3   # radians
[[obstacle]]
shape = "polygon"; points = [[1, 1], [2, 1], [1.5, 2]]
"""


def write(tmp_path: Path, text: str, name: str = "scene.toml") -> str:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return str(path)


def test_the_issue_example_loads(tmp_path):
    scene = load_scene(write(tmp_path, ISSUE_EXAMPLE))
    assert [s.kind for s in scene.obstacles] == ["circle", "box", "polygon"]
    box = scene.obstacles[1]
    assert box.angle == 0.3 and box.size == (2.0, 0.2)
    world = navfw.create("world", "scene", file=write(tmp_path, ISSUE_EXAMPLE))
    assert world.collision((3.0, 4.0)) is not None and world.collision((5.0, 6.0)) is None
    assert world.bounds.as_tuple() == (0.0, 10.0, 0.0, 8.0)
    assert world.default_resolution == 0.1


def test_plain_toml_and_terrain(tmp_path):
    path = write(tmp_path, """
        bounds = [0, 4, 0, 4]
        resolution = 0.25
        [[obstacle]]
        shape = "circle"
        center = [1, 1]
        radius = 0.3
        name = "pillar"
        [[terrain]]
        shape = "box"
        center = [3, 3]
        size = [1, 1]
        cost = 5
        [[terrain]]
        shape = "polygon"
        points = [[2.5, 2.5], [3.0, 2.5], [3.0, 3.0]]
        cost = 7.5
    """)
    world = navfw.create("world", "scene", file=path)
    assert world.default_resolution == 0.25
    assert "pillar" in world.collision((1, 1))
    assert world.has_terrain
    assert world.terrain_cost((3.2, 3.2)) == 5.0
    assert world.terrain_cost((2.9, 2.6)) == 7.5          # overlapping regions: the highest cost
    assert world.terrain_cost((1.0, 3.0)) == 1.0
    grid = world.occupancy()
    assert grid.cost is not None and grid.cost.shape == grid.shape
    ix, iy = grid.cell_of(3.2, 3.2)
    assert grid.cost[iy, ix] == 5.0 and grid.cost[0, 0] == 1.0


MALFORMED = [
    ("bounds = [0, 1, 0\n", "malformed TOML"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'triangle'\n", "[[obstacle]] #1: unknown shape 'triangle'"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'circle'\ncenter = [1, 1]\nradius = 0.5\n"
     "[[obstacle]]\nshape = 'circle'\ncenter = [5, 5]\n", "[[obstacle]] #2 (circle): missing field 'radius'"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'box'\ncenter = [1, 'x']\nsize = [1, 1]\n",
     "[[obstacle]] #1 (box): field 'center' must be a number"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'circle'\ncenter = [1, 1]\nradius = '0.5'\n",
     "[[obstacle]] #1 (circle): field 'radius' must be a number"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'polygon'\npoints = [[0, 0], [2, 2], [2, 0], [0, 2]]\n",
     "[[obstacle]] #1 (polygon): field 'points': the outline crosses or touches itself"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'polygon'\npoints = [[1, 1], [2, 2], [3, 3]]\n",
     "[[obstacle]] #1 (polygon): field 'points': the outline has no area"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'polygon'\npoints = [[1, 1], [4, 1], [4, 4], [1, 4]]\n"
     "holes = [[[3, 2], [5, 2], [5, 3], [3, 3]]]\n",
     "[[obstacle]] #1 (polygon): field 'points/holes': two of its outlines"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'polygon'\npoints = [[1, 1], [4, 1], [4, 4], [1, 4]]\n"
     "holes = [[[6, 2], [7, 2], [7, 3]]]\n",
     "[[obstacle]] #1 (polygon): field 'points/holes': hole 1 is not inside the outline"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'polygon'\npoints = [[0, 0], [12, 0], [6, 1], [6, 5]]\n",
     "[[obstacle]] #1 (polygon): fields points/holes: the shape lies (partly) outside the bounds"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'circle'\ncenter = [9.8, 5]\nradius = 0.5\n",
     "[[obstacle]] #1 (circle): fields center/radius: the shape lies (partly) outside the bounds"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'box'\ncenter = [50, 5]\nsize = [1, 1]\n",
     "outside the bounds"),
    ("bounds = [0, 10, 0, 10]\n[[obstacle]]\nshape = 'circle'\ncentre = [1, 1]\nradius = 0.5\n",
     "unknown field 'centre'"),
    ("[[obstacle]]\nshape = 'circle'\ncenter = [1, 1]\nradius = 0.5\n", "missing field 'bounds'"),
    ("bounds = [0, 10, 10, 0]\n", "'bounds' is empty"),
    ("bounds = [0, 10, 0, 10]\n[[terrain]]\nshape = 'circle'\ncenter = [1, 1]\nradius = 0.5\ncost = 0.5\n",
     "[[terrain]] #1 (circle): field 'cost' must be >= 1"),
    ("bounds = [0, 10, 0, 10]\nobstacles = []\n", "unknown top-level key 'obstacles'"),
]


@pytest.mark.parametrize("text, words", MALFORMED)
def test_malformed_scene_is_one_clear_error(tmp_path, text, words):
    path = write(tmp_path, text, "bad.toml")
    with pytest.raises(BadInput) as info:
        navfw.create("world", "scene", file=path)
    message = str(info.value)
    assert path in message and words in message and "\n" not in message


def test_missing_file_and_missing_parameter(tmp_path):
    with pytest.raises(BadInput, match="does not exist"):
        navfw.create("world", "scene", file=str(tmp_path / "nope.toml"))
    with pytest.raises(ParameterError, match="world.file"):
        navfw.create("world", "scene")


def test_cli_reports_a_bad_scene_in_one_line_with_exit_2(tmp_path):
    path = write(tmp_path, MALFORMED[2][0], "bad.toml")
    proc = subprocess.run([sys.executable, "-m", "navfw.cli", "run", "--world", "scene",
                           "--set", f"world.file={path}", "--start", "1,1", "--goal", "2,2",
                           "--no-save"], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    lines = [l for l in (proc.stdout + proc.stderr).splitlines() if l.strip()]
    assert len(lines) == 1 and "[[obstacle]] #2 (circle): missing field 'radius'" in lines[0]


def test_listing_plugins_does_not_import_fcl():
    code = ("import sys, navfw.registry as r; r.describe_all(); "
            "import navfw.worlds.hw0_fcl, navfw.worlds.scene_world; "
            "assert 'fcl' not in sys.modules, 'fcl imported'; print('ok')")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.stdout.strip() == "ok", proc.stderr


def test_plot_draws_true_shapes_and_grown_outline(tmp_path):
    from navfw.viz.plotting import grown_outline, plot_run
    from navfw.scene.shapes import convex_polygon

    poly = convex_polygon([[0, 0], [2, 0], [2.5, 1.5], [0.5, 2]])
    outline = grown_outline(poly.points, 0.3)
    assert np.allclose(poly.signed_distance(outline), 0.3, atol=1e-9)
    world = navfw.create("world", "scene", file=write(tmp_path, ISSUE_EXAMPLE), clearance=0.1)
    drawing = world.drawing()
    assert [s["shape"] for s in drawing.shapes] == ["circle", "polygon", "polygon"]
    assert all(s["clearance"] == 0.1 for s in drawing.shapes)
    plan = navfw.create("planner", "astar").plan(world, (0.5, 0.5), (9.5, 7.5), radius=0.1)
    assert plan.solved
    plot_run(drawing, plan, (0.5, 0.5), (9.5, 7.5), footprint=0.1, out=tmp_path / "p.png")
    assert (tmp_path / "p.png").stat().st_size > 10_000


def test_non_convex_polygon_with_hole_agrees_with_shapely(tmp_path):
    """A non-convex polygon with a hole: the world's point and disc queries against its convex
    pieces agree with shapely's polygon; the drawing holds the outline, not the pieces."""
    import shapely
    from shapely.geometry import Polygon as ShapelyPolygon

    outer = [[1, 1], [9, 1], [9, 7], [6, 7], [6, 3], [4, 3], [4, 7], [1, 7]]
    hole = [[2, 4], [3, 4], [3, 6], [2, 6]]
    path = write(tmp_path, f"bounds = [0, 10, 0, 8]\n[[obstacle]]\nshape = 'polygon'\n"
                           f"points = {outer}\nholes = [{hole}]\nname = 'U'\n", "u.toml")
    world = navfw.create("world", "scene", file=path)
    truth = ShapelyPolygon(outer, [hole])
    assert len(world.obstacles) > 1 and {s.name for s in world.obstacles} == {"U (obstacle 1, polygon)"}
    (drawn,) = world.drawing().shapes
    assert drawn["shape"] == "outline" and len(drawn["rings"]) == 2
    rng = np.random.default_rng(5)
    pts = rng.uniform((0, 0), (10, 8), (1500, 2))
    for radius in (0.0, 0.3):
        expected = shapely.distance(truth, shapely.points(pts)) < radius if radius else \
            shapely.contains_xy(truth, pts[:, 0], pts[:, 1])
        edge = np.abs(shapely.distance(truth.boundary, shapely.points(pts)) - radius) < 1e-9
        got = np.array([world.collision((x, y), radius) is not None for x, y in pts])
        assert np.array_equal(got[~edge], expected[~edge])


def test_scene_inflation_is_the_default_planning_margin(tmp_path):
    path = write(tmp_path, "bounds = [0, 10, 0, 8]\ninflation = 0.25\n[[obstacle]]\n"
                           "shape = 'circle'\ncenter = [3.0, 4.0]\nradius = 0.5\n", "i.toml")
    world = navfw.create("world", "scene", file=path)
    assert world.collision((3.7, 4.0)) is not None            # within 0.25 of the disc
    assert world.trajectory_collision(np.array([[3.7, 4.0]])) is None   # the drive: true shape
    assert navfw.create("world", "scene", file=path, clearance=0.0).collision((3.7, 4.0)) is None
    assert navfw.create("world", "scene", file=path, inflation=0.0).collision((3.7, 4.0)) is None
    bad = write(tmp_path, "bounds = [0, 10, 0, 8]\ninflation = -1\n", "bad.toml")
    with pytest.raises(BadInput, match="field 'inflation' must be in"):
        navfw.create("world", "scene", file=bad)


def test_scene_arrival_threshold_is_the_default_reach_distance(tmp_path):
    path = write(tmp_path, "bounds = [0, 10, 0, 8]\narrival_threshold = 0.05\n")
    assert navfw.create("world", "scene", file=path).arrival_threshold == 0.05
    assert navfw.create("world", "scene", file=path, arrival_threshold=0.01).arrival_threshold == 0.01
    plain = write(tmp_path, "bounds = [0, 10, 0, 8]\n", "plain.toml")
    assert navfw.create("world", "scene", file=plain).arrival_threshold == 0.005
    root = Path(__file__).resolve().parents[1]
    door = navfw.create("world", "scene", file=str(root / "examples/scenes/door.toml"))
    assert door.arrival_threshold == 0.05              # what the example's noisy drives need
    bad = write(tmp_path, "bounds = [0, 10, 0, 8]\narrival_threshold = 0\n", "bad.toml")
    with pytest.raises(BadInput, match="field 'arrival_threshold' must be in"):
        navfw.create("world", "scene", file=bad)
