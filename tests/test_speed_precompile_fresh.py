"""`python -m navfw.precompile --fresh` deletes navfw's cached kernels (numba does not notice an
edited callee in another file), and nothing else in the cache folder."""

from __future__ import annotations

from pathlib import Path

from navfw import precompile
from navfw.grid import jit


def test_fresh_deletes_the_cached_kernels_only(tmp_path: Path, monkeypatch) -> None:
    folder = tmp_path / "navfw" / "numba" / "work_navfw_scene"
    folder.mkdir(parents=True)
    kernels = [folder / "shape_kernel.polygon_hit-315.py311.nbi",
               folder / "shape_kernel.polygon_hit-315.py311.1.nbc"]
    keep = folder / "notes.txt"
    for f in [*kernels, keep]:
        f.write_text("x")
    monkeypatch.setattr(jit, "import_numba", lambda: None)
    monkeypatch.setattr(jit, "cache_dir", lambda: tmp_path / "navfw" / "numba")
    assert precompile.cached_kernel_files() == sorted(kernels)
    assert precompile.forget_kernels(quiet=True) == 2
    assert not any(f.exists() for f in kernels) and keep.exists()
    assert precompile.forget_kernels(quiet=True) == 0


def test_fresh_is_offered_on_the_command_line(capsys) -> None:
    try:
        precompile.main(["--help"])
    except SystemExit:
        pass
    assert "--fresh" in capsys.readouterr().out
