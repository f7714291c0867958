"""navfw's layers, written once: every module belongs to one, and imports only from its own
layer or lower ones, with no import cycle between modules.

tests/test_core_layers.py checks every module's imports against this order (module-level,
function-level and typing-only imports alike), on the checkout and on a built wheel;
docs/architecture.md draws it. `python -m navfw.layers [SITE]` prints what breaks the rules in
the navfw installed under SITE (default: the one imported).
"""

from __future__ import annotations

import ast
import sys
from dataclasses import dataclass
from pathlib import Path

from navfw.kinds import KINDS, group


@dataclass(frozen=True)
class Layer:
    """One floor of the house: its name, what lives there, and the modules or packages on it."""

    name: str
    summary: str
    modules: tuple[str, ...]


#: Bottom to top. A package name covers its submodules unless one is named on its own (the
#: root package `navfw` only itself: every top-level module is placed by name).
LAYERS: tuple[Layer, ...] = (
    Layer("base", "values and helpers with no navfw dependencies beyond this layer",
          ("navfw", "navfw.layers", "navfw.lazy", "navfw.moved", "navfw.errors", "navfw.files", "navfw.arrays",
           "navfw.angles", "navfw.geometry", "navfw.clearance", "navfw.pose", "navfw.noise",
           "navfw.params", "navfw.footprint", "navfw.scene.decompose", "navfw.kinds", "navfw.occupancy",
           "navfw.parsing", "navfw.deadline", "navfw.compile_clock", "navfw.limits", "navfw.interrupts")),
    Layer("types", "the values plugins exchange: Problem, Plan, RobotState, Command, ...",
          ("navfw.types",)),
    Layer("interfaces", "the abstract plugin classes, their default algorithms, plan sessions, "
          "the registry",
          ("navfw.compat", "navfw.defaults", "navfw.sessions", "navfw.interfaces", "navfw.registry",
           "navfw.conformance", "navfw.contract")),
    Layer("engines", "the algorithms plugins are built from: grid and SE(2) search, the OMPL "
          "bridge, FCL worlds, scene geometry, map files, robot kinematics, path tracking and "
          "tracking errors",
          ("navfw.grid", "navfw.gridworld", "navfw.se2", "navfw.scene", "navfw.maps",
           "navfw.motion", "navfw.tracking", "navfw.fcl", "navfw.ompl", "navfw.control",
           "navfw.terrain_integral", "navfw.pathmetrics", "navfw.smoothing", "navfw.validity")),
    Layer("plugins", "the registered plugin classes and their parameters (entry points)",
          tuple(group(kind) for kind in KINDS)),
    Layer("pictures", "plots and animations, drawn from a run's recorded (result.json) form, so "
          "they need nothing of the run machinery",
          ("navfw.viz",)),
    Layer("run", "one run: configuration and building, the simulation loop, results, replays, "
          "scenario files",
          ("navfw.blame", "navfw.results", "navfw.pipeline", "navfw.simulation", "navfw.runner",
           "navfw.replay", "navfw.scenario")),
    Layer("tools", "what works on many runs: the benchmark harness and the plugin check kit",
          ("navfw.bench", "navfw.suites", "navfw.testing", "navfw.precompile")),
    Layer("cli", "the command line: argparse and the commands",
          ("navfw.commands", "navfw.cli")),
)

#: The index of the plugins layer in LAYERS.
PLUGIN_LAYER = [layer.name for layer in LAYERS].index("plugins")

#: The top-level folders of a checkout that install as navfw's plugin packages (planners/ is
#: navfw.planners, one per kind).
PLUGIN_FOLDERS = {group(kind).partition(".")[2]: group(kind) for kind in KINDS}


def layer_of(module: str) -> int:
    """The index in LAYERS of a navfw module (the longest declared name that covers it)."""
    best, index = -1, -1
    for i, layer in enumerate(LAYERS):
        for name in layer.modules:
            covers = module == name or (name != "navfw" and module.startswith(name + "."))
            if covers and len(name) > best:
                best, index = len(name), i
    if index < 0:
        raise KeyError(f"{module} is in no layer of navfw.layers.LAYERS: add it to one")
    return index


