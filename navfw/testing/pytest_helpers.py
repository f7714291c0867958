"""pytest support: parametrize a test over the plugins a distribution registers."""

from __future__ import annotations

from importlib import metadata
from typing import Any

from navfw.kinds import KINDS, group


def entry_point_names(distribution: str) -> list[tuple[str, str]]:
    """(kind, name) of every navfw plugin `distribution` registers, in kind order then by name."""
    try:
        dist = metadata.distribution(distribution)
    except metadata.PackageNotFoundError:
        raise LookupError(f"distribution {distribution!r} is not installed") from None
    groups = {group(kind): kind for kind in KINDS}
    found = [(groups[ep.group], ep.name) for ep in dist.entry_points if ep.group in groups]
    return sorted(found, key=lambda kn: (KINDS.index(kn[0]), kn[1]))


def plugin_params(distribution: str) -> list[Any]:
    """`pytest.param(kind, name, id="kind-name")` for each plugin of `distribution`:

        @pytest.mark.parametrize("kind, name", plugin_params("my-navfw-plugins"))
        def test_conformance(kind, name):
            check_plugin(navfw.load(kind, name))
    """
    import pytest

    return [pytest.param(kind, name, id=f"{kind}-{name}") for kind, name in entry_point_names(distribution)]
