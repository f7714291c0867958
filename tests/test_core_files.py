"""Every command that reads a user's file reports a missing file, a directory, binary content
or malformed TOML as one line with exit 2."""

from __future__ import annotations

import pytest

from tests.cli_helpers import navfw


def _cases(tmp_path):
    (tmp_path / "dir").mkdir()
    (tmp_path / "binary.toml").write_bytes(b"\xff\xfe\x00bad")
    (tmp_path / "broken.toml").write_text("world = [unclosed\n")
    return {
        "missing": (str(tmp_path / "nope.toml"), "does not exist"),
        "directory": (str(tmp_path / "dir"), "is a directory"),
        "binary": (str(tmp_path / "binary.toml"), "not UTF-8"),
        "malformed": (str(tmp_path / "broken.toml"), "malformed TOML"),
    }


@pytest.mark.parametrize("kind", ["missing", "directory", "binary", "malformed"])
@pytest.mark.parametrize("command", [
    lambda f: ["run", f, "--no-save"],
    lambda f: ["bench", f, "--out", "out"],
    lambda f: ["run", "--world", "scene", "--set", f"world.file={f}", "--start", "1,1", "--goal", "2,2", "--no-save"],
])
def test_bad_files_are_one_line_exit_2(tmp_path, kind, command):
    path, needle = _cases(tmp_path)[kind]
    proc = navfw(*command(path), cwd=tmp_path)
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    assert needle in proc.stderr and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("kind", ["missing", "directory", "binary"])
def test_bad_map_and_result_files(tmp_path, kind):
    path, needle = _cases(tmp_path)[kind]
    for args in (["run", "--world", "movingai", "--set", f"world.file={path}", "--start", "1,1", "--goal", "2,2", "--no-save"],
                 ["plot", path], ["run", "--replay", path]):
        proc = navfw(*args, cwd=tmp_path)
        assert proc.returncode == 2, (args, proc.stdout, proc.stderr)
        assert needle in proc.stderr and "Traceback" not in proc.stderr, (args, proc.stderr)


@pytest.mark.parametrize("height, width", [(0, 4), (1, -2), (1, 0)])
def test_a_movingai_header_with_an_empty_or_negative_size_is_bad_input(height, width):
    from navfw.errors import BadInput
    from navfw.worlds.movingai import parse_map

    with pytest.raises(BadInput, match="height and width"):
        parse_map(f"type octile\nheight {height}\nwidth {width}\nmap\n....\n", "m.map")
