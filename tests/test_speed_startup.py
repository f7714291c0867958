"""Start-up stays light (no heavy imports for --help / list) and the JIT cache works read-only."""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest

import navfw

HEAVY = ("numpy", "numba", "llvmlite", "ompl", "fcl", "matplotlib", "scipy")


def imported_after(argv: list[str]) -> set[str]:
    """Top-level modules imported by running `navfw ARGV` in a fresh interpreter."""
    code = ("import sys, io, contextlib\n"
            "from navfw.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    try:\n"
            f"        main({argv!r})\n"
            "    except SystemExit:\n"
            "        pass\n"
            "print(sorted({m.split('.')[0] for m in sys.modules}))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return set(json.loads(out.stdout.strip().splitlines()[-1].replace("'", '"')))


def test_help_imports_no_numpy_numba_ompl_fcl_matplotlib() -> None:
    loaded = imported_after(["--help"])
    assert not loaded & set(HEAVY), loaded & set(HEAVY)


def test_list_imports_no_plugin_heavyweights() -> None:
    loaded = imported_after(["list"])
    assert not loaded & {"numba", "llvmlite", "ompl", "fcl", "matplotlib"}, loaded


def _copy_package(dest: Path) -> Path:
    """A copy of the navfw package (sources only, no compiled cache) under `dest`."""
    src = Path(navfw.__file__).parent
    target = dest / "navfw"
    shutil.copytree(src, target, ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    return target


def _make_read_only(root: Path) -> None:
    for path in [root, *root.rglob("*")]:
        mode = path.stat().st_mode
        path.chmod(mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))


SEARCH = """
import json, numpy as np
import navfw, navfw.grid.jit as jit
if {force_read_only}:
    jit._in_tree_writable = lambda: False   # root ignores file modes; simulate a read-only mount
from navfw.grid import search as gridsearch
r = gridsearch.astar(np.zeros((20, 30), bool), (0, 0), (29, 19))
from navfw.grid import astar_kernel as k
print(json.dumps({{"file": navfw.__file__, "cost": r.cost, "cache": str(jit.cache_dir()),
                  "hits": sum(k.search.stats.cache_hits.values())}}))
"""


@pytest.mark.slow
def test_compiled_cache_works_from_a_read_only_install(tmp_path: Path) -> None:
    pkg = _copy_package(tmp_path / "site")
    _make_read_only(pkg)
    cache_home = tmp_path / "cache"
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(PYTHONPATH=str(tmp_path / "site"), XDG_CACHE_HOME=str(cache_home),
               NAVFW_PURE_PYTHON="0")
    code = SEARCH.format(force_read_only=os.geteuid() == 0)
    try:
        runs = [json.loads(subprocess.run([sys.executable, "-c", code], env=env, cwd=tmp_path,
                                          capture_output=True, text=True, check=True).stdout)
                for _ in range(2)]
        assert Path(runs[0]["file"]).is_relative_to(pkg)
        assert runs[0]["cost"] == runs[1]["cost"] == 29.0
        assert Path(runs[0]["cache"]) == cache_home / "navfw" / "numba"
        assert list((cache_home / "navfw" / "numba").rglob("*.nbi")), "nothing was cached"
        assert not list(pkg.rglob("*.nbi")), "wrote into the read-only package"
        assert runs[0]["hits"] == 0 and runs[1]["hits"] == 1, runs   # compiled once, then loaded
    finally:
        for path in [pkg, *pkg.rglob("*")]:
            path.chmod(path.stat().st_mode | stat.S_IWUSR)
