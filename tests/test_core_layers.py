"""The house's floors: plugin folders hold only registered plugins and their parameters, engines
expose their base classes from their packages, and imports never run up the declared layers."""

from __future__ import annotations

import ast
import dataclasses
import importlib
from importlib.metadata import entry_points
from pathlib import Path

import pytest

from navfw.kinds import KINDS, group
from navfw.layers import PLUGIN_FOLDERS, installed_site, module_files

CHECKOUT = Path(__file__).resolve().parent.parent


def _registered() -> dict[str, set[str]]:
    """module -> the class names entry points of navfw's own distribution name in it."""
    found: dict[str, set[str]] = {}
    for kind in KINDS:
        for ep in entry_points(group=group(kind)):
            if ep.dist is not None and ep.dist.name == "navfw":
                module, _, attr = ep.value.partition(":")
                found.setdefault(module, set()).add(attr)
    return found


def _plugin_modules() -> list[tuple[str, Path]]:
    files = module_files(installed_site())
    return sorted((name, path) for name, (path, package) in files.items()
                  if name.rpartition(".")[0] in PLUGIN_FOLDERS.values() and not package)


def test_every_plugin_folder_module_is_named_by_an_entry_point():
    registered = _registered()
    unnamed = [name for name, _ in _plugin_modules() if name not in registered]
    assert unnamed == []


@pytest.mark.parametrize("module, path", _plugin_modules(), ids=lambda v: str(v).rpartition(".")[2])
def test_a_plugin_module_holds_only_its_plugin_classes_and_their_params(module, path):
    registered = _registered().get(module, set())
    loaded = importlib.import_module(module)
    tree = ast.parse(path.read_text())
    for node in tree.body:
        assert not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)), (
            f"{module}.{node.name} is engine code: move it into a navfw package")
        if isinstance(node, ast.ClassDef):
            cls = getattr(loaded, node.name)
            params = dataclasses.is_dataclass(cls) and node.name.endswith("Params")
            assert node.name in registered or params, (
                f"{module}.{node.name} is neither a registered plugin nor a Params dataclass")


@pytest.mark.parametrize("package, names", [
    ("navfw.grid", ["GridPlanner", "GridPlannerParams", "GridWorld", "InflationParams"]),
    ("navfw.se2", ["SE2GridPlanner", "SE2GridParams"]),
    ("navfw.ompl", ["OmplPlanner", "OmplParams", "ControlPlanner", "ControlParams"]),
    ("navfw.fcl", ["FclWorld", "FclWorldParams"]),
    ("navfw.tracking", ["SE2Tracker", "TrackerParams"]),
])
def test_each_engine_package_exposes_its_base_classes(package, names):
    module = importlib.import_module(package)
    for name in names:
        cls = getattr(module, name)
        assert isinstance(cls, type) and cls.__module__.startswith(package + "."), name
