"""Write a new plugin distribution: pyproject with the entry point, a working plugin, a test.

`navfw new planner demo` writes ./navfw-demo/ holding the package navfw_demo with a class that
passes navfw's conformance kit; `pip install ./navfw-demo && navfw check planner demo` then works.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

#: Entry-point names: lower-case words of letters and digits joined by single hyphens.
NAME_PATTERN = re.compile(r"^[a-z][a-z0-9]*(-[a-z0-9]+)*$")
#: Metric names are also record keys and OMPL-log columns: underscores allowed (max_curvature).
METRIC_NAME_PATTERN = re.compile(r"^[a-z][a-z0-9]*([-_][a-z0-9]+)*$")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("kind", help="world, planner, robot, controller, estimator, metric or smoother")
    parser.add_argument("name", help="the plugin's name, e.g. my-planner (lower case, digits, '-')")
    parser.add_argument("--dir", help="where to write it (default: ./navfw-NAME; must not exist "
                        "or be empty)")


def main(args: argparse.Namespace) -> int:
    from navfw import registry

    kind = registry.check_kind(args.kind)
    name = check_name(kind, args.name)
    target = Path(args.dir) if args.dir else Path(f"navfw-{name}")
    files = render(kind, name)
    check_target(target)
    write_all(target, files)
    package = files_package(name)
    print(f"wrote {kind} '{name}' to {target}/ (package {package}, {len(files)} files)")
    where = target.as_posix() if target.is_absolute() or target.as_posix().startswith(".") else f"./{target.as_posix()}"
    print(f"next: pip install {where} && navfw check {kind} {name} && pytest {where}")
    return 0


def check_name(kind: str, name: str) -> str:
    """`name` when it is a usable, not yet installed entry-point name; else BadInput (exit 2)."""
    from navfw import registry
    from navfw.errors import BadInput

    if not (METRIC_NAME_PATTERN if kind == "metric" else NAME_PATTERN).match(name):
        raise BadInput(f"plugin name {name!r}: use lower-case letters, digits and single hyphens, "
                       "starting with a letter (e.g. my-planner)")
    if name in registry.entry_points(kind):
        raise BadInput(f"{kind} {name!r} is already installed; pick another name")
    return name


def check_target(target: Path) -> None:
    from navfw.errors import BadInput

    if target.exists() and not target.is_dir():
        raise BadInput(f"--dir {str(target)!r}: exists and is not a directory")
    if target.is_dir() and any(target.iterdir()):
        raise BadInput(f"--dir {str(target)!r}: exists and is not empty (nothing written)")


def files_package(name: str) -> str:
    """The import package of a plugin: navfw_<name> (never a bare 'planners' or 'worlds')."""
    return "navfw_" + name.replace("-", "_")


def class_name(kind: str, name: str) -> str:
    """'my-planner' -> 'MyPlanner'; 'demo' -> 'DemoPlanner'."""
    words = "".join(w.title() for w in re.split("[-_]", name))
    return words if words.lower().endswith(kind) else words + kind.title()


def render(kind: str, name: str) -> dict[str, str]:
    """Relative path -> text of every file of the distribution."""
    from string import Template

    from navfw import __version__
    from navfw.testing import templates as t

    package = files_package(name)
    values = dict(kind=kind, name=name, dist=f"navfw-{name}", package=package,
                  cls=class_name(kind, name), ident=package, summary=t.SUMMARIES[kind],
                  navfw_version=__version__.split("+")[0])
    values["try_it"] = Template(t.TRY[kind]).substitute(values)
    fill = lambda text: Template(text).substitute(values)  # noqa: E731
    return {
        "pyproject.toml": fill(t.PYPROJECT),
        "README.md": fill(t.README),
        f"{package}/__init__.py": fill(t.INIT),
        f"{package}/{kind}.py": fill(t.PLUGINS[kind]),
        "tests/test_conformance.py": fill(t.TEST),
    }


def write_all(target: Path, files: dict[str, str]) -> None:
    """Write every file (each through a temporary name, then renamed)."""
    from navfw.errors import BadInput

    try:
        for relative, text in files.items():
            path = target / relative
            path.parent.mkdir(parents=True, exist_ok=True)
            temp = path.with_name(path.name + ".tmp")
            temp.write_text(text)
            temp.replace(path)
    except OSError as exc:
        raise BadInput(f"cannot write {target}: {exc.strerror or exc}") from None
