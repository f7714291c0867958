"""navfw installs under its own namespace: another distribution's top-level `planners` package
(or `worlds`, ...) can neither shadow nor overwrite navfw's plugins."""

from __future__ import annotations

import os
import subprocess
import sys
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


@pytest.mark.slow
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


def test_the_wheel_puts_only_navfw_at_the_top_of_site_packages(navfw_wheel: Path,
                                                                tmp_path: Path) -> None:
    names = [str(p.relative_to(navfw_wheel)) for p in navfw_wheel.rglob("*") if p.is_file()]
    top = {n.split("/")[0] for n in names
           if not n.split("/")[0].endswith((".dist-info", ".data")) and n != "wheel-name"}
    assert top == {"navfw"}
    for folder in PLUGIN_FOLDERS:
        assert f"navfw/{folder}/__init__.py" in names
    assert "navfw/maps/data/mrclam_ds1_landmarks.csv" in names
    assert {"navfw/scenes/parking.toml", "navfw/scenes/uturn.toml"} <= set(names)
    wheel = navfw_wheel.parent / (navfw_wheel / "wheel-name").read_text()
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


# ------------------------------------------------------------------------------- one tree

def test_a_checkout_and_its_wheel_hold_exactly_the_same_modules(navfw_wheel: Path) -> None:
    from navfw.layers import module_files

    checkout, wheel = set(module_files(ROOT)), set(module_files(navfw_wheel))
    assert checkout - wheel == set(), "modules the wheel lacks (add their package to pyproject.toml)"
    assert wheel - checkout == set()


def test_the_checkout_imports_the_same_modules_as_the_wheel() -> None:
    """The editable install maps navfw and the plugin packages to the checkout's folders, and
    nothing else: no navfw.__path__ extension makes the repository's other folders importable."""
    import importlib.util

    import navfw
    from navfw.layers import module_files

    assert list(navfw.__path__) == [str(ROOT / "navfw")]
    for name, (path, _package) in module_files(ROOT).items():
        if name.startswith("navfw.planners.") or name == "navfw.layers":
            spec = importlib.util.find_spec(name)
            assert spec is not None and Path(spec.origin) == path, name


@pytest.mark.parametrize("where", ["checkout", "wheel"])
@pytest.mark.parametrize("name", ["navfw.tests", "navfw.benchmarks", "navfw.docs", "navfw.examples"])
def test_the_repository_s_other_folders_are_not_navfw_modules(name: str, where: str,
                                                              request, tmp_path: Path) -> None:
    env = None
    cwd = ROOT
    if where == "wheel":
        env = {"PYTHONPATH": str(request.getfixturevalue("navfw_wheel")), "PATH": "/usr/bin:/bin"}
        cwd = tmp_path
    done = subprocess.run([sys.executable, "-c", f"import navfw, {name}"], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode != 0
    assert f"No module named '{name}'" in done.stderr


def test_the_wheel_s_modules_keep_the_layers(navfw_wheel: Path) -> None:
    from navfw.layers import problems

    assert problems(navfw_wheel) == []


def test_tests_from_a_checkout_without_the_editable_install_stop_with_what_to_do(tmp_path: Path) -> None:
    """A plain `pip install .` leaves the checkout's navfw/ (first on sys.path) without plugin
    packages: pytest stops at once and says to install editable."""
    import shutil
    import sysconfig

    shutil.copytree(ROOT / "navfw", tmp_path / "navfw", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(ROOT / "tests", tmp_path / "tests", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path)
    # -S: no site processing, so the editable install's finder (a .pth file) is not loaded;
    # site-packages on PYTHONPATH still provides numpy and pytest.
    site = sysconfig.get_paths()["purelib"]
    done = subprocess.run([sys.executable, "-S", "-m", "pytest", "-q", "tests/test_core_rooms.py"],
                          cwd=tmp_path, env={"PYTHONPATH": site, "PATH": "/usr/bin:/bin"},
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 4, done.stdout + done.stderr
    assert 'pip install -e ".[test]"' in done.stdout + done.stderr
