"""Shared test fixtures. Tests never touch the network or ../shared/."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def hw0():
    """A fine-grid hw0 world with the homework's defaults."""
    import navfw

    return navfw.create("world", "hw0")
