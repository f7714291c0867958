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


# ------------------------------------------------------------------------------------ layers

def test_every_module_sits_on_a_layer_and_no_import_runs_up_or_round():
    from navfw.layers import problems

    assert problems(installed_site()) == []


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    for name, text in {"navfw/__init__.py": "", **files}.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path


@pytest.mark.parametrize("files, expected", [
    # a function-level import from the base layer into the CLI
    ({"navfw/pose.py": "def f():\n    from navfw.cli import main\n", "navfw/cli.py": ""},
     "navfw.pose (base) imports navfw.cli (cli)"),
    # a typing-only import counts as well
    ({"navfw/types.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                        "    from navfw.interfaces import World\n", "navfw/interfaces.py": ""},
     "navfw.types (types) imports navfw.interfaces (interfaces)"),
    # `from package import module` names the module; relative imports resolve
    ({"navfw/grid/__init__.py": "", "navfw/grid/search.py": "from .. import runner\n",
      "navfw/runner.py": ""},
     "navfw.grid.search (engines) imports navfw.runner (run)"),
    # plugins are never imported, even by another plugin
    ({"navfw/worlds/__init__.py": "", "navfw/worlds/a.py": "from navfw.worlds.b import B\n",
      "navfw/worlds/b.py": "B = 1\n"},
     "navfw.worlds.a imports the plugin module navfw.worlds.b"),
    # a cycle within one layer
    ({"navfw/bench/__init__.py": "", "navfw/bench/config.py": "import navfw.bench.queries\n",
      "navfw/bench/queries.py": "def f():\n    from navfw.bench import config\n"},
     "import cycle: navfw.bench.config <-> navfw.bench.queries"),
    # a module no layer declares
    ({"navfw/attic.py": ""}, "navfw.attic is in no layer"),
])
def test_the_layer_check_finds_what_breaks_the_rules(tmp_path, files, expected):
    from navfw.layers import problems

    found = problems(_tree(tmp_path, files))
    assert any(expected in line for line in found), found


def test_the_layer_check_reads_a_checkout_with_its_plugin_folders(tmp_path):
    from navfw.layers import problems

    site = _tree(tmp_path, {"planners/__init__.py": "", "planners/mine.py": "import navfw.cli\n",
                            "navfw/cli.py": ""})
    assert problems(site) == ["navfw.planners.mine (plugins) imports navfw.cli (cli)"]
