"""ROS map_server and image worlds: every cell where map_server puts it, planning on them,
disc inflation, and one clear error for each kind of bad map file."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.errors import BadInput

W, H = 14, 10
RES = 0.25
ORIGIN = (-3.2, 1.5)


def write_pgm(path, rows):
    """A binary (P5) PGM, written by hand in the format map_server reads."""
    rows = np.asarray(rows, dtype=np.uint8)
    header = f"P5\n# navfw test\n{rows.shape[1]} {rows.shape[0]}\n255\n".encode()
    path.write_bytes(header + rows.tobytes())


def corridor_pixels(seed=3):
    """With negate: 1 dark pixels are free: dark background, a bright wall with a gap at the
    top, and a band of random mid-grey pixels for scale mode's intermediate values."""
    rng = np.random.default_rng(seed)
    px = np.full((H, W), 10, dtype=np.uint8)
    px[2:, 7] = 250                       # wall in column 7, open in image rows 0-1 (the top)
    px[6:9, 1:5] = rng.integers(0, 256, size=(3, 4))
    px[0, 0] = 120                        # mid grey: unknown in trinary mode
    return px


def expected_values(px, negate, occ_th, free_th, mode):
    """map_server's documented conversion, pixel by pixel; result row 0 = bottom of the map."""
    out = [[None] * W for _ in range(H)]
    for j in range(H):
        for i in range(W):
            avg = float(px[j][i])
            if negate:
                avg = 255 - avg
            if mode == "raw":
                v = int(avg)
                v = v - 256 if v > 127 else v
            else:
                occ = (255 - avg) / 255.0
                if occ > occ_th:
                    v = 100
                elif occ < free_th:
                    v = 0
                elif mode == "trinary":
                    v = -1
                else:
                    v = int(1 + 98 * ((occ - free_th) / (occ_th - free_th)))
            out[H - j - 1][i] = v
    return np.array(out)


def write_map(tmp_path, px, *, negate=1, mode="scale", yaw=0.0, occ=0.65, free=0.196, name="map"):
    write_pgm(tmp_path / f"{name}.pgm", px)
    text = (f"image: {name}.pgm\nresolution: {RES}\norigin: [{ORIGIN[0]}, {ORIGIN[1]}, {yaw}]\n"
            f"negate: {negate}\noccupied_thresh: {occ}\nfree_thresh: {free}\nmode: {mode}\n")
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


def cell_centre(i, j):
    """World centre of image pixel (column i, image row j from the top)."""
    return (ORIGIN[0] + (i + 0.5) * RES, ORIGIN[1] + (H - 1 - j + 0.5) * RES)


@pytest.mark.parametrize("mode,negate", [("scale", 1), ("trinary", 1), ("trinary", 0), ("raw", 0)])
def test_every_cell_is_where_map_server_puts_it(tmp_path, mode, negate):
    px = corridor_pixels()
    if not negate and mode != "raw":
        px = 255 - px
    world = navfw.create("world", "rosmap", yaml=str(write_map(tmp_path, px, negate=negate, mode=mode)))
    expected = expected_values(px, negate, 0.65, 0.196, mode)
    assert np.array_equal(world.map_values, expected)
    b = world.bounds
    assert (b.xmin, b.xmax, b.ymin, b.ymax) == pytest.approx(
        (ORIGIN[0], ORIGIN[0] + W * RES, ORIGIN[1], ORIGIN[1] + H * RES))
    lethal = 100
    for j in range(H):
        for i in range(W):
            v = expected[H - 1 - j][i]
            should_block = v >= lethal or v < 0 if mode != "trinary" else v != 0
            assert (world.collision(cell_centre(i, j)) is not None) == should_block, (i, j, v)
    if mode == "scale":
        assert ((expected > 0) & (expected < 100)).any(), "the test must exercise scale values"
    if mode == "trinary":
        assert world.collision(cell_centre(0, 0)).startswith("inside unknown space")


def test_unknown_cells_can_be_free(tmp_path):
    px = corridor_pixels()
    path = write_map(tmp_path, px, mode="trinary")
    assert navfw.create("world", "rosmap", yaml=str(path)).collision(cell_centre(0, 0)) is not None
    assert navfw.create("world", "rosmap", yaml=str(path), unknown="free").collision(cell_centre(0, 0)) is None


