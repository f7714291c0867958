"""Which run of each planner a report's per-query picture and page show, and the picture's
file name (shared by the plots and index.html)."""

from __future__ import annotations

from collections import defaultdict
from typing import Any


def shown_runs(records: list[dict[str, Any]]) -> dict[tuple[str, str], dict[str, dict[str, Any]]]:
    """Per (world, query), each planner's run a picture shows: its lowest-seed solved run, else
    its lowest-seed run with a partial path, else its lowest-seed run."""
    out: dict[tuple[str, str], dict[str, dict[str, Any]]] = defaultdict(dict)
    for r in sorted(records, key=lambda r: (not r["solved"], not r.get("path"), r["seed"])):
        out[(r["world"], r["query"])].setdefault(r["planner"], r)
    return out


def picture_name(world: str, query: str) -> str:
    """The file name of a query's picture under report/paths/."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in f"{world}__{query}") + ".png"
