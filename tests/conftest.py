"""Shared test fixtures. Tests never touch the network or ../shared/."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")
# Cache bytecode even where the environment says not to (PYTHONDONTWRITEBYTECODE=1): every
# CLI test starts a Python that would otherwise recompile navfw from source (~0.5 s each), and
# each xdist worker would rewrite every test module's asserts again (~10 s).
if os.environ.pop("PYTHONDONTWRITEBYTECODE", None) is not None:
    import sys

    sys.dont_write_bytecode = False
# In-process tests run the compiled grid cores on every grid size, so the tests that compare them
# with their readable references compare two different implementations (the default, auto, runs
# the references on small grids: navfw.grid.core_choice; tests/test_grid_core_choice.py tests it).
os.environ.setdefault("NAVFW_GRID_CORE", "compiled")


def _require_the_installed_plugins() -> None:
    """Stop at once, saying what to do, when the plugin packages cannot be imported: the tests
    run from a checkout whose navfw is not installed editable (`pip install .` installs a copy,
    and the checkout's own navfw/, first on sys.path, has no planners/ beside it)."""
    import importlib.util

    if importlib.util.find_spec("navfw.planners") is None:
        import navfw

        pytest.exit(f"navfw is imported from {os.path.dirname(navfw.__file__)}, but its plugin "
                    "packages (navfw.planners, ...) are not installed from this checkout: "
                    "install it editable, `pip install -e \".[test]\"`, and run the tests again",
                    returncode=4)


_require_the_installed_plugins()


def pytest_sessionstart(session):
    """Compile navfw's kernels into numba's cache once, in parallel, before the test workers
    start (python -m navfw.precompile; about 2 s when the cache is warm): on a fresh machine
    each worker would otherwise compile the same kernels inside its tests (about 1 min each)."""
    if hasattr(session.config, "workerinput") or os.environ.get("NAVFW_SKIP_PRECOMPILE"):
        return              # an xdist worker: the controller has done it
    from navfw.precompile import precompile

    precompile(jobs=2, quiet=True)


@pytest.fixture
def register():
    """navfw.register for one test: what it registers is unregistered when the test ends."""
    import navfw

    added: list[tuple[str, str]] = []

    def add(kind: str, name: str, cls: type) -> type:
        navfw.register(kind, name, cls, replace=True)
        added.append((kind, name))
        return cls

    yield add
    for kind, name in added:
        navfw.unregister(kind, name)


@pytest.fixture
def hw0():
    """A fine-grid hw0 world with the homework's defaults."""
    import navfw

    return navfw.create("world", "hw0")


@pytest.fixture(scope="session")
def navfw_wheel(tmp_path_factory) -> Path:
    """navfw's own wheel, built offline from this checkout once per session, unpacked: the
    folder holding its navfw/ (what a `pip install` of the wheel puts in site-packages)."""
    import subprocess
    import sys
    import zipfile

    root = Path(__file__).resolve().parent.parent
    out = tmp_path_factory.mktemp("wheel")
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                           "-q", "-w", str(out), str(root)], capture_output=True, text=True,
                          timeout=300)
    if done.returncode != 0 and "No module named" in done.stderr:
        pytest.skip(f"cannot build a wheel here: {done.stderr.strip().splitlines()[-1]}")
    assert done.returncode == 0, done.stderr
    (wheel,) = out.glob("navfw-*.whl")
    site = out / "site"
    zipfile.ZipFile(wheel).extractall(site)
    (site / "wheel-name").write_text(wheel.name)
    return site
