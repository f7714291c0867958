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