def module_files(site: Path) -> dict[str, tuple[Path, bool]]:
    """Every navfw module under `site` (a folder holding navfw/): name -> (file, is_package).

    In a checkout the plugin packages live in the top-level folders (planners/, ...) beside
    navfw/; in an installed tree they are navfw/planners/ etc."""
    found: dict[str, tuple[Path, bool]] = {}
    for path in sorted((site / "navfw").rglob("*.py")):
        parts = list(path.relative_to(site).with_suffix("").parts)
        if "__pycache__" in parts:
            continue
        package = parts[-1] == "__init__"
        found[".".join(parts[:-1] if package else parts)] = (path, package)
    for folder, package_name in PLUGIN_FOLDERS.items():
        if package_name in found or not (site / folder / "__init__.py").is_file():
            continue
        for path in sorted((site / folder).glob("*.py")):
            package = path.name == "__init__.py"
            found[package_name if package else f"{package_name}.{path.stem}"] = (path, package)
    return found


def imports_of(path: Path, module: str, package: bool, known: set[str]) -> set[str]:
    """The navfw modules a file imports anywhere (module level, in functions, under
    TYPE_CHECKING); `from a import b` counts a.b when that is a module, else a."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    here = module if package else module.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here.split(".")[:len(here.split(".")) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            names = [f"{source}.{alias.name}" for alias in node.names]
            submodules = [name for name in names if name in known]
            out.update(submodules)
            if len(submodules) < len(names):
                out.add(source)
    return {name for name in out if (name == "navfw" or name.startswith("navfw.")) and name != module}


def import_graph(site: Path) -> dict[str, set[str]]:
    """module -> the navfw modules it imports, for every module under `site`."""
    files = module_files(site)
    known = set(files)
    return {name: imports_of(path, name, package, known) for name, (path, package) in files.items()}


def upward_imports(graph: dict[str, set[str]]) -> list[str]:
    """Every import from a lower layer into a higher one, as 'a (layer) imports b (layer)', and
    every import of a plugin module (plugins are loaded by name through the registry, so no
    module, not even another plugin, imports one)."""
    plugins = PLUGIN_LAYER
    found = []
    for module in sorted(graph):
        own = layer_of(module)
        for target in sorted(graph[module]):
            if target not in graph:
                continue
            theirs = layer_of(target)
            if theirs > own:
                found.append(f"{module} ({LAYERS[own].name}) imports {target} "
                             f"({LAYERS[theirs].name})")
            elif theirs == plugins and target.count(".") > 1:
                found.append(f"{module} imports the plugin module {target}: import the engine "
                             "it uses from its navfw package instead")
    return found


def import_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import cycles between modules (each strongly connected component of more than one
    module, or a module importing itself), found with Tarjan's algorithm."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    cycles: list[list[str]] = []
    counter = [0]

    def visit(node: str) -> None:
        index[node] = low[node] = counter[0]
        counter[0] += 1
        stack.append(node)
        on_stack.add(node)
        for nxt in sorted(graph.get(node, ())):
            if nxt not in graph:
                continue
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in on_stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            component = []
            while True:
                top = stack.pop()
                on_stack.discard(top)
                component.append(top)
                if top == node:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return cycles


def problems(site: Path) -> list[str]:
    """Everything that breaks the layer rules under `site`: modules in no layer, upward
    imports, cycles."""
    graph = import_graph(site)
    unplaced = []
    for module in sorted(graph):
        try:
            layer_of(module)
        except KeyError as exc:
            unplaced.append(str(exc.args[0]))
    if unplaced:
        return unplaced
    return upward_imports(graph) + [f"import cycle: {' <-> '.join(c)}" for c in import_cycles(graph)]


def installed_site() -> Path:
    """The folder holding the imported navfw (a checkout's root or site-packages)."""
    import navfw

    return Path(navfw.__file__).resolve().parent.parent


def main(argv: list[str] | None = None) -> int:
    """Print the layer problems of the navfw under SITE (default: the imported one)."""
    args = sys.argv[1:] if argv is None else argv
    site = Path(args[0]) if args else installed_site()
    found = problems(site)
    for line in found:
        print(line)
    print(f"{len(found)} layer problem(s) in {site / 'navfw'}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
