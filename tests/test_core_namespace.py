"""navfw installs under its own namespace: another distribution's top-level `planners` package
(or `worlds`, ...) can neither shadow nor overwrite navfw's plugins."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from tests.cli_helpers import ROOT, navfw

PLUGIN_FOLDERS = ("planners", "worlds", "robots", "controllers", "estimators")


def _impostor(site: Path) -> Path:
    """A throw-away distribution with top-level planners/worlds/... packages that break on import."""
    for name in PLUGIN_FOLDERS:
        pkg = site / name
        pkg.mkdir(parents=True)
        (pkg / "__init__.py").write_text(f"raise ImportError('impostor {name} imported')\n")
        (pkg / "astar.py").write_text("raise ImportError('impostor astar imported')\n")
    dist = site / "impostor-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: impostor\nVersion: 1.0\n")
    (dist / "top_level.txt").write_text("\n".join(PLUGIN_FOLDERS) + "\n")
    return site


def test_a_top_level_planners_distribution_beside_navfw_changes_nothing(tmp_path: Path) -> None:
    site = _impostor(tmp_path / "site")
    out = tmp_path / "out"
    # Run from outside the checkout so only installed packages (and the impostor) are importable.
    done = navfw("run", "--planner", "astar", "--controller", "p", "--world", "hw0", "--out",
                 str(out), cwd=tmp_path, env={"PYTHONPATH": str(site)})
    assert done.returncode == 0, done.stderr
    assert "impostor" not in done.stdout + done.stderr
    listed = navfw("list", cwd=tmp_path, env={"PYTHONPATH": str(site)})
    assert listed.returncode == 0 and "BROKEN" not in listed.stdout, listed.stdout
    check = subprocess.run([sys.executable, "-c", "import planners"], cwd=tmp_path,
                           env={"PYTHONPATH": str(site)}, capture_output=True, text=True)
    assert "impostor planners imported" in check.stderr   # the impostor is really on the path


def test_the_wheel_puts_only_navfw_at_the_top_of_site_packages(tmp_path: Path) -> None:
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                           "-q", "-w", str(tmp_path), str(ROOT)], capture_output=True, text=True,
                          timeout=300)
    if done.returncode != 0 and "No module named" in done.stderr:
        pytest.skip(f"cannot build a wheel here: {done.stderr.strip().splitlines()[-1]}")
    assert done.returncode == 0, done.stderr
    (wheel,) = tmp_path.glob("navfw-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    top = {n.split("/")[0] for n in names if not n.split("/")[0].endswith((".dist-info", ".data"))}
    assert top == {"navfw"}
    for folder in PLUGIN_FOLDERS:
        assert f"navfw/{folder}/__init__.py" in names
    assert "navfw/maps/data/mrclam_ds1_landmarks.csv" in names
    assert {"navfw/scenes/parking.toml", "navfw/scenes/uturn.toml"} <= set(names)
    _compare_kinematic_finds_its_scenes_in(wheel, tmp_path)


def _compare_kinematic_finds_its_scenes_in(wheel: Path, tmp_path: Path) -> None:
    """Installed from the wheel (not editable, no checkout on the path), `navfw compare
    --kinematic`'s default problem set finds the example scenes it ships."""
    import sysconfig

    site = tmp_path / "site"
    done = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target",
                           str(site), str(wheel)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    code = ("import navfw; from navfw.bench.kinematic_problems import scene_worlds\n"
            "print(navfw.__file__)\n"
            "for w in scene_worlds(): print(w['params']['file'])\n")
    # -S: no .pth files, so the editable install's finder cannot bring the checkout back.
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), sysconfig.get_paths()["purelib"]])}
    ran = subprocess.run([sys.executable, "-S", "-c", code], capture_output=True, text=True,
                         cwd=tmp_path, env=env, timeout=120)
    assert ran.returncode == 0, ran.stderr
    lines = ran.stdout.split()
    assert all(line.startswith(str(site)) for line in lines), lines
    assert [Path(line).name for line in lines[1:]] == ["parking.toml", "uturn.toml"]