def test_lethal_and_scale_cost(tmp_path):
    px = corridor_pixels()
    path = write_map(tmp_path, px, mode="scale")
    expected = expected_values(px, 1, 0.65, 0.196, "scale")
    world = navfw.create("world", "rosmap", yaml=str(path), lethal=50, scale_cost=2.0)
    for j in range(H):
        for i in range(W):
            v = expected[H - 1 - j][i]
            point = cell_centre(i, j)
            assert (world.collision(point) is not None) == (v >= 50), (i, j, v)
            if 0 <= v < 50:
                assert world.terrain_cost(point) == pytest.approx(1 + 2.0 * v / 100)


def _start_goal():
    # Left of the wall near the bottom, right of it near the bottom: the path must use the gap.
    return cell_centre(6, H - 1), cell_centre(9, H - 1)


def _check_path(world, plan):
    assert plan.solved, plan.message
    path = plan.path
    assert max(path[:, 1]) > cell_centre(7, 2)[1], "the path must go round the wall's top end"
    for a, b in zip(path[:-1], path[1:]):
        assert world.motion_free(tuple(a), tuple(b))


def test_astar_plans_on_a_ros_map(tmp_path):
    world = navfw.create("world", "rosmap", yaml=str(write_map(tmp_path, corridor_pixels())))
    start, goal = _start_goal()
    _check_path(world, navfw.create("planner", "astar").plan(world, start, goal))


def test_rrtstar_plans_on_a_ros_map(tmp_path):
    world = navfw.create("world", "rosmap", yaml=str(write_map(tmp_path, corridor_pixels())))
    start, goal = _start_goal()
    _check_path(world, navfw.create("planner", "rrtstar").plan(world, start, goal, seed=1))


def test_inflation_is_a_disc_for_file_worlds(tmp_path):
    px = np.full((H, W), 255, dtype=np.uint8)
    px[4, 6] = 0
    px[7, 2] = 0
    from PIL import Image
    Image.fromarray(px).save(tmp_path / "plain.png")
    radius = 0.6
    world = navfw.create("world", "image", file=str(tmp_path / "plain.png"), resolution=RES,
                         origin_x=ORIGIN[0], origin_y=ORIGIN[1], inflation=radius)
    squares = [(ORIGIN[0] + i * RES, ORIGIN[1] + (H - 1 - j) * RES) for j, i in ((4, 6), (7, 2))]
    for j in range(H):
        for i in range(W):
            x, y = cell_centre(i, j)
            gap = min(math.hypot(max(x0 - x, 0, x - x0 - RES), max(y0 - y, 0, y - y0 - RES))
                      for x0, y0 in squares)
            blocked = px[j, i] == 0 or gap < radius
            assert (world.collision((x, y)) is not None) == blocked, (i, j, gap)
    # The driven path is checked against the uninflated map.
    near = cell_centre(6, 5)
    assert world.collision(near) is not None
    assert world.trajectory_collision(np.array([near, near])) is None


def test_image_world_threshold_negate_and_colour(tmp_path):
    from PIL import Image
    rgb = np.zeros((3, 4, 3), dtype=np.uint8)
    rgb[:] = (250, 250, 250)
    rgb[0, 0] = (20, 20, 20)       # dark: darkness 0.92
    rgb[2, 3] = (100, 110, 120)    # darkness 1 - 110/255 = 0.569
    Image.fromarray(rgb).save(tmp_path / "c.png")
    world = navfw.create("world", "image", file=str(tmp_path / "c.png"), resolution=1.0,
                         origin_x=10.0, origin_y=-5.0)
    assert world.bounds.as_tuple() == (10.0, 14.0, -5.0, -2.0)
    assert world.collision((10.5, -2.5)) is not None      # image row 0 col 0 = top-left
    assert world.collision((13.5, -4.5)) is not None      # image row 2 col 3 = bottom-right
    assert world.collision((13.5, -2.5)) is None
    high = navfw.create("world", "image", file=str(tmp_path / "c.png"), resolution=1.0,
                        origin_x=10.0, origin_y=-5.0, threshold=0.6)
    assert high.collision((13.5, -4.5)) is None and high.collision((10.5, -2.5)) is not None
    neg = navfw.create("world", "image", file=str(tmp_path / "c.png"), resolution=1.0,
                       origin_x=10.0, origin_y=-5.0, negate=True)
    assert neg.collision((10.5, -2.5)) is None and neg.collision((12.5, -3.5)) is not None


