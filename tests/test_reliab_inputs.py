"""Hostile and huge inputs: sizes checked before allocating, non-regular files refused,
and the messages of malformed maps and shapes say what is wrong."""

from __future__ import annotations

import os

import pytest

from navfw.cli import main


def _run_world(capsys, *sets, start="0.5,0.5", goal="1.5,0.5", world="movingai"):
    args = ["run", "--world", world, "--start", start, "--goal", goal, "--no-save"]
    for s in sets:
        args += ["--set", s]
    code = main(args)
    return code, capsys.readouterr().err.strip()


def test_a_movingai_header_larger_than_the_file_is_refused_before_allocating(tmp_path, capsys):
    bomb = tmp_path / "bomb.map"
    bomb.write_text("type octile\nheight 100000\nwidth 100000\nmap\n" + ("." * 1000 + "\n") * 200)
    code, err = _run_world(capsys, f"world.file={bomb}")
    assert code == 2 and err.count("\n") == 0
    assert "100000 x 100000" in err and "bytes" in err and str(bomb) in err


def test_the_cell_limit_is_named_and_a_parameter_raises_it(tmp_path, capsys):
    rows = 60
    path = tmp_path / "wide.map"
    path.write_text(f"type octile\nheight {rows}\nwidth 100\nmap\n" + ("." * 100 + "\n") * rows)
    code, err = _run_world(capsys, f"world.file={path}", "world.max_cells=5000")
    assert code == 2 and "6,000 cells" in err and "world.max_cells" in err
    code, err = _run_world(capsys, f"world.file={path}", "world.max_cells=6000")
    assert code == 0, err


def test_non_regular_files_are_refused(tmp_path, capsys):
    if os.path.exists("/dev/zero"):
        code, err = _run_world(capsys, "world.file=/dev/zero")
        assert code == 2 and "not a regular file" in err
    fifo = tmp_path / "scene.toml"
    os.mkfifo(fifo)
    code, err = _run_world(capsys, f"world.file={fifo}", world="scene")
    assert code == 2 and "not a regular file" in err


def test_a_decompression_bomb_image_is_one_line(tmp_path, capsys):
    from PIL import Image

    path = tmp_path / "huge.png"
    Image.new("1", (12000, 10000)).save(path)       # 120 M pixels, a few KB on disk
    code, err = _run_world(capsys, f"world.file={path}", world="image")
    assert code == 2 and err.count("\n") == 0
    assert "120,000,000 cells" in err and "internal error" not in err


def test_a_scene_implying_a_huge_grid_names_the_scene_and_the_limit(tmp_path, capsys):
    scene = tmp_path / "big.toml"
    scene.write_text('bounds = [0, 100000, 0, 100000]\nresolution = 0.01\n'
                     '[[obstacle]]\nshape = "circle"\ncenter = [5, 5]\nradius = 1\n')
    code, err = _run_world(capsys, f"world.file={scene}", world="scene", start="1,1", goal="2,2")
    assert code == 2 and str(scene) in err and "resolution 0.01" in err and "max_cells" in err


def test_a_short_movingai_line_is_named_without_padding_characters(tmp_path, capsys):
    path = tmp_path / "short.map"
    path.write_text("type octile\nheight 2\nwidth 3\nmap\n...\n..\n")
    code, err = _run_world(capsys, f"world.file={path}")
    assert code == 2 and "line 6" in err and "fewer than the header's width 3" in err
    assert "?" not in err and "np.str_" not in err


def test_a_bow_tie_polygon_is_called_self_crossing():
    from navfw.scene.shapes import convex_polygon as polygon

    with pytest.raises(ValueError, match="crosses itself"):
        polygon([(0, 0), (1, 1), (1, 0), (0, 1)])
    with pytest.raises(ValueError, match="all points on a line"):
        polygon([(0, 0), (1, 1), (2, 2)])


def test_a_ros_map_whose_image_is_a_directory_says_so(tmp_path, capsys):
    (tmp_path / "img.pgm").mkdir()
    yaml = tmp_path / "map.yaml"
    yaml.write_text("image: img.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    code, err = _run_world(capsys, f"world.yaml={yaml}", world="rosmap")
    assert code == 2 and "is a directory" in err and "does not exist" not in err


@pytest.mark.parametrize("args", [
    ("--set", "planner.resolution=0.0001"),
    ("--world", "hw0-fcl", "--set", "planner.resolution=0.0001"),
    ("--planner", "hybrid-astar", "--robot", "bicycle", "--set", "planner.resolution=0.0005"),
    ("--planner", "theta-star", "--world", "scene", "--set", "world.file=examples/scenes/door.toml",
     "--start", "1,1", "--goal", "9,7", "--set", "planner.resolution=0.0002"),
])
def test_a_grid_at_a_tiny_planner_resolution_is_refused_before_allocating(args, capsys, monkeypatch):
    monkeypatch.chdir(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    assert main(["run", "--no-save", *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "more than the limit of 50,000,000 cells" in err
    assert "planner.resolution" in err and "--set world.max_cells=N" in err


def test_max_cells_raises_the_resolution_limit_and_a_world_without_it_says_so():
    import navfw
    from navfw.errors import BadInput
    from navfw.grid.limits import check_resolution

    hw0 = navfw.create("world", "hw0", max_cells=400_000_000)
    check_resolution(hw0, 0.0005)                         # 336 M cells: within the raised limit

    class Square(navfw.World):
        """A bare 10 m square (the default rasterising occupancy)."""

        @property
        def bounds(self):
            from navfw.grid import Bounds
            return Bounds(0.0, 10.0, 0.0, 10.0)

        def collision(self, pose, footprint=None):
            return None if self.bounds.contains(pose[0], pose[1]) else "outside"

    with pytest.raises(BadInput, match="declares no max_cells parameter"):
        Square().occupancy(0.001)                          # 100 M cells, refused before rasterising
