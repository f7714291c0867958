"""`navfw new` writes a distribution whose plugin passes the conformance kit as generated:
fast checks import it from the folder; a slow one installs it and runs it as a user would."""

from __future__ import annotations

import importlib
import os
import subprocess
import sys

import pytest

from navfw.commands.new import class_name, files_package
from navfw.testing import check_plugin
from tests.cli_helpers import navfw

KINDS = ("planner", "robot", "controller", "estimator", "world", "metric", "smoother")


def generate(tmp_path, kind: str, name: str):
    target = tmp_path / f"navfw-{name}"
    proc = navfw("new", kind, name, "--dir", str(target))
    assert proc.returncode == 0, proc.stderr
    return target


#: Scaffolds whose check takes over 2.4 s on 2 cores: checked in the slow run.
SLOW_KINDS = {"world", "metric", "smoother"}


@pytest.mark.parametrize("kind", [pytest.param(k, marks=pytest.mark.slow) if k in SLOW_KINDS else k
                                  for k in KINDS])
def test_generated_plugin_passes_check_plugin(kind, tmp_path, monkeypatch):
    name = f"demo-{kind}"
    target = generate(tmp_path, kind, name)
    package = files_package(name)
    assert sorted(p.relative_to(target).as_posix() for p in target.rglob("*") if p.is_file()) == sorted(
        ["README.md", "pyproject.toml", f"{package}/__init__.py", f"{package}/{kind}.py",
         "tests/test_conformance.py"])
    text = (target / "pyproject.toml").read_text()
    assert f'[project.entry-points."navfw.{kind}s"]\n{name} = "{package}.{kind}:{class_name(kind, name)}"' in text
    monkeypatch.syspath_prepend(str(target))
    module = importlib.import_module(f"{package}.{kind}")
    cls = getattr(module, class_name(kind, name))
    report = check_plugin(cls)
    assert len(cls.param_specs()) >= 1 and report.ok
    ran = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(target)],
                         capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert ran.returncode == 0 and "1 passed, 1 skipped" in ran.stdout, ran.stdout + ran.stderr


def test_generated_planner_plans_for_the_footprint_and_draws_what_it_expands(tmp_path, monkeypatch):
    import numpy as np

    import navfw
    from navfw.footprint import Polygon

    target = generate(tmp_path, "planner", "demo-draw")
    package = files_package("demo-draw")
    source = (target / package / "planner.py").read_text()
    assert "problem.radius" not in source and "occupancy(None, problem.footprint)" in source
    monkeypatch.syspath_prepend(str(target))
    cls = getattr(importlib.import_module(f"{package}.planner"), class_name("planner", "demo-draw"))
    world = navfw.create("world", "hw0")
    plan = cls().plan(world, (2.45, -3.55), (0.95, -1.55), footprint=Polygon.box(0.3, 0.2))
    assert plan.solved and plan.stats.expanded > 0
    drawn = plan.drawing.expanded
    assert drawn.shape == (plan.stats.expanded, 2)
    grid = world.occupancy(None, Polygon.box(0.3, 0.2))
    cells = grid.cells_of(drawn)
    assert not grid.blocked[cells[:, 1], cells[:, 0]].any()       # expanded cells are free cells
    assert np.allclose(grid.centers(cells), drawn)                # drawn at their centres
    start_cell = grid.clamped_cell_of(2.45, -3.55)
    assert tuple(cells[0]) == start_cell                          # in expansion order


@pytest.mark.parametrize("args, needle", [
    (("new", "planet", "demo"), "unknown plugin kind 'planet'"),
    (("new", "planner", "Demo_1"), "lower-case letters"),
    (("new", "planner", "astar"), "already installed"),
])
def test_bad_kind_or_name_is_one_line_and_writes_nothing(args, needle, tmp_path):
    proc = navfw(*args, "--dir", str(tmp_path / "out"))
    assert proc.returncode == 2 and needle in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and not (tmp_path / "out").exists()


def test_an_existing_non_empty_dir_is_refused_untouched(tmp_path):
    target = tmp_path / "busy"
    target.mkdir()
    (target / "keep.txt").write_text("mine")
    proc = navfw("new", "planner", "demo", "--dir", str(target))
    assert proc.returncode == 2 and "not empty" in proc.stderr
    assert [p.name for p in target.iterdir()] == ["keep.txt"]
    empty = tmp_path / "empty"
    empty.mkdir()
    assert navfw("new", "planner", "demo", "--dir", str(empty)).returncode == 0


@pytest.mark.slow
def test_install_check_run_and_pytest_as_generated(tmp_path):
    """pip install (into a target folder, no network) -> navfw check -> navfw run -> pytest."""
    target = generate(tmp_path, "planner", "demo")
    site = tmp_path / "site"
    pip = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation",
                          "--no-index", "--target", str(site), str(target)],
                         capture_output=True, text=True, timeout=300)
    assert pip.returncode == 0, pip.stderr
    env = {"PYTHONPATH": os.pathsep.join([str(site), os.environ.get("PYTHONPATH", "")])}
    check = navfw("check", "planner", "demo", env=env)
    assert check.returncode == 0 and check.stdout.splitlines()[-1].endswith("checks passed"), check.stdout
    run = navfw("run", "--planner", "demo", "--no-save", env=env, cwd=tmp_path)
    assert run.returncode == 0 and "status        planned" in run.stdout, run.stdout + run.stderr
    tests = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(target)],
                           capture_output=True, text=True, timeout=300, cwd=tmp_path,
                           env={**os.environ, **env})
    assert tests.returncode == 0 and "2 passed" in tests.stdout, tests.stdout + tests.stderr