@pytest.mark.parametrize("yaml_text,field", [
    ("image: map.pgm\nresolution: [0.1\norigin: [0, 0, 0]\n", "malformed YAML"),
    ("image: nothere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "'image'"),
    ("image: map.pgm\nresolution: -0.1\norigin: [0, 0, 0]\n", "'resolution'"),
    ("image: map.pgm\nresolution: 0.1\norigin: [0, 0]\n", "'origin'"),
    ("image: map.pgm\norigin: [0, 0, 0]\n", "'resolution' is missing"),
    ("image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: fancy\n", "'mode'"),
    ("image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 2\n", "'negate'"),
    ("image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n", "free_thresh"),
    ("image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\n", "yaw"),
    ("- just\n- a list\n", "expected a mapping"),
])
def test_bad_map_files_give_one_clear_error(tmp_path, yaml_text, field):
    write_pgm(tmp_path / "map.pgm", corridor_pixels())
    path = tmp_path / "bad.yaml"
    path.write_text(yaml_text)
    with pytest.raises(BadInput) as info:
        navfw.create("world", "rosmap", yaml=str(path))
    message = str(info.value)
    assert "bad.yaml" in message and field in message and "\n" not in message


def test_not_an_image_and_ignore_yaw(tmp_path):
    (tmp_path / "map.pgm").write_text("hello")
    path = tmp_path / "m.yaml"
    path.write_text("image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\n")
    with pytest.raises(BadInput, match="not a readable image"):
        navfw.create("world", "rosmap", yaml=str(path), ignore_yaw=True)
    write_pgm(tmp_path / "map.pgm", corridor_pixels())
    world = navfw.create("world", "rosmap", yaml=str(path), ignore_yaw=True)
    assert world.bounds.xmin == 0.0


def test_cli_reports_a_bad_map_in_one_line(tmp_path, capsys):
    from navfw.cli import main
    (tmp_path / "m.yaml").write_text("image: gone.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n")
    code = main(["run", "--world", "rosmap", "--set", f"world.yaml={tmp_path / 'm.yaml'}",
                 "--start", "0.1,0.1", "--goal", "0.2,0.2", "--no-save"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "gone.pgm" in err


@pytest.mark.parametrize("mode", ["trinary", "scale"])
def test_rgba_images_follow_map_servers_alpha_rules(tmp_path, mode):
    """Trinary mode averages alpha in with the colour; scale mode leaves it out but makes
    fully transparent in-between pixels unknown (ROS 1 image_loader)."""
    from PIL import Image
    rng = np.random.default_rng(5)
    rgba = rng.integers(0, 256, size=(H, W, 4)).astype(np.uint8)
    rgba[::3, ::2, 3] = 0                        # some fully transparent pixels
    Image.fromarray(rgba, "RGBA").save(tmp_path / "c.png")
    (tmp_path / "c.yaml").write_text(f"image: c.png\nresolution: {RES}\norigin: [0, 0, 0]\n"
                                     f"negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: {mode}\n")
    world = navfw.create("world", "rosmap", yaml=str(tmp_path / "c.yaml"))
    for j in range(H):
        for i in range(W):
            r, g, b, a = (int(c) for c in rgba[j, i])
            avg = (r + g + b + a) / 4.0 if mode == "trinary" else (r + g + b) / 3.0
            occ = (255 - avg) / 255.0
            if occ > 0.65:
                v = 100
            elif occ < 0.196:
                v = 0
            elif mode == "trinary" or a == 0:
                v = -1
            else:
                v = int(1 + 98 * (occ - 0.196) / (0.65 - 0.196))
            assert world.map_values[H - 1 - j, i] == v, (i, j)
    if mode == "scale":
        assert (world.map_values == -1).any() and ((world.map_values > 0) & (world.map_values < 100)).any()
