"""navfw seeds to OMPL's global RNG seed (recorded in the plan's stats)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from navfw.planners.ompl.discovery import modules


@dataclass
class _SeedHistory:
    seeds: list[int]


_SEEDS = _SeedHistory([])


def seed_rng(seed: int) -> dict[str, Any]:
    """Seed OMPL's RNG for the next planner; returns what to record in the plan's stats.

    OMPL seeds every RNG it creates from one seed generator. `ou.RNG.setSeed` reseeds that
    generator; after the first RNG of the process exists OMPL logs "Changing seed now will not
    lead to deterministic sampling", but every planner navfw runs creates all its OMPL
    objects afresh right after this call, so the sequence of seeds it draws is the same as in a
    fresh process. tests/test_ompl_planners.py checks that claim (seed 1, 2, 1 in one process
    against a fresh process). The history is recorded so a result says when this happened.
    """
    _, _, ou = modules()
    ompl_seed = int(seed) % (2**32 - 1) + 1   # OMPL rejects 0
    reseeded = bool(_SEEDS.seeds)
    ou.RNG.setSeed(ompl_seed)
    _SEEDS.seeds.append(ompl_seed)
    return {"ompl_seed": ompl_seed, "ompl_rng_reseeded_in_process": reseeded,
            "ompl_plans_in_process": len(_SEEDS.seeds)}
