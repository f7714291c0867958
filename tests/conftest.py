"""Shared test fixtures. Tests never touch the network or ../shared/."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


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

# In-process tests run the compiled grid cores on every grid size, so the tests that compare them
# with their readable references compare two different implementations (the default, auto, runs
# the references on small grids: navfw.grid.core_choice; tests/test_grid_core_choice.py tests it).
os.environ.setdefault("NAVFW_GRID_CORE", "compiled")
